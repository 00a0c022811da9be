"""mu(I) and phi(I) fits recover known coefficients from noisy synthetic data."""

import numpy as np
import pandas as pd
import pytest

from floerheo import fit, rheologies


def _synthetic(rng, n=60, noise=0.01):
    I = np.logspace(-4, 0, n)
    return pd.DataFrame({
        "inertial_number": I,
        "mu": rheologies.mu_of_I(I, 0.3, 0.7, 0.05) + rng.normal(0, noise, n),
        "mu_se": np.full(n, noise),
        "phi": rheologies.phi_tanh(I, 0.86, 0.08, 3.0) + rng.normal(0, noise / 4, n),
        "phi_se": np.full(n, noise / 4),
    })


def test_mu_of_I_recovers_coefficients_within_their_errors():
    df = _synthetic(np.random.default_rng(5))
    res = fit.fit_mu_of_I(df)
    assert res["status"] == "ok" and res["n_points"] == 60
    for name, true in (("mu_0", 0.3), ("mu_inf", 0.7), ("I_0", 0.05)):
        assert abs(res[name] - true) < 4 * res[f"{name}_se"], name
    assert 0.5 < res["reduced_chi2"] < 1.6
    cov = np.array(res["covariance"])
    assert cov.shape == (3, 3) and np.allclose(cov, cov.T)


def test_band_covers_the_true_curve():
    df = _synthetic(np.random.default_rng(6))
    res = fit.fit_mu_of_I(df)
    grid = np.logspace(-4, 0, 50)
    lo, hi = fit.confidence_band(rheologies.mu_of_I, res, grid)
    truth = rheologies.mu_of_I(grid, 0.3, 0.7, 0.05)
    assert np.mean((lo <= truth) & (truth <= hi)) > 0.9
    assert np.all(hi > lo)


def test_phi_fits_both_forms():
    res = fit.fit_phi_of_I(_synthetic(np.random.default_rng(7)))
    assert res["linear"]["status"] == "ok" and res["tanh"]["status"] == "ok"
    assert res["tanh"]["phi_0"] == pytest.approx(0.86, abs=4 * res["tanh"]["phi_0_se"] + 1e-3)
    assert res["linear"]["c_phi"] > 0


def test_too_few_points_are_reported_not_fitted():
    df = _synthetic(np.random.default_rng(8)).iloc[:3]
    df.loc[df.index[0], "inertial_number"] = -1e-4  # a point with V_top < 0 has no I
    res = fit.fit_mu_of_I(df)
    assert res["status"].startswith("not fitted") and res["n_excluded"] == 1



def test_unconstrained_parameters_are_reported_at_the_bounds():
    """mu growing linearly in I has no plateau: mu_inf runs to the search bound and the
    status says the data do not constrain it."""
    I = np.logspace(-3, 0, 20)
    df = pd.DataFrame({"inertial_number": I, "mu": 0.3 + 5.0 * I, "mu_se": np.full(20, 0.01)})
    res = fit.fit_mu_of_I(df)
    assert "mu_inf" in res["parameters_at_bound"]
    assert res["status"].startswith("ok, but") and "do not constrain" in res["status"]
