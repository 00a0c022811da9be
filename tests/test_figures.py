"""Figures draw what the table holds: every point in its state and floe set, fits only over
the I range of the points used and with their status, profiles one curve per run and step.
Checked by reading back the data of the drawn artists (found by their gid)."""

import matplotlib
import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import figures, fit, rheologies

FLOE_SETS = [(1.2, 20.0), (1.2, 30.0), (1.8, 20.0), (1.8, 30.0)]
THETAS = np.arange(0.0, 34.0, 3.0)
LE_TARGETS = [0.003, 0.01, 0.03, 0.1, 0.3, 1.0]


def _rows(mode, alpha, beta, rng):
    """Rows of one run group in the rheology.csv contract: creep below 21 deg, flowing on a
    mu(I) law above, the two largest theta not steady (wall); Lees-Edwards at target I."""
    d_a = 2 * beta * (3 - alpha) * 0.8
    if mode == "wall":
        theta = THETAS
        I = np.where(theta < 21, 1e-5 * (1 + theta), 0.02 * (theta - 18) / 3)
        extra = {"theta_deg": theta, "inertial_number_target": np.nan}
    else:
        I = np.array(LE_TARGETS) * (1 + 0.05 * rng.normal(size=len(LE_TARGETS)))
        extra = {"theta_deg": np.nan, "inertial_number_target": LE_TARGETS}
    n = len(I)
    rate = I / d_a * np.sqrt(6000 / 910)
    mu = rheologies.mu_of_I(I, 0.28, 0.6, 0.08) + rng.normal(0, 0.01, n)
    quasi = I < 1e-3
    steady = ~quasi
    if mode == "wall":
        steady[-2:] = False
        mu[-2:] -= 0.12  # accelerating: tau / (p tan theta) below 1
    df = pd.DataFrame({
        "shear_mode": mode, "version": "A", "alpha": alpha, "beta": beta, "pressure_target_Pa": 6000.0,
        "theta_index": np.arange(n), **extra,
        "inertial_number": I, "inertial_number_se": 0.03 * I, "mu": mu, "mu_se": np.where(quasi, 0.03, 0.012),
        "phi": 0.84 - 0.1 * I + rng.normal(0, 0.002, n), "phi_se": 0.002,
        "shear_rate_per_s": rate, "shear_rate_definition": "layer",
        "gamma_dot_layer_se": np.where(quasi, 3 * rate, 0.05 * rate),
        "gamma_dot_per_s": rate / 1.3, "gamma_dot_se": 0.05 * rate,
        "inertial_length_m": d_a, "inertial_length_definition": "truncated",
        "tau_c_Pa": mu * 6000, "tau_c_se": 6000 * np.where(quasi, 0.03, 0.012), "p_c_Pa": 6000.0,
        "v_fluct_rms_m_s": np.nan if mode == "lees_edwards" else 3 * rate * d_a,
        "quasi_static": quasi, "steady": steady, "usable": True, "unusable_reason": "",
    })
    return df


def _table(modes=("wall",), seed=0, unusable=True):
    rng = np.random.default_rng(seed)
    df = pd.concat([_rows(m, a, b, rng) for m in modes for a, b in FLOE_SETS], ignore_index=True)
    if unusable:  # one row whose pressure was not held, with a wild mu
        k = df.index[(df.shear_mode == modes[0]) & ~df.quasi_static][2]
        df.loc[k, ["usable", "unusable_reason", "mu"]] = [False, "pressure not held", -0.46]
    return df


def _profiles(modes=("wall",), n_bins=10):
    """Binned profiles whose bin centres x2/H differ slightly between floe sets (as they do):
    wall mode a shear band over a frozen bottom, Lees-Edwards a straight line."""
    out = []
    for mode in modes:
        for s, (a, b) in enumerate(FLOE_SETS):
            x2 = (np.arange(n_bins) + 0.5) / n_bins * (1 + 0.01 * s)
            for k in range(3):
                v = (k + 1) * 0.1 * (1 + 0.3 * s)
                u = v * np.clip((x2 - 0.1) / 0.8, 0, 1) ** (1 + 0.5 * k) if mode == "wall" else v * (x2 - 0.5)
                out.append(pd.DataFrame({
                    "shear_mode": mode, "alpha": a, "beta": b, "pressure_target_Pa": 6000.0, "version": "A",
                    "theta_index": k, "theta_deg": 3.0 * k if mode == "wall" else np.nan,
                    "gamma_dot_per_s": np.nan if mode == "wall" else 1e-3 * (k + 1) * (1 + s),
                    "x2_over_H": x2, "u1_m_s": u,
                    "var_u1_m2_s2": 1e-4 * (1 + 4 * x2) if mode == "wall" else np.nan,
                    "var_u2_m2_s2": 5e-5 * (1 + x2 * (k + 1)) if mode == "wall" else np.nan}))
    return pd.concat(out, ignore_index=True)


def _artists(fig, prefix):
    """{gid: artist} of every line and collection whose gid starts with ``prefix``."""
    out = {}
    for ax in fig.axes:
        for a in list(ax.lines) + list(ax.collections):
            if (a.get_gid() or "").startswith(prefix):
                out.setdefault(a.get_gid(), []).append(a)
    return out


def _xy(artist):
    if isinstance(artist, matplotlib.lines.Line2D):
        return np.asarray(artist.get_xdata(), float), np.asarray(artist.get_ydata(), float)
    off = np.asarray(artist.get_offsets(), float)
    return off[:, 0], off[:, 1]


def _fits(df):
    return fit.fit_mu_of_I(df), fit.fit_phi_of_I(df)


def test_mu_of_I_draws_every_row_in_its_state_and_floe_set(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    mu_fit, _ = _fits(df)
    fig = figures.mu_of_I(df, mu_fit, tmp_path / "mu_I.png", "A")
    state = figures.point_state(df)
    points = _artists(fig, "points|")
    drawn = 0
    for gid, (line,) in points.items():
        _, st, mode, a, b = gid.split("|")
        rows = df[(state == st) & (df.shear_mode == mode) & (df.alpha == float(a)) & (df.beta == float(b))]
        x, y = _xy(line)
        assert_allclose(np.sort(x), np.sort(rows.inertial_number))
        assert_allclose(y[np.argsort(x)], rows.mu.to_numpy()[np.argsort(rows.inertial_number.to_numpy())])
        # Shape: the shear mode; fill: the state; grey rings above the others: not usable.
        assert line.get_marker() == figures.MODE_MARKERS[mode]
        assert line.get_fillstyle() == figures.STATE_FILLS[st]
        assert (str(line.get_markerfacecolor()) == "none") == (st in ("quasi_static", "unusable"))
        grey = matplotlib.colors.same_color(line.get_markeredgecolor(), figures.UNUSABLE_GREY)
        assert grey == (st == "unusable")
        # (errorbar lifts its marker line 0.1 above the bars)
        assert line.get_zorder() > 4 if st == "unusable" else line.get_zorder() < 3
        drawn += len(x)
    assert drawn == len(df)
    # Floe sets of different alpha never share a colour, and none is a reference line's or the grey.
    steady = {gid: lines[0].get_markerfacecolor() for gid, lines in points.items() if "|steady|wall|" in gid}
    assert len({tuple(c) for c in steady.values()}) == len(FLOE_SETS)
    for c in steady.values():
        assert not any(matplotlib.colors.same_color(c, ref) for ref in ("tab:red", "tab:blue", figures.UNUSABLE_GREY))
    labels = _legend_labels(fig)
    assert "wall-driven, steady, flowing (11, fitted)" in labels and "Lees-Edwards, steady, flowing (24, fitted)" in labels
    assert "wall-driven, quasi-static (creep) (28)" in labels and "wall-driven, not steady (8)" in labels
    # The unusable row (mu = -0.46) lies below the axes: counted as not drawn, with its state.
    assert "not drawn: 1 of 72 rows (1 not usable): 1 outside the axes" in labels
    assert not any(t.startswith("wall-driven, not usable") for t in labels)


def _glyph(h):
    return (h.get_marker(), h.get_fillstyle(), matplotlib.colors.same_color(h.get_markeredgecolor(),
                                                                            figures.UNUSABLE_GREY))


def test_every_glyph_means_one_thing_and_is_in_the_legend(tmp_path):
    """Each marker drawn (shape, fill, grey or not) has exactly one legend entry; no two entries
    share a glyph; floe sets are colour swatches without a marker; unusable rows drawn on top."""
    df = _table(modes=("wall", "lees_edwards"))
    df.loc[df.index[(df.shear_mode == "lees_edwards")][3], ["usable", "unusable_reason"]] = [False, "pressure not held"]
    fig = figures.mu_of_I(df, fit.fit_mu_of_I(df), tmp_path / "mu_I.png", "A")
    handles = fig.axes[0].get_legend().legend_handles
    with_marker = [h for h in handles if h.get_marker() not in ("", "None", None, "d")]  # "d": SHL87
    glyphs = [_glyph(h) for h in with_marker]
    assert len(glyphs) == len(set(glyphs)), [h.get_label() for h in with_marker]
    (x0, x1), (y0, y1) = fig.axes[0].get_xlim(), fig.axes[0].get_ylim()
    seen = {_glyph(lines[0]) for lines in _artists(fig, "points|").values()
            if any(x0 <= x <= x1 and y0 <= y <= y1 for x, y in zip(*_xy(lines[0])))}
    assert seen == set(glyphs)
    swatches = [h for h in handles if "alpha" in h.get_label()]
    assert len(swatches) == len(FLOE_SETS) and all(h.get_marker() in ("", "None") for h in swatches)
    labels = _legend_labels(fig)
    assert "Lees-Edwards, not usable (1)" in labels and "not usable: pressure not held (1)" in labels


def test_mu_of_I_fit_curve_and_band_only_over_the_points_used(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    mu_fit, _ = _fits(df)
    assert mu_fit["status"] == "ok", mu_fit["status"]
    fig = figures.mu_of_I(df, mu_fit, tmp_path / "mu_I.png", "A")
    used, _ = fit.select_points(df)
    (curve,) = _artists(fig, "fit|")[next(iter(_artists(fig, "fit|")))]
    x, y = _xy(curve)
    assert_allclose([x.min(), x.max()], [used.inertial_number.min(), used.inertial_number.max()], rtol=1e-9)
    assert_allclose(y, rheologies.mu_of_I(x, mu_fit["mu_0"], mu_fit["mu_inf"], mu_fit["I_0"]))
    assert curve.get_linestyle() == "-"
    (band,) = next(iter(_artists(fig, "band|").values()))
    verts = np.concatenate([p.vertices for p in band.get_paths()])
    assert verts[:, 0].min() >= x.min() * (1 - 1e-9) and verts[:, 0].max() <= x.max() * (1 + 1e-9)
    lo, hi = fit.confidence_band(rheologies.mu_of_I, mu_fit, x)
    assert verts[:, 1].min() == pytest.approx(lo.min()) and verts[:, 1].max() == pytest.approx(hi.max())
    # The status is printed; the unusable row with mu = -0.46 does not set the y limits.
    (status,) = [t for t in fig.axes[0].texts if t.get_gid() == "status"]
    assert status.get_text().startswith("fit: ok [") and f"{mu_fit['n_points']} points" in status.get_text()
    # The law holds over the points' I range only, in the label and the status; each mode's own fit below.
    lo_I, hi_I = mu_fit["I_range_used"]
    assert curve.get_label().startswith(r"$\mu(I)$ on I = %.2g-%.2g only:" % (lo_I, hi_I))
    text = " ".join(status.get_text().split())
    assert f"holds for I in [{lo_I:.3g}, {hi_I:.3g}] only" in text
    assert text.count("per shear mode: ") == 1 and "Lees-Edwards: ok (mu_0 = " in text
    assert f"wall-driven: {mu_fit['by_mode']['wall']['status']} (11 points)" in text
    cmp = mu_fit["mode_comparison"]
    assert f"the modes' laws {'agree' if cmp['agree'] else 'differ'} on I = " in text
    usable = df[df.usable]
    ylo, yhi = fig.axes[0].get_ylim()
    assert ylo <= 0.0 and -0.2 < ylo and (usable.mu + usable.mu_se).max() <= yhi < 1.0


def test_mu_of_I_unconstrained_fit_is_dashed_without_band_and_says_why(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    used = fit.select_points(df)[0]
    narrow = df.drop(used.index[used.inertial_number > 0.015])  # too narrow in I for three parameters
    mu_fit = fit.fit_mu_of_I(narrow)
    assert mu_fit["status"].startswith("not constrained")
    fig = figures.mu_of_I(narrow, mu_fit, tmp_path / "mu_I.png", "B")
    assert not _artists(fig, "band|")
    (curve,) = next(iter(_artists(fig, "fit|").values()))
    assert curve.get_linestyle() == "--"
    x, _ = _xy(curve)
    assert_allclose([x.min(), x.max()], mu_fit["I_range_used"], rtol=1e-9)
    (status,) = [t for t in fig.axes[0].texts if t.get_gid() == "status"]
    assert "not constrained" in status.get_text()
    # Nothing drawn at all when the fit has no parameters.
    fig = figures.mu_of_I(df, {"status": "not fitted: 0 selected points for 3 parameters", "n_points": 0},
                          tmp_path / "mu_I2.png", "B")
    assert not _artists(fig, "fit|") and not _artists(fig, "band|")


def _legend_labels(fig):
    return [" ".join(t.get_text().split()) for t in fig.axes[0].get_legend().get_texts()]


def test_rows_off_the_log_axis_are_counted_not_drawn(tmp_path):
    """Rows with I <= 0 (a top body running backwards), no mu, or outside the axes are not seen:
    the legend's counts are those inside the axes, and one entry says how many were left out, of
    which states and why, in the same words in every figure."""
    df = _table(modes=("wall", "lees_edwards"))
    flowing = df.index[~df.quasi_static & df.steady & df.usable]
    df.loc[flowing[:2], "inertial_number"] = [0.0, -1e-4]
    df.loc[flowing[2], "mu"] = np.nan
    mu_fit, phi_fit = _fits(df)
    fig = figures.mu_of_I(df, mu_fit, tmp_path / "mu_I.png", "A")
    drawn = sum(len(_xy(line)[0]) for (line,) in _artists(fig, "points|").values())
    assert drawn == len(df) - 3
    labels = _legend_labels(fig)
    assert ("not drawn: 4 of 72 rows (3 steady, flowing, 1 not usable): 2 with I <= 0 (log axis), 1 with mu not "
            "finite, 1 outside the axes") in labels
    n_steady = int(((figures.point_state(df) == "steady") & (df.shear_mode == "wall")).sum())
    assert f"wall-driven, steady, flowing ({n_steady - 3}, fitted)" in labels
    # phi is finite in every row and the unusable row's phi inside the axes: only the two with I <= 0.
    fig = figures.phi_of_I(df, phi_fit, tmp_path / "phi_I.png", "A")
    assert "not drawn: 2 of 72 rows (2 steady, flowing): 2 with I <= 0 (log axis)" in _legend_labels(fig)
    # Nothing left out: no such entry.
    clean = _table(modes=("wall",), unusable=False)
    fig = figures.mu_of_I(clean, fit.fit_mu_of_I(clean), tmp_path / "mu_I2.png", "A")
    assert not any(t.startswith("not drawn") for t in _legend_labels(fig))


def test_collisional_constant_only_where_the_axes_reach_it(tmp_path):
    """mu = 1.48 (SHL87 at v'/d = gamma_dot) lies above the demo's mu ~0.3-0.6: neither drawn nor in
    the legend; where the points reach it, drawn inside the axes and named."""
    df = _table(modes=("wall", "lees_edwards"))
    fig = figures.mu_of_I(df, fit.fit_mu_of_I(df), tmp_path / "mu_I.png", "A")
    assert not _artists(fig, "collisional_constant")
    assert not any("v'/d" in t for t in _legend_labels(fig))
    assert fig.axes[0].get_ylim()[1] < rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D
    high = df.assign(mu=df.mu * 3.0)
    fig = figures.mu_of_I(high, fit.fit_mu_of_I(high), tmp_path / "mu_I2.png", "A")
    ((line,),) = _artists(fig, "collisional_constant").values()
    lo, hi = fig.axes[0].get_ylim()
    assert_allclose(_xy(line)[1], rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D)
    assert lo < rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D < hi
    assert any("v'/d" in t and "1.48" in t for t in _legend_labels(fig))


def test_fit_label_names_the_extrapolated_parameters(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    mu_fit = fit.fit_mu_of_I(df)
    assert mu_fit["status"] == "ok" and "mu_inf" in mu_fit["extrapolated"], mu_fit["extrapolated"]
    fig = figures.mu_of_I(df, mu_fit, tmp_path / "mu_I.png", "A")
    (curve,) = next(iter(_artists(fig, "fit|").values()))
    assert curve.get_label().endswith(f"95 % band (extrapolated: {', '.join(mu_fit['extrapolated'])})")
    # A fit that is not ok says which kind of failure in its label, before the extrapolated ones.
    poor = {**mu_fit, "status": "poor fit: reduced chi2 = 12 on 20 degrees of freedom (p = 2e-36 < 0.001)",
            "extrapolated": ["mu_inf"]}
    fig = figures.mu_of_I(df, poor, tmp_path / "mu_I2.png", "A")
    (curve,) = next(iter(_artists(fig, "fit|").values()))
    assert curve.get_label() == r"$\mu(I)$ fit (poor fit; extrapolated: mu_inf)" and curve.get_linestyle() == "--"


def test_phi_of_I_draws_both_fits_over_the_points_used(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    _, phi_fit = _fits(df)
    fig = figures.phi_of_I(df, phi_fit, tmp_path / "phi_I.png", "A")
    curves = _artists(fig, "fit|")
    assert len(curves) == 2
    used, _ = fit.select_points(df, "phi")
    for (line,) in curves.values():
        x, _ = _xy(line)
        assert_allclose([x.min(), x.max()], [used.inertial_number.min(), used.inertial_number.max()], rtol=1e-9)
    (status,) = [t for t in fig.axes[0].texts if t.get_gid() == "status"]
    assert status.get_text().count("points") == 2


def test_tau_vs_gamma_dot_log_axes_creep_without_error_bars(tmp_path):
    df = _table()
    df.loc[df.index[1], "shear_rate_per_s"] = -1e-6  # a creeping step running backwards
    fig = figures.tau_vs_gamma_dot(df, tmp_path / "tau.png", "A")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    state = figures.point_state(df)
    shown = (df.shear_rate_per_s > 0) & (df.tau_c_Pa > 0)
    n = 0
    for gid, (line,) in _artists(fig, "points|").items():
        _, st, mode, a, b = gid.split("|")
        rows = df[shown & (state == st) & (df.alpha == float(a)) & (df.beta == float(b))]
        x, y = _xy(line)
        assert_allclose(np.sort(x), np.sort(rows.shear_rate_per_s))
        assert_allclose(np.sort(y), np.sort(rows.tau_c_Pa))
        n += len(x)
    assert n == shown.sum()
    # Error bars only on flowing points: the bar segments' count equals the flowing usable rows (x and y bars).
    bars = sum(len(c.get_segments()) for c in ax.collections)
    flowing = (shown & state.isin(["steady", "unsteady"])).sum()
    assert bars == 2 * flowing
    # Left out as in every figure: by state and reason (the row running backwards creeps).
    labels = [" ".join(t.get_text().split()) for t in ax.get_legend().get_texts()]
    assert r"not drawn: 1 of 48 rows (1 quasi-static (creep)): 1 with $\dot\gamma$ <= 0 (log axis)" in labels
    # The x axis spans the flowing branch without creep error bars stretching it below zero.
    assert ax.get_xlim()[0] > 0


def test_gamma_dot_vs_fsd_marks_quasi_static_points_and_beta(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    fig = figures.gamma_dot_vs_fsd(df, tmp_path / "fsd.png", "A")
    wall = df[df.shear_mode == "wall"]
    state = figures.point_state(wall)
    ax = fig.axes[0]
    seen = 0
    markers = {}
    for coll in ax.collections:
        gid = coll.get_gid() or ""
        if not gid.startswith("points|"):
            continue
        _, st, beta = gid.split("|")
        rows = wall[(state == st) & (wall.beta == float(beta))]
        x, y = _xy(coll)
        assert_allclose(np.sort(x), np.sort(rows.inertial_length_m))
        assert_allclose(np.sort(y), np.sort(rows.shear_rate_per_s))
        face = coll.get_facecolors()
        assert (len(face) == 0) == (st in ("quasi_static", "unusable"))  # hollow creep, grey rings
        markers.setdefault(beta, set()).add(coll.get_paths()[0].vertices.tobytes())
        seen += len(x)
    assert seen == len(wall)  # Lees-Edwards rows (imposed rate) not drawn
    assert len(markers) == 2 and markers["20"].isdisjoint(markers["30"])  # one marker shape per beta
    labels = [" ".join(t.get_text().split()) for t in fig.axes[1].get_legend().get_texts()]
    assert r"$\beta$ = 20 m" in labels and "hollow: quasi-static (creep)" in labels
    assert "not drawn: 24 of 72 rows (24 steady, flowing): 24 Lees-Edwards (imposed rate)" in labels
    # Unusable rows: grey rings above the coloured points.
    (ring,) = [c for c in ax.collections if (c.get_gid() or "").startswith("points|unusable|")]
    assert ring.get_zorder() > max(c.get_zorder() for c in ax.collections if "|steady|" in (c.get_gid() or ""))
    assert matplotlib.colors.same_color(ring.get_edgecolors()[0], figures.UNUSABLE_GREY)


def test_velocity_profiles_one_curve_per_run_and_step_in_bin_order(tmp_path):
    """Bin centres differ between floe sets: each drawn curve is one run group's profile in
    bin order (x2/H increasing, no zig-zag between runs), never a mean pooled across sets."""
    prof = _profiles(modes=("wall", "lees_edwards"))
    fig = figures.velocity_profiles(prof, tmp_path / "profiles.png", "A")
    curves = _artists(fig, "profile|")
    assert len(curves) == 2 * len(FLOE_SETS) * 3
    for gid, lines in curves.items():
        _, mode, a, b, p, k = gid.split("|")
        rows = prof[(prof.shear_mode == mode) & (prof.alpha == float(a)) & (prof.beta == float(b))
                    & (prof.theta_index == int(k))]
        x, y = _xy(lines[0])
        assert_allclose(y, rows.x2_over_H)
        assert_allclose(x, rows.u1_m_s)
        assert np.all(np.diff(y) > 0)
        if mode == "wall":  # var(u2)/var(u1) panel
            assert len(lines) == 2
            assert_allclose(_xy(lines[1])[0], rows.var_u2_m2_s2 / rows.var_u1_m2_s2)
        else:
            assert len(lines) == 1
    # Sets of different alpha but equal beta share a panel, told apart by line style.
    styles = {gid.split("|")[2]: lines[0].get_linestyle() for gid, lines in curves.items()
              if gid.startswith("profile|wall|") and "|20|" in gid}
    assert len(set(styles.values())) == 2
    # With the steps table, each Lees-Edwards step is labelled by its target I.
    targets = pd.DataFrame({"shear_mode": "lees_edwards", "theta_index": [0, 1, 2],
                            "inertial_number_target": [0.05, 0.4, 2.0]})
    fig = figures.velocity_profiles(prof, tmp_path / "profiles.png", "A", targets)
    labels = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert {"target I = 0.05", "target I = 0.4", "target I = 2"} <= set(labels)


def test_gamma_dot_vs_fsd_of_a_lees_edwards_table_colours_by_target_I(tmp_path):
    le = _table(modes=("lees_edwards",), unusable=False)
    fig = figures.gamma_dot_vs_fsd(le, tmp_path / "fsd.png", "A")
    drawn = [c for c in fig.axes[0].collections if (c.get_gid() or "").startswith("points|")]
    assert sum(len(c.get_offsets()) for c in drawn) == len(le)
    assert fig.axes[-1].get_ylabel() == r"$\log_{10} I_{target}$" and "not shown" not in fig._suptitle.get_text()


def test_mu_of_I_says_which_rows_the_law_took_its_offsets_and_the_other_mode(tmp_path):
    df = _table(modes=("wall", "lees_edwards"))
    mu_fit = fit.fit_mu_of_I(df, law_shear_mode="auto", floe_set_offsets=True)
    fig = figures.mu_of_I(df, mu_fit, tmp_path / "mu_I.png", "A")
    (status,) = [t for t in fig.axes[0].texts if t.get_gid() == "status"]
    text = " ".join(status.get_text().split())
    assert "law fitted to the Lees-Edwards rows (fit.law_shear_mode: auto)" in text
    values = [o["offset"] for o in mu_fit["floe_set_offsets"].values()]
    test = mu_fit["floe_sets_differ"]
    assert (f"floe-set offsets {min(values):+.3f} to {max(values):+.3f} (the sets "
            f"{'differ' if test['differ'] else 'do not differ'} beyond their errors: chi2 difference p = "
            f"{test['p_value']:.2g}, {'' if test['robust'] else 'not '}robust to leaving one point out)" in text)
    # Each floe set's law: the average set's plus its offset, in the set's colour.
    for (a, b), o in zip(FLOE_SETS, (mu_fit["floe_set_offsets"][f"alpha {a:g}, beta {b:g} m"] for a, b in FLOE_SETS)):
        ((line,),) = _artists(fig, f"floe_set_law|{a:g}|{b:g}").values()
        x, y = _xy(line)
        assert_allclose(y, rheologies.mu_of_I(x, *(mu_fit[k] for k in fit.MU_PARAMETERS)) + o["offset"])
    n_le = int(((figures.point_state(df) == "steady") & (df.shear_mode == "lees_edwards")).sum())
    assert f"Lees-Edwards, steady, flowing ({n_le}, fitted)" in _legend_labels(fig)
    wall = mu_fit["other_modes"]["wall"]
    n_wall = int(((figures.point_state(df) == "steady") & (df.shear_mode == "wall")).sum())
    assert f"wall-driven, steady, flowing ({n_wall}, not in the fit (other shear mode))" in _legend_labels(fig)
    assert f"wall-driven rows against the law: {wall['n_points']}, largest |z| {wall['max_abs_z']:.2g}" in text
    # The curve is the law fitted to the Lees-Edwards rows only.
    (curve,) = _artists(fig, "fit|")[next(iter(_artists(fig, "fit|")))]
    x, _ = _xy(curve)
    used = fit.points_used(df, mu_fit)
    assert set(used.shear_mode) == {"lees_edwards"}
    assert_allclose([x.min(), x.max()], [used.inertial_number.min(), used.inertial_number.max()], rtol=1e-9)
