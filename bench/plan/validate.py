"""Does `floerheo plan` predict what shear runs cost? Its cost model (floerheo/plan.py:
STEP_NS / N + FLOE_NS + NEIGHBOUR_NS k per floe-step, k the plan's estimate of neighbour pairs
per floe) fitted on the run groups bench/plan/measure.py measured together, tested on each of
them left out of the fit in turn, on the bench/paper_scale groups recorded with their machine
and not fitted (the 9 049-floe set: beyond the fitted sizes), and compared with runs of earlier
sittings.
No new runs: every number comes from the runs' own log.lammps, through their run.json records.

    .venv/bin/python bench/plan/validate.py        (make bench-plan)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import REPO, write_markdown  # noqa: E402

from floerheo import config, plan  # noqa: E402

PAPER_SCALE = REPO / "bench" / "paper_scale"
CONFIGS = {"default": REPO / "config" / "config.yaml", "paper_scale": PAPER_SCALE / "config.yaml"}
# Demo runs of an earlier sitting (wall and Lees-Edwards; a fresh clone's `make demo` at commit
# 1089887, their log.lammps CPU time), kept for the comparison across sittings.
EARLIER_DEMO = HERE / "earlier_demo_runs.csv"
# A planned core-hour figure counts as validated within this fraction of the measured one.
TOLERANCE = 0.25


def _record_rows() -> list[dict]:
    rows = []
    for path in sorted((HERE / "results").glob("*/**/run.json")):
        r = json.loads(path.read_text())
        rows.append({**r, "config": path.relative_to(HERE / "results").parts[0], "role": "fit"})
    for path in sorted((PAPER_SCALE / "results").glob("**/run.json")):
        r = json.loads(path.read_text())
        # Records made since groups carry their machine were measured beside the fitted ones.
        rows.append({**r, "config": "paper_scale", "role": "not fitted" if "host" in r else "earlier sitting"})
    for r in pd.read_csv(EARLIER_DEMO).to_dict("records"):
        rows.append({**r, "config": "default", "role": "earlier sitting"})
    return rows


def measured_groups() -> pd.DataFrame:
    """One row per measured run group: floes, the plan's neighbour estimate, measured ns per floe-step."""
    cfgs = {name: config.load(path) for name, path in CONFIGS.items()}
    rows = []
    for r in _record_rows():
        cfg = config.for_mode(cfgs[r["config"]], r["mode"])
        rows.append({"role": r["role"], "config": r["config"], "mode": r["mode"], "alpha": r["alpha"],
                     "beta_m": r["beta_m"], "pressure_Pa": r["pressure_Pa"], "version": r["version"],
                     "n_floes": int(r["n_floes"]), "steps": int(r["shear_steps"]), "cpu_s": float(r["shear_cpu_s"]),
                     "neighbours_planned": plan.neighbours_per_floe(cfg, r["alpha"], r["beta_m"]),
                     "neighbours_measured": r.get("neighbours_per_floe"),
                     "contact_pair": cfg["numerics"]["contact_pair"], "host": r.get("host"),
                     "load_average": r.get("load_average_1min_end")})
    df = pd.DataFrame(rows)
    df["ns_per_floe_step"] = df.cpu_s * 1e9 / (df.steps * df.n_floes)
    return df


def fit(df: pd.DataFrame) -> np.ndarray:
    """(STEP_NS, FLOE_NS, NEIGHBOUR_NS) minimising the relative misfit of the wall rows' ns per floe-step."""
    y = df.ns_per_floe_step.to_numpy()
    design = np.c_[1.0 / df.n_floes, np.ones(len(df)), df.neighbours_planned] / y[:, None]
    coef, *_ = np.linalg.lstsq(design, np.ones(len(df)), rcond=None)
    return coef


def model_ns(coef, df: pd.DataFrame) -> np.ndarray:
    return plan.wall_ns_per_floe_step(df.n_floes.to_numpy(), df.neighbours_planned.to_numpy(), *coef)


def leave_one_set_out(df: pd.DataFrame) -> np.ndarray:
    """Each row predicted by the fit to the rows of the other floe sets."""
    out = np.empty(len(df))
    keys = list(zip(df.config, df.alpha, df.beta_m))
    for i, key in enumerate(keys):
        others = df[[k != key for k in keys]]
        out[i] = model_ns(fit(others), df.iloc[[i]])[0]
    return out


def planned_ns(df: pd.DataFrame) -> np.ndarray:
    """ns per floe-step of floerheo/plan.py as committed (its constants)."""
    return np.array([plan.ns_per_floe_step(r.n_floes, r.neighbours_planned, r.contact_pair, r["mode"])
                     for _, r in df.iterrows()])


def report(df: pd.DataFrame, coef, earlier_coef, earlier_ratio, le_ratio) -> list[str]:
    used = np.array([plan.STEP_NS, plan.FLOE_NS, plan.NEIGHBOUR_NS])
    fitted = df[df.role == "fit"]
    host = ", ".join(sorted({h for h in df.get("host", pd.Series(dtype=str)).dropna()})) or "this machine"
    lines = ["# `floerheo plan` against measured runs", "",
             "Made by `make bench-plan` (`.venv/bin/python bench/plan/validate.py`) from run groups measured by "
             "`.venv/bin/python bench/plan/measure.py` (demo and published-size groups, one sitting, both cores "
             "busy: one group of it beside one of `bench/paper_scale`, as a `--cores 2` sweep runs) and the run "
             "groups of `bench/paper_scale`; every CPU time is the runs' own `log.lammps` (each loop's time times "
             "the CPU use LAMMPS printed). No new runs.", "",
             "## The cost model", "",
             "Core-time per floe and time step of the wall cell (`floerheo/plan.py`, floe2d, one rank): "
             "`STEP_NS / N + FLOE_NS + NEIGHBOUR_NS k`, N the floes, k the neighbour pairs per floe. The plan "
             "estimates k before anything runs, from each floe set's random placement (the floes stage's): pairs "
             "within the neighbour skin once the compression from the placement's concentration c_0 to the final "
             "c_1 has closed gaps by 1 - sqrt(c_0 / c_1) of their centre distance. The fit minimises the "
             "relative misfit over "
             f"the {len(fitted)} groups of `bench/plan/results` ({fitted.n_floes.min()}-{fitted.n_floes.max()} "
             f"floes, k {fitted.neighbours_planned.min():.2f}-{fitted.neighbours_planned.max():.2f}):", "",
             "| constant | fitted | in floerheo/plan.py |", "| --- | --- | --- |",
             f"| STEP_NS [ns per step] | {coef[0]:.4g} | {used[0]:.4g} |",
             f"| FLOE_NS [ns per floe-step] | {coef[1]:.4g} | {used[1]:.4g} |",
             f"| NEIGHBOUR_NS [ns per neighbour pair-step] | {coef[2]:.4g} | {used[2]:.4g} |", ""]
    # Out of sample: each fitted group by the fit without its floe set, the others by the constants.
    tested = df[df.role != "earlier sitting"]
    oos = tested.measured_over_loo.where(tested.role == "fit", tested.measured_over_planned)
    ok = tested[(oos - 1).abs() <= TOLERANCE]
    cpu_h = tested.cpu_s.sum() / 3600
    lines += [f"**Validation, out of sample**: {len(ok)} of {len(tested)} run groups within {TOLERANCE:.0%} "
              "(each fitted group predicted by the fit to the other floe sets, each group not fitted by the "
              f"committed constants), spanning {ok.n_floes.min()}-{ok.n_floes.max()} floes, "
              f"{int((ok.config == 'paper_scale').sum())} of them at the published size (d_min = 2 m, "
              f"S_tot = 1500^2 m^2); {cpu_h:.2f} CPU hours of shear runs. Measure more groups with "
              "`.venv/bin/python bench/plan/measure.py` (resumable; its GROUPS list).", ""]
    resid = fitted.ns_per_floe_step / model_ns(coef, fitted)
    lines += [f"The fit's residuals (measured / fitted, {resid.min():.2f}-{resid.max():.2f}) against the machine's "
              "load average at the end of each group's run (1 min; 2 = both cores busy): correlation "
              f"{np.corrcoef(resid, fitted.load_average)[0, 1]:.2f} over the {len(fitted)} groups, i.e. the "
              "groups that shared the machine with more than one other job cost more per floe-step; the model "
              "has no term for it.", ""]
    if not np.allclose(coef, used, rtol=0.01, atol=0.05):
        lines += ["**floerheo/plan.py's constants are not this fit's: update them.**", ""]
    lines += [f"Measured on: {host}. The plan's k against LAMMPS's own count in the shear runs (`Ave neighs/atom`, "
              "half list): "
              + ", ".join(f"{r.neighbours_planned:.2f} / {r.neighbours_measured:.2f}"
                          for _, r in df[df.neighbours_measured.notna()].drop_duplicates(
                              ["config", "alpha", "beta_m"]).iterrows())
              + " (planned / measured, one per floe set; LAMMPS's figure is each loop's final list, weighted by "
              "the loop's steps). The cost is fitted on the plan's estimate, which is all the plan has; where "
              "the estimate misses the pack's own count (most on the widest set, 89 floes) the miss goes into "
              "that group's residual.", ""]
    within = (df.measured_over_planned - 1).abs() <= TOLERANCE
    lines += [f"## Planned against measured: {int(within.sum())} of {len(df)} run groups within {TOLERANCE:.0%}", "",
              "measured / planned core-hours with the committed constants; for the fitted groups also the "
              "prediction of the fit without the group's floe set (leave one set out):", "",
              "| groups | shear mode | groups | floes | measured / planned: min | median | max | within | "
              "leave one set out: min | max | within |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (role, mode), d in df.groupby(["role", "mode"], sort=False):
        r = d.measured_over_planned
        loo = d.measured_over_loo.dropna()
        loo_cells = (f"{loo.min():.2f} | {loo.max():.2f} | {int(((loo - 1).abs() <= TOLERANCE).sum())} of {len(loo)}"
                     if len(loo) else "- | - | -")
        lines.append(f"| {role} | {mode} | {len(d)} | {d.n_floes.min()}-{d.n_floes.max()} | {r.min():.2f} | "
                     f"{r.median():.2f} | {r.max():.2f} | {int(((r - 1).abs() <= TOLERANCE).sum())} of {len(d)} | "
                     f"{loo_cells} |")
    lines += ["", "## Across sittings", "",
              "The same run groups (version A) in the fit's sitting and an earlier one: ns per floe-step and their "
              "ratio. The machine's load and state change the cost per floe-step by as much as the model's terms "
              "do (the fit's demo groups ran while other jobs also shared the two cores at times): the earlier "
              "sitting's wall rows fitted on their own (the same model) give STEP_NS, FLOE_NS, NEIGHBOUR_NS = "
              f"{', '.join(f'{c:.4g}' for c in earlier_coef)} and that fit predicts them at "
              f"{earlier_ratio.min():.2f}-{earlier_ratio.max():.2f}x measured / fitted; that sitting's "
              f"Lees-Edwards rows against its own wall fit times LEES_EDWARDS_COST_FACTOR "
              f"({plan.LEES_EDWARDS_COST_FACTOR:g}): {le_ratio.min():.2f}-{le_ratio.max():.2f}x (the factor is a "
              "ratio of two cells in one sitting; with this sitting's wall constants the rows inherit the "
              "sittings' difference).", "",
              "| config | alpha | beta [m] | p [Pa] | floes | ns / floe-step, fit's sitting | earlier sitting | ratio |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    keys = ["config", "mode", "alpha", "beta_m", "pressure_Pa", "version"]
    both = fitted.merge(df[df.role == "earlier sitting"], on=keys, suffixes=("", "_earlier"))
    for _, r in both.iterrows():
        lines.append(f"| {r.config} | {r.alpha:g} | {r.beta_m:g} | {r.pressure_Pa:g} | {r.n_floes} | "
                     f"{r.ns_per_floe_step:.1f} | {r.ns_per_floe_step_earlier:.1f} | "
                     f"{r.ns_per_floe_step / r.ns_per_floe_step_earlier:.2f} |")
    lines += ["", "| groups | config | mode | alpha | beta [m] | p [Pa] | version | floes | k planned | k measured | "
              "ns / floe-step measured | planned | measured / planned | leave one set out | load at end |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for _, r in df.iterrows():
        k_meas = f"{r.neighbours_measured:.2f}" if pd.notna(r.neighbours_measured) else "-"
        loo = f"{r.measured_over_loo:.2f}" if pd.notna(r.measured_over_loo) else "-"
        lines.append(f"| {r.role} | {r.config} | {r['mode']} | {r.alpha:g} | {r.beta_m:g} | {r.pressure_Pa:g} | "
                     f"{r.version} | {r.n_floes} | {r.neighbours_planned:.2f} | {k_meas} | {r.ns_per_floe_step:.1f} | "
                     f"{r.ns_planned:.1f} | {r.measured_over_planned:.2f} | {loo} | "
                     + (f"{r.load_average:.2f} |" if pd.notna(r.load_average) else "- |"))
    return lines


def main() -> None:
    df = measured_groups()
    fitted = df[df.role == "fit"]
    if len(fitted) < 4:
        raise SystemExit(f"{len(fitted)} measured groups in {HERE / 'results'}: run bench/plan/measure.py first")
    coef = fit(fitted)
    df["ns_planned"] = planned_ns(df)
    df["measured_over_planned"] = df.ns_per_floe_step / df.ns_planned
    df["measured_over_loo"] = np.nan
    df.loc[fitted.index, "measured_over_loo"] = fitted.ns_per_floe_step / leave_one_set_out(fitted)
    df.to_csv(HERE / "validation.csv", index=False, float_format="%.6g")
    earlier = df[(df.role == "earlier sitting") & (df["mode"] == "wall")]
    earlier_coef = fit(earlier)
    earlier_ratio = earlier.ns_per_floe_step / model_ns(earlier_coef, earlier)
    le = df[(df.role == "earlier sitting") & (df["mode"] == "lees_edwards")]
    le_ratio = le.ns_per_floe_step / (plan.LEES_EDWARDS_COST_FACTOR * model_ns(earlier_coef, le))
    write_markdown(HERE, report(df, coef, earlier_coef, earlier_ratio, le_ratio))


if __name__ == "__main__":
    main()
