"""The typer application that every command module registers on, and the process entry point."""

from __future__ import annotations

import sys

import click
import typer

from geardyn._errors import GearDesignError

app = typer.Typer(
    name="geardyn",
    help="Vibration of healthy and faulty spur gear pairs: geometry, mesh stiffness, dynamics, "
    "signal analysis and synthetic datasets.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version_callback(value: bool) -> None:
    if value:
        from geardyn import __version__

        typer.echo(f"geardyn {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version_callback, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """geardyn command line."""


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; exit 0 on success, 2 on bad input (one line, no traceback), 1 on failure."""
    try:
        app(args=argv, prog_name="geardyn", standalone_mode=False)
    except GearDesignError as exc:
        print(f"geardyn: error: {exc}", file=sys.stderr)
        return 2
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.exceptions.Abort:
        print("geardyn: aborted", file=sys.stderr)
        return 130
    except click.ClickException as exc:  # usage errors: unknown option, missing argument...
        exc.show()
        return 2 if isinstance(exc, click.UsageError) else exc.exit_code
    return 0
