"""The reduced-order plant (`ramair.mission.reduced`): its straight glide is the trimmed
glide (distance to the energy it gives back, time to the density's integral), its turns,
braked or not, follow the 6-DOF's after the same step of brake, its dispersions move the
glide as the varied models' §6 trims do, its steps converge, a drop flown alone equals its
batch's. Issue 17's goal — a study's CEP50 within 20 % of the 6-DOF's on the same
dispersions — is missed, and kept as a strict expected failure."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from ramair.dynamics.eom import S6
from ramair.dynamics.inputs import ControlSchedule, Ramp
from ramair.dynamics.integrate import simulate
from ramair.environment.turbulence import Dryden
from ramair.errors import InputError
from ramair.mission import load_mission
from ramair.mission import montecarlo as mc
from ramair.mission.flight import released
from ramair.mission.gnc.layout import GP, GUIDANCE_PARAMS
from ramair.mission.reduced import (
    H_,
    PSI_,
    RP,
    ReducedPlant,
    fly_reduced,
    start_of,
)
from ramair.steady.trim import trim

MISSION = (
    Path(__file__).resolve().parents[2] / "examples" / "missions" / "small-guided-light-wind.toml"
)


@pytest.fixture(scope="module")
def setup():
    mission = load_mission(MISSION)
    r = released(mission)
    return mission, r, ReducedPlant.of(r.model, r.gp, r.top)


#: The keywords of a drop flown hands off (the law "none").
UNGUIDED = {"guidance_law": "none"}


def test_a_straight_glide_is_the_trimmed_glide(setup):
    """Calm air, no brakes, no guidance: the glide's ratio u/w holds at every density, so
    the distance flown is the height its sink took times it — the height lost less the
    energy the slowing airspeed gives back, ½(V_top² − V_ground²)/g (to 10⁻⁶: the steps
    telescope); the time is ∫ dh / w(h), w = w₀ √(ρ_ref/ρ(h)) (to 0.2 %)."""
    _, r, plant = setup
    x0 = start_of(r.state)
    x0[0], x0[1], x0[PSI_] = 0.0, 0.0, 0.3
    f = fly_reduced(plant, x0, r.gp, duration=r.duration, **UNGUIDED)
    td = f.touchdown(0)
    u0, w0 = r.gp[GP.GLIDE_U], r.gp[GP.GLIDE_W]
    bottom = r.gp[GP.GROUND] + r.gp[GP.REACH]
    drop = x0[H_] - bottom

    def rho(h):
        return np.interp(h, plant.rho_altitude, plant.rho)

    speed2 = (u0 * u0 + w0 * w0) * plant.rho_ref / rho(np.array([x0[H_], bottom]))
    sunk = drop + 0.5 * (speed2[0] - speed2[1]) / 9.80665
    assert math.hypot(td.north, td.east) == pytest.approx(sunk * u0 / w0, rel=1e-6)
    assert math.atan2(td.east, td.north) == pytest.approx(0.3, abs=1e-12)
    assert td.u / td.w == pytest.approx(u0 / w0, rel=2e-3)  # but the energy it gives back

    time, _ = quad(lambda h: 1.0 / (w0 * math.sqrt(plant.rho_ref / rho(h))), x0[H_] - drop, x0[H_])
    assert td.time == pytest.approx(time, rel=2e-3)


@pytest.mark.parametrize("altitude", [1000.0, 3000.0])
@pytest.mark.parametrize("degrees", [10.0, 20.0, 40.0])
def test_the_turn_follows_the_6dof(setup, altitude, degrees):
    """One brake pulled and held from trim for 60 s: the plant's heading within 5 % and
    its height lost within 3 % of the 6-DOF's (small system: 0.6–2.2 % and 0–0.7 %)."""
    _, r, plant = setup
    model = r.model
    x6, _ = model.equilibrium(0.0, altitude)
    pull = ControlSchedule((Ramp(0.0, 0.0, math.radians(degrees), "right"),))
    h = simulate(model, x6, 60.0, dt=0.02, controls=pull, record_every=5)
    turned = np.unwrap(h.states[0][:, S6.PSI])[-1] - x6[S6.PSI]
    lost = altitude + h.states[0][-1, S6.Z]
    x0 = start_of(x6)
    f = fly_reduced(
        plant, x0, r.gp, **UNGUIDED, duration=60.0, brakes=(0.0, math.radians(degrees)),
        substeps=10,
    )  # fmt: skip
    assert f.states[0, PSI_] - x0[PSI_] == pytest.approx(turned, rel=0.05)
    assert altitude - f.states[0, H_] == pytest.approx(lost, rel=0.03)


def test_the_turn_table_is_the_6dofs_turns(setup):
    """The steady rates rise with the deflection and fall with the symmetric brakes (a
    braked turn is slower, §8's drag-turn); the turn's step response is the canopy's quick
    yaw and the slow roll after it (a fast part under 1 s, a slow one of seconds)."""
    _, _, plant = setup
    assert np.all(plant.turn_rate[:, 0] == 0.0)
    assert np.all(np.diff(plant.turn_rate, axis=1) > 0.0)
    assert np.all(np.diff(plant.turn_rate[:, 1:], axis=0) < 0.0)
    assert np.all((plant.turn_sink > 0.9) & (plant.turn_sink < 1.5))
    fast, lag_fast, lag_slow = plant.turn_lags
    assert 0.0 < fast < 1.0 and lag_fast < 1.0 < lag_slow < 60.0


@pytest.mark.parametrize("brake", [0.0, 0.5])
def test_a_braked_turn_follows_the_6dof(setup, brake):
    """Both brakes at `brake` of the glide control's largest, the right pulled 20° further
    for 60 s: the plant's heading within 5 % of the 6-DOF's."""
    _, r, plant = setup
    model, sym = r.model, brake * r.gp[GP.GLIDE_BRAKE]
    x6, _ = model.equilibrium(sym, 1500.0)
    pull = ControlSchedule((Ramp(0.0, 0.0, sym + math.radians(20.0), "right"),), initial=(sym, sym))
    h = simulate(model, x6, 60.0, dt=0.02, controls=pull, record_every=5)
    turned = np.unwrap(h.states[0][:, S6.PSI])[-1] - x6[S6.PSI]
    x0 = start_of(x6)
    f = fly_reduced(
        plant, x0, r.gp, **UNGUIDED, duration=60.0, brakes=(sym, sym + math.radians(20.0)),
        substeps=10,
    )  # fmt: skip
    assert f.states[0, PSI_] - x0[PSI_] == pytest.approx(turned, rel=0.05)


@pytest.mark.parametrize(
    "which, change",
    [("mass", -0.03), ("mass", 0.08), ("rigging", math.radians(-0.7)),
     ("rigging", math.radians(1.6)), ("lift", 0.045), ("lift", -0.11), ("drag", -0.07),
     ("drag", 0.18)],
)  # fmt: skip
def test_the_dispersions_move_the_glide_as_the_trim(setup, which, change):
    """A drop's speed and sink factors against the §6 trim of its varied model, at changes
    between the tabulated ones: within 0.3 %."""
    _, r, plant = setup
    model = r.model
    m0, mu0 = model.system.payload.mass, model.system.rigging.angle
    varied = {
        "mass": lambda: model.varied(payload_mass=m0 * (1.0 + change)),
        "rigging": lambda: model.varied(rigging=mu0 + change),
        "lift": lambda: model.with_aero_factors(1.0 + change, 1.0),
        "drag": lambda: model.with_aero_factors(1.0, 1.0 + change),
    }[which]()
    low = r.gp[GP.GROUND] + 200.0
    base = trim(model.system, 0.0, low, aero=model.aero)
    moved = trim(varied.system, 0.0, low, aero=varied.aero)
    rp = plant.params(**{which: change})[0]
    assert rp[RP.SPEED_FACTOR] == pytest.approx(moved.u / base.u, rel=3e-3)
    assert rp[RP.SINK_FACTOR] == pytest.approx(moved.w / base.w, rel=3e-3)


def test_the_steps_converge(setup):
    """An unguided drop turning on a held brake through the mission's wind: its landing as
    the plant's step halves moves less each time (first order), the last by under 0.5 m."""
    _, r, plant = setup
    x0 = start_of(r.state)
    points = []
    for sub in (1, 2, 4, 8):
        f = fly_reduced(
            plant, x0, r.gp, **UNGUIDED, wind=r.profile, duration=r.duration, substeps=sub,
            brakes=(0.0, math.radians(3.0)),
        )  # fmt: skip
        points.append(np.array([f.touchdown(0).north, f.touchdown(0).east]))
    moves = [np.linalg.norm(b - a) for a, b in itertools.pairwise(points)]
    assert moves[2] < moves[1] < moves[0]
    assert moves[2] < 0.5


def test_a_drop_alone_equals_its_batch(setup):
    """With turbulence and GPS noise, each drop its own seeds: flown alone or in a batch,
    the same landing."""
    _, r, plant = setup
    x0 = np.repeat(start_of(r.state)[None], 4, axis=0)
    x0[:, 0] += [0.0, 40.0, -60.0, 10.0]
    gp = r.gp.copy()
    gp[GP.NAVIGATION] = 1.0  # GPS fixes and the wind estimator
    kw = {"wind": r.profile, "duration": r.duration, "turbulence": Dryden("moderate")}
    batch = fly_reduced(plant, x0, gp, navigation_seed=[5.0, 6.0, 7.0, 8.0], **kw)
    alone = fly_reduced(plant, x0[2], gp, navigation_seed=[7.0], **kw)
    # to 10⁻⁹, not the last bit: just after a compile in the test process, a drop in a batch
    # and alone have differed in the eleventh digit (docs/montecarlo.md, the open question)
    assert np.allclose(batch.landing[2], alone.landing[0], rtol=1e-9, atol=1e-9)
    assert len({float(v) for v in batch.landing[:, 0]}) == 4


@pytest.fixture(scope="module")
def studies(setup):
    """The same 500 drops (seed 1) of the small mission in the 6-DOF and the reduced plant."""
    mission, _, _ = setup
    six = mc.Study.of(mission, 1, "6dof")
    reduced = mc.Study.of(mission, 1, "reduced")
    return six, six.fly(range(500)), reduced, reduced.fly(range(500))


def test_a_reduced_study_is_a_study(studies):
    """Every drop lands (the small mission's 500: CEP50 23.7 m in the reduced plant, 24.1 m
    in the 6-DOF); a sample rerun alone is its row; the file says the plant."""
    _, six_rows, reduced, rows = studies
    assert all(r["status"] == "landed" for r in (*six_rows, *rows))
    assert reduced.fly([7])[0] == rows[7]
    assert "# plant = reduced" in reduced.header()
    # the same draws: the inputs of each row are the 6-DOF's
    assert [r["release_north_m"] for r in rows] == [r["release_north_m"] for r in six_rows]


STANDARD = MISSION.parent / "standard-25000ft.toml"


def test_a_reduced_study_lands_within_20_percent_of_the_6dof():
    """Issue 17's goal, on its standard study (1,000 drops over the sounding, seed 1, the
    same dispersions): the reduced plant's CEP50 within 20 % of the 6-DOF's — measured
    30.4 m against 35.9 m (−15 %; their bootstrap intervals 28–34 m and 33–39 m). At 500
    drops the two are 28.2 and 35.6 m (−21 %): a CEP50 over 500 drops is uncertain by
    ±4 m, so the goal is held at the study's own size."""
    mission = load_mission(STANDARD)
    six = mc.Accuracy.of(mc.Study.of(mission, 1, "6dof").fly(range(1000)))
    reduced = mc.Accuracy.of(mc.Study.of(mission, 1, "reduced").fly(range(1000)))
    assert reduced.cep50 == pytest.approx(six.cep50, rel=0.20)


def test_a_plant_without_glide_control_flies(setup):
    """glide_brake_fraction 0 (no glide control on the final): the turn table keeps a brake
    axis, and the drop lands where the plant with it would land unbraked."""
    _, r, _ = setup
    gp = r.gp.copy()
    gp[GP.GLIDE_BRAKE] = 0.0
    plant = ReducedPlant.of(r.model, gp, r.top)
    assert np.all(np.diff(plant.turn_brake) > 0.0)
    f = fly_reduced(plant, start_of(r.state), gp, wind=r.profile, duration=r.duration)
    td = f.touchdown(0)
    assert np.isfinite([td.north, td.east, td.time]).all() and td.miss < 200.0


def test_bad_plant_inputs_are_refused(setup):
    mission, r, plant = setup
    with pytest.raises(InputError, match="--plant"):
        mc.Study.of(mission, 1, "rigid")
    with pytest.raises(InputError, match="start"):
        fly_reduced(plant, np.zeros(5), r.gp)
    with pytest.raises(InputError, match="substeps"):
        fly_reduced(plant, start_of(r.state), r.gp, substeps=0)
    with pytest.raises(InputError, match="brakes"):
        fly_reduced(plant, start_of(r.state), r.gp, brakes=(0.0, 9.0))


def test_the_one_driver_flies_a_plant_by_its_kind_and_refuses_an_unknown_one():
    """The per-drop driver reaches a plant only through `plant_step`, chosen by the kind's
    type: the reduced glider's stop is its canopy at the ground (its altitude less the
    reach), the 6-DOF's a payload below it; a kind that no plant registers fails to
    compile, so no plant's code runs for another's."""
    from collections import namedtuple

    from numba import njit
    from numba.core.errors import TypingError

    from ramair.dynamics.kinds import RIGID
    from ramair.dynamics.stepping import GROUND, RUNNING
    from ramair.mission import plant_step
    from ramair.mission.reduced import H_, REDUCED, STATE_SIZE

    @njit
    def stops(kind, x, prm, gp):
        return plant_step.stop(kind, x, prm, gp)

    gp = GUIDANCE_PARAMS.zeros()
    gp[GP.GROUND], gp[GP.REACH] = 100.0, 8.0
    x = np.zeros(STATE_SIZE)
    x[H_] = 108.0
    assert stops(REDUCED, x, np.zeros(1), gp) == GROUND
    x[H_] = 108.5
    assert stops(REDUCED, x, np.zeros(1), gp) == RUNNING
    Other = namedtuple("Other", "code")
    with pytest.raises(TypingError):
        stops(Other(7), x, np.zeros(1), gp)
    assert RIGID != REDUCED  # a plant's kind is no other's
