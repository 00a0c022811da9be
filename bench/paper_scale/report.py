"""README.md, the fits and the published figure set of bench/paper_scale from the run groups
finished so far (results/*/.../run.json with their reduced tables; run.py makes them).

The fits and figures are the workflow's own (floerheo.fit with the config's fit section,
floerheo.figures), on the rows of the finished groups only: the README says which groups are in
and which are still to run, with the plan's cost of those.

    .venv/bin/python bench/paper_scale/report.py
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import levels  # noqa: E402
from common import markdown_table, write_markdown  # noqa: E402
from run import CONFIG, RECORD, RESULTS, done, group_path, planned  # noqa: E402

from floerheo import config, fit, measures, results, stages  # noqa: E402

FIGURES = HERE / "figures"
MEASURES = HERE / "measures"  # the tables of the measured quantities (CSV), one per quantity
# The fixed shear stress ratio tau^c / p at which gamma_dot is compared across floe sets, and the
# fixed gamma_dot at which tau^c is: within what the finished flowing rows reach (1e-6 - 3e-5 1/s).
STRESS_RATIO = 0.4
RATE_PER_S = 3e-6
# floerheo.stages.plot's outputs and the file name of each here.
FIGURE_SET = {"mu_I": "mu_I", "phi_I": "phi_I", "tau": "tau_vs_gamma_dot", "profiles": "velocity_profiles",
              "fsd": "gamma_dot_vs_fsd"}


def load() -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Run records, rows and profiles of every finished group."""
    records = [json.loads(p.read_text()) for p in sorted(RESULTS.glob(f"**/{RECORD}"))]
    folders = [p.parent for p in sorted(RESULTS.glob(f"**/{RECORD}"))]
    rows = pd.concat([pd.read_csv(f / "steps.csv") for f in folders], ignore_index=True) if folders else pd.DataFrame()
    profiles = (pd.concat([pd.read_csv(f / "profiles.csv") for f in folders], ignore_index=True)
                if folders else pd.DataFrame())
    return pd.DataFrame(records), rows, profiles


def fits(cfg: dict, rows: pd.DataFrame) -> dict:
    """Each version's fits as the workflow makes them (floerheo.stages.fit_version), kept in fits/."""
    out = {}
    (HERE / "fits").mkdir(exist_ok=True)
    for v in sorted(rows.version.unique()):
        mu, phi = stages.fit_version(cfg, rows[rows.version == v], v)
        out[v] = {"mu": mu, "phi": phi}
        for name, res in out[v].items():
            (HERE / "fits" / f"{name}_I_fit_version_{v}.json").write_text(json.dumps(res, indent=2) + "\n")
    return out


def draw(rows: pd.DataFrame, profiles: pd.DataFrame, fitted: dict) -> None:
    """The workflow's figure set of each version (floerheo.stages.plot)."""
    FIGURES.mkdir(exist_ok=True)
    for v, res in fitted.items():
        tables = results.VersionResults(v, rows[rows.version == v], profiles[profiles.version == v], res["mu"],
                                        res["phi"])
        stages.plot(tables, {key: FIGURES / f"{name}_version_{v}.png" for key, name in FIGURE_SET.items()})


def _path(r) -> str:
    return group_path(r.alpha, r.beta_m, r.pressure_Pa, r.version)


def group_table(records: pd.DataFrame, rows: pd.DataFrame, planned_h: pd.Series) -> list[str]:
    """A row per finished group; planned: `floerheo plan` as it is now (``planned_h``, by record)."""
    out = ["| alpha | beta [m] | p [Pa] | version | floes | theta steps | steady, flowing, usable | quasi-static | "
           "not usable | shear CPU s | planned core-h | measured / planned |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for i, r in records.sort_values(["alpha", "beta_m", "pressure_Pa", "version"]).iterrows():
        d = rows[(rows.alpha == r.alpha) & (rows.beta == r.beta_m) & (rows.pressure_target_Pa == r.pressure_Pa)
                 & (rows.version == r.version)]
        flowing = int((d.usable & d.steady & ~d.quasi_static).sum())
        out.append(f"| {r.alpha:g} | {r.beta_m:g} | {r.pressure_Pa:g} | {r.version} | {r.n_floes} | {len(d)} | "
                   f"{flowing} | {int(d.quasi_static.sum())} | {int((~d.usable).sum())} | {r.shear_cpu_s:.0f} | "
                   f"{planned_h[i]:.3f} | {r.shear_cpu_s / 3600 / planned_h[i]:.2f} |")
    return out


def fit_lines(fitted: dict) -> list[str]:
    out = []
    for v, res in fitted.items():
        mu = res["mu"]
        law = ", ".join(f"{k} = {mu[k]:.3g} +- {mu[k + '_se']:.2g}" for k in fit.MU_PARAMETERS if k in mu)
        out.append(f"- version {v}, mu(I): **{mu['status']}** ({mu['n_points']} points"
                   + (f", I = {mu['I_range_used'][0]:.3g}-{mu['I_range_used'][1]:.3g}; {law}" if law else "") + ")")
        for form in ("linear", "tanh"):
            out.append(f"- version {v}, phi(I) {form}: {res['phi'][form]['status']}")
    return out


def _table(frame: pd.DataFrame, columns: dict, name: str) -> list[str]:
    """``frame`` as a markdown table of ``columns`` (column -> header), written to measures/<name>.csv."""
    MEASURES.mkdir(exist_ok=True)
    frame.to_csv(MEASURES / f"{name}.csv", index=False, float_format="%.6g")
    return markdown_table(frame, columns, exact=KEY, missing="-") + ["", f"Table: `measures/{name}.csv`.", ""]


KEY = {"alpha": "alpha", "beta": "beta [m]", "pressure_target_Pa": "p [Pa]", "version": "version"}


def measure_lines(rows: pd.DataFrame, profiles: pd.DataFrame, fitted: dict | None, prefix: str = "") -> list[str]:
    """What the published study set out to measure (floerheo.measures), one table per quantity (each
    in measures/<prefix><name>.csv); the points outside the mu(I) band of the ``fitted`` laws."""
    out = []
    onset = measures.flow_onset(rows)
    out += ["**The theta at which each floe set starts to flow** (first flowing step; the step from which every "
            "later one flows; '-': none up to the last step; theta = 0, where nothing shears the cell, left out):", ""]
    out += _table(onset, {**KEY, "first_flowing_deg": "first flowing [deg]", "flowing_from_deg": "flowing from [deg]",
                          "n_flowing": "flowing steps", "n_steps": "steps"}, prefix + "flow_onset")
    at_stress = measures.rate_at_stress(rows, STRESS_RATIO)
    out += [f"**gamma_dot at a fixed shear stress** tau^c = {STRESS_RATIO:g} p (linear in tau^c between the two "
            "theta steps that bracket it):", ""]
    out += _table(at_stress, {**KEY, "tau_c_Pa": "tau^c [Pa]", "theta_deg": "theta [deg]",
                              "gamma_dot_per_s": "gamma_dot [1/s]", "status": "status"}, prefix + "rate_at_stress")
    at_rate = measures.stress_at_rate(rows, RATE_PER_S)
    extremes = rows.groupby("alpha").beta.agg(["min", "max"])
    ends = at_rate[[b in (extremes.loc[a, "min"], extremes.loc[a, "max"]) for a, b in zip(at_rate.alpha, at_rate.beta)]]
    out += [f"**tau^c at a fixed gamma_dot** = {RATE_PER_S:g} 1/s, smallest and largest beta of each alpha "
            "(linear in log gamma_dot between the flowing rows that bracket it):", ""]
    out += _table(ends, {**KEY, "n_flowing": "flowing rows", "tau_c_Pa": "tau^c [Pa]", "status": "status"},
                  prefix + "stress_at_rate")
    shape = measures.profile_shape(profiles, rows)
    flowing = shape[~shape.quasi_static & (shape.theta_deg > 0)]
    per_beta = (flowing.groupby(["alpha", "beta", "pressure_target_Pa", "version"])
                .agg(n_steps=("var_ratio", "size"), var_ratio=("var_ratio", "mean"),
                     band_width_over_H=("band_width_over_H", "mean"), band_width_over_d_a=("band_width_over_d_a", "mean"))
                .reset_index())
    out += ["**var(u2)/var(u1) and the shear-band width per beta**, means over the flowing theta steps (the ratio "
            f"in the layer's interior, {measures.INTERIOR[0]:g} < x2/H < {measures.INTERIOR[1]:g}; the width: "
            "where u1 rises from 10 % to 90 % of its rise across the layer; a profile of a quasi-static step is "
            "noise and is left out, as is theta = 0; groups with no flowing step are not listed):", ""]
    out += _table(per_beta, {**KEY, "n_steps": "flowing steps", "var_ratio": "var(u2)/var(u1)",
                             "band_width_over_H": "band width / H", "band_width_over_d_a": "band width / d_a"},
                  prefix + "profile_shape")
    shape.to_csv(MEASURES / f"{prefix}profile_shape_by_step.csv", index=False, float_format="%.6g")
    out += [f"Every theta step: `measures/{prefix}profile_shape_by_step.csv`.", ""]
    out += ["**The range of gamma_dot and I reached, A against B** (flowing usable rows; steady ones beside):", ""]
    out += _table(measures.reached(rows), {"version": "version", "n_flowing": "flowing", "n_steady": "steady",
                                           "gamma_dot_min_per_s": "gamma_dot min [1/s]",
                                           "gamma_dot_max_per_s": "max", "I_min": "I min", "I_max": "I max",
                                           "steady_I_min": "steady I min", "steady_I_max": "steady I max"}, prefix + "reached")
    if fitted is not None:
        out += ["**Points outside the mu(I) band** (the fit's 95 % band at each point's I, with its floe set's "
                "offset):", ""]
    for v, res in (fitted or {}).items():
        band = measures.outside_band(rows[rows.version == v], res["mu"])
        if band.empty:
            out += [f"- version {v}: no mu(I) law ({res['mu']['status']}): no band to fall outside.", ""]
            continue
        out += [f"- version {v} (law: {res['mu']['status']}):", ""]
        out += _table(band, {"floe_set": "floe set", "n_points": "points", "n_outside": "outside"}, f"outside_band_{v}")
    out += ["**Which length collapses the floe sets' mu(I) onto one curve**: one law without floe-set offsets fitted "
            "to the same steady points with I from each length; the smaller the scatter about it (reduced chi2, rms "
            "of (mu - law) / mu_se), the better the collapse." + _branch_length_note(rows), ""]
    for v in sorted(rows.version.unique()):
        out += [f"Version {v}:", ""]
        out += _table(measures.length_collapse(rows[rows.version == v]),
                      {"length": "length in I", "n_points": "points", "n_floe_sets": "floe sets",
                       "reduced_chi2": "reduced chi2", "rms_z": "rms z", "status": "law"}, f"{prefix}length_collapse_{v}")
    return out


def _branch_length_note(rows: pd.DataFrame) -> str:
    """Which groups' rows have the mean branch length of contacts (the wall cell sums it since
    compute floe/contact_sums; groups run before lack it)."""
    if "inertial_number_branch" in rows and rows["inertial_number_branch"].notna().all():
        return ""
    groups = rows.groupby(["alpha", "beta", "pressure_target_Pa", "version"])
    with_branch = (sum(bool(g["inertial_number_branch"].notna().any()) for _, g in groups)
                   if "inertial_number_branch" in rows else 0)
    if with_branch == 0:
        return (" The mean branch length of contacts is not among them: these groups ran before the wall cell "
                "summed it (compute floe/contact_sums, values 9-10); a rerun of the groups adds it.")
    return (f" The mean branch length of contacts is in the rows of {with_branch} of {groups.ngroups} groups: the "
            "others ran before the wall cell summed it (compute floe/contact_sums, values 9-10), and a rerun of "
            "them adds it; its row below uses only the groups that have it.")


DEMO = HERE.parent / "plan" / "results" / "default"  # the demo's own groups (bench/plan/measure.py)


def _flow_summary(rows: pd.DataFrame) -> str:
    """Where the wall groups of ``rows`` start to flow and the I their flowing rows reach, in words."""
    onset = measures.flow_onset(rows)
    reach = measures.reached(rows)
    flows = onset.dropna(subset=["first_flowing_deg"])
    return (f"{len(flows)} of {len(onset)} groups flow at some step up to {onset.theta_max_deg.max():g} deg"
            + (f", first at {flows.first_flowing_deg.min():g}-{flows.first_flowing_deg.max():g} deg" if len(flows) else "")
            + (f"; their flowing rows reach I = {reach.I_min.min():.2g}-{reach.I_max.max():.2g}" if len(reach) else ""))


def demo_lines(paper_rows: pd.DataFrame) -> list[str]:
    """The same quantities at the demo's scale (config/config.yaml's floe sets, level and theta steps)."""
    folders = [p.parent for p in sorted(DEMO.glob(f"**/{RECORD}"))]
    if not folders:
        return []
    rows = pd.concat([pd.read_csv(f / "steps.csv") for f in folders], ignore_index=True)
    profiles = pd.concat([pd.read_csv(f / "profiles.csv") for f in folders], ignore_index=True)
    rec = json.loads((folders[0] / RECORD).read_text())
    return (["## The same at the demo's scale", "",
             f"**What the reduced default changes.** At the published size {_flow_summary(paper_rows)}. At the "
             f"demo's scale {_flow_summary(rows)}. The demo's theta range (to 33 deg) goes beyond the published "
             "24 deg, where most of its flowing rows lie, and even at 21-24 deg its rows reach a higher I than "
             "any published-size row so far: a mu(I) law from the demo describes another range of I than the "
             "published sets reach.", "",
             f"The demo's wall groups (`config/config.yaml`: S_tot = 400^2 m^2, d_min = 6 m, d_max capped at 0.25 of "
             f"the box side; the `{rec['fidelity']}` level; theta 0-{rows.theta_deg.max():g} deg by "
             f"{np.diff(np.unique(rows.theta_deg))[0]:g}), version {', '.join(sorted(rows.version.unique()))}, "
             f"{rows.pressure_target_Pa.iloc[0]:g} Pa, {rows.n_floes.min()}-{rows.n_floes.max()} floes, as "
             "`bench/plan/measure.py` ran them (`bench/plan/results/default/`). Its floe sets (alpha 1.2, 1.8; beta "
             "20, 30 m) are not the published ones: compare the kind of answer, not set by set.", ""]
            + measure_lines(rows, profiles, None, prefix="demo_"))


LEES_EDWARDS_PLAN = HERE / "lees_edwards_plan.txt"  # floerheo plan of config_lees_edwards.yaml


def lees_edwards_lines() -> list[str]:
    """The Lees-Edwards groups on the same floe sets: what the plan says they cost (not run yet)."""
    text = LEES_EDWARDS_PLAN.read_text()
    total = re.search(r"^total: (\S+) core-hours, the longest run (\S+) h", text, re.MULTILINE)
    groups = [ln.split() for ln in text.splitlines() if ln.startswith("lees_edwards ")]
    return ["## Lees-Edwards on the same floe sets", "",
            f"Not run yet. `config_lees_edwards.yaml` (the 6 floe sets of the 6 kPa wall groups, versions A and B, "
            f"target I from 1e-3 to 0.3, the `standard` level) is planned at {total.group(1)} core-hours over "
            f"{len(groups)} groups, the longest {total.group(2)} h (`lees_edwards_plan.txt`, with its command): a "
            "rate-controlled window lasts a strain of 2 whatever the rate, so the cost grows as 1/I and the two "
            "slowest rates (1e-3, 3e-3) take most of it. The wall-against-Lees-Edwards comparison of the fits waits for these "
            "runs (a cluster's work; profiles/slurm).", ""]


def reference_lines(ref: pd.DataFrame) -> list[str]:
    """Each level's error against `paper` on the same floe sets (seeds), theta step by theta step."""
    from reference import LEVELS, SEEDS, SETS, todo
    out = ["## Faithful reference: each level against `paper` (k_n = E h)", "",
           "Made by `.venv/bin/python bench/paper_scale/reference.py` (resumable): the two smallest published "
           f"floe sets (alpha, beta) = {', '.join(f'({a:g}, {b:g} m)' for a, b in SETS)} at the published size, "
           "version A, p = 6 kPa, theta 0-24 deg, at the levels "
           + ", ".join(f"`{lv}`" for lv in LEVELS) + f" on the floe sets of fsd.seed {', '.join(map(str, SEEDS))} "
           "(replicas: independent floe samples, so their floe counts differ). Each level's pack is prepared "
           "at its own stiffness from the same floes (`paper`'s at `standard`'s, then relaxed at k_n = E h: "
           "`preparation.stiffness_number`). Rows are compared whatever their flags (these sets are fewer than "
           "the 3 floes of d_a across the layer a usable row needs: `floes across` below).", ""]
    left = todo()
    if left:
        out += [f"Still to run: {len(left)} groups, {sum(t[0].core_hours for t in left):.2f} core-hours planned ("
                + ", ".join(f"{lv} seed {sd} alpha {g.alpha:g}" for g, lv, sd, _, _ in left) + ").", ""]
    errors = levels.level_errors(ref)
    if errors.empty:
        return out + ["No `paper` group has finished yet: no error is measured.", ""]
    out += ["Theta steps from 1.5 deg (`bench/paper_scale/levels.py`); d mu relative to the mean abs(mu_paper) of "
            "the steps. At a step quasi-static at both levels tau^c follows the top body's load at both (d tau^c "
            "below), and mu differs mostly through p^c: the flowing steps (and the first flowing theta) test the "
            "flow itself.", "",
            "| level | alpha | seed | floes | floes across | theta steps compared | mean abs(d mu) | relative [%] | "
            "noise [%] | d tau^c (as d mu) | mean abs(d p_c)/p_c | mean abs(d phi) | flowing steps (paper) | "
            "first flowing [deg] (paper) | CPU s / run | vs paper |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in errors.itertuples():
        first = "/".join("-" if np.isnan(t) else f"{t:g}" for t in (r.first_flowing_deg, r.paper_first_flowing_deg))
        out.append(f"| {r.level} | {r.alpha:g} | {r.seed} | {r.n_floes} | {r.floes_across:.2f} | {r.n_compared} | "
                   f"{r.mu_abs_error:.4f} | {100 * r.mu_rel_error:.1f} | {100 * r.mu_rel_noise:.1f} | "
                   f"{r.tau_rel_error:.3f} | {r.p_rel_error:.3f} | "
                   f"{r.phi_abs_error:.4f} | {r.n_flowing} ({r.paper_n_flowing}) | {first} | {r.cpu_s:.0f} | "
                   f"{r.paper_cpu_s / r.cpu_s:.0f}x cheaper |")
    errors.to_csv(MEASURES / "level_errors.csv", index=False, float_format="%.6g")
    out += ["", "Table: `measures/level_errors.csv`.", ""]
    still = errors[(errors.n_flowing == 0) & (errors.paper_n_flowing == 0)]
    if len(still):
        out += [f"**Reading.** On {len(still)} of {len(errors)} comparisons no step flows at either level: there the "
                "levels differ in the stress state of a pack at rest, not in a rheology. mu = tau^c / p^c with "
                "tau^c following theta (the top body's force) and p^c = -(sigma_11 + sigma_22) / 2, where sigma_22 is "
                "the imposed load and sigma_11 the lateral stress the preparation and the first theta steps lock "
                "into the periodic cell, which depends on the contact stiffness: mean abs(d p_c)/p_c "
                f"{still.p_rel_error.min():.2f}-{still.p_rel_error.max():.2f} against `paper` there, abs(d tau^c)/"
                f"tau^c {still.tau_rel_error.min():.2f}-{still.tau_rel_error.max():.2f}, relative d mu "
                f"{still.mu_rel_error.min():.2f}-{still.mu_rel_error.max():.2f}.", ""]
    return out


def main() -> None:
    cfg = config.load(CONFIG)
    records, rows, profiles = load()
    todo = [g for g in planned(cfg) if not done(g)]
    lines = ["# The published experiment at its own size (S_tot = 1500^2 m^2)", "",
             "Made by `make bench-paper-scale` (`.venv/bin/python bench/paper_scale/run.py`, resumable, then "
             "`.venv/bin/python bench/paper_scale/report.py`) on the project's 2-core machine, one LAMMPS job "
             "(one rank) at a time, the machine shared with other jobs: CPU s are LAMMPS's loop times times the CPU "
             "use it printed.", "",
             "**Set-up.** `bench/paper_scale/config.yaml`: `config/herman2022.yaml` unchanged (S_tot = 1500^2 m^2, "
             "d_min = 2 m, d_max from the taper with the published box fraction 0.6, 0.85 -> 0.90 with the "
             "published preparation, theta 0 -> 24 deg by 1.5 deg) at the `standard` fidelity level (its measured "
             "error against the reference: bench/accuracy/README.md), wall cell, versions A and B. Every group "
             "runs through the workflow itself (Snakemake, profiles/local) with the group's reduced tables as "
             "targets; the fits and figures are the workflow's (`fit.law_shear_mode: auto` fits the wall rows "
             "here, the only mode; `fit.floe_set_offsets`).", ""]
    if len(records):
        prepare_cpu = records.groupby(["alpha", "beta_m"]).prepare_cpu_s.first().sum()
        lines += [f"**Finished**: {len(records)} of {len(records) + len(todo)} run groups; CPU spent: "
                  f"{records.shear_cpu_s.sum() / 3600:.2f} h shear, {prepare_cpu / 3600:.2f} h preparation "
                  f"({records[['alpha', 'beta_m']].drop_duplicates().shape[0]} floe sets).", ""]
        plans = {group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version): g.core_hours for g in planned(cfg)}
        planned_h = pd.Series([plans[_path(r)] for _, r in records.iterrows()], index=records.index)
        lines += group_table(records, rows, planned_h) + [""]
        ratio = records.shear_cpu_s / 3600 / planned_h
        lines += [f"The plan (`floerheo plan` as it is now) against the measured shear CPU time: {ratio.min():.2f}-"
                  f"{ratio.max():.2f} x (median {ratio.median():.2f}) on {len(records)} groups of "
                  f"{records.n_floes.min()}-{records.n_floes.max()} floes, measured over several sittings with "
                  "the machine's other core busy or not; `bench/plan/README.md` fits and tests the plan's cost "
                  "model on groups measured together.", ""]
        fitted = fits(cfg, rows)
        draw(rows, profiles, fitted)
        lines += ["## Fits (the finished groups' rows)", ""] + fit_lines(fitted) + [""]
        lines += ["## What the published study set out to measure", "",
                  "From the finished groups' rows with `floerheo.measures` (each table also in `measures/`). "
                  "Flowing: the reduce stage's `quasi_static` flag is false (the top body moved beyond its noise); "
                  "a value from an unsteady row is marked transient, one at a quasi-static step is not a rate.", ""]
        lines += measure_lines(rows, profiles, fitted) + demo_lines(rows)
        lines += ["## Figures", ""]
        for v in fitted:
            lines += [f"![{name}, version {v}](figures/{name}_version_{v}.png)" for name in FIGURE_SET.values()] + [""]
    lines += reference_lines(levels.reference_rows())
    lines += lees_edwards_lines()
    if todo:
        lines += ["## Still to run", "",
                  f"{len(todo)} run groups, {sum(g.core_hours for g in todo):.2f} core-hours planned: "
                  + ", ".join(f"{group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)} ({g.core_hours:.2f})"
                              for g in todo) + ".", ""]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
