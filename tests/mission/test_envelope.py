"""The brake envelope and the LAR: σ(n) against an independent integral, the calm-air circle,
braking that helps only downwind, and the LAR's boundary checked with `plan`."""

from __future__ import annotations

import math

import numpy as np
import pymap3d
import pytest
from ambiance import Atmosphere

from ramair.environment.wind import from_meteorological
from ramair.mission import load_mission, plan
from ramair.steady.trim import brake_sweep
from tests.mission.test_plan import TARGET, mission_file

TOP = 35000 * 0.3048 - 300.0
APPROACH = TARGET[2] + 100.0


def test_in_calm_air_the_envelope_is_the_best_glide_circle_and_the_lar_its_reflection(tmp_path):
    p = plan(load_mission(mission_file(tmp_path, **{})))
    env = p.envelope
    assert env.support == pytest.approx(p.footprint_radius, rel=1e-9)  # every direction
    assert np.max(env.gain) == pytest.approx(0.0, abs=1e-6)  # braking never beats L/D max
    text = (tmp_path / "mission.toml").read_text() + "[plan]\nlar_margin_m = 2000.0\n"
    (tmp_path / "mission.toml").write_text(text)
    q = plan(load_mission(tmp_path / "mission.toml"))
    n, e, _ = pymap3d.geodetic2ned(q.lar[:, 0], q.lar[:, 1], TARGET[2], *TARGET)
    # the plan's offsets lie on the tangent plane at the target; the ground beneath a point x
    # away is nearer by about x³/(2R²) (0.28 m at 28 km)
    x = q.footprint_radius - 2000.0
    assert np.hypot(n, e) == pytest.approx(x, abs=x**3 / (2 * 6.371e6**2) + 0.01)


def at(p, degrees: float) -> int:
    """The index of the envelope's direction `degrees` clockwise from north."""
    return int(np.argmin(np.abs(np.degrees(p.envelope.theta) - degrees)))


def _sheared(tmp_path):
    (tmp_path / "strong.csv").write_text(
        "altitude_m,speed_m_s,direction_from_deg\n0,40,270\n3000,60,270\n7000,60,270\n11000,60,270\n"
    )
    return plan(load_mission(mission_file(tmp_path, 'source = "profile"\nfile = "strong.csv"')))


def test_the_support_function_is_the_integral_of_the_best_brake(tmp_path):
    p = _sheared(tmp_path)
    sweep = brake_sweep(p.mission.system, np.linspace(0, p.mission.system.brakes.max, 19), 0.0)
    trims = [t for t in sweep.trims if t is not None and not t.stalled]
    h_knots = [0.0, 3000.0, 7000.0, 11000.0]
    wind = from_meteorological([40.0, 60.0, 60.0, 60.0], [270.0] * 4)

    def sigma(theta: float, brakes=True) -> float:
        n = np.array([math.cos(theta), math.sin(theta)])
        hs = np.linspace(TARGET[2], TOP, 4001)
        vn = np.array([np.interp(hs, h_knots, wind[:, k]) for k in (0, 1)]).T @ n
        s = np.sqrt(trims[0].density / Atmosphere(hs).density)
        chosen = trims if brakes else trims[:1]
        best = np.max([t.u / t.w + vn / (t.w * s) for t in chosen], axis=0)
        drift = vn / (trims[0].w * s)
        f = np.where(hs >= APPROACH, best, drift)
        return float(np.trapezoid(f, hs))

    for k in (at(p, 0), at(p, 45), at(p, 90), at(p, 180), at(p, 270)):
        assert p.envelope.support[k] == pytest.approx(sigma(p.envelope.theta[k]), rel=0.005)
    # braking reaches farther where the test's own integral says it does: downwind (east,
    # θ = 90°) in this strong west wind, and not upwind
    for k in (at(p, d) for d in (0, 45, 90, 135, 180, 225, 270, 315)):
        theta = p.envelope.theta[k]
        predicted = sigma(theta) - sigma(theta, brakes=False)
        assert p.envelope.gain[k] == pytest.approx(predicted, abs=0.005 * abs(sigma(theta)) + 1)
    gain = p.envelope.gain
    assert gain[at(p, 90)] > 100.0 and gain[at(p, 270)] == pytest.approx(0.0, abs=1e-6)
    assert not np.allclose(p.envelope.support - p.envelope.support.mean(), 0.0, atol=1.0)


def test_the_carp_is_inside_the_lar_and_a_point_1_km_outside_fails(tmp_path):
    p = _sheared(tmp_path)
    lar = np.array(pymap3d.geodetic2ned(p.lar[:, 0], p.lar[:, 1], TARGET[2], *TARGET)).T[:, :2]
    carp = np.array(pymap3d.geodetic2ned(p.carp.lat, p.carp.lon, TARGET[2], *TARGET))[:2]
    # inside a convex polygon listed in order: the same side of every edge
    edges = np.roll(lar, -1, axis=0) - lar
    cross = edges[:, 0] * (carp[1] - lar[:, 1]) - edges[:, 1] * (carp[0] - lar[:, 0])
    assert np.all(cross > 0) or np.all(cross < 0)
    for k in (at(p, d) for d in (0, 90, 180, 270)):  # 1 km out along the outward normal
        theta = p.envelope.theta[k]
        out = lar[k] - 1000.0 * np.array([math.cos(theta), math.sin(theta)])
        lat, lon, _ = pymap3d.ned2geodetic(out[0], out[1], 0.0, *TARGET)
        text = (
            (tmp_path / "mission.toml")
            .read_text()
            .replace("[release]\n", f"[release]\nlat = {float(lat)!r}\nlon = {float(lon)!r}\n")
        )
        (tmp_path / "outside.toml").write_text(text)
        assert not plan(load_mission(tmp_path / "outside.toml")).reachable


def test_where_braking_extends_and_where_held_brakes_shorten_the_reach(tmp_path):
    # calm air: braking never extends; held on, it shortens every direction by the L/D lost
    p = plan(load_mission(mission_file(tmp_path)))
    env = p.envelope
    assert env.extends() == []
    (shortens,) = env.shortens()
    assert (shortens.start_deg, shortens.end_deg) == (0.0, 360.0)
    sweep = brake_sweep(p.mission.system, [0.0, env.held_brake], 0.0)
    zero, held = sweep.trims
    expected = (zero.u / zero.w - held.u / held.w) * (TOP - APPROACH)
    assert -env.held_change == pytest.approx(expected, rel=1e-6)
    assert shortens.largest_m == pytest.approx(expected, rel=1e-6)
    # the strong west wind: braking extends the reach downwind only, as the test's own
    # integral predicts; held on, the brakes shorten it upwind
    q = _sheared(tmp_path)
    (ext,) = q.envelope.extends()
    assert ext.start_deg < 90.0 < ext.end_deg and ext.largest_m == pytest.approx(
        float(np.max(q.envelope.gain))
    )
    assert ext.at_deg == pytest.approx(90.0, abs=2.0)
    assert all(not (s.start_deg <= 90.0 <= s.end_deg) for s in q.envelope.shortens())
    assert q.envelope.held_change[at(q, 270)] < -1000.0
    d = q.to_dict()["brake_envelope"]
    assert d["extends"][0]["at_deg"] == ext.at_deg and d["held_brake_deg"] == pytest.approx(
        math.degrees(q.envelope.held_brake)
    )
    lines = q.brake_summary()
    assert lines[0].startswith("braking extends the reach: ") and "towards 90°" in lines[0]


def test_the_margin_of_a_grid_of_release_points_agrees_with_the_lar(tmp_path):
    # calm air: the margin of a release point r is R − |r|, brakes or not
    p = plan(load_mission(mission_file(tmp_path)))
    north, east = np.meshgrid(np.linspace(-40e3, 40e3, 100), np.linspace(-40e3, 40e3, 100))
    m = p.margins(north, east)
    assert m.shape == (100, 100)
    # the envelope's 180 directions are 2° apart: the nearest is within 1° of a point's own
    # bearing, which understates r·n by at most |r|·(1 − cos 1°)
    r = np.hypot(north, east)
    expected = p.footprint_radius - r
    assert np.all(m >= expected - 1e-6)
    assert np.all(m <= expected + r * (1 - math.cos(math.pi / 180)) + 1e-6)
    # in the strong wind: the LAR's own vertices have the LAR margin, the CARP more, and a
    # point 1 km outside the boundary less than zero
    q = _sheared(tmp_path)
    n, e, _ = pymap3d.geodetic2ned(q.lar[:, 0], q.lar[:, 1], TARGET[2], *TARGET)
    on = q.margins(n, e)
    assert np.median(on) == pytest.approx(q.mission.lar_margin, abs=5.0)
    # braking can only add (the envelope's coarser 241-height integral differs by < 1 m)
    assert float(q.margins(*q.release_ned[:2])) >= q.margin - 1.0
