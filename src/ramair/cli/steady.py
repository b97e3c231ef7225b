"""Steady-flight commands: glide, trim, rig, brakes, turn."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import (
    Altitude,
    CsvPath,
    JsonFlag,
    SystemFile,
    check_altitude,
    check_outputs,
    command,
    finite,
    in_range,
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

#: Largest number of deflections in a brake sweep.
MAX_BRAKE_STEPS = 1_000
#: What library errors name, and the options they come from.
STEADY_OPTIONS = {
    "altitude": "--altitude",
    "headwind": "--headwind",
    "brakes_deg": "--brakes-deg",
    "CL": "--cl",
    "cl": "--cl",
    "alpha_deg": "--alpha-deg",
}

BrakesDeg = Annotated[
    float, typer.Option(help="Symmetric trailing-edge deflection, deg (0 to full brakes).")
]
Headwind = Annotated[
    float, typer.Option(help="Head wind for the glide over the ground, m/s (-100 to 100).")
]
DesignCL = Annotated[float, typer.Option("--cl", help="Design lift coefficient, > 0.")]


def _emit_trim(result, heading: str, json_out: bool, csv_path, extra: tuple = ()) -> None:
    """CSV row, warnings on stderr, then JSON or the table of a trim."""
    from ramair.steady.trim import TrimResult

    write_csv(csv_path, [result.to_row()])
    warn(result.warnings)
    data = result.to_dict()
    if json_out:
        print_json(data)
        return
    quantities = [*extra, *TrimResult.QUANTITIES]
    if data["headwind"]:
        quantities += TrimResult.HEADWIND_QUANTITIES
    show(quantity_table(heading, data, quantities))


@command(app, "glide", options=STEADY_OPTIONS)
def glide_cmd(
    file: SystemFile,
    cl: Annotated[
        float | None,
        typer.Option(
            "--cl", help="Total lift coefficient, > 0 [default: 0.5].", show_default=False
        ),
    ] = None,
    alpha_deg: Annotated[
        float | None, typer.Option(help="Angle of attack, deg (-20 to 45).", show_default=False)
    ] = None,
    altitude: Altitude = 0.0,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Steady glide at a lift coefficient or angle of attack: eqs (10)–(14).

    Without --cl or --alpha-deg the glide is at the practical design CL of 0.5 (§4.4).
    """
    from ramair.steady.glide import ALPHA_SEARCH, DESIGN_CL, GlideResult, glide

    check_altitude(altitude)
    if cl is not None and alpha_deg is not None:
        raise InputError("--alpha-deg", alpha_deg, "give --cl or --alpha-deg, not both")
    if alpha_deg is not None:
        # the bracket the lift search covers
        in_range("--alpha-deg", alpha_deg, *(math.degrees(a) for a in ALPHA_SEARCH), " deg")
    target = DESIGN_CL if cl is None else cl
    if not (math.isfinite(target) and target > 0):
        raise InputError("--cl", target, "must be a number > 0")
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path)
    if alpha_deg is not None:
        result = glide(system, alpha=math.radians(alpha_deg), altitude=altitude)
    else:
        result = glide(system, CL=target, altitude=altitude)
    data = result.to_dict()
    write_csv(csv_path, [data])
    warn(result.warnings)
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            title(system.name, f"Steady glide at {altitude:g} m"), data, GlideResult.QUANTITIES
        )
    )


@command(app, "trim", options={**STEADY_OPTIONS, "rigging.angle_deg": "--rigging-deg"})
def trim_cmd(
    file: SystemFile,
    brakes_deg: BrakesDeg = 0.0,
    headwind: Headwind = 0.0,
    altitude: Altitude = 0.0,
    rigging_deg: Annotated[
        float | None,
        typer.Option(
            help="Rigging angle μ, deg (-45 to 45) [default: the file's].", show_default=False
        ),
    ] = None,
    plot: Annotated[
        Path | None, plot_option("CM–α curves for μ around the trim (Figs 27–30)")
    ] = None,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Trim and static stability, eqs (15)–(16): α where CM = 0 with dCM/dα < 0 (§6)."""
    import numpy as np

    from ramair.steady.trim import moment_curves, trim

    check_altitude(altitude)
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path, plot=plot)
    mu = None
    if rigging_deg is not None:
        # The file's limits for the rigging angle apply to the option too.
        mu = system.with_changes(rigging={"angle": math.radians(rigging_deg)}).rigging.angle
    result = trim(system, math.radians(brakes_deg), altitude, headwind, rigging=mu)
    finite(result.to_dict())  # before any file is written
    if plot is not None:
        centre = math.degrees(result.rigging)
        rig = np.radians(centre + np.arange(-4.0, 4.5, 2.0))
        curves = moment_curves(system, rig, result.brake)
        plots().save_figure(
            plots().moment_curves_figure(
                curves, title(system.name, f"pitching moment, brakes {brakes_deg:g}°")
            ),
            plot,
        )
    heading = (
        f"Trim at brakes {brakes_deg:g}°, rigging {math.degrees(result.rigging):g}°, {altitude:g} m"
    )
    _emit_trim(result, title(system.name, heading), json_out, csv_path)


@command(app, "rig", options=STEADY_OPTIONS)
def rig_cmd(
    file: SystemFile,
    cl: DesignCL = 0.5,
    brakes_deg: BrakesDeg = 0.0,
    altitude: Altitude = 0.0,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """The rigging angle μ that trims the system at a design CL (§6.1)."""
    from ramair.steady.trim import TrimResult, rig_for_cl

    check_altitude(altitude)
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path)
    result = rig_for_cl(system, cl, math.radians(brakes_deg), altitude)
    _emit_trim(
        result,
        title(system.name, f"Rigging for CL {cl:g}"),
        json_out,
        csv_path,
        extra=(TrimResult.RIGGING,),
    )


@command(app, "brakes", options=STEADY_OPTIONS)
def brakes_cmd(
    file: SystemFile,
    altitude: Altitude = 0.0,
    headwind: Headwind = 0.0,
    steps: Annotated[
        int,
        typer.Option(help=f"Number of deflections from 0 to full brakes (2 to {MAX_BRAKE_STEPS})."),
    ] = 46,
    plot: Annotated[Path | None, plot_option("Figs 31–33 and 36")] = None,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Trim at each brake deflection from 0 to full brakes (Figs 31–33, 36)."""
    import numpy as np

    from ramair.steady.trim import BrakeSweep, TrimResult, brake_sweep

    check_altitude(altitude)
    if not 2 <= steps <= MAX_BRAKE_STEPS:
        raise InputError("--steps", steps, f"must be a whole number from 2 to {MAX_BRAKE_STEPS}")
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path, plot=plot)
    sweep = brake_sweep(system, np.linspace(0.0, system.brakes.max, steps), altitude, headwind)
    finite(sweep.to_dict())  # before any file is written
    if plot is not None:
        plots().save_figure(
            plots().brake_sweep_figure(sweep, title(system.name, "Brake sweep")), plot
        )
    write_csv(csv_path, sweep.records())
    warn(sweep.warnings())
    data = sweep.to_dict()
    if json_out:
        print_json(data)
        return
    columns = [*BrakeSweep.COLUMNS]
    if headwind:
        columns.append(TrimResult.HEADWIND_QUANTITIES[0])

    def note(r: dict) -> str:
        if r.get("trimmed", True) is False:
            return "no trim"
        return "stalled" if r["stalled"] else ""

    heading = f"Brake sweep at {altitude:g} m" + (
        f", {headwind:g} m/s head wind" if headwind else ""
    )
    show(rows_table(title(system.name, heading), data["rows"], columns, note=note))


@command(app, "turn", options={**STEADY_OPTIONS, "asym_deg": "--asym-deg"})
def turn_cmd(
    file: SystemFile,
    asym_deg: Annotated[
        float,
        typer.Option(
            help="Deflection of one side's trailing edge, deg: + the right side (a right "
            "turn), − the left; up to full brakes."
        ),
    ],
    model: Annotated[
        str,
        typer.Option(
            help="eq19: the steady turn of eqs (19)–(20); 6dof: flown in the 6-DOF until it "
            "settles (with sideslip, roll and the pendulum); 9dof: flown in the two-body "
            "9-DOF (the payload swinging and twisting against the canopy).",
            metavar="eq19|6dof|9dof",
        ),
    ] = "eq19",
    altitude: Altitude = 0.0,
    json_out: JsonFlag = False,
) -> None:
    """Steady turn from eqs (19)–(20), or flown in the 6-DOF or the 9-DOF: rate, radius, bank
    (and, flown, sideslip and sink); the spiral boundary of §8.3."""
    if model not in ("eq19", "6dof", "9dof"):
        raise InputError("--model", model, "must be eq19, 6dof or 9dof")
    check_altitude(altitude)
    system = load(file)
    side = "right" if asym_deg > 0 else "left"
    if model == "eq19":
        from ramair.steady.turn import TurnResult, steady_turn

        result = steady_turn(system, math.radians(asym_deg), altitude)
        quantities, heading = TurnResult.QUANTITIES, "Steady turn, eq (19)"
    else:
        from ramair.dynamics.turn import FlownTurn, flown_turn

        result = flown_turn(system, math.radians(asym_deg), max(altitude, 0.0), model=model)
        quantities, heading = FlownTurn.QUANTITIES, f"Turn flown in the {model[0]}-DOF"
    data = result.to_dict()
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            title(system.name, f"{heading}, {abs(asym_deg):g}° on the {side} side"),
            data,
            quantities,
        )
    )
    if data.get("spiral_boundary_exceeded"):
        warn(["sustained turns with u·r above 4 m/s² risk spiral divergence (§8.3)"])
