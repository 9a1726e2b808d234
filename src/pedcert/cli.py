"""Command line: parse, call, print. Never imports the compiled kernel itself."""

from __future__ import annotations

import typer

from pedcert import __version__
from pedcert.commands import check as check_cmd
from pedcert.commands import compare as compare_cmd
from pedcert.commands import corridors as corridors_cmd
from pedcert.commands import deck as deck_cmd
from pedcert.commands import demo as demo_cmd
from pedcert.commands import gv as gv_cmd
from pedcert.commands import kinematics as kinematics_cmd
from pedcert.commands import map as map_cmd
from pedcert.commands import pedestrian as pedestrian_cmd
from pedcert.commands import posture as posture_cmd
from pedcert.commands import run as run_cmd
from pedcert.commands import solve as solve_cmd
from pedcert.commands import study as study_cmd


def _plain_help() -> None:
    """Help as click prints it: typer 0.2x shows a flag's type as ``<bool>`` (a flag takes no
    value) and a required argument as ``{deck}``; show no type for a flag and ``DECK``."""
    core = getattr(typer, "core", None)
    opt, arg = getattr(core, "TyperOption", None), getattr(core, "TyperArgument", None)
    if opt is not None and hasattr(opt, "display_type_rich"):
        shown = opt.display_type_rich

        def display_type_rich(self, ctx):
            if getattr(self, "is_flag", False) and not getattr(self, "count", False) and self.metavar is None:
                return None
            return shown(self, ctx)

        opt.display_type_rich = display_type_rich
    if arg is not None and hasattr(arg, "_usage_display_name"):

        def usage_name(self) -> str:
            name = self.display_name_raw.upper()
            return (name if self.required else f"[{name}]") + ("..." if self.nargs != 1 else "")

        arg._usage_display_name = usage_name


_plain_help()

app = typer.Typer(
    name="pedcert",
    help="Certify pedestrian human body models the way Euro NCAP TB 024 does.",
    no_args_is_help=True,
    add_completion=False,
)

#: Exit codes shared by every command.
EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_CASE_FAILED = 0, 1, 2, 3


def _version(value: bool) -> None:
    if value:
        typer.echo(f"pedcert {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """pedcert command line."""


app.command("demo")(demo_cmd.demo)
app.add_typer(deck_cmd.app, name="deck")
app.command("check")(check_cmd.check)
app.add_typer(corridors_cmd.app, name="corridors")
app.command("compare")(compare_cmd.compare)
app.command("kinematics")(kinematics_cmd.kinematics)
app.add_typer(map_cmd.app, name="map")
app.add_typer(gv_cmd.app, name="gv")
app.command("posture")(posture_cmd.posture)
app.add_typer(pedestrian_cmd.app, name="pedestrian")
app.command("solve")(solve_cmd.solve)
app.command("run")(run_cmd.run)
app.command("study")(study_cmd.study)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
