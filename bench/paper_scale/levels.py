"""Each fidelity level's error against `paper` (k_n = E h) on the faithful-reference groups that
reference.py ran (results_reference/<level>/seed~S/...): the same floe sets (seeds) theta step by
theta step from 1.5 deg (at theta = 0 nothing shears the cell and mu ~ 0 makes a relative error
meaningless), rows compared whatever their flags. Where a step is quasi-static at both levels its
tau^c follows the top body's load at both (``tau_rel_error``) and mu differs mostly through p^c
(the lateral stress the pack holds), so the flow itself (the steps that flow, and from which theta) is compared beside it. Read by report.py (bench/paper_scale/README.md) and by
bench/accuracy/report.py (the `paper` row of its fidelity table)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from floerheo import measures

RESULTS = Path(__file__).resolve().parent / "results_reference"
RECORD = "run.json"
KEY = ["alpha", "beta", "seed", "theta_index"]


def reference_rows() -> pd.DataFrame:
    """Rows of every finished reference group, with its level, seed and shear CPU time [s]."""
    parts = []
    for rec in sorted(RESULTS.glob(f"**/{RECORD}")):
        r = json.loads(rec.read_text())
        parts.append(pd.read_csv(rec.parent / "steps.csv").assign(level=r["fidelity"], seed=r["fsd_seed"],
                                                                     shear_cpu_s=r["shear_cpu_s"]))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def level_errors(ref: pd.DataFrame) -> pd.DataFrame:
    """Per (level, alpha, seed) with a finished `paper` group on the same floe set: the theta steps
    compared; mean abs(d mu) (``mu_abs_error``) and over the mean abs(mu_paper) (``mu_rel_error``; a
    ratio of means: mu_paper passes near 0 at small theta), the same of the two standard errors
    combined (``mu_rel_noise``); mean abs(d tau_c) over mean abs(tau_c_paper) (``tau_rel_error``, as
    mu's), mean abs(d p_c)/p_c_paper, mean
    abs(d phi); the floes of d_a across the layer (mean of the level's rows); the flowing steps and
    the first flowing theta of both; and the CPU time of both runs."""
    cols = ["level", "alpha", "seed", "n_floes", "n_compared", "mu_abs_error", "mu_rel_error", "mu_rel_noise",
            "tau_rel_error", "p_rel_error", "floes_across",
            "phi_abs_error", "n_flowing", "paper_n_flowing", "first_flowing_deg", "paper_first_flowing_deg",
            "cpu_s", "paper_cpu_s"]
    if ref.empty or "paper" not in set(ref.level):
        return pd.DataFrame(columns=cols)
    ref = measures.sheared(ref)
    paper = ref[ref.level == "paper"].set_index(KEY)
    out = []
    for (level, alpha, seed), d in ref[ref.level != "paper"].groupby(["level", "alpha", "seed"]):
        d = d.set_index(KEY)
        common = d.index.intersection(paper.index)
        if not len(common):
            continue
        a, b = d.loc[common], paper.loc[common]
        flow = [measures.flow_onset(x.reset_index()).iloc[0] for x in (a, b)]
        out.append({"level": level, "alpha": alpha, "seed": seed, "n_floes": int(a.n_floes.iloc[0]),
                    "n_compared": len(common), "mu_abs_error": float((a.mu - b.mu).abs().mean()),
                    "mu_rel_error": float((a.mu - b.mu).abs().mean() / b.mu.abs().mean()),
                    "mu_rel_noise": float(np.hypot(a.mu_se, b.mu_se).mean() / b.mu.abs().mean()),
                    "tau_rel_error": float((a.tau_c_Pa - b.tau_c_Pa).abs().mean() / b.tau_c_Pa.abs().mean()),
                    "p_rel_error": float(((a.p_c_Pa - b.p_c_Pa).abs() / b.p_c_Pa).mean()),
                    "floes_across": float(a.floes_across_layer.mean()),
                    "phi_abs_error": float((a.phi - b.phi).abs().mean()),
                    "n_flowing": int(flow[0].n_flowing), "paper_n_flowing": int(flow[1].n_flowing),
                    "first_flowing_deg": flow[0].first_flowing_deg, "paper_first_flowing_deg": flow[1].first_flowing_deg,
                    "cpu_s": float(a.shear_cpu_s.iloc[0]), "paper_cpu_s": float(b.shear_cpu_s.iloc[0])})
    return pd.DataFrame(out, columns=cols)


def level_summary(errors: pd.DataFrame) -> pd.DataFrame:
    """Per level over the floe sets compared: their number, the mean of mu_rel_error and its spread
    between them (standard deviation; NaN for one), the mean noise, how many times cheaper the
    level's run was than `paper`'s on the same set (mean of the ratios), and the theta steps
    compared and those that flowed at the level and at `paper`."""
    if errors.empty:
        return pd.DataFrame(columns=["n_sets", "mu_rel_error", "mu_rel_error_sd", "mu_rel_noise", "cheaper",
                                     "paper_cpu_s", "n_compared", "n_flowing", "paper_n_flowing", "floes_min",
                                     "floes_max", "floes_across_min", "floes_across_max"])
    g = errors.assign(cheaper=errors.paper_cpu_s / errors.cpu_s).groupby("level")
    return pd.DataFrame({"n_sets": g.size(), "mu_rel_error": g.mu_rel_error.mean(),
                         "mu_rel_error_sd": g.mu_rel_error.std(), "mu_rel_noise": g.mu_rel_noise.mean(),
                         "cheaper": g.cheaper.mean(), "paper_cpu_s": g.paper_cpu_s.mean(),
                         "n_compared": g.n_compared.sum(), "n_flowing": g.n_flowing.sum(),
                         "paper_n_flowing": g.paper_n_flowing.sum(), "floes_min": g.n_floes.min(),
                         "floes_max": g.n_floes.max(), "floes_across_min": g.floes_across.min(),
                         "floes_across_max": g.floes_across.max()})
