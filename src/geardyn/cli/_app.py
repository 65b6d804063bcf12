"""The typer application that every command module registers on, and the process entry point.

Conventions shared by every command (see ``docs/cli.md``):

- exit code 0 on success; 2 on bad input (a ``GearDesignError`` or a usage error), printed as one
  line ``geardyn: error: ...`` on stderr with no traceback; 1 on any other failure (one line too;
  set ``GEARDYN_DEBUG=1`` for the traceback); 130 when interrupted;
- ``--quiet`` (per command, or ``geardyn --quiet CMD``) silences progress, tables and warnings,
  errors are still printed; ``--version``; ``--help`` on every command, with examples;
- a warning (``GearDesignWarning``, a numerical one) is printed once per distinct message, as one
  line ``geardyn: warning: ...`` on stderr, never with the source line that issued it.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
import types
import warnings

import click
import typer

from geardyn._errors import GearDesignError, GearDesignWarning

_vendored: types.ModuleType
try:  # typer >= 0.20 vendors its own copy of click; catch both families of exceptions
    from typer._click import exceptions as _vendored
except ImportError:  # pragma: no cover - older typer uses click itself
    _vendored = click.exceptions

__all__ = ["app", "main", "make_console", "QUIET_OPTION"]

app = typer.Typer(
    name="geardyn",
    help="Vibration of healthy and faulty spur gear pairs: geometry, mesh stiffness, dynamics, "
    "signal analysis and synthetic datasets.\n\n"
    "Start with `geardyn demo --out demo-output` (the seed study on the reference rig), then "
    "`geardyn simulate examples/crack.toml --out run` and `geardyn analyze run/crack.nc`.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)

# quiet: --quiet given; script: the command runs in the ``geardyn`` script's own process, which
# ends with it (main(None)), not called from Python
_STATE = {"quiet": False, "script": False}

QUIET_OPTION = typer.Option(False, "--quiet", "-q", help="No progress bar or tables; errors only.")


def _version_callback(value: bool) -> None:
    if value:
        from geardyn import __version__

        typer.echo(f"geardyn {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False,
        "--version",
        callback=_version_callback,
        is_eager=True,
        help="Print the version and exit.",
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Quiet for every command."),
) -> None:
    """geardyn command line."""
    _STATE["quiet"] = quiet


def make_console(quiet: bool = False):
    """A rich console on stdout, silent when this command or the whole run is ``--quiet``."""
    from rich.console import Console

    if quiet:  # the command's own --quiet silences its warnings too
        _STATE["quiet"] = True
    return Console(quiet=quiet or _STATE["quiet"], highlight=False, soft_wrap=True)


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


@contextlib.contextmanager
def _one_line_warnings():
    """Show each distinct warning once, as one line on stderr, and none under ``--quiet``.

    Python's default would print the file and source line of the ``warnings.warn`` call on two
    lines, once per code location; a user acts on the message, once.
    """
    seen: set[str] = set()

    def show(message, category, filename, lineno, file=None, line=None):
        text = _one_line(message)
        if _STATE["quiet"] or text in seen:
            return
        seen.add(text)
        print(f"geardyn: warning: {text}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.simplefilter("always", GearDesignWarning)  # deduplicated by message above
        warnings.showwarning = show
        yield


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and return the exit code (0 success, 2 bad input, 1 failure, 130 interrupt)."""
    _STATE["script"] = argv is None
    code = _main(argv)
    if argv is None:  # the process's own command line (the ``geardyn`` script): it ends now
        # Python's last collections at exit walk every object the command loaded (numba,
        # scipy: 0.3-0.7 s on the 2-core host after a dataset or a simulation); frozen, they
        # are skipped. Nothing is left to finalise: the commands close their files and stores.
        import gc

        gc.freeze()
    return code


def _main(argv: list[str] | None) -> int:
    _STATE["quiet"] = False
    usage = (click.UsageError, _vendored.UsageError)
    click_error = (click.ClickException, _vendored.ClickException)
    try:
        with _one_line_warnings():
            result = app(args=argv, prog_name="geardyn", standalone_mode=False)
    except GearDesignError as exc:
        print(f"geardyn: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except (click.exceptions.Exit, typer.Exit) as exc:
        return int(exc.exit_code or 0)
    except (click.exceptions.Abort, typer.Abort, KeyboardInterrupt):
        print("geardyn: interrupted", file=sys.stderr)
        return 130
    except usage as exc:  # unknown option, missing argument, bad option value...
        if type(exc).__name__ == "NoArgsIsHelpError":  # bare `geardyn`: show the help
            print(exc.ctx.get_help() if exc.ctx is not None else exc.format_message())
            return 2
        message = _one_line(exc.format_message())
        command = exc.ctx.command_path if exc.ctx is not None else "geardyn"
        print(f"geardyn: error: {message} (see '{command} --help')", file=sys.stderr)
        return 2
    except click_error as exc:
        print(f"geardyn: error: {_one_line(exc.format_message())}", file=sys.stderr)
        return exc.exit_code or 1
    except Exception as exc:  # noqa: BLE001 - a failure, not bad input: say it in one line
        if os.environ.get("GEARDYN_DEBUG"):
            traceback.print_exc()
        print(
            f"geardyn: failed: {type(exc).__name__}: {_one_line(exc)} "
            "(set GEARDYN_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return 1
    return int(result) if isinstance(result, int) else 0
