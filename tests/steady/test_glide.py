"""Steady glide, eqs (8)–(14): the force balance closes; errors are clear."""

from __future__ import annotations

import numpy as np
import pytest
from ambiance import Atmosphere

from ramair.aero.parachute import ParachuteAero
from ramair.environment.atmosphere import density, isa
from ramair.errors import InputError
from ramair.steady.glide import glide, steady_glide, wing_loading_chart


def test_force_balance_closes(standard):
    # Eqs (8) and (9): along and across the path, lift and drag balance the weight.
    h = np.array([0.0, 400.0, 5000.0])
    g = glide(standard, CL=np.array([0.4, 0.5, 0.7]), altitude=h)
    S, W = standard.canopy.area, standard.weight
    q = 0.5 * g.density * g.V**2
    L, D = q * S * g.CL, q * S * g.CD
    np.testing.assert_allclose(L * np.sin(g.gamma) - D * np.cos(g.gamma), 0.0, atol=1e-8 * W)
    np.testing.assert_allclose(L * np.cos(g.gamma) + D * np.sin(g.gamma), W, rtol=1e-12)
    np.testing.assert_allclose(g.L_D, 1.0 / np.tan(g.gamma), rtol=1e-12)  # eq (10)
    np.testing.assert_allclose(g.u, g.V * np.cos(g.gamma), rtol=1e-12)  # eq (14)
    np.testing.assert_allclose(g.w, g.V * np.sin(g.gamma), rtol=1e-12)


def test_alpha_and_cl_give_the_same_glide(small):
    by_cl = glide(small, CL=0.5, altitude=400.0)
    by_alpha = glide(small, alpha=by_cl.alpha, altitude=400.0)
    assert by_alpha.CL == pytest.approx(0.5, abs=1e-9)
    assert by_alpha.V == pytest.approx(by_cl.V, rel=1e-9)


def test_isa_density_comes_from_the_library():
    assert density(0.0) == pytest.approx(1.225, rel=1e-6)
    assert density(400.0) == pytest.approx(float(Atmosphere(400.0).density[0]), rel=1e-12)
    air = isa(np.array([0.0, 11000.0]))
    np.testing.assert_allclose(air.temperature, [288.15, 216.65], atol=0.2)


def test_glide_errors(standard):
    model = ParachuteAero.from_system(standard)
    with pytest.raises(InputError, match="exactly one"):
        steady_glide(model, standard.weight, alpha=0.05, CL=0.5)
    with pytest.raises(InputError, match=r"payload\.mass"):
        steady_glide(model, 0.0, CL=0.5)
    with pytest.raises(InputError, match="no lift"):
        glide(standard, alpha=np.radians(-15.0))
    with pytest.raises(InputError, match="altitude"):
        glide(standard, CL=0.5, altitude=1e6)


def test_wing_loading_chart_errors():
    with pytest.raises(InputError, match="wing_loading"):
        wing_loading_chart(np.array([-1.0]), np.array([3.0]))
    with pytest.raises(InputError, match="L_D"):
        wing_loading_chart(np.array([10.0]), np.array([0.0]))
