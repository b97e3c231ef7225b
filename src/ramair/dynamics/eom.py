"""Rigid-body 6-DOF equations of motion of a ram-air system with apparent mass (§7–8).

See docs/dynamics.md for the derivation. In brief: body axes are fixed to the rigid system
with their origin at the canopy quarter chord C (x along the chord, forward; z down in the
plane of symmetry); the payload P lies at R·(sin μ, 0, cos μ), the line force acts at the
line mid-point L = P/2. With ν = (v, ω) the body velocity of C and its angular velocity,
and v_r = v − R_bn·w the velocity relative to the air,

    (M_rb + M_a) ν̇ = F − [ω×p + ω×p_a ; ω×h + v×p + ω×h_a] + [A·d(R_bn w)/dt ; 0]

with the rigid momenta about C, p = m(v + ω×r_g), h = I_C ω + m r_g×v, and the apparent
momenta p_a = A v_r, h_a = I_a ω (Kirchhoff). Kirchhoff's Munk moment v_r×p_a, which acts
in steady flight too, is left out: it is part of the static moments of the AeroModel.
F holds the aerodynamic forces at C, L and P
(each from its own air-relative velocity v_r + ω×r), the canopy's moments, and gravity on
the payload (at P) and the canopy fabric (at C); the air enclosed in the cells has mass but
no weight (it is buoyed).

State (12): x, y, z of C in earth axes (NED, m); φ, Θ, ψ (rad, 3-2-1 Euler angles of the
body axes); u, v, w (m/s, body); p, q, r (rad/s, body).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ramair.compiled import keep_cache_current
from ramair.wind import GUST_ONE_MINUS_COSINE

# State layout.
X, Y, Z, PHI, THETA, PSI, U, V, W, P, Q, R = range(12)
N_STATE = 12
#: Floating-point liberties of the compiled kernels: fused multiply-adds, reciprocals for
#: repeated divisors, no signed zeros. Not "nnan"/"ninf": a diverging run must still be
#: seen (np.isfinite), and not "afn": glibc's own sincos and atan2 are faster here.
FAST = {"nsz", "arcp", "contract"}

# Parameter layout (a float64 vector, so one compiled kernel serves every system).
(
    P_S,
    P_B,
    P_C,
    P_G,
    P_RPX,
    P_RPZ,
    P_MP,
    P_MC,
    P_MAIR,
    P_ICX,
    P_ICY,
    P_ICZ,
    P_IXZ,
    P_IAIRX,
    P_IAIRY,
    P_IAIRZ,
    P_RHO_REF,
    P_CYB,
    P_CLB,
    P_CLP,
    P_CLR,
    P_CNB,
    P_CNR_F,
    P_CMQ,
    P_ARM,
    P_ALPHA0,
    P_DALPHA,
    P_NALPHA,
    P_DBRAKE,
    P_NBRAKE,
    P_H0,
    P_DH,
    P_NH,
    P_CLQ,
    P_GROUND,
    P_PAYLOAD_FIXED,
) = range(36)
#: The apparent-mass matrix (6 × 6, row-major, about C, at the reference density) follows:
#: [p_a; h_a] = A·[v_r; ω] — diagonal for Lissaman & Brown, coupled for Barrows.
P_AM = 36
#: Then the inverse of the whole mass matrix in closed form (`model.mass_matrix_inverse`):
#: M(s) = M_0 + s·M_ρ with s = ρ/ρ_ref, and M(1) = L Lᵀ, L⁻¹ M_ρ L⁻ᵀ = Q Λ Qᵀ, so that
#: M(s)⁻¹ = B diag(1/(1 + (s − 1) λ_i)) Bᵀ with B = L⁻ᵀ Q (36, row-major) and λ (6).
P_MINV_B = P_AM + 36
P_MINV_L = P_MINV_B + 36
N_PARAM = P_MINV_L + 6


@njit(cache=True, inline="always", fastmath=True)
def _interp1(table, x0, dx, n, x):
    s = (x - x0) / dx
    if s <= 0.0:
        return table[0]
    if s >= n - 1:
        return table[n - 1]
    i = int(s)
    f = s - i
    return table[i] * (1.0 - f) + table[i + 1] * f


@njit(cache=True, inline="always", fastmath=True)
def _interp2(table, a0, da, na, d0, dd, nd, a, d):
    s = (a - a0) / da
    if s < 0.0:
        s = 0.0
    if s > na - 1.000001:
        s = na - 1.000001
    i = int(s)
    f = s - i
    t = (d - d0) / dd
    if t < 0.0:
        t = 0.0
    if t > nd - 1.000001:
        t = nd - 1.000001
    j = int(t)
    g = t - j
    return (table[i, j] * (1.0 - g) + table[i, j + 1] * g) * (1.0 - f) + (
        table[i + 1, j] * (1.0 - g) + table[i + 1, j + 1] * g
    ) * f


@njit(cache=True, inline="always", fastmath=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True, fastmath=True)
def _point_force(q_s, ux, uy, uz, speed, cl, cd):  # pragma: no cover - compiled
    """Lift and drag of one part, in body axes: drag along −V̂, lift ⊥ V̂ in the plane of V̂
    and the body z axis (upwards for forward flight)."""
    vx, vy, vz = ux / speed, uy / speed, uz / speed
    # lift direction: ŷ × V̂ projected, normalised (ŷ = (0, 1, 0))
    lx, ly, lz = vz, 0.0, -vx
    ln = np.sqrt(lx * lx + lz * lz)
    if ln > 1e-12:
        lx /= ln
        lz /= ln
    return (q_s * (cl * lx - cd * vx), q_s * (cl * ly - cd * vy), q_s * (cl * lz - cd * vz))


@njit(cache=True, inline="always")
def _am_row(prm, i, a0, a1, a2, a3, a4, a5):  # pragma: no cover - compiled
    """Row i of the apparent-mass matrix (at the reference density) times a 6-vector."""
    k = P_AM + 6 * i
    return (
        prm[k] * a0 + prm[k + 1] * a1 + prm[k + 2] * a2
        + prm[k + 3] * a3 + prm[k + 4] * a4 + prm[k + 5] * a5
    )  # fmt: skip


# The derivative and the batch kernel it is inlined into carry the same flags (a callee's
# flags are dropped on inlining), so the equilibrium and the runs do the same arithmetic.
@njit(cache=True, error_model="numpy", inline="always", fastmath=FAST)
def derivative(
    state,
    brake_l,
    brake_r,
    wind,
    wind_grad,
    wind_rate,
    prm,
    canopy_cl,
    canopy_cd,
    canopy_cm,
    lines_cl,
    lines_cd,
    payload_cl,
    payload_cd,
    rho_table,
    out,
    rhs,
):  # pragma: no cover
    """State derivative of one trajectory into `out`; returns nothing.

    brake_l, brake_r: trailing-edge deflections (rad); wind: air velocity in earth axes
    (m/s, NED); wind_grad: its gradient with altitude, dw/dh (1/s); wind_rate: its rate of
    change at a fixed point, ∂w/∂t (m/s²) — the rate along the path is ∂w/∂t + dw/dh·ḣ;
    prm: parameter vector; tables: aerodynamic coefficients over α (and symmetric brake);
    rho_table: ISA density over altitude; rhs (6): scratch space.
    """
    S, b, c, g = prm[P_S], prm[P_B], prm[P_C], prm[P_G]
    rpx, rpz = prm[P_RPX], prm[P_RPZ]
    rlx, rlz = 0.5 * rpx, 0.5 * rpz
    a0, da, na = prm[P_ALPHA0], prm[P_DALPHA], int(prm[P_NALPHA])
    db, nb = prm[P_DBRAKE], int(prm[P_NBRAKE])

    phi, th, psi = state[PHI], state[THETA], state[PSI]
    u, v, w = state[U], state[V], state[W]
    p, q, r = state[P], state[Q], state[R]
    cph, sph = np.cos(phi), np.sin(phi)
    cth, sth = np.cos(th), np.sin(th)
    cps, sps = np.cos(psi), np.sin(psi)
    # R_bn: earth (NED) → body
    r00, r01, r02 = cth * cps, cth * sps, -sth
    r10 = sph * sth * cps - cph * sps
    r11 = sph * sth * sps + cph * cps
    r12 = sph * cth
    r20 = cph * sth * cps + sph * sps
    r21 = cph * sth * sps - sph * cps
    r22 = cph * cth

    h = -state[Z]
    rho = _interp1(rho_table, prm[P_H0], prm[P_DH], int(prm[P_NH]), h)
    scale = rho / prm[P_RHO_REF]  # apparent and enclosed masses scale with density

    wbx = r00 * wind[0] + r01 * wind[1] + r02 * wind[2]
    wby = r10 * wind[0] + r11 * wind[1] + r12 * wind[2]
    wbz = r20 * wind[0] + r21 * wind[1] + r22 * wind[2]
    vrx, vry, vrz = u - wbx, v - wby, w - wbz

    # --- canopy at C -------------------------------------------------------------------
    sc = np.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    alpha_c = np.arctan2(vrz, vrx)
    beta_c = np.arcsin(vry / sc)
    qs_c = 0.5 * rho * sc * sc * S
    bl = brake_l if brake_l > 0.0 else 0.0
    br = brake_r if brake_r > 0.0 else 0.0
    cl_l = _interp2(canopy_cl, a0, da, na, 0.0, db, nb, alpha_c, bl)
    cd_l = _interp2(canopy_cd, a0, da, na, 0.0, db, nb, alpha_c, bl)
    cm_l = _interp2(canopy_cm, a0, da, na, 0.0, db, nb, alpha_c, bl)
    if br == bl:
        cl_r, cd_r, cm_r = cl_l, cd_l, cm_l
    else:
        cl_r = _interp2(canopy_cl, a0, da, na, 0.0, db, nb, alpha_c, br)
        cd_r = _interp2(canopy_cd, a0, da, na, 0.0, db, nb, alpha_c, br)
        cm_r = _interp2(canopy_cm, a0, da, na, 0.0, db, nb, alpha_c, br)
    cl = 0.5 * (cl_l + cl_r) + prm[P_CLQ] * q * c / (2.0 * sc)
    cd = 0.5 * (cd_l + cd_r)
    cm = 0.5 * (cm_l + cm_r) + prm[P_CMQ] * q * c / (2.0 * sc)
    # Asymmetric brakes act on the outer part of one side: the side-to-side difference of
    # lift and drag increments, on the arm of the deflected part (§8.2: 3/32 for the outer half).
    # The lateral derivatives are strip-theory (stability-axis) quantities, and the brake
    # increments' moments lie there too (a drag change at ±y acts about the lift direction z_s,
    # a lift change about the relative wind x_s): rates are resolved in stability axes
    # (x_s along the relative wind in the plane of symmetry) and the moments rotated back.
    arm = prm[P_ARM]
    sxz = np.sqrt(vrx * vrx + vrz * vrz)
    ca, sa = vrx / sxz, vrz / sxz  # cos α, sin α
    p_s = p * ca + r * sa
    r_s = r * ca - p * sa
    cn_s = arm * (cd_r - cd_l) + prm[P_CNB] * beta_c + prm[P_CNR_F] * cd * r_s * b / (2.0 * sc)
    croll_s = (
        -arm * (cl_r - cl_l)
        + prm[P_CLB] * beta_c
        + prm[P_CLP] * p_s * b / (2.0 * sc)
        + prm[P_CLR] * cl * r_s * b / (2.0 * sc)
    )
    croll = croll_s * ca - cn_s * sa
    cn = croll_s * sa + cn_s * ca
    cy = prm[P_CYB] * beta_c
    fx, fy, fz = _point_force(qs_c, vrx, vry, vrz, sc, cl, cd)
    fy += qs_c * cy
    mx = qs_c * b * croll
    my = qs_c * c * cm
    mz = qs_c * b * cn

    # --- lines at L and payload at P ------------------------------------------------------
    for k in range(2):
        rx = rlx if k == 0 else rpx
        rz = rlz if k == 0 else rpz
        ox, oy, oz = _cross(p, q, r, rx, 0.0, rz)
        ux, uy, uz = vrx + ox, vry + oy, vrz + oz
        sp = np.sqrt(ux * ux + uy * uy + uz * uz)
        qs = 0.5 * rho * sp * sp * S
        if k == 0:
            al = np.arctan2(uz, ux)
            cl_k = _interp1(lines_cl, a0, da, na, al)
            cd_k = _interp1(lines_cd, a0, da, na, al)
        elif prm[P_PAYLOAD_FIXED] != 0.0:  # coefficients that do not vary need no angle
            cl_k, cd_k = payload_cl[0], payload_cd[0]
        else:
            al = np.arctan2(uz, ux)
            cl_k = _interp1(payload_cl, a0, da, na, al)
            cd_k = _interp1(payload_cd, a0, da, na, al)
        gx, gy, gz = _point_force(qs, ux, uy, uz, sp, cl_k, cd_k)
        fx += gx
        fy += gy
        fz += gz
        tx, ty, tz = _cross(rx, 0.0, rz, gx, gy, gz)
        mx += tx
        my += ty
        mz += tz

    # --- gravity: payload at P, canopy fabric at C; the enclosed air is buoyed ---------------
    gbx, gby, gbz = r02 * g, r12 * g, r22 * g
    mp, mc = prm[P_MP], prm[P_MC]
    fx += (mp + mc) * gbx
    fy += (mp + mc) * gby
    fz += (mp + mc) * gbz
    tx, ty, tz = _cross(rpx, 0.0, rpz, mp * gbx, mp * gby, mp * gbz)
    mx += tx
    my += ty
    mz += tz

    # --- masses about C --------------------------------------------------------------------
    mair = prm[P_MAIR] * scale
    m = mp + mc + mair
    gx_, gz_ = mp * rpx / m, mp * rpz / m  # inertial centre (air and fabric at C)
    ixx = prm[P_ICX] + prm[P_IAIRX] * scale
    iyy = prm[P_ICY] + prm[P_IAIRY] * scale
    izz = prm[P_ICZ] + prm[P_IAIRZ] * scale
    ixz = prm[P_IXZ]

    # rigid momenta about C: p = m(v + ω×r_g), h = I_C ω + m r_g×v
    ox, oy, oz = _cross(p, q, r, gx_, 0.0, gz_)
    px_, py_, pz_ = m * (u + ox), m * (v + oy), m * (w + oz)
    tx, ty, tz = _cross(gx_, 0.0, gz_, u, v, w)
    hx = ixx * p - ixz * r + m * tx
    hy = iyy * q + m * ty
    hz = izz * r - ixz * p + m * tz
    # apparent momenta (Kirchhoff), from the velocity relative to the air and the rotation:
    # [p_a; h_a] = A·[v_r; ω]
    pax = scale * _am_row(prm, 0, vrx, vry, vrz, p, q, r)
    pay = scale * _am_row(prm, 1, vrx, vry, vrz, p, q, r)
    paz = scale * _am_row(prm, 2, vrx, vry, vrz, p, q, r)
    hax = scale * _am_row(prm, 3, vrx, vry, vrz, p, q, r)
    hay = scale * _am_row(prm, 4, vrx, vry, vrz, p, q, r)
    haz = scale * _am_row(prm, 5, vrx, vry, vrz, p, q, r)

    c1 = _cross(p, q, r, px_ + pax, py_ + pay, pz_ + paz)
    # d(R_bn w)/dt = R_bn ẇ − ω × (R_bn w), with ẇ = ∂w/∂t + dw/dh·ḣ along the path
    out[X] = r00 * u + r10 * v + r20 * w
    out[Y] = r01 * u + r11 * v + r21 * w
    out[Z] = r02 * u + r12 * v + r22 * w
    climb = -out[Z]
    e0 = wind_rate[0] + wind_grad[0] * climb
    e1 = wind_rate[1] + wind_grad[1] * climb
    e2 = wind_rate[2] + wind_grad[2] * climb
    wdx = r00 * e0 + r01 * e1 + r02 * e2
    wdy = r10 * e0 + r11 * e1 + r12 * e2
    wdz = r20 * e0 + r21 * e1 + r22 * e2
    ow = _cross(p, q, r, wbx, wby, wbz)
    c2 = _cross(p, q, r, hx + hax, hy + hay, hz + haz)
    c3 = _cross(u, v, w, px_, py_, pz_)
    rhs[0] = fx - c1[0]
    rhs[1] = fy - c1[1]
    rhs[2] = fz - c1[2]
    # The Munk moment v_r × p_a of the apparent mass exists in steady flight; it is part of
    # the static aerodynamic moments the AeroModel already gives (§8.2 drops the like term
    # of the turn equation for the same reason), so it is not added again. (With Barrows'
    # coupled matrix its part from the rates, v_r × A_vω ω, is not in the static moments:
    # adding it is an open item of issue 14 — it moves the flare, the phugoid and the turn.)
    rhs[3] = mx - c2[0] - c3[0]
    rhs[4] = my - c2[1] - c3[1]
    rhs[5] = mz - c2[2] - c3[2]
    # the air's own acceleration drives the apparent mass: A·[d(R_bn w)/dt; 0]
    a0w, a1w, a2w = wdx - ow[0], wdy - ow[1], wdz - ow[2]
    for i in range(6):  # _am_row's first three columns: without "nnan" 0·x is not dropped
        k = P_AM + 6 * i
        rhs[i] += scale * (prm[k] * a0w + prm[k + 1] * a1w + prm[k + 2] * a2w)
    # ν̇ = M(s)⁻¹·rhs = B·diag(1/(1 + (s − 1) λ))·Bᵀ·rhs (see P_MINV_B)
    for i in range(6):
        acc = 0.0
        for k in range(6):
            acc += prm[P_MINV_B + 6 * k + i] * rhs[k]
        out[U + i] = acc / (1.0 + (scale - 1.0) * prm[P_MINV_L + i])
    for i in range(6):
        rhs[i] = out[U + i]
    for i in range(6):
        acc = 0.0
        for k in range(6):
            acc += prm[P_MINV_B + 6 * i + k] * rhs[k]
        out[U + i] = acc

    # kinematics
    tth = sth / cth
    out[PHI] = p + (q * sph + r * cph) * tth
    out[THETA] = q * cph - r * sph
    out[PSI] = (q * sph + r * cph) / cth


# ---------------------------------------------------------------------------------------------
# Compiled integration kernels. They live beside the state derivative they inline so that
# numba's on-disk cache, which tracks only the file a function is defined in, is refreshed
# whenever the equations change (`integrate.py` holds the Python side).
# ---------------------------------------------------------------------------------------------
RUNNING, GROUND, NOT_FINITE, TUMBLING = 0, 1, 2, 3


@njit(cache=True, inline="always")
def _table_at(times, values, side, t):
    n = times.size
    if t <= times[0]:
        return values[0, side]
    if t >= times[n - 1]:
        return values[n - 1, side]
    k = 0
    while times[k + 1] < t:
        k += 1
    f = (t - times[k]) / (times[k + 1] - times[k])
    return values[k, side] * (1.0 - f) + values[k + 1, side] * f


@njit(cache=True, inline="always")
def _wind(t, h, gusts, wind_h, wind_v, out_v, out_grad, out_rate):  # pragma: no cover - compiled
    """Air velocity (m/s), its gradient with altitude (the profile's, 1/s) and its rate at a
    fixed point (the gusts', m/s²) at time t (s) and altitude h (m)."""
    n = wind_h.size
    if h <= wind_h[0]:
        k, f, grad = 0, 0.0, 0.0
    elif h >= wind_h[n - 1]:
        k, f, grad = n - 2, 1.0, 0.0
    else:
        k = 0
        while wind_h[k + 1] < h:
            k += 1
        f = (h - wind_h[k]) / (wind_h[k + 1] - wind_h[k])
        grad = 1.0 / (wind_h[k + 1] - wind_h[k])
    for i in range(3):
        out_v[i] = wind_v[k, i] * (1.0 - f) + wind_v[k + 1, i] * f
        out_grad[i] = (wind_v[k + 1, i] - wind_v[k, i]) * grad
        out_rate[i] = 0.0
    for g in range(gusts.shape[0]):
        kind, t0, dur, rise = gusts[g, 0], gusts[g, 1], gusts[g, 2], gusts[g, 3]
        s = t - t0
        if s < 0.0 or s > dur:
            continue
        if int(kind) == GUST_ONE_MINUS_COSINE:
            w = 2.0 * np.pi / dur
            amp = 0.5 * (1.0 - np.cos(w * s))
            rate = 0.5 * w * np.sin(w * s)
        else:
            amp, rate = 1.0, 0.0
            if rise > 0.0:
                if s < rise:
                    amp, rate = s / rise, 1.0 / rise
                elif s > dur - rise:
                    amp, rate = (dur - s) / rise, -1.0 / rise
        for i in range(3):
            out_v[i] += amp * gusts[g, 4 + i]
            out_rate[i] += rate * gusts[g, 4 + i]


@njit(cache=True)
def _payload_altitude(x, rpx, rpz):  # pragma: no cover - compiled
    cph, cth, sth = np.cos(x[PHI]), np.cos(x[THETA]), np.sin(x[THETA])
    dz = -sth * rpx + cph * cth * rpz  # earth z of the payload relative to C
    return -(x[Z] + dz)


@njit(cache=True, inline="always")
def _step_one(
    x,
    t,
    dt,
    ctrl_t,
    ctrl_v,
    gusts,
    wind_h,
    wind_v,
    prm,
    t1,
    t2,
    t3,
    t4,
    t5,
    t6,
    t7,
    rho,
    kd,
    ksum,
    tmp,
    wv,
    wg,
    wr,
    rhs,
):  # pragma: no cover - compiled
    # One derivative in the loop, inlined once (four inlined copies took LLVM minutes to
    # compile); its output kd is summed into ksum with RK4's weights as it comes, so no
    # stage array is chosen per stage. The middle two stages share their time and brakes.
    h2 = 0.5 * dt
    for i in range(N_STATE):
        tmp[i] = x[i]
        ksum[i] = 0.0
    bl, br = 0.0, 0.0
    for stage in range(4):
        ts = t if stage == 0 else (t + dt if stage == 3 else t + h2)
        if stage != 2:
            bl = _table_at(ctrl_t, ctrl_v, 0, ts)
            br = _table_at(ctrl_t, ctrl_v, 1, ts)
        _wind(ts, -tmp[Z], gusts, wind_h, wind_v, wv, wg, wr)
        derivative(tmp, bl, br, wv, wg, wr, prm, t1, t2, t3, t4, t5, t6, t7, rho, kd, rhs)
        weight = 1.0 if stage == 0 or stage == 3 else 2.0
        reach = dt if stage == 2 else h2
        for i in range(N_STATE):
            ksum[i] += weight * kd[i]
            tmp[i] = x[i] + reach * kd[i]
    for i in range(N_STATE):
        x[i] += dt / 6.0 * ksum[i]


@njit(cache=True, inline="always")
def _advance(
    j,
    states,
    t0,
    dt,
    nsteps,
    every,
    ctrl_t,
    ctrl_v,
    gusts,
    wind_h,
    wind_v,
    prm,
    t1,
    t2,
    t3,
    t4,
    t5,
    t6,
    t7,
    rho,
    rec,
    status,
    stopped_at,
):  # pragma: no cover - compiled
    """Trajectory j of a batch, `nsteps` steps (run_batch's body)."""
    if status[j] != RUNNING:
        return
    x = states[j].copy()
    kd = np.empty(N_STATE)
    ksum = np.empty(N_STATE)
    tmp = np.empty(N_STATE)
    wv = np.empty(3)
    wg = np.empty(3)
    wr = np.empty(3)
    rhs = np.empty(6)
    for i in range(N_STATE):
        rec[j, 0, i] = x[i]
    # views taken once: a view made in the loop costs two atomic reference counts a step
    ct, cv, gj = ctrl_t[j], ctrl_v[j], gusts[j]
    reach = np.sqrt(prm[P_RPX] ** 2 + prm[P_RPZ] ** 2)  # no part lies lower below C
    r_slot = 0
    for s in range(nsteps):
        t = t0 + s * dt
        _step_one(
            x,
            t,
            dt,
            ct,
            cv,
            gj,
            wind_h,
            wind_v,
            prm,
            t1,
            t2,
            t3,
            t4,
            t5,
            t6,
            t7,
            rho,
            kd,
            ksum,
            tmp,
            wv,
            wg,
            wr,
            rhs,
        )
        bad = False
        for i in range(N_STATE):
            if not np.isfinite(x[i]):
                bad = True
        code = RUNNING
        if bad:
            code = NOT_FINITE
        elif abs(x[THETA]) > 1.396 or abs(x[PHI]) > 1.396:
            code = TUMBLING
        elif -x[Z] - reach < prm[P_GROUND] and (
            _payload_altitude(x, prm[P_RPX], prm[P_RPZ]) < prm[P_GROUND]
        ):
            code = GROUND
        if (s + 1) % every == 0 or code != RUNNING:
            r_slot = (s + 1 + every - 1) // every
            if r_slot < rec.shape[1]:
                for i in range(N_STATE):
                    rec[j, r_slot, i] = x[i]
        if code != RUNNING:
            status[j] = code
            stopped_at[j] = t + dt
            break
    for i in range(N_STATE):
        states[j, i] = x[i]


@njit(cache=True, parallel=True, error_model="numpy", fastmath=FAST)
def run_batch(
    states,
    t0,
    dt,
    nsteps,
    every,
    ctrl_t,
    ctrl_v,
    gusts,
    wind_h,
    wind_v,
    prm,
    t1,
    t2,
    t3,
    t4,
    t5,
    t6,
    t7,
    rho,
    rec,
    status,
    stopped_at,
):  # pragma: no cover
    """Advance every running trajectory `nsteps` steps; record every `every` steps into
    rec[:, 1:] (rec[:, 0] holds the start); stop a trajectory on the ground, on a
    non-finite state or when it tumbles. Trajectories run in parallel."""
    for j in prange(states.shape[0]):
        _advance(
            j,
            states,
            t0,
            dt,
            nsteps,
            every,
            ctrl_t,
            ctrl_v,
            gusts,
            wind_h,
            wind_v,
            prm,
            t1,
            t2,
            t3,
            t4,
            t5,
            t6,
            t7,
            rho,
            rec,
            status,
            stopped_at,
        )


# numba keys its cache by this file alone; this keys it by every source of compiled code
keep_cache_current(globals())
