"""What the guidance knows of its canopy's glide: the trimmed glides tabulated at symmetric
brakes (GP.GLIDE_U, GP.GLIDE_W, from §6's trim near the ground), their true airspeed aloft
(GP.AIR_RATIO) — tables the guidance was given, not the plant it flies."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.mission.gnc.layout import AIR_POINTS, AIR_STEP, GLIDE_POINTS, GP


@njit(cache=True, inline="always")
def wrap(a):  # pragma: no cover - compiled
    """An angle (rad) in (−π, π]."""
    return (a + np.pi) % (2.0 * np.pi) - np.pi


@njit(cache=True, inline="always")
def glide_height(gp, k, head_wind, distance):  # pragma: no cover - compiled
    """Height (m) the glide at tabulated brake k loses over `distance` (m) into a head wind
    (m/s)."""
    ground = max(gp[GP.GLIDE_U + k] - head_wind, 0.5)
    return gp[GP.GLIDE_W + k] * distance / ground


@njit(cache=True)
def glide_brake(gp, head_wind, distance, height):  # pragma: no cover - compiled
    """The symmetric deflection (rad) whose glide into the head wind (m/s) spends `height`
    (m) over `distance` (m): linear between the tabulated brakes, 0 when even the unbraked
    glide falls short, the largest when even it is too shallow."""
    if height <= 0.0:
        return 0.0
    previous = glide_height(gp, 0, head_wind, distance)
    if previous >= height:
        return 0.0
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    for k in range(1, GLIDE_POINTS):
        needed = glide_height(gp, k, head_wind, distance)
        if needed >= height:
            return step * (k - 1 + (height - previous) / (needed - previous))
        previous = needed
    return gp[GP.GLIDE_BRAKE]


@njit(cache=True)
def glide_speed2(gp, brake):  # pragma: no cover - compiled
    """The square of the glide's airspeed (m²/s²) at symmetric deflection `brake` (rad),
    linear between the tabulated brakes."""
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    if step <= 0.0:
        return gp[GP.GLIDE_U] ** 2 + gp[GP.GLIDE_W] ** 2
    f = min(max(brake / step, 0.0), GLIDE_POINTS - 1.0)
    k = min(int(f), GLIDE_POINTS - 2)
    f -= k
    u = (1.0 - f) * gp[GP.GLIDE_U + k] + f * gp[GP.GLIDE_U + k + 1]
    w = (1.0 - f) * gp[GP.GLIDE_W + k] + f * gp[GP.GLIDE_W + k + 1]
    return u * u + w * w


@njit(cache=True, inline="always")
def air_ratio(gp, altitude):  # pragma: no cover - compiled
    """The glide's true airspeed at `altitude` (m MSL) over its airspeed near the ground
    (AIR_RATIO, linear between the tabulated altitudes; 1 where it is not tabulated)."""
    if gp[GP.AIR_RATIO] <= 0.0:
        return 1.0
    f = min(max((altitude - gp[GP.GROUND]) / AIR_STEP, 0.0), AIR_POINTS - 1.0)
    k = min(int(f), AIR_POINTS - 2)
    f -= k
    return (1.0 - f) * gp[GP.AIR_RATIO + k] + f * gp[GP.AIR_RATIO + k + 1]


@njit(cache=True, inline="always")
def glide_airspeed(gp, brake, altitude):  # pragma: no cover - compiled
    """The horizontal airspeed (m/s) the glide table gives at symmetric deflection `brake`
    (rad; linear between its brakes) at `altitude` (m MSL): GLIDE_U times AIR_RATIO."""
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    if step <= 0.0:
        u = gp[GP.GLIDE_U]
    else:
        f = min(max(brake / step, 0.0), GLIDE_POINTS - 1.0)
        k = min(int(f), GLIDE_POINTS - 2)
        f -= k
        u = (1.0 - f) * gp[GP.GLIDE_U + k] + f * gp[GP.GLIDE_U + k + 1]
    return u * air_ratio(gp, altitude)


keep_cache_current(globals())
