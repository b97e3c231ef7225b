"""Throughput of a Monte Carlo study.
Run: python benchmarks/bench_montecarlo.py [N] [--dask] [--reduced]

The standard system from 25,000 ft over the shipped sounding (examples/missions/
standard-25000ft.toml), N drops with the default [dispersion] — release point, forecast
error, light Dryden turbulence, mass, rigging, aerodynamic factors — flown by
`ramair.mission.montecarlo.run` on the local cores into a temporary file; beside it the same
study's setup (the release plan, the model and its guidance) and the per-drop models
(`varied`, on the nominal model's canopy tables). With --dask, the same study on a Dask
LocalCluster of one worker process and then of two (a numba thread each): the speed-up.
With --reduced, the same N drops in the 6-DOF and in the reduced-order plant: their CEP50s
and the plant's speed-up.
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

from ramair.mission import load_mission
from ramair.mission import montecarlo as mc

MISSION = Path(__file__).resolve().parents[1] / "examples" / "missions" / "standard-25000ft.toml"


def main(n: int = 1000) -> None:
    mission = load_mission(MISSION)
    t0 = time.perf_counter()
    study = mc.Study.of(mission, seed=1)
    setup = time.perf_counter() - t0
    base = study.release.model
    t0 = time.perf_counter()
    for k in range(50):
        base.varied(payload_mass=base.system.payload.mass * (1 + 1e-3 * k))
    varied = (time.perf_counter() - t0) / 50
    study.fly([0, 1])  # compile or load
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        rows = mc.run(study, n, Path(tmp) / "rows.csv")
        flown = time.perf_counter() - t0
    acc = mc.Accuracy.of(rows)
    print(f"setup {setup:.2f} s; a varied model {varied * 1e3:.1f} ms")
    print(
        f"{n} drops in {flown:.1f} s = {n / flown * 60:,.0f} drops a minute; "
        f"CEP50 {acc.cep50:.0f} m, CEP90 {acc.cep90:.0f} m, within 100 m {acc.within_100m:.0%}"
    )


def plants(n: int) -> None:
    """The same study flown in the 6-DOF and in the reduced-order plant."""
    mission = load_mission(MISSION)
    times, accuracy = {}, {}
    for plant in ("reduced", "6dof"):  # the reduced first: flown after 1,000 6-DOF drops in
        # the same process it has run up to 9× slower (not understood yet)
        t0 = time.perf_counter()
        study = mc.Study.of(mission, seed=1, plant=plant)
        setup = time.perf_counter() - t0
        study.fly([0, 1])  # compile or load
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            rows = mc.run(study, n, Path(tmp) / "rows.csv")
            times[plant] = time.perf_counter() - t0
        accuracy[plant] = a = mc.Accuracy.of(rows)
        print(
            f"{plant}: setup {setup:.1f} s; {n} drops in {times[plant]:.2f} s "
            f"({times[plant] / n * 1e3:.2f} ms a drop); CEP50 {a.cep50:.1f} m "
            f"({a.cep50_interval[0]:.1f}–{a.cep50_interval[1]:.1f}), mean point of impact "
            f"{math.hypot(a.mpi_north, a.mpi_east):.0f} m off, within 100 m {a.within_100m:.0%}"
        )
    ratio = accuracy["reduced"].cep50 / accuracy["6dof"].cep50 - 1.0
    print(f"reduced: {times['6dof'] / times['reduced']:.1f}x as fast; CEP50 {ratio:+.0%}")


def on_clusters(n: int) -> None:
    """The study on LocalClusters of one and two worker processes."""
    from dask.distributed import Client, LocalCluster

    study = mc.Study.of(load_mission(MISSION), seed=1)
    times = {}
    for workers in (1, 2):
        with (
            LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
            ) as cluster,
            Client(cluster, set_as_default=False) as client,
            tempfile.TemporaryDirectory() as tmp,
        ):
            mc.run(study, 2 * workers, Path(tmp) / "warm.csv", client=client)  # load kernels
            t0 = time.perf_counter()
            mc.run(study, n, Path(tmp) / "rows.csv", client=client)
            times[workers] = time.perf_counter() - t0
        print(f"{workers} worker(s): {n} drops in {times[workers]:.1f} s")
    print(f"speed-up with two workers: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    count = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 1000
    if "--dask" in sys.argv:
        on_clusters(count)
    elif "--reduced" in sys.argv:
        plants(count)
    else:
        main(count)
