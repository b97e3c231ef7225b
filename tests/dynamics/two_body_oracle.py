"""An independent NumPy oracle of the two-body (canopy + payload) 9-DOF state derivative.

`ramair.dynamics.two_body.two_body_derivative` eliminates the joint force analytically and
solves a symmetric 9 × 9 system for (v̇_c, ω̇_c, ω̇_p). This oracle is written afresh from
Newton–Euler for each body with the joint force F_J as an explicit unknown: it assembles
and solves a (non-symmetric) 12 × 12 system for

    x = (v̇_c, ω̇_c, ω̇_p, F_J)

with v̇_c the rate of the canopy velocity's components in canopy axes, ω̇_c the canopy's
angular acceleration (canopy axes), ω̇_p the payload's (payload axes) and F_J the force of
the payload on the canopy at the confluence point J (canopy axes). Only the aerodynamic
load functions (`_canopy_loads`, `_part_force`) are shared with the compiled code; the
rotations, Euler kinematics, momenta, joint moments and the linear algebra are its own.

Equations (canopy axes unless said; T rotates canopy-axis components into payload axes;
primes mark payload vectors expressed in canopy axes, ω_p' = Tᵀ ω_p, r_JP' = Tᵀ r_JP):

canopy body about C (mass centre at C, rigid momenta p = m v_c, h = I ω_c; apparent
momenta [p_a; h_a] = A [v_r; ω_c]; the Munk moment v_r × p_a is left out, as in eom.py):

    (M + A) [v̇_c; ω̇_c] = F_c − [ω_c × (p + p_a); ω_c × (h + h_a)] + A[:, :3] ȧ_w
                          + [F_J; r_CJ × F_J] + [0; −Tᵀ M_j]

payload translation (a_P the inertial acceleration of P):

    m_p a_P = F_p + m_p g − F_J,
    a_P = v̇_c + ω_c × v_c + ω̇_c × r_CJ + ω_c × (ω_c × r_CJ)
          + ω̇_p' × r_JP' + ω_p' × (ω_p' × r_JP')

payload rotation about P (payload axes, r_PJ = −r_JP):

    I_p ω̇_p + ω_p × I_p ω_p = r_PJ × (−T F_J) + M_j

joint: M_j = E⁻ᵀ τ, τ = −K θ_rel − C θ̇_rel, ω_rel = ω_p − T ω_c = E θ̇_rel.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ramair.dynamics.eom import PA, _canopy_loads, _part_force
from ramair.dynamics.two_body import P9, S9


class OracleResult(NamedTuple):
    """The oracle's solution of one state."""

    derivative: np.ndarray  # (18,) the state derivative, TWO_BODY_STATE layout
    joint_force: np.ndarray  # (3,) F_J, force of the payload on the canopy at J, canopy axes
    joint_moment: np.ndarray  # (3,) M_j, moment of the joint on the payload, payload axes
    payload_acceleration: np.ndarray  # (3,) a_P, inertial acceleration of P, canopy axes
    rho: float  # air density at C (kg/m³)


def skew(a: np.ndarray) -> np.ndarray:
    """[a]×: skew(a) @ b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def rotation_321(phi: float, theta: float, psi: float) -> np.ndarray:
    """The frame rotation of 3-2-1 Euler angles, parent → child components: yaw ψ about z,
    then pitch θ about the new y, then roll φ about the new x."""

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])

    def ry(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])

    def rz(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])

    return rx(phi) @ ry(theta) @ rz(psi)


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """E of 3-2-1 angles: body rates ω = E (φ̇, θ̇, ψ̇). Built from the axes the rates turn
    about: φ̇ about the body x, θ̇ about the intermediate y (roll applied), ψ̇ about the
    parent z (pitch and roll applied)."""
    e_x = np.array([1.0, 0.0, 0.0])
    r_phi = rotation_321(phi, 0.0, 0.0)
    e_y = r_phi @ np.array([0.0, 1.0, 0.0])
    e_z = r_phi @ rotation_321(0.0, theta, 0.0) @ np.array([0.0, 0.0, 1.0])
    return np.column_stack([e_x, e_y, e_z])


def density(model, altitude: float) -> float:
    """ρ (kg/m³) at `altitude` from the model's table (linear, clamped at the ends)."""
    prm = model.params
    n = int(prm[PA.NH])
    grid = prm[PA.H0] + prm[PA.DH] * np.arange(n)
    return float(np.interp(altitude, grid, np.asarray(model.rho_table)[:n]))


def _vec(a) -> np.ndarray:
    return np.zeros(3) if a is None else np.asarray(a, dtype=float).reshape(3)


def oracle_solve(
    model,
    state,
    brake_l: float = 0.0,
    brake_r: float = 0.0,
    wind=None,
    wind_rate=None,
    wind_grad=None,
) -> OracleResult:
    """The 9-DOF state derivative of `state` (18) and the joint force, from the 12 × 12
    Newton–Euler system. wind: air velocity (NED, m/s); wind_rate: its rate at a fixed point
    (m/s²); wind_grad: its gradient with altitude dw/dh (1/s)."""
    prm = np.asarray(model.params, dtype=float)
    tab = model.tables
    x = np.asarray(state, dtype=float)
    wind, wind_rate, wind_grad = _vec(wind), _vec(wind_rate), _vec(wind_grad)
    g = prm[PA.G]

    # --- kinematics ------------------------------------------------------------------------
    r_bn = rotation_321(x[S9.PHI], x[S9.THETA], x[S9.PSI])  # earth → canopy
    T = rotation_321(x[S9.PHI_R], x[S9.THETA_R], x[S9.PSI_R])  # canopy → payload
    v_c = x[S9.U : S9.W + 1]
    w_c = x[S9.P : S9.R + 1]
    w_p = x[S9.P_P : S9.R_P + 1]  # payload axes
    w_pc = T.T @ w_p  # payload rate in canopy axes

    r_cj = np.array([prm[P9.JX], 0.0, prm[P9.JZ]])
    r_jp = np.array([prm[P9.DX], 0.0, prm[P9.DZ]])  # payload axes
    r_jpc = T.T @ r_jp
    r_cl = np.array([0.5 * prm[PA.RPX], 0.0, 0.5 * prm[PA.RPZ]])

    rho = density(model, -x[S9.Z])
    s = rho / prm[PA.RHO_REF]

    wind_b = r_bn @ wind
    v_r = v_c - wind_b
    pos_rate = r_bn.T @ v_c
    climb = -pos_rate[2]
    wind_acc = r_bn @ (wind_rate + wind_grad * climb) - np.cross(w_c, wind_b)

    g_b = r_bn @ np.array([0.0, 0.0, g])

    # --- canopy loads at C -----------------------------------------------------------------
    fx, fy, fz, mx, my, mz = _canopy_loads(
        prm, tab, rho, *(float(c) for c in v_r), *(float(c) for c in w_c), brake_l, brake_r
    )
    f_c = np.array([fx, fy, fz], dtype=float)
    m_c = np.array([mx, my, mz], dtype=float)
    u_l = v_r + np.cross(w_c, r_cl)
    f_l = np.array(_part_force(prm, tab, rho, *(float(c) for c in u_l), False), dtype=float)
    f_c = f_c + f_l + prm[P9.MC] * g_b
    m_c = m_c + np.cross(r_cl, f_l)

    # --- canopy body mass properties and momenta --------------------------------------------
    mass = prm[P9.MC] + prm[P9.MAIR] * s
    inertia = np.diag(
        [
            prm[P9.ICX] + prm[P9.IAIRX] * s,
            prm[P9.ICY] + prm[P9.IAIRY] * s,
            prm[P9.ICZ] + prm[P9.IAIRZ] * s,
        ]
    )
    A = prm[PA.AM : PA.AM + 36].reshape(6, 6) * s
    m_rigid = np.zeros((6, 6))
    m_rigid[:3, :3] = mass * np.eye(3)
    m_rigid[3:, 3:] = inertia
    nu_r = np.concatenate([v_r, w_c])
    p_tot = mass * v_c + A[:3] @ nu_r
    h_tot = inertia @ w_c + A[3:] @ nu_r

    # --- payload ---------------------------------------------------------------------------
    m_p = prm[P9.MP]
    i_p = np.diag([prm[P9.IPX], prm[P9.IPY], prm[P9.IPZ]])
    u_p = v_r + np.cross(w_c, r_cj) + np.cross(w_pc, r_jpc)
    f_p = np.array(_part_force(prm, tab, rho, *(float(c) for c in u_p), True), dtype=float)

    # --- joint moment ----------------------------------------------------------------------
    ang_rel = x[S9.PHI_R : S9.PSI_R + 1]
    E = euler_rate_matrix(ang_rel[0], ang_rel[1])
    w_rel = w_p - T @ w_c
    ang_rel_rate = np.linalg.solve(E, w_rel)
    K = np.array([prm[P9.K_ROLL], prm[P9.K_PITCH], prm[P9.K_YAW]])
    C = np.array([prm[P9.C_ROLL], prm[P9.C_PITCH], prm[P9.C_YAW]])
    tau = -K * ang_rel - C * ang_rel_rate
    m_j = np.linalg.solve(E.T, tau)  # on the payload, payload axes

    # --- the 12 × 12 system: unknowns (v̇_c, ω̇_c, ω̇_p, F_J) --------------------------------
    I3 = np.eye(3)
    Kmat = np.zeros((12, 12))
    b = np.zeros(12)
    # canopy: (M + A) ν̇ − [F_J; r_CJ × F_J] = ...
    Kmat[0:6, 0:6] = m_rigid + A
    Kmat[0:3, 9:12] = -I3
    Kmat[3:6, 9:12] = -skew(r_cj)
    b[0:3] = f_c - np.cross(w_c, p_tot) + A[:3, :3] @ wind_acc
    b[3:6] = m_c - np.cross(w_c, h_tot) + A[3:, :3] @ wind_acc - T.T @ m_j
    # payload translation: m_p a_P + F_J = F_p + m_p g, a_P linear in the unknowns + bias
    a_bias = (
        np.cross(w_c, v_c)
        + np.cross(w_c, np.cross(w_c, r_cj))
        + np.cross(w_pc, np.cross(w_pc, r_jpc))
    )
    Kmat[6:9, 0:3] = m_p * I3
    Kmat[6:9, 3:6] = -m_p * skew(r_cj)  # ω̇_c × r_CJ = −[r_CJ]× ω̇_c
    Kmat[6:9, 6:9] = -m_p * skew(r_jpc) @ T.T  # (Tᵀ ω̇_p) × r_JP' = −[r_JP']× Tᵀ ω̇_p
    Kmat[6:9, 9:12] = I3
    b[6:9] = f_p + m_p * g_b - m_p * a_bias
    # payload rotation about P, payload axes: I_p ω̇_p − r_JP × (T F_J) = M_j − ω_p × I_p ω_p
    Kmat[9:12, 6:9] = i_p
    Kmat[9:12, 9:12] = -skew(r_jp) @ T
    b[9:12] = m_j - np.cross(w_p, i_p @ w_p)

    sol = np.linalg.solve(Kmat, b)
    v_dot, w_c_dot, w_p_dot, f_j = sol[0:3], sol[3:6], sol[6:9], sol[9:12]
    a_p = v_dot + np.cross(w_c_dot, r_cj) + np.cross(T.T @ w_p_dot, r_jpc) + a_bias

    out = np.empty(18)
    out[S9.X : S9.Z + 1] = pos_rate
    out[S9.PHI : S9.PSI + 1] = np.linalg.solve(euler_rate_matrix(x[S9.PHI], x[S9.THETA]), w_c)
    out[S9.U : S9.W + 1] = v_dot
    out[S9.P : S9.R + 1] = w_c_dot
    out[S9.PHI_R : S9.PSI_R + 1] = ang_rel_rate
    out[S9.P_P : S9.R_P + 1] = w_p_dot
    return OracleResult(out, f_j, m_j, a_p, rho)


def oracle_derivative(
    model,
    state,
    brake_l: float = 0.0,
    brake_r: float = 0.0,
    wind=None,
    wind_rate=None,
    wind_grad=None,
) -> np.ndarray:
    """The state derivative (18) of `oracle_solve`; its `joint_force` is there too."""
    return oracle_solve(model, state, brake_l, brake_r, wind, wind_rate, wind_grad).derivative


def joint_force(model, state, brake_l=0.0, brake_r=0.0, wind=None, wind_rate=None, wind_grad=None):
    """F_J (3, canopy axes): the force of the payload on the canopy at J."""
    return oracle_solve(model, state, brake_l, brake_r, wind, wind_rate, wind_grad).joint_force
