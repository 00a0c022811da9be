"""mu(I) and phi(I) fits: known coefficients recovered from noisy synthetic data, the
point selection, and a status that says `ok` only when every parameter is constrained."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose
from scipy import optimize, stats

from floerheo import fit, rheologies

TRUE_MU = {"mu_0": 0.3, "mu_inf": 0.7, "I_0": 0.05}


def _synthetic(rng, n=60, noise=0.01, I=None):
    """A table with the reduction's columns: steady, usable, flowing rows on the mu(I) law."""
    I = np.logspace(-4, 0, n) if I is None else I
    n = len(I)
    return pd.DataFrame({
        "inertial_number": I,
        "mu": rheologies.mu_of_I(I, *TRUE_MU.values()) + rng.normal(0, noise, n),
        "mu_se": np.full(n, noise),
        "phi": rheologies.phi_tanh(I, 0.86, 0.08, 3.0) + rng.normal(0, noise / 4, n),
        "phi_se": np.full(n, noise / 4),
        "usable": True, "unusable_reason": "", "steady": True, "quasi_static": False,
    })


def test_mu_of_I_recovers_coefficients_within_their_errors():
    df = _synthetic(np.random.default_rng(5))
    res = fit.fit_mu_of_I(df)
    assert res["status"] == "ok" and res["n_points"] == 60 and res["problems"] == []
    for name, true in TRUE_MU.items():
        assert abs(res[name] - true) < 4 * res[f"{name}_se"], name
        assert res[f"{name}_se"] < fit.MAX_RELATIVE_SE * res[name]
    assert 0.5 < res["reduced_chi2"] < 1.6
    assert res["I_range_used"] == [pytest.approx(1e-4), pytest.approx(1.0)]
    cov = np.array(res["covariance"])
    assert cov.shape == (3, 3) and np.allclose(cov, cov.T)


def test_covariance_is_scaled_by_max_1_and_the_reduced_chi_square():
    """Scatter beyond the error bars widens the errors (covariance x reduced chi2); scatter
    below them never narrows them: error bars 10x too large give reduced chi2 ~0.01, scale
    factor 1 and the standard errors of the stated errors (10x those of the right ones)."""
    df = _synthetic(np.random.default_rng(9))
    small3, small6 = (fit.fit_mu_of_I(df.assign(mu_se=df.mu_se / k)) for k in (3, 6))
    assert small3["reduced_chi2"] > 1 and small6["reduced_chi2"] > 1
    assert_allclose(small6["covariance_scale_factor"], small6["reduced_chi2"])
    for name in TRUE_MU:  # scaled by chi2: the stated errors' size drops out
        assert_allclose(small6[f"{name}_se"], small3[f"{name}_se"], rtol=1e-4)
    wide = fit.fit_mu_of_I(df.assign(mu_se=df.mu_se * 10))
    assert wide["reduced_chi2"] < 0.02 and wide["covariance_scale_factor"] == 1.0
    assert "max(1, reduced chi2)" in wide["covariance_scaling"] and "covariance_scaled_by_reduced_chi2" not in wide
    # Unscaled: the covariance of the stated (10x) errors, sqrt(1 / reduced chi2) ~ 10x wider than
    # the scaled convention would give.
    _, pcov = optimize.curve_fit(rheologies.mu_of_I, df.inertial_number, df.mu, p0=[0.3, 0.7, 0.05],
                                 sigma=df.mu_se * 10, absolute_sigma=True)
    assert_allclose([wide[f"{n}_se"] for n in TRUE_MU], np.sqrt(np.diag(pcov)), rtol=1e-3)
    assert_allclose(np.array(wide["covariance"]), pcov, rtol=1e-3, atol=1e-12)
    for name in TRUE_MU:
        assert_allclose(wide[f"{name}_se"], small3[f"{name}_se"] * 30 / np.sqrt(small3["reduced_chi2"]),
                        rtol=2e-3)


def test_points_are_weighted_by_their_standard_errors():
    """An outlier with a large block error barely moves the fit; with a small one it pulls it."""
    df = _synthetic(np.random.default_rng(10), noise=0.005)
    out = df.iloc[[-1]].assign(inertial_number=1e-3, mu=0.9)
    heavy = fit.fit_mu_of_I(pd.concat([df, out.assign(mu_se=0.001)], ignore_index=True))
    light = fit.fit_mu_of_I(pd.concat([df, out.assign(mu_se=10.0)], ignore_index=True))
    clean = fit.fit_mu_of_I(df)
    assert abs(light["mu_0"] - clean["mu_0"]) < 0.1 * clean["mu_0_se"]
    assert abs(heavy["mu_0"] - clean["mu_0"]) > 5 * clean["mu_0_se"]


def test_band_covers_the_true_curve():
    df = _synthetic(np.random.default_rng(6))
    res = fit.fit_mu_of_I(df)
    grid = np.logspace(-4, 0, 50)
    lo, hi = fit.confidence_band(rheologies.mu_of_I, res, grid)
    truth = rheologies.mu_of_I(grid, *TRUE_MU.values())
    assert np.mean((lo <= truth) & (truth <= hi)) > 0.9
    assert np.all(hi > lo)


def test_phi_fits_both_forms():
    res = fit.fit_phi_of_I(_synthetic(np.random.default_rng(7), noise=0.002))
    assert res["tanh"]["status"] == "ok", res["tanh"]
    assert res["tanh"]["phi_0"] == pytest.approx(0.86, abs=4 * res["tanh"]["phi_0_se"] + 1e-3)
    assert res["linear"]["c_phi"] > 0
    # The points follow the tanh law to 5e-4: a straight line does not describe them within their
    # errors, and says so (it said ok at reduced chi-square 9-15 on the demo's points).
    lin = res["linear"]
    assert lin["chi2_p_value"] < fit.MIN_P_VALUE and lin["reduced_chi2"] > 10
    assert lin["status"] == f"poor fit: {lin['poor_fit']}" and lin["poor_fit"].startswith(
        f"reduced chi2 = {lin['reduced_chi2']:.3g} on 58 degrees of freedom (p ")


def test_goodness_of_fit_in_closed_form():
    """Residuals (1, 1, 1, 1, 2) of a 2-parameter fit: chi2 = 8 on 3 degrees of freedom, p = 0.046."""
    from scipy import stats
    g = fit.goodness_of_fit([1.0, 1.0, -1.0, 1.0, 2.0], 2, 0.05)
    assert (g["chi2"], g["dof"]) == (8.0, 3)
    assert_allclose([g["reduced_chi2"], g["chi2_p_value"]], [8 / 3, stats.chi2.sf(8.0, 3)])
    assert_allclose(g["chi2_p_value"], 0.0460, atol=1e-4)
    assert g["poor_fit"] == "reduced chi2 = 2.67 on 3 degrees of freedom (p = 0.046 < 0.05)"
    assert fit.goodness_of_fit([1.0, 1.0, -1.0, 1.0, 2.0], 2, 0.01)["poor_fit"] == ""
    assert fit.goodness_of_fit([1e3] * 5, 2, 1e-3)["poor_fit"].endswith("(p < 1e-300 < 0.001)")


def test_understated_errors_make_a_poor_fit():
    """The right law with error bars 4x smaller than the scatter (reduced chi2 ~ 16): a poor fit,
    though its parameters are constrained; the threshold is the caller's (fit.min_p_value)."""
    df = _synthetic(np.random.default_rng(5))
    res = fit.fit_mu_of_I(df.assign(mu_se=df.mu_se / 4))
    assert res["problems"] == [] and 10 < res["reduced_chi2"] < 25
    assert res["status"] == f"poor fit: {res['poor_fit']}" and res["chi2_p_value"] < 1e-3
    assert res["min_p_value"] == fit.MIN_P_VALUE
    assert fit.fit_mu_of_I(df.assign(mu_se=df.mu_se / 4), min_p_value=1e-300)["status"] == "ok"
    assert fit.fit_mu_of_I(df)["status"] == "ok"


def test_min_p_value_is_a_validated_config_key(test_cfg):
    from floerheo import config
    assert test_cfg["fit"]["min_p_value"] == fit.MIN_P_VALUE  # the schema's default is the module's
    raw = {k: v for k, v in test_cfg.items() if k in ("name", "sweep", "fsd", "numerics", "preparation")}
    for bad in (0.0, 0.6, "small"):
        with pytest.raises(config.ConfigError, match="fit.min_p_value"):
            config.validate({**raw, "fit": {"min_p_value": bad}})
    assert config.validate({**raw, "fit": {"min_p_value": 0.01}})["fit"]["min_p_value"] == 0.01


def test_extrapolated_parameters_are_listed():
    """Points from I = 0.001 to 0.2 on the law with I_0 = 0.05: the crossover is measured, but the
    plateau mu_inf = 0.7 (reached as I -> inf) lies above every measured mu: extrapolated, with
    the range it lies outside. The status stays ok (the parameters are constrained)."""
    I = np.logspace(-3, np.log10(0.2), 30)
    df = _synthetic(np.random.default_rng(12), I=I, noise=0.002)
    res = fit.fit_mu_of_I(df)
    assert res["status"] == "ok"
    assert "mu_inf" in res["extrapolated"] and "I_0" not in res["extrapolated"]
    assert res["mu_inf"] > df.mu.max()
    assert res["extrapolated_why"]["mu_inf"] == (f"mu_inf = {res['mu_inf']:.3g} outside the range of the measured "
                                                 f"mu [{df.mu.min():.3g}, {df.mu.max():.3g}]")
    # Points on both plateaus (I from 1e-4 to 1e3): neither limit is extrapolated.
    wide = fit.fit_mu_of_I(_synthetic(np.random.default_rng(13), I=np.logspace(-4, 3, 40), noise=0.002))
    assert not {"mu_inf", "I_0"} & set(wide["extrapolated"]), wide["extrapolated"]
    # phi_0 of the linear phi(I), its value at I = 0, above every phi measured from I = 0.1 on.
    lin = fit.fit_phi_of_I(df.assign(inertial_number=np.linspace(0.1, 1.0, 30),
                                     phi=0.85 - 0.2 * np.linspace(0.1, 1.0, 30)))["linear"]
    assert lin["extrapolated"] == ["phi_0"] and lin["phi_0"] == pytest.approx(0.85)


def test_too_few_points_are_reported_not_fitted():
    df = _synthetic(np.random.default_rng(8)).iloc[:4]
    df.loc[df.index[0], "inertial_number"] = -1e-4  # a point with V_top < 0 has no I
    res = fit.fit_mu_of_I(df)
    assert res["status"] == "not fitted: 3 selected points for 3 parameters"
    assert res["selection"]["removed"]["I <= 0"] == 1


def test_selection_counts_every_criterion_and_excludes_unsteady_rows_by_default():
    """Rows that are not usable, not steady or quasi-static carry mu values far off the law:
    the default selection drops each kind and counts it; include_unsteady brings the
    non-steady rows back, include_quasi_static the creeping ones."""
    rng = np.random.default_rng(11)
    good = _synthetic(rng, n=30)
    bad = pd.concat([
        _synthetic(rng, n=3).assign(usable=False, unusable_reason="pressure not held", mu=2.0),
        _synthetic(rng, n=1).assign(usable=False, unusable_reason="phi outside (0, 1)", mu=np.nan),
        _synthetic(rng, n=4).assign(steady=False, mu=0.05),
        _synthetic(rng, n=2).assign(quasi_static=True, mu=1.2),
        _synthetic(rng, n=2).assign(quasi_static=True, steady=False, mu=1.2),
        _synthetic(rng, n=1).assign(mu_se=0.0),
    ], ignore_index=True)
    df = pd.concat([good, bad], ignore_index=True)
    kept, sel = fit.select_points(df)
    assert len(kept) == 30 and kept.index.equals(good.index)
    assert sel["removed"] == {"not usable": 4, "quasi-static": 4, "not steady": 4, "I <= 0": 0,
                              "no positive finite mu_se": 1}
    assert list(sel["removed"]) == ["not usable", "quasi-static", "not steady", "I <= 0", "no positive finite mu_se"]
    assert sel["unusable_reasons"] == {"pressure not held": 3, "phi outside (0, 1)": 1}
    kept, sel = fit.select_points(df, include_unsteady=True)
    assert len(kept) == 34 and "not steady" not in sel["removed"] and sel["removed"]["quasi-static"] == 4
    kept, sel = fit.select_points(df, include_unsteady=True, include_quasi_static=True)
    assert len(kept) == 38
    res = fit.fit_mu_of_I(df)
    expected = fit.select_points(df)[1]
    expected["removed"]["other shear mode"] = 0  # the law's shear modes: a table without the column has one
    expected.update(law_shear_mode="pooled", law_shear_modes=[])
    assert res["status"] == "ok" and res["n_points"] == 30 and res["selection"] == expected
    for name, true in TRUE_MU.items():
        assert abs(res[name] - true) < 4 * res[f"{name}_se"], name


def test_selection_names_a_missing_column():
    with pytest.raises(ValueError, match="steady"):
        fit.select_points(_synthetic(np.random.default_rng(0)).drop(columns="steady"))


def test_parameter_at_the_search_bound_is_not_ok():
    """mu growing linearly in I has no plateau: mu_inf runs to the search bound."""
    I = np.logspace(-3, 0, 20)
    df = _synthetic(np.random.default_rng(1), I=I).assign(mu=0.3 + 5.0 * I)
    res = fit.fit_mu_of_I(df)
    assert "mu_inf" in res["parameters_at_bound"]
    assert "not constrained: " in res["status"] and "mu_inf" in res["status"] and "bound" in res["status"]
    assert res["status"].startswith("poor fit: ")  # a straight line is not the law either
    assert np.isfinite(res["mu_inf"]) and "mu_inf_se" in res  # the numbers stay in the JSON


def test_falling_friction_with_a_huge_error_is_not_ok():
    """A narrow I range where mu falls with I (version B's demo: mu_0 = 0.59 +- 5.9 > mu_inf
    = 0.33 was called ok): the status names mu_0 > mu_inf and the unconstrained errors."""
    I = np.logspace(-1.3, -0.8, 12)
    falling = 0.45 - 0.3 * I + np.random.default_rng(3).normal(0, 0.01, 12)
    df = _synthetic(np.random.default_rng(2), I=I).assign(mu=falling)
    res = fit.fit_mu_of_I(df)
    assert res["status"].startswith("not constrained")
    assert "not below mu_inf" in res["status"]
    assert any("standard error not below" in p or "bound" in p for p in res["problems"])
    assert res["mu_0"] > res["mu_inf"]


def test_I_0_outside_the_data_is_not_ok():
    """Points only on the plateau above the crossover (I >> I_0): I_0 is extrapolated."""
    I = np.logspace(-0.5, 0, 15)
    df = _synthetic(np.random.default_rng(4), I=I, noise=0.0005)
    res = fit.fit_mu_of_I(df)
    assert res["status"].startswith("not constrained")
    assert any(p.startswith("I_0") for p in res["problems"]), res["problems"]


@pytest.mark.parametrize("relative_se, ok", [(0.49, True), (0.51, False)])
def test_relative_error_threshold(relative_se, ok):
    problems = fit._problems(["a"], [2.0], [2.0 * relative_se], [-10.0], [10.0])
    assert (problems == []) == ok


# -- What a fit's JSON says: models, selection, thresholds on their edges ----------------------

def test_fit_records_name_the_models_and_the_selection():
    df = _synthetic(np.random.default_rng(3))
    df.loc[:4, "quasi_static"] = True
    df.loc[5:9, "steady"] = False
    mu = fit.fit_mu_of_I(df, include_quasi_static=True)
    assert mu["model"] == "mu = mu_0 + (mu_inf - mu_0) / (I_0 / I + 1)"
    assert mu["selection"] == {"n_rows": 60, "removed": {"not usable": 0, "not steady": 5, "I <= 0": 0,
                                                         "no positive finite mu_se": 0, "other shear mode": 0},
                               "unusable_reasons": {}, "include_unsteady": False, "include_quasi_static": True,
                               "law_shear_mode": "pooled", "law_shear_modes": []}
    assert mu["relative_se_threshold"] == fit.MAX_RELATIVE_SE and mu["n_points"] == 55
    phi = fit.fit_phi_of_I(df, include_unsteady=True)
    assert phi["linear"]["model"] == "phi = phi_0 - c_phi I"
    assert phi["tanh"]["model"] == "phi = phi_0 - c_1 tanh(c_2 I^(1/2))"
    assert phi["selection"]["removed"] == {"not usable": 0, "quasi-static": 5, "I <= 0": 0,
                                           "no positive finite phi_se": 0, "other shear mode": 0}
    assert phi["selection"]["include_unsteady"] is True and phi["selection"]["include_quasi_static"] is False
    assert {"phi_0", "c_phi", "phi_0_se", "c_phi_se"} <= set(phi["linear"])
    assert {"phi_0", "c_1", "c_2", "c_1_se", "c_2_se"} <= set(phi["tanh"])
    # Degrees of freedom: chi2 / (n - k).
    assert_allclose(fit.fit_phi_of_I(df)["linear"]["n_points"], 50)


def test_selection_edges_and_reasons():
    df = _synthetic(np.random.default_rng(4), n=6)
    df.loc[0, "inertial_number"] = 0.0                      # I <= 0
    df.loc[1, ["usable", "unusable_reason"]] = [False, ""]  # no reason written
    df.loc[2, ["usable", "unusable_reason"]] = [False, None]
    kept, sel = fit.select_points(df)
    assert sel["removed"]["I <= 0"] == 1 and len(kept) == 3
    assert sel["unusable_reasons"] == {"no reason given": 2}
    with pytest.raises(ValueError, match=r"^rheology table lacks the column\(s\) mu, mu_se that the fit selection "
                                         r"needs \(written by the reduction\)$"):
        fit.select_points(df.drop(columns=["mu", "mu_se"]))


def test_parameter_problems_on_their_edges():
    # A value within 1e-6 (relative) of a bound is at the bound; 1e-5 is not.
    assert fit._at_bound(1.0 + 1e-7, 1.0, 5.0) and fit._at_bound(5.0 - 1e-7, 1.0, 5.0)
    assert not fit._at_bound(1.0 + 1e-5, 1.0, 5.0) and not fit._at_bound(5.0 - 1e-5, 1.0, 5.0)
    assert fit._at_bound(1e-13, 0.0, 5.0) and not fit._at_bound(1e-9, 0.0, 5.0)
    # A standard error of exactly half the value is not below half of it.
    assert fit._problems(["a"], [2.0], [1.0], [0.0], [10.0]) == [
        "a = 2 +- 1: standard error not below 0.5 of the value"]
    assert fit._problems(["a"], [2.0], [np.inf], [0.0], [10.0]) == ["a has no finite standard error"]
    assert fit._problems(["a"], [10.0], [1.0], [0.0], [10.0]) == ["a = 10 at the bound of the search [0, 10]"]
    res = fit._status({"status": "ok", "problems": ["x", "y"]})
    assert res["status"] == "not constrained: x; y"


def test_confidence_band_of_a_straight_line():
    """phi = phi_0 - c I with covariance C: the band is t_{n-2} sqrt(J C J^T), J = (1, -I)."""
    params = {"parameters": ["phi_0", "c_phi"], "phi_0": 0.8, "c_phi": 0.5, "n_points": 7,
              "covariance": [[1e-4, -2e-5], [-2e-5, 4e-5]]}
    I = np.array([0.0, 0.1, 1.0])
    lo, hi = fit.confidence_band(rheologies.phi_linear, params, I)
    var = 1e-4 - 2 * (-2e-5) * I + 4e-5 * I**2
    from scipy import stats
    half = stats.t.ppf(0.975, 5) * np.sqrt(var)
    assert_allclose([lo, hi], [0.8 - 0.5 * I - half, 0.8 - 0.5 * I + half], rtol=1e-6)


def test_fit_edges_failures_and_flags():
    df = _synthetic(np.random.default_rng(5))
    # chi2 per degree of freedom from the returned parameters.
    lin = fit.fit_phi_of_I(df)["linear"]
    resid = (df.phi - rheologies.phi_linear(df.inertial_number, lin["phi_0"], lin["c_phi"])) / df.phi_se
    assert_allclose(lin["reduced_chi2"], np.sum(resid**2) / (60 - 2), rtol=1e-6)
    # The include flags reach the selection of both fits.
    df2 = df.assign(steady=np.arange(60) >= 5, quasi_static=np.arange(60) < 3)
    assert fit.fit_mu_of_I(df2, include_unsteady=True)["n_points"] == 57
    assert fit.fit_phi_of_I(df2, include_quasi_static=True)["selection"]["removed"]["not steady"] == 5
    assert fit.fit_phi_of_I(df2, include_quasi_static=True)["linear"]["n_points"] == 55
    # No usable row: nothing fitted, no I range.
    none = fit.fit_mu_of_I(df.assign(usable=False))
    assert none["n_points"] == 0 and none["I_range_used"] is None and none["status"].startswith("not fitted")
    # A start outside the search bounds (phi above 1) fails the least squares: said, not raised.
    failed = fit.fit_phi_of_I(df.assign(phi=df.phi + 0.5))["linear"]
    assert failed["status"].startswith("not fitted: least squares failed")
    assert not fit._at_bound(-1e-10, -5.0, 0.0) and fit._at_bound(-1e-13, -5.0, 0.0)


def test_confidence_band_with_one_degree_of_freedom_and_a_curved_model():
    from scipy import stats
    params = {"parameters": ["phi_0", "c_phi"], "phi_0": 0.8, "c_phi": 0.5, "n_points": 3,
              "covariance": [[1e-4, 0.0], [0.0, 4e-5]]}
    lo, hi = fit.confidence_band(rheologies.phi_linear, params, [0.5])
    assert_allclose(hi - lo, 2 * stats.t.ppf(0.975, 1) * np.sqrt(1e-4 + 0.25 * 4e-5), rtol=1e-6)
    # phi_tanh: the analytic Jacobian (1, -tanh(c2 sqrt I), -c1 sqrt I / cosh^2(c2 sqrt I)).
    p = {"phi_0": 0.86, "c_1": 0.08, "c_2": 3.0}
    C = np.diag([1e-6, 4e-6, 0.01])
    params = {"parameters": list(p), **p, "n_points": 20, "covariance": C.tolist()}
    I = np.array([1e-3, 0.1, 1.0])
    s = np.sqrt(I)
    J = np.column_stack([np.ones(3), -np.tanh(3.0 * s), -0.08 * s / np.cosh(3.0 * s) ** 2])
    lo, hi = fit.confidence_band(rheologies.phi_tanh, params, I)
    assert_allclose(hi - lo, 2 * stats.t.ppf(0.975, 17) * np.sqrt(np.einsum("ij,jk,ik->i", J, C, J)), rtol=1e-5)


def test_extrapolated_on_the_edges_of_the_measured_range_and_why():
    """A value at the smallest or the largest measured value is inside the range; one just
    beyond is extrapolated, and the why names the range it is outside with its ends."""
    for value, out in ((0.2, False), (0.5, False), (np.nextafter(0.2, 0), True), (np.nextafter(0.5, 1), True)):
        res = {"mu_0": value, "extrapolated": []}
        fit._extrapolated(res, "mu_0", [0.3, 0.2, 0.5], "range of the measured mu")
        assert (res["extrapolated"] == ["mu_0"]) == out
    # I_0 of points on the plateau only (as test_I_0_outside_the_data_is_not_ok) and phi_0 of a
    # linear phi(I) from I = 0.1 on: each named against its own range.
    I = np.logspace(-0.5, 0, 15)
    df = _synthetic(np.random.default_rng(4), I=I, noise=0.0005)
    res = fit.fit_mu_of_I(df)
    assert "I_0" in res["extrapolated"]
    assert res["extrapolated_why"]["I_0"] == (f"I_0 = {res['I_0']:.3g} outside the I range of the points "
                                              f"[{I.min():.3g}, {I.max():.3g}]")
    phi = 0.85 - 0.2 * np.linspace(0.1, 1.0, 30)
    lin = fit.fit_phi_of_I(_synthetic(np.random.default_rng(12), I=np.linspace(0.1, 1.0, 30)).assign(phi=phi))["linear"]
    assert lin["extrapolated_why"]["phi_0"] == (f"phi_0 = {lin['phi_0']:.3g} outside the range of the measured phi "
                                                f"[{phi.min():.3g}, {phi.max():.3g}]")


def test_a_fit_at_exactly_the_p_value_threshold_is_not_poor():
    r = [1.0, 1.0, -1.0, 1.0, 2.0]
    from scipy import stats
    p = stats.chi2.sf(8.0, 3)
    assert fit.goodness_of_fit(r, 2, p)["poor_fit"] == ""
    assert fit.goodness_of_fit(r, 2, np.nextafter(p, 1))["poor_fit"] != ""


def test_status_names_a_poor_fit_and_every_problem():
    res = fit._status({"status": "ok", "poor_fit": "reduced chi2 = 9", "problems": ["a = 1 at the bound", "b"]})
    assert res["status"] == "poor fit: reduced chi2 = 9; not constrained: a = 1 at the bound; b"
    assert fit._status({"status": "ok", "poor_fit": "", "problems": []})["status"] == "ok"


def _two_modes(rng, shift=0.0, I_wall=None):
    wall = _synthetic(rng, n=30, I=I_wall).assign(shear_mode="wall", version="B")
    le = _synthetic(rng, n=30).assign(shear_mode="lees_edwards", version="B")
    le["mu"] += shift
    return pd.concat([wall, le], ignore_index=True)


def test_fit_records_pooled_modes_drag_models_and_a_fit_per_mode():
    res = fit.fit_mu_of_I(_two_modes(np.random.default_rng(21)))
    assert res["pooled"] == {"shear_modes": {"lees_edwards": 30, "wall": 30},
                             "drag_models": {fit.DRAG_MODELS[("B", "lees_edwards")]: 30,
                                             fit.DRAG_MODELS[("B", "wall")]: 30}}
    assert sorted(res["by_mode"]) == ["lees_edwards", "wall"]
    for mode, sub in res["by_mode"].items():
        assert sub["status"] == "ok" and sub["n_points"] == 30 and sub["pooled"]["shear_modes"] == {mode: 30}
        for name, true in TRUE_MU.items():
            assert abs(sub[name] - true) < 4 * sub[f"{name}_se"]
    cmp = res["mode_comparison"]
    assert cmp["compared"] and cmp["agree"] and cmp["max_z"] <= 2.0
    assert_allclose(cmp["I_range"], [1e-4, 1.0])
    assert res["valid_for"].startswith("I in [0.0001, 1] only")


def test_mode_comparison_finds_a_shift_and_says_why_it_cannot_compare():
    shifted = fit.fit_mu_of_I(_two_modes(np.random.default_rng(22), shift=0.05))
    assert shifted["mode_comparison"]["compared"] and not shifted["mode_comparison"]["agree"]
    assert shifted["mode_comparison"]["max_abs_difference"] == pytest.approx(0.05, abs=0.02)
    apart = fit.fit_mu_of_I(_two_modes(np.random.default_rng(23), I_wall=np.logspace(1.5, 2, 30)))
    assert not apart["mode_comparison"]["compared"]
    # A mode without usable points: not fitted, and the comparison names it.
    df = _two_modes(np.random.default_rng(24))
    df.loc[df.shear_mode == "wall", "usable"] = False
    res = fit.fit_mu_of_I(df)
    assert res["by_mode"]["wall"]["status"].startswith("not fitted: 0 selected points")
    assert res["mode_comparison"] == {"compared": False,
                                      "why": "no fit of each mode (wall: not fitted: 0 selected points for 3 parameters)"}
    assert res["pooled"]["shear_modes"] == {"lees_edwards": 30}
    assert fit.compare_modes({"wall": res["by_mode"]["lees_edwards"]})["why"] == "one shear mode only"


def _floe_sets(rng, offsets, noise=0.005, n=15):
    """One synthetic table per floe set (alpha, beta), each on the law plus its offset."""
    parts = []
    for (alpha, beta), off in zip([(1.2, 20.0), (1.2, 30.0), (1.8, 20.0), (1.8, 30.0)], offsets):
        part = _synthetic(rng, n=n, noise=noise, I=np.logspace(-3, 0.3, n)).assign(alpha=alpha, beta=beta)
        part["mu"] += off
        parts.append(part)
    return pd.concat(parts, ignore_index=True)


def test_floe_set_offsets_are_recovered_and_the_f_test_says_when_sets_differ():
    true = [0.03, -0.01, -0.02, 0.0]  # summing to zero: the law is the average floe set's
    df = _floe_sets(np.random.default_rng(31), true)
    res = fit.fit_mu_of_I(df, floe_set_offsets=True)
    assert res["status"] == "ok", res["status"]
    assert res["dof"] == 60 - 3 - 3 and len(res["covariance"]) == 3  # the law's covariance block
    for name, value in TRUE_MU.items():
        assert abs(res[name] - value) < 4 * res[f"{name}_se"], name
    offsets = res["floe_set_offsets"]
    assert list(offsets) == ["alpha 1.2, beta 20 m", "alpha 1.2, beta 30 m", "alpha 1.8, beta 20 m",
                             "alpha 1.8, beta 30 m"]
    assert sum(o["offset"] for o in offsets.values()) == pytest.approx(0.0, abs=1e-12)
    for o, t in zip(offsets.values(), true):
        assert o["n_points"] == 15 and 0 < o["se"] < 0.004 and abs(o["offset"] - t) < 4 * o["se"]
    test = res["floe_sets_differ"]
    assert test["tested"] and test["differ"] and test["robust"] and test["p_value"] < 1e-10 and test["dof"] == 3
    assert test["F_dof"] == [3, 54] and test["F_p_value"] < 1e-10 and max(test["p_value_leave_one_out"]) < 1e-10
    common = fit.fit_mu_of_I(df)  # one common law to every set: a poor fit, as the test says
    assert common["status"].startswith("poor fit") and "floe_set_offsets" not in common
    assert test["reduced_chi2_common_law"] == pytest.approx(common["reduced_chi2"])
    assert test["delta_chi2"] == pytest.approx(common["chi2"] - res["chi2"])
    assert test["p_value"] == pytest.approx(stats.chi2.sf(test["delta_chi2"], 3))
    # Sets on one law: offsets within their errors, the F-test finds no difference.
    same = fit.fit_mu_of_I(_floe_sets(np.random.default_rng(32), [0.0] * 4), floe_set_offsets=True)
    assert same["status"] == "ok" and not same["floe_sets_differ"]["differ"]
    assert same["floe_sets_differ"]["robust"] == (min(same["floe_sets_differ"]["p_value_leave_one_out"]) >= 0.05)
    assert all(abs(o["offset"]) < 3 * o["se"] for o in same["floe_set_offsets"].values())
    # One floe set: nothing to offset.
    one = fit.fit_mu_of_I(df[(df.beta == 20.0) & (df.alpha == 1.2)], floe_set_offsets=True)
    assert one["floe_sets_differ"] == {"tested": False, "why": "one floe set"} and one["dof"] == 12
    # Too few points for the law and the offsets.
    few = fit.fit_mu_of_I(df.groupby(["alpha", "beta"]).head(1), floe_set_offsets=True)
    assert few["status"] == "not fitted: 4 selected points for 3 parameters and 3 floe-set offsets"


def test_law_shear_mode_picks_the_rows_and_the_other_mode_is_compared_row_by_row():
    df = _two_modes(np.random.default_rng(33), shift=0.05)  # the Lees-Edwards rows 0.05 above the wall's
    auto = fit.fit_mu_of_I(df, law_shear_mode="auto")
    assert auto["status"] == "ok" and auto["pooled"]["shear_modes"] == {"lees_edwards": 30}
    assert auto["selection"]["law_shear_modes"] == ["lees_edwards"]
    assert auto["selection"]["removed"]["other shear mode"] == 30
    assert abs(auto["mu_0"] - (TRUE_MU["mu_0"] + 0.05)) < 4 * auto["mu_0_se"]
    wall = auto["other_modes"]["wall"]
    assert wall["compared"] and wall["n_points"] == 30 and wall["n_inside_I_range"] == 30 and not wall["on_the_law"]
    z = np.array([r["z"] for r in wall["rows"]])
    assert np.median(z) == pytest.approx(-0.05 / 0.01, abs=1.0)  # 0.05 below the law in se of 0.01
    assert wall["rms_z"] == pytest.approx(np.sqrt(np.mean(z**2))) and wall["max_abs_z"] == pytest.approx(np.abs(z).max())
    assert fit.fit_mu_of_I(df, law_shear_mode="wall")["pooled"]["shear_modes"] == {"wall": 30}
    pooled = fit.fit_mu_of_I(df, law_shear_mode="pooled")
    assert pooled["n_points"] == 60 and pooled["other_modes"] == {}
    assert fit.points_used(df, auto).index.equals(df.index[df.shear_mode == "lees_edwards"])
    # auto without Lees-Edwards rows: every row; a mode outside the enum is refused.
    walls = df[df.shear_mode == "wall"]
    assert fit.fit_mu_of_I(walls, law_shear_mode="auto")["n_points"] == 30
    with pytest.raises(ValueError, match="fit.law_shear_mode = 'both': allowed auto, lees_edwards, wall, pooled"):
        fit.fit_mu_of_I(df, law_shear_mode="both")
    # The phi fits take the law's rows too.
    phi = fit.fit_phi_of_I(df, law_shear_mode="auto")
    assert phi["linear"]["n_points"] == 30 and phi["selection"]["removed"]["other shear mode"] == 30


def test_rows_outside_the_law_range_are_marked_extrapolated():
    df = _two_modes(np.random.default_rng(34), I_wall=np.logspace(-4, -2, 30))
    le = df.shear_mode == "lees_edwards"
    df.loc[le, "inertial_number"] = np.logspace(-2.5, 0, le.sum())
    df.loc[le, "mu"] = rheologies.mu_of_I(df.loc[le, "inertial_number"], *TRUE_MU.values())
    res = fit.fit_mu_of_I(df, law_shear_mode="auto")
    rows = res["other_modes"]["wall"]["rows"]
    lo = res["I_range_used"][0]
    assert [r["inside_I_range"] for r in rows] == [r["I"] >= lo for r in rows]
    assert 0 < res["other_modes"]["wall"]["n_inside_I_range"] < 30
    nolaw = fit.compare_rows({"status": "not fitted: 0 selected points for 3 parameters"}, df[~le])
    assert nolaw == {"n_points": 30, "compared": False, "why": "no law (not fitted: 0 selected points for 3 parameters)"}


# --- exact records of the law's comparisons and tests (each key and value checked) ----------

def _law(offsets=None, cov=None):
    """A law record as fit_mu_of_I writes it: mu_0 0.25, mu_inf 0.75, I_0 0.5 over I = 0.1-2."""
    res = {"parameters": list(fit.MU_PARAMETERS), "mu_0": 0.25, "mu_inf": 0.75, "I_0": 0.5,
           "covariance": cov if cov is not None else np.zeros((3, 3)).tolist(), "I_range_used": [0.1, 2.0],
           "n_points": 20, "status": "ok"}
    if offsets is not None:
        res["floe_set_offsets"] = offsets
    return res


def test_compare_rows_writes_every_row_against_the_law_with_its_sets_offset():
    res = _law({"alpha 1.2, beta 20 m": {"offset": 0.25, "se": 0.01, "n_points": 5}})
    rows = pd.DataFrame({"alpha": [1.2, 1.8, 1.2], "beta": [20.0, 20.0, 20.0], "theta_deg": [24.0, np.nan, 27.0],
                         # at I = I_0 the law is (mu_0 + mu_inf) / 2 = 0.5; se 0.25: z exact in binary
                         "inertial_number": [0.5, 0.5, 0.05], "mu": [1.25, 0.0, 0.75], "mu_se": [0.25, 0.25, 0.25]})
    law_3 = rheologies.mu_of_I(0.05, 0.25, 0.75, 0.5)
    out = fit.compare_rows(res, rows)
    z3 = (0.75 - law_3 - 0.25) / 0.25
    assert out == {"compared": True, "n_points": 3, "n_inside_I_range": 2,
                   "rms_z": pytest.approx(np.sqrt((4.0 + 4.0 + z3**2) / 3)), "max_abs_z": pytest.approx(max(2.0, abs(z3))),
                   "on_the_law": abs(z3) <= 2.0,
                   "rows": [{"floe_set": "alpha 1.2, beta 20 m", "theta_deg": 24.0, "I": 0.5, "mu": 1.25, "z": 2.0,
                             "inside_I_range": True},
                            {"floe_set": "alpha 1.8, beta 20 m", "theta_deg": None, "I": 0.5, "mu": 0.0, "z": -2.0,
                             "inside_I_range": True},
                            {"floe_set": "alpha 1.2, beta 20 m", "theta_deg": 27.0, "I": 0.05, "mu": 0.75,
                             "z": pytest.approx(z3), "inside_I_range": False}]}
    # |z| = 2 exactly is on the law; the law's own se widens the denominator.
    on = fit.compare_rows(res, rows.iloc[:2])
    assert on["on_the_law"] is True and on["max_abs_z"] == 2.0
    cov = np.diag([0.01, 0.0, 0.0]).tolist()  # mu_0's variance: at I = I_0 the curve's se is 0.05
    wide = fit.compare_rows(_law(cov=cov), rows.iloc[:1].assign(alpha=1.0))  # a set without offset: 0
    assert wide["rows"][0]["z"] == pytest.approx((1.25 - 0.5) / np.hypot(0.25, 0.05), rel=1e-6)
    # Without a theta column (Lees-Edwards rows), theta_deg is None.
    assert fit.compare_rows(res, rows.drop(columns="theta_deg"))["rows"][0]["theta_deg"] is None
    assert fit.compare_rows(res, rows.iloc[:0]) == {"n_points": 0, "compared": False, "why": "no rows"}
    assert fit.compare_rows({}, rows) == {"n_points": 3, "compared": False, "why": "no law (no fit)"}


def test_compare_modes_record_in_full():
    a = _law()
    b = {**_law(), "mu_0": 0.3, "I_range_used": [0.5, 4.0]}
    cov = np.diag([1e-4, 1e-4, 1e-4]).tolist()
    a, b = {**a, "covariance": cov}, {**b, "covariance": cov}
    out = fit.compare_modes({"wall": a, "lees_edwards": b})
    grid = np.logspace(np.log10(0.5), np.log10(2.0), 50)  # the overlap, 50 points
    diff = rheologies.mu_of_I(grid, 0.3, 0.75, 0.5) - rheologies.mu_of_I(grid, 0.25, 0.75, 0.5)

    def se(mu_0, mu_inf, I_0):  # the delta method with the analytic gradient of mu(I)
        q = 1.0 / (I_0 / grid + 1.0)
        return np.sqrt(1e-4 * ((1 - q) ** 2 + q**2 + ((mu_inf - mu_0) * q**2 / grid) ** 2))
    z = np.abs(diff) / np.hypot(se(0.3, 0.75, 0.5), se(0.25, 0.75, 0.5))
    assert out == {"compared": True, "modes": ["lees_edwards", "wall"], "I_range": [0.5, 2.0],
                   "max_abs_difference": pytest.approx(np.abs(diff).max()), "max_z": pytest.approx(z.max(), rel=1e-5),
                   "z_limit": 2.0, "agree": bool(z.max() <= 2.0)}
    assert z.max() > 2.0
    loose = fit.compare_modes({"wall": a, "lees_edwards": b}, max_z=out["max_z"])  # at the limit: agree
    assert loose["agree"] is True and loose["z_limit"] == out["max_z"]
    same = fit.compare_modes({"wall": a, "lees_edwards": a})
    assert same["max_z"] == 0.0 and same["agree"] is True  # at the limit 2 and below it: agree
    apart = fit.compare_modes({"wall": a, "lees_edwards": {**b, "I_range_used": [2.0, 4.0]}})
    assert apart == {"compared": False, "why": "the I ranges of the points do not overlap (lees_edwards [2.0, 4.0], "
                                               "wall [0.1, 2.0])"}
    one = {"wall": a}
    assert fit.compare_modes(one) == {"compared": False, "why": "one shear mode only"}
    missing = fit.compare_modes({"wall": {"status": "not fitted: x"}, "lees_edwards": {"status": "poor: y"}})
    assert missing == {"compared": False, "why": "no fit of each mode (wall: not fitted: x, lees_edwards: poor: y)"}


def test_points_used_follows_the_fits_own_record():
    df = _two_modes(np.random.default_rng(41))
    df.loc[:4, "steady"] = False
    df.loc[5:9, "quasi_static"] = True
    assert len(fit.points_used(df, {})) == 50  # no record: steady, not quasi-static, every mode
    both = {"selection": {"include_unsteady": True, "include_quasi_static": True, "law_shear_modes": ["wall"]}}
    assert fit.points_used(df, both).index.equals(df.index[df.shear_mode == "wall"])
    unsteady = {"selection": {"include_unsteady": True}}
    assert len(fit.points_used(df, unsteady)) == 55
    quasi = {"selection": {"include_quasi_static": True}}
    assert len(fit.points_used(df, quasi)) == 55
    # A table without the mode column: every selected row.
    assert len(fit.points_used(df.drop(columns="shear_mode"), both)) == 60


def test_floe_set_labels_pooled_counts_and_drag_models_in_full():
    d = pd.DataFrame({"alpha": [1.2, 1.8], "beta": [20.0, 30.5]}, index=[7, 9])
    labels = fit.floe_sets(d)
    assert labels.tolist() == ["alpha 1.2, beta 20 m", "alpha 1.8, beta 30.5 m"] and labels.index.tolist() == [7, 9]
    for cols in (["alpha"], ["beta"]):
        one = fit.floe_sets(d[cols])
        assert one.tolist() == ["all rows", "all rows"] and one.index.tolist() == [7, 9]
    assert fit.pooled(pd.DataFrame({"version": ["A"]})) == {"shear_modes": {}, "drag_models": {}}
    assert fit.pooled(pd.DataFrame({"shear_mode": ["wall"]})) == {"shear_modes": {}, "drag_models": {}}
    assert fit.drag_model("C", "wall") == "unknown (version C, wall)"
    assert fit.law_shear_modes(_two_modes(np.random.default_rng(1))) is None  # default: pooled


def test_floe_set_offsets_records_of_edge_cases():
    df = _floe_sets(np.random.default_rng(35), [0.02, -0.02, 0.0, 0.0])
    one = fit.fit_mu_of_I(df[(df.alpha == 1.2) & (df.beta == 20.0)], floe_set_offsets=True)
    assert one["floe_set_offsets"] == {"alpha 1.2, beta 20 m": {"offset": 0.0, "se": 0.0, "n_points": 15}}
    assert one["floe_sets_differ"] == {"tested": False, "why": "one floe set"}
    two = fit.fit_mu_of_I(df[df.alpha == 1.2], floe_set_offsets=True)  # two sets: one free offset
    assert two["dof"] == 30 - 4 and two["floe_sets_differ"]["tested"] and two["floe_sets_differ"]["dof"] == 1
    o = two["floe_set_offsets"]
    assert o["alpha 1.2, beta 20 m"]["offset"] == pytest.approx(-o["alpha 1.2, beta 30 m"]["offset"])
    assert o["alpha 1.2, beta 20 m"]["se"] == pytest.approx(o["alpha 1.2, beta 30 m"]["se"])
    assert o["alpha 1.2, beta 20 m"]["offset"] == pytest.approx(0.02, abs=4 * o["alpha 1.2, beta 20 m"]["se"])
    t = two["floe_sets_differ"]
    common = fit.fit_mu_of_I(df[df.alpha == 1.2])
    assert t["F"] == pytest.approx((t["delta_chi2"] / 1) / (two["chi2"] / two["dof"]))
    assert t["F_dof"] == [1, 26] and t["F_p_value"] == pytest.approx(stats.f.sf(t["F"], 1, 26))
    assert t["chi2_p_value_common_law"] == pytest.approx(common["chi2_p_value"])
    assert t["n_leave_one_out"] == 30
    # Too few points to leave one out: no leave-one-out p-values, and robust is false.
    few = fit.fit_mu_of_I(df.groupby(["alpha", "beta"]).head(2), floe_set_offsets=True)  # 8 points, 6 parameters
    assert few["dof"] == 2 and few["floe_sets_differ"]["n_leave_one_out"] == 8
    tiny = fit.fit_mu_of_I(pd.concat([df.groupby(["alpha", "beta"]).head(1), df.head(1 + 1).tail(1)]),
                           floe_set_offsets=True)  # 5 points, 6 parameters: not fitted
    assert tiny["status"].startswith("not fitted: 5 selected points")
    sparse = pd.concat([df[df.alpha == 1.2], df[(df.alpha == 1.8) & (df.beta == 20.0)].head(1)])
    res = fit.fit_mu_of_I(sparse, floe_set_offsets=True)  # a set of one point: leaving it out drops the set
    assert res["floe_sets_differ"]["n_leave_one_out"] == len(sparse) - 1
    minimal = pd.concat([df[(df.alpha == 1.2) & (df.beta == 20.0)].head(3), df[(df.alpha == 1.2) & (df.beta == 30.0)].head(2),
                         df[(df.alpha == 1.8) & (df.beta == 20.0)].head(1)])  # 6 points = 3 + 2 offsets + 1
    rec = fit.fit_mu_of_I(minimal, floe_set_offsets=True)["floe_sets_differ"]
    assert rec["n_leave_one_out"] == 0 and np.isnan(rec["p_value_leave_one_out"]).all() and rec["robust"] is False


def test_the_common_law_failing_leaves_the_sets_untested(monkeypatch):
    df = _floe_sets(np.random.default_rng(36), [0.02, -0.02, 0.0, 0.0])
    solve = fit._solve

    def failing_common(model, k, d, y, p0, bounds, offsets):
        if not offsets:
            raise RuntimeError("no convergence")
        return solve(model, k, d, y, p0, bounds, offsets)
    monkeypatch.setattr(fit, "_solve", failing_common)
    res = fit.fit_mu_of_I(df, floe_set_offsets=True)
    assert res["status"] == "ok" and len(res["floe_set_offsets"]) == 4
    assert res["floe_sets_differ"] == {"tested": False, "why": "the common law failed: no convergence"}


def test_band_takes_the_fits_degrees_of_freedom_and_offsets_carry_to_each_mode():
    df = _floe_sets(np.random.default_rng(37), [0.02, -0.02, 0.01, -0.01])
    res = fit.fit_mu_of_I(df.assign(shear_mode="lees_edwards", version="B"), law_shear_mode="auto",
                          floe_set_offsets=True)
    assert res["dof"] == 60 - 3 - 3
    x = np.array([0.01, 0.1, 1.0])
    lo, hi = fit.confidence_band(rheologies.mu_of_I, res, x)
    f0, se = fit.curve_se(rheologies.mu_of_I, res, x)
    assert_allclose((hi - lo) / 2, stats.t.ppf(0.975, 54) * se, rtol=1e-12)  # t of the fit's dof, not n - 3
    assert set(res["by_mode"]["lees_edwards"]["floe_set_offsets"]) == set(res["floe_set_offsets"])
    assert res["valid_for"] == (f"I in [{df.inertial_number.min():.3g}, {df.inertial_number.max():.3g}] only (the I "
                                "range fitted); outside it the law is an extrapolation")
    pooled = fit.fit_mu_of_I(_two_modes(np.random.default_rng(38)), law_shear_mode="pooled")
    assert pooled["selection"]["law_shear_modes"] == ["lees_edwards", "wall"]
    phi = fit.fit_phi_of_I(_two_modes(np.random.default_rng(38)), law_shear_mode="auto")
    assert phi["pooled"] == {"shear_modes": {"lees_edwards": 30},
                             "drag_models": {fit.DRAG_MODELS[("B", "lees_edwards")]: 30}}


def test_leave_one_out_p_values_are_the_refits_without_each_point():
    df = _floe_sets(np.random.default_rng(39), [0.01, -0.01, 0.0, 0.0], n=5)
    rec = fit.fit_mu_of_I(df, floe_set_offsets=True)["floe_sets_differ"]
    p = []
    for i in df.index:
        rest = df.drop(index=i)
        with_sets, common = fit.fit_mu_of_I(rest, floe_set_offsets=True), fit.fit_mu_of_I(rest)
        p.append(stats.chi2.sf(common["chi2"] - with_sets["chi2"], 3))
    assert rec["n_leave_one_out"] == 20
    assert_allclose(rec["p_value_leave_one_out"], [min(p), max(p)], rtol=1e-6)
    assert rec["robust"] == (max(p) < 0.05 if rec["differ"] else min(p) >= 0.05)


def test_the_reported_law_and_offsets_reproduce_the_fitted_chi2():
    df = _floe_sets(np.random.default_rng(42), [0.03, -0.01, -0.02, 0.0])
    res = fit.fit_mu_of_I(df, floe_set_offsets=True)
    off = fit.floe_sets(df).map({k: o["offset"] for k, o in res["floe_set_offsets"].items()})
    pred = rheologies.mu_of_I(df.inertial_number, *(res[k] for k in fit.MU_PARAMETERS)) + off
    assert np.sum(((df.mu - pred) / df.mu_se) ** 2) == pytest.approx(res["chi2"], rel=1e-9)
    t = res["floe_sets_differ"]
    assert t["F"] == pytest.approx((t["delta_chi2"] / 3) / (res["chi2"] / res["dof"]))


def test_a_failed_leave_one_out_refit_is_skipped_not_the_rest(monkeypatch):
    df = _floe_sets(np.random.default_rng(43), [0.01, -0.01, 0.0, 0.0], n=5)
    delta_chi2, calls = fit._delta_chi2, []

    def first_fails(*args):
        calls.append(1)
        if len(calls) == 1:
            raise RuntimeError("no convergence")
        return delta_chi2(*args)
    monkeypatch.setattr(fit, "_delta_chi2", first_fails)
    assert fit.fit_mu_of_I(df, floe_set_offsets=True)["floe_sets_differ"]["n_leave_one_out"] == 20 - 1


def test_compare_modes_takes_the_first_two_modes_by_name_and_the_whole_overlap():
    a = {**_law(), "covariance": np.diag([1e-4] * 3).tolist()}
    b = {**a, "mu_inf": 0.8}  # apart most at the top of the overlap
    c = {**a, "mu_0": 0.2}
    out = fit.compare_modes({"wall": a, "lees_edwards": b, "z_mode": c})
    assert out["modes"] == ["lees_edwards", "wall"]
    grid = np.logspace(np.log10(0.1), np.log10(2.0), 50)
    diff = rheologies.mu_of_I(grid, 0.25, 0.8, 0.5) - rheologies.mu_of_I(grid, 0.25, 0.75, 0.5)
    assert out["max_abs_difference"] == pytest.approx(np.abs(diff).max(), rel=1e-12)


def test_compare_rows_between_two_and_three_se_is_off_the_law():
    out = fit.compare_rows(_law(), pd.DataFrame({"inertial_number": [0.5], "mu": [0.5 + 2.5 * 0.25], "mu_se": [0.25]}))
    assert out["max_abs_z"] == pytest.approx(2.5) and out["on_the_law"] is False


def test_phi_fits_carry_no_floe_set_offsets_and_an_untouched_parameter_has_no_finite_se():
    phi = fit.fit_phi_of_I(_floe_sets(np.random.default_rng(44), [0.0] * 4))
    assert "floe_set_offsets" not in phi["linear"] and "floe_set_offsets" not in phi["tanh"]
    df = _synthetic(np.random.default_rng(45))
    res = fit._fit(lambda I, a, b: a + 0.0 * b * I, ["a", "b"], df, "mu", [0.3, 1.0], ([-1.0, -1.0], [1.0, 10.0]), 1e-3)
    flat = [v for row in res["covariance"] for v in row]
    assert all(isinstance(v, float) for v in flat) and np.isnan(flat).any()  # JSON-safe NaN, never None
    assert "b has no finite standard error" in res["problems"]
