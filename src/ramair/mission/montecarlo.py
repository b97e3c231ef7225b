"""Monte Carlo studies of a mission: N guided drops, each with its own draw of what is
uncertain (`ramair.mission.dispersion`), flown in compiled batches, one row a drop streamed
to a CSV file as each chunk lands; the landing accuracy they add up to.

A study is the pair (mission, root seed): sample k is the same whenever and wherever it is
flown, alone or in any chunk. Its file starts with the ramair version, the root seed and
the hash of the mission's inputs; a study resumed into it flies only the samples it lacks,
and a file of another study is refused, not mixed.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from ramair.errors import InputError
from ramair.mission.plants import PLANT_NAMES
from ramair.mission.plants import plant as get_plant
from ramair.quantities import Quantity, quantity

#: Drops flown in one compiled call (each call's rows reach the file together).
CHUNK = 100
#: A spell past §8.3's spiral boundary longer than this (s) counts as an exceedance.
SPIRAL_SPELL = 10.0
#: Resamples of the bootstrap intervals, and their seed.
BOOTSTRAP = 1000
BOOTSTRAP_SEED = 20261218
#: A study's rows: the sample's index and draw, then what the drop did.
OUTCOME_COLUMNS = (
    "status",
    "miss_m",
    "north_m",
    "east_m",
    "touchdown_w",
    "touchdown_u",
    "touchdown_air_u",
    "heading_deg",
    "heading_to_wind_deg",
    "course_deg",
    "surface_wind_m_s",
    "time_s",
    "spiral_longest_s",
)


#: The most drops a study flies: about 70 minutes on two cores in the 6-DOF (streamed and
#: resumable), and 200 MB of rows; 10,000,000 were once allowed, some 8 hours and 3.7 GB.
MAX_DROPS = 100_000

#: The plants a study flies: the rigid 6-DOF, the two-body 9-DOF, the kinematic glider
#: (`ramair.mission.plants`).
PLANTS = PLANT_NAMES


@dataclass(frozen=True, eq=False)
class Study:
    """What every sample of a mission's study shares: the mission, its release (`Release`),
    the dispersions, the root seed, the plant the drops are flown in (PLANTS) and what that
    plant built once for the study (`GuidedPlant.prepare`: the reduced one's tables)."""

    mission: object
    release: object = field(repr=False)
    dispersion: object
    seed: int
    plant: str = "6dof"
    prepared: object = field(default=None, repr=False)

    @classmethod
    def of(cls, mission, seed: int = 0, plant: str | None = None) -> Study:
        """The study of `mission` seeded `seed`, flown in `plant` (default the mission's
        own `model`; "reduced" is built from the 6-DOF)."""
        from dataclasses import replace

        from ramair.mission.flight import released

        if isinstance(seed, bool) or int(seed) != seed or not 0 <= seed < 2**63:
            raise InputError("--seed", seed, "must be a whole number from 0 to 2^63 − 1")
        name = mission.model if plant is None else plant
        chosen = get_plant(name, "--plant")
        release = released(replace(mission, model=chosen.dynamics))
        prepared = chosen.prepare(release)
        return cls(mission, release, mission.dispersion, int(seed), name, prepared)

    @property
    def columns(self) -> tuple[str, ...]:
        from ramair.mission.dispersion import Draw

        return ("index", *Draw.COLUMNS, *OUTCOME_COLUMNS)

    def header(self) -> list[str]:
        """The file's first lines: what makes a study this study."""
        from ramair import __version__

        return [
            f"# ramair {__version__} montecarlo",
            f"# mission_hash = {self.mission.inputs_hash}",
            f"# root_seed = {self.seed}",
            f"# plant = {self.plant}",
            f"# navigation = {self.mission.guidance.navigation}",
        ]

    def fly(self, indices) -> list[dict]:
        """Rows of samples `indices`, flown in one compiled batch."""
        from ramair.environment.forecast_error import ForecastError
        from ramair.environment.turbulence import Dryden
        from ramair.mission.dispersion import draw

        r, d = self.release, self.dispersion
        draws = [draw(d, self.seed, k) for k in indices]
        if not draws:
            return []
        error = ForecastError(d.wind_sigma, d.wind_correlation)
        env = self.mission.environment
        winds = error.perturbed(
            env.wind, env.ground - 10.0, r.top + 10.0, [s.wind_generator for s in draws]
        )
        release_n = np.array([s.release_north for s in draws])
        release_e = np.array([s.release_east for s in draws])
        flown = {
            "wind": winds,
            "duration": r.duration,
            "period": self.mission.guidance.control_period,
            "turbulence": None if d.turbulence == "none" else Dryden(d.turbulence),
            "turbulence_seed": [float(s.turbulence_seed) for s in draws],
            "navigation_seed": [float(s.navigation_seed) for s in draws],
            "guidance_law": self.mission.guidance.law,
            "lp": r.lp,
        }
        chosen = get_plant(self.plant)
        flight = chosen.fly(r, self.prepared, draws, release_n, release_e, flown)
        rows = []
        for k, s in enumerate(draws):
            row = s.row()
            row.update(_outcome(flight, k, winds[k], env.ground))
            rows.append(row)
        return rows


def _outcome(flight, k: int, wind, ground: float) -> dict:
    from ramair.dynamics.integrate import STATUS_TEXT
    from ramair.dynamics.stepping import GROUND

    status = int(flight.status[k])
    if status != GROUND:
        return {"status": STATUS_TEXT[status]} | {c: math.nan for c in OUTCOME_COLUMNS[1:]}
    td = flight.touchdown(k)
    surface = wind.at(np.array([ground]))[0]
    v_air = np.array([td.u * math.cos(td.course), td.u * math.sin(td.course)]) - surface[:2]
    speed = float(math.hypot(surface[0], surface[1]))
    into = math.atan2(-surface[1], -surface[0])  # toward where the air comes from
    relative = (td.heading - into + math.pi) % (2 * math.pi) - math.pi
    return {
        "status": "landed",
        "miss_m": td.miss,
        "north_m": td.north,
        "east_m": td.east,
        "touchdown_w": td.w,
        "touchdown_u": td.u,
        "touchdown_air_u": float(np.hypot(*v_air)),
        "heading_deg": math.degrees(td.heading) % 360.0,
        "heading_to_wind_deg": math.degrees(relative),
        "course_deg": math.degrees(td.course) % 360.0,
        "surface_wind_m_s": speed,
        "time_s": td.time,
        "spiral_longest_s": float(flight.spiral_longest[k]),
    }


# --- the study's file ----------------------------------------------------------------


def read_rows(path: Path, study: Study) -> list[dict]:
    """The rows already in `path` for `study` (none if it does not exist); a file of
    another study — another ramair, mission or seed — is refused; a last line cut short by
    an interrupted write is dropped (and cut from the file)."""
    if not path.exists():
        return []
    text = path.read_text(encoding="utf-8")
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
        path.write_text(text, encoding="utf-8")
    lines = text.splitlines()
    header = study.header()
    if lines[: len(header)] != header:
        raise InputError(
            "--out",
            str(path),
            "holds another study (its ramair version, mission inputs or seed differ): "
            "give another --out folder, or remove the file to start again",
        )
    body = lines[len(header) :]
    if not body:
        return []
    reader = csv.DictReader(io.StringIO("\n".join(body) + "\n"))
    if tuple(reader.fieldnames or ()) != study.columns:
        raise InputError("--out", str(path), "has other columns than this study's")
    return [_typed(row) for row in reader]


def _typed(row: dict) -> dict:
    out = {}
    for key, value in row.items():
        if key == "status":
            out[key] = value
        elif key in ("index", "turbulence_seed", "navigation_seed"):
            out[key] = int(value)
        else:
            out[key] = float(value)
    return out


def fly_chunk(study: Study, indices: list[int], threads: int = 1) -> list[dict]:
    """A cluster's task: the rows of samples `indices`, flown on `threads` numba threads
    (one by default: a worker process a core, so that workers do not oversubscribe the
    machine); the compiled kernels are loaded from numba's cache on the worker's disk."""
    import numba

    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    return study.fly(indices)


def _on_cluster(client, study: Study, chunks: list[list[int]]):
    """The chunks' rows as a Dask cluster (`client`, dask.distributed) finishes them: the
    study sent to every worker once, a task a chunk; a worker lost mid-study costs no
    sample, since the scheduler runs its tasks again elsewhere."""
    from dask.distributed import as_completed

    shared = client.scatter(study, broadcast=True)
    futures = [client.submit(fly_chunk, shared, chunk, pure=False) for chunk in chunks]
    for future in as_completed(futures, loop=client.loop):
        yield future.result()
        future.release()


def run(study: Study, n: int, path: Path, progress=None, client=None) -> list[dict]:
    """Fly samples 0 … n − 1 of `study` that `path` lacks, CHUNK at a time, each chunk's
    rows appended as it lands; return all n rows in index order. progress(rows): called
    after each chunk with every row so far. client: a dask.distributed Client to fly the
    chunks on its cluster (default: here, on the local cores); the rows are the same."""
    if isinstance(n, bool) or int(n) != n or not 1 <= n <= MAX_DROPS:
        raise InputError("-n", n, f"must be a whole number from 1 to {MAX_DROPS:,}")
    rows = read_rows(path, study)
    have = {r["index"] for r in rows}
    missing = [k for k in range(int(n)) if k not in have]
    if progress is not None:
        progress(rows)
    chunks = [missing[k : k + CHUNK] for k in range(0, len(missing), CHUNK)]
    flown = (study.fly(c) for c in chunks) if client is None else _on_cluster(client, study, chunks)
    for chunk in flown:
        new = not path.exists()  # the file begins with the first rows: a failed start
        with path.open("a", encoding="utf-8", newline="") as f:  # leaves nothing behind
            if new:
                f.write("\n".join(study.header()) + "\n")
                csv.writer(f, lineterminator="\n").writerow(study.columns)
            writer = csv.DictWriter(f, study.columns, lineterminator="\n")
            for row in chunk:
                writer.writerow({k: _cell(v) for k, v in row.items()})
        rows.extend(chunk)
        if progress is not None:
            progress(rows)
    wanted = [r for r in rows if r["index"] < n]
    return sorted(wanted, key=lambda r: r["index"])


def _cell(value):
    return repr(value) if isinstance(value, float) else value


# --- what the drops add up to -----------------------------------------------------------


def _mean(rows: list[dict], key: str) -> float | None:
    """The mean of a column over rows (None over none: not applicable)."""
    return float(np.mean([r[key] for r in rows])) if rows else None


def _reached(value: float) -> float | None:
    """A percentile of the misses, or None where it lies among the drops that did not land
    (they count as misses beyond any circle): no finite radius holds that share."""
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True)
class Accuracy:
    """A study's landing accuracy: n drops (landed of them), CEP50 and CEP90 about the
    target (m, the miss distance's 50th and 90th percentiles) with bootstrap 95 % intervals,
    the fraction within 100 m, the mean point of impact's offset (m), the mean touchdown
    speeds (m/s), the fraction landing within 30° of into the wind where it blows above
    2 m/s, the mean flight time (s), and how many drops turned past §8.3's spiral boundary
    (u·r > 4 m/s²) for more than 10 s at a time.

    Drops that did not land count as misses beyond every circle: a CEP whose share of the
    drops did not land is None, as is what no landing defines (the mean point of impact,
    the touchdown speeds) and "into the wind" where no drop landed in a wind (calm air: not
    applicable)."""

    n: int
    landed: int
    cep50: float | None  # None: more than half the drops did not land
    cep50_interval: tuple[float | None, float | None]
    cep90: float | None  # None: more than a tenth did not land
    cep90_interval: tuple[float | None, float | None]
    within_100m: float
    mpi_north: float | None  # None: no drop landed
    mpi_east: float | None
    touchdown_w: float | None
    touchdown_u: float | None
    into_wind: float | None  # None: not applicable, no landing in a wind over 2 m/s
    time: float | None
    spiral_exceedances: int = 0

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("n", "drops", "", 0),
        quantity("landed", "landed", "", 0),
        quantity("cep50_m", "CEP50 (about the target)", "m", 1),
        quantity("cep90_m", "CEP90", "m", 1),
        quantity("within_100m", "fraction within 100 m", "", 3),
        quantity("mpi_offset_m", "mean point of impact: offset", "m", 1),
        quantity("touchdown_w_mean", "touchdown: rate of descent w, mean", "m/s", 2),
        quantity("touchdown_u_mean", "touchdown: ground speed, mean", "m/s", 2),
        quantity("into_wind", "landing within 30° of into the wind (wind > 2 m/s)", "", 3),
        quantity("time_mean_s", "flight time, mean", "s", 0),
        quantity("spiral_exceedances", "drops past the spiral boundary for over 10 s", "", 0),
    )

    @classmethod
    def of(cls, rows: list[dict]) -> Accuracy:
        if not rows:
            raise InputError("rows", 0, "a study's accuracy needs one drop or more")
        landed = [r for r in rows if r["status"] == "landed"]
        miss = np.array([r["miss_m"] for r in landed])
        # a drop that did not land is a miss beyond any circle: it counts against them
        every = np.concatenate([miss, np.full(len(rows) - len(landed), np.inf)])
        rng = np.random.default_rng(BOOTSTRAP_SEED)
        resampled = rng.choice(every, size=(BOOTSTRAP, every.size), replace=True)

        def interval(q):
            values = np.percentile(resampled, q, axis=1, method="inverted_cdf")
            return tuple(
                _reached(v) for v in np.percentile(values, [2.5, 97.5], method="inverted_cdf")
            )

        # "into the wind" is judged where there is a wind to land into: in calm air (no
        # landing in a surface wind over 2 m/s) it does not apply
        windy = [r for r in landed if r["surface_wind_m_s"] > 2.0]
        into = (
            float(np.mean([abs(r["heading_to_wind_deg"]) <= 30.0 for r in windy]))
            if windy
            else None
        )
        return cls(
            n=len(rows),
            landed=len(landed),
            cep50=_reached(np.percentile(every, 50, method="inverted_cdf")),
            cep50_interval=interval(50),
            cep90=_reached(np.percentile(every, 90, method="inverted_cdf")),
            cep90_interval=interval(90),
            within_100m=float(np.mean(every <= 100.0)),
            mpi_north=_mean(landed, "north_m"),
            mpi_east=_mean(landed, "east_m"),
            touchdown_w=_mean(landed, "touchdown_w"),
            touchdown_u=_mean(landed, "touchdown_u"),
            into_wind=into,
            time=_mean(landed, "time_s"),
            spiral_exceedances=sum(r["spiral_longest_s"] > SPIRAL_SPELL for r in landed),
        )

    def to_dict(self) -> dict:
        return {
            "n": self.n,
            "landed": self.landed,
            "cep50_m": self.cep50,
            "cep50_interval_m": list(self.cep50_interval),
            "cep90_m": self.cep90,
            "cep90_interval_m": list(self.cep90_interval),
            "within_100m": self.within_100m,
            "mpi_offset_m": (
                None if self.mpi_north is None else float(math.hypot(self.mpi_north, self.mpi_east))
            ),
            "mpi_north_m": self.mpi_north,
            "mpi_east_m": self.mpi_east,
            "touchdown_w_mean": self.touchdown_w,
            "touchdown_u_mean": self.touchdown_u,
            "into_wind": self.into_wind,
            "time_mean_s": self.time,
            "spiral_exceedances": self.spiral_exceedances,
        }


def landings_geojson(study: Study, rows: list[dict]) -> str:
    """The target and each landed drop's touchdown (with its index and miss) as GeoJSON."""
    import json

    from ramair.frames import ned_to_geodetic

    target = study.mission.target
    landed = [r for r in rows if r["status"] == "landed"]
    ned = np.array([[r["north_m"], r["east_m"], 0.0] for r in landed]).reshape(-1, 3)
    lat, lon, _ = ned_to_geodetic(ned, target)
    features = [
        {
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": [target.lon, target.lat]},
            "properties": {"name": "target"},
        }
    ]
    for r, la, lo in zip(landed, np.atleast_1d(lat), np.atleast_1d(lon), strict=True):
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [float(lo), float(la)]},
                "properties": {"name": "touchdown", "index": r["index"], "miss_m": r["miss_m"]},
            }
        )
    return json.dumps({"type": "FeatureCollection", "features": features}, indent=1)
