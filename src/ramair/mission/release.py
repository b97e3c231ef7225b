"""Release planning (§1): the computed air release point (CARP), the footprint of a release
point, the margin to the target, and the heights where the wind outruns the canopy."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ramair.environment import GeodeticPoint
from ramair.errors import AnalysisError, InputError
from ramair.frames import geodetic_to_ned, ned_to_geodetic
from ramair.mission.deployment import DeploymentPhase, deployment_phase
from ramair.mission.envelope import BrakeEnvelope, brake_envelope
from ramair.mission.geometry import GlideTable, glide_table, no_penetration_bands
from ramair.mission.mission import Mission
from ramair.quantities import Quantity, quantity


@dataclass(frozen=True)
class Plan:
    """A planned drop. Lengths in m; `drift` and `*_ned` are (north, east[, down]) offsets
    from the target; `no_penetration` are (bottom, top) bands, m MSL."""

    mission: Mission
    reachable: bool
    margin: float
    footprint_radius: float
    air_range: float
    drift: np.ndarray
    manoeuvre_height: float
    carp: GeodeticPoint
    release: GeodeticPoint
    release_ned: np.ndarray
    no_penetration: tuple[tuple[float, float], ...]
    table: GlideTable = field(repr=False)
    envelope: BrakeEnvelope | None = field(default=None, repr=False)
    lar: np.ndarray | None = field(default=None, repr=False)  # (m, 2) lat, lon
    deployment: DeploymentPhase | None = field(default=None, repr=False)
    warnings: tuple[str, ...] = ()

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("reachable", "target reachable"),
        quantity("margin_m", "margin (− : shortfall)", "m", 0),
        quantity("footprint_radius_m", "footprint radius R (above the approach height)", "m", 0),
        quantity("air_range_m", "glide range in the air mass, to the ground", "m", 0),
        quantity("manoeuvre_height_m", "manoeuvring height h_m", "m", 0),
        quantity("L_D", "lift-to-drag ratio L/D (zero brakes)", "", 3),
        quantity("drift_north_m", "wind drift, north", "m", 0),
        quantity("drift_east_m", "wind drift, east", "m", 0),
        quantity("drift_m", "wind drift", "m", 0),
        quantity("carp.lat", "CARP latitude", "deg", 6),
        quantity("carp.lon", "CARP longitude", "deg", 6),
        quantity("release.lat", "release latitude", "deg", 6),
        quantity("release.lon", "release longitude", "deg", 6),
        quantity("release.altitude_m", "release altitude", "m MSL", 0),
    )

    def to_dict(self) -> dict:
        from ramair import __version__

        return {
            "mission": self.mission.name,
            "reachable": self.reachable,
            "margin_m": self.margin,
            "footprint_radius_m": self.footprint_radius,
            "air_range_m": self.air_range,
            "drift_north_m": float(self.drift[0]),
            "drift_east_m": float(self.drift[1]),
            "drift_m": float(np.hypot(*self.drift)),
            "carp": self.carp.to_dict(),
            "release": self.release.to_dict(),
            "target": self.mission.target.to_dict(),
            "manoeuvre_height_m": self.manoeuvre_height,
            "L_D": self.table.L_D,
            "no_penetration": [{"bottom_m": b, "top_m": t} for b, t in self.no_penetration],
            "lar": [[float(a), float(b)] for a, b in self.lar] if self.lar is not None else [],
            "lar_margin_m": self.mission.lar_margin,
            "brake_gain_max_m": float(np.max(self.envelope.gain)) if self.envelope else 0.0,
            "deployment": self.phase.to_dict(),
            "brake_envelope": self.envelope.to_dict() if self.envelope else None,
            "inputs_sha256": self.mission.inputs_hash,
            "ramair_version": __version__,
            "warnings": list(self.warnings),
        }

    def margins(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        """The margin (m, negative: short) with which release points at offsets `north`,
        `east` (m from the target, any matching shapes) reach the target, brakes free: the
        LAR is where it is at least `lar_margin`. Vectorised: a 100 × 100 grid in ms."""
        g = np.stack([np.asarray(north, float), np.asarray(east, float)], axis=-1)
        return self.envelope.margin_at(-(g + self.phase.shift))

    def shown_quantities(self) -> tuple[Quantity, ...]:
        """What a table of this plan shows: the plan's quantities, then the deployment's
        (all of them when it was flown, h_d alone when it was given)."""
        phase = DeploymentPhase.QUANTITIES
        return self.QUANTITIES + (phase if self.phase.computed else phase[:1])

    def brake_summary(self) -> list[str]:
        """Where braking extends the reach and where the brakes held on shorten it, in
        words (one line each)."""
        if self.envelope is None:
            return []
        extends = self.envelope.extends()
        shortens = self.envelope.shortens()
        held = f"{np.degrees(self.envelope.held_brake):.0f}°"
        return [
            "braking extends the reach: "
            + ("; ".join(map(str, extends)) or "in no direction (zero brakes reach farthest)"),
            f"brakes held at {held} shorten the reach: "
            + ("; ".join(map(str, shortens)) or "in no direction"),
        ]

    @property
    def carp_ned(self) -> np.ndarray:
        """The CARP's (north, east, down) offset from the target, m: the target less the
        glide's drift and the deployment's shift."""
        m = self.mission
        return carp_offset(self.drift, self.phase.shift, m.release_altitude - m.target.altitude)

    @property
    def footprint_centre(self) -> np.ndarray:
        """(north, east) of the footprint's centre from the target, m: where the release
        point's glide ends with no steering."""
        return self.release_ned[:2] + self.phase.shift + self.drift

    @property
    def top(self) -> float:
        """Where the steady glide begins, m MSL: the release less the deployment's h_d."""
        return self.mission.release_altitude - self.phase.height_loss

    @property
    def phase(self) -> DeploymentPhase:
        return self.deployment or DeploymentPhase(
            self.mission.deployment.height_loss or 0.0, np.zeros(2), np.zeros(2)
        )

    def records(self) -> list[dict]:
        """The column of air as used, bottom to top: wind, density, u, w and the drift
        accumulated from the top of the glide down to each height (for CSV)."""
        t = self.table
        top = self.top
        drift = t.drift_below(top)
        from ramair.environment.wind import to_meteorological

        speed, direction = to_meteorological(t.wind)
        return [
            {
                "altitude_m": float(t.altitude[i]),
                "density": float(t.density[i]),
                "wind_north_m_s": float(t.wind[i, 0]),
                "wind_east_m_s": float(t.wind[i, 1]),
                "wind_speed_m_s": float(speed[i]),
                "wind_direction_from_deg": float(direction[i]),
                "u_m_s": float(t.u[i]),
                "w_m_s": float(t.w[i]),
                "drift_north_m": float(drift[i, 0]),
                "drift_east_m": float(drift[i, 1]),
            }
            for i in range(t.altitude.size)
        ]


def carp_offset(drift: np.ndarray, shift: np.ndarray, height: float) -> np.ndarray:
    """The CARP's (north, east, down) offset from the target, m: the target less the
    glide's drift and the deployment's shift, `height` above it."""
    return np.array([-drift[0] - shift[0], -drift[1] - shift[1], -height])


#: The farthest a release point may be from the target, m: the plan's tangent plane is
#: within a metre of the ground's distances out to here, and no canopy glides farther.
MAX_OFFSET = 200_000.0
#: A launch acceptability region's points may lie this far (m) inside its margin to rounding.
LAR_TOLERANCE = 1.0


def plan(mission: Mission) -> Plan:
    """Plan `mission`: the footprint, the drift, the CARP (target − drift, the release
    point of greatest margin), the margin of the given release point (or of the CARP), and
    the no-penetration bands between the release altitude and the ground."""
    env = mission.environment
    z_g = mission.target.altitude
    h0 = mission.release_altitude
    phase = deployment_phase(mission.system, env, h0, mission.deployment)
    top = h0 - phase.height_loss
    approach_top = z_g + mission.approach_height
    if top <= approach_top:
        raise AnalysisError(
            f"the deployment loses {phase.height_loss:.0f} m, which leaves no height to "
            f"manoeuvre above the approach height ({approach_top:.0f} m MSL)"
        )
    shift = phase.shift
    table = glide_table(mission.system, env, z_g, h0, (*mission.wind_knots, approach_top, top))
    envelope = brake_envelope(mission.system, table, z_g, approach_top, top)
    inner = envelope.boundary(mission.lar_margin)
    # a margin beyond the reachable set's inradius leaves no LAR: its boundary's points
    # then cross and lie short of the margin (a 180-vertex ring was given for it before)
    deepest = float(np.max(envelope.margin_at(envelope.boundary(0.0).mean(axis=0)[None])))
    lar = None
    if np.min(envelope.margin_at(inner)) >= mission.lar_margin - LAR_TOLERANCE:
        lar_ne = -inner - shift
        lar_lat, lar_lon, _ = ned_to_geodetic(
            np.column_stack([lar_ne, np.zeros(len(lar_ne))]), mission.target
        )
        lar = np.column_stack([lar_lat, lar_lon])
    radius = table.reach(z_g + mission.approach_height, top)
    drift = table.drift(z_g, top)
    # Horizontal positions are offsets on the ground's tangent plane at the target: a point's
    # latitude and longitude are those of the ground beneath it, its altitude apart.
    carp_ned = carp_offset(drift, shift, h0 - z_g)
    if np.hypot(carp_ned[0], carp_ned[1]) > MAX_OFFSET:
        raise AnalysisError(
            f"the CARP lies {np.hypot(carp_ned[0], carp_ned[1]) / 1000:.0f} km from the target "
            f"(the wind drifts the canopy {np.hypot(*drift) / 1000:.0f} km), beyond the "
            f"{MAX_OFFSET / 1000:.0f} km the plan's tangent plane holds"
        )
    lat, lon, _ = ned_to_geodetic([carp_ned[0], carp_ned[1], 0.0], mission.target)
    carp = GeodeticPoint(float(lat), float(lon), h0)
    if mission.release_point is None:
        release, release_ned = carp, carp_ned
    else:
        release = GeodeticPoint(*mission.release_point, h0)
        ground = geodetic_to_ned(release.lat, release.lon, z_g, mission.target)
        # the straight-line distance, so that a point over the horizon is not taken as near
        if np.linalg.norm(ground) > MAX_OFFSET:
            raise InputError(
                "release.lat",
                release.lat,
                f"puts the release {np.linalg.norm(ground) / 1000:.0f} km from the "
                f"target; at most {MAX_OFFSET / 1000:.0f} km (the plane the plan is drawn on)",
            )
        release_ned = np.array([ground[0], ground[1], -(h0 - z_g)])
    miss = float(np.hypot(*(release_ned[:2] + shift + drift)))
    margin = radius - miss
    bands = tuple(no_penetration_bands(table))
    warnings = [*mission.warnings, *phase.warnings]
    for bottom, top_band in bands:
        warnings.append(
            f"no penetration from {bottom:.0f} to {top_band:.0f} m MSL: the wind there is at "
            "least the canopy's horizontal airspeed"
        )
    if margin < 0:
        warnings.append(f"the target is out of reach: {-margin:.0f} m short")
    if lar is None:
        warnings.append(
            f"no launch acceptability region: no release point reaches the target with "
            f"lar_margin_m = {mission.lar_margin:g} m to spare (the reachable set is about "
            f"{max(deepest, 0.0):.0f} m deep)"
        )
    return Plan(
        mission=mission,
        reachable=bool(margin >= 0),
        margin=float(margin),
        footprint_radius=radius,
        air_range=table.reach(z_g, top),
        drift=drift,
        manoeuvre_height=top - mission.approach_height - z_g,
        carp=carp,
        release=release,
        release_ned=np.asarray(release_ned, dtype=float),
        no_penetration=bands,
        table=table,
        envelope=envelope,
        lar=lar,
        deployment=phase,
        warnings=tuple(warnings),
    )
