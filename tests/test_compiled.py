"""numba's cache keyed by every source of compiled code (`ramair.compiled`)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ramair.compiled import SOURCES, depends_on

SRC = Path(__file__).resolve().parents[1] / "src"

PROBE = """
import numpy as np
from ramair.dynamics.stepping import wind_at
gust = np.array([[1.0, 0.0, 10.0, 0.0, 4.0, 0.0, 0.0]])  # kind 1, 10 s, 4 m/s north
v, g, r = np.zeros(3), np.zeros(3), np.zeros(3)
wind_at(2.5, 100.0, gust, np.array([0.0, 1.0]), np.zeros((2, 3)), v, g, r)
print(repr(float(v[0])))
"""


def _probe(root: Path) -> float:
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        capture_output=True,
        text=True,
        cwd=root,
        env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin", "HOME": str(root)},
        check=True,
    )
    return float(out.stdout.strip())


def test_editing_a_module_recompiles_the_kernels_of_another(tmp_path):
    """The dynamics' compiled wind (stepping.py) bakes in the gust kinds of wind.py. Edit
    only wind.py — swap the kinds — and the cached kernel of stepping.py must not be reused."""
    shutil.copytree(SRC / "ramair", tmp_path / "ramair", ignore=shutil.ignore_patterns("*.nb?"))
    before = _probe(tmp_path)  # compiles and caches eom's kernels
    again = _probe(tmp_path)  # from the cache
    assert before == again == pytest.approx(2.0)  # 1-cosine at a quarter of 10 s: 4·½(1 − cos π/2)
    wind = tmp_path / "ramair" / "environment" / "wind.py"
    text = wind.read_text()
    assert "GUST_STEP, GUST_ONE_MINUS_COSINE = 0, 1" in text
    wind.write_text(
        text.replace(
            "GUST_STEP, GUST_ONE_MINUS_COSINE = 0, 1", "GUST_STEP, GUST_ONE_MINUS_COSINE = 1, 0"
        )
    )
    assert list((tmp_path / "ramair" / "dynamics" / "__pycache__").glob("stepping.*.nbi"))
    after = _probe(tmp_path)  # kind 1 is now a step: the full 4 m/s
    assert after == pytest.approx(4.0)


def test_every_module_with_cached_kernels_is_a_source():
    compiled = {
        "ramair." + ".".join(p.relative_to(SRC / "ramair").with_suffix("").parts)
        for p in (SRC / "ramair").rglob("*.py")
        if re.search(r"@(njit|cfunc)\([^)]*cache=True", p.read_text())
    }
    assert compiled <= set(SOURCES), compiled - set(SOURCES)
    for name in compiled:
        path = SRC / Path(*name.split(".")).with_suffix(".py")
        assert "keep_cache_current(globals())" in path.read_text(), name


def test_a_law_is_compiled_apart_from_the_flight_kernels():
    """The flight kernels take the law at run time: an edit to a law recompiles that law
    alone, an edit to the controller every law and the kernels that fly them, an edit to
    the dynamics the kernels but no law."""
    laws = [f"ramair.mission.gnc.laws.{name}" for name in ("phased", "homing", "none")]
    for kernel in ("ramair.mission.flight", "ramair.mission.reduced"):
        assert not set(laws) & set(depends_on(kernel)), kernel
        assert "ramair.mission.gnc.estimator" in depends_on(kernel)
    assert "ramair.mission.gnc.control" in depends_on("ramair.mission.gnc.laws.phased")
    assert "ramair.dynamics.eom" in depends_on("ramair.mission.flight")
    assert "ramair.dynamics.eom" not in depends_on("ramair.mission.gnc.laws.phased")
    assert "ramair.environment.wind" in depends_on("ramair.dynamics.stepping")


def test_the_compile_notice_speaks_only_while_numba_compiles():
    """One line on stderr once numba's compiler lock has been held for `after` s (the lock
    numba holds while it compiles), and nothing for a body that compiles nothing."""
    import io
    import time

    from numba.core.compiler_lock import global_compiler_lock

    from ramair.compiled import compile_notice

    quiet = io.StringIO()
    with compile_notice(after=0.2, stream=quiet, poll=0.02):
        time.sleep(0.5)
    assert quiet.getvalue() == ""
    told = io.StringIO()
    with compile_notice(after=0.2, stream=told, poll=0.02), global_compiler_lock:
        time.sleep(0.6)
    lines = told.getvalue().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("ramair: compiling the flight kernels once")
    assert "ramair warm-up" in lines[0]


def test_only_the_batch_kernels_inline_the_per_drop_bodies():
    """numba's inline cost model inlines into the parallel batch kernels alone; any other
    caller (a serial kernel, an equilibrium solve) calls the body."""
    from types import SimpleNamespace

    from ramair.compiled import BATCH_KERNELS, into_batch_kernels

    def caller(name):
        return SimpleNamespace(func_id=SimpleNamespace(func_name=name))

    assert {"_run_guided", "_run_batch", "_batch_derivative"} <= BATCH_KERNELS
    for name in BATCH_KERNELS:
        assert into_batch_kernels(None, caller(name), None)
    for name in ("run_serial", "run_batch", "run_guided", "_fly_one", "step_one", "derivative"):
        assert not into_batch_kernels(None, caller(name), None)
