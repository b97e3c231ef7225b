"""Wall time of `ramair --help` and `ramair glide` in a fresh process (the start-up a user
waits for at every command), with the import time of `ramair.cli`; and, with --compile,
what compiling costs: a cold first `ramair fly` (an empty numba cache), the same flight
once cached, the flight after an edit to one guidance law, and a cold `ramair warm-up`.

    python benchmarks/bench_startup.py [RAMAIR_EXECUTABLE ...]
    python benchmarks/bench_startup.py --compile

Each executable (default: the `ramair` beside this Python) is run alternately, so that a
busy machine slows every one alike; the table gives the fastest and the median of the runs.
The compile figures run on a copy of the source tree (so that the edit touches nothing
here) with its own cache folder, and print the machine reference beside them.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = 15
COMMANDS = {
    "ramair --help": ["--help"],
    "ramair glide examples/standard-300m2.toml": [
        "glide",
        str(ROOT / "examples/standard-300m2.toml"),
    ],
}


def wall(executable: str, args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run([executable, *args], capture_output=True, check=True)
    return time.perf_counter() - start


MISSION = ROOT / "examples/missions/small-guided-light-wind.toml"


def _ramair(tree: Path, cache: Path, *args: str) -> float:
    """Wall time (s) of `ramair ARGS` run from the source tree `tree`, numba's cache in
    `cache`."""
    env = {
        **os.environ,
        "PYTHONPATH": str(tree),
        "NUMBA_CACHE_DIR": str(cache),
    }
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", "from ramair.cli import main; main()", *args],
        capture_output=True,
        check=True,
        env=env,
        cwd=tree,
    )
    return time.perf_counter() - start


def compile_times() -> None:
    """The compile figures (s) on a copy of src/ with an empty cache of its own."""
    from bench_dynamics import machine_reference

    with tempfile.TemporaryDirectory() as folder:
        tree, cache = Path(folder) / "src", Path(folder) / "cache"
        shutil.copytree(ROOT / "src", tree, ignore=shutil.ignore_patterns("*.nb?", "__pycache__"))
        out = Path(folder) / "out"
        fly = ("fly", str(MISSION), "--out", str(out), "--json")
        cold = _ramair(tree, cache, *fly)
        warm = _ramair(tree, cache, *fly)
        law = tree / "ramair/mission/gnc/laws/phased.py"
        law.write_text(law.read_text() + "\n# an edit to one law\n")
        edited = _ramair(tree, cache, *fly)
        shutil.rmtree(cache)
        warm_up = _ramair(tree, cache, "warm-up", "--examples", str(ROOT / "examples"))
        after = _ramair(tree, cache, *fly)
    print(f"machine reference: {machine_reference():.0f} ns a point (140 on a quiet day)")
    print(f"cold first ramair fly (empty cache)        {cold:7.1f} s")
    print(f"the same, cached                           {warm:7.1f} s")
    print(f"after an edit to one law (phased.py)       {edited:7.1f} s")
    print(f"cold ramair warm-up                        {warm_up:7.1f} s")
    print(f"ramair fly after the warm-up               {after:7.1f} s")


def main() -> None:
    if sys.argv[1:] == ["--compile"]:
        compile_times()
        return
    executables = sys.argv[1:] or [str(Path(sys.executable).with_name("ramair"))]
    times = {(e, c): [] for e in executables for c in COMMANDS}
    for _ in range(RUNS):
        for command, args in COMMANDS.items():
            for e in executables:
                times[(e, command)].append(wall(e, args))
    print(f"{'executable':<40} {'command':<45} {'fastest':>8} {'median':>8}")
    for (e, command), ts in times.items():
        print(f"{e:<40} {command:<45} {min(ts):8.3f} {statistics.median(ts):8.3f}")


if __name__ == "__main__":
    main()
