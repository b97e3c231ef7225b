"""The dynamics model of a system: parameters and aerodynamic tables for the compiled
equations of motion (`ramair.dynamics.eom`), built from any system and its AeroModel."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ramair.aero.lateral import CN_R_PER_CD, CONTROL_ARM_OUTER_HALF
from ramair.aero.model import AeroModel
from ramair.aero.table import system_aero
from ramair.dynamics.apparent_mass import ApparentMass, apparent_mass, barrows_apparent_mass
from ramair.dynamics.eom import (
    N_PARAM,
    N_STATE,
    P_ALPHA0,
    P_AM,
    P_ARM,
    P_B,
    P_C,
    P_CLB,
    P_CLP,
    P_CLQ,
    P_CLR,
    P_CMQ,
    P_CNB,
    P_CNR_F,
    P_CYB,
    P_DALPHA,
    P_DBRAKE,
    P_DH,
    P_G,
    P_GROUND,
    P_H0,
    P_IAIRX,
    P_IAIRY,
    P_IAIRZ,
    P_ICX,
    P_ICY,
    P_ICZ,
    P_IXZ,
    P_MAIR,
    P_MC,
    P_MINV_B,
    P_MINV_L,
    P_MP,
    P_NALPHA,
    P_NBRAKE,
    P_NH,
    P_PAYLOAD_FIXED,
    P_RHO_REF,
    P_RPX,
    P_RPZ,
    P_S,
    derivative,
)
from ramair.environment import Environment
from ramair.errors import AnalysisError, InputError
from ramair.system import G0, System

#: Tabulation of the AeroModel: α from −30° to 90° by 0.05°, brakes by 0.25°.
ALPHA_TABLE = (np.radians(-30.0), np.radians(0.05), 2401)
BRAKE_STEP = np.radians(0.25)
#: ISA density table: −500 m to 25 km by 10 m.
RHO_TABLE = (-500.0, 10.0, 2551)


@dataclass(frozen=True)
class LateralDerivatives:
    """Lateral-directional derivatives of the canopy (stability axes — x along the relative
    wind in the plane of symmetry — as strip theory defines them; the equations of motion
    resolve p and r there and rotate the moments back; reference S, b; rates as p·b/2V,
    r·b/2V; pitch damping as q·c/2V about the body axes).

    cy_beta: side force per sideslip; cl_beta, cn_beta: roll and yaw per sideslip (§8.2:
    C_nβ = 0 for an unswept wing); cl_p: roll damping; cl_r: roll due to yaw rate per unit
    C_L; cn_r: yaw damping per unit C_D (§8.2: C_nr = −C_D/6); cm_q: pitch damping about c/4;
    control_arm: the moment arm of an asymmetric pull over the span (§8.2: 3/32 for control
    lines on the outer half of each side).
    """

    cy_beta: float
    cl_beta: float
    cl_p: float
    cl_r: float
    cn_beta: float
    cn_r: float
    cm_q: float
    cl_q: float = 0.0
    control_arm: float = CONTROL_ARM_OUTER_HALF

    @classmethod
    def defaults(cls, aero: AeroModel) -> LateralDerivatives:
        """Strip-theory defaults for a rectangular arc wing of lift slope a:
        C_Yβ = −a·sin²β (the arc's tilted panels, β = b/4R), C_lp = −a/6, C_lr = C_L/4.

        The canopy's own pitch-rate derivatives are zero: like the reference's model, the
        canopy is a quasi-steady force element at its quarter chord, whose static
        coefficients (the AeroModel's) are taken at the local air velocity — the system's
        pitch damping comes from the motion of that point about the centre of mass. See
        `thin_wing_pitch_rates` for the alternative.
        """
        a = float(aero.lift_slope)
        beta = float(aero.anhedral)
        return cls(
            cy_beta=-a * np.sin(beta) ** 2,
            cl_beta=0.0,
            cl_p=-a / 6.0,
            cl_r=0.25,
            cn_beta=0.0,
            cn_r=CN_R_PER_CD,
            cm_q=0.0,
            cl_q=0.0,
        )

    def thin_wing_pitch_rates(self, aero: AeroModel) -> LateralDerivatives:
        """The same derivatives with the pitch-rate terms of a thin wing pitching about its
        quarter chord (2π and −π/2 per qc/2V), scaled by a/2π: C_Lq = a, C_mq = −a/4."""
        a = float(aero.lift_slope)
        return replace(self, cm_q=-a / 4.0, cl_q=a)


#: The apparent-mass models the dynamics fly: Barrows' arched wing (the default: its
#: sideways mass and sway–roll coupling) or Lissaman & Brown's diagonal set.
APPARENT_MASS_MODELS = ("barrows", "lissaman-brown")
DEFAULT_APPARENT_MASSES = "barrows"


def apparent_mass_matrix(system: System, density: float, model: str) -> np.ndarray:
    """The 6 × 6 apparent-mass matrix about the canopy quarter chord (u, v, w, p, q, r) of
    `model` (APPARENT_MASS_MODELS) at `density` (kg/m³)."""
    if model == "barrows":
        return barrows_apparent_mass(system, density).matrix
    if model == "lissaman-brown":
        am = apparent_mass(system, density)
        return np.diag([am.A, am.B, am.C, am.IA, am.IB, am.IC])
    raise InputError("apparent_masses", model, f"must be one of {', '.join(APPARENT_MASS_MODELS)}")


@dataclass(frozen=True, eq=False)
class DynamicsModel:
    """Everything the compiled equations of motion need, for one system."""

    system: System
    params: np.ndarray
    canopy_cl: np.ndarray
    canopy_cd: np.ndarray
    canopy_cm: np.ndarray
    lines_cl: np.ndarray
    lines_cd: np.ndarray
    payload_cl: np.ndarray
    payload_cd: np.ndarray
    rho_table: np.ndarray
    aero: AeroModel = field(repr=False)
    added: ApparentMass = field(repr=False)
    lateral: LateralDerivatives = field(repr=False)
    reference_altitude: float = 0.0
    apparent_masses: str = DEFAULT_APPARENT_MASSES
    #: The 6 × 6 apparent-mass matrix flown, about the canopy quarter chord, at the
    #: reference density (`added` holds Lissaman & Brown's terms and the enclosed air).
    apparent_matrix: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        # Derived parameters follow what they are made of, also when a copy of the model is
        # given changed parameters or tables (dataclasses.replace): the mass matrix's
        # closed-form inverse, and whether the payload's coefficients vary with its angle.
        prm = np.array(self.params, dtype=float)
        fixed = np.ptp(self.payload_cl) == 0.0 and np.ptp(self.payload_cd) == 0.0
        prm[P_PAYLOAD_FIXED] = float(fixed)
        B, lam = mass_matrix_inverse(prm)
        prm[P_MINV_B : P_MINV_B + 36] = B.ravel()
        prm[P_MINV_L : P_MINV_L + 6] = lam
        object.__setattr__(self, "params", prm)

    @classmethod
    def from_system(
        cls,
        system: System,
        altitude: float = 0.0,
        lateral: LateralDerivatives | None = None,
        environment: Environment | None = None,
        apparent_masses: str = DEFAULT_APPARENT_MASSES,
        aero: AeroModel | None = None,
    ) -> DynamicsModel:
        """The dynamics of `system`; apparent and enclosed masses are evaluated at
        `altitude` (m) and scaled with density as the system climbs or descends.
        environment: its atmosphere gives the density and its ground stops a run (default
        ISA, ground at sea level); its wind is given to `simulate` as a profile. aero: the
        AeroModel to fly (default the system's own); apparent_masses: APPARENT_MASS_MODELS."""
        env = environment or Environment()
        if not system.payload.mass > 0:
            raise InputError(
                "payload.mass", system.payload.mass, "the dynamics need a payload mass > 0 kg"
            )
        aero = system_aero(system) if aero is None else aero
        if aero.coefficients(0.0).canopy.Cm is None:
            raise InputError(
                "canopy.cm0",
                None,
                "the dynamics need the canopy's pitching moment: give canopy.cm0, "
                "canopy.section or canopy.table",
            )
        if not system.payload.mass > 0:
            raise InputError("payload.mass", system.payload.mass, "must be > 0 for the dynamics")
        lateral = lateral or LateralDerivatives.defaults(aero)
        rho_ref = float(env.density(altitude))
        added = apparent_mass(system, rho_ref)
        apparent_matrix = apparent_mass_matrix(system, rho_ref, apparent_masses)
        a0, da, na = ALPHA_TABLE
        alpha = a0 + da * np.arange(na)
        nb = round(system.brakes.max / BRAKE_STEP) + 1
        brakes = np.linspace(0.0, system.brakes.max, nb)
        grid = aero.coefficients(alpha[:, None], brakes[None, :])
        flat = aero.coefficients(alpha, 0.0)
        R, mu = system.line_length, system.rigging.angle
        m_p, m_c = system.payload.mass, system.canopy.mass
        rpx, rpz = R * np.sin(mu), R * np.cos(mu)
        b, c, t = system.canopy.span, system.canopy.chord, added.thickness
        fabric = (
            m_c * (b * b + t * t) / 12,
            m_c * (c * c + t * t) / 12,
            m_c * (b * b + c * c) / 12,
        )
        prm = np.zeros(N_PARAM)
        prm[P_S], prm[P_B], prm[P_C], prm[P_G] = system.canopy.area, b, c, G0
        prm[P_RPX], prm[P_RPZ] = rpx, rpz
        prm[P_MP], prm[P_MC], prm[P_MAIR] = m_p, m_c, added.enclosed_mass
        prm[P_ICX] = m_p * rpz**2 + fabric[0]
        prm[P_ICY] = m_p * (rpx**2 + rpz**2) + fabric[1]
        prm[P_ICZ] = m_p * rpx**2 + fabric[2]
        prm[P_IXZ] = m_p * rpx * rpz
        prm[P_IAIRX], prm[P_IAIRY], prm[P_IAIRZ] = added.enclosed_inertia
        prm[P_AM : P_AM + 36] = apparent_matrix.ravel()
        prm[P_RHO_REF] = rho_ref
        prm[P_CYB], prm[P_CLB], prm[P_CLP] = lateral.cy_beta, lateral.cl_beta, lateral.cl_p
        prm[P_CLR], prm[P_CNB], prm[P_CNR_F] = lateral.cl_r, lateral.cn_beta, lateral.cn_r
        prm[P_CMQ], prm[P_ARM] = lateral.cm_q, lateral.control_arm
        prm[P_CLQ] = lateral.cl_q
        prm[P_ALPHA0], prm[P_DALPHA], prm[P_NALPHA] = a0, da, na
        prm[P_DBRAKE], prm[P_NBRAKE] = brakes[1] - brakes[0] if nb > 1 else 1.0, nb
        h0, dh, nh = RHO_TABLE
        prm[P_H0], prm[P_DH], prm[P_NH] = h0, dh, nh
        rho_table = np.asarray(env.density(h0 + dh * np.arange(nh)), dtype=float)
        prm[P_GROUND] = env.ground
        return cls(
            system=system,
            params=prm,
            canopy_cl=np.ascontiguousarray(grid.canopy.CL, dtype=float),
            canopy_cd=np.ascontiguousarray(grid.canopy.CD, dtype=float),
            canopy_cm=np.ascontiguousarray(grid.canopy.Cm, dtype=float),
            lines_cl=np.ascontiguousarray(flat.lines.CL, dtype=float),
            lines_cd=np.ascontiguousarray(flat.lines.CD, dtype=float),
            payload_cl=np.ascontiguousarray(np.broadcast_to(flat.payload.CL, alpha.shape), float),
            payload_cd=np.ascontiguousarray(np.broadcast_to(flat.payload.CD, alpha.shape), float),
            rho_table=rho_table,
            aero=aero,
            added=added,
            lateral=lateral,
            reference_altitude=float(altitude),
            apparent_masses=apparent_masses,
            apparent_matrix=apparent_matrix,
        )

    @property
    def tables(self) -> tuple:
        """The arrays the compiled kernel takes after the parameters, in order."""
        return (
            self.canopy_cl,
            self.canopy_cd,
            self.canopy_cm,
            self.lines_cl,
            self.lines_cd,
            self.payload_cl,
            self.payload_cd,
            self.rho_table,
        )

    @property
    def payload_offset(self) -> np.ndarray:
        """Payload position relative to the canopy quarter chord, body axes (m)."""
        return np.array([self.params[P_RPX], 0.0, self.params[P_RPZ]])

    def state_derivative(
        self,
        state: np.ndarray,
        brake_left: float = 0.0,
        brake_right: float = 0.0,
        wind: np.ndarray | None = None,
        wind_rate: np.ndarray | None = None,
        wind_gradient: np.ndarray | None = None,
    ) -> np.ndarray:
        """The state derivative of one state (for linearisation and tests). wind: air
        velocity (m/s, NED); wind_rate: its rate at a fixed point (m/s²); wind_gradient:
        its gradient with altitude (1/s)."""
        out = np.empty(N_STATE)

        def vec(a):
            return np.zeros(3) if a is None else np.asarray(a, dtype=float)

        derivative(
            np.asarray(state, dtype=float),
            float(brake_left),
            float(brake_right),
            vec(wind),
            vec(wind_gradient),
            vec(wind_rate),
            self.params,
            *self.tables,
            out,
            np.empty(6),
        )
        return out


def mass_matrix(prm: np.ndarray, scale: float) -> np.ndarray:
    """The 6 × 6 mass matrix about the canopy quarter chord C (kg, kg·m, kg·m²) at density
    ratio `scale` = ρ/ρ_ref: the rigid payload and fabric, the enclosed air and the apparent
    masses, the last two in proportion to density (docs/dynamics.md)."""
    mp, rpx, rpz = prm[P_MP], prm[P_RPX], prm[P_RPZ]
    m = mp + prm[P_MC] + prm[P_MAIR] * scale
    M = prm[P_AM : P_AM + 36].reshape(6, 6) * scale
    M[[0, 1, 2], [0, 1, 2]] += m
    # −m [r_g]× and m [r_g]×, with m r_g = m_p r_P (the air and fabric sit at C)
    M[0, 4] += mp * rpz
    M[4, 0] += mp * rpz
    M[1, 3] -= mp * rpz
    M[3, 1] -= mp * rpz
    M[1, 5] += mp * rpx
    M[5, 1] += mp * rpx
    M[2, 4] -= mp * rpx
    M[4, 2] -= mp * rpx
    M[3, 3] += prm[P_ICX] + prm[P_IAIRX] * scale
    M[4, 4] += prm[P_ICY] + prm[P_IAIRY] * scale
    M[5, 5] += prm[P_ICZ] + prm[P_IAIRZ] * scale
    M[3, 5] -= prm[P_IXZ]
    M[5, 3] -= prm[P_IXZ]
    return M


def mass_matrix_inverse(prm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """B and λ with M(s)⁻¹ = B·diag(1/(1 + (s − 1) λ))·Bᵀ for every density ratio s.

    M(s) = M(1) + (s − 1)·M_ρ is affine in s. With M(1) = L Lᵀ (Cholesky) and the
    eigen-decomposition L⁻¹ M_ρ L⁻ᵀ = Q Λ Qᵀ, M(s) = L Q (I + (s − 1) Λ) Qᵀ Lᵀ, so
    B = L⁻ᵀ Q: the compiled derivative inverts the mass matrix with two products instead of
    solving a 6 × 6 system at every call. M(1) must be symmetric positive definite."""
    m1 = mass_matrix(prm, 1.0)
    m_rho = mass_matrix(prm, 2.0) - m1
    if not np.allclose(m1, m1.T, rtol=0.0, atol=1e-9 * np.abs(m1).max()):
        raise AnalysisError("the mass matrix is not symmetric: the apparent masses must be")
    try:
        L = np.linalg.cholesky(m1)
    except np.linalg.LinAlgError:
        raise AnalysisError(
            "the mass matrix is not positive definite: check the masses and the apparent masses"
        ) from None
    Linv = np.linalg.inv(L)
    lam, Q = np.linalg.eigh(Linv @ m_rho @ Linv.T)
    return Linv.T @ Q, lam
