"""The plants a study's guided drops are flown in, behind one protocol and found by name in
one registry: the rigid 6-DOF and the two-body 9-DOF (`ramair.mission.flight`, over the
dynamics models of `ramair.dynamics`) and the reduced-order glider
(`ramair.mission.reduced`). Each turns a batch of dispersed drops into one compiled flight;
all are flown by the one per-drop driver (`flight._fly_one`, each plant's part of a step
chosen by its kind: `ramair.mission.plant_step`), with the same guidance, navigation and
control (`ramair.mission.gnc`) through the same control period
(`ramair.mission.closed_loop`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ramair.errors import InputError


class GuidedPlant(Protocol):
    """A plant a study flies. dynamics: the dynamics model its drops are released and
    trimmed in; prepare: what it builds once a study from the released drop (or None);
    fly: a batch of drops, each `draws[k]`'s dispersions applied and started
    (offset_n[k], offset_e[k]) m from the release, with the winds, seeds and the law of
    `flown` — a flight with `status`, `touchdown(k)` and `spiral_longest`."""

    name: str
    dynamics: str

    def prepare(self, release) -> object: ...

    def fly(self, release, prepared, draws, offset_n, offset_e, flown: dict): ...


@dataclass(frozen=True)
class DynamicsPlant:
    """A dynamics model of `ramair.dynamics` (the 6-DOF or the 9-DOF) flown by the guided
    kernel: each drop its own model, its mass, rigging and aerodynamic factors drawn."""

    name: str

    @property
    def dynamics(self) -> str:
        return self.name

    def prepare(self, release) -> None:
        return None

    def fly(self, release, prepared, draws, offset_n, offset_e, flown: dict):
        from ramair.dynamics.eom import S6
        from ramair.mission.flight import fly

        base = release.model
        m0, mu0 = base.system.payload.mass, base.system.rigging.angle
        models = [
            base.varied(payload_mass=m0 * s.mass_factor, rigging=mu0 + s.rigging_change)
            .with_aero_factors(s.lift_factor, s.drag_factor)
            for s in draws
        ]  # fmt: skip
        x0 = np.repeat(release.state[None], len(draws), axis=0)
        x0[:, S6.X] += offset_n
        x0[:, S6.Y] += offset_e
        gps = np.repeat(release.gp[None], len(draws), axis=0)
        return fly(models, x0, gps, dt=release.dt, touchdown_only=True, parallel=True, **flown)


@dataclass(frozen=True)
class ReducedOrderPlant:
    """The kinematic glider built from the 6-DOF's own glides, turns and flare, once a
    study (`ReducedPlant.of`); the dispersions move its glide as the trim moves."""

    name: str = "reduced"
    dynamics: str = "6dof"

    def prepare(self, release):
        from ramair.mission.reduced import ReducedPlant

        return ReducedPlant.of(release.model, release.gp, release.top)

    def fly(self, release, prepared, draws, offset_n, offset_e, flown: dict):
        from ramair.mission.reduced import fly_reduced, start_of

        x0 = np.repeat(start_of(release.state)[None], len(draws), axis=0)
        x0[:, 0] += offset_n
        x0[:, 1] += offset_e
        rp = prepared.params(
            mass=[s.mass_factor - 1.0 for s in draws],
            rigging=[s.rigging_change for s in draws],
            lift=[s.lift_factor - 1.0 for s in draws],
            drag=[s.drag_factor - 1.0 for s in draws],
        )
        gps = np.repeat(release.gp[None], len(draws), axis=0)
        return fly_reduced(prepared, x0, gps, rp, **flown)


#: Every plant, by the name `--plant` and the study's file give it.
PLANTS: dict[str, GuidedPlant] = {
    "6dof": DynamicsPlant("6dof"),
    "9dof": DynamicsPlant("9dof"),
    "reduced": ReducedOrderPlant(),
}
PLANT_NAMES = tuple(PLANTS)


def plant(name: str, field: str = "plant") -> GuidedPlant:
    """The plant called `name` (PLANT_NAMES); `field` names where it was asked."""
    if name not in PLANTS:
        raise InputError(field, name, f"must be one of {', '.join(PLANT_NAMES)}")
    return PLANTS[name]
