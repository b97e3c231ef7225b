"""Turns: eq (19) and the 6-DOF flown turn, signed; left and right alike."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ramair.dynamics.turn import flown_turn
from ramair.errors import InputError
from ramair.steady.turn import steady_turn
from ramair.system import load_system
from tests.conftest import EXAMPLES, cli_json, run_cli

TURN = EXAMPLES / "turn-300m2.toml"


@pytest.fixture(scope="module")
def turns():
    system = load_system(TURN)
    return {s: flown_turn(system, math.radians(s * 21.0), 1000.0) for s in (1, -1)}


def test_left_and_right_flown_turns_are_mirror_images(turns):
    right, left = turns[1], turns[-1]
    assert right.turn_rate > 0 > left.turn_rate
    assert left.turn_rate == pytest.approx(-right.turn_rate, rel=1e-9)
    assert left.bank == pytest.approx(-right.bank, rel=1e-9)
    assert left.sideslip == pytest.approx(-right.sideslip, rel=1e-9)
    for k in ("radius", "V", "w", "alpha"):
        assert getattr(left, k) == pytest.approx(getattr(right, k), rel=1e-9)
    assert right.bank > 0  # a right turn banks right wing down
    assert right.rate_variation < 0.02


def test_the_flown_turn_agrees_with_the_turn_scenario():
    """The §8.2 scenario (21° right from 1000 m, 60 s) has settled by its last 20 s, about
    600 m up: flown_turn read at the same height gives the same heading rate and bank. (The
    heading rate ψ̇ = (q sin φ + r cos φ)/cos Θ, not the body yaw rate r, is the turn rate.)"""
    from ramair.dynamics.eom import S6
    from ramair.dynamics.scenario import load_scenario, run_scenario

    h = run_scenario(load_scenario(EXAMPLES / "scenarios" / "turn.toml"))
    s = h.states[0]
    last = h.t >= h.t[-1] - 20.0
    rate = np.gradient(np.unwrap(s[:, S6.PSI]), h.t)[last].mean()
    flown = flown_turn(load_system(TURN), math.radians(21.0), float(-s[last, S6.Z].mean()))
    assert flown.altitude == pytest.approx(-s[last, S6.Z].mean(), abs=15.0)
    assert flown.turn_rate == pytest.approx(rate, rel=0.02)
    assert flown.bank == pytest.approx(s[last, 3].mean(), abs=math.radians(0.3))


def test_eq19_turns_are_signed():
    system = load_system(TURN)
    right = steady_turn(system, math.radians(21.0))
    left = steady_turn(system, math.radians(-21.0))
    assert left.turn_rate == pytest.approx(-right.turn_rate) and right.turn_rate > 0
    assert left.bank == pytest.approx(-right.bank) and left.radius == pytest.approx(right.radius)
    with pytest.raises(InputError, match="non-zero"):
        steady_turn(system, 0.0)


def test_the_turn_command_takes_a_model_and_a_signed_deflection():
    d = cli_json("turn", TURN, "--asym-deg", "-21")
    assert d["model"] == "eq19" and d["direction"] == "left" and d["turn_rate_deg_s"] < 0
    d = cli_json("turn", TURN, "--asym-deg", "21", "--model", "6dof", "--altitude", "1000")
    assert d["model"] == "6dof" and d["direction"] == "right"
    assert d["turn_rate_deg_s"] == pytest.approx(3.6, abs=0.1)  # eq (19): 10.9 at 1000 m
    assert {"radius_m", "bank_deg", "sideslip_deg", "w"} <= set(d)
    bad = run_cli("turn", TURN, "--asym-deg", "21", "--model", "lifting-line")
    assert (
        bad.exit_code == 2 and "--model = 'lifting-line': must be eq19, 6dof or 9dof" in bad.stderr
    )
    assert np.isfinite(d["radius_m"])


def test_the_flown_turn_falls_with_the_rigging_angle_where_eq19_rises():
    """The turn study (docs/dynamics.md): a larger μ trims the canopy at a lower α, on a
    steeper glide (L/D 3.4 → 2.2); eq (19) then turns faster (more speed, less C_D) but the
    6-DOF slower, because the braked side's extra lift, tilted forward by the glide angle,
    yaws the system out of the turn and the roll damping of the helix adds to it."""
    import dataclasses

    base = load_system(TURN)
    flown, eq19, gamma = {}, {}, {}
    for mu in (6.0, 10.2, 14.0):
        system = dataclasses.replace(
            base, rigging=dataclasses.replace(base.rigging, angle=math.radians(mu))
        )
        flown[mu] = flown_turn(system, math.radians(21.0), 1000.0).turn_rate
        eq19[mu] = steady_turn(system, math.radians(21.0), 1000.0).turn_rate
        from ramair.steady.trim import trim

        gamma[mu] = trim(system, 0.0, 1000.0).gamma
    assert eq19[6.0] < eq19[10.2] < eq19[14.0]
    assert flown[6.0] > flown[10.2] > flown[14.0] > 0
    assert flown[6.0] > 2.5 * flown[14.0]  # 5.5, 3.5 and 1.9°/s
    assert gamma[14.0] > gamma[6.0] + math.radians(4.0)  # the steeper glide


def test_eq19_and_the_6dof_share_the_lateral_constants():
    from ramair.aero.lateral import CN_R_PER_CD, CONTROL_ARM_OUTER_HALF
    from ramair.dynamics.model import DynamicsModel
    from ramair.steady.trim import trim

    system = load_system(TURN)
    t = steady_turn(system, math.radians(21.0))
    model = DynamicsModel.from_system(system, 0.0)
    assert (CONTROL_ARM_OUTER_HALF, CN_R_PER_CD) == (3.0 / 32.0, -1.0 / 6.0)  # §8.2
    assert model.lateral.control_arm == CONTROL_ARM_OUTER_HALF
    assert t.cn_r == pytest.approx(model.lateral.cn_r * trim(system, 0.0, 0.0).CD, rel=1e-12)
    assert t.cn_delta == pytest.approx(CONTROL_ARM_OUTER_HALF * t.dCD_ddelta, rel=1e-12)
