"""Frames: the body-to-NED rotation and the geodetic conversions."""

from __future__ import annotations

import numpy as np
import pytest

from ramair.environment import GeodeticPoint
from ramair.frames import body_to_ned, geodetic_to_ned, ned_to_geodetic


def test_body_to_ned_is_a_rotation_with_the_right_senses():
    rng = np.random.default_rng(0)
    angles = rng.uniform(-1.2, 1.2, (3, 20))
    r = body_to_ned(*angles)
    assert np.allclose(r @ np.swapaxes(r, -1, -2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(r), 1.0)
    # yaw 90°: body x (forward) points east; pitch up 10°: forward has an upward (−down) part
    assert body_to_ned(0.0, 0.0, np.pi / 2) @ [1, 0, 0] == pytest.approx([0, 1, 0], abs=1e-12)
    assert (body_to_ned(0.0, np.radians(10), 0.0) @ [1, 0, 0])[2] == pytest.approx(
        -np.sin(np.radians(10))
    )


def test_a_point_north_is_north():
    origin = GeodeticPoint(35.0, -97.0, 300.0)
    lat, lon, alt = ned_to_geodetic([1000.0, 0.0, 0.0], origin)
    assert lat > 35.0 and lon == pytest.approx(-97.0, abs=1e-9)
    assert geodetic_to_ned(lat, lon, alt, origin) == pytest.approx([1000.0, 0.0, 0.0], abs=1e-6)
