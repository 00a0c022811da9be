"""Two mu(I) laws of the same packs fitted over different I ranges: this benchmark's
(Lees-Edwards, I ~ 0.01-0.3, results.csv refitted by the present fit) and the demo's version A
(Lees-Edwards, I ~ 0.05-2, its mu_I_fit.json kept as demo_fit_A.json). Compares them where
both were measured (the overlap of their I ranges) and the demo's law against this benchmark's
points below the demo's range, where it is an extrapolation. Writes the section
"Two laws, two I ranges" of README.md (replaced when present; run.py --report-only rewrites
README.md without it, so run this after it). No new runs.

    .venv/bin/python bench/shear_modes/compare_laws.py [--demo-fit results/default/version~A/mu_I_fit.json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from floerheo import fit, rheologies  # noqa: E402

DEMO_FIT = HERE / "demo_fit_A.json"
HEADING = "## Two laws, two I ranges"


def _law(res: dict) -> str:
    return ", ".join(f"{k} = {res[k]:.3g} ± {res[k + '_se']:.2g}" for k in fit.MU_PARAMETERS)


def _at(res: dict, I) -> tuple[np.ndarray, np.ndarray]:
    return fit.curve_se(rheologies.mu_of_I, res, np.atleast_1d(np.asarray(I, dtype=float)))


def section(bench: dict, demo: dict, rows: pd.DataFrame) -> list[str]:
    """The README lines comparing the benchmark's law ``bench`` and the demo's ``demo`` (fit JSONs)
    on the overlap of their I ranges, and the demo's law at the benchmark's points ``rows``."""
    (b_lo, b_hi), (d_lo, d_hi) = bench["I_range_used"], demo["I_range_used"]
    lo, hi = max(b_lo, d_lo), min(b_hi, d_hi)
    out = [HEADING, "",
           "Made by `.venv/bin/python bench/shear_modes/compare_laws.py` from `results.csv` (refitted by the present "
           "fit, one law common to both floe sets: with a floe-set offset its 5 points would leave 1 degree of "
           "freedom) and `demo_fit_A.json` (version A's `mu_I_fit.json` of the demo run the top-level README "
           "describes: the Lees-Edwards rows with floe-set offsets, its curve the average floe set's); no new runs. "
           "Curves' standard errors by the delta method from each fit's covariance.", "",
           f"- this benchmark: {bench['n_points']} points over I = {b_lo:.3g}-{b_hi:.3g}: {_law(bench)} "
           f"(reduced chi2 {bench['reduced_chi2']:.2g}; {bench['status']})",
           f"- demo, version A: {demo['n_points']} points over I = {d_lo:.3g}-{d_hi:.3g}: {_law(demo)} "
           f"(reduced chi2 {demo['reduced_chi2']:.2g}; {demo['status']})", ""]
    if not lo < hi:
        return out + [f"The I ranges do not overlap ({b_lo:.3g}-{b_hi:.3g} and {d_lo:.3g}-{d_hi:.3g}): "
                      "the laws cannot be compared where both were measured."]
    grid = np.geomspace(lo, hi, 3)
    fb, sb = _at(bench, grid)
    fd, sd = _at(demo, grid)
    out += [f"On the common range I = {lo:.3g}-{hi:.3g}:", "",
            "| I | mu, this benchmark's law | mu, demo's law | difference / combined s.e. |",
            "| --- | --- | --- | --- |"]
    out += [f"| {x:.3g} | {b:.3f} ± {e:.3f} | {d:.3f} ± {s:.3f} | {(d - b) / np.hypot(e, s):+.1f} |"
            for x, b, e, d, s in zip(grid, fb, sb, fd, sd)]
    used, _ = fit.select_points(rows)
    fd_pts, sd_pts = _at(demo, used.inertial_number)
    z = (used.mu.to_numpy() - fd_pts) / np.hypot(used.mu_se.to_numpy(), sd_pts)
    inside = (used.inertial_number >= d_lo).to_numpy() & (used.inertial_number <= d_hi).to_numpy()
    out += ["", "This benchmark's fitted points against the demo's law ((measured - law) / combined s.e.; "
            "*extrapolated*: outside the I range the demo's law was fitted on):", "",
            "| floe set | I | measured mu | demo's law | z | |", "| --- | --- | --- | --- | --- | --- |"]
    for (_, r), f, s, zz, ins in zip(used.sort_values("inertial_number").iterrows(), *(
            a[np.argsort(used.inertial_number.to_numpy())] for a in (fd_pts, sd_pts, z, inside))):
        out.append(f"| {r.alpha:g}, {r.beta:g} | {r.inertial_number:.3g} | {r.mu:.3f} ± {r.mu_se:.3f} | "
                   f"{f:.3f} ± {s:.3f} | {zz:+.1f} | {'' if ins else 'extrapolated'} |")
    fine = np.geomspace(lo, hi, 50)
    (fb50, sb50), (fd50, sd50) = _at(bench, fine), _at(demo, fine)
    worst = float(np.max(np.abs(fd50 - fb50) / np.hypot(sb50, sd50)))
    out += ["", f"Reading: where both were measured (I = {lo:.3g}-{hi:.3g}, on a grid of 50 values) the two laws differ by up to "
            f"{worst:.1f} combined standard errors; "
            f"below I = {d_lo:.3g} the demo's law is an extrapolation and misses this benchmark's points by up to "
            f"{float(np.max(np.abs(z[~inside]))) if (~inside).any() else float('nan'):.1f} combined standard errors. "
            "The fitted mu_0, mu_inf and I_0 describe the points of the I range they were fitted on "
            "(each fit JSON's `I_range_used` and `valid_for`), not a material law beyond it: a shorter or lower "
            "I range gives other parameters for the same packs."]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--demo-fit", type=Path, default=None,
                    help="a demo run's version~A/mu_I_fit.json to keep as demo_fit_A.json (default: the kept one)")
    args = ap.parse_args()
    if args.demo_fit is not None:
        shutil.copyfile(args.demo_fit, DEMO_FIT)
    demo = json.loads(DEMO_FIT.read_text())
    rows = pd.read_csv(HERE / "results.csv")
    bench = fit.fit_mu_of_I(rows)
    lines = section(bench, demo, rows)
    readme = (HERE / "README.md").read_text()
    kept = readme.split(HEADING)[0].rstrip("\n")
    raw = "Raw numbers: `results.csv`; before: `before/results.csv`."
    kept = kept.replace(raw, "").rstrip("\n")
    (HERE / "README.md").write_text(kept + "\n\n" + "\n".join(lines) + "\n\n" + raw + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
