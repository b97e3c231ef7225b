"""Hypothesis profiles for the CLI fuzz suite.

RAMAIR_FUZZ_PROFILE selects one:

- ``ci`` (default): a few examples per test, derandomised so every run tries the same
  inputs; the whole of tests/fuzz stays within about a minute on two cores.
- ``large``: up to 500 examples per test, random, for a long hunt.

    RAMAIR_FUZZ_PROFILE=large .venv/bin/python -m pytest -q tests/fuzz
"""

from __future__ import annotations

import os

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
