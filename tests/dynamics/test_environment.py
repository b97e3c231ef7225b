"""The dynamics in a flight environment: its density and its ground."""

from __future__ import annotations

import pytest

from ramair.atmosphere import StandardAtmosphere, density
from ramair.dynamics.model import DynamicsModel
from ramair.dynamics.scenario import load_scenario, run_scenario
from ramair.environment import Environment
from ramair.system import load_system
from tests.conftest import example

SMALL = example("small-36m2")


def test_the_environment_sets_the_density():
    system = load_system(SMALL)
    isa = DynamicsModel.from_system(system, 400.0)
    hot = DynamicsModel.from_system(
        system, 400.0, environment=Environment(atmosphere=StandardAtmosphere(20.0))
    )
    air = StandardAtmosphere(20.0)
    assert hot.rho_table[0] / isa.rho_table[0] == pytest.approx(
        air.density(-500.0) / density(-500.0), rel=1e-9
    )
    assert air.density(400.0) / density(400.0) == pytest.approx(
        (273.15 + 15 - 0.0065 * 400) / (273.15 + 35 - 0.0065 * 400), rel=1e-4
    )


def test_a_raised_ground_ends_the_run_there(tmp_path):
    path = tmp_path / "low.toml"
    path.write_text(
        f'system = "{SMALL}"\naltitude = 400.0\nground_elevation_m = 380.0\nduration = 30.0\n'
    )
    history = run_scenario(load_scenario(path))
    assert history.reason() == "payload reached the ground"
    # the payload hangs about R = 5.7 m under the canopy and sinks at 3.6 m/s
    assert 3.0 < history.stopped_at[0] < 6.0
