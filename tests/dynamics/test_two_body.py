"""The two-body 9-DOF (`ramair.dynamics.two_body`) against the 6-DOF, its own equilibrium,
conservation of energy, convergence in the time step, and its named modes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from ramair.dynamics.eom import PA, S6
from ramair.dynamics.history import columns, key_figures
from ramair.dynamics.inputs import ControlSchedule, Ramp
from ramair.dynamics.integrate import simulate
from ramair.dynamics.model import DynamicsModel, JointProperties, TwoBodyModel
from ramair.dynamics.modes import modes
from ramair.dynamics.two_body import P9, S9
from ramair.frames import body_to_ned
from ramair.system import G0, load_system

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FLARE = ControlSchedule((Ramp(3.0, 1.0, np.radians(90.0)),))
#: A joint stiff enough to hold the payload to the canopy: each relative axis swings at
#: this frequency (rad/s), twenty times the pendulum's and more, damped to 0.1 of critical.
STIFF = 40.0


def stiff(system) -> JointProperties:
    """The 6-DOF's assumptions in the 9-DOF: a payload that is nearly a point (a cube of
    0.1 m: the 6-DOF has no inertia of the payload's own, and about its yaw axis a real
    cube's is as large as the whole system's) held stiffly at its rigged place."""
    j = JointProperties.of(system)
    m, d = system.payload.mass, j.confluence_height
    inertia = (m * 0.1**2 / 6.0,) * 3
    about_j = (inertia[0] + m * d * d, inertia[1] + m * d * d, inertia[2])
    k = (about_j[1] * STIFF**2,) * 3  # the yaw as stiff as the swing
    c = tuple(2 * 0.1 * np.sqrt(ki * i) for ki, i in zip(k, about_j, strict=True))
    return dataclasses.replace(j, payload_inertia=inertia, stiffness=k, damping=c)


class UniformAir:
    """An atmosphere of one density (kg/m³) at every altitude: a glide that descends keeps
    its trim."""

    def __init__(self, rho: float):
        self.rho = rho

    def density(self, altitude):
        return np.full_like(np.asarray(altitude, dtype=float), self.rho)


@pytest.fixture(scope="module")
def small():
    return load_system(EXAMPLES / "small-36m2.toml")


@pytest.fixture(scope="module")
def rigid(small):
    return DynamicsModel.from_system(small, 400.0)


@pytest.fixture(scope="module")
def two_body(small):
    return TwoBodyModel.from_system(small, 400.0)


@pytest.mark.parametrize("name", ["small-36m2.toml", "standard-300m2.toml"])
def test_a_stiff_joint_flies_the_6dof_flare(name):
    """Held stiffly, the payload swings with the canopy: the flare's rate of descent w(t)
    is the 6-DOF's within 2 % at every record (the payload's own inertia and the joint's
    residual give stay, measured 0.4 % on the small system at 10⁵ N·m/rad)."""
    system = load_system(EXAMPLES / name)
    m6 = DynamicsModel.from_system(system, 400.0)
    m9 = TwoBodyModel.from_system(system, 400.0, joint=stiff(system))
    x6, _ = m6.equilibrium(0.0, 400.0)
    x9, _ = m9.equilibrium(0.0, 400.0)
    h6 = simulate(m6, x6, 20.0, dt=0.002, controls=FLARE, record_every=10)
    h9 = simulate(m9, x9, 20.0, dt=0.002, controls=FLARE, record_every=10)
    assert h9.reason() == "ran to the end"
    w6, w9 = columns(h6)["w"], columns(h9)["w"]
    assert np.max(np.abs(w9 / w6 - 1.0)) < 0.02
    assert key_figures(h9).min_w == pytest.approx(key_figures(h6).min_w, rel=0.02)


def test_a_stiff_joint_has_the_6dof_modes(small, rigid):
    """The rigid body's five modes reappear in the stiffly joined 9-DOF within 2 % (its
    relative modes lie at 30–100 rad/s and are named for the payload)."""
    m9 = TwoBodyModel.from_system(small, 400.0, joint=stiff(small))
    six, nine = modes(rigid), modes(m9)
    for mode in six.modes:
        other = nine.named(mode.name)
        assert abs(other.eigenvalue - mode.eigenvalue) < 0.02 * abs(mode.eigenvalue), mode.name
    relative = [m for m in nine.modes if m.name.startswith("payload")]
    assert relative and min(abs(m.eigenvalue) for m in relative) > 30.0


def test_the_equilibrium_holds_for_a_minute(small):
    """Started in its own equilibrium, 60 s without input stay steady to 0.1 %: speeds,
    attitudes and the payload's angle to the canopy (in air of the start's density, so
    that the descent does not change the trim)."""
    from ramair.environment import Environment
    from ramair.environment.atmosphere import density

    env = Environment(atmosphere=UniformAir(float(density(400.0))), ground=-1000.0)
    two_body = TwoBodyModel.from_system(small, 400.0, environment=env)
    x0, trim = two_body.equilibrium(0.0, 400.0)
    h = simulate(two_body, x0, 60.0, dt=0.02, record_every=50)
    s = h.states[0]
    V = np.linalg.norm(s[:, S9.U : S9.W + 1], axis=1)
    assert np.max(np.abs(V / V[0] - 1.0)) < 1e-3
    assert np.max(np.abs(s[:, S9.W] / s[0, S9.W] - 1.0)) < 1e-3
    for k in (S9.THETA, S9.THETA_R, S9.PHI, S9.PHI_R, S9.PSI_R):
        assert np.max(np.abs(s[:, k] - s[0, k])) < 1e-3
    # the confluence on the payload's line of pull: the glide is the §6 trim's
    assert np.hypot(x0[S9.U], x0[S9.W]) == pytest.approx(trim.V, rel=0.005)
    assert np.arctan2(x0[S9.W], x0[S9.U]) == pytest.approx(trim.alpha, abs=np.radians(0.1))
    assert abs(x0[S9.THETA_R]) < np.radians(0.5)


def _vacuum(system, joint):
    """The 9-DOF of `system` (with a canopy fabric mass) in no air with `joint`."""
    model = TwoBodyModel.from_system(system, 400.0, joint=joint)
    return dataclasses.replace(model, rho_table=np.zeros_like(model.rho_table))


def _energy(model, s):
    """Kinetic, potential and spring energy of a 9-DOF state in no air (J)."""
    prm = model.params
    mc, mp = prm[P9.MC], prm[P9.MP]
    r_cp, v_p = model.payload_body(s[None])
    rot = body_to_ned(s[S9.PHI], s[S9.THETA], s[S9.PSI])
    z_p = s[S9.Z] + (rot @ r_cp[0])[2]
    omega, omega_p = s[S9.P : S9.R + 1], s[S9.P_P : S9.R_P + 1]
    kinetic = 0.5 * mc * s[S9.U : S9.W + 1] @ s[S9.U : S9.W + 1]
    kinetic += 0.5 * omega @ (np.array([prm[P9.ICX], prm[P9.ICY], prm[P9.ICZ]]) * omega)
    kinetic += 0.5 * mp * v_p[0] @ v_p[0]
    kinetic += 0.5 * omega_p @ (np.array([prm[P9.IPX], prm[P9.IPY], prm[P9.IPZ]]) * omega_p)
    potential = -G0 * (mc * s[S9.Z] + mp * z_p)
    k = np.array([prm[P9.K_ROLL], prm[P9.K_PITCH], prm[P9.K_YAW]])
    spring = 0.5 * k @ s[S9.PHI_R : S9.PSI_R + 1] ** 2
    return kinetic + potential + spring, kinetic


def test_without_air_or_damping_it_conserves_energy(small):
    """In no air (no forces but gravity, no apparent or enclosed mass) and with the joint's
    dampers off, the two bodies tumbling and swinging against their springs keep their
    energy; RK4's drift falls as dt⁴."""
    system = dataclasses.replace(small, canopy=dataclasses.replace(small.canopy, mass=5.0))
    joint = dataclasses.replace(
        JointProperties.of(system), stiffness=(500.0, 300.0, 200.0), damping=(0.0, 0.0, 0.0)
    )
    model = _vacuum(system, joint)
    x = np.zeros(model.state_layout.size)
    x[S9.Z], x[S9.PHI], x[S9.THETA] = -3000.0, 0.1, 0.2
    x[S9.U : S9.R + 1] = [10.0, 0.0, 2.0, 0.3, -0.2, 0.4]
    x[S9.PHI_R : S9.R_P + 1] = [0.2, 0.3, -0.2, -0.5, 0.7, 0.1]
    drifts = []
    for dt in (0.004, 0.002):
        h = simulate(model, x, 5.0, dt=dt, record_every=1)
        e = np.array([_energy(model, s) for s in h.states[0]])
        drifts.append(np.max(np.abs(e[:, 0] - e[0, 0])))
        scale = np.max(e[:, 1])  # the motion's kinetic energy, grown by the fall
    assert drifts[0] < 1e-8 * scale
    assert drifts[0] / drifts[1] > 8.0  # fourth order: 16 in the limit


def test_it_converges_in_the_time_step(two_body):
    """The flare's rate of descent at dt = 0.02 s and 0.01 s against 0.005 s: the error
    falls with the step, and at 0.02 s is under 10⁻⁵ of the flare's w (measured 8·10⁻⁸:
    what is left is the brake ramp's corners, which RK4 steps across)."""
    x0, _ = two_body.equilibrium(0.0, 400.0)
    w = {}
    for dt in (0.02, 0.01, 0.005):
        h = simulate(two_body, x0, 20.0, dt=dt, controls=FLARE, record_every=round(0.1 / dt))
        w[dt] = columns(h)["w"]
    e20 = np.max(np.abs(w[0.02] - w[0.005]))
    e10 = np.max(np.abs(w[0.01] - w[0.005]))
    assert e10 < e20
    assert e20 < 1e-5 * np.max(np.abs(w[0.005]))


def test_a_batch_flies_as_its_members_alone(two_body):
    x0, _ = two_body.equilibrium(0.0, 400.0)
    states = np.repeat(x0[None], 5, axis=0)
    states[:, S9.THETA_R] += np.radians([0.0, 3.0, -3.0, 6.0, 1.0])
    states[:, S9.PSI_R] += np.radians([0.0, 5.0, 0.0, -5.0, 2.0])
    batch = simulate(two_body, states, 15.0, controls=FLARE)
    for j in (0, 3):  # alone, the serial kernel: the same to rounding
        alone = simulate(two_body, states[j], 15.0, controls=FLARE)
        np.testing.assert_allclose(alone.states[0], batch.states[j], rtol=1e-10, atol=1e-10)


def test_the_relative_modes_are_named_by_their_eigenvectors(two_body):
    """With the default joint, the payload's own swings are named for the axis it turns
    about: the eigenvector's largest payload rate (p_p roll, q_p pitch, r_p yaw); the
    canopy's modes keep their 6-DOF names."""
    r = modes(two_body)
    names = {m.name for m in r.modes}
    assert {"payload pitch", "payload roll", "payload yaw"} <= names
    assert {"phugoid", "dutch roll", "spiral"} <= names
    lam, vec = np.linalg.eig(r.jacobian)
    states = sorted([S6.PHI, S6.THETA, *range(S6.U, S6.R + 1), *range(S9.PHI_R, S9.R_P + 1)])
    rate_of = {"payload roll": S9.P_P, "payload pitch": S9.Q_P, "payload yaw": S9.R_P}
    for name, slot in rate_of.items():
        k = int(np.argmin(np.abs(lam - r.named(name).eigenvalue)))
        v = {s: abs(x) for s, x in zip(states, vec[:, k], strict=True)}
        assert max(rate_of.values(), key=lambda s: v[s]) == slot, name


def test_the_payload_lands(small):
    """The run stops when the payload's centre, below the canopy by the lines and the
    risers, reaches the ground."""
    model = TwoBodyModel.from_system(small, 60.0)
    x0, _ = model.equilibrium(0.0, 60.0)
    h = simulate(model, x0, 60.0, dt=0.02, record_every=1)
    assert h.reason() == "payload reached the ground"
    h_p = columns(h)["h"][h.valid[0]]
    assert h_p[-1] <= 0.0 < h_p[-2]
    assert -h.states[0][h.valid[0]][-1, S9.Z] > 0.9 * model.params[PA.RPZ]


def test_a_scenario_flies_the_9dof_with_its_relative_angles(tmp_path):
    """`model = "9dof"` in a scenario: the run starts in the 9-DOF's equilibrium and its CSV
    holds the payload's angles to the canopy; asked of the 6-DOF, those columns are refused
    with the reason."""
    import csv

    from ramair.dynamics.scenario import load_scenario
    from ramair.errors import InputError
    from tests.conftest import run_cli

    text = (EXAMPLES / "scenarios" / "flare-small.toml").read_text()
    text = text.replace("duration = ", 'model = "9dof"\nduration = ', 1)
    path = tmp_path / "flare-9.toml"
    path.write_text(text.replace('system = "../', f'system = "{EXAMPLES}/'))
    sc = load_scenario(path)
    assert sc.model == "9dof" and "theta_r_deg" in sc.columns
    result = run_cli("simulate", path, "--out", tmp_path / "out", "--json")
    assert result.exit_code == 0, result.stdout
    import json

    data = json.loads(result.stdout)
    assert data["model"] == "9dof"
    rows = list(csv.DictReader(open(data["csv"])))
    assert abs(float(rows[0]["theta_r_deg"])) < 0.5
    assert max(abs(float(r["theta_r_deg"])) for r in rows) > 1.0  # the flare swings it
    six = path.read_text().replace('model = "9dof"', 'model = "6dof"\noutputs = ["theta_r_deg"]')
    path.write_text(six)
    with pytest.raises(InputError, match="9-DOF"):
        load_scenario(path)


def test_modes_and_turn_take_the_model():
    """`ramair modes --model 9dof` names the payload's modes and sets its equilibrium beside
    the §6 trim; `turn --model 9dof` flies the turn in it; an unknown model exits 2."""
    import json

    from tests.conftest import run_cli

    system = EXAMPLES / "small-36m2.toml"
    result = run_cli("modes", system, "--model", "9dof", "--json")
    assert result.exit_code == 0, result.stdout
    data = json.loads(result.stdout)
    assert data["model"] == "9dof"
    assert {"payload pitch", "payload yaw"} <= {m["name"] for m in data["modes"]}
    eq = data["equilibrium"]
    assert eq["V"] == pytest.approx(eq["V_trim"], rel=0.005)
    table = run_cli("modes", system, "--model", "9dof")
    assert "payload roll" in table.stdout and "§6 trim" in table.stdout
    bad = run_cli("modes", system, "--model", "8dof")
    assert bad.exit_code == 2 and "--model" in bad.stderr
    turn = run_cli("turn", EXAMPLES / "turn-300m2.toml", "--asym-deg", "21", "--model", "9dof")
    assert turn.exit_code == 0, turn.stdout
    assert "9-DOF" in turn.stdout


def test_the_docs_hold_the_declared_layouts():
    """docs/dynamics.md's layout tables are the declarations' (regenerate them with
    `protocol.layout_tables()` when a layout changes)."""
    from ramair.dynamics.eom import AERO_PARAMS, P6, RIGID_PARAMS
    from ramair.dynamics.protocol import layout_tables
    from ramair.dynamics.two_body import TWO_BODY_PARAMS

    docs = (Path(__file__).resolve().parents[2] / "docs" / "dynamics.md").read_text()
    start = docs.index("<!-- layouts -->") + len("<!-- layouts -->")
    assert docs[start : docs.index("<!-- /layouts -->")].strip() == layout_tables().strip()
    # the models share the aerodynamic slots at the same offsets, and nothing overlaps
    for slot in AERO_PARAMS.slots:
        name = slot.name.upper()
        assert RIGID_PARAMS.index[name] == TWO_BODY_PARAMS.index[name] == AERO_PARAMS.index[name]
    assert P6.MINV_L + 6 == RIGID_PARAMS.size
    assert S9.R_P + 1 == 18 and S9.THETA == S6.THETA


def test_in_a_uniform_wind_the_glide_through_the_air_is_the_same(small):
    """Wind moves the whole system and nothing else: started in its equilibrium in a
    uniform 6 m/s wind, the 9-DOF keeps its air-relative glide and drifts with the air;
    its relative rates are the difference of the payload's and the canopy's."""
    from ramair.environment import Environment
    from ramair.environment.atmosphere import density
    from ramair.environment.wind import WindProfile

    env = Environment(atmosphere=UniformAir(float(density(400.0))), ground=-1000.0)
    model = TwoBodyModel.from_system(small, 400.0, environment=env)
    wind = np.array([5.0, -3.3, 0.0])
    calm, _ = model.equilibrium(0.0, 400.0)
    x0, _ = model.equilibrium(0.0, 400.0, wind=wind)
    profile = WindProfile(np.array([0.0, 1000.0]), np.array([wind, wind]))
    h = simulate(model, x0, 30.0, dt=0.02, wind=profile, record_every=25)
    c = columns(h)
    assert np.max(np.abs(c["V"] / np.hypot(calm[S9.U], calm[S9.W]) - 1.0)) < 1e-6
    assert np.max(np.abs(c["theta_r_deg"] - np.degrees(calm[S9.THETA_R]))) < 1e-5
    drift = h.states[0][-1, S9.X : S9.Y + 1] - h.states[0][0, S9.X : S9.Y + 1]
    glide = np.hypot(calm[S9.U], calm[S9.W]) * np.cos(
        np.arctan2(calm[S9.W], calm[S9.U]) - calm[S9.THETA]
    )
    assert drift == pytest.approx(np.array([glide, 0.0]) * 30.0 + wind[:2] * 30.0, abs=0.01)
    assert np.max(np.abs(c["q_rel_deg_s"])) < 1e-6


def test_simulate_model_chooses_the_columns(tmp_path):
    """`simulate --model 9dof` on a scenario that names no outputs writes the 9-DOF's
    columns too; `--model 6dof` on one whose outputs are the 9-DOF's is refused, naming
    --model, and writes nothing."""
    import csv
    import json

    from tests.conftest import run_cli

    flare = EXAMPLES / "scenarios" / "flare-small.toml"
    text = flare.read_text().replace('system = "../', f'system = "{EXAMPLES}/')
    text = "\n".join(line for line in text.splitlines() if not line.startswith("outputs"))
    path = tmp_path / "flare.toml"
    path.write_text(text)
    result = run_cli("simulate", path, "--model", "9dof", "--out", tmp_path / "a", "--json")
    assert result.exit_code == 0, result.stdout
    header = next(csv.reader(open(json.loads(result.stdout)["csv"])))
    assert {"theta_r_deg", "psi_r_deg", "q_rel_deg_s"} <= set(header)
    path.write_text(
        text.replace(
            "duration = ", 'model = "9dof"\noutputs = ["t", "theta_r_deg"]\nduration = ', 1
        )
    )
    bad = run_cli("simulate", path, "--model", "6dof", "--out", tmp_path / "b")
    assert bad.exit_code == 2
    assert "--model" in bad.stderr and "theta_r_deg" in bad.stderr
    assert not (tmp_path / "b").exists()


def test_the_models_refuse_what_is_not_theirs(small, rigid, two_body):
    """A state of the other model's length, the other model's equilibrium, a confluence
    above half the line length (naming the field that makes it so), and a mass matrix that
    is not positive definite are refused, not flown."""
    from ramair.dynamics.equilibrium import trimmed_state, two_body_state
    from ramair.errors import AnalysisError, InputError

    x6, _ = rigid.equilibrium(0.0, 400.0)
    with pytest.raises(InputError, match="18 floats of the 9dof"):
        two_body.state_derivative(x6)
    with pytest.raises(InputError, match="6dof"):
        trimmed_state(two_body, 0.0, 400.0)
    with pytest.raises(InputError, match="9dof"):
        two_body_state(rigid, 0.0, 400.0)
    big = dataclasses.replace(small, joint=dataclasses.replace(small.joint, payload_size=8.0))
    with pytest.raises(InputError, match=r"joint\.payload_size"):
        TwoBodyModel.from_system(big, 400.0)
    prm = two_body.params.copy()
    prm[P9.IPY] = -50.0  # a payload of negative inertia
    with pytest.raises(AnalysisError, match="positive definite"):
        dataclasses.replace(two_body, params=prm)


def test_a_copy_with_changed_parameters_carries_its_own_mass_blocks(two_body):
    """dataclasses.replace with a heavier payload: the derived blocks (the payload's inertia
    about J and the canopy block's m_p J_cᵀJ_c) follow, so the copy flies as one built so."""
    prm = two_body.params.copy()
    prm[P9.MP] *= 1.5
    heavier = dataclasses.replace(two_body, params=prm)
    d = np.hypot(prm[P9.DX], prm[P9.DZ])
    assert heavier.params[P9.IJ + 4] == pytest.approx(prm[P9.IPY] + prm[P9.MP] * d * d)
    assert heavier.params[P9.ACC1] == pytest.approx(
        two_body.params[P9.ACC1] + 0.5 * two_body.params[P9.MP]
    )


def test_a_free_axis_is_a_neutral_mode(small):
    """A joint with neither springs nor dampers leaves the riser twist free: its root is
    zero, reported once as neutral, not as a mode with a damping ratio of −1; gravity
    still swings the payload in pitch and roll."""
    joint = dataclasses.replace(
        JointProperties.of(small), stiffness=(0.0, 0.0, 0.0), damping=(0.0, 0.0, 0.0)
    )
    r = modes(TwoBodyModel.from_system(small, 400.0, joint=joint))
    neutral = [m for m in r.modes if m.name.endswith("(neutral)")]
    assert [m.name for m in neutral] == ["payload yaw (neutral)"]
    assert neutral[0].eigenvalue == 0 and neutral[0].damping_ratio == 0.0
    # faster than the pendulum hung from a fixed J would swing: the light canopy recoils
    m, d, i_p = small.payload.mass, joint.confluence_height, joint.payload_inertia[1]
    fixed = np.sqrt(m * G0 * d / (m * d * d + i_p))
    assert abs(r.named("payload pitch").eigenvalue.imag) > fixed
