"""Mission commands: plan (§1)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import (
    CsvPath,
    JsonFlag,
    check_outputs,
    command,
    finite,
    inputs_of,
    plot_option,
    plots,
    print_json,
    quantity_table,
    show,
    title,
    warn,
    write_csv,
)


@command(app, "plan")
def plan_cmd(
    mission_file: Annotated[
        Path,
        typer.Argument(
            help="Mission file (TOML), e.g. examples/missions/standard-25000ft.toml",
            metavar="MISSION",
        ),
    ],
    json_out: JsonFlag = False,
    geojson: Annotated[
        Path | None,
        typer.Option(
            help="Write the target, release, CARP, footprint and drift as GeoJSON.", metavar="PATH"
        ),
    ] = None,
    kml: Annotated[Path | None, typer.Option(help="Write the same as KML.", metavar="PATH")] = None,
    csv_path: CsvPath = None,
    plot: Annotated[Path | None, plot_option("the map view and the wind profile")] = None,
) -> None:
    """Where to release so that the system reaches the target (§1): the footprint, the wind
    drift, the computed air release point (CARP), the margin, and the heights where the wind
    outruns the canopy. --csv writes the column of air as used."""
    from ramair.files import write_atomic
    from ramair.mission import load_mission, plan
    from ramair.mission.export import geojson_text, kml_text

    mission = load_mission(mission_file)
    warn(mission.system.warnings())
    inputs = (*mission.files, *inputs_of(None, mission.system))
    check_outputs(inputs, geojson=geojson, kml=kml, csv=csv_path, plot=plot)
    result = plan(mission)
    data = finite(result.to_dict())
    rows = result.records()
    write_csv(csv_path, rows)
    if geojson is not None:
        write_atomic(geojson, geojson_text(result), field="--geojson")
    if kml is not None:
        write_atomic(kml, kml_text(result), field="--kml")
    if plot is not None:
        plots().save_figure(plots().plan_figure(result, title("", mission.name)), plot)
    warn(result.warnings)
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(title(mission.name, "Release plan"), data, result.shown_quantities()),
        "no-penetration bands: "
        + (", ".join(f"{b:.0f}–{t:.0f} m" for b, t in result.no_penetration) or "none"),
        *result.brake_summary(),
    )


@command(app, "fly")
def fly_cmd(
    mission_file: Annotated[
        Path,
        typer.Argument(
            help="Mission file (TOML), e.g. examples/missions/standard-35000ft-20km.toml",
            metavar="MISSION",
        ),
    ],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            help="Folder for the track (CSV, GeoJSON) and the plot (PNG); made if missing.",
        ),
    ] = Path("ramair-out"),
    json_out: JsonFlag = False,
) -> None:
    """Fly one guided drop of a mission: released at its release point (the CARP of `plan`
    when it names none), homing, S-turns to spend height, a final leg into the wind whose
    glide the brakes hold, the flare; the miss distance and the touchdown. The mission's
    [guidance] and [control] tables tune it (docs/guidance.md)."""
    from ramair.errors import AnalysisError, InputError
    from ramair.files import atomic_paths, check_output_folder, write_atomic
    from ramair.mission import load_mission
    from ramair.mission.flight import GuidedFlight, fly_mission
    from ramair.mission.track import track_columns, track_geojson

    check_output_folder(out_dir, "--out")
    mission = load_mission(mission_file)
    warn(mission.system.warnings())
    stem = Path(mission_file).stem
    paths = {ext: out_dir / f"{stem}-flight.{ext}" for ext in ("csv", "geojson", "png")}
    inputs = (*mission.files, *inputs_of(None, mission.system))
    for path in paths.values():
        if path.exists() and (not path.is_file() or any(path.samefile(f) for f in inputs)):
            raise InputError("--out", str(out_dir), f"{path.name} there is not a file to replace")
    result = fly_mission(mission)
    data = finite(result.to_dict())
    if data["status"] != "landed":
        raise AnalysisError(f"the guided drop did not land: {data['status']}")
    cols = track_columns(result)
    out_dir.mkdir(parents=True, exist_ok=True)
    with atomic_paths(paths) as tmp:
        n = len(cols["t"])
        write_csv(tmp["csv"], [{k: cols[k][i] for k in cols} for i in range(n)])
        write_atomic(tmp["geojson"], track_geojson(result, cols))
        plots().save_figure(
            plots().flight_figure(cols, result, title("", mission.name)), tmp["png"]
        )
    data = {**data, **{k: str(v) for k, v in paths.items()}}
    warn(result.plan.warnings)
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            title(mission.name, f"Guided drop ({result.flight.model.name})"),
            data,
            GuidedFlight.QUANTITIES,
        ),
        f"track: {paths['csv']}, {paths['geojson']}; plot: {paths['png']}",
    )
