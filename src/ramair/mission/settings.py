"""The settings of a guided drop's guidance and control: the `[guidance]` and `[control]`
tables of a mission file, validated when it is read (`ramair.mission.flight` turns them
into the compiled guidance's parameters for a system)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

from ramair.errors import InputError, check_keys
from ramair.mission.gnc.laws import LAW_NAMES

#: The time step of a guided drop (s).
GUIDED_DT = 0.02
#: The keys of the `[control]` table; the others of GuidanceSettings.LIMITS are `[guidance]`'s.
CONTROL_KEYS = frozenset(
    {"period_s", "kp", "ki", "max_asym_deg", "brake_rate_deg_s", "lag_s", "max_rate_deg_s"}
)


#: The guidance laws of `[guidance] law`: every law of the registry (`ramair.mission.gnc.laws`;
#: docs/guidance.md says what each does).
LAWS = LAW_NAMES

#: `[navigation] source`: GNSS fixes and the onboard wind estimator (what a canopy has), or
#: the true state and the true wind at the canopy — an oracle, said so in every output.
NAVIGATION_SOURCES = ("gps", "true")


@dataclass(frozen=True)
class GuidanceSettings:
    """The `[guidance]` and `[control]` tables of a mission (SI, angles in rad); what is
    left out is worked out for the system (`guidance_params`). law_settings: the values
    of the keys the law alone reads (its `LawSetting`s; a mapping or (name, value) pairs),
    asked for by `law_setting`."""

    law: str = "phased"  # LAWS
    law_settings: tuple = ()
    flare_height: float | None = None  # default: the system's flare response
    dead_band: float = math.radians(2.0)
    course_gain: float = 0.5
    max_rate: float = math.radians(15.0)
    spiral_accel: float = 4.0
    control_period: float = 0.2
    kp: float = 1.0
    ki: float = 0.3
    max_asym: float = math.radians(45.0)
    brake_rate: float = math.radians(40.0)
    lag: float = 0.2
    flare_brake: float | None = None  # default: full brakes
    glide_brake: float = 0.5  # of full brakes: the final's glide control's range
    # [navigation]: "gps" (GNSS fixes and the onboard wind estimator, the default) or
    # "true" (the oracle: the true state and the true wind at the canopy). The GNSS model's
    # defaults are a single-frequency receiver of the u-blox M8 class (docs/guidance.md)
    navigation: str = "gps"
    sigma_position: float = 2.1  # m, each horizontal axis: 2.5 m CEP
    sigma_altitude: float = 4.0  # m
    gnss_correlation: float = 300.0  # s
    sigma_velocity: float = 0.05  # m/s
    gps_period: float = 0.2  # s: 5 Hz
    latency: float = 0.1  # s
    # an AHRS heading of the VectorNav VN-100 class: 2° RMS, as a bias and noise
    sigma_heading: float = math.radians(1.5)
    heading_bias: float = math.radians(1.5)
    agl_range: float = 100.0  # m: a laser altimeter of the LightWare SF11 class
    sigma_agl: float = 0.1  # m
    # the wind estimator's prior: the forecast's error, and the glide table's airspeed
    est_sigma_wind: float = 2.0  # m/s, each horizontal component
    est_correlation: float = 1000.0  # m of height
    est_sigma_speed: float = 0.05  # of the glide table's airspeed
    est_noise: float = 0.5  # m/s
    seed: int = 0

    #: (field, file key, low, high, unit): the file's limits (the keys every law may read;
    #: a law's own are its `settings`).
    LIMITS: ClassVar[tuple] = (
        ("flare_height", "flare_height_m", 0.0, 200.0, "m"),
        ("dead_band", "dead_band_deg", 0.0, 45.0, "deg"),
        ("course_gain", "course_gain", 0.01, 10.0, "1/s"),
        ("max_rate", "max_rate_deg_s", 0.5, 90.0, "deg/s"),
        ("spiral_accel", "spiral_accel_m_s2", 0.5, 20.0, "m/s²"),
        ("control_period", "period_s", 0.02, 5.0, "s"),
        ("kp", "kp", 0.0, 20.0, ""),
        ("ki", "ki", 0.0, 20.0, "1/s"),
        ("max_asym", "max_asym_deg", 1.0, 120.0, "deg"),
        ("brake_rate", "brake_rate_deg_s", 1.0, 1000.0, "deg/s"),
        ("lag", "lag_s", 0.0, 10.0, "s"),
        ("flare_brake", "flare_brake_deg", 0.0, 120.0, "deg"),
        ("glide_brake", "glide_brake_fraction", 0.0, 1.0, ""),
    )
    DEGREES: ClassVar[frozenset] = frozenset(
        {"dead_band", "max_rate", "max_asym", "brake_rate", "flare_brake"}
    )

    #: The `[navigation]` table: (field, key, low, high, unit), beside `source`.
    NAVIGATION: ClassVar[tuple] = (
        ("sigma_position", "sigma_position_m", 0.0, 100.0, "m"),
        ("sigma_altitude", "sigma_altitude_m", 0.0, 200.0, "m"),
        ("gnss_correlation", "correlation_s", 0.0, 36000.0, "s"),
        ("sigma_velocity", "sigma_velocity_m_s", 0.0, 10.0, "m/s"),
        ("gps_period", "period_s", 0.02, 10.0, "s"),
        ("latency", "latency_s", 0.0, 2.0, "s"),
        ("sigma_heading", "sigma_heading_deg", 0.0, 30.0, "deg"),
        ("heading_bias", "heading_bias_deg", 0.0, 30.0, "deg"),
        ("agl_range", "altimeter_range_m", 0.0, 500.0, "m"),
        ("sigma_agl", "sigma_altimeter_m", 0.0, 10.0, "m"),
        ("est_sigma_wind", "wind_sigma_m_s", 0.1, 50.0, "m/s"),
        ("est_correlation", "wind_correlation_m", 10.0, 100000.0, "m"),
        ("est_sigma_speed", "airspeed_sigma_fraction", 0.0, 0.5, ""),
        ("est_noise", "airspeed_noise_m_s", 0.01, 10.0, "m/s"),
        ("seed", "seed", 0, 2**31 - 1, ""),
    )

    def __post_init__(self):
        pairs = self.law_settings
        pairs = pairs.items() if isinstance(pairs, dict) else pairs
        object.__setattr__(self, "law_settings", tuple(sorted((str(k), v) for k, v in pairs)))

    def law_setting(self, name: str):
        """The value of the law's own setting `name`: the file's, else the law's default
        (None: the law works one out). A name the law does not declare is refused."""
        from ramair.mission.gnc.laws import law

        declared = law(self.law).setting(name)
        return dict(self.law_settings).get(name, declared.default)

    def with_law_settings(self, **values) -> GuidanceSettings:
        """These settings with the law's own settings `values` (SI) set, each checked to be
        one the law declares."""
        from ramair.mission.gnc.laws import law

        for name in values:
            law(self.law).setting(name)
        return replace(self, law_settings={**dict(self.law_settings), **values})

    @classmethod
    def from_tables(
        cls, guidance: dict, control: dict, navigation: dict | None = None
    ) -> GuidanceSettings:
        """Settings from a mission's `[guidance]` and `[control]` tables (keys as LIMITS
        name them: CONTROL_KEYS in [control], the rest in [guidance])."""
        from ramair.mission.gnc.laws import law as law_of

        keys = {key: (name, low, high, unit) for name, key, low, high, unit in cls.LIMITS}
        values = {}
        law = cls.law
        if isinstance(guidance, dict) and "law" in guidance:
            guidance = dict(guidance)  # a copy: `law` is taken out of it
            law = guidance.pop("law")
            if law not in LAWS:
                raise InputError("guidance.law", law, f"must be one of {', '.join(LAWS)}")
            values["law"] = law
        if isinstance(guidance, dict):
            guidance = dict(guidance)  # a copy: the law's own keys are taken out of it
            values["law_settings"] = cls._law_values(law_of(law), guidance)
        for where, table, allowed in (
            ("guidance", guidance, set(keys) - CONTROL_KEYS),
            ("control", control, CONTROL_KEYS),
        ):
            if not isinstance(table, dict):
                raise InputError(where, table, f"must be a table ([{where}])")
            check_keys(table, allowed, where)
            values.update(cls._values(table, where, keys))
        if navigation is not None and not isinstance(navigation, dict):
            raise InputError("navigation", navigation, "must be a table ([navigation])")
        navigation = dict(navigation or {})  # a copy: `source` is taken out of it
        source = navigation.pop("source", cls.navigation)
        if source not in NAVIGATION_SOURCES:
            raise InputError(
                "navigation.source",
                source,
                "must be gps (GNSS and the wind estimator) or true (the oracle)",
            )
        values["navigation"] = source
        nav_keys = {key: (name, low, high, unit) for name, key, low, high, unit in cls.NAVIGATION}
        check_keys(navigation, set(nav_keys), "navigation")
        values.update(cls._values(navigation, "navigation", nav_keys))
        if "seed" in values:
            if values["seed"] != int(values["seed"]):
                raise InputError("navigation.seed", values["seed"], "must be a whole number")
            values["seed"] = int(values["seed"])
        period = values.get("control_period", cls.control_period)
        steps = period / GUIDED_DT
        if abs(steps - round(steps)) > 1e-9:
            raise InputError(
                "control.period_s", period, f"must be a whole number of {GUIDED_DT:g} s steps"
            )
        return replace(cls(), **values)

    @staticmethod
    def _law_values(chosen, guidance: dict) -> dict:
        """The chosen law's own keys taken out of `guidance`, validated; another law's key
        is refused, naming the law that reads it."""
        from ramair.mission.gnc.laws import LAW_NAMES, law

        own = {d.key: (d.name, d.low, d.high, d.unit) for d in chosen.settings}
        taken = {key: guidance.pop(key) for key in list(guidance) if key in own}
        for name in LAW_NAMES:
            if name == chosen.name:
                continue
            for declared in law(name).settings:
                if declared.key in guidance:
                    raise InputError(
                        f"guidance.{declared.key}",
                        guidance[declared.key],
                        f"the law {chosen.name} does not read it (the law {name} does)",
                    )
        degrees = {d.name for d in chosen.settings if d.degrees}
        return limited_values(taken, "guidance", own, degrees)

    @classmethod
    def _values(cls, table: dict, where: str, keys: dict) -> dict:
        return limited_values(table, where, keys, cls.DEGREES | {"sigma_heading", "heading_bias"})


def limited_values(table: dict, where: str, keys: dict, degrees=frozenset()) -> dict:
    """The numbers of a file's `table` by field name: keys maps each file key to (field,
    low, high, unit); a value that is not a number, or out of its limits, is refused naming
    `where.key`; fields in `degrees` are converted to radians."""
    values = {}
    for key, value in table.items():
        name, low, high, unit = keys[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"{where}.{key}", value, "must be a number")
        if not (math.isfinite(value) and low <= value <= high):
            raise InputError(f"{where}.{key}", value, f"must be {low:g} to {high:g} {unit}")
        values[name] = math.radians(value) if name in degrees else float(value)
    return values
