"""The figure set of spec section 7, one set per forcing version (matplotlib, PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from . import fit, rheologies  # noqa: E402


def _save(fig, path):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(path).with_name(f".{Path(path).name}.tmp.png")
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    tmp.replace(path)


MODE_MARKERS = {"wall": "o", "lees_edwards": "s"}


def _markers(ax, df, x, y, label_by="beta", xerr=None, yerr=None):
    """Dense points filled, quasi-static points hollow; one colour per ``label_by`` value and,
    when a table holds both shear modes, one marker per mode (circles wall, squares Lees-Edwards)."""
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(df[label_by].nunique(), 1)))
    modes = df.shear_mode if "shear_mode" in df else pd.Series("wall", index=df.index)
    several = modes.nunique() > 1
    for c, (val, d) in zip(colours, df.groupby(label_by)):
        for (mode, qs), dd in d.groupby([modes.loc[d.index], d.quasi_static.astype(bool)]):
            ax.errorbar(dd[x], dd[y], xerr=None if xerr is None else dd[xerr], yerr=None if yerr is None else dd[yerr],
                        fmt=MODE_MARKERS.get(mode, "o"), ms=5, mfc="none" if qs else c, mec=c, ecolor=c,
                        alpha=0.85, lw=0.8,
                        label=f"{label_by} = {val:g}" + (f", {mode}" if several else "")
                        + (" (quasi-static)" if qs else ""))


def _against_I(df: pd.DataFrame, y: str):
    """Figure with the points of ``y`` against I > 0 and a log grid of I spanning them."""
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    d = df[df.inertial_number > 0]
    _markers(ax, d, "inertial_number", y, yerr=f"{y}_se")
    grid = None
    if len(d):
        grid = np.logspace(np.log10(d.inertial_number.min()) - 0.3, np.log10(d.inertial_number.max()) + 0.3, 200)
    ax.set_xscale("log")
    ax.set_xlabel("inertial number $I$")
    return fig, ax, d, grid


def mu_of_I(df: pd.DataFrame, fit_result: dict, path, version: str) -> None:
    fig, ax, d, grid = _against_I(df, "mu")
    if grid is not None:
        if fit_result.get("status", "").startswith("ok"):
            args = [fit_result[k] for k in ("mu_0", "mu_inf", "I_0")]
            lo, hi = fit.confidence_band(rheologies.mu_of_I, fit_result, grid)
            ax.fill_between(grid, lo, hi, color="0.6", alpha=0.35, label="95 % band")
            ax.plot(grid, rheologies.mu_of_I(grid, *args), "k-",
                    label=r"$\mu(I)$: $\mu_0$=%.3f, $\mu_\infty$=%.3f, $I_0$=%.2g" % tuple(args))
        ax.axhline(rheologies.hibler_vp_mu(2.0), color="tab:red", ls="--", label="Hibler VP, e = 2")
        ax.axhline(rheologies.COLLISIONAL_MU_VPRIME_EQ_GDOT_D, color="tab:blue", ls=":",
                   label=r"collisional (SHL87), $v'/d=\dot\gamma$")
        coll = rheologies.collisional_mu(d.gamma_dot_per_s, d.inertial_length_m, d.v_fluct_rms_m_s)
        ax.plot(d.inertial_number, coll, "x", color="tab:blue", ms=4, label="collisional (SHL87), measured $v'$")
    ax.set_ylabel(r"$\mu = \tau^c / p^c$")
    ax.set_title(f"version {version}")
    ax.set_ylim(bottom=min(0.0, float(np.nanmin(d.mu)) - 0.05) if len(d) else 0.0, top=1.6)
    ax.legend(fontsize=7, loc="upper left")
    _save(fig, path)


def phi_of_I(df: pd.DataFrame, fits: dict, path, version: str) -> None:
    fig, ax, d, grid = _against_I(df, "phi")
    if grid is not None:
        for key, model, style in (("linear", rheologies.phi_linear, "k-"), ("tanh", rheologies.phi_tanh, "k--")):
            res = fits.get(key, {})
            if res.get("status", "").startswith("ok"):
                p = [res[k] for k in res["parameters"]]
                lo, hi = fit.confidence_band(model, res, grid)
                ax.fill_between(grid, lo, hi, color="0.6", alpha=0.25)
                ax.plot(grid, model(grid, *p), style, label=res["model"])
    ax.set_ylabel(r"concentration $\phi$ (sheared region)")
    ax.set_title(f"version {version}")
    ax.legend(fontsize=7)
    _save(fig, path)


def tau_vs_gamma_dot(df: pd.DataFrame, path, version: str) -> None:
    pressures = sorted(df.pressure_target_Pa.unique())
    fig, axes = plt.subplots(1, len(pressures), figsize=(4.8 * len(pressures), 4.2), squeeze=False)
    for ax, p in zip(axes[0], pressures):
        d = df[df.pressure_target_Pa == p]
        _markers(ax, d, "gamma_dot_per_s", "tau_c_Pa", xerr="gamma_dot_se", yerr="tau_c_se")
        ax.set_xscale("symlog", linthresh=max(1e-6, float(np.nanmedian(np.abs(d.gamma_dot_per_s))) / 10))
        ax.set_xlabel(r"$\dot\gamma$ [s$^{-1}$]")
        ax.set_ylabel(r"$\tau^c$ [Pa]")
        ax.set_title(f"version {version}, p = {p:g} Pa (hollow: quasi-static)")
        ax.legend(fontsize=7)
    _save(fig, path)


def gamma_dot_vs_fsd(df: pd.DataFrame, path, version: str) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.0))
    # Colour by the forcing step: theta (wall mode) or the target I (lees_edwards).
    by_theta = df.theta_deg.notna().any()
    colour = df.theta_deg if by_theta else np.log10(df.inertial_number_target)
    for ax, x, label in ((axes[0], "inertial_length_m", "$d_a$ [m]"), (axes[1], "alpha", r"$\alpha$")):
        sc = ax.scatter(df[x], df.gamma_dot_per_s, c=colour, cmap="plasma", s=18)
        ax.set_xlabel(label)
        ax.set_ylabel(r"$\dot\gamma$ [s$^{-1}$]")
        ax.set_yscale("symlog", linthresh=1e-5)
    fig.colorbar(sc, ax=axes, label=r"$\theta$ [deg]" if by_theta else r"$\log_{10} I_{target}$")
    fig.suptitle(f"shear rate against floe size distribution, version {version}")
    _save(fig, path)


def velocity_profiles(profiles: pd.DataFrame, path, version: str) -> None:
    """Mean u1(x2) per beta for each theta (wall mode) or imposed rate (lees_edwards),
    and var(u2)/var(u1) where the reduction measured it (wall mode)."""
    betas = sorted(profiles.beta.unique())
    key = "theta_deg" if profiles.theta_deg.notna().any() else "gamma_dot_per_s"
    label = {"theta_deg": r"$\theta$={:g}$^\circ$", "gamma_dot_per_s": r"$\dot\gamma$={:.2g} s$^{{-1}}$"}[key]
    has_var = "var_u1_m2_s2" in profiles and profiles.var_u1_m2_s2.notna().any()
    fig, axes = plt.subplots(2 if has_var else 1, len(betas), figsize=(4.2 * len(betas), 7.0 if has_var else 3.8),
                             squeeze=False)
    for j, beta in enumerate(betas):
        d = profiles[profiles.beta == beta]
        steps = sorted(d[key].unique())
        colours = plt.cm.plasma(np.linspace(0, 0.9, len(steps)))
        for c, step in zip(colours, steps):
            dd = d[d[key] == step].groupby("x2_over_H", as_index=False).mean(numeric_only=True)
            axes[0, j].plot(dd.u1_m_s, dd.x2_over_H, "-", color=c, label=label.format(step))
            if has_var:
                with np.errstate(divide="ignore", invalid="ignore"):
                    axes[1, j].plot(dd.var_u2_m2_s2 / dd.var_u1_m2_s2, dd.x2_over_H, "-", color=c)
        axes[0, j].set_title(rf"$\beta$ = {beta:g} m, version {version}")
        axes[0, j].set_xlabel(r"$\langle u_1 \rangle$ [m s$^{-1}$]")
        if has_var:
            axes[1, j].set_xlabel(r"var($u_2$) / var($u_1$)")
            axes[1, j].set_xscale("log")
        for ax in axes[:, j]:
            ax.set_ylabel(r"$x_2 / H$")
    axes[0, 0].legend(fontsize=6, ncol=2)
    _save(fig, path)
