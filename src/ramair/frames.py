"""Frames: local north-east-down (NED) ↔ geodetic (WGS-84, through pymap3d), and the
body-to-earth rotation.

NED axes start at an origin (latitude, longitude, altitude MSL); headings are true.
"""

from __future__ import annotations

import numpy as np


def geodetic_to_ned(lat, lon, altitude, origin) -> np.ndarray:
    """NED offsets (…, 3) in m of points (lat, lon deg; altitude m) from `origin`
    (a GeodeticPoint)."""
    import pymap3d

    n, e, d = pymap3d.geodetic2ned(lat, lon, altitude, origin.lat, origin.lon, origin.altitude)
    return np.stack(np.broadcast_arrays(n, e, d), axis=-1).astype(float)


def ned_to_geodetic(ned, origin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Latitude, longitude (deg) and altitude (m) of NED offsets (…, 3) from `origin`."""
    import pymap3d

    ned = np.asarray(ned, dtype=float)
    lat, lon, alt = pymap3d.ned2geodetic(
        ned[..., 0], ned[..., 1], ned[..., 2], origin.lat, origin.lon, origin.altitude
    )
    return np.asarray(lat), np.asarray(lon), np.asarray(alt)


def body_to_ned(roll, pitch, yaw) -> np.ndarray:
    """The rotation (…, 3, 3) from body axes (x forward, y right, z down) to NED for the
    Euler angles roll φ, pitch θ, yaw ψ (rad; the 3-2-1 sequence)."""
    cf, sf = np.cos(roll), np.sin(roll)
    ct, st = np.cos(pitch), np.sin(pitch)
    cp, sp = np.cos(yaw), np.sin(yaw)
    return np.stack(
        [
            np.stack([ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp], axis=-1),
            np.stack([ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp], axis=-1),
            np.stack([-st, sf * ct, cf * ct], axis=-1),
        ],
        axis=-2,
    )
