"""`none`: hands off — no navigation, no guidance; the brakes stay where they were set at
release (an unguided drop)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.layout import Layout
from ramair.mission.gnc.laws import GuidanceLaw
from ramair.mission.gnc.layout import GS, UNGUIDED

PARAMS = Layout("none law params", ())


def parameters(settings, context) -> np.ndarray:
    """No parameters of its own (a vector of one, unread: the kernels take a row)."""
    return np.zeros(1)


@njit(cache=True)
def steer(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    """Hands off: the brakes stay where they are."""
    gs[GS.PHASE] = UNGUIDED


def _entry(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    steer(nav, dt_control, wind_n, wind_e, lp, gp, gs)


LAW = GuidanceLaw("none", "unguided: the brakes held", PARAMS, parameters, steer, _entry, False)

keep_cache_current(globals())
