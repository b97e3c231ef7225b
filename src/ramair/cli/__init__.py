"""The `ramair` command: parse, call the library, format. No physics here.

One module per job family adds its commands to the one application (`app`): `design`
(polar, breakdown, sweep, section, system), `steady` (glide, trim, rig, brakes, turn),
`dynamics` (simulate, modes), `inflation` (inflate), `mission` (plan, fly, montecarlo), `report`
(report, reproduce) and `warmup` (warm-up: compile every kernel after installing).
`common` holds the error contract, output-path checks, shared options and tables built
from the results' declared quantities. Library modules are imported inside the commands,
so that `ramair --help` starts without NumPy, SciPy or numba.
"""

from ramair.cli import (  # noqa: F401  (registers)
    design,
    dynamics,
    inflation,
    mission,
    report,
    steady,
    warmup,
)
from ramair.cli.app import app

#: The order `ramair --help` lists the commands in: from the canopy to the report.
ORDER = (
    "system section polar breakdown sweep glide trim rig brakes turn modes simulate inflate "
    "plan fly montecarlo report reproduce warm-up"
).split()
app.registered_commands.sort(key=lambda c: ORDER.index(c.name))


def main() -> None:
    """Console-script entry point."""
    app()


__all__ = ["app", "main"]
