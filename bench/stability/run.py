"""Long stability checks of the shear cell (the fast ones are tests/test_stability.py,
tests/test_contact.py and the guards in tests/test_shear.py). Writes results.json and README.md.

    .venv/bin/python bench/stability/run.py [--checks dt rapid widest cost]   (make bench-stability)

1. time-step sweep on the dense flowing cell: where accuracy degrades, where it blows up;
2. the sweep's highest pressure (60 kPa) on its widest floe set (alpha 2.0, beta 200 m,
   S_tot = 1500^2 m^2, d = 2 ... ~700 m) at faithful stiffness k_n = E h;
3. theta steps far into the rapid regime (to 45 deg);
4. the blow-up guard's cost: CPU of the sweep's cell with the guard every 2 t_c, with the
   former guard (inputs/ of commit FORMER_GUARD_COMMIT) and with none, alternated in one run.

Each row also gives the blow-up guard's check interval and soft-contact allowance as the
deck printed them (inputs/include/guard.lmp), and the report sets each row beside the one
before/results.json holds (commit 0ae39ae, measured with the former guard: overlap F_n / k_n
against r_min).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import cpu_seconds, loop_times, make_cfg, prepared, timed_shear, write_markdown  # noqa: E402

from floerheo import config, dumps, reduce, shear  # noqa: E402
from floerheo.contact import DT_SAFETY_MAX  # noqa: E402
from floerheo.lammps_run import INPUTS_DIR, LammpsError, run_deck  # noqa: E402

WORK = HERE / "work"
BEFORE = HERE / "before" / "results.json"
DT_PREFLIGHT_MAX = DT_SAFETY_MAX  # the pre-flight refusal
GUARD_LINE = re.compile(r"blow-up guard every (\d+) steps .*?contact overlap > max\(([0-9.eE+-]+) r_small, "
                        r"([0-9.eE+-]+) r_large\)")
FORMER_GUARD_COMMIT = "0ae39ae"  # overlap F_n / k_n from compute pair/local, against r_min


def guard_settings(log: Path) -> dict:
    """The guard's check interval [steps] and soft-contact allowance s [per larger radius] that a
    deck's log printed."""
    m = GUARD_LINE.search(log.read_text(errors="replace")) if log.exists() else None
    return {"guard_every_steps": int(m.group(1)), "guard_soft_per_r_large": float(m.group(3))} if m else {}


def guard_trace(path: Path) -> dict:
    """Largest overlap over all guard checks (guard.txt), per smaller radius and per its limit."""
    if not path.exists():
        return {}
    t = np.loadtxt(path, ndmin=2)
    return {"guard_max_over_r_small": float(t[:, 1].max()), "guard_max_over_limit": float(t[:, 2].max())}


def stopped(exc: LammpsError) -> dict:
    """Status of a run LAMMPS stopped: its first error line, and the guard settings of its kept log."""
    lines = str(exc).splitlines()
    error = next((ln for ln in lines if ln.startswith("ERROR")), lines[0])
    kept = re.search(r"; log: (\S+)$", lines[0])
    return {"status": "stopped: " + error[:90], **(guard_settings(Path(kept.group(1))) if kept else {})}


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
    base = make_cfg(shear_mode="wall", shear={"spinup_s": 50.0, "window_s": 150.0}, output={"frames_per_window": 10})
    pack = prepared(base, 1.8, 20.0, WORK / "pack_default")
    radii = radii_by_id(pack)
    info = json.loads((pack / "fsd.json").read_text())
    for s in (0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5):
        cfg = make_cfg(shear_mode="wall",
                       shear={"spinup_s": 50.0, "window_s": 150.0, "theta_start_deg": 24.0, "theta_stop_deg": 24.0},
                       numerics={"dt_safety": min(s, 0.2)}, output={"frames_per_window": 10})
        out = WORK / f"dt_{s}"
        row = {"check": f"time-step sweep, theta 24 deg, {info['n_floes']} floes", "dt_safety": s}
        try:
            run = timed_shear(cfg, pack, out, config.RunGroup(1.8, 20.0, 6000.0, "A"),
                              extra={"dt_safety": s, "dt_safety_max": 10.0, "guard_trace": 1},
                              publish=shear.output_names(cfg) + ["guard.txt"])
            steps, _ = reduce.reduce_run(out, info, cfg)
            row.update(status="ran", mu=float(steps.mu.iloc[0]), p_c_Pa=float(steps.p_c_Pa.iloc[0]),
                       v_top_mean=float(steps.v_top_mean.iloc[0]), max_overlap_over_r=max_overlap_ratio(out, radii),
                       cpu_s=sum(t for t, _, _ in loop_times(run["log"])))
            row.update(guard_settings(out / "log.lammps"), **guard_trace(out / "guard.txt"))
        except LammpsError as exc:
            row.update(stopped(exc))
        rows.append(row)


def highest_pressure_widest_fsd(rows):
    raw = {"shear_mode": "wall", "fsd": {"total_area_m2": 1500.0**2, "d_min_m": 2.0, "d_max_box_fraction": 0.6},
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
    info = json.loads((pack / "fsd.json").read_text())
    try:
        # Resumable: a finished run (its log ends with LAMMPS's total wall time) is reduced again, not rerun.
        log = out / "log.lammps"
        if not (log.exists() and "Total wall time" in log.read_text() and (out / "cell.json").exists()):
            timed_shear(cfg, pack, out, config.RunGroup(2.0, 200.0, 60000.0, "A"), extra={"guard_trace": 1},
                        publish=shear.output_names(cfg) + ["guard.txt"])
        log_text = log.read_text()
        row.update(status="ran", max_overlap_over_r=max_overlap_ratio(out, radii_by_id(pack)),
                   cpu_s=cpu_seconds(log_text), floes=info["n_floes"], **guard_settings(log),
                   **guard_trace(out / "guard.txt"))
        ts = dumps.read_timeseries(out / "timeseries.txt")
        row.update(p_c_Pa=float(reduce.layer_stress_series(ts[ts.phase == 1], dumps.read_cell(out / "cell.json"),
                                                           cfg["floe"]["thickness_m"]).p_c_Pa.mean()),
                   v_top_mean=float(ts[ts.phase == 1].v_top_m_s.mean()))
        try:
            steps, _ = reduce.reduce_run(out, info, cfg)
            row.update(mu=float(steps.mu.iloc[0]), p_c_Pa=float(steps.p_c_Pa.iloc[0]))
        except ValueError as exc:  # the reduction refuses a window it cannot measure; say why
            row.update(status="ran; reduction refused: " + str(exc).split(":")[0][:90])
    except LammpsError as exc:
        row.update(stopped(exc))
    rows.append(row)


def rapid_regime(rows):
    cfg = make_cfg(shear_mode="wall", shear={"spinup_s": 50.0, "window_s": 150.0, "theta_start_deg": 30.0, "theta_stop_deg": 45.0,
                          "theta_step_deg": 5.0}, output={"frames_per_window": 10})
    pack = prepared(cfg, 1.8, 20.0, WORK / "pack_default")
    out = WORK / "rapid"
    try:
        timed_shear(cfg, pack, out, config.RunGroup(1.8, 20.0, 6000.0, "A"), extra={"guard_trace": 1},
                    publish=shear.output_names(cfg) + ["guard.txt"])
        steps, _ = reduce.reduce_run(out, json.loads((pack / "fsd.json").read_text()), cfg)
        for r in steps.itertuples():
            rows.append({"check": f"rapid regime, theta {r.theta_deg:g} deg", "dt_safety": 0.02, "status": "ran",
                         "mu": r.mu, "p_c_Pa": r.p_c_Pa, "v_top_mean": r.v_top_mean, "inertial_number": r.inertial_number,
                         "max_overlap_over_r": max_overlap_ratio(out, radii_by_id(pack)),
                         **guard_settings(out / "log.lammps"), **guard_trace(out / "guard.txt")})
    except LammpsError as exc:
        rows.append({"check": "rapid regime", **stopped(exc)})


def former_inputs() -> Path:
    """The decks of FORMER_GUARD_COMMIT (its guard.lmp and the shear deck that includes it)."""
    folder = WORK / f"inputs_{FORMER_GUARD_COMMIT}"
    if not (folder / "inputs" / "shear_wall.lmp").exists():
        folder.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(HERE.parents[1]), "archive", FORMER_GUARD_COMMIT, "inputs"],
                                 capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    return folder / "inputs"


COST_REPEATS = 3  # alternated; the least CPU of each variant counts (others' jobs only add time)


def guard_cost(rows):
    cfg0 = make_cfg(shear_mode="wall", shear={"spinup_s": 50.0, "window_s": 150.0}, output={"frames_per_window": 10})
    pack = prepared(cfg0, 1.8, 20.0, WORK / "pack_default")
    radii = pd.read_csv(pack / "floes.csv").r_m
    # Off: one check after 1e6 contact times, i.e. never in this run (the start test still runs).
    variants = {"present": (INPUTS_DIR, {}), "former": (former_inputs(), {}),
                "off": (INPUTS_DIR, {"guard_contact_times": 1e6})}
    for s in (0.02, 0.2):
        cfg = make_cfg(shear_mode="wall",
                       shear={"spinup_s": 50.0, "window_s": 150.0, "theta_start_deg": 24.0, "theta_stop_deg": 24.0},
                       numerics={"dt_safety": s}, output={"frames_per_window": 10})
        v = {**shear.shear_variables(cfg, config.RunGroup(1.8, 20.0, 6000.0, "A"), radii),
             "dump_frames": 0, "dump_contacts": 0, "data_in": "prepared.data"}
        cpu = {name: [] for name in variants}
        settings = {}
        for _ in range(COST_REPEATS):
            for name, (inputs, extra) in variants.items():
                out = WORK / f"cost_{s}_{name}"
                run = run_deck(inputs / "shear_wall.lmp", {**v, **extra, "inputs": str(inputs)},
                               {"timeseries.txt": out / "timeseries.txt"}, out / "log.lammps",
                               inputs={"prepared.data": pack / "prepared.data"})
                cpu[name].append(cpu_seconds(run.log_text))
                if name == "present":
                    settings = guard_settings(out / "log.lammps")
        off = min(cpu["off"])
        rows.append({"check": f"guard cost, theta 24 deg, {len(radii)} floes", "dt_safety": s, "status": "ran",
                     "cpu_s": off, "cpu_guard_over_off": min(cpu["present"]) / off,
                     "cpu_former_guard_over_off": min(cpu["former"]) / off, **settings})


CHECKS = {"dt": dt_sweep, "rapid": rapid_regime, "widest": highest_pressure_widest_fsd, "cost": guard_cost}
PREFIXES = {"dt": "time-step sweep", "rapid": "rapid regime", "widest": "60 kPa",
            "cost": "guard cost"}  # how each check's rows begin


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--checks", nargs="+", choices=list(CHECKS), default=list(CHECKS),
                    help="which checks to run (rows of the others stay as results.json has them)")
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    if args.report_only:
        write_report(json.loads((HERE / "results.json").read_text()))
        return
    rows: list[dict] = []
    for name in args.checks:
        CHECKS[name](rows)
    # Resumable: the rows of checks not run now stay as results.json had them.
    kept = json.loads((HERE / "results.json").read_text()) if (HERE / "results.json").exists() else []
    rows = [r for r in kept if not r["check"].startswith(tuple(PREFIXES[n] for n in args.checks))] + rows
    order = list(PREFIXES.values())
    rows.sort(key=lambda r: next(i for i, pre in enumerate(order) if r["check"].startswith(pre)))
    (HERE / "results.json").write_text(json.dumps(rows, indent=2, default=float))
    write_report(rows)


def write_report(rows):
    cols = ["check", "dt_safety", "status", "mu", "p_c_Pa", "v_top_mean", "inertial_number", "max_overlap_over_r",
            "guard_max_over_limit", "guard_soft_per_r_large", "guard_every_steps", "cpu_s"]
    before = {row_key(r): r for r in json.loads(BEFORE.read_text())}
    cols_before = ["status", "mu", "v_top_mean", "max_overlap_over_r", "guard_overlap_limit_r_min"]
    table = [r for r in rows if not r["check"].startswith(PREFIXES["cost"])]
    lines = ["# Stability of the shear cell", "",
             "Made by `make bench-stability` (`.venv/bin/python bench/stability/run.py`). The fast checks run with "
             "the tests: energy of a frictionless undamped disc gas over 1e5 steps, binary collisions for size "
             "ratios 1:1 to 1:1000, the pre-flight refusal of dt > 0.2 t_c and the blow-up guard "
             "(`inputs/include/guard.lmp`, tests/test_guard.py). The rows below ran with the present guard: every "
             "2 binary contact times (`guard_every_steps`) it stops a run in which a contact overlaps by more than "
             "its own limit, max(5 % of its smaller floe's radius, `guard_soft_per_r_large` times its larger "
             "floe's radius; compute floe/overlap), or whose kinetic energy grew more than 10-fold since the last "
             "check. Columns marked *before* are the same rows as committed in " + FORMER_GUARD_COMMIT
             + " (`before/results.json`), measured with the former guard, whose overlap was F_n / k_n against "
             "one limit `guard_overlap_limit_r_min` radii of the smallest floe.", "",
             "| " + " | ".join(cols + [f"{c} before" for c in cols_before]) + " |",
             "| " + " | ".join("---" for _ in cols + cols_before) + " |"]

    def cell(v):
        return f"{v:.4g}" if isinstance(v, float) else str(v)

    for r in table:
        b = before.get(row_key(r), {})
        lines.append("| " + " | ".join(cell(r.get(c, "")) for c in cols) + " | "
                     + " | ".join(cell(b.get(c, "")) for c in cols_before) + " |")
    ran = {row_key(r) for r in table}
    for b in (b for key, b in before.items() if key not in ran):  # checks this run left out
        lines.append(f"| {b['check']} | {cell(b.get('dt_safety', ''))} | not rerun |" + " |" * (len(cols) - 3)
                     + " " + " | ".join(cell(b.get(c, "")) for c in cols_before) + " |")
    lines += ["", "max_overlap_over_r: the largest overlap of any contact over the radius of its smaller floe, over "
              "all contact frames of the run. guard_max_over_limit: the largest overlap of any contact over its "
              "own limit, over all the guard's checks (the guard trips above 1; empty where it stopped the run). "
              "inertial_number: the reduction's default, with the layer rate and the truncated d_a.",
              "", "## Reading", ""] + reading(rows, before) + cost_report(rows) + [
              "", "Raw numbers: `results.json`; before: `before/results.json`."]
    write_markdown(HERE, lines)


def cost_report(rows) -> list[str]:
    """The guard's cost rows as a table and a sentence."""
    cost = [r for r in rows if r["check"].startswith(PREFIXES["cost"])]
    if not cost:
        return []
    out = ["", "## Cost of the guard", "",
           f"CPU of one run of the sweep's cell (theta 24 deg, 50 s spin-up and 150 s window, no frames) with "
           f"the present guard every 2 t_c, with the former one (commit {FORMER_GUARD_COMMIT}: compute pair/local "
           f"re-evaluates every contact at each check) and with none, alternated {COST_REPEATS} times in one run "
           "of this script; the least CPU of each counts.", "",
           "| dt_safety | guard_every_steps | cpu_s without guard | present guard / none | former guard / none |",
           "| --- | --- | --- | --- | --- |"]
    out += [f"| {r['dt_safety']:g} | {r.get('guard_every_steps', '')} | {r['cpu_s']:.3g} | "
            f"{r['cpu_guard_over_off']:.3f} | {r['cpu_former_guard_over_off']:.3f} |" for r in cost]
    coarse = max(cost, key=lambda r: r["dt_safety"])
    out += ["", f"A check every 2 t_c is a check every {coarse.get('guard_every_steps', '?')} steps at dt = "
            f"{coarse['dt_safety']:g} t_c: there the former guard cost {100 * (coarse['cpu_former_guard_over_off'] - 1):+.0f} % "
            f"CPU (it re-evaluates every contact at each check, so its share grows as 1 / dt_safety), the present "
            f"one {100 * (coarse['cpu_guard_over_off'] - 1):+.0f} % (a pass over the neighbour list and the halt "
            "test). Timings on a shared machine: differences of 1-2 % are noise. The sweep's cpu_s above includes "
            "frames, contact frames and the guard's trace."]
    return out


def row_key(row: dict) -> tuple:
    """A row's check and time step, without the floe count (which a new pack may change)."""
    return re.sub(r", \d+ floes", "", row["check"]), row.get("dt_safety")


def reading(rows, before) -> list[str]:
    """The report's reading, its numbers taken from the table above."""
    out = []
    sweep = [r for r in rows if r["check"].startswith(PREFIXES["dt"])]
    if sweep:
        ran = [r for r in sweep if r["status"] == "ran"]
        ref = next(r for r in ran if r["dt_safety"] == min(x["dt_safety"] for x in ran))
        allowed = [r for r in ran if r["dt_safety"] <= DT_PREFLIGHT_MAX]
        spread = max(abs(r["mu"] - ref["mu"]) for r in allowed)
        text = (f"- Time step: up to the pre-flight limit dt = {DT_PREFLIGHT_MAX:g} t_c the dense flowing cell runs "
                f"with mu within {spread:.3f} of its dt = {ref['dt_safety']:g} t_c value ({ref['mu']:.3f}).")
        v_spread = max(abs(r["v_top_mean"] / ref["v_top_mean"] - 1) for r in allowed)
        for r in (r for r in sweep if r["dt_safety"] > DT_PREFLIGHT_MAX):
            b = before.get(row_key(r), {})
            if r["status"] != "ran":
                halt = re.search(r"on step (\d+) with value (\d+)", r["status"])
                why = (f"on step {halt.group(1)} ({int(halt.group(1)) * r['dt_safety']:g} t_c) with value "
                       f"{halt.group(2)}" + (", a contact beyond its limit" if int(halt.group(2)) & 1 else "")
                       if halt else r["status"])
                text += (f" At dt = {r['dt_safety']:g} t_c the guard stops it {why} (before: "
                         f"{b.get('status', 'not run')}"
                         + (f", mu = {b['mu']:.3f}, V_top = {b['v_top_mean']:.2f} m/s" if "mu" in b else "") + ").")
                continue
            # Off: mu or V_top beyond 1.5 times the spread of the allowed time steps.
            off = (abs(r["mu"] - ref["mu"]) > 1.5 * spread
                   or abs(r["v_top_mean"] / ref["v_top_mean"] - 1) > 1.5 * v_spread)
            text += (f" At dt = {r['dt_safety']:g} t_c (beyond the limit; before: {b.get('status', 'not run')}) the "
                     f"present guard lets the run through (mu = {r['mu']:.3f}, V_top = {r['v_top_mean']:.2f} m/s "
                     f"against {ref['v_top_mean']:.2f} m/s at dt = {ref['dt_safety']:g} t_c, largest overlap "
                     f"{r['max_overlap_over_r']:.2f} of a smaller floe's radius)"
                     + ("; the run is off, yet its contacts stay below their limits (at most "
                        f"{r.get('guard_max_over_limit', float('nan')):.2f} of it) and its kinetic energy never "
                        "grew 10-fold between checks, so only the pre-flight refusal of "
                        f"dt > {DT_PREFLIGHT_MAX:g} t_c keeps such a run from starting."
                        if off else f", within the spread of the allowed steps (its contacts at most "
                        f"{r.get('guard_max_over_limit', float('nan')):.2f} of their limits)."))
        allowed_guard = [r["guard_max_over_limit"] for r in allowed if "guard_max_over_limit" in r]
        if allowed_guard:
            text += (f" Up to dt = {DT_PREFLIGHT_MAX:g} t_c the guard's largest contact reached "
                     f"{max(allowed_guard):.2f} of its limit.")
        out.append(text)
    rapid = [r for r in rows if r["check"].startswith(PREFIXES["rapid"]) and r["status"] == "ran"]
    if rapid:
        out.append(f"- Rapid regime (theta to {max(float(r['check'].split()[-2]) for r in rapid):g} deg, I up to "
                   f"{max(r['inertial_number'] for r in rapid):.2f}): stable, the largest overlaps reach "
                   f"{max(r['max_overlap_over_r'] for r in rapid):.2f} of the smaller floe's radius at the quick "
                   "fidelity's stiffness number 800 (collisions at tens of m/s overlap by v sqrt(m_eff/k_n), which "
                   "a stiffness number set by the confining pressure does not bound); the guard's largest "
                   f"contact reached {rapid[0].get('guard_max_over_limit', float('nan')):.2f} of its limit "
                   f"(max(5 % r_small, {rapid[0].get('guard_soft_per_r_large', float('nan')):.3g} r_large)). "
                   "Rapid-regime points need a stiffer contact (standard or paper fidelity) for small overlaps.")
    widest = [r for r in rows if r["check"].startswith(PREFIXES["widest"])]
    for r in widest:
        if r["status"].startswith("ran"):
            refused = r["status"] != "ran"
            out.append(f"- Highest pressure on the widest FSD at faithful stiffness (k_n = E h, {r.get('floes', '?')} "
                       f"floes): stable, largest overlap {100 * r['max_overlap_over_r']:.1f} % of a radius (at "
                       f"most {r.get('guard_max_over_limit', float('nan')):.2f} of the guard's limit, whose 5 % floor "
                       "binds at this stiffness; before "
                       f"{100 * before.get(row_key(r), {}).get('max_overlap_over_r', float('nan')):.1f} %). Its 8 s of "
                       "simulated time check stability only: the top body is still compacting the pack (p^c "
                       f"{r['p_c_Pa']:.0f} Pa against the 60 kPa target"
                       + ("; from the summed stress/atom over the nominal layer), and the present reduction refuses "
                          "the window because the layer has no contact with the frozen bottom or with the rigid top "
                          "in the whole window, where the former one gave a mu." if refused else ")."))
        else:
            out.append(f"- Highest pressure on the widest FSD at faithful stiffness: {r['status']}.")
    if not widest:
        out.append("- Highest pressure on the widest FSD: not rerun here (the row shows the former numbers).")
    return out


if __name__ == "__main__":
    main()
