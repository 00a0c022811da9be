"""Do the reported standard errors cover the scatter of independent replicas?

Replicas of one small shear cell (the default config's floe set alpha 1.2,
beta 20 m, ~280 floes, p = 6 kPa, quick fidelity, versions A and B), in both
shear modes: the wall cell at theta 24, 27 and 30 deg, where it flows, for the
windows of STUDY, and the Lees-Edwards cell at target I = 0.05, 0.4 and 2 (the
demo's range) and the window strains of LE_STUDY:
  - trajectory replicas: the same prepared pack, its floe positions nudged by
    1e-9 of their diameters (round-off level; the flow is chaotic, so the runs
    decorrelate within the spin-up), --kicks of them (wall; Lees-Edwards: LE_STUDY)
    plus the unperturbed run;
  - pack replicas: new floe sets and packs (fsd.seed).
Every run is reduced twice, with the standard error of floerheo/blocking.py and
with the earlier plateau rule of the blocking curve (plateau_standard_error), so the two
can be compared on the same numbers. Runs are kept under work/ and skipped when
already there (the script resumes); one LAMMPS run at a time, on one core.
Results: results_wall.csv and results_lees_edwards.csv, one row per run, step,
quantity and estimator, appended as each run finishes; a rerun skips the runs they
hold. report.py turns them into README.md and coverage.png.

    nice .venv/bin/python bench/replicas/run.py [--kicks 3] [--modes wall lees_edwards]
                                                                (make bench-replicas)
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import cpu_seconds, make_cfg, prepared, timed_shear  # noqa: E402

from floerheo import blocking, config, dumps, lees_edwards, reduce  # noqa: E402
from floerheo.lammps_run import LammpsError  # noqa: E402

WORK = HERE / "work"
ALPHA, BETA, PRESSURE = 1.2, 20.0, 6000.0
THETA = {"theta_start_deg": 24.0, "theta_stop_deg": 30.0, "theta_step_deg": 3.0}
SWEEP = {"alpha": [ALPHA], "beta_m": [BETA], "pressure_Pa": [PRESSURE], "version": ["A", "B"]}
KICK = 1e-9  # relative position perturbation of a trajectory replica (of each floe's diameter)
# (column of the reduced steps, its standard-error column)
QUANTITIES = {"v_top_mean": "v_top_se", "gamma_dot_per_s": "gamma_dot_se", "p_c_Pa": "p_c_se",
              "tau_c_Pa": "tau_c_se", "mu": "mu_se", "inertial_number": "inertial_number_se", "phi": "phi_se",
              "gamma_dot_layer_per_s": "gamma_dot_layer_se"}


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


def run_one(window_s: float, version: str, seed: int, kick: int) -> pd.DataFrame:
    """Reduced rows of one run (both estimators); the run itself only when not yet done."""
    cfg = cfg_for(seed, window_s)
    pack = pack_dir(seed, kick, window_s)
    out = WORK / "runs" / f"window{window_s:g}" / f"version{version}" / f"seed{seed}_kick{kick}"
    if not (out / "done.json").exists():
        run = timed_shear(cfg, pack, out, config.RunGroup(ALPHA, BETA, PRESSURE, version))
        (out / "done.json").write_text(json.dumps({"wall_s": run["wall_s"], "cpu_s": cpu_seconds(run["log"])}))
    info = json.loads((pack / "fsd.json").read_text())
    done = json.loads((out / "done.json").read_text())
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
            steps, _ = reduce.reduce_run(out, info, cfg, version=version)
        for _, r in steps.iterrows():
            err = errors[r.theta_index]
            for q, se in QUANTITIES.items():
                rows.append({"window_s": window_s, "version": version, "seed": seed, "kick": kick,
                             "theta_deg": r.theta_deg, "quasi_static": bool(r.quasi_static),
                             "steady": bool(r.steady), "usable": bool(r.usable), "n_floes": info["n_floes"],
                             "quantity": q, "estimator": estimator, "value": r[q], "se": r[se],
                             "v_top_tau_int_s": err.tau_int * window_s / err.n, "v_top_n_effective": err.n_effective,
                             "v_top_reliable": err.reliable, "v_top_increment_corr": corr[r.theta_index],
                             "run_wall_s": done["wall_s"], "run_cpu_s": done["cpu_s"]})
    return pd.DataFrame(rows)


# (averaging window per theta step [s], versions, packs): the quick fidelity's 300 s window
# on 4 packs, a shorter and a longer window on 2 (no 1200 s window in version A: its top
# body accelerates without bound at these angles).
STUDY = [(300.0, ("A", "B"), 4), (150.0, ("A", "B"), 2), (1200.0, ("B",), 2)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kicks", type=int, default=3,
                    help="wall mode: perturbed trajectories per pack, besides the unperturbed run")
    ap.add_argument("--modes", nargs="+", default=["wall", "lees_edwards"], choices=["wall", "lees_edwards"])
    ap.add_argument("--wall-packs", type=int, default=None, help="wall mode: at most this many packs per window")
    args = ap.parse_args()
    if "lees_edwards" in args.modes:
        run_lees_edwards()
    if "wall" in args.modes:
        run_wall(args.kicks, args.wall_packs)


def run_missing(path: Path, keys: list[str], runs: list[tuple], run_fn) -> None:
    """Run each of ``runs`` (values of ``keys``, the arguments of ``run_fn``) that the table at
    ``path`` does not hold yet, and append its rows as soon as it ends (a rerun resumes). A run
    that LAMMPS stops (the blow-up guard) is listed in failed_runs.csv with the reason, and skipped
    on a rerun as well (it would resume into the same trajectory)."""
    have = set(pd.read_csv(path)[keys].itertuples(index=False, name=None)) if path.exists() else set()
    if FAILED.exists():
        failed = pd.read_csv(FAILED)
        have |= set(failed[failed.table == path.name][keys].itertuples(index=False, name=None))
    for key in runs:
        if key in have:
            continue
        label = ", ".join(f"{k} {v}" for k, v in zip(keys, key))
        try:
            rows = run_fn(*key)
        except LammpsError as err:
            reason = next((ln for ln in str(err).splitlines() if ln.startswith("ERROR")), str(err).splitlines()[0])
            pd.DataFrame([{"table": path.name, **dict(zip(keys, key)), "reason": reason}]).to_csv(
                FAILED, mode="a", header=not FAILED.exists(), index=False)
            print(f"failed: {path.name}: {label}: {reason}", flush=True)
            continue
        rows.to_csv(path, mode="a", header=not path.exists(), index=False, float_format="%.6g")
        print(f"done: {path.name}: {label} ({rows.run_wall_s.iloc[0]:.0f} s)", flush=True)


FAILED = HERE / "failed_runs.csv"
WALL_RESULTS = HERE / "results_wall.csv"
WALL_KEYS = ["window_s", "version", "seed", "kick"]


def run_wall(kicks: int, max_packs: int | None = None) -> None:
    """Every wall run of STUDY (on at most ``max_packs`` packs per window) not yet in results_wall.csv
    (unperturbed runs first: a nudged run is compared with its pack's unperturbed one)."""
    runs = [(window_s, version, seed, kick) for window_s, versions, packs in STUDY for version in versions
            for seed in range(1, min(packs, max_packs or packs) + 1) for kick in range(kicks + 1)]
    run_missing(WALL_RESULTS, WALL_KEYS, runs, run_one)


# Lees-Edwards cell. Its steps are target inertial numbers (spin-up strain 1 and >= 3 feedback
# times, then a window of lees_edwards.window_strain).
LE_RESULTS = HERE / "results_lees_edwards.csv"
LE_KEYS = ["window_strain", "version", "seed", "kick"]
# (window strain, target I, versions, packs with trajectory replicas, nudged runs per pack, packs in
# all): packs beyond the trajectory ones are run unperturbed only, as pack replicas. The demo's
# window of strain 2 lasts 1 / I feedback times tau_p (= 2 inertial times): half of one at I = 2,
# too short for the slow height loop; the second entry holds 10 tau_p there, to measure what a
# minimum window in feedback times would do.
LE_STUDY = [(2.0, (0.05, 0.4, 2.0), ("A", "B"), 4, 4, 8), (40.0, (2.0,), ("A",), 2, 4, 2)]
# (column of the reduced steps, its standard-error column); gamma_dot_per_s is imposed (se 0),
# the layer rate measured; the held pressure -sigma_22/p has no reported se: its blocking se here.
LE_QUANTITIES = {"mu": "mu_se", "p_c_Pa": "p_c_se", "tau_c_Pa": "tau_c_se", "sigma_22_over_p": "sigma_22_over_p_se",
                 "phi": "phi_se", "inertial_number": "inertial_number_se",
                 "gamma_dot_layer_per_s": "gamma_dot_layer_se"}


def le_targets(window_strain: float) -> list[float]:
    return list(next(targets for strain, targets, *_ in LE_STUDY if strain == window_strain))


def le_cfg(seed: int, window_strain: float) -> dict:
    return make_cfg(sweep=SWEEP, fsd={"seed": seed}, shear_mode="lees_edwards",
                    lees_edwards={"inertial_numbers": le_targets(window_strain), "window_strain": window_strain})


def le_windows(run_dir: Path) -> dict[int, pd.DataFrame]:
    """The averaging window of each rate step of a Lees-Edwards run, by rate index."""
    cell = dumps.read_cell(run_dir / "cell.json")
    ts = dumps.read_timeseries(run_dir / "timeseries.txt", dumps.lees_edwards_counts(cell).window_samples)
    return {k: w for k, w in ts[ts.phase == 1].groupby("rate_index")}


def le_run_one(window_strain: float, version: str, seed: int, kick: int) -> pd.DataFrame:
    """Reduced rows of one Lees-Edwards run (both estimators); the run itself only when not yet done.
    The reference series of a window (its error, how many correlation times it holds, and the
    correlation of a nudged run's increments with the unperturbed run's) is the packing fraction,
    the slowest of its series (it follows the height loop)."""
    cfg = le_cfg(seed, window_strain)
    pack = pack_dir(seed, kick, 300.0)
    out = WORK / "runs" / "lees_edwards" / f"strain{window_strain:g}" / f"version{version}" / f"seed{seed}_kick{kick}"
    if not (out / "done.json").exists():
        t0 = time.perf_counter()
        lees_edwards.run_shear(cfg, config.RunGroup(ALPHA, BETA, PRESSURE, version), pack / "floes.csv",
                               pack / "fsd.json", pack / "prepared.data", out, out / "log.lammps")
        (out / "done.json").write_text(json.dumps({"wall_s": time.perf_counter() - t0,
                                                   "cpu_s": cpu_seconds((out / "log.lammps").read_text())}))
    info = json.loads((pack / "fsd.json").read_text())
    done = json.loads((out / "done.json").read_text())
    h = cfg["floe"]["thickness_m"]
    windows = le_windows(out)
    ref = {k: w.phi.to_numpy() for k, w in windows.items()}
    errors = {k: blocking.mean_error(x) for k, x in ref.items()}
    base = out.with_name(f"seed{seed}_kick0")  # absent where the unperturbed run failed
    unperturbed = {k: w.phi.to_numpy() for k, w in le_windows(base).items()} if (base / "done.json").exists() else {}
    corr = {k: (np.corrcoef(*(np.diff(s[: min(x.size, unperturbed[k].size)]) for s in (x, unperturbed[k])))[0, 1]
                if k in unperturbed else np.nan) if kick else 1.0 for k, x in ref.items()}
    rows = []
    for estimator in ("fixed", "plateau"):
        with plateau_rule() if estimator == "plateau" else contextlib.nullcontext():
            steps, _ = lees_edwards.reduce_run(out, info, cfg)
            # -sigma_22 / p_target, the held pressure (sigma_22 = -P_yy / h)
            steps["sigma_22_over_p_se"] = [blocking.block_standard_error(windows[k].P_yy_Nm.to_numpy() / h / PRESSURE)
                                           for k in steps.theta_index]
        for _, r in steps.iterrows():
            k, err = r.theta_index, errors[r.theta_index]
            for q, se in LE_QUANTITIES.items():
                rows.append({"window_strain": window_strain, "version": version, "seed": seed, "kick": kick,
                             "inertial_number_target": r.inertial_number_target, "steady": bool(r.steady),
                             "usable": bool(r.usable), "n_floes": info["n_floes"], "quantity": q,
                             "estimator": estimator, "value": r[q], "se": r[se],
                             "ref_tau_int_s": err.tau_int * r.window_s / err.n, "ref_n_effective": err.n_effective,
                             "ref_reliable": err.reliable, "ref_increment_corr": corr[k],
                             "run_wall_s": done["wall_s"], "run_cpu_s": done["cpu_s"]})
    return pd.DataFrame(rows)


def run_lees_edwards() -> None:
    """Every run of LE_STUDY not yet in results_lees_edwards.csv (unperturbed runs first)."""
    runs = []
    for window_strain, _, versions, trajectory_packs, kicks, packs in LE_STUDY:
        for version in versions:
            runs += [(window_strain, version, s, 0) for s in range(1, packs + 1)]
            runs += [(window_strain, version, s, k) for s in range(1, trajectory_packs + 1) for k in range(1, kicks + 1)]
    run_missing(LE_RESULTS, LE_KEYS, runs, le_run_one)

if __name__ == "__main__":
    main()
