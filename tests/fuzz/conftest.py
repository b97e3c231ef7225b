"""Hypothesis profiles for the CLI fuzz suite.

RAMAIR_FUZZ_PROFILE selects one:

- ``ci`` (default): a few examples per test, derandomised so every run tries the same
  inputs; the whole of tests/fuzz stays within about a minute on two cores.
- ``large``: up to 500 examples per test, random, for a long hunt.

    RAMAIR_FUZZ_PROFILE=large .venv/bin/python -m pytest -q tests/fuzz
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, Phase, settings

PROFILE_ENV = "RAMAIR_FUZZ_PROFILE"

_QUIET = [
    HealthCheck.too_slow,
    HealthCheck.function_scoped_fixture,
    HealthCheck.filter_too_much,
]

# No explain phase: it re-runs failing examples under a tracer, which takes minutes here.
_PHASES = [Phase.explicit, Phase.reuse, Phase.generate, Phase.target, Phase.shrink]

settings.register_profile(
    "ci",
    max_examples=20,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=_QUIET,
    phases=_PHASES,
)
settings.register_profile(
    "large",
    max_examples=500,
    deadline=None,
    database=None,
    print_blob=True,
    suppress_health_check=_QUIET,
    phases=_PHASES,
)
settings.load_profile(os.environ.get(PROFILE_ENV, "ci"))


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels():
    """Compile (or load from numba's cache) the batch kernels once, before the timed calls:
    the call limit is for inputs too large to be run, not for a cold compile of the guided
    kernel (about a minute on two cores)."""
    import math

    from ramair.dynamics.integrate import simulate
    from ramair.dynamics.protocol import build_model
    from ramair.environment import Environment
    from ramair.environment.turbulence import Dryden
    from ramair.mission.flight import fly, guidance_params
    from ramair.mission.settings import GuidanceSettings
    from ramair.system import load_system
    from tests.fuzz.contract import EXAMPLES

    system = load_system(EXAMPLES / "small-36m2.toml")
    model = build_model(system, "6dof", 1000.0, environment=Environment(ground=0.0))
    x0, _ = model.equilibrium(0.0, 1000.0, heading=math.pi)
    simulate(model, x0, 0.1)
    gp = guidance_params(model, GuidanceSettings(), 0.0)
    fly(model, x0, gp, duration=0.1, turbulence=Dryden("light"))
