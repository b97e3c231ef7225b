"""One interface for the dynamics models: what the integrator, the linear modes, the
scenarios and the command line ask of a model, and the factory that builds one by name.

A model declares its state and parameter vectors as Layouts (`ramair.layout`);
the compiled kernels index by those declarations, the output columns and the docs read
them. Every model's state begins with the canopy's twelve (CANOPY_STATE), so what reads
only the canopy (the heading, the altitude, the stop rules) reads any model.
"""

from __future__ import annotations

from typing import ClassVar, Protocol

import numpy as np

from ramair.aero.model import AeroModel
from ramair.environment import Environment
from ramair.errors import InputError
from ramair.layout import Layout
from ramair.steady.trim import TrimResult
from ramair.system import System

#: The models by the name files and the command line give them.
MODELS = ("6dof", "9dof")
DEFAULT_MODEL = "6dof"


class Dynamics(Protocol):
    """A dynamics model as everything downstream uses it."""

    name: ClassVar[str]  # "6dof" or "9dof"
    kind: ClassVar[tuple]  # the compiled kernels' model, by type (`ramair.dynamics.kinds`)
    state_layout: ClassVar[Layout]
    param_layout: ClassVar[Layout]
    system: System
    params: np.ndarray
    aero: AeroModel
    reference_altitude: float
    apparent_masses: str

    @property
    def tables(self): ...

    @property
    def payload_offset(self) -> np.ndarray: ...

    def state_derivative(
        self,
        state: np.ndarray,
        brake_left: float = 0.0,
        brake_right: float = 0.0,
        wind: np.ndarray | None = None,
        wind_rate: np.ndarray | None = None,
        wind_gradient: np.ndarray | None = None,
    ) -> np.ndarray: ...

    def equilibrium(
        self,
        brake: float = 0.0,
        altitude: float = 0.0,
        heading: float = 0.0,
        wind: np.ndarray | None = None,
    ) -> tuple[np.ndarray, TrimResult]: ...

    def payload_body(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


def build_model(
    system: System,
    model: str = DEFAULT_MODEL,
    altitude: float = 0.0,
    environment: Environment | None = None,
    apparent_masses: str | None = None,
    aero: AeroModel | None = None,
    lateral=None,
) -> Dynamics:
    """The dynamics model `model` (MODELS) of `system`, its masses at `altitude` (m)."""
    from ramair.dynamics.model import DEFAULT_APPARENT_MASSES, DynamicsModel, TwoBodyModel

    classes = {"6dof": DynamicsModel, "9dof": TwoBodyModel}
    if model not in classes:
        raise InputError("model", model, f"must be one of {', '.join(MODELS)}")
    return classes[model].from_system(
        system,
        altitude,
        lateral=lateral,
        environment=environment,
        apparent_masses=apparent_masses or DEFAULT_APPARENT_MASSES,
        aero=aero,
    )


def layout_tables() -> str:
    """The state and parameter layouts of every model as Markdown: the tables of
    docs/dynamics.md ("State and parameter layouts"), generated from the declarations."""
    from ramair.dynamics.eom import RIGID_PARAMS, RIGID_STATE
    from ramair.dynamics.two_body import TWO_BODY_PARAMS, TWO_BODY_STATE

    parts = []
    for title, layout in (
        ("6-DOF state", RIGID_STATE),
        ("9-DOF state", TWO_BODY_STATE),
        ("6-DOF parameters", RIGID_PARAMS),
        ("9-DOF parameters", TWO_BODY_PARAMS),
    ):
        parts.append(f"#### {title} ({layout.size} floats)\n\n{layout.markdown()}\n")
    return "\n".join(parts)
