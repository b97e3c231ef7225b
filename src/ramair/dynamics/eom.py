"""Rigid-body 6-DOF equations of motion of a ram-air system with apparent mass (§7–8), and
the compiled pieces every dynamics model shares: the declared layouts, the aerodynamic
tables and the loads of the canopy and of a point part.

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

The state and parameter vectors are declared below as Layouts (`ramair.layout`):
CANOPY_STATE (the 6-DOF's whole state, and the first twelve of the 9-DOF's), AERO_PARAMS
(what every model's parameter vector begins with) and RIGID_PARAMS.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

from ramair.compiled import into_batch_kernels, keep_cache_current
from ramair.layout import Layout, Slot

#: Floating-point liberties of the compiled kernels: fused multiply-adds, reciprocals for
#: repeated divisors, no signed zeros. Not "nnan"/"ninf": a diverging run must still be
#: seen (np.isfinite), and not "afn": glibc's own sincos and atan2 are faster here.
FAST = {"nsz", "arcp", "contract"}

CANOPY_STATE = Layout(
    "canopy state",
    (
        Slot("x", "m", "north position of the canopy quarter chord C (earth axes, NED)"),
        Slot("y", "m", "east position of C"),
        Slot("z", "m", "down position of C (altitude −z)"),
        Slot("phi", "rad", "bank φ of the canopy's body axes (3-2-1 Euler angles)"),
        Slot("theta", "rad", "pitch Θ of the canopy's body axes"),
        Slot("psi", "rad", "heading ψ of the canopy's body axes"),
        Slot("u", "m/s", "velocity of C, body x (forward along the chord)"),
        Slot("v", "m/s", "velocity of C, body y (right)"),
        Slot("w", "m/s", "velocity of C, body z (down, normal to the chord)"),
        Slot("p", "rad/s", "roll rate of the canopy, body axes"),
        Slot("q", "rad/s", "pitch rate of the canopy"),
        Slot("r", "rad/s", "yaw rate of the canopy"),
    ),
)
#: The rigid 6-DOF's state is the canopy's.
RIGID_STATE = CANOPY_STATE
S6 = RIGID_STATE.index

AERO_PARAMS = Layout(
    "aero params",
    (
        Slot("s", "m²", "canopy area S"),
        Slot("b", "m", "span b"),
        Slot("c", "m", "chord c"),
        Slot("g", "m/s²", "acceleration of gravity"),
        Slot("rpx", "m", "rigged payload position from C, body x: R sin μ"),
        Slot("rpz", "m", "rigged payload position from C, body z: R cos μ"),
        Slot("rho_ref", "kg/m³", "density the apparent and enclosed masses are given at"),
        Slot("cyb", "1/rad", "side force per sideslip C_Yβ"),
        Slot("clb", "1/rad", "roll per sideslip C_lβ"),
        Slot("clp", "—", "roll damping C_lp per pb/2V"),
        Slot("clr", "—", "roll due to yaw rate C_lr per unit C_L, per rb/2V"),
        Slot("cnb", "1/rad", "yaw per sideslip C_nβ"),
        Slot("cnr_f", "—", "yaw damping C_nr per unit C_D, per rb/2V"),
        Slot("cmq", "—", "pitch damping C_mq per qc/2V"),
        Slot("arm", "—", "moment arm of an asymmetric pull over the span"),
        Slot("alpha0", "rad", "first angle of attack of the tables"),
        Slot("dalpha", "rad", "angle-of-attack step of the tables"),
        Slot("nalpha", "—", "angles of attack in the tables"),
        Slot("dbrake", "rad", "brake step of the canopy tables"),
        Slot("nbrake", "—", "brake deflections in the canopy tables"),
        Slot("h0", "m", "first altitude of the density table"),
        Slot("dh", "m", "altitude step of the density table"),
        Slot("nh", "—", "altitudes in the density table"),
        Slot("clq", "—", "lift per qc/2V, C_Lq"),
        Slot("ground", "m", "ground elevation (MSL): a run stops when the payload reaches it"),
        Slot("payload_fixed", "—", "1 when the payload's coefficients do not vary with α"),
        Slot("reach", "m", "how far below C any part can be (the ground test's margin)"),
        Slot("rigging", "rad", "rigging angle μ: the lines' tables are over α + μ (eq 6's φ)"),
        Slot("line_factor", "—", "line drag factor f of eq (6): the lines' tables are per unit f"),
        Slot("lift_factor", "—", "factor on the canopy's lift coefficient (1: as tabulated)"),
        Slot("drag_factor", "—", "factor on the canopy's drag coefficient (1: as tabulated)"),
        Slot("am", "kg, kg·m, kg·m²", "apparent-mass matrix about C, 6 × 6 at ρ_ref", 36),
    ),
)

RIGID_PARAMS = Layout(
    "rigid params",
    (
        Slot("mp", "kg", "payload mass"),
        Slot("mc", "kg", "canopy fabric mass (at C)"),
        Slot("mair", "kg", "enclosed air at ρ_ref (at C)"),
        Slot("icx", "kg·m²", "rigid inertia about C, x (payload and fabric)"),
        Slot("icy", "kg·m²", "rigid inertia about C, y"),
        Slot("icz", "kg·m²", "rigid inertia about C, z"),
        Slot("ixz", "kg·m²", "rigid product of inertia about C, xz"),
        Slot("iairx", "kg·m²", "enclosed air's inertia at ρ_ref, x"),
        Slot("iairy", "kg·m²", "enclosed air's inertia at ρ_ref, y"),
        Slot("iairz", "kg·m²", "enclosed air's inertia at ρ_ref, z"),
        Slot("minv_b", "—", "B of M(s)⁻¹ = B diag(1/(1 + (s − 1)λ)) Bᵀ, 6 × 6", 36),
        Slot("minv_l", "—", "λ of the same", 6),
    ),
    base=AERO_PARAMS,
)
PA = AERO_PARAMS.index
P6 = RIGID_PARAMS.index

#: The arrays every model's kernel takes after its parameters: the AeroModel tabulated
#: over α (the canopy's also over symmetric brake; the lines' over eq (6)'s φ = α + μ and
#: per unit line factor, so that drops of other rigging angles and line drag share them)
#: and the ISA density over altitude.
AeroTables = namedtuple(
    "AeroTables",
    "canopy_cl canopy_cd canopy_cm lines_cl lines_cd payload_cl payload_cd rho",
)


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
    k = PA.AM + 6 * i
    return (
        prm[k] * a0 + prm[k + 1] * a1 + prm[k + 2] * a2
        + prm[k + 3] * a3 + prm[k + 4] * a4 + prm[k + 5] * a5
    )  # fmt: skip


@njit(cache=True, inline=into_batch_kernels, fastmath=FAST)
def _canopy_loads(prm, tab, rho, vrx, vry, vrz, p, q, r, brake_l, brake_r):  # pragma: no cover
    """Force and moment of the canopy at C (body axes, N and N·m) from its air-relative
    velocity (m/s), its rates (rad/s) and the brakes (rad)."""
    S, b, c = prm[PA.S], prm[PA.B], prm[PA.C]
    a0, da, na = prm[PA.ALPHA0], prm[PA.DALPHA], int(prm[PA.NALPHA])
    db, nb = prm[PA.DBRAKE], int(prm[PA.NBRAKE])
    sc = np.sqrt(vrx * vrx + vry * vry + vrz * vrz)
    alpha_c = np.arctan2(vrz, vrx)
    beta_c = np.arcsin(vry / sc)
    qs_c = 0.5 * rho * sc * sc * S
    bl = brake_l if brake_l > 0.0 else 0.0
    br = brake_r if brake_r > 0.0 else 0.0
    kl, kd = prm[PA.LIFT_FACTOR], prm[PA.DRAG_FACTOR]
    cl_l = kl * _interp2(tab.canopy_cl, a0, da, na, 0.0, db, nb, alpha_c, bl)
    cd_l = kd * _interp2(tab.canopy_cd, a0, da, na, 0.0, db, nb, alpha_c, bl)
    cm_l = _interp2(tab.canopy_cm, a0, da, na, 0.0, db, nb, alpha_c, bl)
    if br == bl:
        cl_r, cd_r, cm_r = cl_l, cd_l, cm_l
    else:
        cl_r = kl * _interp2(tab.canopy_cl, a0, da, na, 0.0, db, nb, alpha_c, br)
        cd_r = kd * _interp2(tab.canopy_cd, a0, da, na, 0.0, db, nb, alpha_c, br)
        cm_r = _interp2(tab.canopy_cm, a0, da, na, 0.0, db, nb, alpha_c, br)
    cl = 0.5 * (cl_l + cl_r) + prm[PA.CLQ] * q * c / (2.0 * sc)
    cd = 0.5 * (cd_l + cd_r)
    cm = 0.5 * (cm_l + cm_r) + prm[PA.CMQ] * q * c / (2.0 * sc)
    # Asymmetric brakes act on the outer part of one side: the side-to-side difference of
    # lift and drag increments, on the arm of the deflected part (§8.2: 3/32 for the outer half).
    # The lateral derivatives are strip-theory (stability-axis) quantities, and the brake
    # increments' moments lie there too (a drag change at ±y acts about the lift direction z_s,
    # a lift change about the relative wind x_s): rates are resolved in stability axes
    # (x_s along the relative wind in the plane of symmetry) and the moments rotated back.
    arm = prm[PA.ARM]
    sxz = np.sqrt(vrx * vrx + vrz * vrz)
    ca, sa = vrx / sxz, vrz / sxz  # cos α, sin α
    p_s = p * ca + r * sa
    r_s = r * ca - p * sa
    cn_s = arm * (cd_r - cd_l) + prm[PA.CNB] * beta_c + prm[PA.CNR_F] * cd * r_s * b / (2.0 * sc)
    croll_s = (
        -arm * (cl_r - cl_l)
        + prm[PA.CLB] * beta_c
        + prm[PA.CLP] * p_s * b / (2.0 * sc)
        + prm[PA.CLR] * cl * r_s * b / (2.0 * sc)
    )
    croll = croll_s * ca - cn_s * sa
    cn = croll_s * sa + cn_s * ca
    cy = prm[PA.CYB] * beta_c
    fx, fy, fz = _point_force(qs_c, vrx, vry, vrz, sc, cl, cd)
    fy += qs_c * cy
    return fx, fy, fz, qs_c * b * croll, qs_c * c * cm, qs_c * b * cn


@njit(cache=True, inline="always", fastmath=FAST)
def _part_force(prm, tab, rho, ux, uy, uz, payload):  # pragma: no cover - compiled
    """Force (body axes, N) on the lines (payload False) or the payload (True), from the
    part's own air-relative velocity (m/s, body axes)."""
    a0, da, na = prm[PA.ALPHA0], prm[PA.DALPHA], int(prm[PA.NALPHA])
    sp = np.sqrt(ux * ux + uy * uy + uz * uz)
    qs = 0.5 * rho * sp * sp * prm[PA.S]
    if not payload:  # eq (6): the lines' coefficients are f times a function of α + μ
        phi = np.arctan2(uz, ux) + prm[PA.RIGGING]
        f = prm[PA.LINE_FACTOR]
        cl_k = f * _interp1(tab.lines_cl, a0, da, na, phi)
        cd_k = f * _interp1(tab.lines_cd, a0, da, na, phi)
    elif prm[PA.PAYLOAD_FIXED] != 0.0:  # coefficients that do not vary need no angle
        cl_k, cd_k = tab.payload_cl[0], tab.payload_cd[0]
    else:
        al = np.arctan2(uz, ux)
        cl_k = _interp1(tab.payload_cl, a0, da, na, al)
        cd_k = _interp1(tab.payload_cd, a0, da, na, al)
    return _point_force(qs, ux, uy, uz, sp, cl_k, cd_k)


@njit(cache=True, inline="always", fastmath=FAST)
def _rotation(cph, sph, cth, sth, cps, sps):  # pragma: no cover - compiled
    """R_bn, earth (NED) → body, row-major, from the cosines and sines of 3-2-1 Euler
    angles φ, Θ, ψ."""
    return (
        cth * cps,
        cth * sps,
        -sth,
        sph * sth * cps - cph * sps,
        sph * sth * sps + cph * cps,
        sph * cth,
        cph * sth * cps + sph * sps,
        cph * sth * sps - sph * cps,
        cph * cth,
    )


@njit(cache=True, inline="always", fastmath=FAST)
def _air_acceleration(
    rot, u, v, w, p, q, r, wbx, wby, wbz, wind_grad, wind_rate, out, at
):  # pragma: no cover - compiled
    """Write C's earth-axis velocity (ẋ, ẏ, ż) into out[at : at + 3] and return the air's
    acceleration seen in body axes, d(R_bn w)/dt = R_bn ẇ − ω × (R_bn w), with
    ẇ = ∂w/∂t + dw/dh·ḣ along the path. rot: R_bn row-major; (wbx, wby, wbz): R_bn w."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    out[at] = r00 * u + r10 * v + r20 * w
    out[at + 1] = r01 * u + r11 * v + r21 * w
    out[at + 2] = r02 * u + r12 * v + r22 * w
    climb = -out[at + 2]
    e0 = wind_rate[0] + wind_grad[0] * climb
    e1 = wind_rate[1] + wind_grad[1] * climb
    e2 = wind_rate[2] + wind_grad[2] * climb
    wdx = r00 * e0 + r01 * e1 + r02 * e2
    wdy = r10 * e0 + r11 * e1 + r12 * e2
    wdz = r20 * e0 + r21 * e1 + r22 * e2
    ow = _cross(p, q, r, wbx, wby, wbz)
    return wdx - ow[0], wdy - ow[1], wdz - ow[2]


# The derivative and the batch kernel it is inlined into carry the same flags (a callee's
# flags are dropped on inlining), so the equilibrium and the runs do the same arithmetic.
@njit(cache=True, error_model="numpy", inline=into_batch_kernels, fastmath=FAST)
def derivative(
    state, brake_l, brake_r, wind, wind_grad, wind_rate, prm, tab, out, rhs
):  # pragma: no cover - compiled
    """State derivative of one rigid 6-DOF trajectory into `out`; returns nothing.

    brake_l, brake_r: trailing-edge deflections (rad); wind: air velocity in earth axes
    (m/s, NED); wind_grad: its gradient with altitude, dw/dh (1/s); wind_rate: its rate of
    change at a fixed point, ∂w/∂t (m/s²) — the rate along the path is ∂w/∂t + dw/dh·ḣ;
    prm: RIGID_PARAMS; tab: AeroTables; rhs (6): scratch space.
    """
    g = prm[PA.G]
    rpx, rpz = prm[PA.RPX], prm[PA.RPZ]
    rlx, rlz = 0.5 * rpx, 0.5 * rpz

    phi, th, psi = state[S6.PHI], state[S6.THETA], state[S6.PSI]
    u, v, w = state[S6.U], state[S6.V], state[S6.W]
    p, q, r = state[S6.P], state[S6.Q], state[S6.R]
    cph, sph = np.cos(phi), np.sin(phi)
    cth, sth = np.cos(th), np.sin(th)
    rot = _rotation(cph, sph, cth, sth, np.cos(psi), np.sin(psi))
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot

    h = -state[S6.Z]
    rho = _interp1(tab.rho, prm[PA.H0], prm[PA.DH], int(prm[PA.NH]), h)
    scale = rho / prm[PA.RHO_REF]  # apparent and enclosed masses scale with density

    wbx = r00 * wind[0] + r01 * wind[1] + r02 * wind[2]
    wby = r10 * wind[0] + r11 * wind[1] + r12 * wind[2]
    wbz = r20 * wind[0] + r21 * wind[1] + r22 * wind[2]
    vrx, vry, vrz = u - wbx, v - wby, w - wbz

    # --- canopy at C -------------------------------------------------------------------
    fx, fy, fz, mx, my, mz = _canopy_loads(prm, tab, rho, vrx, vry, vrz, p, q, r, brake_l, brake_r)

    # --- lines at L and payload at P ------------------------------------------------------
    for k in range(2):
        rx = rlx if k == 0 else rpx
        rz = rlz if k == 0 else rpz
        ox, oy, oz = _cross(p, q, r, rx, 0.0, rz)
        gx, gy, gz = _part_force(prm, tab, rho, vrx + ox, vry + oy, vrz + oz, k == 1)
        fx += gx
        fy += gy
        fz += gz
        tx, ty, tz = _cross(rx, 0.0, rz, gx, gy, gz)
        mx += tx
        my += ty
        mz += tz

    # --- gravity: payload at P, canopy fabric at C; the enclosed air is buoyed ---------------
    gbx, gby, gbz = r02 * g, r12 * g, r22 * g
    mp, mc = prm[P6.MP], prm[P6.MC]
    fx += (mp + mc) * gbx
    fy += (mp + mc) * gby
    fz += (mp + mc) * gbz
    tx, ty, tz = _cross(rpx, 0.0, rpz, mp * gbx, mp * gby, mp * gbz)
    mx += tx
    my += ty
    mz += tz

    # --- masses about C --------------------------------------------------------------------
    mair = prm[P6.MAIR] * scale
    m = mp + mc + mair
    gx_, gz_ = mp * rpx / m, mp * rpz / m  # inertial centre (air and fabric at C)
    ixx = prm[P6.ICX] + prm[P6.IAIRX] * scale
    iyy = prm[P6.ICY] + prm[P6.IAIRY] * scale
    izz = prm[P6.ICZ] + prm[P6.IAIRZ] * scale
    ixz = prm[P6.IXZ]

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
    a0w, a1w, a2w = _air_acceleration(
        rot, u, v, w, p, q, r, wbx, wby, wbz, wind_grad, wind_rate, out, S6.X
    )
    c2 = _cross(p, q, r, hx + hax, hy + hay, hz + haz)
    c3 = _cross(u, v, w, px_, py_, pz_)
    rhs[0] = fx - c1[0]
    rhs[1] = fy - c1[1]
    rhs[2] = fz - c1[2]
    # The Munk moment v_r × p_a of the apparent mass exists in steady flight; it is part of
    # the static aerodynamic moments the AeroModel already gives (§8.2 drops the like term
    # of the turn equation for the same reason), so it is not added again. (With Barrows'
    # coupled matrix its part from the rates, v_r × A_vω ω, is not in the static moments:
    # adding it is an open item — it moves the flare, the phugoid and the turn.)
    rhs[3] = mx - c2[0] - c3[0]
    rhs[4] = my - c2[1] - c3[1]
    rhs[5] = mz - c2[2] - c3[2]
    # the air's own acceleration drives the apparent mass: A·[d(R_bn w)/dt; 0]
    for i in range(6):  # _am_row's first three columns: without "nnan" 0·x is not dropped
        k = PA.AM + 6 * i
        rhs[i] += scale * (prm[k] * a0w + prm[k + 1] * a1w + prm[k + 2] * a2w)
    # ν̇ = M(s)⁻¹·rhs = B·diag(1/(1 + (s − 1) λ))·Bᵀ·rhs (see RIGID_PARAMS' minv_b)
    for i in range(6):
        acc = 0.0
        for k in range(6):
            acc += prm[P6.MINV_B + 6 * k + i] * rhs[k]
        out[S6.U + i] = acc / (1.0 + (scale - 1.0) * prm[P6.MINV_L + i])
    for i in range(6):
        rhs[i] = out[S6.U + i]
    for i in range(6):
        acc = 0.0
        for k in range(6):
            acc += prm[P6.MINV_B + 6 * i + k] * rhs[k]
        out[S6.U + i] = acc

    # kinematics
    _euler_rates(cph, sph, cth, sth, p, q, r, out, S6.PHI)


@njit(cache=True, inline="always", fastmath=FAST)
def _euler_rates(cph, sph, cth, sth, p, q, r, out, at):  # pragma: no cover - compiled
    """3-2-1 Euler-angle rates (φ̇, Θ̇, ψ̇) of body rates p, q, r (rad/s) into
    out[at : at + 3], from the cosines and sines of φ and Θ."""
    tth = sth / cth
    out[at] = p + (q * sph + r * cph) * tth
    out[at + 1] = q * cph - r * sph
    out[at + 2] = (q * sph + r * cph) / cth


# numba keys its cache by this file alone; this keys it by every source of compiled code
keep_cache_current(globals())
