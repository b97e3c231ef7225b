"""Dynamics commands: simulate (a scenario in the 6-DOF or the 9-DOF), modes (linear modes
about the equilibrium glide)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import (
    JsonFlag,
    SystemFile,
    check_altitude,
    command,
    finite,
    load,
    plots,
    print_json,
    quantity_table,
    rows_table,
    show,
    title,
    warn,
    write_csv,
)
from ramair.errors import AnalysisError, InputError
from ramair.files import check_output_folder

MODELS_HELP = (
    "6dof: canopy, lines and payload as one rigid body; 9dof: canopy and payload as two "
    "bodies joined at the riser confluence (relative roll, pitch and yaw; the system "
    "file's [joint] table)."
)
ScenarioModel = Annotated[
    str | None,
    typer.Option(
        "--model",
        help=f"{MODELS_HELP} Default: the scenario's `model` (6dof if it names none).",
        metavar="6dof|9dof",
    ),
]
SystemModel = Annotated[
    str,
    typer.Option("--model", help=MODELS_HELP, metavar="6dof|9dof"),
]


MODEL_NAMES = {"6dof": "6-DOF", "9dof": "9-DOF"}


def _check_model(model: str | None) -> None:
    from ramair.dynamics.protocol import MODELS

    if model is not None and model not in MODELS:
        raise InputError("--model", model, f"must be one of {', '.join(MODELS)}")


@command(app, "simulate")
def simulate_cmd(
    scenario: Annotated[
        Path,
        typer.Argument(
            help="Scenario file (TOML), e.g. examples/scenarios/flare-small.toml", metavar="FILE"
        ),
    ],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out", help="Folder for the time history (CSV) and the plot (PNG); made if missing."
        ),
    ] = Path("ramair-out"),
    keep_partial: Annotated[
        bool,
        typer.Option(
            "--keep-partial",
            help="When a run diverges, keep its history up to there as NAME.partial.csv "
            "and .png, for diagnosis (exit status 1 all the same).",
        ),
    ] = False,
    model: ScenarioModel = None,
    json_out: JsonFlag = False,
) -> None:
    """Fly a scenario in the 6-DOF or the 9-DOF (§7–8): time history, plot, key figures.

    A scenario runs at most 2,000,000 steps and records at most 200,000 rows; a time step
    too large for the system's fastest mode is refused before the run. A run that diverges
    writes nothing (see --keep-partial) and exits with status 1.
    """

    import numpy as np

    from ramair.dynamics.history import KeyFigures, columns, key_figures
    from ramair.dynamics.integrate import NOT_FINITE, TUMBLING
    from ramair.dynamics.scenario import load_scenario, run_scenario
    from ramair.files import atomic_paths

    _check_model(model)
    check_output_folder(out_dir, "--out")
    sc = load_scenario(scenario)
    if model is not None:
        sc = sc.with_model(model, "--model")
    warn(sc.system.warnings())
    for suffix in ("", ".partial"):
        for ext in (".csv", ".png"):
            target = out_dir / f"{Path(scenario).stem}{suffix}{ext}"
            if target.is_dir() or (target.exists() and not target.is_file()):
                raise InputError("--out", str(out_dir), f"{target.name} there is not a file")
            if target.exists() and any(f.exists() and target.samefile(f) for f in sc.files):
                raise InputError("--out", str(out_dir), f"{target.name} is an input of this run")
    history = run_scenario(sc)
    diverged = int(history.status[0]) in (NOT_FINITE, TUMBLING)
    stem = Path(scenario).stem + (".partial" if diverged else "")
    csv_file, png_file = out_dir / f"{stem}.csv", out_dir / f"{stem}.png"
    stopped = (
        f"the run stopped at t = {history.stopped_at[0]:.2f} s: {history.reason()}"
        if diverged
        else ""
    )
    if diverged and not keep_partial:
        raise AnalysisError(f"{stopped}; nothing written (--keep-partial keeps the history)")
    cols = columns(history)
    ok = history.valid[0]
    fig = key_figures(history)
    finite(fig.to_dict())
    out_dir.mkdir(parents=True, exist_ok=True)
    with atomic_paths({"csv": csv_file, "png": png_file}) as tmp:
        write_csv(
            tmp["csv"], [{k: float(cols[k][i]) for k in sc.columns} for i in np.flatnonzero(ok)]
        )
        plots().save_figure(
            plots().time_history_figure(
                {k: v[ok] for k, v in cols.items()}, f"{sc.name} ({MODEL_NAMES[sc.model]})"
            ),
            tmp["png"],
        )
    from ramair.dynamics.equilibrium import equilibrium_offset

    # the model's own equilibrium glide beside the §6 trim (calm air: the same through the air)
    offset = equilibrium_offset(
        history.model, *history.model.equilibrium(sc.initial_brakes, sc.altitude)
    ).to_dict()
    data = {
        "scenario": sc.name,
        "model": sc.model,
        "equilibrium": offset,
        "csv": str(csv_file),
        "plot": str(png_file),
        **fig.to_dict(),
    }
    if diverged:
        raise AnalysisError(f"{stopped} (partial history kept in {csv_file})")
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            f"{sc.name} ({MODEL_NAMES[sc.model]}) — {fig.status}",
            fig.to_dict(),
            KeyFigures.QUANTITIES,
        ),
        f"started in the {MODEL_NAMES[sc.model]}'s equilibrium glide: V {offset['V']:.3f} m/s, "
        f"α {offset['alpha_deg']:.2f}°, γ {offset['gamma_deg']:.2f}° (the §6 trim: "
        f"{offset['V_trim']:.3f} m/s, {offset['alpha_trim_deg']:.2f}°, "
        f"{offset['gamma_trim_deg']:.2f}°)"
        + (
            f"; payload {round(offset['theta_r_deg'], 2) + 0.0:.2f}° to the canopy"
            if sc.model == "9dof"
            else ""
        ),
        f"time history: {csv_file}; plot: {png_file}",
    )


@command(
    app,
    "modes",
    options={"altitude": "--altitude", "brakes_deg": "--brakes-deg"},
)
def modes_cmd(
    file: SystemFile,
    brakes_deg: Annotated[
        float, typer.Option(help="Symmetric trailing-edge deflection, deg (0 to full brakes).")
    ] = 0.0,
    altitude: Annotated[
        float,
        typer.Option(
            help="Altitude, m (ISA). 400 m by default, where the reference's "
            "§7 runs fly (glide, trim and brakes default to sea level).",
        ),
    ] = 400.0,
    model: SystemModel = "6dof",
    json_out: JsonFlag = False,
) -> None:
    """Linear modes about the equilibrium glide: period, damping, time to half (§7–8); the
    9-DOF's also the payload's own swings, and its equilibrium beside the §6 trim."""
    from ramair.dynamics.equilibrium import EquilibriumOffset, equilibrium_offset
    from ramair.dynamics.modes import Mode
    from ramair.dynamics.modes import modes as linear_modes
    from ramair.dynamics.protocol import DEFAULT_MODEL, build_model

    _check_model(model)
    check_altitude(altitude)
    system = load(file)
    dynamics = build_model(system, model or DEFAULT_MODEL, altitude)
    brake = math.radians(brakes_deg)
    result = linear_modes(dynamics, brake, altitude)
    offset = equilibrium_offset(dynamics, result.state, result.trim)
    data = {"model": dynamics.name, **result.to_dict(), "equilibrium": offset.to_dict()}
    finite(data)
    if json_out:
        print_json(data)
        return
    show(
        rows_table(
            title(
                system.name,
                f"Modes at brakes {brakes_deg:g}°, {altitude:g} m ({MODEL_NAMES[dynamics.name]})",
            ),
            [m.to_row() for m in result.modes],
            Mode.COLUMNS,
        )
    )
    rows = EquilibriumOffset.QUANTITIES
    if dynamics.name == "6dof":  # one body: no payload angle to the canopy
        rows = tuple(q for q in rows if q.key != "theta_r_deg")
    show(
        quantity_table(
            f"The {MODEL_NAMES[dynamics.name]}'s equilibrium glide against the §6 trim",
            offset.to_dict(),
            rows,
        )
    )
