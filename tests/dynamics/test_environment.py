"""The dynamics in a flight environment: its density and its ground."""

from __future__ import annotations

import numpy as np
import pytest

from ramair.dynamics.eom import PA
from ramair.dynamics.model import DynamicsModel
from ramair.dynamics.scenario import load_scenario, run_scenario
from ramair.environment import Environment
from ramair.environment.atmosphere import StandardAtmosphere, density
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
    h = np.arange(hot.rho_table.size) * 10.0 - 500.0  # the model's table: −500 m by 10 m
    assert hot.rho_table == pytest.approx(air.density(h), rel=1e-12)
    assert isa.rho_table == pytest.approx(density(h), rel=1e-12)
    assert hot.params[PA.RHO_REF] == pytest.approx(air.density(400.0), rel=1e-12)


def test_a_raised_ground_ends_the_run_there(tmp_path):
    path = tmp_path / "low.toml"
    path.write_text(
        f'system = "{SMALL}"\naltitude = 400.0\nground_elevation_m = 380.0\nduration = 30.0\n'
    )
    history = run_scenario(load_scenario(path))
    assert history.reason() == "payload reached the ground"
    # the payload hangs about R = 5.7 m under the canopy and sinks at 3.6 m/s
    assert 3.0 < history.stopped_at[0] < 6.0
