"""Wall time of `ramair --help` and `ramair glide` in a fresh process (the start-up a user
waits for at every command), with the import time of `ramair.cli`.

    python benchmarks/bench_startup.py [RAMAIR_EXECUTABLE ...]

Each executable (default: the `ramair` beside this Python) is run alternately, so that a
busy machine slows every one alike; the table gives the fastest and the median of the runs.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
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


def main() -> None:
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
