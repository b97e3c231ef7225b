"""Reports: the design report of a system, and the reproduction of the reference."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table
from rich.text import Text

from ramair.cli.app import app
from ramair.cli.common import (
    ExamplesOption,
    JsonFlag,
    SystemFile,
    check_altitude,
    check_outputs,
    command,
    examples_folder,
    in_range,
    inputs_of,
    load,
    out,
    print_json,
    show,
    warn,
)
from ramair.errors import InputError
from ramair.files import check_output_folder


@command(app, "reproduce", options={"examples": "--examples"})
def reproduce_cmd(
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out", help="Folder for index.html, the figures and the claims; made if missing."
        ),
    ] = Path("ramair-reproduction"),
    examples: ExamplesOption = None,
    json_out: JsonFlag = False,
) -> None:
    """Redraw the reference's figures from ramair's models and judge every quantitative
    statement of §3–9 against ramair's value: PNGs, claims.csv/json and one HTML page."""
    from ramair.report.reproduce import EXAMPLES, reproduce

    check_output_folder(out_dir, "--out")
    result = reproduce(out_dir, examples_folder(examples, EXAMPLES))
    if json_out:
        print_json(result.to_dict())
        return
    from ramair.report.claims import KINDS, tally
    from ramair.report.reproduce import half, to_stated

    misses = [c for c in result.claims if not c["within"]]  # in the order of the sections
    within, of = result.predictions
    table = Table(
        title=f"Outside their band: {of - within} of {of} predictions, "
        f"{len(misses) - (of - within)} other claims"
    )
    for col in ("§", "quantity", "kind", "reference", "ramair", "9-DOF", "unit"):
        table.add_column(
            col, justify="left" if col in ("§", "quantity", "kind", "unit") else "right"
        )
    for c in misses:
        other = c.get("ramair_9dof")
        mark = f" ({c['mark']})" if c.get("mark") else ""
        table.add_row(
            Text(c["section"]),
            Text(c["quantity"]),
            Text(c["kind"]),
            Text(c["stated"]),
            to_stated(c["ramair"], c["stated"], half(c)) + mark,
            ""
            if other is None
            else to_stated(other, c["stated"], half(c)) + ("" if c["within_9dof"] else " ✗"),
            Text(c["unit"]),
        )
    flown = [
        c for c in result.claims if c.get("within_9dof") is not None and c["kind"] == "predicted"
    ]
    kinds = tally(result.claims)
    others = ", ".join(f"{kinds[k][0]} of {kinds[k][1]} {k}" for k in KINDS if k != "predicted")
    show(
        table,
        f"{within} of {of} predictions within their band ({others} apart); of the "
        f"{len(flown)} predictions flown in the dynamics, {sum(c['within'] for c in flown)} with "
        f"the 6-DOF and {sum(c['within_9dof'] for c in flown)} with the 9-DOF (✗: outside); "
        f"{len(result.figures)} figures; {result.seconds:.0f} s. Open {result.index}",
    )


@command(
    app,
    "report",
    options={
        "altitude": "--altitude",
        "headwind": "--headwind",
        "speed": "--deploy-speed",
        "angle_deg": "--deploy-angle-deg",
    },
)
def report_cmd(
    file: SystemFile,
    output: Annotated[
        Path, typer.Option("-o", "--output", help="The HTML file to write (self-contained).")
    ] = Path("report.html"),
    altitude: Annotated[
        float,
        typer.Option(help="Altitude of the glide, trim and modes, m (ISA, -1000 to 30000)."),
    ] = 400.0,
    headwind: Annotated[
        float,
        typer.Option(
            help="Head wind of the trim and the brake sweep, m/s (-100 to 100): their glide "
            "over the ground (Fig 36)."
        ),
    ] = 0.0,
    deploy_speed: Annotated[
        float | None,
        typer.Option(
            help="Opening loads: snatch speed, m/s (up to 250; with --deploy-altitude).",
            show_default=False,
        ),
    ] = None,
    deploy_altitude: Annotated[
        float | None,
        typer.Option(
            help="Opening loads: altitude at line stretch, m (0 to 25000).", show_default=False
        ),
    ] = None,
    deploy_angle_deg: Annotated[
        float,
        typer.Option(help="Opening loads: flight-path angle below the horizontal, deg (±90)."),
    ] = 0.0,
    reefing: Annotated[
        Path | None, typer.Option(help="Opening loads: reefing schedule (TOML).", metavar="FILE")
    ] = None,
    mission: Annotated[
        Path | None,
        typer.Option(
            help="PADS page: plan this mission (TOML) with the report's system.",
            metavar="MISSION",
        ),
    ] = None,
) -> None:
    """A design report for a system: geometry, polars, drag, glide, trim, brakes, modes,
    turns, (given deployment conditions) opening loads and (given a mission) the PADS page —
    footprint, LAR, CARP and drift — as one self-contained HTML page."""
    from ramair.cli.design import section_source
    from ramair.files import write_atomic
    from ramair.inflation import Deployment, load_reefing
    from ramair.report.design import Opening, design_report
    from ramair.steady.trim import MAX_HEADWIND

    check_altitude(altitude)
    in_range("--headwind", headwind, -MAX_HEADWIND, MAX_HEADWIND, " m/s")
    if (deploy_speed is None) != (deploy_altitude is None):
        raise InputError(
            "--deploy-speed", deploy_speed, "give --deploy-speed and --deploy-altitude together"
        )
    if reefing is not None and deploy_speed is None:
        raise InputError("--reefing", str(reefing), "needs --deploy-speed and --deploy-altitude")
    system = load(file)
    schedule = load_reefing(reefing) if reefing else None
    loaded = _load_mission(mission, file) if mission is not None else None
    check_outputs(  # before the plan, which may fly a deployment
        (
            *inputs_of(file, system),
            *(schedule.files if schedule else ()),
            *(loaded.files if loaded else ()),
        ),
        o=output,
    )
    planned = _plan_with(loaded, system) if loaded is not None else None
    opening = None
    if deploy_speed is not None:
        try:
            deployment = Deployment(deploy_speed, deploy_altitude, math.radians(deploy_angle_deg))
        except InputError as exc:
            if exc.field == "altitude":
                raise InputError("--deploy-altitude", exc.value, exc.allowed) from None
            raise
        opening = Opening(deployment, reefing=schedule)
    page = design_report(
        system,
        altitude,
        opening,
        planned,
        headwind=headwind,
        section_source=section_source(system, file),
    )
    write_atomic(output, page)
    out.print(Text(f"report: {output}"))


def _load_mission(path: Path, system_file: Path):
    """The mission at `path`, its file errors named as --mission's; a warning if it names
    another system than the report's (the report's is the one planned)."""
    from ramair.mission import load_mission

    try:
        loaded = load_mission(path)
    except InputError as exc:
        if exc.field == "file" and exc.value == str(path):
            raise InputError("--mission", exc.value, exc.allowed) from None
        raise
    if loaded.files[1] != Path(system_file).resolve():
        warn(
            [
                f"--mission names the system {loaded.files[1].name}; the PADS page plans it "
                f"with the report's {Path(system_file).name}"
            ]
        )
    return loaded


def _plan_with(loaded, system):
    """The plan of mission `loaded` flown by the report's `system`."""
    import dataclasses

    from ramair.mission import plan

    result = plan(dataclasses.replace(loaded, system=system))
    warn(result.warnings)
    return result
