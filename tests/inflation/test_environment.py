"""Openings in a flight environment: density altitude and height above the ground apart."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from ramair.environment import Environment
from ramair.environment.atmosphere import density
from ramair.errors import InputError
from ramair.inflation import Deployment, inflate
from ramair.system import load_system
from tests.conftest import example, run_cli

MC4 = example("mc4-370ft2")


@dataclass(frozen=True)
class Shifted:
    """ISA moved down by `offset` m: its density at h is ISA's at h + offset."""

    offset: float

    def density(self, altitude):
        return density(np.asarray(altitude, dtype=float) + self.offset)


def test_an_opening_at_sea_level_density_300_m_above_a_drop_zone_computes():
    system = load_system(MC4)
    low = inflate(system, Deployment(72.0, 0.0), environment=Environment(ground=-300.0))
    # the same air column moved up 300 m: identical opening, altitudes 300 m higher
    same = inflate(
        system, Deployment(72.0, 300.0), environment=Environment(atmosphere=Shifted(-300.0))
    )
    assert low.peak.force_N == pytest.approx(same.peak.force_N, rel=1e-9)
    assert low.height_lost == pytest.approx(same.height_lost, rel=1e-9)
    assert low.history.altitude + 300.0 == pytest.approx(same.history.altitude, abs=1e-6)
    # sea-level density: the snatch drag is ½·ρ0·V²·C_F·S0 with ρ0 = 1.225
    s0 = system.canopy.area
    assert low.snatch_drag == pytest.approx(0.5 * 1.225 * 72.0**2 * s0, rel=1e-6)


def test_the_default_environment_gives_the_openings_it_gave_before():
    system = load_system(MC4)
    a = inflate(system, Deployment(72.0, 1000.0))
    b = inflate(system, Deployment(72.0, 1000.0), environment=Environment())
    assert a.to_dict() == b.to_dict()


def test_line_stretch_below_the_ground_is_refused():
    with pytest.raises(InputError, match="above the ground"):
        inflate(load_system(MC4), Deployment(72.0, 900.0), environment=Environment(ground=1000.0))
    result = run_cli("inflate", MC4, "--speed", "72", "--altitude", "0", "--ground", "-300")
    assert result.exit_code == 0, result.stderr
