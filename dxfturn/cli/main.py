"""The ``dxfturn`` command line (a thin adapter over the core, laid out like rio).

``dxfturn IN.dxf --aircraft B744`` runs the analysis (the ``run`` command, which is
the default); ``dxfturn aircraft list|show`` browses the aircraft library;
``dxfturn fillet`` computes fillet figures without a drawing; ``dxfturn check IN.dxf
--expect FILE`` repeats a run saved with ``--save-expected FILE`` and lists what moved.

This module is the group, the error handling and :func:`main`; each command is a module
of its own (:mod:`dxfturn.cli.run`, :mod:`~dxfturn.cli.check`, :mod:`~dxfturn.cli.fillet`,
:mod:`~dxfturn.cli.aircraft`), their options come from :mod:`dxfturn.cli.options`.

Exit status: 0 success, 1 violations found with ``--fail-on-violation`` (or results
that moved, for ``check``), 2 usage or
input errors (with a message that says what to do), 3 an internal error (a bug)
(the constants are in :mod:`dxfturn.cli.helpers`, which the commands share).
"""
from __future__ import annotations

import os
import sys
import traceback

import click

from dxfturn import __version__
from dxfturn.cli.aircraft import aircraft_group
from dxfturn.cli.check import check_cmd
from dxfturn.cli.compat import compat_cmd
from dxfturn.cli.fillet import fillet_cmd
from dxfturn.cli.helpers import EXIT_BUG, EXIT_MOVED, EXIT_USAGE, EXIT_VIOLATIONS
from dxfturn.cli.run import run_cmd
from dxfturn.cli.study import study_cmd
from dxfturn.errors import DxfturnError

__all__ = ["cli", "main", "run_cmd", "check_cmd", "fillet_cmd", "aircraft_group",
           "EXIT_VIOLATIONS", "EXIT_MOVED", "EXIT_USAGE", "EXIT_BUG"]


class DefaultGroup(click.Group):
    """A group whose first argument, when it is not a command name, goes to ``run``."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h", "--version"):
            args = ["run", *args]
        return super().parse_args(ctx, args)

    def invoke(self, ctx: click.Context):
        # user errors become a message and exit status 2, also under click's CliRunner
        try:
            return super().invoke(ctx)
        except DxfturnError as exc:
            click.echo(f"error: {exc}", err=True)
            ctx.exit(EXIT_USAGE)


@click.group(cls=DefaultGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="dxfturn")
def cli() -> None:
    """Aircraft ground-manoeuvre analysis on DXF drawings.

    \b
    dxfturn IN.dxf --aircraft B744     sweep the aircraft along the centerlines
    dxfturn aircraft list              the aircraft library
    dxfturn aircraft show A388         one aircraft's data and sources
    dxfturn fillet --aircraft B744 --angle 90 --radius 45.6 --width 23
    dxfturn check IN.dxf --expect expected.json   what moved since --save-expected
    """


# the order of --help's command list is click's (by name), whatever the order here
cli.add_command(run_cmd)
cli.add_command(study_cmd)
cli.add_command(check_cmd)
cli.add_command(compat_cmd)
cli.add_command(fillet_cmd)
cli.add_command(aircraft_group)


# -- entry point ---------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    """Console entry point: runs the group and turns errors into messages and exit codes."""
    try:
        rv = cli.main(args=argv, prog_name="dxfturn", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return EXIT_USAGE
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return EXIT_USAGE
    except DxfturnError as exc:
        click.echo(f"error: {exc}", err=True)
        return EXIT_USAGE
    except KeyboardInterrupt:
        click.echo("interrupted; the output was not written", err=True)
        return EXIT_USAGE
    except Exception:  # noqa: BLE001 - the last line of defence: no bare traceback for a designer
        if os.environ.get("DXFTURN_DEBUG"):
            traceback.print_exc()
        else:
            click.echo("dxfturn hit an internal error (a bug). Run again with DXFTURN_DEBUG=1 to see the "
                       "traceback and please report it with the drawing.", err=True)
        return EXIT_BUG
    return rv if isinstance(rv, int) else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
