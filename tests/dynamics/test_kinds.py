"""The kernels' model switch, resolved by type when they compile (`ramair.dynamics.kinds`):
each kind compiles its own model's code alone, the batch kernels take the 6-DOF's
derivative to inline, and a kind with no model fails to compile, naming it."""

from __future__ import annotations

from collections import namedtuple

import numpy as np
import pytest
from numba import njit, typeof
from numba.core.errors import NumbaTypeError, TypingError

from ramair.compiled import BATCH_KERNELS
from ramair.dynamics import kinds
from ramair.dynamics.eom import RIGID_STATE, S6
from ramair.dynamics.two_body import S9, TWO_BODY_STATE

ARGS = (None,) * 10  # the overloads choose by the kind's type alone


def _names(impl) -> set[str]:
    return set(impl.__code__.co_names)


def test_each_kind_compiles_its_own_models_derivative_alone():
    """The 6-DOF's kind reaches `eom.derivative` and never the 9-DOF's, and the reverse;
    in a batch kernel the 6-DOF's derivative comes through `_batch_derivative`, the one
    function besides the batch kernels that numba's cost model inlines into."""
    rigid = kinds._state_derivative(typeof(kinds.RIGID), *ARGS)
    two_body = kinds._state_derivative(typeof(kinds.TWO_BODY), *ARGS)
    assert _names(rigid) == {"derivative"}
    assert _names(two_body) == {"two_body_derivative"}
    batch = kinds._state_derivative(typeof(kinds.RigidInBatch(0)), *ARGS)
    assert batch is kinds._batch_derivative and "_batch_derivative" in BATCH_KERNELS
    assert _names(kinds._state_derivative(typeof(kinds.TwoBodyInBatch(1)), *ARGS)) == {
        "two_body_derivative"
    }


def test_a_serial_kernel_calls_its_models_derivative_directly():
    """`derivative_of` gives the kind's own compiled derivative (the dispatcher itself, so
    that the call is direct), the same for its batch marker; `batch_flies` is true for the
    batch markers alone."""
    from ramair.dynamics.eom import derivative
    from ramair.dynamics.two_body import two_body_derivative

    for kind, expected in (
        (kinds.RIGID, derivative),
        (kinds.RigidInBatch(0), derivative),
        (kinds.TWO_BODY, two_body_derivative),
        (kinds.TwoBodyInBatch(1), two_body_derivative),
    ):
        impl = kinds._derivative_of(typeof(kind))
        assert impl(kind) is expected
    for kind, batch in (
        (kinds.RIGID, False),
        (kinds.TWO_BODY, False),
        (kinds.RigidInBatch(0), True),
        (kinds.TwoBodyInBatch(1), True),
    ):
        assert kinds._batch_flies(typeof(kind))(kind) is batch

    @njit
    def flies(kind):
        return kinds.batch_flies(kind)

    assert flies(kinds.RigidInBatch(0)) and not flies(kinds.RIGID)


def test_a_batch_kernel_flies_the_same_model():
    """`in_batch` maps each kind to its batch marker (and a batch marker to itself), the
    code kept, so that what a batch flies is what its kind names."""

    @njit
    def batch_of(kind):
        return in_batch(kind)

    in_batch = kinds.in_batch
    assert batch_of(kinds.RIGID) == kinds.RigidInBatch(0)
    assert type(batch_of(kinds.TWO_BODY)) is kinds.TwoBodyInBatch
    assert type(batch_of(kinds.RigidInBatch(0))) is kinds.RigidInBatch


def test_the_payloads_altitude_and_swing_by_kind():
    """The rigid payload's altitude from the canopy's attitude and its offset; the 9-DOF
    payload's swing beyond the limit tumbles it, the rigid one's never does."""
    from ramair.dynamics.eom import PA

    @njit
    def altitude(kind, x, prm):
        return kinds.payload_altitude_of(kind, x, prm)

    @njit
    def tumbles(kind, x, limit):
        return kinds.payload_tumbles(kind, x, limit)

    x = np.zeros(RIGID_STATE.size)
    x[S6.Z], x[S6.THETA] = -1000.0, 0.3
    prm = np.zeros(max(PA.RPX, PA.RPZ) + 1)
    prm[PA.RPX], prm[PA.RPZ] = 0.5, 8.0
    dz = -np.sin(0.3) * 0.5 + np.cos(0.3) * 8.0  # the payload below C, earth axes
    assert altitude(kinds.RIGID, x, prm) == pytest.approx(1000.0 - dz, abs=1e-12)
    assert not tumbles(kinds.RIGID, x, 0.1)
    y = np.zeros(TWO_BODY_STATE.size)
    y[S9.THETA_R] = 0.5
    assert tumbles(kinds.TWO_BODY, y, 0.4) and not tumbles(kinds.TWO_BODY, y, 0.6)


def test_a_kind_without_a_model_fails_to_compile_naming_it():
    """No silent fallback to another model's code: an unknown kind is a compile error that
    names it and the kinds there are."""
    Other = namedtuple("Other", "code")
    with pytest.raises(NumbaTypeError, match="no dynamics model of kind"):
        kinds._state_derivative(typeof(Other(2)), *ARGS)

    @njit
    def tumbles(kind, x):
        return kinds.payload_tumbles(kind, x, 1.0)

    with pytest.raises(TypingError, match="no dynamics model of kind"):
        tumbles(Other(2), np.zeros(3))
    with pytest.raises(TypingError, match="no dynamics model of kind"):
        tumbles(0, np.zeros(3))  # the number the kinds once were
