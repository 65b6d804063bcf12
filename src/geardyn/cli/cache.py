"""`geardyn cache`: where the FE influence tables are cached, how many, how large; clear them."""

from __future__ import annotations

import typer

from geardyn.cli._app import QUIET_OPTION, app, make_console


@app.command("cache")
def cache_command(
    clear: bool = typer.Option(False, "--clear", help="Delete every cached FE table."),
    quiet: bool = QUIET_OPTION,
) -> None:
    """Show (or --clear) the disk cache of the FE stiffness model.

    The folder is $GEARDYN_CACHE_DIR/fe if set, else the user cache folder. A cached table is
    rebuilt when its design, faults, mesh or the FE code change, or if it is corrupt.

    Examples:

        geardyn cache

        geardyn cache --clear
    """
    from geardyn.cli._paths import output_folder
    from geardyn.stiffness.fe import cache_info, clear_cache
    from geardyn.stiffness.fe.cache import CACHE_ENV, cache_dir

    console = make_console(quiet)
    # a cache folder that cannot be written would be skipped silently by every FE build
    output_folder(cache_dir(), f"the FE cache folder (${CACHE_ENV}/fe)", create=False)
    if clear:
        removed = clear_cache()
        console.print(f"removed {removed} cached FE table{'s' if removed != 1 else ''}")
    info = cache_info()
    console.print(f"FE cache: {info['path']}")
    console.print(f"entries: {info['entries']}, size: {info['bytes'] / 1e6:.2f} MB")
