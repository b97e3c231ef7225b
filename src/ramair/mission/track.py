"""A guided drop's track as a user reads it: columns for the CSV and the plot (the payload's
position, height and speeds, the brakes, the guidance phase) and a GeoJSON of the track."""

from __future__ import annotations

import json

import numpy as np

from ramair.dynamics.eom import S6
from ramair.frames import body_to_ned, ned_to_geodetic
from ramair.mission.gnc.layout import PHASE_NAMES


def track_columns(result) -> dict[str, list]:
    """The recorded track of a MissionFlight's drop, up to the touchdown: time (s), the
    payload's north and east of the target (m), latitude and longitude (deg), height above
    the ground and altitude (m), speed over the ground and rate of descent (m/s), heading
    (deg), the brakes (deg) and the guidance phase."""
    flight = result.flight
    mission = result.plan.mission
    ok = flight.valid[0]
    s = flight.states[0][ok]
    r_p, v_p = flight.model.payload_body(s)
    rot = body_to_ned(s[:, S6.PHI], s[:, S6.THETA], s[:, S6.PSI])
    pos = s[:, S6.X : S6.Z + 1] + np.einsum("nij,nj->ni", rot, r_p)
    vel = np.einsum("nij,nj->ni", rot, v_p)
    lat, lon, _ = ned_to_geodetic(
        np.column_stack([pos[:, 0], pos[:, 1], np.zeros(len(pos))]), mission.target
    )
    ground = mission.environment.ground
    brakes = np.degrees(flight.brakes[0][ok])
    return {
        "t": [float(v) for v in flight.t[ok]],
        "north_m": [float(v) for v in pos[:, 0]],
        "east_m": [float(v) for v in pos[:, 1]],
        "lat": [float(v) for v in np.atleast_1d(lat)],
        "lon": [float(v) for v in np.atleast_1d(lon)],
        "height_m": [float(v) for v in -pos[:, 2] - ground],
        "altitude_m": [float(v) for v in -pos[:, 2]],
        "ground_speed": [float(v) for v in np.hypot(vel[:, 0], vel[:, 1])],
        "w": [float(v) for v in vel[:, 2]],
        "heading_deg": [float(v) for v in np.degrees(s[:, S6.PSI]) % 360.0],
        "brake_left_deg": [float(v) for v in brakes[:, 0]],
        "brake_right_deg": [float(v) for v in brakes[:, 1]],
        "phase": [PHASE_NAMES[int(p)] for p in flight.phases[0][ok]],
    }


def track_geojson(result, cols: dict) -> str:
    """The target, the release, the track (lon, lat, altitude) and the touchdown as a
    GeoJSON FeatureCollection."""
    mission = result.plan.mission
    td = result.to_dict()["touchdown"]
    line = [
        [lo, la, round(al, 1)]
        for lo, la, al in zip(cols["lon"], cols["lat"], cols["altitude_m"], strict=True)
    ]

    def point(kind, lon, lat, **extra):
        return {
            "type": "Feature",
            "geometry": {"type": "Point", "coordinates": [lon, lat]},
            "properties": {"kind": kind, **extra},
        }

    features = [
        point("target", mission.target.lon, mission.target.lat, name=mission.name),
        point("release", result.plan.release.lon, result.plan.release.lat),
        {
            "type": "Feature",
            "geometry": {"type": "LineString", "coordinates": line},
            "properties": {"kind": "track"},
        },
        point("touchdown", td["lon"], td["lat"], miss_m=result.to_dict()["miss_m"]),
    ]
    return json.dumps({"type": "FeatureCollection", "features": features}, indent=1)
