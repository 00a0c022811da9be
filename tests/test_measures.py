"""floerheo.measures on constructed rows and profiles whose answers are known in closed form."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import fit, measures, rheologies


def _rows(flowing, tau_Pa=None, rate=None, steady=None, p=6000.0, alpha=1.4, beta=100.0, version="A",
          theta0=0.0):
    n = len(flowing)
    theta = theta0 + 1.5 * np.arange(n)
    return pd.DataFrame({
        "shear_mode": "wall", "alpha": alpha, "beta": beta, "pressure_target_Pa": p, "version": version,
        "theta_index": np.arange(n), "theta_deg": theta,
        "quasi_static": ~np.asarray(flowing, dtype=bool),
        "steady": np.ones(n, bool) if steady is None else np.asarray(steady, bool), "usable": True,
        "tau_c_Pa": np.tan(np.radians(theta)) * p if tau_Pa is None else tau_Pa,
        "gamma_dot_per_s": np.where(flowing, 1e-4, 0.0) if rate is None else rate})


def test_flow_onset_first_and_sustained():
    # theta = 0 (a settling pack, nothing shears it) does not count as flow.
    rows = pd.concat([_rows([1, 0, 1, 0, 1, 1, 1]), _rows([0, 0, 0], beta=200.0), _rows([1, 1, 1], beta=50.0)])
    on = measures.flow_onset(rows).set_index("beta")
    assert on.loc[100.0, "first_flowing_deg"] == 3.0 and on.loc[100.0, "flowing_from_deg"] == 6.0  # intermittent at 3
    assert on.loc[100.0, "n_flowing"] == 4 and on.loc[100.0, "n_steps"] == 6 and on.loc[100.0, "theta_max_deg"] == 9.0
    assert np.isnan(on.loc[200.0, "first_flowing_deg"]) and np.isnan(on.loc[200.0, "flowing_from_deg"])
    assert on.loc[50.0, "flowing_from_deg"] == 1.5


def test_rate_at_stress_interpolates_linearly_in_tau():
    tau = np.array([0.0, 1000.0, 2000.0, 3000.0])
    rate = np.array([0.0, 1e-5, 3e-5, 7e-5])
    rows = _rows([1, 1, 1, 1], tau_Pa=tau, rate=rate, steady=[1, 1, 1, 0])
    out = measures.rate_at_stress(rows, 1500.0 / 6000.0).iloc[0]
    assert out.status == "steady"
    assert_allclose([out.gamma_dot_per_s, out.theta_deg], [2e-5, 2.25], rtol=1e-12)
    assert measures.rate_at_stress(rows, 2500.0 / 6000.0).iloc[0].status == "transient"
    assert measures.rate_at_stress(rows, 0.9).iloc[0].status == "not reached"
    quiet = _rows([1, 0, 1, 1], tau_Pa=tau, rate=rate)
    out = measures.rate_at_stress(quiet, 500.0 / 6000.0).iloc[0]
    assert out.status == "quasi-static" and np.isnan(out.gamma_dot_per_s)


def test_stress_at_rate_interpolates_in_log_rate():
    rate = np.array([1e-6, 1e-5, 1e-4, 1e-3])
    tau = np.array([100.0, 200.0, 300.0, 400.0])
    rows = _rows([1, 1, 1, 1], tau_Pa=tau, rate=rate, theta0=1.5)
    out = measures.stress_at_rate(rows, np.sqrt(1e-5 * 1e-4)).iloc[0]  # halfway in log
    assert out.status == "steady"
    assert_allclose(out.tau_c_Pa, 250.0, rtol=1e-12)
    assert measures.stress_at_rate(rows, 1e-2).iloc[0].status == "not reached"
    # A quasi-static row is left out: the next flowing rows bracket the rate.
    out = measures.stress_at_rate(_rows([1, 0, 1, 1], tau_Pa=tau, rate=rate, theta0=1.5), 1e-5).iloc[0]
    assert_allclose(out.tau_c_Pa, 100.0 + 200.0 * 0.5, rtol=1e-12)


def test_band_width_of_known_profiles():
    x = np.linspace(0.0, 1.0, 101)
    assert_allclose(measures.band_width(x, x), 0.8, rtol=1e-12)  # linear: 10 % to 90 % of the height
    # A band of width w centred at 0.7 (linear inside it, flat outside): 0.8 w.
    u = np.clip((x - 0.7) / 0.2 + 0.5, 0.0, 1.0)
    assert_allclose(measures.band_width(x, u), 0.8 * 0.2, rtol=1e-9)
    assert np.isnan(measures.band_width(x, -x))
    # Noise that dips back below a level does not cross it twice: the running maximum is used.
    noisy = x + 0.05 * np.sin(40 * x)
    assert 0.7 < measures.band_width(x, noisy) < 0.9


def test_profile_shape_weights_interior_bins_by_samples():
    x = np.array([0.05, 0.25, 0.75, 0.95])
    prof = pd.DataFrame({"shear_mode": "wall", "alpha": 1.4, "beta": 100.0, "pressure_target_Pa": 6000.0,
                         "version": "A", "theta_index": 0, "theta_deg": 0.0, "x2_over_H": x, "x2_m": 1000.0 * x,
                         "u1_m_s": [0.0, 0.0, 1.0, 1.0], "var_u1_m2_s2": [1.0, 1.0, 3.0, 1.0],
                         "var_u2_m2_s2": [9.0, 1.0, 1.0, 9.0], "n_samples": [5, 3, 1, 5], "d_a_sample_m": 50.0})
    out = measures.profile_shape(prof, _rows([1])).iloc[0]
    assert_allclose(out.var_ratio, (3 * 1 + 1) / (3 * 1 + 3), rtol=1e-12)  # the wall bins left out
    # Linear between the interior bins: 10 % at x = 0.3, 90 % at 0.7, 0.4 H = 400 m = 8 d_a.
    assert_allclose([out.band_width_over_H, out.band_width_over_d_a], [0.4, 8.0], rtol=1e-12)
    assert not out.quasi_static and out.steady


def test_reached_ranges_per_version():
    # The first row of A is at theta = 0: a settling pack, left out.
    a = _rows([1, 1, 1, 0], rate=np.array([1.0, 1e-5, 1e-3, 0.0]), steady=[1, 1, 0, 1]).assign(
        inertial_number=[1.0, 1e-3, 0.1, 0.0])
    b = _rows([1, 1], rate=np.array([2e-5, 3e-5]), version="B", theta0=1.5).assign(inertial_number=[2e-3, 3e-3])
    out = measures.reached(pd.concat([a, b])).set_index("version")
    assert out.loc["A", "n_flowing"] == 2 and out.loc["A", "n_steady"] == 1
    assert_allclose(out.loc["A", ["gamma_dot_min_per_s", "gamma_dot_max_per_s", "I_max", "steady_I_max"]],
                    [1e-5, 1e-3, 0.1, 1e-3])
    assert_allclose(out.loc["B", ["I_min", "I_max"]], [2e-3, 3e-3])


def _law_rows(lengths_scale=(1.0, 1.0), noise=0.0, seed=0):
    """Two floe sets on one mu(I) law when I uses the right length; the other lengths scale I."""
    rng = np.random.default_rng(seed)
    parts = []
    for beta, scale in zip((50.0, 100.0), lengths_scale):
        I = np.geomspace(1e-3, 0.3, 12)
        mu = rheologies.mu_of_I(I, 0.3, 0.6, 0.02) + noise * rng.standard_normal(I.size)
        parts.append(pd.DataFrame({
            "shear_mode": "wall", "alpha": 1.4, "beta": beta, "pressure_target_Pa": 6000.0, "version": "A",
            "inertial_number": I, "inertial_number_sample": I, "inertial_number_truncated": I * scale,
            "inertial_number_closed_form": I * scale**2, "mu": mu, "mu_se": 0.01, "phi": 0.9, "phi_se": 0.01,
            "steady": True, "quasi_static": False, "usable": True, "unusable_reason": ""}))
    return pd.concat(parts, ignore_index=True)


def test_length_collapse_ranks_the_length_that_puts_sets_on_one_law():
    rows = _law_rows(lengths_scale=(1.0, 3.0), noise=0.005)
    out = measures.length_collapse(rows).set_index("I_column")
    assert out.loc["inertial_number_sample", "status"] == "ok"
    assert out.loc["inertial_number_sample", "rms_z"] < 1.0  # scatter = the 0.5 se noise
    assert out.loc["inertial_number_truncated", "rms_z"] > 2 * out.loc["inertial_number_sample", "rms_z"]
    assert out.loc["inertial_number_closed_form", "rms_z"] > out.loc["inertial_number_truncated", "rms_z"]


def test_outside_band_counts_points_per_floe_set():
    rows = _law_rows(noise=0.0)
    rows.loc[3, "mu"] += 0.2  # one point of beta 50 m far off the law
    res = fit.fit_mu_of_I(rows)
    out = measures.outside_band(rows, res).set_index("floe_set")
    assert out.n_points.sum() == len(rows)
    assert out.loc["alpha 1.4, beta 50 m", "n_outside"] >= 1
    lo, hi = fit.confidence_band(rheologies.mu_of_I, res, rows.inertial_number.to_numpy())
    expected = ((rows.mu < lo) | (rows.mu > hi)).groupby(fit.floe_sets(rows)).sum()
    assert out.n_outside.to_dict() == expected.to_dict()
    assert measures.outside_band(rows, {"status": "not fitted"}).empty


