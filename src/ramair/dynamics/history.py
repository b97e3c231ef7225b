"""Time-history columns and key figures of a simulation, from the recorded states."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ramair.dynamics.eom import S6
from ramair.dynamics.integrate import TimeHistory
from ramair.frames import body_to_ned
from ramair.quantities import Quantity, quantity

COLUMNS = (
    "t",
    "x",
    "y",
    "h",
    "u",
    "w",
    "alpha_deg",
    "theta_deg",
    "gamma_deg",
    "brake_left_deg",
    "brake_right_deg",
    "psi_deg",
    "phi_deg",
    "r_deg_s",
    "canopy_u",
    "canopy_w",
    "canopy_h",
    "V",
)
#: The 9-DOF's columns beside them: the payload's angles to the canopy (3-2-1), and its
#: rates relative to the canopy's, payload axes.
TWO_BODY_COLUMNS = (
    "phi_r_deg",
    "theta_r_deg",
    "psi_r_deg",
    "p_rel_deg_s",
    "q_rel_deg_s",
    "r_rel_deg_s",
)


def canopy_velocity_ned(states: np.ndarray) -> np.ndarray:
    """(n, 3) earth-axis (NED) velocity of the canopy quarter chord, m/s, of states (n, …)
    of any model."""
    rot = body_to_ned(states[:, S6.PHI], states[:, S6.THETA], states[:, S6.PSI])
    return np.einsum("nij,nj->ni", rot, states[:, S6.U : S6.W + 1])


def columns(history: TimeHistory, k: int = 0) -> dict[str, np.ndarray]:
    """The standard time-history columns of trajectory `k` (SI, angles in degrees; the
    payload's position and speeds: u horizontal, w vertical positive down; the 9-DOF's
    also its payload's angles to the canopy, TWO_BODY_COLUMNS)."""
    s = history.states[k]
    r_p, v_payload = history.model.payload_body(s)
    # the payload angle θ: of the line from C to the payload, Θ + μ when rigid
    line = np.arctan2(r_p[:, 0], r_p[:, 2])
    rot = body_to_ned(s[:, S6.PHI], s[:, S6.THETA], s[:, S6.PSI])
    v_body = s[:, S6.U : S6.W + 1]
    # air-relative velocity of the canopy, body axes (α and γ are through the air)
    v_air = v_body - np.einsum("nji,nj->ni", rot, history.wind[k])
    va_ned = np.einsum("nij,nj->ni", rot, v_air)
    vn_c = canopy_velocity_ned(s)
    vn_p = np.einsum("nij,nj->ni", rot, v_payload)
    pos_p = s[:, S6.X : S6.Z + 1] + np.einsum("nij,nj->ni", rot, r_p)
    alpha = np.arctan2(v_air[:, 2], v_air[:, 0])
    u_c = np.hypot(vn_c[:, 0], vn_c[:, 1])
    out = {
        "t": history.t,
        "x": pos_p[:, 0],
        "y": pos_p[:, 1],
        "h": -pos_p[:, 2],
        "u": np.hypot(vn_p[:, 0], vn_p[:, 1]),
        "w": vn_p[:, 2],
        "alpha_deg": np.degrees(alpha),
        "theta_deg": np.degrees(s[:, S6.THETA] + line),
        "gamma_deg": np.degrees(np.arctan2(va_ned[:, 2], np.hypot(va_ned[:, 0], va_ned[:, 1]))),
        "brake_left_deg": np.degrees(history.brakes[k, :, 0]),
        "brake_right_deg": np.degrees(history.brakes[k, :, 1]),
        "psi_deg": np.degrees(s[:, S6.PSI]),
        "phi_deg": np.degrees(s[:, S6.PHI]),
        "r_deg_s": np.degrees(s[:, S6.R]),
        "canopy_u": u_c,
        "canopy_w": vn_c[:, 2],
        "canopy_h": -s[:, S6.Z],
        "V": np.linalg.norm(v_air, axis=1),
    }
    out.update(relative_columns(history.model, s))
    return out


def relative_columns(model, s: np.ndarray) -> dict[str, np.ndarray]:
    """TWO_BODY_COLUMNS of a 9-DOF's states (n, 18); nothing for a model without them."""
    index = model.state_layout.index
    if "THETA_R" not in index.__members__:
        return {}
    angles = s[:, index.PHI_R : index.PSI_R + 1]
    # T (canopy → payload axes) is the transpose of body_to_ned of the relative angles
    t_pb = body_to_ned(angles[:, 0], angles[:, 1], angles[:, 2])
    canopy = np.einsum("nji,nj->ni", t_pb, s[:, S6.P : S6.R + 1])
    rel = s[:, index.P_P : index.R_P + 1] - canopy
    names = TWO_BODY_COLUMNS
    return {
        **{n: np.degrees(angles[:, k]) for k, n in enumerate(names[:3])},
        **{n: np.degrees(rel[:, k]) for k, n in enumerate(names[3:])},
    }


@dataclass(frozen=True)
class KeyFigures:
    """What a designer reads off a run: the start, the extremes with their times, the end."""

    start: dict
    end: dict
    min_w: float
    min_w_time: float
    u_at_min_w: float
    max_theta_deg: float
    max_theta_time: float
    max_alpha_deg: float
    min_theta_deg: float
    height_loss_to_min_w: float
    first_input_time: float | None
    status: str

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("start.u", "start: horizontal speed u", "m/s", 2),
        quantity("start.w", "start: rate of descent w", "m/s", 2),
        quantity("start.alpha_deg", "start: angle of attack α", "deg", 1),
        quantity("start.theta_deg", "start: payload angle θ", "deg", 1),
        quantity("start.gamma_deg", "start: glide angle γ", "deg", 1),
        quantity("min_w", "minimum w after the first input", "m/s", 2),
        quantity("min_w_time", "… reached at", "s", 2),
        quantity("u_at_min_w", "u at minimum w", "m/s", 2),
        quantity("height_loss_to_min_w", "height lost to minimum w", "m", 1),
        quantity("max_theta_deg", "largest θ after the first input", "deg", 1),
        quantity("max_theta_time", "… reached at", "s", 2),
        quantity("min_theta_deg", "smallest θ", "deg", 1),
        quantity("max_alpha_deg", "largest α", "deg", 1),
        quantity("end.u", "end: horizontal speed u", "m/s", 2),
        quantity("end.w", "end: rate of descent w", "m/s", 2),
    )

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def key_figures(history: TimeHistory, k: int = 0) -> KeyFigures:
    """Key figures of trajectory `k`: steady values at the start and the end, the minimum
    rate of descent and the largest payload angle after the first control input (with their
    times and the height lost), and the extremes of payload angle and angle of attack."""
    c = columns(history, k)
    ok = history.valid[k]
    t = c["t"][ok]
    brakes = history.brakes[k][ok]
    moved = np.flatnonzero(np.any(np.abs(brakes - brakes[0]) > 1e-9, axis=1))
    first = float(t[moved[0] - 1]) if moved.size else None
    after = t >= (first if first is not None else t[0])
    w = c["w"][ok]
    i = int(np.flatnonzero(after)[np.argmin(w[after])])
    j0 = int(np.flatnonzero(after)[0])
    theta = c["theta_deg"][ok]
    # the largest θ the input causes: a run that starts off trim may swing higher before it
    jt = int(np.flatnonzero(after)[np.argmax(theta[after])])

    def snap(n):
        return {
            key: float(c[key][ok][n])
            for key in ("t", "u", "w", "alpha_deg", "theta_deg", "gamma_deg", "h", "V")
        }

    return KeyFigures(
        start=snap(0),
        end=snap(-1),
        min_w=float(w[i]),
        min_w_time=float(t[i]),
        u_at_min_w=float(c["u"][ok][i]),
        max_theta_deg=float(theta[jt]),
        max_theta_time=float(t[jt]),
        max_alpha_deg=float(np.max(c["alpha_deg"][ok])),
        min_theta_deg=float(np.min(theta)),
        height_loss_to_min_w=float(c["h"][ok][j0] - c["h"][ok][i]),
        first_input_time=first,
        status=history.reason(k),
    )
