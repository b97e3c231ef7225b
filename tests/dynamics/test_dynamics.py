"""6-DOF dynamics: equilibrium, conservation-style checks, convergence, batching, stops."""

from __future__ import annotations

import numpy as np
import pytest

from ramair.dynamics.apparent_mass import apparent_mass, arc_height
from ramair.dynamics.eom import S6
from ramair.dynamics.equilibrium import trimmed_state
from ramair.dynamics.history import columns, key_figures
from ramair.dynamics.inputs import ControlSchedule, Ramp
from ramair.dynamics.integrate import GROUND, RUNNING, TUMBLING, simulate
from ramair.dynamics.model import DynamicsModel
from ramair.dynamics.modes import modes
from ramair.environment.wind import Gust, WindProfile, from_meteorological
from ramair.steady.glide import glide
from ramair.system import load_system
from tests.conftest import EXAMPLES

FLARE = ControlSchedule((Ramp(3.0, 1.0, np.radians(90.0)),))


@pytest.fixture(scope="module")
def small_model(small):
    return DynamicsModel.from_system(small, 400.0)


def test_apparent_masses_and_arc(small):
    am = apparent_mass(small, 1.225)
    b, R = small.canopy.span, small.line_length
    assert arc_height(b, R) == pytest.approx(R * (1 - np.cos(b / (2 * R))))
    # Lissaman–Brown: the normal apparent mass dominates; all positive
    assert am.C > am.B > am.A > 0 and am.IA > am.IB > 0
    assert am.C == pytest.approx(
        0.785
        * 1.225
        * np.sqrt(1 + 2 * (am.arc_height / b) ** 2 * (1 - 0.18**2))
        * 2.5
        / 3.5
        * small.canopy.chord**2
        * b,
        rel=1e-12,
    )
    # scaled in density
    assert apparent_mass(small, 0.6).C == pytest.approx(am.C * 0.6 / 1.225, rel=1e-12)


def test_a_run_started_at_trim_stays_at_trim(small_model, small):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    h = simulate(small_model, x0, 60.0, 0.02)
    c = columns(h)
    assert h.status[0] == RUNNING
    # compare with the steady glide at the altitude reached (density changes on the way down)
    g = glide(small, alpha=np.radians(c["alpha_deg"][0]), altitude=c["canopy_h"])
    np.testing.assert_allclose(c["canopy_u"], g.u, rtol=1e-3)
    np.testing.assert_allclose(c["canopy_w"], g.w, rtol=1e-3)
    # α drifts by a few thousandths of a degree as the air thickens on the way down
    np.testing.assert_allclose(c["alpha_deg"], c["alpha_deg"][0], atol=0.01)


def test_halving_the_step_changes_the_flare_little(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    w = {}
    for dt in (0.02, 0.01):
        h = simulate(small_model, x0, 12.0, dt, controls=FLARE, record_every=1)
        w[dt] = key_figures(h).min_w
    assert w[0.01] == pytest.approx(w[0.02], rel=0.005)


def test_batch_equals_single_runs(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    schedules = [
        ControlSchedule(),
        FLARE,
        ControlSchedule((Ramp(2.0, 0.5, np.radians(30), "left"),)),
    ]
    batch = simulate(small_model, np.repeat(x0[None], 3, axis=0), 10.0, controls=schedules)
    for k, sch in enumerate(schedules):
        one = simulate(small_model, x0, 10.0, controls=sch)
        np.testing.assert_allclose(batch.states[k], one.states[0], rtol=1e-12, atol=1e-12)


def test_symmetric_inputs_stay_symmetric(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    h = simulate(small_model, x0, 20.0, controls=FLARE)
    c = columns(h)
    assert np.max(np.abs(c["phi_deg"])) < 1e-9 and np.max(np.abs(c["y"])) < 1e-9


def test_controller_reads_the_state(small_model):
    # a controller that holds the rate of descent near 3 m/s with symmetric brakes
    x0, _ = trimmed_state(small_model, 0.0, 400.0)

    def controller(t, states):
        th, u, w = states[:, S6.THETA], states[:, S6.U], states[:, S6.W]
        descent = -np.sin(th) * u + np.cos(th) * w
        cmd = np.clip((descent - 3.0) * 1.0, 0.0, np.pi / 2)
        return np.stack([cmd, cmd], axis=1)

    h = simulate(small_model, x0, 40.0, 0.02, controller=controller, control_period=0.2)
    c = columns(h)
    assert c["brake_left_deg"][-1] > 5.0
    assert c["w"][-1] == pytest.approx(3.0, abs=0.6)
    assert h.t.size == c["w"].size


def test_a_run_stops_on_the_ground_and_keeps_its_history(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 30.0)
    h = simulate(small_model, x0, 60.0)
    assert h.status[0] == GROUND and "ground" in h.reason()
    assert 5.0 < h.stopped_at[0] < 10.0
    c = columns(h)
    assert np.all(np.isfinite(c["h"])) and c["h"][h.valid[0]][-1] < 0.5


def test_a_tumbling_run_stops_with_its_reason(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    x0[4] += np.radians(95.0)  # pitched far beyond anything flyable
    h = simulate(small_model, x0, 5.0)
    assert h.status[0] == TUMBLING and "tumbled" in h.reason()


def test_uniform_wind_carries_the_glide(small_model):
    w = from_meteorological(5.0, 180.0)  # from the south: air moves north
    np.testing.assert_allclose(w, [5.0, 0.0, 0.0], atol=1e-12)
    calm, _ = trimmed_state(small_model, 0.0, 400.0)
    windy, _ = trimmed_state(small_model, 0.0, 400.0, wind=w)
    a = simulate(small_model, calm, 10.0)
    b = simulate(small_model, windy, 10.0, wind=WindProfile.uniform(w))
    dx = columns(b)["x"] - columns(a)["x"]
    np.testing.assert_allclose(dx, 5.0 * a.t, rtol=1e-6, atol=1e-6)
    # angle of attack, glide angle and airspeed are through the air: the same as in calm air
    for key in ("alpha_deg", "gamma_deg", "V"):
        np.testing.assert_allclose(columns(b)[key], columns(a)[key], rtol=1e-9, atol=1e-9)


def test_gust_disturbs_and_the_glide_recovers(standard):
    model = DynamicsModel.from_system(standard, 500.0)
    x0, _ = trimmed_state(model, 0.0, 500.0)
    h = simulate(model, x0, 60.0, gusts=[Gust(3.0, 22.0, (7.5, 0.0, 0.0))])
    c = columns(h)
    # the steady rate of descent at the altitude reached (the air thickens on the way down)
    w0 = glide(standard, alpha=np.radians(c["alpha_deg"][0]), altitude=c["canopy_h"]).w
    during = (h.t > 3) & (h.t < 10)
    peak = np.max(c["w"][during] / w0[during]) - 1
    assert peak > 0.05  # the rate of descent rises …
    # … and recovers: by the gust's end (22 s after it began) the deviation is down to a
    # tenth of its peak (the phugoid is still dying out), and 30 s after the gust ends the
    # glide is steady to 1 %
    settled = (h.t > 22) & (h.t < 25)
    assert np.all(np.abs(c["w"][settled] / w0[settled] - 1) < 0.1 * peak)
    after = h.t >= 55
    assert np.all(np.abs(c["w"][after] / w0[after] - 1) < 0.01)


def test_modes_are_named_and_stable(small_model):
    r = modes(small_model, 0.0)
    names = {m.name for m in r.modes}
    assert {"phugoid", "pendulum", "dutch roll", "roll"} <= names
    ph = r.named("phugoid")
    V = float(np.hypot(r.state[6], r.state[8]))
    # with apparent mass the phugoid is longer than Lanchester's π√2·V/g
    assert ph.period_s > np.pi * np.sqrt(2) * V / 9.80665
    assert all(m.eigenvalue.real < 0 for m in r.modes)


def test_rk4_agrees_with_scipy_solve_ivp(small_model):
    # An independent integrator on the same state derivative: RK45 at tight tolerance.
    from scipy.integrate import solve_ivp

    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    h = simulate(small_model, x0, 12.0, 0.02, controls=FLARE, record_every=50)

    def f(t, x):
        b = float(FLARE.at(t)[0])
        return small_model.state_derivative(x, b, b)

    ref = solve_ivp(f, (0.0, 12.0), x0, rtol=1e-10, atol=1e-10, t_eval=h.t, max_step=0.01)
    np.testing.assert_allclose(h.states[0][:, 6:], ref.y.T[:, 6:], rtol=1e-4, atol=1e-4)


def test_rigid_body_conserves_energy_without_air(small_model):
    # With no aerodynamic forces and no air masses the equations are those of a rigid body
    # in a uniform gravity field: kinetic plus potential energy is constant, whatever the
    # rotation (the offset between C and the centre of mass couples the equations).
    import dataclasses

    from ramair.dynamics import eom as E

    prm = small_model.params.copy()
    prm[E.PA.AM : E.PA.AM + 36] = 0.0
    for k in (
        E.P6.IAIRX,
        E.P6.IAIRY,
        E.P6.IAIRZ,
        E.P6.MAIR,
        E.PA.CMQ,
        E.PA.CLQ,
        E.PA.CLP,
        E.PA.CYB,
        E.PA.CLB,
        E.PA.CNB,
    ):
        prm[k] = 0.0  # no air masses, no rate or sideslip derivatives
    fabric_mass, fabric_inertia = 10.0, np.array([80.0, 15.0, 90.0])
    prm[E.P6.MC] = fabric_mass
    prm[E.P6.ICX] += fabric_inertia[0]
    prm[E.P6.ICY] += fabric_inertia[1]
    prm[E.P6.ICZ] += fabric_inertia[2]
    zero = np.zeros_like
    vacuum = dataclasses.replace(
        small_model,
        params=prm,
        canopy_cl=zero(small_model.canopy_cl),
        canopy_cd=zero(small_model.canopy_cd),
        canopy_cm=zero(small_model.canopy_cm),
        lines_cl=zero(small_model.lines_cl),
        lines_cd=zero(small_model.lines_cd),
        payload_cl=zero(small_model.payload_cl),
        payload_cd=zero(small_model.payload_cd),
    )
    x0, _ = trimmed_state(small_model, 0.0, 2000.0)
    x0[9:12] = [0.05, -0.04, 0.05]  # roll, pitch and yaw rates
    h = simulate(vacuum, x0, 4.0, 0.002, record_every=100)
    assert h.status[0] == RUNNING
    m = prm[E.P6.MP]
    r = np.array([prm[E.PA.RPX], 0.0, prm[E.PA.RPZ]])
    energies = []
    for x in h.states[0]:
        v, w = x[6:9], x[9:12]
        vp = v + np.cross(w, r)
        kinetic = 0.5 * m * vp @ vp + 0.5 * fabric_mass * v @ v + 0.5 * w @ (fabric_inertia * w)
        cph, cth, sth = np.cos(x[3]), np.cos(x[4]), np.sin(x[4])
        z_payload = x[2] + (-sth * r[0] + cph * cth * r[2])
        potential = -9.80665 * (m * z_payload + fabric_mass * x[2])
        energies.append(kinetic + potential)
    # a fall of 4 s turns about 0.3 MJ of potential energy into kinetic; RK4 keeps the sum
    # to a millijoule
    np.testing.assert_allclose(energies, energies[0], rtol=0, atol=1e-3)


def test_one_minus_cosine_gust_is_recorded_and_passes(small_model):
    x0, _ = trimmed_state(small_model, 0.0, 400.0)
    gust = Gust(2.0, 4.0, (0.0, 3.0, 0.0), kind="1-cosine")  # a side gust from the west
    h = simulate(small_model, x0, 20.0, gusts=[gust], record_every=1)
    np.testing.assert_allclose(h.wind[0][:, 1], gust.at(h.t)[:, 1], atol=1e-12)
    assert h.wind[0][np.argmin(np.abs(h.t - 4.0)), 1] == pytest.approx(3.0, abs=1e-9)
    c = columns(h)
    assert np.max(np.abs(c["psi_deg"])) > 0.01  # the system weathercocks …
    assert h.status[0] == RUNNING  # … and flies on


def test_similar_systems_at_equal_mass_ratio_fly_alike(small):
    # Scaling (§7.3): a 300 m² copy of the small system — same A, R/b, μ, line drag f =
    # nRd/S and mass ratio, pull time scaled on V·t/√S — repeats its flare in dimensionless
    # form. (The reference's 300 m² "standard" system is not such a copy: its line drag is
    # three times larger and μ is 5°, which is why its flare is shallower in ramair.)
    k = 300.0 / 36.0
    big = small.with_changes(
        canopy={"area": 300.0},
        lines={"count": round(32 * k / np.sqrt(k))},  # f ∝ n·R/S, R ∝ √S
        payload={"mass": small.payload.mass * k**1.5},
    )
    runs = []
    for system in (small, big):
        model = DynamicsModel.from_system(system, 400.0)
        x0, _ = trimmed_state(model, 0.0, 400.0)
        V = float(np.hypot(x0[6], x0[8]))
        scale = np.sqrt(system.canopy.area) / V  # seconds per unit of τ
        h = simulate(
            model,
            x0,
            12 * scale,
            0.005,
            controls=ControlSchedule((Ramp(1.0 * scale, 0.3 * scale, np.radians(90)),)),
            record_every=1,
        )
        c = columns(h)
        tau = h.t / scale
        grid = np.linspace(0.0, 12.0, 241)
        runs.append(np.interp(grid, tau, c["w"] / c["w"][0]))
    assert np.max(np.abs(runs[0] - runs[1])) < 0.03


def test_linear_modes_agree_with_the_simulated_motion(small_model):
    # Cross-check of modes.py against the integrator: the response to a small disturbance
    # of the full-brake glide (the disturbed run less the undisturbed one, which drifts as
    # the air thickens) against the linearisation exp(J t)·δx0.
    from scipy.linalg import expm

    from ramair.dynamics.modes import STATES

    brake = np.radians(90.0)
    r = modes(small_model, brake)
    dx = np.zeros(12)
    dx[6] = 0.01 * float(np.hypot(r.state[6], r.state[8]))  # 1 % more speed along the chord
    runs = [
        simulate(
            small_model,
            r.state + d,
            8.0,
            0.01,
            record_every=10,
            controls=ControlSchedule(initial=(brake, brake)),
        ).states[0]
        for d in (dx, 0 * dx)
    ]
    sim = (runs[0] - runs[1])[:, list(STATES)]
    lin = np.array([expm(r.jacobian * t) @ dx[list(STATES)] for t in np.arange(81) * 0.1])
    # each state to 2 % of its own largest response (the error is second order in the nudge)
    for k in range(len(STATES)):
        scale = np.max(np.abs(lin[:, k]))
        if scale > 1e-9:
            np.testing.assert_allclose(sim[:, k], lin[:, k], atol=0.02 * scale)


@pytest.mark.parametrize(
    ("name", "apparent", "phugoid_period", "pendulum_period"),
    [
        ("small-36m2", "barrows", 7.47, 3.31),
        ("standard-300m2", "barrows", 13.07, 4.84),
        ("standard-300m2-1808kg", "barrows", 8.88, None),  # the pendulum is overdamped
        ("small-36m2", "lissaman-brown", 7.79, 2.55),
        ("standard-300m2", "lissaman-brown", 13.47, 3.93),
        ("standard-300m2-1808kg", "lissaman-brown", 7.90, 24.27),
    ],
)
def test_modes_are_named_by_their_eigenvectors(name, apparent, phugoid_period, pendulum_period):
    """The phugoid exchanges speed and flight path at nearly constant incidence; the pendulum
    swings the incidence. At 1808 kg with Lissaman & Brown's masses the slower oscillation
    (24 s, ζ 0.96) is the one that moves α: naming by period would call it the phugoid."""
    from ramair.dynamics.modes import PHUGOID_RATIO, STATES, incidence_to_path, modes

    m = DynamicsModel.from_system(
        load_system(EXAMPLES / f"{name}.toml"), 400.0, apparent_masses=apparent
    )
    r = modes(m, 0.0, 400.0)
    ph = r.named("phugoid")
    assert ph.period_s == pytest.approx(phugoid_period, abs=0.02)
    lam, vec = np.linalg.eig(r.jacobian)

    def ratio(mode):
        k = int(np.argmin(np.abs(lam - mode.eigenvalue)))
        return incidence_to_path(vec[:, k], r.state)

    assert ratio(ph) < PHUGOID_RATIO
    if pendulum_period is None:
        assert "pendulum" not in [x.name for x in r.modes]
        assert [x.name for x in r.modes].count("longitudinal subsidence") == 2
    else:
        pe = r.named("pendulum")
        assert pe.period_s == pytest.approx(pendulum_period, abs=0.02)
        assert ratio(ph) < ratio(pe)
    # the ratio is the independent one: α = atan(w/u), γ = Θ − α from the eigenvector
    k = int(np.argmin(np.abs(lam - ph.eigenvalue)))
    d = dict(zip(STATES, vec[:, k], strict=True))
    from ramair.dynamics.eom import S6

    u0, w0 = r.state[S6.U], r.state[S6.W]

    def slope(part):  # ∂α along the real or imaginary part of the eigenvector, by difference
        e = 1e-6
        return (np.arctan2(w0 + e * part(d[S6.W]), u0 + e * part(d[S6.U])) - np.arctan2(w0, u0)) / e

    da = slope(np.real) + 1j * slope(np.imag)
    assert abs(da) / abs(d[S6.THETA] - da) == pytest.approx(ratio(ph), rel=1e-4)


def test_the_largest_theta_of_a_flare_is_taken_after_the_input(small_model):
    """A run that starts swinging (θ 15° above trim) and flares later: the start's swing is
    not the flare's largest θ."""
    from ramair.dynamics.eom import S6

    x, _ = trimmed_state(small_model, 0.0, 400.0)
    x = x.copy()
    x[S6.THETA] += np.radians(15.0)
    late = ControlSchedule((Ramp(20.0, 1.0, np.radians(90.0)),))
    h = simulate(small_model, x, 40.0, dt=0.02, controls=late)
    kf = key_figures(h)
    theta = columns(h)["theta_deg"]
    assert kf.first_input_time == pytest.approx(20.0, abs=0.11)
    assert kf.max_theta_time >= kf.first_input_time
    after = h.t >= kf.first_input_time
    assert kf.max_theta_deg == pytest.approx(float(np.max(theta[after])))
    assert np.max(theta[h.t < 5.0]) > kf.max_theta_deg  # the start swung higher


def test_the_serial_and_parallel_kernels_fly_the_same(small_model):
    """Batches under PARALLEL_FROM run the serial kernel (the bodies called, not inlined):
    the same states as the parallel kernel's to rounding (its fused multiply-adds fall
    elsewhere), over a 20 s flare."""
    from ramair.dynamics import eom as E
    from ramair.dynamics.integrate import PARALLEL_FROM

    x, _ = trimmed_state(small_model, 0.0, 400.0)
    states = np.array([x, x, x, x, x])
    states[:, E.S6.THETA] += np.radians([0.0, 2.0, 4.0, 6.0, 8.0])
    few = simulate(small_model, states[: PARALLEL_FROM - 1], 20.0, dt=0.02, controls=FLARE)
    many = simulate(small_model, states, 20.0, dt=0.02, controls=FLARE)
    np.testing.assert_allclose(few.states, many.states[: PARALLEL_FROM - 1], rtol=1e-10, atol=1e-10)
    # asked for, one trajectory flies the parallel kernel: its batch's row to the last bit
    one = simulate(small_model, states[2:3], 20.0, dt=0.02, controls=FLARE, parallel=True)
    np.testing.assert_array_equal(one.states[0], many.states[2])
    alone = simulate(small_model, states[2:3], 20.0, dt=0.02, controls=FLARE, parallel=False)
    np.testing.assert_array_equal(alone.states[0], few.states[2])
