"""The notebooks' figures and tables (floerheo.postproc) checked on what they draw: a fit curve in
its points' colour, the windows shaded at the results API's window times, the window means
taken from the table row of that window, both shear modes, the rows left off the log axis counted.
The sweep's fits are real: synthetic rows on a known mu(I) law fitted by the workflow's fit stage."""

import matplotlib

matplotlib.use("Agg")  # the tests draw without a display

import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from numpy.testing import assert_allclose  # noqa: E402

from floerheo import figures, fit, postproc, results, rheologies, stages  # noqa: E402

from .conftest import REPO  # noqa: E402

DATA = REPO / "tests" / "data"
MU = {"mu_0": 0.3, "mu_inf": 0.8, "I_0": 0.05}
H_M, RHO = 1.0, 900.0


def _rows(rng, version, mode, n=24):
    I = np.logspace(-4, 0, n)
    return pd.DataFrame({
        "shear_mode": mode, "version": version, "alpha": 1.5, "beta": 10.0, "pressure_target_Pa": 6000.0,
        "theta_index": np.arange(n), "inertial_number": I,
        "mu": rheologies.mu_of_I(I, *MU.values()) + rng.normal(0, 0.01, n), "mu_se": 0.01,
        "phi": rheologies.phi_tanh(I, 0.86, 0.08, 3.0) + rng.normal(0, 0.002, n), "phi_se": 0.002,
        "usable": True, "unusable_reason": "", "steady": True, "quasi_static": False})


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Two versions, both shear modes, with an unusable, a quasi-static, a not steady row and
    three rows at I <= 0; each version's fits written by floerheo.stages.fits and read back."""
    rng = np.random.default_rng(14)
    parts = [_rows(rng, v, m) for v in ("A", "B") for m in ("wall", "lees_edwards")]
    odd = _rows(rng, "B", "wall", n=6).assign(theta_index=np.arange(100, 106))
    odd.loc[0, ["usable", "unusable_reason"]] = [False, "pressure not held"]
    odd.loc[1, "quasi_static"] = True
    odd.loc[2, "steady"] = False
    odd.loc[3:5, "inertial_number"] = [0.0, -1e-3, 0.0]
    df = pd.concat(parts + [odd], ignore_index=True)
    folder = tmp_path_factory.mktemp("sweep")
    df.to_csv(folder / "rheology.csv", index=False)
    cfg = {"fit": {"include_unsteady": False, "include_quasi_static": False, "min_p_value": fit.MIN_P_VALUE,
                   "law_shear_mode": "auto", "floe_set_offsets": True}}
    fits = {}
    for v in ("A", "B"):
        stages.fits(cfg, folder / "rheology.csv", v, folder / f"mu_{v}.json", folder / f"phi_{v}.json")
        fits[v] = {"mu": results.read_fit(folder / f"mu_{v}.json"), "phi": results.read_fit(folder / f"phi_{v}.json")}
    return df, fits


def _by_gid(fig, prefix):
    return [a for ax in fig.axes for a in ax.get_children() if (a.get_gid() or "").startswith(prefix)]


def _rgb(c):
    return mcolors.to_rgb(c)


def test_the_sweep_fits_are_real(sweep):
    _, fits = sweep
    for v in ("A", "B"):
        assert fits[v]["mu"]["status"] == "ok"
        assert_allclose([fits[v]["mu"][n] for n in MU], list(MU.values()), rtol=0.2)


def test_sweep_fit_curves_in_their_points_colour(sweep):
    df, fits = sweep
    fig = postproc.sweep_figure(df, fits, "synthetic")
    colours = set()
    for v in ("A", "B"):
        for relation in ("mu", "phi tanh", "phi linear"):
            (curve,) = _by_gid(fig, f"fit {v} {relation}")
            y = relation.split()[0]
            points = [p for p in _by_gid(fig, f"points {v} {y} ") if " unusable " not in p.get_gid()]
            assert points and all(_rgb(p.get_markeredgecolor()) == _rgb(curve.get_color()) for p in points), relation
            colours.add(_rgb(curve.get_color()))
        # The mu curve is the fit's own law over the I range of its points.
        (curve,) = _by_gid(fig, f"fit {v} mu")
        x, y = curve.get_data()
        assert_allclose([x[0], x[-1]], fits[v]["mu"]["I_range_used"], rtol=1e-12)
        assert_allclose(y, rheologies.mu_of_I(x, *[fits[v]["mu"][n] for n in postproc.MU_PARAMETERS]), rtol=1e-12)
        assert _by_gid(fig, f"band fit {v} mu")  # ok: drawn with its band
    assert len(colours) == 2  # one colour per version
    (grey,) = _by_gid(fig, "points B mu unusable")
    assert _rgb(grey.get_markeredgecolor()) == _rgb(figures.UNUSABLE_GREY)
    plt.close(fig)


def test_sweep_draws_both_modes_and_counts_the_rows_it_leaves_off(sweep):
    df, fits = sweep
    fig = postproc.sweep_figure(df, fits)
    for v in ("A", "B"):
        for mode in ("wall", "lees_edwards"):
            (steady,) = _by_gid(fig, f"points {v} mu steady {mode}")
            assert steady.get_marker() == figures.MODE_MARKERS[mode]
    drawn = sum(len(p.get_xdata()) for p in _by_gid(fig, "points ") if " mu " in p.get_gid())
    assert drawn == (df.inertial_number > 0).sum() == len(df) - 3
    (note,) = [t for t in fig.texts if t.get_gid() == "not drawn"]
    assert note.get_text() == "3 row(s) with I <= 0 not drawn (log axis)"
    plt.close(fig)


def test_a_fit_that_is_not_constrained_is_dashed_and_one_not_fitted_is_not_drawn(sweep):
    df, fits = sweep
    few = {v: {"mu": dict(f["mu"], status="not constrained: I_0"), "phi": f["phi"]} for v, f in fits.items()}
    few["A"]["mu"] = {"status": "not fitted: 1 selected points for 3 parameters", "n_points": 1,
                      "parameters": postproc.MU_PARAMETERS}
    fig = postproc.sweep_figure(df, few)
    assert not _by_gid(fig, "fit A mu")
    (dashed,) = _by_gid(fig, "fit B mu")
    assert dashed.get_linestyle() == "--" and not _by_gid(fig, "band fit B mu")
    plt.close(fig)


# --- one run group: the runs of tests/data (written by LAMMPS) ----------------------------------

def _table(windows, **columns):
    """Table rows for the windows, in reverse order, with a distinct mean per window."""
    k = windows.window.to_numpy()[::-1]
    return pd.DataFrame({"theta_index": k, **{c: v * (1 + k) for c, v in columns.items()}})


@pytest.mark.parametrize("mode, means", [
    ("wall", {"v_top_mean": 0.01, "p_c_Pa": 5000.0, "tau_c_Pa": 300.0}),
    ("lees_edwards", {"L_x2_m": 80.0, "p_c_Pa": 2000.0, "tau_c_Pa": 700.0}),
])
def test_windows_shaded_at_their_times_with_the_table_mean_of_each(mode, means):
    run = results.Run.from_dir(DATA / mode, H_M, RHO)
    windows = postproc.window_table(run, _table(run.windows, **means))
    assert_allclose(windows.p_c_Pa, means["p_c_Pa"] * (1 + windows.window))  # matched by window, not by row
    fig = postproc.timeseries_figure(run, windows)
    assert len(fig.axes) == 3
    for w in run.windows.itertuples():
        spans = _by_gid(fig, f"window {w.window}")
        assert len(spans) == 3
        for span in spans:
            x = span.get_x(), span.get_x() + span.get_width()
            assert_allclose(x, (w.t_start_s, w.t_end_s), rtol=1e-12)
        for column, value in means.items():
            (mean,) = _by_gid(fig, f"mean {w.window} {column}")
            (segment,) = mean.get_segments()
            assert_allclose(segment, [[w.t_start_s, value * (1 + w.window)], [w.t_end_s, value * (1 + w.window)]])
    (series,) = _by_gid(fig, "series p_c_Pa")
    assert_allclose(series.get_ydata(), run.timeseries.p_c_Pa)
    plt.close(fig)


def test_window_table_refuses_rows_of_other_windows():
    run = results.Run.from_dir(DATA / "wall", H_M, RHO)
    with pytest.raises(results.ResultsError, match="windows .0, 1. but table rows of theta_index .0, 5."):
        postproc.window_table(run, pd.DataFrame({"theta_index": [0, 5]}))


def test_profiles_of_the_group_coloured_by_window():
    run = results.Run.from_dir(DATA / "wall", H_M, RHO)
    windows = postproc.window_table(run, _table(run.windows, p_c_Pa=1.0))
    group = pd.Series({"shear_mode": "wall", "alpha": 1.5, "beta": 10.0, "pressure_target_Pa": 6000.0, "version": "A"})
    prof = pd.DataFrame({**group, "theta_index": [0, 0, 1, 1], "x2_over_H": [0.25, 0.75] * 2,
                         "u1_m_s": [0.1, 0.2, 0.3, 0.4]})
    other = prof.assign(version="B", u1_m_s=9.0)
    fig = postproc.profiles_figure(pd.concat([prof, other]), group, windows)
    for k in (0, 1):
        (line,) = _by_gid(fig, f"profile {k}")
        assert_allclose(line.get_xdata(), prof.u1_m_s[prof.theta_index == k])
    plt.close(fig)


def test_snapshot_of_the_wall_run_and_none_for_lees_edwards():
    run = results.Run.from_dir(DATA / "wall", H_M, RHO)
    fig = postproc.snapshot_figure(run, 1)
    (floes,) = _by_gid(fig, "floes")
    assert_allclose(floes.get_array(), run.snapshot(1).speed_m_s)
    plt.close(fig)
    assert postproc.snapshot_figure(results.Run.from_dir(DATA / "lees_edwards", H_M, RHO), 0) is None


# --- a fit against typed-in coefficients ---------------------------------------------------------

def test_compare_draws_the_fit_in_its_points_colour_and_the_reference_law(sweep):
    df, fits = sweep
    reference = {"mu_0": 0.35, "mu_inf": 0.7, "I_0": 0.1}
    rows, fitted = df[df.version == "B"], fits["B"]["mu"]
    points = postproc.points_against(rows, fitted, reference)
    assert len(points) == fitted["n_points"]
    assert_allclose(points.residual, (points.mu - rheologies.mu_of_I(points.inertial_number, **reference)) / 0.01)
    side = postproc.side_by_side(fitted, reference)
    assert_allclose(side.difference_in_se["I_0"], (fitted["I_0"] - 0.1) / fitted["I_0_se"])
    fig = postproc.compare_figure(points, fitted, reference, "reference", "B", colour="tab:green")
    (dots,), (curve,), (ref,) = _by_gid(fig, "points"), _by_gid(fig, "fit"), _by_gid(fig, "reference")
    assert _rgb(dots.get_color()) == _rgb(curve.get_color()) == _rgb("tab:green")
    x, y = ref.get_data()
    assert_allclose(y, rheologies.mu_of_I(x, **reference))
    plt.close(fig)
