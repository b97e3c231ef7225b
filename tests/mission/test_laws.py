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
COURSE = GuidanceSettings(
    law="course", law_settings={"course": math.radians(90.0)}, navigation="true"
)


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
    assert s.law == "course" and s.law_setting("course") == pytest.approx(math.radians(270.0))
    with pytest.raises(InputError, match=r"guidance\.course_deg"):
        GuidanceSettings.from_tables({"law": "course", "course_deg": 400.0}, {})
    assert replace(s, law_settings={}).law_setting("course") is None


def test_each_law_reads_its_own_settings_and_refuses_another_laws():
    """A law's own `[guidance]` keys (its LawSettings) are read for it alone: the phased
    law's defaults when the file leaves them out, the file's in SI; the course law's key
    under the phased law, or the phased law's under homing, is refused naming the key and
    the law that reads it; a setting the law does not declare is refused by name."""
    s = GuidanceSettings.from_tables({"turn_margin_s": 12.0, "final_leg_m": 400.0}, {})
    assert (s.law_setting("turn_margin"), s.law_setting("final_leg")) == (12.0, 400.0)
    assert GuidanceSettings().law_setting("calm_wind") == 0.5
    assert GuidanceSettings().law_setting("half_width") is None
    with pytest.raises(InputError, match=r"guidance\.course_deg.*the law course does"):
        GuidanceSettings.from_tables({"course_deg": 90.0}, {})
    with pytest.raises(InputError, match=r"guidance\.turn_margin_s.*the law phased does"):
        GuidanceSettings.from_tables({"law": "homing", "turn_margin_s": 8.0}, {})
    with pytest.raises(InputError, match=r"guidance\.final_leg_m"):
        GuidanceSettings.from_tables({"final_leg_m": 1.0}, {})
    with pytest.raises(InputError, match=r"takes no such setting"):
        GuidanceSettings(law="homing").law_setting("final_leg")
    with pytest.raises(InputError, match=r"takes no such setting"):
        GuidanceSettings().with_law_settings(course=1.0)
    assert GuidanceSettings().with_law_settings(final_leg=300.0).law_setting("final_leg") == 300.0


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


# --- the phased law's decisions, branch by branch ------------------------------------------


def _loitering(gp, side: float = 1.0) -> np.ndarray:
    """A guidance state loitering, its final flying south (the target's line from the north
    in calm air), on S-turn side `side`."""
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE], gs[GS.SIDE] = 1.0, side
    return gs


def test_the_phased_parameters_by_default_and_from_a_forecast(small):
    """Without settings, the final leg is FINAL_TIME of the unbraked glide and the S-turns'
    half width the turn's diameter at the rate reached; with a forecast wind linear in
    height, the final's wind is its mean over the final's layer (the leg at the unbraked
    slope) and the near wind its mean over the next layer up: both by hand."""
    from ramair.mission.gnc.laws.phased import FINAL_TIME, NEAR, PP

    model, _, _ = small
    gp = guidance_params(model, ORACLE, 0.0)
    lp = law_params("phased", ORACLE, gp)
    u0, w0, rate = gp[GP.AIRSPEED], gp[GP.SINK], gp[GP.TURN_RATE]
    assert lp[PP.FINAL_LEG] == pytest.approx(FINAL_TIME * u0)
    assert lp[PP.HALF_WIDTH] == pytest.approx(2.0 * u0 / rate)
    assert lp[PP.FINAL_WIND_KNOWN] == 0.0
    chosen = ORACLE.with_law_settings(final_leg=600.0, half_width=90.0)
    lp = law_params("phased", chosen, gp)
    assert (lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]) == (600.0, 90.0)
    assert lp[PP.DEAD_BAND] == ORACLE.dead_band and lp[PP.COURSE_GAIN] == ORACLE.course_gain
    # north 2 + 0.01 h, east −1 − 0.002 h (m/s, h in m above the ground at 0)
    forecast = WindProfile(np.array([0.0, 4000.0]), np.array([[2.0, -1.0, 0.0], [42.0, -9.0, 0.0]]))
    lp = law_params("phased", ORACLE, gp, forecast)
    layer = FINAL_TIME * u0 * w0 / u0
    assert lp[PP.FINAL_LAYER] == pytest.approx(layer)
    assert lp[PP.FINAL_WIND_KNOWN] == 1.0
    assert lp[PP.FINAL_WIND_N] == pytest.approx(2.0 + 0.01 * layer / 2)
    assert lp[PP.FINAL_WIND_E] == pytest.approx(-1.0 - 0.002 * layer / 2)
    middle = 0.5 * (1.0 + NEAR) * layer
    assert lp[PP.NEAR_WIND_N] == pytest.approx(2.0 + 0.01 * middle)
    assert lp[PP.NEAR_WIND_E] == pytest.approx(-1.0 - 0.002 * middle)


def test_the_final_direction_into_the_wind_or_in_calm_air_toward_the_target(phased):
    """Into the wind (toward where the air comes from) at or above the calm wind; below it
    kept as it is, or taken from the canopy to the target, north when over it."""
    from ramair.mission.gnc.laws.phased import set_final_direction

    _, lp, PP = phased
    calm = lp[PP.CALM_WIND]
    gs = np.zeros(GUIDANCE_STATE.size)
    set_final_direction(100.0, 0.0, 0.0, -calm, lp, gs, True)  # blowing west: into it, east
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx((0.0, 1.0))
    set_final_direction(100.0, 0.0, 0.5 * calm, 0.0, lp, gs, True)  # calm: kept
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx((0.0, 1.0))
    set_final_direction(300.0, -400.0, 0.5 * calm, 0.0, lp, gs, False)  # to the target
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx((-0.6, 0.8))
    set_final_direction(0.5, 0.5, 0.0, 0.0, lp, gs, False)  # over it
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == (1.0, 0.0)


def test_aloft_the_final_is_planned_by_the_forecasts_low_wind_and_near_it_corrected(phased):
    """Homing high up in a wind from the north, with a forecast whose final wind blows from
    the west: the final's direction is into the forecast's wind (west), not the wind met
    aloft. Within NEAR final layers of the ground, the forecast's final wind is corrected
    by the wind met less the forecast's there: met (−3, 4) m/s, near (0, 2), final (0, 5)
    → (−3, 7), and the final aims into that."""
    from ramair.mission.gnc.laws.phased import NEAR

    gp, lp, PP = phased
    lp = lp.copy()
    lp[PP.FINAL_WIND_KNOWN], lp[PP.FINAL_LAYER] = 1.0, 100.0
    lp[PP.FINAL_WIND_N], lp[PP.FINAL_WIND_E] = 0.0, 5.0
    lp[PP.NEAR_WIND_N], lp[PP.NEAR_WIND_E] = 0.0, 2.0
    ground = gp[GP.GROUND] + gp[GP.REACH]
    gs = _start(gp, 4000.0, 0.0)
    steer(gp, lp, gs, _at(4000.0, 0.0, ground + 2000.0, 180.0), -8.0, 0.0)
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx((0.0, -1.0))
    gs = _start(gp, 4000.0, 0.0)
    steer(gp, lp, gs, _at(4000.0, 0.0, ground + NEAR * 100.0 - 1.0, 180.0), -3.0, 4.0)
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx(
        (3.0 / math.hypot(3.0, 7.0), -7.0 / math.hypot(3.0, 7.0))
    )
    gs = _start(gp, 4000.0, 0.0)  # in its final the direction is not replanned
    gs[GS.PHASE] = 2.0
    steer(gp, lp, gs, _at(4000.0, 0.0, ground + 2000.0, 180.0), -8.0, 0.0)
    assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == (-1.0, 0.0)


def steer(gp, lp, gs, nav, wind_n=0.0, wind_e=0.0):
    law("phased").steer(nav, 0.2, wind_n, wind_e, lp, gp, gs)


def test_a_loiter_blown_beyond_the_leash_goes_back_to_the_loiter_point(phased):
    """Loitering more than LEASH half widths from L: the course asked is the bearing to L;
    within it, an S-turn leg."""
    from ramair.mission.gnc.laws.phased import LEASH

    gp, lp, PP = phased
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    gs = _loitering(gp)
    e = -(LEASH * half + 10.0)  # west of L
    steer(gp, lp, gs, _at(leg + 30.0, e, H0, 0.0))
    assert gs[GS.COURSE_CMD] == pytest.approx(math.atan2(-e, leg - (leg + 30.0)))
    gs = _loitering(gp)
    steer(gp, lp, gs, _at(leg + 30.0, -(LEASH * half - 10.0), H0, 0.0))
    # beyond the half width on side +1 (west): the side flips, the leg runs east, leaning
    # back south toward L by atan(30 m / half width)
    assert gs[GS.SIDE] == -1.0
    assert gs[GS.COURSE_CMD] == pytest.approx(0.5 * math.pi - math.atan2(-30.0, half))


def test_an_s_turn_leg_runs_across_the_wind_leaning_back_toward_the_loiter_point(phased):
    """On S-turn side +1 (the right of the final direction, south: west), 40 m past L
    toward the target and 20 m across: the leg's course is west (the final direction
    turned right by 90°) leaning back north by atan(40 / half width); on side −1, east
    leaning back the same way."""
    gp, lp, PP = phased
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    lean = math.atan2(40.0, half)
    for side, cross_e, base in ((1.0, -20.0, -0.5 * math.pi), (-1.0, 20.0, 0.5 * math.pi)):
        gs = _loitering(gp, side)
        steer(gp, lp, gs, _at(leg - 40.0, cross_e, H0, 180.0))
        assert gs[GS.SIDE] == side  # inside the half width: no reversal
        assert gs[GS.COURSE_CMD] == pytest.approx(base + side * lean)


def test_in_a_wind_near_the_airspeed_the_loiter_faces_it(phased):
    """Loitering where the wind is more than STRONG_WIND of the airspeed (8 m/s from the
    south against 10 m/s through the air): the course asked is into the wind met, turned
    toward the wind line through L by atan(cross / half width) — not an S-turn."""
    from ramair.mission.gnc.laws.phased import STRONG_WIND

    gp, lp, PP = phased
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    nav = _at(leg, -30.0, H0, 180.0, speed=2.0)  # 10 m/s south through the air, 2 over
    assert 8.0 > STRONG_WIND * 10.0
    gs = _loitering(gp)
    steer(gp, lp, gs, nav, 8.0, 0.0)
    fn, fe = gs[GS.FINAL_N], gs[GS.FINAL_E]  # into the wind: south
    assert (fn, fe) == pytest.approx((-1.0, 0.0))
    cross = -30.0 * fn  # right of the final direction (south): 30 m west of L is right
    expected = math.atan2(0.0, -1.0) - math.atan2(cross, half)
    assert math.cos(gs[GS.COURSE_CMD] - expected) == pytest.approx(1.0)


def test_the_final_joins_its_line_into_the_wind_converging_and_no_sharper_on_the_approach(
    phased,
):
    """In its final into a wind from the south (flying south, the target 600 m ahead), 40 m
    east of the line: the course asked is along the line, turned back onto it by
    atan(cross / max(half the distance ahead, 30 m)); on the approach (the last turn margin
    above the flare) that intercept is at most INTERCEPT."""
    from ramair.mission.gnc.laws.phased import INTERCEPT, LOOK_AHEAD

    gp, lp, PP = phased
    ground = gp[GP.GROUND] + gp[GP.REACH]
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    height = 0.8 * glide_height(gp, GLIDE_POINTS - 1, -3.0, 600.0)  # no weave: less than
    assert height > gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]  # its steepest
    steer(gp, lp, gs, _at(600.0, 40.0, ground + height, 180.0), 3.0, 0.0)
    cross = -600.0 * 0.0 + 40.0 * -1.0
    expected = math.atan2(0.0, -1.0) - math.atan2(cross, LOOK_AHEAD * 600.0)
    assert math.cos(gs[GS.COURSE_CMD] - expected) == pytest.approx(1.0, abs=1e-9)
    approach = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    steer(gp, lp, gs, _at(40.0, 40.0, ground + approach - 1.0, 180.0), 3.0, 0.0)
    assert math.cos(gs[GS.COURSE_CMD] - (math.pi + INTERCEPT)) == pytest.approx(1.0)


def test_just_past_the_target_into_the_wind_the_final_flies_on_along_its_line(phased):
    """In its final into a wind from the south, on the approach 50 m past the target
    along the line (less than a half width): straight on along the line (south), not back."""
    gp, lp, PP = phased
    ground = gp[GP.GROUND] + gp[GP.REACH]
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    assert 50.0 < lp[PP.HALF_WIDTH]
    approach = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    steer(gp, lp, gs, _at(-50.0, 0.0, ground + approach - 1.0, 180.0), 3.0, 0.0)
    assert math.cos(gs[GS.COURSE_CMD] - math.pi) == pytest.approx(1.0)


def test_with_height_to_spare_the_final_weaves_and_reverses_at_half_the_half_width(phased):
    """In its final in calm air, on course to the target 800 m south with twice the height
    its steepest glide needs: the course asked is off the bearing by β, cos β = steepest /
    height, at most MAX_WEAVE, to the side of the state; past half a half width to that
    side, the side flips."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.laws.phased import MAX_WEAVE
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    ground = gp[GP.GROUND] + gp[GP.REACH]
    steepest = glide_height(gp, GLIDE_POINTS - 1, 0.0, 800.0)
    for ratio in (1.2, 3.0):
        height = ratio * steepest
        gs = _start(gp, 4000.0, 0.0)
        gs[GS.PHASE], gs[GS.SIDE] = 2.0, 1.0
        steer(gp, lp, gs, _at(800.0, 0.0, ground + height, 180.0))
        beta = min(math.acos(1.0 / ratio), MAX_WEAVE)
        assert math.cos(gs[GS.COURSE_CMD] - (math.pi + beta)) == pytest.approx(1.0)
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE], gs[GS.SIDE] = 2.0, 1.0
    # the final line runs south: its right is west; side +1 past half a half width west
    steer(gp, lp, gs, _at(800.0, -(0.5 * lp[PP.HALF_WIDTH] + 5.0), ground + 3 * steepest, 180.0))
    assert gs[GS.SIDE] == -1.0


def test_the_final_on_course_brakes_for_its_glide_slope_and_not_while_turning(phased):
    """In its final in calm air, on course 800 m north of the target with more height than
    the unbraked glide spends (less than the steepest): both brakes move alike toward the
    glide's deflection for the distance to the approach's start; 30° off course, none."""
    from ramair.mission.gnc.glide import glide_brake, glide_height, glide_speed2
    from ramair.mission.gnc.layout import G0, GLIDE_POINTS

    gp, lp, PP = phased
    ground = gp[GP.GROUND] + gp[GP.REACH]
    lo = glide_height(gp, 0, 0.0, 800.0)
    hi = glide_height(gp, GLIDE_POINTS - 1, 0.0, 800.0)
    height = 0.5 * (lo + hi)
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    steer(gp, lp, gs, _at(800.0, 0.0, ground + height, 180.0))
    release = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    dive = 0.5 * (glide_speed2(gp, 0.0) - glide_speed2(gp, 0.0)) / G0
    last = (release - dive) * max(gp[GP.GLIDE_U], 0.5) / gp[GP.GLIDE_W]
    sym = glide_brake(gp, 0.0, 800.0 - last, height - release)
    assert 0.0 < sym < gp[GP.GLIDE_BRAKE]
    blend = 1.0 - math.exp(-0.2 / gp[GP.LAG]) if gp[GP.LAG] > 0.0 else 1.0
    first = min(blend * min(sym, gp[GP.BRAKE_MAX]), gp[GP.BRAKE_RATE] * 0.2)
    assert gs[GS.BRAKE_L] == pytest.approx(first)
    assert gs[GS.BRAKE_R] == pytest.approx(gs[GS.BRAKE_L])
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    steer(gp, lp, gs, _at(800.0, 0.0, ground + height, 150.0))
    assert min(gs[GS.BRAKE_L], gs[GS.BRAKE_R]) == 0.0


def test_inside_the_dead_band_no_turn_is_asked_and_outside_it_the_gain_times_the_error(phased):
    """Homing toward L with its course off the bearing by less than the dead band: no turn
    asked; off by 5°, the course gain times the error (inside the limits), the turn toward
    the bearing."""
    gp, lp, PP = phased
    leg = lp[PP.FINAL_LEG]
    gs = _start(gp, 4000.0, 0.0)
    bearing = math.degrees(math.atan2(0.0, leg - 4000.0))  # south
    half_band = 0.5 * math.degrees(lp[PP.DEAD_BAND])
    steer(gp, lp, gs, _at(4000.0, 0.0, H0, bearing - half_band))
    assert gs[GS.RATE_CMD] == 0.0
    steer(gp, lp, gs, _at(4000.0, 0.0, H0, bearing - 5.0))
    assert gs[GS.RATE_CMD] == pytest.approx(lp[PP.COURSE_GAIN] * math.radians(5.0))


# a final direction off the axes, so that north and east parts cannot be swapped unseen
DIAGONAL = (-0.6, 0.8)  # the final flies south-east, into a wind from the south-east


def _aimed_along(gp, direction, phase: float) -> np.ndarray:
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = phase
    gs[GS.FINAL_N], gs[GS.FINAL_E] = direction
    return gs


def _moving(n, e, h, course_n, course_e, air=10.0, wind=(0.0, 0.0)):
    """A navigation solution at (n, e, h) heading along the unit vector (course_n,
    course_e) at `air` m/s through the air, in `wind` (m/s)."""
    nav = _at(n, e, h, 0.0)
    nav[3], nav[4] = air * course_n + wind[0], air * course_e + wind[1]
    return nav


def test_the_head_wind_on_the_final_is_the_wind_along_its_line(phased):
    """Loitering at L in a wind of 4 m/s from the direction (−0.6, 0.8) — the final into it
    along that line: the final needs the glide over the leg into a 4 m/s head wind (north
    and east parts both counted) and the turn margin; 5 m below that it is in its final,
    5 m above it loiters on."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    fn, fe = DIAGONAL
    wind = (-4.0 * fn, -4.0 * fe)
    leg = lp[PP.FINAL_LEG]
    needed = glide_height(gp, GLIDE_POINTS // 2, 4.0, leg) + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    ground = gp[GP.GROUND] + gp[GP.REACH]
    for height, phase in ((needed + 5.0, 1), (needed - 5.0, 2)):
        gs = _aimed_along(gp, DIAGONAL, 1.0)
        nav = _moving(-leg * fn, -leg * fe, ground + height, fn, fe, wind=wind)
        steer(gp, lp, gs, nav, *wind)
        assert (gs[GS.FINAL_N], gs[GS.FINAL_E]) == pytest.approx(DIAGONAL)
        assert gs[GS.PHASE] == phase, height


def test_the_height_the_final_needs_counts_the_turn_toward_the_target(phased):
    """At L in calm air flying north, away from the target (south): the final needs the
    half turn at the reachable turn rate as well, at the unbraked sink; 5 m below that it
    turns in, 5 m above it loiters on."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    leg = lp[PP.FINAL_LEG]
    turn = math.pi / gp[GP.TURN_RATE]
    needed = glide_height(gp, GLIDE_POINTS // 2, 0.0, leg)
    needed += gp[GP.SINK] * (turn + lp[PP.TURN_MARGIN])
    ground = gp[GP.GROUND] + gp[GP.REACH]
    for height, phase in ((needed + 5.0, 1), (needed - 5.0, 2)):
        gs = _loitering(gp)
        steer(gp, lp, gs, _at(leg, 0.0, ground + height, 0.0))
        assert gs[GS.PHASE] == phase, height


def test_the_strong_wind_loiter_on_a_diagonal_wind_line(phased):
    """Loitering 30 m north and 40 m east of L in 8 m/s from (−0.6, 0.8) against 10 m/s
    through the air: into the wind, turned back toward the wind line through L by
    atan(cross / half width), cross its distance right of the final direction (−48 m)."""
    gp, lp, PP = phased
    fn, fe = DIAGONAL
    wind = (-8.0 * fn, -8.0 * fe)
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    gs = _aimed_along(gp, DIAGONAL, 1.0)
    nav = _moving(-leg * fn + 30.0, -leg * fe + 40.0, H0, fn, fe, wind=wind)
    steer(gp, lp, gs, nav, *wind)
    cross = -30.0 * fe + 40.0 * fn
    assert cross == pytest.approx(-48.0)
    expected = math.atan2(fe, fn) - math.atan2(cross, half)
    assert math.cos(gs[GS.COURSE_CMD] - expected) == pytest.approx(1.0, abs=1e-12)


def test_an_s_turn_leg_on_a_diagonal_final(phased):
    """Loitering in calm air with the final along (−0.6, 0.8), 40 m past L toward the
    target and 20 m to its right, on side +1: the leg runs to the right of the final
    direction, leaning back toward L by atan(40 / half width)."""
    gp, lp, PP = phased
    fn, fe = DIAGONAL
    right = (-fe, fn)
    leg, half = lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH]
    gs = _aimed_along(gp, DIAGONAL, 1.0)
    gs[GS.SIDE] = 1.0
    n = -leg * fn + 40.0 * fn + 20.0 * right[0]
    e = -leg * fe + 40.0 * fe + 20.0 * right[1]
    steer(gp, lp, gs, _moving(n, e, H0, *right))
    assert gs[GS.SIDE] == 1.0
    expected = math.atan2(right[1], right[0]) + math.atan2(40.0, half)
    assert gs[GS.COURSE_CMD] == pytest.approx(expected)


def test_near_the_target_the_final_looks_ahead_at_least_30_m(phased):
    """In its final into a wind along (−0.6, 0.8), 40 m short of the target along the
    line and 15 m right of it, below the steepest glide's height and above the approach
    (turn margin 0): the course along the line, turned back onto it by atan(15 / 30 m)
    — half the 40 m ahead is less than the 30 m the look-ahead keeps."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    lp = lp.copy()
    lp[PP.TURN_MARGIN] = 0.0
    fn, fe = DIAGONAL
    wind = (-3.0 * fn, -3.0 * fe)
    right = (-fe, fn)
    n, e = -40.0 * fn + 15.0 * right[0], -40.0 * fe + 15.0 * right[1]
    steepest = glide_height(gp, GLIDE_POINTS - 1, 3.0, math.hypot(n, e))
    assert steepest > gp[GP.FLARE_HEIGHT] + 2.0
    height = gp[GP.FLARE_HEIGHT] + 1.0
    gs = _aimed_along(gp, DIAGONAL, 2.0)
    nav = _moving(n, e, gp[GP.GROUND] + gp[GP.REACH] + height, fn, fe, wind=wind)
    steer(gp, lp, gs, nav, *wind)
    assert gs[GS.PHASE] == 2.0
    expected = math.atan2(fe, fn) - math.atan2(15.0, 30.0)
    assert math.cos(gs[GS.COURSE_CMD] - expected) == pytest.approx(1.0, abs=1e-12)


def test_the_weave_waits_until_the_canopy_is_aimed_at_the_target(phased):
    """In its final in calm air 800 m west of the target flying east, with three times the
    steepest glide's height: aimed, it weaves by MAX_WEAVE; flying north instead (90° off),
    it first turns toward the target, no weave."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.laws.phased import MAX_WEAVE
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, _ = phased
    ground = gp[GP.GROUND] + gp[GP.REACH]
    height = 3.0 * glide_height(gp, GLIDE_POINTS - 1, 0.0, 800.0)
    gs = _start(gp, 0.0, -800.0)
    gs[GS.PHASE], gs[GS.SIDE] = 2.0, 1.0
    steer(gp, lp, gs, _at(0.0, -800.0, ground + height, 90.0))
    assert gs[GS.COURSE_CMD] == pytest.approx(0.5 * math.pi + MAX_WEAVE)
    gs = _start(gp, 0.0, -800.0)
    gs[GS.PHASE], gs[GS.SIDE] = 2.0, 1.0
    steer(gp, lp, gs, _at(0.0, -800.0, ground + height, 0.0))
    assert gs[GS.COURSE_CMD] == pytest.approx(0.5 * math.pi)


def test_the_glide_brakes_by_hand_from_braked_into_a_head_wind(phased):
    """In its final on its line 800 m north of the target, into a 3 m/s head wind, its
    brakes at half the glide brake, the actuators made instant: the brakes go to exactly
    the glide control's deflection — for the distance less the last glide from the
    approach's start (its height less the dive from the brakes now to none), over the
    height left above the approach."""
    from ramair.mission.gnc.glide import glide_brake, glide_height, glide_speed2
    from ramair.mission.gnc.layout import G0, GLIDE_POINTS

    gp, lp, PP = phased
    gp = gp.copy()
    gp[GP.LAG], gp[GP.BRAKE_RATE] = 1e-9, 1e6  # each control period reaches what it asks
    ground = gp[GP.GROUND] + gp[GP.REACH]
    lo = glide_height(gp, 0, 3.0, 800.0)
    hi = glide_height(gp, GLIDE_POINTS - 1, 3.0, 800.0)
    height = 0.5 * (lo + hi)
    b0 = 0.5 * gp[GP.GLIDE_BRAKE]
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    gs[GS.BRAKE_L] = gs[GS.BRAKE_R] = b0
    steer(gp, lp, gs, _moving(800.0, 0.0, ground + height, -1.0, 0.0, wind=(3.0, 0.0)), 3.0)
    release = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    dive = 0.5 * (glide_speed2(gp, 0.0) - glide_speed2(gp, b0)) / G0
    assert dive > 0.0
    last = (release - dive) * (gp[GP.GLIDE_U] - 3.0) / gp[GP.GLIDE_W]
    sym = glide_brake(gp, 3.0, 800.0 - last, height - release)
    assert 0.0 < sym < gp[GP.GLIDE_BRAKE]
    assert gs[GS.BRAKE_L] == pytest.approx(sym, rel=1e-9)
    assert gs[GS.BRAKE_R] == pytest.approx(sym, rel=1e-9)


def test_in_its_final_the_law_flies_by_the_wind_met_not_the_forecasts(phased):
    """In its final, 800 m north and 100 m east of the target in calm air met, with a
    forecast final wind of 5 m/s: the forecast plans the final only before it; in it the
    calm met decides — the course is the bearing to the target, not onto the line."""
    from ramair.mission.gnc.glide import glide_height
    from ramair.mission.gnc.layout import GLIDE_POINTS

    gp, lp, PP = phased
    lp = lp.copy()
    lp[PP.FINAL_WIND_KNOWN], lp[PP.FINAL_LAYER] = 1.0, 10.0
    lp[PP.FINAL_WIND_N], lp[PP.FINAL_WIND_E] = 0.0, 5.0
    ground = gp[GP.GROUND] + gp[GP.REACH]
    height = 0.5 * glide_height(gp, GLIDE_POINTS - 1, 0.0, 806.0)
    gs = _start(gp, 4000.0, 0.0)
    gs[GS.PHASE] = 2.0
    steer(gp, lp, gs, _at(800.0, 100.0, ground + height, 180.0))
    assert gs[GS.COURSE_CMD] == pytest.approx(math.atan2(-100.0, -800.0))
