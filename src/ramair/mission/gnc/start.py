"""The guidance state of a drop at release, for any plant and any law."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.dynamics.eom import S6
from ramair.mission.gnc.estimator import start_estimator
from ramair.mission.gnc.layout import GP, GS, HOMING, UNGUIDED


@njit(cache=True)
def start_guidance(x, gp, gs):  # pragma: no cover - compiled
    """The guidance state of a drop starting at dynamics state x (`start_guidance_at` its
    position)."""
    start_guidance_at(x[S6.X], x[S6.Y], -x[S6.Z], gp, gs)


@njit(cache=True)
def start_guidance_at(n, e, h, gp, gs):  # pragma: no cover - compiled
    """The guidance state of a drop starting at (n, e) (m from the target) and altitude h
    (m MSL): HOMING (UNGUIDED when no guidance flies), the final leg's direction along the
    line from the start to the target (a law aims it into the wind once it knows one),
    and the wind estimator at its prior."""
    for i in range(gs.size):
        gs[i] = 0.0
    gs[GS.PHASE] = HOMING if gp[GP.GUIDED] != 0.0 else UNGUIDED
    gs[GS.SIDE] = 1.0
    d = np.hypot(n, e)
    if d > 1.0:
        gs[GS.FINAL_N], gs[GS.FINAL_E] = -n / d, -e / d
    else:
        gs[GS.FINAL_N], gs[GS.FINAL_E] = 1.0, 0.0
    start_estimator(h, gp, gs)


keep_cache_current(globals())
