"""Do the reported standard errors cover the scatter of independent replicas?

Replicas of one small shear cell (the default config's floe set alpha 1.2,
beta 20 m, ~280 floes, p = 6 kPa, quick fidelity, versions A and B, theta 24,
27 and 30 deg, where this cell flows), for the windows of STUDY:
  - trajectory replicas: the same prepared pack, its floe positions nudged by
    1e-9 of their diameters (round-off level; the flow is chaotic, so the runs
    decorrelate within the spin-up), --kicks of them plus the unperturbed run;
  - pack replicas: new floe sets and packs (fsd.seed).
Every run is reduced twice, with the standard error of floerheo/blocking.py and
with the earlier plateau rule of the blocking curve (plateau_standard_error), so the two
can be compared on the same numbers. Runs are kept under work/ and skipped when
already there (the script resumes); one LAMMPS run at a time, on one core.
Results: results.csv (one row per run, theta step, quantity and estimator);
report.py turns them into README.md and coverage.png.

    nice .venv/bin/python bench/replicas/run.py [--kicks 3]     (make bench-replicas)
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import make_cfg, prepared, timed_shear  # noqa: E402

from floerheo import blocking, config, dumps, reduce  # noqa: E402

WORK = HERE / "work"
ALPHA, BETA, PRESSURE = 1.2, 20.0, 6000.0
THETA = {"theta_start_deg": 24.0, "theta_stop_deg": 30.0, "theta_step_deg": 3.0}
SWEEP = {"alpha": [ALPHA], "beta_m": [BETA], "pressure_Pa": [PRESSURE], "version": ["A", "B"]}
KICK = 1e-9  # relative position perturbation of a trajectory replica (of each floe's diameter)
# (column of the reduced steps, its standard-error column)
QUANTITIES = {"v_top_mean": "v_top_se", "gamma_dot_per_s": "gamma_dot_se", "p_c_Pa": "p_c_se",
              "tau_c_Pa": "tau_c_se", "mu": "mu_se", "inertial_number": "inertial_number_se", "phi": "phi_se"}


def plateau_standard_error(x, min_blocks: int = 8) -> float:
    """The earlier estimator, kept here for comparison: the first blocking level from which
    no later level (with >= min_blocks blocks) is higher by more than twice its uncertainty."""
    levels, x = [], np.asarray(x, float)
    while x.size >= min_blocks:
        se = np.std(x, ddof=1) / np.sqrt(x.size)
        levels.append((se, se / np.sqrt(2 * (x.size - 1))))
        x = 0.5 * (x[: x.size // 2 * 2 : 2] + x[1 : x.size // 2 * 2 : 2])
    if not levels:
        return float(np.std(x, ddof=1) / np.sqrt(x.size))
    for k, (se, err) in enumerate(levels):
        if all(later <= se + 2 * err for later, _ in levels[k + 1:]):
            return float(se)
    return float(levels[-1][0])


@contextlib.contextmanager
def plateau_rule():
    """Reduce with the earlier estimator (the reduction calls blocking.block_standard_error)."""
    saved = blocking.block_standard_error
    blocking.block_standard_error = plateau_standard_error
    try:
        yield
    finally:
        blocking.block_standard_error = saved


def cfg_for(seed: int, window_s: float) -> dict:
    return make_cfg(sweep=SWEEP, fsd={"seed": seed}, shear={**THETA, "window_s": window_s})


def pack_dir(seed: int, kick: int, window_s: float) -> Path:
    """The prepared pack of a seed; kick > 0: a copy with its floes nudged by KICK."""
    base = prepared(cfg_for(seed, window_s), ALPHA, BETA, WORK / "packs" / f"seed{seed}")
    if kick == 0:
        return base
    out = WORK / "packs" / f"seed{seed}_kick{kick}"
    if not (out / "prepared.data").exists():
        out.mkdir(parents=True, exist_ok=True)
        for name in ("floes.csv", "fsd.json"):
            (out / name).write_bytes((base / name).read_bytes())
        write_nudged(base / "prepared.data", out / "prepared.data", np.random.default_rng([seed, kick]))
    return out


def write_nudged(src: Path, dst: Path, rng) -> None:
    """Copy a LAMMPS data file (atom_style sphere: id type diameter density x y z ...) with
    x and y moved by KICK x diameter x a standard normal number."""
    lines = src.read_text().splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("Atoms")) + 2
    for i in range(start, len(lines)):
        f = lines[i].split()
        if not f:
            break
        d = float(f[2])
        f[4], f[5] = (repr(float(v) + KICK * d * rng.normal()) for v in (f[4], f[5]))
        lines[i] = " ".join(f)
    dst.write_text("\n".join(lines) + "\n")


def window_series(run_dir: Path) -> dict[int, np.ndarray]:
    """V_top [m/s] of each averaging window of a run, by theta index."""
    ts = dumps.read_timeseries(run_dir / "timeseries.txt")
    return {k: w.v_top_m_s.to_numpy() for k, w in ts[ts.phase == 1].groupby("theta_index")}


def run_one(seed: int, kick: int, version: str, window_s: float) -> pd.DataFrame:
    """Reduced rows of one run (both estimators); the run itself only when not yet done."""
    cfg = cfg_for(seed, window_s)
    pack = pack_dir(seed, kick, window_s)
    out = WORK / "runs" / f"window{window_s:g}" / f"version{version}" / f"seed{seed}_kick{kick}"
    if not (out / "done.json").exists():
        run = timed_shear(cfg, pack, out, config.RunGroup(ALPHA, BETA, PRESSURE, version))
        (out / "done.json").write_text(json.dumps({"wall_s": run["wall_s"]}))
    info = json.loads((pack / "fsd.json").read_text())
    wall_s = json.loads((out / "done.json").read_text())["wall_s"]
    # How many correlation times the top-body series holds in each window, and whether a
    # nudged run has left the unperturbed one: correlation of their V_top increments (0: independent).
    v_top = window_series(out)
    errors = {k: blocking.mean_error(v) for k, v in v_top.items()}
    unperturbed = window_series(out.with_name(f"seed{seed}_kick0"))
    corr = {k: np.corrcoef(*(np.diff(s[: min(v.size, unperturbed[k].size)]) for s in (v, unperturbed[k])))[0, 1]
            if kick else 1.0 for k, v in v_top.items()}
    rows = []
    for estimator in ("fixed", "plateau"):
        with plateau_rule() if estimator == "plateau" else contextlib.nullcontext():
            steps, _ = reduce.reduce_run(out, info, cfg)
        for _, r in steps.iterrows():
            err = errors[r.theta_index]
            for q, se in QUANTITIES.items():
                rows.append({"window_s": window_s, "version": version, "seed": seed, "kick": kick,
                             "theta_deg": r.theta_deg, "quasi_static": bool(r.quasi_static), "n_floes": info["n_floes"],
                             "quantity": q, "estimator": estimator, "value": r[q], "se": r[se],
                             "v_top_tau_int_s": err.tau_int * window_s / err.n, "v_top_n_effective": err.n_effective,
                             "v_top_reliable": err.reliable, "v_top_increment_corr": corr[r.theta_index],
                             "run_wall_s": wall_s})
    return pd.DataFrame(rows)


# (averaging window per theta step [s], versions, packs): the quick fidelity's 300 s window
# on 4 packs, a shorter and a longer window on 2 (no 1200 s window in version A: its top
# body accelerates without bound at these angles).
STUDY = [(300.0, ("A", "B"), 4), (150.0, ("A", "B"), 2), (1200.0, ("B",), 2)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kicks", type=int, default=3, help="perturbed trajectories per pack, besides the unperturbed run")
    args = ap.parse_args()
    frames = []
    for window_s, versions, packs in STUDY:
        for version in versions:
            for seed in range(1, packs + 1):
                for kick in range(args.kicks + 1):
                    frames.append(run_one(seed, kick, version, window_s))
                    print(f"done: window {window_s:g} s, version {version}, pack {seed}, kick {kick}", flush=True)
    results = pd.concat(frames, ignore_index=True)
    results.to_csv(HERE / "results.csv", index=False, float_format="%.6g")
    print(f"{len(results)} rows -> {HERE / 'results.csv'}")


if __name__ == "__main__":
    main()
