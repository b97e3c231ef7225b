"""Which dynamics model a compiled kernel flies, decided when it compiles.

A model's `kind` is a marker of a type of its own (RIGID, the 6-DOF of `eom`; TWO_BODY, the
9-DOF of `two_body`), not a number: the kernels that step, stop and record a trajectory
(`ramair.dynamics.stepping`, `ramair.mission.flight`) reach the model only through the
functions here, each resolved by the marker's type. numba compiles a kernel once per kind
it is given, and each compilation holds its own model's code alone: a 6-DOF flight no
longer compiles the 9-DOF's derivative beside it (4.5 s of a cold `ramair fly`), and a
kind with no entry here fails to compile, naming it, instead of silently running another
model's code. A new model adds its marker and its entries here, and nothing in the kernels.

The serial kernels call `derivative_of(kind)`, the model's compiled derivative itself; the
parallel batch kernels fly `in_batch(kind)` and take `state_derivative`, through which the
6-DOF's derivative is inlined into them (`_batch_derivative`).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba.core.errors import NumbaTypeError
from numba.extending import overload

from ramair.dynamics.eom import PA, S6, derivative
from ramair.dynamics.two_body import S9, payload_altitude, two_body_derivative

#: The markers' types (one field, `code`, so that markers compare and print as numbers do).
Rigid = namedtuple("Rigid", "code")
TwoBody = namedtuple("TwoBody", "code")
RIGID, TWO_BODY = Rigid(0), TwoBody(1)
KINDS = (RIGID, TWO_BODY)
#: The same models in the parallel batch kernels (`in_batch`): there the derivative is
#: inlined (numba's parfor passes over it: the 6-DOF's 200 guided drops 9.2 s against 11.2 s
#: called), elsewhere called, so that a flight of a few drops compiles it once.
RigidInBatch = namedtuple("RigidInBatch", "code")
TwoBodyInBatch = namedtuple("TwoBodyInBatch", "code")
_MODEL = {Rigid: Rigid, TwoBody: TwoBody, RigidInBatch: Rigid, TwoBodyInBatch: TwoBody}


def _kind(kind, what: str) -> tuple[type, bool]:
    """The model (Rigid, TwoBody) of numba type `kind` and whether a batch kernel flies it,
    or a compile error naming it."""
    cls = getattr(kind, "instance_class", None)
    if cls not in _MODEL:
        raise NumbaTypeError(f"{what}: no dynamics model of kind {kind} (one of {KINDS})")
    return _MODEL[cls], cls is not _MODEL[cls]


def in_batch(kind):
    """The marker of kind's model as the parallel batch kernels fly it."""
    raise NotImplementedError("compiled only: called from the kernels")


def batch_flies(kind):
    """Whether `kind` is a marker of the parallel batch kernels (a constant once compiled)."""
    raise NotImplementedError("compiled only: called from the kernels")


def derivative_of(kind):
    """The compiled state derivative of kind's model (`eom.derivative`'s arguments), to be
    called where it is taken: a direct call, as fast as naming the function there (called
    through `state_derivative`'s wrapper, one 6-DOF trajectory flew 18 % slower)."""
    raise NotImplementedError("compiled only: called from the kernels")


def state_derivative(kind, x, brake_l, brake_r, wind, wind_gradient, wind_rate, prm, tab, out,
                     work):  # fmt: skip
    """dx/dt (into `out`) of the model of `kind` at state x (`eom.derivative`'s arguments):
    in a batch kernel's kind, the 6-DOF's derivative inlined (`_batch_derivative`)."""
    raise NotImplementedError("compiled only: called from the kernels")


def payload_altitude_of(kind, x, prm):
    """The payload's altitude (m MSL) at state x of the model of `kind`."""
    raise NotImplementedError("compiled only: called from the kernels")


def payload_tumbles(kind, x, limit):
    """Whether the payload of the model of `kind` swings beyond `limit` (rad) to its canopy
    (never, for the rigid 6-DOF)."""
    raise NotImplementedError("compiled only: called from the kernels")


@overload(in_batch, inline="always")
def _in_batch(kind):
    model, batch = _kind(kind, "in_batch")
    if batch:
        return lambda kind: kind
    if model is Rigid:
        return lambda kind: RigidInBatch(kind[0])
    return lambda kind: TwoBodyInBatch(kind[0])


@overload(batch_flies, inline="always")
def _batch_flies(kind):
    if _kind(kind, "batch_flies")[1]:
        return lambda kind: True
    return lambda kind: False


@overload(derivative_of, inline="always")
def _derivative_of(kind):
    if _kind(kind, "derivative_of")[0] is Rigid:
        return lambda kind: derivative
    return lambda kind: two_body_derivative


def _batch_derivative(kind, x, bl, br, wv, wg, wr, prm, tab, out, work):  # pragma: no cover
    # its name is one of `compiled.BATCH_KERNELS`: the 6-DOF's derivative is inlined here
    derivative(x, bl, br, wv, wg, wr, prm, tab, out, work)


@overload(state_derivative, inline="always")
def _state_derivative(kind, x, bl, br, wv, wg, wr, prm, tab, out, work):
    model, batch = _kind(kind, "state_derivative")
    if model is Rigid and batch:
        return _batch_derivative
    if model is Rigid:
        return lambda kind, x, bl, br, wv, wg, wr, prm, tab, out, work: derivative(
            x, bl, br, wv, wg, wr, prm, tab, out, work
        )
    return lambda kind, x, bl, br, wv, wg, wr, prm, tab, out, work: two_body_derivative(
        x, bl, br, wv, wg, wr, prm, tab, out, work
    )


def _rigid_payload_altitude(kind, x, prm):  # pragma: no cover - compiled
    cph, cth, sth = np.cos(x[S6.PHI]), np.cos(x[S6.THETA]), np.sin(x[S6.THETA])
    dz = -sth * prm[PA.RPX] + cph * cth * prm[PA.RPZ]  # earth z of the payload relative to C
    return -(x[S6.Z] + dz)


@overload(payload_altitude_of, inline="always")
def _payload_altitude_of(kind, x, prm):
    if _kind(kind, "payload_altitude_of")[0] is Rigid:
        return _rigid_payload_altitude
    return lambda kind, x, prm: payload_altitude(x, prm)


@overload(payload_tumbles, inline="always")
def _payload_tumbles(kind, x, limit):
    if _kind(kind, "payload_tumbles")[0] is Rigid:
        return lambda kind, x, limit: False
    return lambda kind, x, limit: abs(x[S9.THETA_R]) > limit
