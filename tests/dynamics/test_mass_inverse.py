"""The mass matrix's closed-form inverse and the derived parameters of a DynamicsModel."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ramair.dynamics import eom as E
from ramair.dynamics.model import DynamicsModel, mass_matrix, mass_matrix_inverse
from ramair.errors import AnalysisError


@pytest.fixture(scope="module")
def small_model(small):
    return DynamicsModel.from_system(small, 0.0)


@pytest.mark.parametrize("masses", ["barrows", "lissaman-brown"])
@pytest.mark.parametrize("scale", [0.05, 0.3, 0.7, 1.0, 1.2])
def test_closed_form_inverse_is_the_inverse_at_every_density(standard, masses, scale):
    # s = ρ/ρ_ref from 25 km (0.03 of sea level) to below sea level
    model = DynamicsModel.from_system(standard, 0.0, apparent_masses=masses)
    prm = model.params
    B = prm[E.P6.MINV_B : E.P6.MINV_B + 36].reshape(6, 6)
    lam = prm[E.P6.MINV_L : E.P6.MINV_L + 6]
    inverse = B @ np.diag(1.0 / (1.0 + (scale - 1.0) * lam)) @ B.T
    M = mass_matrix(prm, scale)
    rhs = np.array([300.0, -20.0, 5000.0, 40.0, -900.0, 15.0])  # N and N·m
    # M spans 10² kg to 10⁵ kg·m²: agreement to 1e-12 of the largest term is rounding
    np.testing.assert_allclose(inverse @ rhs, np.linalg.solve(M, rhs), rtol=1e-11, atol=1e-12)


def test_mass_matrix_carries_the_apparent_matrix_and_the_payload(standard):
    model = DynamicsModel.from_system(standard, 0.0)
    prm = model.params
    m_p, rpx, rpz = prm[E.P6.MP], prm[E.PA.RPX], prm[E.PA.RPZ]
    M = mass_matrix(prm, 1.0)
    rigid = M - model.apparent_matrix
    m = m_p + prm[E.P6.MC] + prm[E.P6.MAIR]
    np.testing.assert_allclose(np.diag(rigid)[:3], m, rtol=1e-14)
    # the payload's static moment: −m[r]× above, m[r]× below, with m r = m_p r_P
    assert rigid[0, 4] == pytest.approx(m_p * rpz, rel=1e-14)
    assert rigid[2, 4] == pytest.approx(-m_p * rpx, rel=1e-14)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-9)


def test_changed_parameters_carry_their_own_inverse(small_model):
    prm = small_model.params.copy()
    prm[E.P6.MAIR] *= 2.0  # twice the enclosed air, given by hand
    heavier = dataclasses.replace(small_model, params=prm)
    B, _ = mass_matrix_inverse(heavier.params)
    np.testing.assert_array_equal(heavier.params[E.P6.MINV_B : E.P6.MINV_B + 36], B.ravel())
    assert not np.allclose(B, small_model.params[E.P6.MINV_B : E.P6.MINV_B + 36].reshape(6, 6))
    rhs = np.array([300.0, -20.0, 5000.0, 40.0, -900.0, 15.0])
    np.testing.assert_allclose(
        B @ (B.T @ rhs), np.linalg.solve(mass_matrix(heavier.params, 1.0), rhs), rtol=1e-11
    )


def test_a_mass_matrix_that_is_not_positive_definite_is_refused(small_model):
    prm = small_model.params.copy()
    prm[E.P6.MP] *= 2.0  # the payload doubled by hand but not its inertia about C: the
    # parallel-axis term m r² then falls short of what the doubled static moment needs
    with pytest.raises(AnalysisError, match="positive definite"):
        mass_matrix_inverse(prm)


def test_payload_coefficients_that_vary_are_looked_up_by_angle(small_model):
    # a constant payload table needs no angle (the fast path); one that varies is looked
    # up at the payload's own α, and a copy given such a table notices
    assert small_model.params[E.PA.PAYLOAD_FIXED] == 1.0
    x = small_model.state_derivative(np.array([0, 0, -500, 0, 0.05, 0, 12, 0, 3, 0, 0.1, 0.0]))
    varying = dataclasses.replace(
        small_model, payload_cd=small_model.payload_cd * (1.0 + 1e-3 * np.arange(2401) / 2400)
    )
    assert varying.params[E.PA.PAYLOAD_FIXED] == 0.0
    y = varying.state_derivative(np.array([0, 0, -500, 0, 0.05, 0, 12, 0, 3, 0, 0.1, 0.0]))
    assert not np.allclose(x, y, rtol=0, atol=0)
    same = dataclasses.replace(small_model, params=small_model.params.copy())
    np.testing.assert_array_equal(
        same.state_derivative(np.array([0, 0, -500, 0, 0.05, 0, 12, 0, 3, 0, 0.1, 0.0])), x
    )
