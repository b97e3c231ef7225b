"""The dynamics models of a system — the rigid 6-DOF (`DynamicsModel`) and the two-body
9-DOF (`TwoBodyModel`) — behind one protocol (`ramair.dynamics.protocol`): parameters and
aerodynamic tables for their compiled equations of motion (`eom`, `two_body`), built from
any system and its AeroModel."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np

from ramair.aero.factors import AeroFactors, check_factor
from ramair.aero.lateral import CN_R_PER_CD, CONTROL_ARM_OUTER_HALF
from ramair.aero.model import AeroModel
from ramair.aero.table import system_aero
from ramair.dynamics.apparent_mass import ApparentMass, apparent_mass, barrows_apparent_mass
from ramair.dynamics.eom import (
    P6,
    PA,
    RIGID_PARAMS,
    RIGID_STATE,
    S6,
    AeroTables,
    derivative,
)
from ramair.dynamics.kinds import RIGID, TWO_BODY, Rigid, TwoBody
from ramair.dynamics.two_body import (
    P9,
    S9,
    TWO_BODY_PARAMS,
    TWO_BODY_STATE,
    WORK,
    two_body_derivative,
)
from ramair.environment import Environment
from ramair.errors import AnalysisError, InputError
from ramair.layout import Layout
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


def kernel_tables(tables: AeroTables) -> AeroTables:
    """The tables as the compiled kernels take them: float64, C-ordered and writable (the
    same arrays when they are already). numba compiles a kernel afresh for each kind of
    array it is given — a read-only one is another kind — and two such compilations need not
    round alike, so one kind throughout keeps every run, here or on a cluster's worker (whose
    unpickled arrays are writable), to the same bits."""
    return AeroTables(*(np.require(a, dtype=float, requirements=["C", "W"]) for a in tables))


def unit_line_tables(
    aero: AeroModel, phi: np.ndarray, rigging: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """The lines' lift and drag of `aero` over eq (6)'s φ = α + μ (rad), per unit line factor
    f, and f: with μ and f among the parameters, one table serves drops of any rigging angle
    and line drag (eq 6: C_L = −f cos²φ sin φ, C_D = f cos³φ; f is the drag at φ = 0)."""
    f = float(np.asarray(aero.coefficients(-rigging, 0.0).lines.CD))
    if not f > 0.0:  # no drag at φ = 0: the lines' coefficients as they are, f = 1
        f = 1.0
    lines = aero.coefficients(phi - rigging, 0.0).lines
    return np.asarray(lines.CL) / f, np.asarray(lines.CD) / f, f


@dataclass(frozen=True)
class Tabulated:
    """What every model builds alike: the AeroModel tabulated for the compiled kernels, the
    apparent and enclosed masses at the reference density, and the parameters they fill
    (AERO_PARAMS) in a vector of the model's layout."""

    params: np.ndarray
    tables: AeroTables
    aero: AeroModel
    added: ApparentMass
    lateral: LateralDerivatives
    apparent_matrix: np.ndarray

    @classmethod
    def build(
        cls,
        layout: Layout,
        system: System,
        altitude: float,
        lateral: LateralDerivatives | None,
        environment: Environment | None,
        apparent_masses: str,
        aero: AeroModel | None,
        canopy: tuple | None = None,
    ) -> Tabulated:
        """canopy: the canopy's tables (C_L, C_D, C_m over α and brake) when they are known
        to be the system's already (`_Model.varied`): the rest is built afresh."""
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
        lateral = lateral or LateralDerivatives.defaults(aero)
        rho_ref = float(env.density(altitude))
        added = apparent_mass(system, rho_ref)
        apparent_matrix = apparent_mass_matrix(system, rho_ref, apparent_masses)
        a0, da, na = ALPHA_TABLE
        alpha = a0 + da * np.arange(na)
        nb = round(system.brakes.max / BRAKE_STEP) + 1
        brakes = np.linspace(0.0, system.brakes.max, nb)
        if canopy is None:
            grid = aero.coefficients(alpha[:, None], brakes[None, :]).canopy
            canopy = (grid.CL, grid.CD, grid.Cm)
        flat = aero.coefficients(alpha, 0.0)
        # the lines' rigging is the AeroModel's (a model rigged otherwise than its system
        # is flown with its own lines' angle, as `trim` would)
        rig = float(getattr(aero, "rigging", system.rigging.angle))
        lines_cl, lines_cd, line_factor = unit_line_tables(aero, alpha, rig)
        R, mu = system.line_length, system.rigging.angle
        prm = layout.zeros()
        prm[PA.S], prm[PA.B], prm[PA.C], prm[PA.G] = (
            system.canopy.area,
            system.canopy.span,
            system.canopy.chord,
            G0,
        )
        prm[PA.RPX], prm[PA.RPZ] = R * np.sin(mu), R * np.cos(mu)
        prm[PA.REACH] = R + system.payload_size  # no part hangs lower below C
        prm[PA.RIGGING], prm[PA.LINE_FACTOR] = rig, line_factor
        prm[PA.LIFT_FACTOR], prm[PA.DRAG_FACTOR] = 1.0, 1.0
        prm[PA.AM : PA.AM + 36] = apparent_matrix.ravel()
        prm[PA.RHO_REF] = rho_ref
        prm[PA.CYB], prm[PA.CLB], prm[PA.CLP] = lateral.cy_beta, lateral.cl_beta, lateral.cl_p
        prm[PA.CLR], prm[PA.CNB], prm[PA.CNR_F] = lateral.cl_r, lateral.cn_beta, lateral.cn_r
        prm[PA.CMQ], prm[PA.ARM] = lateral.cm_q, lateral.control_arm
        prm[PA.CLQ] = lateral.cl_q
        prm[PA.ALPHA0], prm[PA.DALPHA], prm[PA.NALPHA] = a0, da, na
        prm[PA.DBRAKE], prm[PA.NBRAKE] = brakes[1] - brakes[0] if nb > 1 else 1.0, nb
        h0, dh, nh = RHO_TABLE
        prm[PA.H0], prm[PA.DH], prm[PA.NH] = h0, dh, nh
        prm[PA.GROUND] = env.ground
        tables = AeroTables(
            canopy_cl=canopy[0],
            canopy_cd=canopy[1],
            canopy_cm=canopy[2],
            lines_cl=lines_cl,
            lines_cd=lines_cd,
            payload_cl=np.broadcast_to(flat.payload.CL, alpha.shape),
            payload_cd=np.broadcast_to(flat.payload.CD, alpha.shape),
            rho=env.density(h0 + dh * np.arange(nh)),
        )
        tables = kernel_tables(tables)
        return cls(prm, tables, aero, added, lateral, apparent_matrix)

    def fabric_inertia(self, system: System) -> tuple[float, float, float]:
        """The canopy fabric's inertia about C, kg·m²: a plate b × c × t."""
        m_c, b, c = system.canopy.mass, system.canopy.span, system.canopy.chord
        t = self.added.thickness
        return (m_c * (b * b + t * t) / 12, m_c * (c * c + t * t) / 12, m_c * (b * b + c * c) / 12)


@dataclass(frozen=True, eq=False)
class _Model:
    """The fields and methods both models share (see `ramair.dynamics.protocol`)."""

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
    #: The flight environment the model was built in (its air and ground).
    environment: Environment | None = field(default=None, repr=False)

    def _payload_fixed(self, prm: np.ndarray) -> None:
        fixed = np.ptp(self.payload_cl) == 0.0 and np.ptp(self.payload_cd) == 0.0
        prm[PA.PAYLOAD_FIXED] = float(fixed)

    @classmethod
    def _fields(cls, system, built: Tabulated, altitude, apparent_masses, environment) -> dict:
        t = built.tables
        return dict(
            environment=environment,
            system=system,
            params=built.params,
            canopy_cl=t.canopy_cl,
            canopy_cd=t.canopy_cd,
            canopy_cm=t.canopy_cm,
            lines_cl=t.lines_cl,
            lines_cd=t.lines_cd,
            payload_cl=t.payload_cl,
            payload_cd=t.payload_cd,
            rho_table=t.rho,
            aero=built.aero,
            added=built.added,
            lateral=built.lateral,
            reference_altitude=float(altitude),
            apparent_masses=apparent_masses,
            apparent_matrix=built.apparent_matrix,
        )

    @property
    def tables(self) -> AeroTables:
        """The arrays the compiled kernel takes after the parameters (`kernel_tables`)."""
        return kernel_tables(
            AeroTables(
                self.canopy_cl,
                self.canopy_cd,
                self.canopy_cm,
                self.lines_cl,
                self.lines_cd,
                self.payload_cl,
                self.payload_cd,
                self.rho_table,
            )
        )

    @property
    def aero_factors(self) -> tuple[float, float]:
        """The factors (lift, drag) on the canopy's tabulated coefficients."""
        return float(self.params[PA.LIFT_FACTOR]), float(self.params[PA.DRAG_FACTOR])

    @property
    def tabulated_aero(self) -> AeroModel:
        """The AeroModel the tables were made of: `aero` without the factors on them."""
        return self.aero.base if self.aero_factors != (1.0, 1.0) else self.aero

    def with_aero_factors(self, lift: float = 1.0, drag: float = 1.0):
        """The same model with the canopy's lift and drag coefficients (its brakes' too)
        multiplied by `lift` and `drag` (in place of any factors given before): an
        aerodynamic uncertainty flown on the same tables, so that such drops share a batch
        (`ramair.mission.flight.fly`). Its `aero` is the `AeroFactors` model it flies, so
        its §6 trim is its equilibrium's."""
        lift, drag = check_factor("lift_factor", lift), check_factor("drag_factor", drag)
        tabulated = self.tabulated_aero
        prm = np.array(self.params, dtype=float)
        prm[PA.LIFT_FACTOR], prm[PA.DRAG_FACTOR] = lift, drag
        aero = tabulated if (lift, drag) == (1.0, 1.0) else AeroFactors(tabulated, lift, drag)
        return replace(self, params=prm, aero=aero)

    def varied(self, payload_mass: float | None = None, rigging: float | None = None):
        """The same model with another payload mass (kg) and rigging angle μ (rad), and the
        same aerodynamic factors: its own masses, inertias, payload position and lines'
        angle, built on this model's canopy tables — neither changes the canopy's
        coefficients — so in a fraction of a full build (for batches of dispersed drops)."""
        from ramair.aero.table import with_rigging

        system = self.system
        if payload_mass is not None:
            system = replace(system, payload=replace(system.payload, mass=float(payload_mass)))
        if rigging is not None:
            system = replace(system, rigging=replace(system.rigging, angle=float(rigging)))
        aero = self.tabulated_aero
        if rigging is not None:
            aero = with_rigging(aero, float(rigging))
        extra = {}
        if isinstance(self, TwoBodyModel):
            own = self.joint == JointProperties.of(self.system)  # the default follows the mass
            extra["joint"] = JointProperties.of(system) if own else self.joint
        model = type(self).from_system(
            system,
            self.reference_altitude,
            self.lateral,
            self.environment,
            self.apparent_masses,
            aero,
            _canopy=(self.canopy_cl, self.canopy_cd, self.canopy_cm),
            **extra,
        )
        return model.with_aero_factors(*self.aero_factors)

    @property
    def payload_offset(self) -> np.ndarray:
        """The rigged payload position relative to the canopy quarter chord, body axes (m)."""
        return np.array([self.params[PA.RPX], 0.0, self.params[PA.RPZ]])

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
        state = np.asarray(state, dtype=float)
        if state.shape != (self.state_layout.size,):
            raise InputError(
                "state",
                state.shape,
                f"must be {self.state_layout.size} floats of the {self.name} "
                f"({self.state_layout.name})",
            )
        out = np.empty(self.state_layout.size)

        def vec(a):
            return np.zeros(3) if a is None else np.asarray(a, dtype=float)

        # by the kind's type, as the kernels choose it (`kinds`): no other model's by default
        kernel = {Rigid: derivative, TwoBody: two_body_derivative}[type(self.kind)]
        kernel(
            state,
            float(brake_left),
            float(brake_right),
            vec(wind),
            vec(wind_gradient),
            vec(wind_rate),
            self.params,
            self.tables,
            out,
            np.empty(WORK),
        )
        return out


@dataclass(frozen=True, eq=False)
class DynamicsModel(_Model):
    """The rigid 6-DOF: canopy, lines and payload as one body (eom.py)."""

    name: ClassVar[str] = "6dof"
    kind: ClassVar[Rigid] = RIGID
    state_layout: ClassVar[Layout] = RIGID_STATE
    param_layout: ClassVar[Layout] = RIGID_PARAMS

    def __post_init__(self) -> None:
        # Derived parameters follow what they are made of, also when a copy of the model is
        # given changed parameters or tables (dataclasses.replace): the mass matrix's
        # closed-form inverse, and whether the payload's coefficients vary with its angle.
        prm = np.array(self.params, dtype=float)
        self._payload_fixed(prm)
        B, lam = mass_matrix_inverse(prm)
        prm[P6.MINV_B : P6.MINV_B + 36] = B.ravel()
        prm[P6.MINV_L : P6.MINV_L + 6] = lam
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
        _canopy: tuple | None = None,
    ) -> DynamicsModel:
        """The dynamics of `system`; apparent and enclosed masses are evaluated at
        `altitude` (m) and scaled with density as the system climbs or descends.
        environment: its atmosphere gives the density and its ground stops a run (default
        ISA, ground at sea level); its wind is given to `simulate` as a profile. aero: the
        AeroModel to fly (default the system's own); apparent_masses: APPARENT_MASS_MODELS."""
        built = Tabulated.build(
            RIGID_PARAMS, system, altitude, lateral, environment, apparent_masses, aero, _canopy
        )
        prm, added = built.params, built.added
        m_p, m_c = system.payload.mass, system.canopy.mass
        rpx, rpz = prm[PA.RPX], prm[PA.RPZ]
        fabric = built.fabric_inertia(system)
        prm[P6.MP], prm[P6.MC], prm[P6.MAIR] = m_p, m_c, added.enclosed_mass
        prm[P6.ICX] = m_p * rpz**2 + fabric[0]
        prm[P6.ICY] = m_p * (rpx**2 + rpz**2) + fabric[1]
        prm[P6.ICZ] = m_p * rpx**2 + fabric[2]
        prm[P6.IXZ] = m_p * rpx * rpz
        prm[P6.IAIRX], prm[P6.IAIRY], prm[P6.IAIRZ] = added.enclosed_inertia
        return cls(**cls._fields(system, built, altitude, apparent_masses, environment))

    def payload_body(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) of the payload's centre from C and its velocity (m/s), canopy body
        axes, of states (n, 12)."""
        r_p = np.broadcast_to(self.payload_offset, (states.shape[0], 3))
        v = states[:, S6.U : S6.W + 1] + np.cross(states[:, S6.P : S6.R + 1], r_p)
        return np.array(r_p), v

    def equilibrium(self, brake=0.0, altitude=0.0, heading=0.0, wind=None):
        """The steady glide of the 6-DOF: (state, the §6 trim it was refined from)."""
        from ramair.dynamics.equilibrium import trimmed_state

        return trimmed_state(self, brake, altitude, heading, wind)


#: The joint's default damping, a fraction of each relative axis' critical damping.
JOINT_DAMPING_RATIO = 0.1


@dataclass(frozen=True)
class JointProperties:
    """The 9-DOF's joint and payload body as flown: the payload's inertia about its centre
    (kg·m², payload axes, a cube of side `payload_size` m), the confluence point's height
    above the payload's centre (m), and the stiffness (N·m/rad) and damping (N·m·s/rad)
    about the relative roll, pitch and yaw (docs/dynamics.md)."""

    payload_size: float
    payload_inertia: tuple[float, float, float]
    confluence_height: float
    stiffness: tuple[float, float, float]
    damping: tuple[float, float, float]

    @classmethod
    def of(cls, system: System) -> JointProperties:
        """The joint of `system`: its [joint] table, with each value left out estimated.

        Pitch: the risers hinge fore and aft, so no spring (gravity on the payload below J
        restores it). Yaw: a twist of the two risers, spread s over their length l, lifts
        the payload like a bifilar pendulum, k = m g s²/(4 l). Roll: the line fan, spread
        over the span b at the canopy and s at the risers over the line length R, resists
        like a bifilar of those spreads, k = m g s b/(4 R). Damping: JOINT_DAMPING_RATIO of
        each axis' critical damping with its spring, gravity's m g d for roll and pitch,
        and the payload's inertia about J.
        """
        j = system.joint
        m, g = system.payload.mass, G0
        a = system.payload_size
        d = system.confluence_height
        s = j.riser_spread if j.riser_spread is not None else a
        inertia = (m * a * a / 6.0,) * 3
        estimated = (
            m * g * s * system.canopy.span / (4.0 * system.line_length),
            0.0,
            m * g * s * s / (4.0 * j.riser_length),
        )
        given = (j.roll_stiffness, j.pitch_stiffness, j.yaw_stiffness)
        k = tuple(e if v is None else float(v) for e, v in zip(estimated, given, strict=True))
        about_j = (inertia[0] + m * d * d, inertia[1] + m * d * d, inertia[2])
        gravity = (m * g * d, m * g * d, 0.0)
        critical = tuple(
            2.0 * JOINT_DAMPING_RATIO * np.sqrt((ki + gi) * ii)
            for ki, gi, ii in zip(k, gravity, about_j, strict=True)
        )
        given = (j.roll_damping, j.pitch_damping, j.yaw_damping)
        c = tuple(float(e) if v is None else float(v) for e, v in zip(critical, given, strict=True))
        return cls(a, inertia, d, k, c)

    def to_dict(self) -> dict:
        return {
            "payload_size_m": self.payload_size,
            "payload_inertia_kg_m2": list(self.payload_inertia),
            "confluence_height_m": self.confluence_height,
            "stiffness_N_m_per_rad": list(self.stiffness),
            "damping_N_m_s_per_rad": list(self.damping),
        }


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True, eq=False)
class TwoBodyModel(_Model):
    """The two-body 9-DOF: the canopy with its lines, and the payload, joined at the riser
    confluence point by a spherical joint with torsional springs and dampers (two_body.py).
    With a stiff joint it is the 6-DOF with the payload's own inertia added."""

    name: ClassVar[str] = "9dof"
    kind: ClassVar[TwoBody] = TWO_BODY
    state_layout: ClassVar[Layout] = TWO_BODY_STATE
    param_layout: ClassVar[Layout] = TWO_BODY_PARAMS
    joint: JointProperties | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        # Derived parameters follow what they are made of, also in a copy given changed
        # parameters (dataclasses.replace): the mass matrix's blocks, the payload flag.
        prm = np.array(self.params, dtype=float)
        self._payload_fixed(prm)
        two_body_mass_blocks(prm, self.rho_table)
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
        joint: JointProperties | None = None,
        _canopy: tuple | None = None,
    ) -> TwoBodyModel:
        """The 9-DOF of `system` (arguments as `DynamicsModel.from_system`); joint: the
        joint and payload body to fly (default `JointProperties.of(system)`)."""
        built = Tabulated.build(
            TWO_BODY_PARAMS, system, altitude, lateral, environment, apparent_masses, aero, _canopy
        )
        joint = joint or JointProperties.of(system)
        if not joint.confluence_height <= 0.5 * system.line_length:
            # name the part of the height that is the larger: half the payload, or the risers
            size_rules = 0.5 * joint.payload_size >= system.joint.riser_length
            field_name = "joint.payload_size" if size_rules else "joint.riser_length"
            raise InputError(
                field_name,
                joint.payload_size if size_rules else system.joint.riser_length,
                f"puts the confluence (half the payload's size {joint.payload_size:.2f} m and "
                f"the riser length {system.joint.riser_length:.2f} m) "
                f"{joint.confluence_height:.2f} m above the payload's centre: the 9-DOF needs "
                f"at most half the line length, {0.5 * system.line_length:.2f} m",
            )
        prm, added = built.params, built.added
        m_p, m_c = system.payload.mass, system.canopy.mass
        R, mu = system.line_length, system.rigging.angle
        d = joint.confluence_height
        fabric = built.fabric_inertia(system)
        prm[P9.MP], prm[P9.MC], prm[P9.MAIR] = m_p, m_c, added.enclosed_mass
        prm[P9.ICX], prm[P9.ICY], prm[P9.ICZ] = fabric
        prm[P9.IAIRX], prm[P9.IAIRY], prm[P9.IAIRZ] = added.enclosed_inertia
        pull = payload_pull(system, built.aero, altitude)
        r_jp = d * pull
        r_cj = R * np.array([np.sin(mu), 0.0, np.cos(mu)]) - r_jp
        prm[P9.JX], prm[P9.JZ] = r_cj[0], r_cj[2]
        prm[P9.DX], prm[P9.DZ] = r_jp[0], r_jp[2]
        prm[P9.IPX], prm[P9.IPY], prm[P9.IPZ] = joint.payload_inertia
        prm[P9.K_ROLL], prm[P9.K_PITCH], prm[P9.K_YAW] = joint.stiffness
        prm[P9.C_ROLL], prm[P9.C_PITCH], prm[P9.C_YAW] = joint.damping
        return cls(
            **cls._fields(system, built, altitude, apparent_masses, environment), joint=joint
        )

    def payload_body(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) of the payload's centre from C and its velocity (m/s), canopy body
        axes, of states (n, 18)."""
        from ramair.frames import body_to_ned

        # body_to_ned gives the transpose of the 3-2-1 rotation: here payload → canopy axes
        t_pb = body_to_ned(states[:, S9.PHI_R], states[:, S9.THETA_R], states[:, S9.PSI_R])
        r_cj = np.array([self.params[P9.JX], 0.0, self.params[P9.JZ]])
        r_jp = np.einsum("nij,j->ni", t_pb, [self.params[P9.DX], 0.0, self.params[P9.DZ]])
        omega = states[:, S9.P : S9.R + 1]
        omega_p = np.einsum("nij,nj->ni", t_pb, states[:, S9.P_P : S9.R_P + 1])
        v = states[:, S9.U : S9.W + 1] + np.cross(omega, r_cj) + np.cross(omega_p, r_jp)
        return r_cj + r_jp, v

    def equilibrium(self, brake=0.0, altitude=0.0, heading=0.0, wind=None):
        """The steady glide of the 9-DOF: (state, the §6 trim it was refined from). At zero
        brakes it is the trim's; braked, the payload hangs off its rigged place (the
        confluence is set for the unbraked glide, `payload_pull`)."""
        from ramair.dynamics.equilibrium import two_body_state

        return two_body_state(self, brake, altitude, heading, wind)


def payload_pull(system: System, aero: AeroModel, altitude: float) -> np.ndarray:
    """The direction (unit, canopy body axes, pointing down from the confluence point) of
    the payload's pull on the lines in the §6 trimmed glide at `altitude`: its weight and
    its drag and lift. The 9-DOF puts the confluence point on this line through the
    payload's centre, R·(sin μ, 0, cos μ) from C, so that the rigging angle means for it
    what it means for the §6 trim and the 6-DOF — the canopy's incidence to the line to
    the payload — and its glide is theirs (docs/dynamics.md)."""
    from ramair.steady.trim import trim

    t = trim(system, 0.0, altitude, aero=aero)
    theta = t.alpha - t.gamma
    rho = float(t.density)  # the trim's own: its speed and density carry the weight
    coeff = aero.coefficients(t.alpha, 0.0).payload
    q_s = 0.5 * rho * t.V**2 * system.canopy.area
    ca, sa = np.cos(t.alpha), np.sin(t.alpha)
    drag = -float(coeff.CD) * q_s * np.array([ca, 0.0, sa])
    lift = float(coeff.CL) * q_s * np.array([sa, 0.0, -ca])
    weight = system.payload.mass * G0 * np.array([-np.sin(theta), 0.0, np.cos(theta)])
    force = weight + drag + lift
    return force / np.linalg.norm(force)


def canopy_mass_matrix(prm: np.ndarray, scale: float) -> np.ndarray:
    """The 9-DOF canopy body's 6 × 6 mass matrix about C at density ratio `scale` (kg,
    kg·m, kg·m²): fabric and enclosed air at C, the apparent masses."""
    m = prm[P9.MC] + prm[P9.MAIR] * scale
    M = prm[PA.AM : PA.AM + 36].reshape(6, 6) * scale
    M[[0, 1, 2], [0, 1, 2]] += m
    M[3, 3] += prm[P9.ICX] + prm[P9.IAIRX] * scale
    M[4, 4] += prm[P9.ICY] + prm[P9.IAIRY] * scale
    M[5, 5] += prm[P9.ICZ] + prm[P9.IAIRZ] * scale
    return M


def two_body_mass_blocks(prm: np.ndarray, rho_table: np.ndarray) -> None:
    """Fill the 9-DOF's constant mass-matrix blocks into `prm` from its masses and geometry:
    the canopy block M_c(s) + m_p J_cᵀJ_c at s = 1 and per unit s (ACC1, ACCR) and the
    payload's inertia about J (IJ); and refuse a matrix that is not positive definite
    (checked with the payload at its rigged place, at the reference density and at the
    thinnest and densest air of the density table)."""
    m_p = prm[P9.MP]
    r_cj = np.array([prm[P9.JX], 0.0, prm[P9.JZ]])
    r_jp = np.array([prm[P9.DX], 0.0, prm[P9.DZ]])
    about_j = np.diag([prm[P9.IPX], prm[P9.IPY], prm[P9.IPZ]]) + m_p * (
        r_jp @ r_jp * np.eye(3) - np.outer(r_jp, r_jp)
    )
    prm[P9.IJ : P9.IJ + 9] = about_j.ravel()
    canopy = canopy_mass_matrix(prm, 1.0)
    jc = np.hstack([np.eye(3), -_skew(r_cj)])
    prm[P9.ACC1 : P9.ACC1 + 36] = (canopy + m_p * jc.T @ jc).ravel()
    prm[P9.ACCR : P9.ACCR + 36] = (canopy_mass_matrix(prm, 2.0) - canopy).ravel()
    jp = np.column_stack([np.cross(e, r_jp) for e in np.eye(3)])  # J_p at T = I
    coupling = m_p * np.vstack([jp, _skew(r_cj) @ jp])
    for rho in (prm[PA.RHO_REF], float(np.min(rho_table)), float(np.max(rho_table))):
        s = rho / prm[PA.RHO_REF]
        block = (prm[P9.ACC1 : P9.ACC1 + 36] + (s - 1.0) * prm[P9.ACCR : P9.ACCR + 36]).reshape(
            6, 6
        )
        full = np.block([[block, coupling], [coupling.T, about_j]])
        try:
            np.linalg.cholesky(full)
        except np.linalg.LinAlgError:
            raise AnalysisError(
                f"the 9-DOF's mass matrix is not positive definite at {rho:.3g} kg/m³: "
                "check the masses, the payload's inertia and the apparent masses"
            ) from None


def mass_matrix(prm: np.ndarray, scale: float) -> np.ndarray:
    """The 6 × 6 mass matrix about the canopy quarter chord C (kg, kg·m, kg·m²) at density
    ratio `scale` = ρ/ρ_ref: the rigid payload and fabric, the enclosed air and the apparent
    masses, the last two in proportion to density (docs/dynamics.md)."""
    mp, rpx, rpz = prm[P6.MP], prm[PA.RPX], prm[PA.RPZ]
    m = mp + prm[P6.MC] + prm[P6.MAIR] * scale
    M = prm[PA.AM : PA.AM + 36].reshape(6, 6) * scale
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
    M[3, 3] += prm[P6.ICX] + prm[P6.IAIRX] * scale
    M[4, 4] += prm[P6.ICY] + prm[P6.IAIRY] * scale
    M[5, 5] += prm[P6.ICZ] + prm[P6.IAIRZ] * scale
    M[3, 5] -= prm[P6.IXZ]
    M[5, 3] -= prm[P6.IXZ]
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
