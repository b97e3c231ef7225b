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
    [guidance] and [control] tables tune it, and [navigation] says what it knows: GNSS
    fixes and its own wind estimate (the default), or the true state (source = "true", an
    oracle, named so in every output; docs/guidance.md)."""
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
            plots().flight_figure(
                cols,
                result,
                title("", f"{mission.name} ({NAVIGATION_LABELS[mission.guidance.navigation]})"),
            ),
            tmp["png"],
        )
    data = {**data, **{k: str(v) for k, v in paths.items()}}
    warn(result.plan.warnings)
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            title(
                mission.name,
                f"Guided drop ({result.flight.model.name}, "
                f"{NAVIGATION_LABELS[mission.guidance.navigation]})",
            ),
            data,
            GuidedFlight.QUANTITIES,
        ),
        f"track: {paths['csv']}, {paths['geojson']}; plot: {paths['png']}",
    )


@command(app, "montecarlo")
def montecarlo_cmd(
    mission_file: Annotated[
        Path,
        typer.Argument(
            help="Mission file (TOML) with an optional [dispersion] table, e.g. "
            "examples/missions/standard-25000ft.toml",
            metavar="MISSION",
        ),
    ],
    n: Annotated[int, typer.Option("-n", help="Drops to fly (samples 0 … n − 1).")] = 100,
    seed: Annotated[int, typer.Option(help="The study's root seed.")] = 0,
    plant: Annotated[
        str | None,
        typer.Option(
            help="What the drops are flown in: 6dof, 9dof (canopy and payload jointed) or "
            "reduced (a kinematic glider built from the 6-DOF's own glides, turns and flare, "
            "some 25× faster). Default: the mission's model.",
            metavar="6dof|9dof|reduced",
        ),
    ] = None,
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            help="Folder for the study's rows (CSV, streamed and resumed), the landing "
            "points (GeoJSON) and the plot (PNG); made if missing.",
        ),
    ] = Path("ramair-out"),
    scheduler: Annotated[
        str | None,
        typer.Option(
            help="A Dask scheduler (tcp://HOST:PORT) to fly the drops on its cluster, a task "
            "of 100 drops each (pip install 'ramair[cluster]'); the rows are the same.",
            metavar="ADDRESS",
        ),
    ] = None,
    json_out: JsonFlag = False,
) -> None:
    """Monte Carlo dispersion of a mission's guided drop: n drops, each with its own draw
    of the release point, forecast error, turbulence, mass, rigging and aerodynamic factors
    ([dispersion], docs/montecarlo.md), flown in compiled batches — the mission's dynamics
    or --plant's — on the local cores or a Dask cluster. The
    rows stream to NAME-montecarlo.csv as each batch lands; run again with the same seed to
    resume, or a larger -n to extend. CEP50 and CEP90 are about the target."""
    from ramair.errors import InputError
    from ramair.files import atomic_paths, check_output_folder, write_atomic
    from ramair.mission import load_mission
    from ramair.mission import montecarlo as mc

    check_output_folder(out_dir, "--out")
    if not 1 <= n <= mc.MAX_DROPS:
        raise InputError("-n", n, f"must be a whole number from 1 to {mc.MAX_DROPS:,}")
    if not 0 <= seed < 2**63:
        raise InputError("--seed", seed, "must be a whole number from 0 to 2^63 − 1")
    if plant is not None and plant not in mc.PLANTS:
        raise InputError("--plant", plant, f"must be one of {', '.join(mc.PLANTS)}")
    mission = load_mission(mission_file)
    warn(mission.system.warnings())
    plant = plant or mission.model
    # a plant other than the mission's own model keeps its own files beside the model's
    stem = Path(mission_file).stem + ("" if plant == mission.model else f"-{plant}")
    rows_path = out_dir / f"{stem}-montecarlo.csv"
    paths = {
        "geojson": out_dir / f"{stem}-landings.geojson",
        "png": out_dir / f"{stem}-montecarlo.png",
    }
    inputs = (*mission.files, *inputs_of(None, mission.system))
    for path in (rows_path, *paths.values()):
        if path.exists() and (not path.is_file() or any(path.samefile(f) for f in inputs)):
            raise InputError("--out", str(out_dir), f"{path.name} there is not a file to replace")
    # the cluster is asked first: a wrong address is refused before the study's set-up
    client = _cluster(scheduler) if scheduler else None
    try:
        study = mc.Study.of(mission, seed, plant)
        mc.read_rows(rows_path, study)  # refuse another study's file before flying
        out_dir.mkdir(parents=True, exist_ok=True)
        rows = _run_with_progress(study, n, rows_path, client)
    finally:
        if client is not None:
            client.close()
    navigation_label = NAVIGATION_LABELS[mission.guidance.navigation]
    accuracy = mc.Accuracy.of(rows)
    # the result is made whole before any file is written: a failure leaves none behind
    data = finite(
        {
            "mission": mission.name,
            "seed": seed,
            "plant": plant,
            "navigation": mission.guidance.navigation,
            **accuracy.to_dict(),
        }
    )
    figure = plots().montecarlo_figure(
        rows, accuracy, title("", f"{mission.name} ({plant}, {navigation_label})")
    )
    with atomic_paths(paths) as tmp:
        write_atomic(tmp["geojson"], mc.landings_geojson(study, rows))
        plots().save_figure(figure, tmp["png"])
    data = {**data, "rows": str(rows_path), **{k: str(v) for k, v in paths.items()}}
    if json_out:
        print_json(data)
        return
    show(
        quantity_table(
            title(
                mission.name, f"Monte Carlo, {n} drops ({plant}, {navigation_label}), seed {seed}"
            ),
            data,
            mc.Accuracy.QUANTITIES,
        ),
        *_accuracy_notes(accuracy),
        f"rows: {rows_path}; landings: {paths['geojson']}; plot: {paths['png']}",
    )


def _accuracy_notes(accuracy) -> list[str]:
    """The lines under a study's table: the CEPs' intervals, and what does not apply."""
    from ramair.mission import montecarlo as mc

    def span(interval):
        low, high = interval
        if low is None:
            return "beyond the landings"
        return f"{low:.0f}–{high:.0f} m" if high is not None else f"{low:.0f} m – beyond"

    notes = [
        f"CEP50 95 % interval {span(accuracy.cep50_interval)}, CEP90 "
        f"{span(accuracy.cep90_interval)} (bootstrap, {mc.BOOTSTRAP} resamples)"
    ]
    lost = accuracy.n - accuracy.landed
    if lost:
        notes.append(
            f"{lost} of {accuracy.n} drops did not land; they count as misses beyond every "
            "circle" + ("" if accuracy.cep50 is not None else ", so no CEP50 holds half")
        )
    if accuracy.into_wind is None:
        notes.append("into the wind: not applicable — no drop landed in a surface wind over 2 m/s")
    return notes


#: How each navigation is named on tables and plots.
NAVIGATION_LABELS = {"gps": "GNSS navigation", "true": "oracle: the true state and wind"}


def _cluster(address: str):
    """A Dask client of the scheduler at `address`, or one line saying why not."""
    from ramair.errors import InputError

    try:
        from dask.distributed import Client
    except ImportError:
        raise InputError(
            "--scheduler", address, "needs dask.distributed: pip install 'ramair[cluster]'"
        ) from None
    scheme = address.split("://", 1)[0] if "://" in address else "tcp"
    if scheme not in SCHEDULER_SCHEMES:
        raise InputError(
            "--scheduler",
            address,
            "must be a Dask scheduler's address, tcp://HOST:PORT (a dashboard's web address "
            "is not one)",
        )
    # the scheduler must answer Dask's handshake within the time: a port that accepts and
    # says nothing (a dashboard's, say) had the client wait for ever
    problem = _probe_scheduler(address, SCHEDULER_TIMEOUT)
    if problem:
        raise InputError("--scheduler", address, f"no Dask scheduler answers there ({problem})")
    try:
        return Client(address, timeout=SCHEDULER_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(
            "--scheduler", address, f"no Dask scheduler answers there ({exc})"
        ) from None


#: The schemes of a Dask scheduler's address, and the seconds it has to answer.
SCHEDULER_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
SCHEDULER_TIMEOUT = 10.0


def _probe_scheduler(address: str, seconds: float) -> str:
    """'' if a Dask scheduler completes the comm handshake at `address` within `seconds`,
    else why not, in a few words (no client is made, so none is left to fail at exit)."""
    import asyncio

    from distributed.comm import connect

    async def handshake():
        comm = await connect(address, timeout=seconds)
        await comm.close()

    try:
        asyncio.run(asyncio.wait_for(handshake(), seconds + 1.0))
    except TimeoutError:
        return f"nothing answered Dask's handshake within {seconds:g} s"
    except (OSError, ValueError, TypeError) as exc:
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return ""


def _run_with_progress(study, n: int, path: Path, client=None) -> list[dict]:
    """The study's run, with a Rich progress bar (drops/s, the running CEP50) on a
    terminal."""
    import sys

    import numpy as np

    from ramair.mission import montecarlo as mc

    if not sys.stderr.isatty():
        return mc.run(study, n, path, client=client)
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(
        TextColumn("[bold]drops"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TextColumn("{task.fields[rate]}"),
        TextColumn("{task.fields[cep]}"),
        TimeRemainingColumn(),
        transient=True,
    ) as bar:
        task = bar.add_task("drops", total=n, rate="", cep="")

        def progress(rows):
            done = [r for r in rows if r["index"] < n]
            miss = [r["miss_m"] for r in done if r["status"] == "landed"]
            speed = bar.tasks[task].speed
            bar.update(
                task,
                completed=len(done),
                rate=f"{speed:.0f} drops/s" if speed else "",
                cep=f"CEP50 {np.median(miss):.0f} m" if miss else "",
            )

        return mc.run(study, n, path, progress, client)
