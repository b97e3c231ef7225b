"""Speed of release planning (§1). Run: python benchmarks/bench_mission.py"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np
from _timing import median_time

from ramair.mission import load_mission, plan
from ramair.wind import read_wyoming

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    sounding = EXAMPLES / "missions" / "norman-sounding.txt"
    t = median_time(lambda: read_wyoming(sounding))
    print(f"reading the shipped sounding (21 levels): {t * 1e3:.2f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        h = np.linspace(0.0, 12_000.0, 100)
        rows = "".join(f"{a:.1f},{5 + 40 * a / 12000:.2f},{200 + 70 * a / 12000:.1f}\n" for a in h)
        (folder / "wind.csv").write_text("altitude_m,speed_m_s,direction_from_deg\n" + rows)
        text = (EXAMPLES / "missions" / "standard-35000ft-20km.toml").read_text()
        text = text.replace(
            'system = "../standard-300m2.toml"', f'system = "{EXAMPLES / "standard-300m2.toml"}"'
        )
        text = text.replace('source = "none"', 'source = "profile"\nfile = "wind.csv"')
        (folder / "m.toml").write_text(text)
        mission = load_mission(folder / "m.toml")
        t = median_time(lambda: plan(mission))
        print(f"a plan from 35,000 ft with a 100-level profile: {t * 1e3:.1f} ms")
        t = median_time(lambda: plan(load_mission(folder / "m.toml")))
        print(f"… including reading the mission, system and profile files: {t * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
