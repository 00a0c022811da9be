"""Long stability checks of the shear cell (the fast ones are tests/test_stability.py,
tests/test_contact.py and the guards in tests/test_shear.py). Writes results.json and README.md.

    .venv/bin/python bench/stability/run.py        (make bench-stability)

1. time-step sweep on the dense flowing cell: where accuracy degrades, where it blows up;
2. the sweep's highest pressure (60 kPa) on its widest floe set (alpha 2.0, beta 200 m,
   S_tot = 1500^2 m^2, d = 2 ... ~700 m) at faithful stiffness k_n = E h;
3. theta steps far into the rapid regime (to 45 deg).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import loop_times, make_cfg, prepared, timed_shear, write_markdown  # noqa: E402

from floerheo import config, dumps, reduce  # noqa: E402
from floerheo.lammps_run import LammpsError  # noqa: E402

WORK = HERE / "work"


def max_overlap_ratio(run_dir: Path, radii: np.ndarray) -> float:
    """Largest overlap / radius of the smaller floe over all contact frames."""
    worst = 0.0
    for f in sorted(run_dir.glob("contacts_*.dump")):
        for c in dumps.read_contacts(f).values():
            if len(c) == 0:
                continue
            i, j = c[:, 0].astype(int) - 1, c[:, 1].astype(int) - 1
            ri, rj = radii[i], radii[j]
            delta = ri + rj - np.hypot(c[:, 8], c[:, 9])
            worst = max(worst, float(np.max(delta / np.minimum(ri, rj))))
    return worst


def radii_by_id(pack: Path) -> np.ndarray:
    floes = pd.read_csv(pack / "floes.csv")
    return floes.sort_values("id").r_m.to_numpy()


def dt_sweep(rows):
    base = make_cfg(shear={"spinup_s": 50.0, "window_s": 150.0}, output={"frames_per_window": 10})
    pack = prepared(base, 1.8, 20.0, WORK / "pack_default")
    radii = radii_by_id(pack)
    info = json.loads((pack / "fsd.json").read_text())
    for s in (0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5):
        cfg = make_cfg(shear={"spinup_s": 50.0, "window_s": 150.0, "theta_start_deg": 24.0, "theta_stop_deg": 24.0},
                       numerics={"dt_safety": min(s, 0.2)}, output={"frames_per_window": 10})
        out = WORK / f"dt_{s}"
        row = {"check": "time-step sweep, theta 24 deg, 536 floes", "dt_safety": s}
        try:
            run = timed_shear(cfg, pack, out, config.RunGroup(1.8, 20.0, 6000.0, "A"),
                              extra={"dt_safety": s, "dt_safety_max": 10.0})
            steps, _ = reduce.reduce_run(out, info, cfg)
            row.update(status="ran", mu=float(steps.mu.iloc[0]), p_c_Pa=float(steps.p_c_Pa.iloc[0]),
                       v_top_mean=float(steps.v_top_mean.iloc[0]), max_overlap_over_r=max_overlap_ratio(out, radii),
                       cpu_s=sum(t for t, _, _ in loop_times(run["log"])))
        except LammpsError as exc:
            row.update(status="stopped: " + str(exc).splitlines()[1][:90])
        rows.append(row)


def highest_pressure_widest_fsd(rows):
    raw = {"fsd": {"total_area_m2": 1500.0**2, "d_min_m": 2.0, "d_max_box_fraction": 0.6},
           "sweep": {"alpha": [2.0], "beta_m": [200.0], "pressure_Pa": [60000.0], "version": ["A"]},
           "preparation": {"concentration_initial": 0.85, "concentration_final": 0.88, "compress_time_s": 20.0,
                           "relax_chunk_s": 5.0, "relax_pressure_tol": 10.0, "relax_speed_tol_m_s": 10.0},
           "numerics": {"stiffness_scale": 1.0, "dt_safety": 0.02},
           "shear": {"spinup_s": 4.0, "window_s": 4.0, "theta_start_deg": 24.0, "theta_stop_deg": 24.0},
           "output": {"frames_per_window": 4}}
    # Prepared with a softer contact (stiffness number 833, quick to relax), sheared at faithful stiffness.
    soft = make_cfg(**{**raw, "numerics": {"stiffness_scale": 1e-2}})
    pack = prepared(soft, 2.0, 200.0, WORK / "pack_widest")
    cfg = make_cfg(**raw)
    out = WORK / "widest_60kPa"
    row = {"check": "60 kPa, widest FSD (alpha 2, beta 200 m), k_n = E h, theta 24 deg", "dt_safety": 0.02}
    try:
        run = timed_shear(cfg, pack, out, config.RunGroup(2.0, 200.0, 60000.0, "A"))
        steps, _ = reduce.reduce_run(out, json.loads((pack / "fsd.json").read_text()), cfg)
        row.update(status="ran", mu=float(steps.mu.iloc[0]), p_c_Pa=float(steps.p_c_Pa.iloc[0]),
                   v_top_mean=float(steps.v_top_mean.iloc[0]),
                   max_overlap_over_r=max_overlap_ratio(out, radii_by_id(pack)),
                   cpu_s=sum(t for t, _, _ in loop_times(run["log"])), floes=json.loads(
                       (pack / "fsd.json").read_text())["n_floes"])
    except LammpsError as exc:
        row.update(status="stopped: " + str(exc).splitlines()[1][:90])
    rows.append(row)


def rapid_regime(rows):
    cfg = make_cfg(shear={"spinup_s": 50.0, "window_s": 150.0, "theta_start_deg": 30.0, "theta_stop_deg": 45.0,
                          "theta_step_deg": 5.0}, output={"frames_per_window": 10})
    pack = prepared(cfg, 1.8, 20.0, WORK / "pack_default")
    out = WORK / "rapid"
    try:
        timed_shear(cfg, pack, out, config.RunGroup(1.8, 20.0, 6000.0, "A"))
        steps, _ = reduce.reduce_run(out, json.loads((pack / "fsd.json").read_text()), cfg)
        for r in steps.itertuples():
            rows.append({"check": f"rapid regime, theta {r.theta_deg:g} deg", "dt_safety": 0.02, "status": "ran",
                         "mu": r.mu, "p_c_Pa": r.p_c_Pa, "v_top_mean": r.v_top_mean, "inertial_number": r.inertial_number,
                         "max_overlap_over_r": max_overlap_ratio(out, radii_by_id(pack))})
    except LammpsError as exc:
        rows.append({"check": "rapid regime", "status": "stopped: " + str(exc).splitlines()[1][:90]})


def main():
    if "--report-only" in sys.argv:
        write_report(json.loads((HERE / "results.json").read_text()))
        return
    rows: list[dict] = []
    dt_sweep(rows)
    rapid_regime(rows)
    highest_pressure_widest_fsd(rows)
    (HERE / "results.json").write_text(json.dumps(rows, indent=2, default=float))
    write_report(rows)


def write_report(rows):
    cols = ["check", "dt_safety", "status", "mu", "p_c_Pa", "v_top_mean", "inertial_number", "max_overlap_over_r", "cpu_s"]
    lines = ["# Stability of the shear cell", "",
             "Made by `make bench-stability` (`.venv/bin/python bench/stability/run.py`). The fast checks run with "
             "the tests: energy of a frictionless undamped disc gas over 1e5 steps, binary collisions for size "
             "ratios 1:1 to 1:1000, the pre-flight refusal of dt > 0.2 t_c and the blow-up guard "
             "(`inputs/include/guard.lmp`: contact overlap and kinetic-energy growth every 2 contact times, "
             "tests/test_guard.py). The rows below were measured with the former guard (a floe moving more than "
             "0.1 d_min in one step); the `max_overlap_over_r` column shows where the present one stands: its "
             "overlap limit is 0.52 of the smallest radius at stiffness number 800, 5 % at faithful stiffness.", "",
             "| " + " | ".join(cols) + " |", "| " + " | ".join("---" for _ in cols) + " |"]
    for r in rows:
        cells = []
        for c in cols:
            v = r.get(c, "")
            cells.append(f"{v:.4g}" if isinstance(v, float) else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "max_overlap_over_r: the largest overlap of any contact over the radius of its smaller floe, over "
              "all contact frames of the run.", "",
              "## Reading", "",
              "- Time step: the dense flowing cell runs stably up to dt = 0.3 t_c with mu and p^c within their "
              "noise of the dt = 0.01 t_c value; at 0.5 t_c the blow-up guard stops the run after a few dozen "
              "steps with its diagnosis. The pre-flight limit is set below, at 0.2 t_c.",
              "- Rapid regime (theta to 45 deg, I up to ~0.85): stable, but the largest overlaps reach ~40 % of "
              "the smaller floe's radius at the quick fidelity's stiffness number 800: collisions at tens of m/s "
              "overlap by v sqrt(m_eff/k_n), which a stiffness number set by the confining pressure does not "
              "bound. Rapid-regime points need a stiffer contact (standard or paper fidelity) for small overlaps.",
              "- Highest pressure on the widest FSD at faithful stiffness (k_n = E h, ~3600 floes of 2-700 m): "
              "stable, largest overlap below 1 % of a radius. Its 8 s of simulated time check stability only: "
              "the top body is still compacting the pack (p^c well below the 60 kPa target).",
              "", "Raw numbers: `results.json`."]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
