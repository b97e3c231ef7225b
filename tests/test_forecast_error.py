"""The forecast-error model: its profiles have the stated variance and correlation length
(within sampling error), each sample is its own seed's, and the error adds to the wind."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ramair.environment.forecast_error import ForecastError, sample_generator
from ramair.environment.wind import WindProfile
from ramair.errors import InputError

SIGMA, LENGTH = 2.0, 800.0
N = 4000


@pytest.fixture(scope="module")
def errors():
    h = np.arange(0.0, 8000.0 + 1.0, 25.0)
    model = ForecastError(SIGMA, LENGTH)
    return h, model.errors(h, [sample_generator(11, k) for k in range(N)])


def test_the_errors_have_the_stated_variance(errors):
    """Var e = σ² at every level: the sample variance of N profiles has a standard error of
    σ²·√(2/N) (2.2 % here); averaged over levels a little less — asserted within 4 of
    them at each level and 1 % over all."""
    _, e = errors
    var = np.var(e, axis=0)  # levels × components
    se = SIGMA**2 * math.sqrt(2.0 / N)
    assert np.max(np.abs(var - SIGMA**2)) < 4.0 * se
    assert np.mean(var) == pytest.approx(SIGMA**2, rel=0.01)
    assert np.max(np.abs(np.mean(e, axis=0))) < 4.0 * SIGMA / math.sqrt(N)


def test_the_errors_have_the_stated_correlation_length(errors):
    """The correlation between levels Δh apart is exp(−Δh/L): at Δh = L/4, L/2, L, 2L; and
    the length fitted to the log-correlation is L within 3 %."""
    h, e = errors
    dh = h[1] - h[0]
    lags = np.array([LENGTH / 4, LENGTH / 2, LENGTH, 2 * LENGTH])
    measured = []
    for lag in lags:
        k = round(float(lag) / dh)
        a, b = e[:, :-k].reshape(-1), e[:, k:].reshape(-1)
        measured.append(np.corrcoef(a, b)[0, 1])
    measured = np.array(measured)
    np.testing.assert_allclose(measured, np.exp(-lags / LENGTH), atol=0.02)
    fitted = -np.sum(lags * lags) / np.sum(lags * np.log(measured))  # least squares through 0
    assert fitted == pytest.approx(LENGTH, rel=0.03)


def test_a_sample_is_its_own_seed_and_index():
    model = ForecastError(SIGMA, LENGTH)
    h = np.linspace(0.0, 3000.0, 121)
    together = model.errors(h, [sample_generator(5, k) for k in range(8)])
    alone = model.errors(h, [sample_generator(5, 6)])
    assert np.array_equal(together[6], alone[0])
    assert not np.array_equal(together[6], together[5])
    other_root = model.errors(h, [sample_generator(6, 6)])
    assert not np.array_equal(other_root[0], alone[0])


def test_the_error_adds_to_the_wind():
    wind = WindProfile(np.array([0.0, 10_000.0]), np.array([[3.0, -2.0, 0.0], [20.0, 5.0, 0.0]]))
    model = ForecastError(1.5, 500.0)
    profiles = model.perturbed(wind, 100.0, 7000.0, [sample_generator(1, k) for k in range(3)])
    h = profiles[0].altitude
    assert h[0] == 100.0 and h[-1] == 7000.0 and np.all(np.diff(h) <= 25.0 + 1e-9)
    e = model.errors(h, [sample_generator(1, k) for k in range(3)])
    for k, p in enumerate(profiles):
        np.testing.assert_allclose(p.velocity[:, :2] - wind.at(h)[:, :2], e[k], atol=1e-12)
        assert np.all(p.velocity[:, 2] == 0.0)
    # no error: the wind itself
    calm = ForecastError(0.0, 500.0).perturbed(wind, 0.0, 1000.0, [sample_generator(1, 0)])[0]
    np.testing.assert_array_equal(calm.velocity, wind.at(calm.altitude))


@pytest.mark.parametrize(
    ("sigma", "length", "field"),
    [(-1.0, 500.0, "sigma"), (math.nan, 500.0, "sigma"), (1.0, 1.0, "correlation_length")],
)
def test_bad_values_are_refused_by_name(sigma, length, field):
    with pytest.raises(InputError, match=field):
        ForecastError(sigma, length)


@settings(max_examples=40, deadline=None)
@given(
    sigma=st.floats(0.0, 50.0),
    length=st.floats(10.0, 1e6),
    low=st.floats(-500.0, 5000.0),
    span=st.floats(1.0, 20_000.0),
    seed=st.integers(0, 2**32 - 1),
)
def test_any_valid_error_gives_finite_profiles(sigma, length, low, span, seed):
    model = ForecastError(sigma, length)
    p = model.perturbed(WindProfile.calm(), low, low + span, [sample_generator(seed, 0)])[0]
    assert np.all(np.isfinite(p.velocity))
    assert p.altitude[0] == low and p.altitude[-1] == pytest.approx(low + span)
