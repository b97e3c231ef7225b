"""Counter-based random numbers for compiled kernels: the k-th number of a stream is a pure
function of (seed, k) — splitmix64 — so that every trajectory's noise is its own, whichever
thread flies it and in whatever order, and any trajectory can be flown again alone.

Streams: the navigation's GPS noise takes the drop's seed as it is; other consumers mix a
stream number into it (`stream_seed`), so that their numbers are independent of the GPS's.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import into_batch_kernels, keep_cache_current

#: Stream numbers mixed into a drop's seed by the consumers beside the navigation.
TURBULENCE_STREAM = 1


@njit(cache=True, inline="always")
def _mix(z):  # pragma: no cover - compiled
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def uniform(seed, k):  # pragma: no cover - compiled
    """A uniform number in (0, 1): splitmix64 of the seed and the counter k."""
    z = _mix(np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15) + np.uint64(k) + np.uint64(1))
    return (float(z >> np.uint64(11)) + 0.5) / 9007199254740992.0


@njit(cache=True, inline="always")
def normal(seed, k):  # pragma: no cover - compiled
    """A standard normal number (Box–Muller of the stream's uniforms 2k and 2k + 1)."""
    u1, u2 = uniform(seed, 2 * k), uniform(seed, 2 * k + 1)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


@njit(cache=True, inline=into_batch_kernels)
def normal_pair(seed, k):  # pragma: no cover - compiled
    """Two independent standard normal numbers from the uniforms `normal(seed, k)` takes:
    Box–Muller's cosine (which is `normal(seed, k)`) and its sine — half the logarithms
    and square roots a number."""
    u1, u2 = uniform(seed, 2 * k), uniform(seed, 2 * k + 1)
    r, angle = np.sqrt(-2.0 * np.log(u1)), 2.0 * np.pi * u2
    return r * np.cos(angle), r * np.sin(angle)


@njit(cache=True)
def stream_seed(seed, stream):  # pragma: no cover - compiled
    """The seed of stream `stream` of a drop seeded `seed` (a float or int < 2⁵³), itself
    below 2⁵³ so that it survives a float64 parameter vector."""
    z = _mix(np.uint64(seed) + np.uint64(stream) * np.uint64(0xD1B54A32D192ED03))
    return float(z >> np.uint64(11))


keep_cache_current(globals())
