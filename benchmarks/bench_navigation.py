"""Accuracy of the standard study with the navigation a canopy has, beside the oracle's.
Run: python benchmarks/bench_navigation.py [N] [MISSION]

The standard system from 25,000 ft over the shipped sounding (examples/missions/
standard-25000ft.toml; or MISSION), N drops (default 1,000) of seed 1 with the default
[dispersion], flown twice in the 6-DOF: with `[navigation] source = "gps"` (GNSS fixes and
the onboard wind estimator: the default) and with `source = "true"` (the oracle: the true
state and the true wind at the canopy). Prints each one's CEP50, CEP90, fraction within
100 m, landing into the wind, the worst miss and the drops beyond 1 km, and the flying time.
"""

from __future__ import annotations

import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ramair.mission import load_mission
from ramair.mission import montecarlo as mc

MISSION = Path(__file__).resolve().parents[1] / "examples" / "missions" / "standard-25000ft.toml"


def study(mission, navigation: str, n: int) -> dict:
    mission = replace(mission, guidance=replace(mission.guidance, navigation=navigation))
    s = mc.Study.of(mission, seed=1)
    s.fly([0, 1])  # compile or load
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        rows = mc.run(s, n, Path(tmp) / "rows.csv")
        flown = time.perf_counter() - t0
    a = mc.Accuracy.of(rows)
    miss = np.array([r["miss_m"] for r in rows if r["status"] == "landed"])
    return {
        "navigation": navigation,
        "CEP50 m": f"{a.cep50:.1f} ({a.cep50_interval[0]:.1f}–{a.cep50_interval[1]:.1f})",
        "CEP90 m": f"{a.cep90:.1f}",
        "within 100 m": f"{a.within_100m:.1%}",
        "into the wind": f"{a.into_wind:.1%}",
        "worst m": f"{miss.max():.0f}" if miss.size else "—",
        "beyond 1 km": int(np.sum(miss > 1000.0)) + (len(rows) - miss.size),
        "not landed": len(rows) - miss.size,
        "spiral": a.spiral_exceedances,
        "time s": f"{flown:.1f}",
    }


def main(n: int, path: Path) -> None:
    mission = load_mission(path)
    results = [study(mission, nav, n) for nav in ("gps", "true")]
    for key in results[0]:
        print(f"{key:>14}: " + "   ".join(f"{r[key]!s:>22}" for r in results))


if __name__ == "__main__":
    args = [a for a in sys.argv[1:]]
    count = int(args[0]) if args and args[0].isdigit() else 1000
    where = Path(args[1]) if len(args) > 1 else MISSION
    main(count, where)
