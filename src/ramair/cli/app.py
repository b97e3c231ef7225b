"""The `ramair` Typer application; the job families add their commands to it."""

from __future__ import annotations

from typing import Annotated

import typer

app = typer.Typer(
    name="ramair",
    help=(
        "Ram-air parachute design and analysis (Lingard 1995, 'Ram-Air Parachute Design').\n\n"
        "Give a system file (TOML; see examples/) and ask for its polar, drag breakdown, "
        "glide, design sweeps, trim and brakes, linear modes or turns; fly a scenario file "
        "in the 6-DOF or the two-body 9-DOF (simulate); work out opening loads with reefing "
        "(inflate); "
        "name an airfoil section for its a0, αZL and Cm0; plan where to release over a "
        "target in the day's wind (plan, §1); write a design report (report) or redraw the "
        "reference's figures and claims (reproduce).\n\n"
        "Every command prints a table; --json prints the result as JSON and --csv PATH also "
        "writes the table as CSV (polar, glide, breakdown, sweep, section, trim, rig, brakes, "
        "inflate, plan). Exit status: 0 done; 2 bad input, with one line saying which field or "
        "option, the value and what is allowed; 1 an analysis without an answer (no trim, "
        "a diverging run), with the reason. A failed run writes no file."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def _print_version(value: bool) -> None:
    if value:
        import ramair

        print(f"ramair {ramair.__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    show_version: Annotated[
        bool,
        typer.Option(
            "--version", help="Print the version and exit.", callback=_print_version, is_eager=True
        ),
    ] = False,
) -> None:
    """Ram-air parachute design and analysis."""
