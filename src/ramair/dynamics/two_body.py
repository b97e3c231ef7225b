"""Two-body (canopy–payload) 9-DOF equations of motion: the canopy with its lines, and the
payload, joined at the riser confluence point J by a spherical joint with torsional springs
and dampers about the relative roll, pitch and yaw (docs/dynamics.md, "The 9-DOF").

The canopy body (origin C, the quarter chord, as in the 6-DOF) carries the fabric, the
enclosed air, the apparent masses and the lines; the payload body (origin P, its centre of
mass) its own mass and inertia. Generalised velocities q̇ = (v_c, ω_c, ω_p): the canopy's
velocity and rate in canopy axes, the payload's rate in payload axes. Eliminating the joint
force F_J = F_p + m_p g − m_p a_P, with the payload's acceleration a_P = J q̈ + a_bias,

    (blockdiag(M_c(s), I_p) + m_p JᵀJ) q̈ = Q + Jᵀ (F_p + m_p g − m_p a_bias) + joint moments

J = [I, −[r_CJ]×, −[r_JP]× Tᵀ] (3 × 9, canopy axes), T the rotation canopy → payload axes
(3-2-1 relative angles φ_r, θ_r, ψ_r), M_c(s) the 6-DOF's mass matrix without the payload,
Q the canopy's loads less its gyroscopic terms and the payload's −ω_p × I_p ω_p. The
joint's generalised torques τ = −K θ_rel − C θ̇_rel act on the payload as E⁻ᵀτ (E: relative
Euler rates → relative body rates), so a joint without damping stores its work.

State (18): the canopy's twelve (CANOPY_STATE) and φ_r, θ_r, ψ_r, p_p, q_p, r_p.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.dynamics.eom import (
    AERO_PARAMS,
    CANOPY_STATE,
    FAST,
    PA,
    _air_acceleration,
    _am_row,
    _canopy_loads,
    _cross,
    _euler_rates,
    _interp1,
    _part_force,
    _rotation,
)
from ramair.layout import Layout, Slot

TWO_BODY_STATE = Layout(
    "two-body state",
    (
        Slot("phi_r", "rad", "relative roll φ_r of the payload's axes to the canopy's (3-2-1)"),
        Slot(
            "theta_r",
            "rad",
            "relative pitch θ_r (+ payload forward: the canopy pitched up over it)",
        ),
        Slot("psi_r", "rad", "relative yaw ψ_r of the payload (riser twist)"),
        Slot("p_p", "rad/s", "roll rate of the payload, payload axes"),
        Slot("q_p", "rad/s", "pitch rate of the payload"),
        Slot("r_p", "rad/s", "yaw rate of the payload"),
    ),
    base=CANOPY_STATE,
)
S9 = TWO_BODY_STATE.index

TWO_BODY_PARAMS = Layout(
    "two-body params",
    (
        Slot("mp", "kg", "payload mass"),
        Slot("mc", "kg", "canopy fabric mass (at C)"),
        Slot("mair", "kg", "enclosed air at ρ_ref (at C)"),
        Slot("icx", "kg·m²", "canopy fabric's inertia about C, x"),
        Slot("icy", "kg·m²", "canopy fabric's inertia about C, y"),
        Slot("icz", "kg·m²", "canopy fabric's inertia about C, z"),
        Slot("iairx", "kg·m²", "enclosed air's inertia at ρ_ref, x"),
        Slot("iairy", "kg·m²", "enclosed air's inertia at ρ_ref, y"),
        Slot("iairz", "kg·m²", "enclosed air's inertia at ρ_ref, z"),
        Slot("jx", "m", "confluence point J from C, canopy x"),
        Slot("jz", "m", "confluence point J from C, canopy z"),
        Slot("dx", "m", "payload centre P from J, payload x"),
        Slot("dz", "m", "payload centre P from J, payload z"),
        Slot("ipx", "kg·m²", "payload's inertia about P, payload x"),
        Slot("ipy", "kg·m²", "payload's inertia about P, payload y"),
        Slot("ipz", "kg·m²", "payload's inertia about P, payload z"),
        Slot("ij", "kg·m²", "payload's inertia about J, payload axes, 3 × 3", 9),
        Slot("k_roll", "N·m/rad", "joint stiffness in relative roll"),
        Slot("k_pitch", "N·m/rad", "joint stiffness in relative pitch"),
        Slot("k_yaw", "N·m/rad", "joint stiffness in relative yaw"),
        Slot("c_roll", "N·m·s/rad", "joint damping in relative roll"),
        Slot("c_pitch", "N·m·s/rad", "joint damping in relative pitch"),
        Slot("c_yaw", "N·m·s/rad", "joint damping in relative yaw"),
        Slot("acc1", "kg, kg·m, kg·m²", "canopy block of the mass matrix at ρ_ref, 6 × 6", 36),
        Slot("accr", "kg, kg·m, kg·m²", "its part proportional to density, 6 × 6", 36),
    ),
    base=AERO_PARAMS,
)
P9 = TWO_BODY_PARAMS.index
#: Scratch floats the derivative needs: the 9 × 9 matrix (row-major) and its right-hand side.
WORK_MATRIX, WORK_RHS = 0, 81
WORK = WORK_RHS + 9


@njit(cache=True, error_model="numpy", fastmath=FAST)
def two_body_derivative(
    state, brake_l, brake_r, wind, wind_grad, wind_rate, prm, tab, out, work
):  # pragma: no cover - compiled
    """State derivative of one 9-DOF trajectory into `out` (TWO_BODY_STATE); arguments as
    `eom.derivative`'s, with prm TWO_BODY_PARAMS and `work` (WORK floats) scratch space."""
    g = prm[PA.G]
    phi, th, psi = state[S9.PHI], state[S9.THETA], state[S9.PSI]
    u, v, w = state[S9.U], state[S9.V], state[S9.W]
    p, q, r = state[S9.P], state[S9.Q], state[S9.R]
    cph, sph = np.cos(phi), np.sin(phi)
    cth, sth = np.cos(th), np.sin(th)
    rot = _rotation(cph, sph, cth, sth, np.cos(psi), np.sin(psi))
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    # T: canopy axes → payload axes, from the relative angles
    fr, tr, pr = state[S9.PHI_R], state[S9.THETA_R], state[S9.PSI_R]
    cfr, sfr = np.cos(fr), np.sin(fr)
    ctr, str_ = np.cos(tr), np.sin(tr)
    t00, t01, t02, t10, t11, t12, t20, t21, t22 = _rotation(
        cfr, sfr, ctr, str_, np.cos(pr), np.sin(pr)
    )

    h = -state[S9.Z]
    rho = _interp1(tab.rho, prm[PA.H0], prm[PA.DH], int(prm[PA.NH]), h)
    scale = rho / prm[PA.RHO_REF]

    wbx = r00 * wind[0] + r01 * wind[1] + r02 * wind[2]
    wby = r10 * wind[0] + r11 * wind[1] + r12 * wind[2]
    wbz = r20 * wind[0] + r21 * wind[1] + r22 * wind[2]
    vrx, vry, vrz = u - wbx, v - wby, w - wbz

    # --- the canopy body: canopy at C, lines at the rigged mid-point, fabric's weight at C --
    fx, fy, fz, mx, my, mz = _canopy_loads(prm, tab, rho, vrx, vry, vrz, p, q, r, brake_l, brake_r)
    rlx, rlz = 0.5 * prm[PA.RPX], 0.5 * prm[PA.RPZ]
    ox, oy, oz = _cross(p, q, r, rlx, 0.0, rlz)
    gx, gy, gz = _part_force(prm, tab, rho, vrx + ox, vry + oy, vrz + oz, False)
    tx, ty, tz = _cross(rlx, 0.0, rlz, gx, gy, gz)
    fx, fy, fz = fx + gx, fy + gy, fz + gz
    mx, my, mz = mx + tx, my + ty, mz + tz
    gbx, gby, gbz = r02 * g, r12 * g, r22 * g
    mc = prm[P9.MC]
    fx, fy, fz = fx + mc * gbx, fy + mc * gby, fz + mc * gbz

    # canopy momenta (rigid at C, and apparent: [p_a; h_a] = A·[v_r; ω]); v × m v = 0
    m = mc + prm[P9.MAIR] * scale
    pxr = m * u + scale * _am_row(prm, 0, vrx, vry, vrz, p, q, r)
    pyr = m * v + scale * _am_row(prm, 1, vrx, vry, vrz, p, q, r)
    pzr = m * w + scale * _am_row(prm, 2, vrx, vry, vrz, p, q, r)
    hxr = (prm[P9.ICX] + prm[P9.IAIRX] * scale) * p + scale * _am_row(
        prm, 3, vrx, vry, vrz, p, q, r
    )
    hyr = (prm[P9.ICY] + prm[P9.IAIRY] * scale) * q + scale * _am_row(
        prm, 4, vrx, vry, vrz, p, q, r
    )
    hzr = (prm[P9.ICZ] + prm[P9.IAIRZ] * scale) * r + scale * _am_row(
        prm, 5, vrx, vry, vrz, p, q, r
    )
    c1 = _cross(p, q, r, pxr, pyr, pzr)
    c2 = _cross(p, q, r, hxr, hyr, hzr)

    a0w, a1w, a2w = _air_acceleration(
        rot, u, v, w, p, q, r, wbx, wby, wbz, wind_grad, wind_rate, out, S9.X
    )
    Q = work[WORK_RHS : WORK_RHS + 9]
    Q[0], Q[1], Q[2] = fx - c1[0], fy - c1[1], fz - c1[2]
    Q[3], Q[4], Q[5] = mx - c2[0], my - c2[1], mz - c2[2]
    for i in range(6):  # the air's acceleration drives the apparent mass
        k = PA.AM + 6 * i
        Q[i] += scale * (prm[k] * a0w + prm[k + 1] * a1w + prm[k + 2] * a2w)

    # --- the payload body -------------------------------------------------------------------
    jx, jz = prm[P9.JX], prm[P9.JZ]
    dx, dz = prm[P9.DX], prm[P9.DZ]
    pp, qp, rp = state[S9.P_P], state[S9.Q_P], state[S9.R_P]
    # Tᵀ (payload → canopy axes) of the payload's rate and of r_JP
    opx = t00 * pp + t10 * qp + t20 * rp
    opy = t01 * pp + t11 * qp + t21 * rp
    opz = t02 * pp + t12 * qp + t22 * rp
    dbx, dby, dbz = t00 * dx + t20 * dz, t01 * dx + t21 * dz, t02 * dx + t22 * dz
    oj = _cross(p, q, r, jx, 0.0, jz)
    od = _cross(opx, opy, opz, dbx, dby, dbz)
    fpx, fpy, fpz = _part_force(
        prm, tab, rho, vrx + oj[0] + od[0], vry + oj[1] + od[1], vrz + oj[2] + od[2], True
    )
    # f = F_p + m_p g − m_p a_bias, a_bias = ω×v + ω×(ω×r_CJ) + ω_p×(ω_p×r_JP)
    mp = prm[P9.MP]
    av = _cross(p, q, r, u, v, w)
    aj = _cross(p, q, r, oj[0], oj[1], oj[2])
    ad = _cross(opx, opy, opz, od[0], od[1], od[2])
    f0 = fpx + mp * (gbx - av[0] - aj[0] - ad[0])
    f1 = fpy + mp * (gby - av[1] - aj[1] - ad[1])
    f2 = fpz + mp * (gbz - av[2] - aj[2] - ad[2])

    # --- the joint: relative rates, Euler rates, spring and damper --------------------------
    wrx = pp - (t00 * p + t01 * q + t02 * r)
    wry = qp - (t10 * p + t11 * q + t12 * r)
    wrz = rp - (t20 * p + t21 * q + t22 * r)
    _euler_rates(cfr, sfr, ctr, str_, wrx, wry, wrz, out, S9.PHI_R)
    tau0 = -prm[P9.K_ROLL] * fr - prm[P9.C_ROLL] * out[S9.PHI_R]
    tau1 = -prm[P9.K_PITCH] * tr - prm[P9.C_PITCH] * out[S9.THETA_R]
    tau2 = -prm[P9.K_YAW] * pr - prm[P9.C_YAW] * out[S9.PSI_R]
    ttr = str_ / ctr
    # on the payload, payload axes: E⁻ᵀ τ
    mj0 = tau0
    mj1 = tau0 * sfr * ttr + tau1 * cfr + tau2 * sfr / ctr
    mj2 = tau0 * cfr * ttr - tau1 * sfr + tau2 * cfr / ctr

    Q[0] += f0
    Q[1] += f1
    Q[2] += f2
    cf = _cross(jx, 0.0, jz, f0, f1, f2)
    Q[3] += cf[0] - (t00 * mj0 + t10 * mj1 + t20 * mj2)
    Q[4] += cf[1] - (t01 * mj0 + t11 * mj1 + t21 * mj2)
    Q[5] += cf[2] - (t02 * mj0 + t12 * mj1 + t22 * mj2)
    ipx, ipy, ipz = prm[P9.IPX], prm[P9.IPY], prm[P9.IPZ]
    gyro = _cross(pp, qp, rp, ipx * pp, ipy * qp, ipz * rp)
    fp0 = t00 * f0 + t01 * f1 + t02 * f2  # T f, payload axes
    fp1 = t10 * f0 + t11 * f1 + t12 * f2
    fp2 = t20 * f0 + t21 * f1 + t22 * f2
    dfp = _cross(dx, 0.0, dz, fp0, fp1, fp2)
    Q[6] = mj0 - gyro[0] + dfp[0]
    Q[7] = mj1 - gyro[1] + dfp[1]
    Q[8] = mj2 - gyro[2] + dfp[2]

    # --- the 9 × 9 mass matrix: canopy block, coupling m_p J_cᵀ J_p, payload about J ---------
    A = work[WORK_MATRIX:WORK_RHS]
    for i in range(6):
        for k in range(6):
            A[9 * i + k] = prm[P9.ACC1 + 6 * i + k] + (scale - 1.0) * prm[P9.ACCR + 6 * i + k]
    for k in range(3):
        # column k of J_p = t_k × r_JP (t_k: row k of T, in canopy axes)
        tkx = t00 if k == 0 else (t10 if k == 1 else t20)
        tky = t01 if k == 0 else (t11 if k == 1 else t21)
        tkz = t02 if k == 0 else (t12 if k == 1 else t22)
        c0, c1_, c2_ = _cross(tkx, tky, tkz, dbx, dby, dbz)
        d0, d1, d2 = _cross(jx, 0.0, jz, c0, c1_, c2_)
        col = (mp * c0, mp * c1_, mp * c2_, mp * d0, mp * d1, mp * d2)
        for i in range(6):
            A[9 * i + 6 + k] = col[i]
            A[9 * (6 + k) + i] = col[i]
        for i in range(3):
            A[9 * (6 + i) + 6 + k] = prm[P9.IJ + 3 * i + k]
    # Cholesky A = L Lᵀ in place (lower triangle), then forward and back substitution
    for j in range(9):
        s = A[9 * j + j]
        for k in range(j):
            s -= A[9 * j + k] * A[9 * j + k]
        d = np.sqrt(s)
        A[9 * j + j] = d
        for i in range(j + 1, 9):
            s = A[9 * i + j]
            for k in range(j):
                s -= A[9 * i + k] * A[9 * j + k]
            A[9 * i + j] = s / d
    for i in range(9):
        s = Q[i]
        for k in range(i):
            s -= A[9 * i + k] * Q[k]
        Q[i] = s / A[9 * i + i]
    for i in range(8, -1, -1):
        s = Q[i]
        for k in range(i + 1, 9):
            s -= A[9 * k + i] * Q[k]
        Q[i] = s / A[9 * i + i]
    for i in range(6):
        out[S9.U + i] = Q[i]
    for i in range(3):
        out[S9.P_P + i] = Q[6 + i]

    _euler_rates(cph, sph, cth, sth, p, q, r, out, S9.PHI)


@njit(cache=True, fastmath=FAST)
def payload_altitude(x, prm):  # pragma: no cover - compiled
    """Altitude (m) of the payload's centre of a 9-DOF state."""
    cph, sph = np.cos(x[S9.PHI]), np.sin(x[S9.PHI])
    cth, sth = np.cos(x[S9.THETA]), np.sin(x[S9.THETA])
    t = _rotation(
        np.cos(x[S9.PHI_R]),
        np.sin(x[S9.PHI_R]),
        np.cos(x[S9.THETA_R]),
        np.sin(x[S9.THETA_R]),
        np.cos(x[S9.PSI_R]),
        np.sin(x[S9.PSI_R]),
    )
    dx, dz = prm[P9.DX], prm[P9.DZ]
    bx = prm[P9.JX] + t[0] * dx + t[6] * dz  # r_CP, canopy axes
    by = t[1] * dx + t[7] * dz
    bz = prm[P9.JZ] + t[2] * dx + t[8] * dz
    down = -sth * bx + sph * cth * by + cph * cth * bz  # earth z of r_CP
    return -(x[S9.Z] + down)


keep_cache_current(globals())
