"""README.md, the fits and the published figure set of bench/paper_scale from the run groups
finished so far (results/*/.../run.json with their reduced tables; run.py makes them).

The fits and figures are the workflow's own (floerheo.fit with the config's fit section,
floerheo.figures), on the rows of the finished groups only: the README says which groups are in
and which are still to run, with the plan's cost of those.

    .venv/bin/python bench/paper_scale/report.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from common import write_markdown  # noqa: E402
from run import CONFIG, RECORD, RESULTS, done, group_path, planned  # noqa: E402

from floerheo import config, fit, results, stages  # noqa: E402

FIGURES = HERE / "figures"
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


def reference_rows() -> pd.DataFrame:
    """Rows of the faithful-reference groups (reference.py), with their level and seed."""
    from reference import RESULTS as REF
    parts = []
    for rec in sorted(REF.glob(f"**/{RECORD}")):
        r = json.loads(rec.read_text())
        parts.append(pd.read_csv(rec.parent / "steps.csv").assign(level=r["fidelity"], seed=r["fsd_seed"],
                                                                     shear_cpu_s=r["shear_cpu_s"]))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


REFERENCE_QUANTITIES = {"mu": "mu_se", "p_c_Pa": "p_c_se", "phi": "phi_se", "gamma_dot_layer_per_s": "gamma_dot_layer_se"}


def reference_lines(ref: pd.DataFrame) -> list[str]:
    """Each level's error against `paper` on the same floe sets (seeds), theta step by theta step."""
    from reference import LEVELS, SEEDS, SETS, todo
    out = ["## Faithful reference: each level against `paper` (k_n = E h)", "",
           "Made by `.venv/bin/python bench/paper_scale/reference.py` (resumable): the two smallest published "
           f"floe sets (alpha, beta) = {', '.join(f'({a:g}, {b:g} m)' for a, b in SETS)} at the published size, "
           "version A, p = 6 kPa, theta 0-24 deg, at the levels "
           + ", ".join(f"`{lv}`" for lv in LEVELS) + f" on the floe sets of fsd.seed {', '.join(map(str, SEEDS))} "
           "(replicas: independent floe samples, so their floe counts differ). Each level's pack is prepared "
           "at its own stiffness from the same floes. Rows are compared whatever their flags (these sets are "
           "2.6-2.7 floes of d_a across the layer, below the 3 a usable row needs; the configs take 2.5).", ""]
    left = todo()
    if left:
        out += [f"Still to run: {len(left)} groups, {sum(t[0].core_hours for t in left):.2f} core-hours planned ("
                + ", ".join(f"{lv} seed {sd} alpha {g.alpha:g}" for g, lv, sd, _, _ in left) + ").", ""]
    if ref.empty or "paper" not in set(ref.level):
        return out + ["No `paper` group has finished yet: no error is measured.", ""]
    key = ["alpha", "beta", "seed", "theta_index"]
    paper = ref[ref.level == "paper"].set_index(key)
    out += ["| level | alpha | seed | floes | theta steps compared | mean abs(d mu)/mu_paper [%] | noise [%] | "
            "mean abs(d p_c)/p_c | mean abs(d phi) | CPU s / run | vs paper |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (level, alpha, seed), d in ref[ref.level != "paper"].groupby(["level", "alpha", "seed"]):
        d = d.set_index(key)
        common = d.index.intersection(paper.index)
        if not len(common):
            continue
        a, b = d.loc[common], paper.loc[common]
        dmu = (a.mu - b.mu).abs() / b.mu.abs()
        noise = np.hypot(a.mu_se, b.mu_se) / b.mu.abs()
        cpu_p = paper.loc[common].shear_cpu_s.iloc[0]
        out.append(f"| {level} | {alpha:g} | {seed} | {int(a.n_floes.iloc[0])} | {len(common)} | "
                   f"{100 * dmu.mean():.1f} | {100 * noise.mean():.1f} | "
                   f"{((a.p_c_Pa - b.p_c_Pa).abs() / b.p_c_Pa).mean():.3f} | {(a.phi - b.phi).abs().mean():.4f} | "
                   f"{a.shear_cpu_s.iloc[0]:.0f} | {cpu_p / a.shear_cpu_s.iloc[0]:.0f}x cheaper |")
    return out + [""]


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
        lines += ["## Figures", ""]
        for v in fitted:
            lines += [f"![{name}, version {v}](figures/{name}_version_{v}.png)" for name in FIGURE_SET.values()] + [""]
    lines += reference_lines(reference_rows())
    if todo:
        lines += ["## Still to run", "",
                  f"{len(todo)} run groups, {sum(g.core_hours for g in todo):.2f} core-hours planned: "
                  + ", ".join(f"{group_path(g.alpha, g.beta_m, g.pressure_Pa, g.version)} ({g.core_hours:.2f})"
                              for g in todo) + ".", ""]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
