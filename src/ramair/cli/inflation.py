"""Opening loads: inflate (§9)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import (
    JsonFlag,
    SystemFile,
    check_outputs,
    command,
    finite,
    inputs_of,
    load,
    plot_option,
    plots,
    print_json,
    quantity_table,
    rows_table,
    show,
    title,
    warn,
    write_csv,
)
from ramair.errors import InputError

#: RK4 steps per stage allowed.
STEPS = (10, 100_000)
METHODS = ("cf", "added-mass")


@command(
    app,
    "inflate",
    options={
        "speed": "--speed",
        "altitude": "--altitude",
        "angle_deg": "--angle-deg",
        "steps": "--steps",
        "method": "--method",
    },
)
def inflate_cmd(
    file: SystemFile,
    speed: Annotated[float, typer.Option(help="Snatch speed at line stretch, m/s (up to 250).")],
    altitude: Annotated[
        float, typer.Option(help="Altitude at line stretch, m MSL (ISA, 0 to 25000).")
    ],
    ground: Annotated[
        float,
        typer.Option(
            help="Elevation of the ground below, m MSL (-1000 to 6000): the opening ends "
            "there; the density is the altitude's."
        ),
    ] = 0.0,
    angle_deg: Annotated[
        float, typer.Option(help="Flight-path angle below the horizontal, deg (0 level, 90 down).")
    ] = 0.0,
    method: Annotated[
        str,
        typer.Option(
            help="cf: force coefficient CF(τ) on S0; added-mass: drag of the growing canopy "
            "plus d(a11 V)/dt (§9.3)."
        ),
    ] = "added-mass",
    reefing: Annotated[
        Path | None,
        typer.Option(
            help="Reefing schedule (TOML), e.g. examples/inflation/ars-drop-test-10.toml. "
            "Without one the canopy opens in one stage.",
            metavar="FILE",
        ),
    ] = None,
    free: Annotated[
        bool,
        typer.Option(
            "--free",
            help="Without --reefing: free inflation (τ0 3.5) instead of a slider (τ0 14).",
        ),
    ] = False,
    steps: Annotated[
        int, typer.Option(help=f"RK4 steps per stage inflation ({STEPS[0]} to {STEPS[1]:,}).")
    ] = 200,
    plot: Annotated[Path | None, plot_option("the force and speed history")] = None,
    csv_path: Annotated[
        Path | None,
        typer.Option("--csv", help="Write the time history to this CSV file.", metavar="PATH"),
    ] = None,
    json_out: JsonFlag = False,
) -> None:
    """Opening loads (§9): each reefing stage's peak force and time, the payload's g-load,
    the inflation factor, and the speed and path at full open."""
    from ramair.inflation import Deployment, Reefing, inflate, load_reefing
    from ramair.inflation.opening import Opening, StagePeak

    if method not in METHODS:
        raise InputError("--method", method, f"must be one of {', '.join(METHODS)}")
    if not STEPS[0] <= steps <= STEPS[1]:
        raise InputError(
            "--steps", steps, f"must be a whole number from {STEPS[0]} to {STEPS[1]:,}"
        )
    if free and reefing:
        raise InputError("--free", None, "applies only without --reefing (stages say their own)")
    deployment = Deployment(speed, altitude, math.radians(angle_deg))
    system = load(file)
    schedule = load_reefing(reefing) if reefing else Reefing.unreefed(slider=not free)
    check_outputs((*inputs_of(file, system), *schedule.files), csv=csv_path, plot=plot)
    from ramair.environment import Environment

    if not (-1000.0 <= ground <= 6000.0):
        raise InputError("--ground", ground, "must be between -1000 and 6000 m")
    result = inflate(
        system, deployment, method, schedule, steps=steps, environment=Environment(ground=ground)
    )
    finite(result.to_dict())  # before any file is written
    cols = result.history.columns(result.mass)
    write_csv(csv_path, [{k: float(v[i]) for k, v in cols.items()} for i in range(cols["t"].size)])
    if plot is not None:
        plots().save_figure(
            plots().opening_figure(
                cols, result.peaks, result.weight, title(system.name, "Opening")
            ),
            plot,
        )
    warn(result.warnings)
    data = result.to_dict()
    if json_out:
        print_json(data)
        return
    heading = f"Opening, {method}: {speed:g} m/s at {altitude:g} m, path {angle_deg:g}° down"
    show(rows_table(title(system.name, heading), data["peaks"], StagePeak.COLUMNS))
    note = f"{schedule.name or 'one stage'}: " + ", ".join(
        f"{s.area_fraction:g} of S0" for s in schedule.stages
    )
    if plot is not None:
        note += f"; plot: {plot}"
    show(quantity_table("Full open", data, Opening.QUANTITIES), note)
