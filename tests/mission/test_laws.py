"""The guidance laws of the registry (`ramair.mission.gnc.laws`), called from Python on
decisions a reader can check, and flown: the law `course`, added by the recipe of
docs/guidance.md ("Adding a guidance law")."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from ramair.dynamics.eom import S6
from ramair.dynamics.protocol import build_model
from ramair.environment import Environment
from ramair.environment.wind import WindProfile
from ramair.errors import InputError
from ramair.mission.flight import fly, guidance_params, law_params
from ramair.mission.gnc.laws import LAW_NAMES, law
from ramair.mission.gnc.layout import (
    FLARE,
    GP,
    GS,
    GUIDANCE_PARAMS,
    GUIDANCE_STATE,
    HOMING,
    NAV_SIZE,
)
from ramair.mission.settings import GuidanceSettings
from ramair.system import load_system

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
H0 = 3000.0
#: The course law's tests fly the oracle: what they check is the law's decisions.
COURSE = GuidanceSettings(law="course", course=math.radians(90.0), navigation="true")


@pytest.fixture(scope="module")
def small():
    system = load_system(EXAMPLES / "small-36m2.toml")
    model = build_model(system, "6dof", H0, environment=Environment(ground=0.0))
    gp = guidance_params(model, COURSE, 0.0)
    return model, gp, law_params("course", COURSE, gp)


def _nav(course_deg: float, altitude: float = H0, speed: float = 10.0) -> np.ndarray:
    """A navigation solution: at the target's north, flying `course_deg` over the ground,
    not turning."""
    nav = np.zeros(NAV_SIZE)
    a = math.radians(course_deg)
    nav[2], nav[3], nav[4] = altitude, speed * math.cos(a), speed * math.sin(a)
    return nav


def test_every_law_answers_the_registry():
    """Every name of the registry is a law of its own name, with a compiled entry, and an
    unknown name is refused naming the field."""
    assert set(LAW_NAMES) >= {"phased", "homing", "none", "course"}
    for name in LAW_NAMES:
        assert law(name).name == name
        assert law(name).compiled is not None
    with pytest.raises(InputError, match=r"guidance\.law"):
        law("spiral")


def test_the_course_law_turns_toward_its_course_and_the_shorter_way(small):
    """Flying north with the course east (90°): a right turn is asked at the course gain
    times the error, capped by the spiral boundary, and the right brake is pulled; flying
    at 135° (the course 45° to its left) a left turn and the left brake."""
    _, gp, lp = small
    gs = np.zeros(GUIDANCE_STATE.size)
    steer = law("course").steer
    for _ in range(20):
        steer(_nav(0.0), 0.2, 0.0, 0.0, lp, gp, gs)
    limit = min(gp[GP.MAX_RATE], 0.85 * gp[GP.SPIRAL_ACCEL] / 10.0)
    assert gs[GS.RATE_CMD] == pytest.approx(min(COURSE.course_gain * math.pi / 2, limit))
    assert gs[GS.BRAKE_R] > 0.0 == gs[GS.BRAKE_L]
    assert gs[GS.PHASE] == HOMING
    gs = np.zeros(GUIDANCE_STATE.size)
    for _ in range(20):
        steer(_nav(135.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.RATE_CMD] < 0.0
    assert gs[GS.BRAKE_L] > 0.0 == gs[GS.BRAKE_R]


def test_the_course_law_asks_nothing_on_its_course_and_flares_at_the_flare_height(small):
    """On the course (within the dead band) no turn is asked and the brakes stay off; at
    the flare height both brakes are pulled toward the flare's, evenly, and the phase is
    FLARE from then on."""
    _, gp, lp = small
    steer = law("course").steer
    gs = np.zeros(GUIDANCE_STATE.size)
    for _ in range(10):
        steer(_nav(89.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.RATE_CMD] == 0.0
    low = gp[GP.GROUND] + gp[GP.REACH] + 0.5 * gp[GP.FLARE_HEIGHT]
    for _ in range(10):
        steer(_nav(0.0, altitude=low), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == FLARE
    assert gs[GS.RATE_CMD] == 0.0  # no turn in the flare, off course as it is
    assert gs[GS.BRAKE_L] == pytest.approx(gs[GS.BRAKE_R], abs=1e-12)
    assert gs[GS.BRAKE_L] > 0.5 * gp[GP.FLARE_BRAKE]


def test_the_course_law_needs_its_course():
    """Without `[guidance] course_deg` the law is refused naming the key."""
    with pytest.raises(InputError, match="course_deg"):
        law_params("course", GuidanceSettings(law="course"), guidance_params_stub())


def guidance_params_stub() -> np.ndarray:
    gp = GUIDANCE_PARAMS.zeros()
    gp[GP.AIRSPEED], gp[GP.SINK], gp[GP.TURN_RATE] = 10.0, 3.0, 0.2
    return gp


def test_a_drop_flown_by_the_course_law_holds_its_course(small):
    """The small system released heading north, the course east, in a 4 m/s wind from
    the south: it turns onto the course and holds it over the ground, the wind crossing
    it (the course from GNSS velocity, not the heading: the canopy crabs into the wind),
    within 3° over the last two thirds of the descent, and lands."""
    model, gp, lp = small
    wind = WindProfile(np.array([-100.0, 20_000.0]), np.array([[4.0, 0, 0], [4.0, 0, 0]]))
    x0, _ = model.equilibrium(0.0, H0, heading=0.0)
    f = fly(model, x0, gp, wind=wind, duration=1500.0, record_every=25, guidance_law="course",
            lp=lp)  # fmt: skip
    assert f.status[0] == 1
    s = f.states[0][f.valid[0]]
    late = s[len(s) // 3 : -5]
    from ramair.mission.gnc.navigation import ground_velocity

    courses = np.array([math.degrees(math.atan2(*ground_velocity(x)[1::-1])) for x in late])
    assert np.max(np.abs(courses - 90.0)) < 3.0
    headings = np.degrees(late[:, S6.PSI]) % 360.0
    assert np.median(headings) > 95.0  # crabbed into the wind from the south


def test_a_mission_file_sets_the_course():
    """`[guidance] law = "course"` with `course_deg` reads from a mission's tables, in
    degrees; out of 0–360 it is refused naming the key."""
    s = GuidanceSettings.from_tables({"law": "course", "course_deg": 270.0}, {})
    assert s.law == "course" and s.course == pytest.approx(math.radians(270.0))
    with pytest.raises(InputError, match=r"guidance\.course_deg"):
        GuidanceSettings.from_tables({"law": "course", "course_deg": 400.0}, {})
    assert replace(s, course=None).course is None


# --- the phased law's decisions -------------------------------------------------------------

ORACLE = GuidanceSettings(navigation="true")


@pytest.fixture(scope="module")
def phased(small):
    from ramair.mission.gnc.laws.phased import PP

    model, _, _ = small
    gp = guidance_params(model, ORACLE, 0.0)
    return gp, law_params("phased", ORACLE, gp), PP


def _start(gp, n: float, e: float, h: float = H0) -> np.ndarray:
    from ramair.mission.gnc.start import start_guidance_at

    gs = np.zeros(GUIDANCE_STATE.size)
    start_guidance_at(n, e, h, gp, gs)
    return gs


def _at(n, e, h, course_deg, speed=10.0):
    nav = _nav(course_deg, h, speed)
    nav[0], nav[1] = n, e
    return nav


def test_the_phased_law_homes_on_the_loiter_point_then_loiters(phased):
    """Released 4 km north of the target in calm air: the final leg's line is the line to
    the target (south), the loiter point L its length north of the target; far from L it
    homes (the course asked is the bearing to L), within a half width of L with height to
    spare it loiters."""
    gp, lp, PP = phased
    steer = law("phased").steer
    gs = _start(gp, 4000.0, 0.0)
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == (-1.0, 0.0)
    assert gs[GS.PHASE] == HOMING
    steer(_at(4000.0, 500.0, H0, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == HOMING
    leg = lp[PP.FINAL_LEG]
    assert gs[GS.COURSE_CMD] == pytest.approx(math.atan2(0.0 - 500.0, leg - 4000.0))
    steer(_at(leg + 0.5 * lp[PP.HALF_WIDTH], 0.0, H0, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == 1  # LOITER


def test_the_phased_law_turns_onto_the_final_when_the_height_left_is_what_it_needs(phased):
    """At the loiter point with less height than the final leg needs (its glide at the
    middle brake over the distance, and the turn margin at the sink), it is in its final;
    with more, it loiters on."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    steer = law("phased").steer
    leg = lp[PP.FINAL_LEG]
    # flying along the final line (south) at L: no turn toward the target to count
    needed = glide_height(gp, GLIDE_POINTS // 2, 0.0, leg) + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    ground = gp[GP.GROUND] + gp[GP.REACH]
    for height, phase in ((needed + 50.0, 1), (needed - 5.0, 2)):  # LOITER, FINAL
        gs = _start(gp, 4000.0, 0.0)
        gs[GS.PHASE] = 1.0
        steer(_at(leg, 0.0, ground + height, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
        assert gs[GS.PHASE] == phase, height


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_an_s_turn_reverses_through_the_final_direction(phased, side):
    """Loitering past the half width on one side of the wind line, flying away from it,
    the S-turn reverses: the side flips, and the turn asked is the one through the final
    direction (south here) — left from the west side flying west, right from the east side
    flying east — not the shorter way round, which would turn it back through the north."""
    gp, lp, PP = phased
    steer = law("phased").steer
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE], gs[GS.SIDE] = 1.0, side
    # the final direction is south: its right is west, so side +1 flies to the west
    east = -side * (half + 20.0)
    course = 270.0 if side > 0 else 90.0
    steer(_at(leg, east, H0, course), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.SIDE] == -side
    assert np.sign(gs[GS.RATE_CMD]) == -side  # + turns right


def test_the_phased_law_out_of_reach_flies_its_final_unbraked_to_the_target(phased):
    """Far from the target and low (no loiter, the final leg itself out of reach): it is
    in its final at once, aims at the target along the final line and pulls no glide
    brakes — the unbraked glide is its longest."""
    gp, lp, _ = phased
    steer = law("phased").steer
    gs = _start(gp, 4000.0, 0.0)
    ground = gp[GP.GROUND] + gp[GP.REACH]
    for _ in range(10):
        steer(_at(4000.0, 0.0, ground + 200.0, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == 2  # FINAL
    assert abs(math.cos(gs[GS.COURSE_CMD]) + 1.0) < 1e-4  # south, to the target
    assert gs[GS.BRAKE_L] == gs[GS.BRAKE_R] == 0.0


def test_the_phased_law_flares_at_the_flare_height(phased):
    """At the flare height the phase is FLARE and both brakes go toward the flare's."""
    gp, lp, _ = phased
    steer = law("phased").steer
    gs = _start(gp, 10.0, 0.0, 0.0)
    gs[GS.PHASE] = 2.0
    low = gp[GP.GROUND] + gp[GP.REACH] + 0.5 * gp[GP.FLARE_HEIGHT]
    for _ in range(10):
        steer(_at(10.0, 0.0, low, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == FLARE
    assert min(gs[GS.BRAKE_L], gs[GS.BRAKE_R]) > 0.5 * gp[GP.FLARE_BRAKE]


def test_far_past_the_target_in_a_wind_the_final_turns_back(phased):
    """In its final into a wind from the south, past the target by more than a half width
    along the line (the wind turned since the final began): the course asked is back to
    the target, not on along the line."""
    gp, lp, PP = phased
    steer = law("phased").steer
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    gs[GS.FINAL_N], gs[GS.FINAL_E] = -1.0, 0.0  # the final flies south, into a southerly
    past = -(lp[PP.HALF_WIDTH] + 200.0)  # south of the target, beyond it along the line
    ground = gp[GP.GROUND] + gp[GP.REACH]
    steer(_at(past, 0.0, ground + 300.0, 180.0), 0.2, 3.0, 0.0, lp, gp, gs)
    assert gs[GS.COURSE_CMD] == pytest.approx(0.0, abs=math.radians(1.0))  # north, back


def test_the_homing_law_turns_at_the_largest_rate_outside_its_dead_band(small):
    """Homing: the course to the target off by more than the dead band, the largest rate
    asked inside the spiral boundary, toward it; inside the dead band none."""
    model, _, _ = small
    settings = GuidanceSettings(law="homing", navigation="true")
    gp = guidance_params(model, settings, 0.0)
    lp = law_params("homing", settings, gp)
    steer = law("homing").steer
    gs = _start(gp, 4000.0, 0.0)
    steer(_at(4000.0, 0.0, H0, 90.0), 0.2, 0.0, 0.0, lp, gp, gs)  # target to its right
    limit = min(gp[GP.MAX_RATE], 0.85 * gp[GP.SPIRAL_ACCEL] / 10.0)
    assert gs[GS.RATE_CMD] == pytest.approx(limit)
    assert gs[GS.BRAKE_R] > 0.0 == gs[GS.BRAKE_L]
    steer(_at(4000.0, 0.0, H0, 181.0), 0.2, 0.0, 0.0, lp, gp, gs)  # within 2°
    assert gs[GS.RATE_CMD] == 0.0
    steer(_at(4000.0, 0.0, H0, 270.0), 0.2, 0.0, 0.0, lp, gp, gs)  # to its left
    assert gs[GS.RATE_CMD] == pytest.approx(-limit)


def _high_ground(gp):
    """The same parameters over ground at 1,000 m MSL (what the laws read as height is
    above it), the payload 8 m below the canopy and the flare at 5 m: round numbers, so
    that a height at the flare height is exactly it."""
    gp = gp.copy()
    gp[GP.GROUND], gp[GP.REACH], gp[GP.FLARE_HEIGHT] = 1000.0, 8.0, 5.0
    return gp


def _first_brake(gp, deflection: float, dt: float = 0.2) -> float:
    """A brake line's travel in one control period from rest toward `deflection` (rad):
    the lag's share of it, at most the line speed's."""
    want = min(abs(deflection), gp[GP.MAX_ASYM], gp[GP.BRAKE_MAX])
    return min((1.0 - math.exp(-dt / gp[GP.LAG])) * want, gp[GP.BRAKE_RATE] * dt)


def test_the_homing_law_by_hand(small):
    """Over ground at 1,000 m, 3,000 m above it, 4 km north and 300 m east of the target,
    flying north at 20 m/s through the air in a wind of (3, 4) m/s (north, east) and
    descending: the target is behind, a little to the right of the tail, so the largest
    rate inside the spiral boundary at that airspeed is asked to the right, and the right
    brake moves by the feedforward's deflection at this height's true airspeed; at the
    flare height exactly, the flare."""
    from ramair.mission.gnc.control import rate_limit
    from ramair.mission.gnc.glide import air_ratio

    model, _, _ = small
    settings = GuidanceSettings(law="homing", navigation="true")
    gp = _high_ground(guidance_params(model, settings, 0.0))
    lp = law_params("homing", settings, gp)
    steer = law("homing").steer
    gs = _start(gp, 4000.0, 300.0, 4000.0)
    nav = _at(4000.0, 300.0, 4000.0, 0.0)
    nav[3], nav[4], nav[5] = 20.0 + 3.0, 4.0, 4.5  # the air's 20 m/s north, the wind, sink
    steer(nav, 0.2, 3.0, 4.0, lp, gp, gs)
    limit = rate_limit(gp, 20.0)
    assert limit < gp[GP.MAX_RATE]  # the spiral boundary's, at 20 m/s of airspeed
    assert gs[GS.RATE_CMD] == pytest.approx(limit)
    assert gs[GS.COURSE_CMD] == pytest.approx(math.atan2(-300.0, -4000.0))
    gain = gp[GP.RATE_GAIN] / air_ratio(gp, 4000.0)
    assert air_ratio(gp, 4000.0) > 1.1
    assert gs[GS.BRAKE_R] == pytest.approx(_first_brake(gp, gain * limit))
    assert gs[GS.BRAKE_L] == 0.0
    flare = gp[GP.GROUND] + gp[GP.REACH] + gp[GP.FLARE_HEIGHT]
    steer(_at(10.0, 0.0, flare, 180.0), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == FLARE


def test_the_course_law_by_hand(small):
    """Over ground at 1,000 m: 10° off its course, the rate asked is the course gain times
    the error (inside every limit); some 80° off, flying north at 20 m/s through the air
    in a wind of (3, 4) m/s and descending, the spiral boundary's rate at that airspeed; at
    the flare height
    exactly, the flare."""
    from ramair.mission.gnc.control import rate_limit

    model, _, _ = small
    gp = _high_ground(guidance_params(model, COURSE, 0.0))
    lp = law_params("course", COURSE, gp)
    steer = law("course").steer
    high = gp[GP.GROUND] + 3000.0
    gs = np.zeros(GUIDANCE_STATE.size)
    steer(_nav(80.0, high), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.RATE_CMD] == pytest.approx(COURSE.course_gain * math.radians(10.0))
    gs = np.zeros(GUIDANCE_STATE.size)
    nav = _nav(0.0, high)
    nav[3], nav[4], nav[5] = 20.0 + 3.0, 4.0, 4.5  # the air's 20 m/s north, the wind, sink
    steer(nav, 0.2, 3.0, 4.0, lp, gp, gs)
    assert gs[GS.RATE_CMD] == pytest.approx(rate_limit(gp, 20.0))
    assert rate_limit(gp, 20.0) < min(gp[GP.MAX_RATE], COURSE.course_gain * math.pi / 2)
    flare = gp[GP.GROUND] + gp[GP.REACH] + gp[GP.FLARE_HEIGHT]
    steer(_nav(0.0, flare), 0.2, 0.0, 0.0, lp, gp, gs)
    assert gs[GS.PHASE] == FLARE
