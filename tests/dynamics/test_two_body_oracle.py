"""The compiled 9-DOF derivative (`two_body_derivative`, the joint force eliminated, a 9 × 9
solve) against an independent Newton–Euler oracle that keeps the joint force as an unknown
and solves 12 × 12 (`two_body_oracle`), at random states around the equilibrium glide, with
and without wind, and with a changed joint and a canopy fabric mass."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from ramair.dynamics.eom import PA, _rotation
from ramair.dynamics.model import JointProperties, TwoBodyModel
from ramair.dynamics.two_body import P9, S9
from ramair.system import load_system
from tests.dynamics.two_body_oracle import (
    euler_rate_matrix,
    oracle_derivative,
    oracle_solve,
    rotation_321,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SYSTEMS = ("small-36m2.toml", "standard-300m2.toml")
ALTITUDE = 400.0
#: Agreement required, relative to the largest component of the derivative (and, block by
#: block, of each block's own largest component, floored at 1e-3 of the vector's). The two
#: formulations agree to a few 1e-15 in practice: this is round-off in two different solves.
RTOL = 1e-9
CASES = 20
#: (name, slice) of the derivative's blocks.
BLOCKS = (
    ("position rate", slice(S9.X, S9.Z + 1)),
    ("canopy Euler rates", slice(S9.PHI, S9.PSI + 1)),
    ("canopy acceleration", slice(S9.U, S9.W + 1)),
    ("canopy angular acceleration", slice(S9.P, S9.R + 1)),
    ("relative Euler rates", slice(S9.PHI_R, S9.PSI_R + 1)),
    ("payload angular acceleration", slice(S9.P_P, S9.R_P + 1)),
)

_largest: dict[str, float] = {}


def _system(name):
    return load_system(EXAMPLES / name)


@pytest.fixture(scope="module", params=SYSTEMS)
def model(request):
    return TwoBodyModel.from_system(_system(request.param), ALTITUDE)


@pytest.fixture(scope="module", params=SYSTEMS)
def changed_model(request):
    """A stiffer, damped joint on all three axes and a canopy fabric of 5 kg."""
    system = _system(request.param)
    joint = dataclasses.replace(
        JointProperties.of(system), stiffness=(500.0, 300.0, 200.0), damping=(50.0, 40.0, 30.0)
    )
    system = dataclasses.replace(system, canopy=dataclasses.replace(system.canopy, mass=5.0))
    return TwoBodyModel.from_system(system, ALTITUDE, joint=joint)


def random_cases(model, seed, windy):
    """CASES (state, brake_l, brake_r, wind, wind_rate, wind_gradient) around the model's
    equilibrium glide: angles (the relative ones too) within 0.3 rad, velocities within
    3 m/s, rates within 0.5 rad/s, altitude within 100 m, brakes 0..1.5 rad."""
    x0, _ = model.equilibrium(0.0, ALTITUDE)
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(CASES):
        x = x0.copy()
        x[S9.X : S9.Y + 1] += rng.uniform(-50.0, 50.0, 2)
        x[S9.Z] += rng.uniform(-100.0, 100.0)
        x[S9.PHI : S9.PSI + 1] += rng.uniform(-0.3, 0.3, 3)
        x[S9.U : S9.W + 1] += rng.uniform(-3.0, 3.0, 3)
        x[S9.P : S9.R + 1] += rng.uniform(-0.5, 0.5, 3)
        x[S9.PHI_R : S9.PSI_R + 1] += rng.uniform(-0.3, 0.3, 3)
        x[S9.P_P : S9.R_P + 1] += rng.uniform(-0.5, 0.5, 3)
        bl, br = rng.uniform(0.0, 1.5, 2)
        if windy:
            wind = rng.uniform(-6.0, 6.0, 3) * np.array([1.0, 1.0, 0.3])
            wind_rate = rng.uniform(-1.0, 1.0, 3)
            wind_gradient = rng.uniform(-0.05, 0.05, 3)
        else:
            wind = wind_rate = wind_gradient = None
        cases.append((x, float(bl), float(br), wind, wind_rate, wind_gradient))
    return cases


def compare(model, case, label):
    """Assert the compiled derivative equals the oracle's; returns the relative difference."""
    x, bl, br, wind, wind_rate, wind_gradient = case
    compiled = model.state_derivative(
        x, bl, br, wind=wind, wind_rate=wind_rate, wind_gradient=wind_gradient
    )
    oracle = oracle_derivative(model, x, bl, br, wind, wind_rate, wind_gradient)
    assert np.all(np.isfinite(compiled)) and np.all(np.isfinite(oracle))
    scale = np.max(np.abs(oracle))
    diff = np.abs(compiled - oracle)
    worst = float(np.max(diff) / scale)
    assert worst <= RTOL, f"{label}: relative difference {worst:.3g} at {int(np.argmax(diff))}"
    for name, block in BLOCKS:
        block_scale = max(np.max(np.abs(oracle[block])), 1e-3 * scale)
        rel = float(np.max(diff[block]) / block_scale)
        assert rel <= RTOL, f"{label}, {name}: relative difference {rel:.3g}"
        _largest[name] = max(_largest.get(name, 0.0), rel)
    _largest["whole vector"] = max(_largest.get("whole vector", 0.0), worst)
    return worst


def test_the_oracles_rotations_are_the_compiled_conventions():
    """rotation_321 is `_rotation` (earth → body, row-major) and E inverts to the 3-2-1
    Euler-rate formulas."""
    rng = np.random.default_rng(7)
    for _ in range(10):
        phi, theta, psi = rng.uniform(-1.2, 1.2, 3)
        c = np.cos([phi, theta, psi])
        s = np.sin([phi, theta, psi])
        compiled = np.array(_rotation(c[0], s[0], c[1], s[1], c[2], s[2])).reshape(3, 3)
        np.testing.assert_allclose(rotation_321(phi, theta, psi), compiled, rtol=0, atol=1e-15)
        p, q, r = rng.uniform(-1.0, 1.0, 3)
        rates = np.linalg.solve(euler_rate_matrix(phi, theta), [p, q, r])
        expected = [
            p + (q * s[0] + r * c[0]) * np.tan(theta),
            q * c[0] - r * s[0],
            (q * s[0] + r * c[0]) / c[1],
        ]
        np.testing.assert_allclose(rates, expected, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("windy", [False, True], ids=["calm", "wind"])
def test_the_compiled_derivative_is_the_newton_euler_oracles(model, windy):
    for i, case in enumerate(random_cases(model, 2024 + windy, windy)):
        compare(model, case, f"case #{i}")


@pytest.mark.parametrize("windy", [False, True], ids=["calm", "wind"])
def test_a_changed_joint_and_a_fabric_mass_agree_too(changed_model, windy):
    assert changed_model.params[P9.MC] == 5.0
    assert changed_model.params[P9.K_PITCH] == 300.0
    for i, case in enumerate(random_cases(changed_model, 99 + windy, windy)):
        compare(changed_model, case, f"changed #{i}")


def test_the_cases_exercise_every_term(model):
    """The comparison discriminates: the wind, the joint's springs and dampers and the
    payload's own rotation each move the derivative by far more than the tolerance."""
    x, bl, br, wind, wind_rate, wind_gradient = random_cases(model, 5, True)[0]
    base = oracle_derivative(model, x, bl, br, wind, wind_rate, wind_gradient)
    scale = np.max(np.abs(base))
    variants = [
        oracle_derivative(model, x, bl, br),  # no wind
        oracle_derivative(model, x, bl, br, wind, None, wind_gradient),  # no wind rate
        oracle_derivative(model, x, bl, br, wind, wind_rate, None),  # no gradient
    ]
    still = x.copy()
    still[S9.PHI_R : S9.PSI_R + 1] = 0.0
    variants.append(oracle_derivative(model, still, bl, br, wind, wind_rate, wind_gradient))
    for v in variants:
        assert np.max(np.abs(v - base)) > 1e4 * RTOL * scale
    result = oracle_solve(model, x, bl, br, wind, wind_rate, wind_gradient)
    assert np.linalg.norm(result.joint_moment) > 1.0  # N·m: the joint is loaded


def test_the_joint_carries_the_payload_in_the_equilibrium_glide(model):
    """In the steady glide the payload does not accelerate: the joint force is its weight
    and its air force (F_J = F_p + m_p g), along the line from J to P (no pitch spring), and
    every acceleration of the oracle vanishes as the compiled one's does."""
    x0, _ = model.equilibrium(0.0, ALTITUDE)
    result = oracle_solve(model, x0)
    prm = model.params
    weight = prm[P9.MP] * prm[PA.G]
    f_j = result.joint_force
    assert np.linalg.norm(result.payload_acceleration) < 1e-8
    r_jp = np.array([prm[P9.DX], 0.0, prm[P9.DZ]])
    t_pb = rotation_321(*x0[S9.PHI_R : S9.PSI_R + 1]).T
    r_jp_c = t_pb @ r_jp
    # the payload pulls the canopy towards itself with about its weight (its air force,
    # drag against the glide, is small beside it)
    assert f_j @ r_jp_c > 0.0
    assert abs(np.linalg.norm(f_j) / weight - 1.0) < 0.1
    along = np.cross(f_j, r_jp_c) / (np.linalg.norm(f_j) * np.linalg.norm(r_jp_c))
    assert np.linalg.norm(along) < 1e-8
    accelerations = np.r_[S9.U : S9.R + 1, S9.P_P : S9.R_P + 1]
    assert np.max(np.abs(result.derivative[accelerations])) < 1e-8
    compare(model, (x0, 0.0, 0.0, None, None, None), "equilibrium")


def test_report_the_largest_difference():
    """Runs last in this module: the largest relative differences seen, for the record."""
    if not _largest:
        pytest.skip("no comparison ran")
    print("\nlargest relative difference, compiled vs oracle:")
    for name, rel in _largest.items():
        print(f"  {name:30s} {rel:.3g}")
    assert max(_largest.values()) <= RTOL
