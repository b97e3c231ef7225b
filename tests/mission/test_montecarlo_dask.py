"""Monte Carlo studies on a Dask cluster (`montecarlo.run(..., client=...)`): a LocalCluster
of two worker processes gives the same rows as the local cores, to the last bit; a worker
killed mid-study costs no sample (the scheduler runs its chunk again elsewhere).

"The local cores" are flown in a fresh process, as a user's second run is: a kernel numba
has just compiled in this process can differ from the same kernel loaded from its cache in
the tenth digit (measured: 1e-11 relative), and the workers load it from the cache."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from ramair.mission import load_mission
from ramair.mission import montecarlo as mc
from tests.conftest import run_cli
from tests.mission.test_montecarlo import MISSION

distributed = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def study():
    return mc.Study.of(load_mission(MISSION), seed=9)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster, set_as_default=False) as c:
        yield c
    cluster.close()


def _local_rows(n: int, path, chunk: int) -> list[dict]:
    """The study's rows flown on the local cores by a fresh process (cached kernels)."""
    code = (
        "import sys; from pathlib import Path; from ramair.mission import load_mission; "
        "from ramair.mission import montecarlo as mc; mc.CHUNK = int(sys.argv[3]); "
        "mc.run(mc.Study.of(load_mission(sys.argv[1]), seed=9), int(sys.argv[2]), "
        "Path(sys.argv[4]))"
    )
    subprocess.run(
        [sys.executable, "-c", code, str(MISSION), str(n), str(chunk), str(path)], check=True
    )
    study = mc.Study.of(load_mission(MISSION), seed=9)
    return sorted(mc.read_rows(path, study), key=lambda r: r["index"])


def test_a_cluster_flies_the_same_rows(study, client, tmp_path, monkeypatch):
    monkeypatch.setattr(mc, "CHUNK", 2)
    here = _local_rows(6, tmp_path / "here.csv", 2)
    there = mc.run(study, 6, tmp_path / "there.csv", client=client)
    assert there == here


def test_a_worker_killed_mid_study_costs_no_sample(study, client, tmp_path, monkeypatch):
    monkeypatch.setattr(mc, "CHUNK", 1)
    expected = mc.run(study, 6, tmp_path / "expected.csv", client=client)
    killed = []
    pids = client.run(os.getpid)  # the worker processes, by address

    def progress(rows):
        if rows and not killed:  # the first chunk is in: kill a worker while others fly
            worker = sorted(pids)[0]
            os.kill(pids[worker], signal.SIGKILL)
            killed.append(worker)

    path = tmp_path / "killed.csv"
    rows = mc.run(study, 6, path, progress=progress, client=client)
    assert killed
    assert rows == expected
    indices = [
        int(line.split(",")[0]) for line in path.read_text().splitlines()[len(study.header()) + 1 :]
    ]
    assert sorted(indices) == list(range(6))  # none lost, none twice


def test_ramair_montecarlo_on_a_scheduler(client, tmp_path):
    """`--scheduler ADDRESS` flies the study on that cluster: the same figures as the
    local cores; an address no scheduler answers is refused with one line, exit 2."""
    import json

    from tests.conftest import run_cli

    args = ["montecarlo", str(MISSION), "-n", "4", "--seed", "2", "--json"]
    here = subprocess.run(
        [sys.executable, "-m", "ramair", *args, "--out", str(tmp_path / "here")],
        capture_output=True,
        text=True,
        check=True,
    )
    there = run_cli(
        *args, "--out", str(tmp_path / "there"), "--scheduler", client.scheduler.address
    )
    assert there.exit_code == 0, there.output
    a, b = json.loads(here.stdout), json.loads(there.stdout)
    for key in ("cep50_m", "cep90_m", "within_100m", "touchdown_w_mean", "mpi_offset_m"):
        assert a[key] == b[key]
    bad = run_cli(*args, "--out", str(tmp_path / "bad"), "--scheduler", "nonsense://nowhere")
    assert bad.exit_code == 2
    assert bad.output.startswith("ramair: error: --scheduler") and "Traceback" not in bad.output
    assert not (tmp_path / "bad").exists()


@pytest.mark.parametrize("kind", ["silent port", "web address", "no host", "garbage"])
def test_a_scheduler_that_is_not_one_is_refused_in_one_line(tmp_path, kind):
    """`--scheduler` at a port that accepts and says nothing (a dashboard's), at an http://
    address, at a host that is not there, or at garbage: one line naming the option, exit
    2, within the handshake's time, and no client left to fail at exit."""
    import socket
    import threading
    import time

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    port = server.getsockname()[1]
    accepted = []
    threading.Thread(target=lambda: accepted.append(server.accept()), daemon=True).start()
    address = {
        "silent port": f"tcp://127.0.0.1:{port}",
        "web address": "http://localhost:8787",
        "no host": "tcp://127.0.0.1:1",
        "garbage": "garbage",
    }[kind]
    t0 = time.monotonic()
    result = run_cli(
        "montecarlo", MISSION, "-n", "2", "--out", tmp_path / "out", "--scheduler", address
    )
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ramair: error: --scheduler")
    assert time.monotonic() - t0 < 20.0
    assert not (tmp_path / "out").exists()
    server.close()
