"""Engine cross-check: the same stress-controlled shear cell on LAMMPS (inputs/shear_wall.lmp)
and on LIGGGHTS 3.8 (inputs/liggghts/shear_wall.liggghts), with matched force laws
(linear spring, damping eta_n = gamma_n m_eff, Coulomb-capped tangential spring without
damping), the same prepared packs, the same time step; compared on mu, p^c and gamma_dot
over several independent packs. Writes results.json and README.md here; the report sets
each number beside the one before/ holds (commit 3af8421: the former blow-up guard and
block-averaged errors).

    make crosscheck        (needs the Debian package liggghts; resumable: finished runs are kept in work/)
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import LEAN_OUTPUTS, make_cfg, prepared, timed_shear, write_markdown  # noqa: E402

from floerheo import blocking, config, contact, reduce  # noqa: E402
from floerheo.lammps_run import REPO_ROOT  # noqa: E402

LIGGGHTS_DECK = REPO_ROOT / "inputs" / "liggghts" / "shear_wall.liggghts"

WORK = HERE / "work"
BEFORE = HERE / "before"
ALPHA, BETA, PRESSURE = 1.8, 20.0, 6000.0
THETAS = (18.0, 24.0)
SPINUP_S, WINDOW_S = 100.0, 300.0
REPLICAS = 3
RESTITUTION_MEDIAN_PAIR = 0.5
QUANTITIES = ("mu", "p_c_Pa", "gamma_dot_per_s")


def read_prepared(path: Path) -> pd.DataFrame:
    """Atoms of a LAMMPS write_data file (atom_style sphere) and its box."""
    lines = path.read_text().splitlines()
    box = {}
    for ln in lines:
        parts = ln.split()
        if len(parts) == 4 and parts[2].endswith("lo"):
            box[parts[2][0]] = (float(parts[0]), float(parts[1]))
    start = next(i for i, ln in enumerate(lines) if ln.startswith("Atoms")) + 2
    rows = []
    for ln in lines[start:]:
        if not ln.strip():
            break
        rows.append([float(v) for v in ln.split()[:7]])
    atoms = pd.DataFrame(rows, columns=["id", "type", "diameter", "density", "x", "y", "z"])
    return atoms, box


def liggghts_data(prepared_data: Path, out: Path, areal_density: float) -> None:
    """The pack as LIGGGHTS reads it: in 2d its density column is an areal density."""
    atoms, box = read_prepared(prepared_data)
    text = ["floerheo pack for LIGGGHTS", "", f"{len(atoms)} atoms", "3 atom types", ""]
    text += [f"{box[a][0]:.12g} {box[a][1]:.12g} {a}lo {a}hi" for a in "xyz"]
    text += ["", "Atoms", ""]
    text += [f"{int(r.id)} 2 {r.diameter:.12g} {areal_density:.8g} {r.x:.12g} {r.y:.12g} 0" for r in atoms.itertuples()]
    out.write_text("\n".join(text) + "\n")


def window_stats(phase, v_top, thickness, s_xx, s_yy, s_xy, L_x1, h):
    w = phase == 1
    st = reduce.stress_from_layer_sums(s_xx[w], s_yy[w], s_xy[w], L_x1 * thickness[w], h)
    p, s21 = st.p_c_Pa.to_numpy(), st.tau_c_Pa.to_numpy()
    gdot = v_top[w] / (thickness[w])  # the sheared layer's rate (both engines alike)
    return {"mu": s21.mean() / p.mean(), "mu_se": blocking.ratio_standard_error(s21, p),
            "p_c_Pa": p.mean(), "p_c_se": blocking.block_standard_error(p),
            "gamma_dot_per_s": gdot.mean(), "gamma_dot_se": blocking.block_standard_error(gdot)}


def run_lammps(cfg, pack, theta, gamma_n, out):
    run = timed_shear(cfg, pack, out, config.RunGroup(ALPHA, BETA, PRESSURE, "A"),
                      extra={"theta_start": theta, "n_theta": 1, "damping": "mass_velocity", "e_n": gamma_n,
                             "x_gamma_t": 0.0, "neighbor_style": "bin", "dump_frames": 0, "dump_contacts": 0},
                      publish=LEAN_OUTPUTS)
    cell, ts = run["cell"], run["run"].timeseries  # read through floerheo.results
    thickness = reduce.layer_thickness_m(ts.L_x2_m.to_numpy(), cell)
    stats = window_stats(ts.phase.to_numpy(), ts.v_top_m_s.to_numpy(), thickness, ts.S_xx_Nm.to_numpy(),
                         ts.S_yy_Nm.to_numpy(), ts.S_xy_Nm.to_numpy(), cell["L_x1_m"], cfg["floe"]["thickness_m"])
    return stats, cell


def run_liggghts(cfg, pack, theta, gamma_n, cell, out, deck: Path = LIGGGHTS_DECK):
    out.mkdir(parents=True, exist_ok=True)
    liggghts_data(pack / "prepared.data", out / "pack.data", cfg["floe"]["density_kg_m3"] * cfg["floe"]["thickness_m"])
    r_min = pd.read_csv(pack / "floes.csv").r_m.min()
    variables = {"data_in": "pack.data", "k_n": contact.normal_stiffness_N_m(cfg, PRESSURE),
                 "k_t": contact.tangential_stiffness_N_m(cfg, PRESSURE), "gamma_n": gamma_n,
                 "mu_g": cfg["floe"]["friction"], "dt": cell["dt_s"], "pressure": PRESSURE,
                 "h": cfg["floe"]["thickness_m"], "theta": theta, "n_spinup": cell["n_spinup"],
                 "n_window": cell["n_window"], "n_ts": cell["n_timeseries"], "frozen_fraction": 0.1,
                 "top_fraction": 0.1, "skin": r_min}
    cmd = ["stdbuf", "-o0", "liggghts", "-in", str(deck), "-log", "log.liggghts"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    if proc.returncode != 0 or "ERROR" in proc.stdout:
        raise RuntimeError(f"LIGGGHTS failed in {out}:\n{proc.stdout[-3000:]}")
    # The disc mass rho h pi r^2 must hold in LIGGGHTS too (its 2d density is areal).
    mass = float(proc.stdout.split("floerheo: total floe mass ")[1].split()[0])
    expected = float(np.sum(contact.disc_mass_kg(pd.read_csv(pack / "floes.csv").r_m, cfg)))
    if abs(mass / expected - 1) > 1e-6:
        raise RuntimeError(f"LIGGGHTS floe mass {mass} kg differs from the disc mass {expected} kg")
    ts = pd.read_csv(out / "timeseries.txt", sep=r"\s+", comment="#",
                     names=["phase", "v_top_m_s", "H_m", "S_xx_Nm", "S_yy_Nm", "S_xy_Nm"])
    return window_stats(ts.phase.to_numpy(), ts.v_top_m_s.to_numpy(), ts.H_m.to_numpy(), ts.S_xx_Nm.to_numpy(),
                        ts.S_yy_Nm.to_numpy(), ts.S_xy_Nm.to_numpy(), cell["L_x1_m"], cfg["floe"]["thickness_m"])


def binary_collisions() -> list[dict]:
    """Two-floe collisions in both engines (r = 2 m and 3 m, 1 m/s): the largest relative difference
    of the final velocities and spins, for sliding, sticking and damped contacts."""
    sys.path.insert(0, str(REPO_ROOT))
    from floerheo import lammps_run
    from floerheo.dumps import column, read_custom_dump

    r1, r2, v0, k_n, nu = 2.0, 3.0, 1.0, 2.4e6, 0.33
    k_t = k_n * 2 * (1 - nu**2) / ((2 - nu) * (1 + nu))
    m1, m2 = (460.0 * np.pi * r**2 for r in (r1, r2))
    omega0 = np.sqrt(k_n * (m1 + m2) / (m1 * m2))
    ln_e = np.log(0.5)
    cases = [("sliding throughout (mu_g 0.1, grazing b = 0.8), undamped", 0.0, 0.1, 0.8),
             ("sliding throughout, damped (e ~ 0.5)", 1.0, 0.1, 0.8),
             ("stick then slip (mu_g 0.5, b = 0.5), undamped", 0.0, 0.5, 0.5),
             ("stick then slip, damped", 1.0, 0.5, 0.5),
             ("sticking throughout (mu_g 5), damped", 1.0, 5.0, 0.5)]
    rows = []
    for label, damp, mu, b in cases:
        g = damp * 2 * omega0 * (-ln_e) / np.sqrt(np.pi**2 + ln_e**2)
        dt = np.pi / omega0 / 400
        n = int(3 * np.pi / omega0 / dt) + int(2e-3 * r1 / v0 / dt) + 20
        work = WORK / "collisions" / re.sub(r"[^a-z0-9]+", "_", label.lower())
        work.mkdir(parents=True, exist_ok=True)
        x1, y1 = -(r1 + r2) * np.sqrt(1 - b**2) - 1e-3 * r1, b * (r1 + r2)
        cmd = ["stdbuf", "-o0", "liggghts", "-in", str(REPO_ROOT / "inputs" / "liggghts" / "two_floes.liggghts"),
               "-log", "log.liggghts"]
        for k, v in dict(x1=x1, y1=y1, d1=2 * r1, d2=2 * r2, k_n=k_n, k_t=k_t, gamma_n=g, mu_g=mu, dt=dt, v0=v0,
                         n_steps=n).items():
            cmd += ["-var", k, repr(float(v))]
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True).stdout
        lig = np.array([float(x) for x in re.search(r"^RESULT (.*)$", out, re.M).group(1).split()])[2:]
        lmp_cmd = lammps_run.command(REPO_ROOT / "tests" / "decks" / "two_floes.lmp", {
            "inputs": str(REPO_ROOT / "inputs"), "r1": r1, "r2": r2, "v0": v0, "b": b, "e_n": g,
            "damping": "mass_velocity", "x_gamma_t": 0.0, "mu_g": mu, "stiffness_scale": k_n / 2.5e9,
            "dt_safety": dt / (np.pi * np.sqrt(m1 / 2 / k_n)), "n_steps": n})
        subprocess.run(lmp_cmd, cwd=work, check=True, capture_output=True)
        frames = read_custom_dump(work / "state.dump")
        last = {c: column(frames, c)[1][-1] for c in ("vx", "vy", "omegaz")}
        lmp = np.array([last["vx"][0], last["vy"][0], last["vx"][1], last["vy"][1], *last["omegaz"]])
        rows.append({"case": label, "max_rel_difference": float(np.max(np.abs(lig - lmp)) / np.max(np.abs(lmp)))})
    return rows


def main():
    if "--collisions-only" in sys.argv:
        coll = binary_collisions()
        (HERE / "collisions.json").write_text(json.dumps(coll, indent=2))
        write_report(pd.read_json(HERE / "results.json"))
        return
    if shutil.which("liggghts") is None:
        sys.exit("liggghts not found: apt-get install liggghts (Debian package, 3.8.0)")
    rows = []
    for rep in range(REPLICAS):
        cfg = make_cfg(sweep={"alpha": [ALPHA], "beta_m": [BETA], "pressure_Pa": [PRESSURE], "version": ["A"]},
                       fsd={"seed": 2000 + rep}, preparation={"concentration_initial": 0.78, "concentration_final": 0.83},
                       shear={"spinup_s": SPINUP_S, "window_s": WINDOW_S})
        pack = prepared(cfg, ALPHA, BETA, WORK / f"pack{rep}")
        # One damping rate gamma_n = eta / m_eff for all pairs: restitution 0.5 for two median floes.
        r_med = pd.read_csv(pack / "floes.csv").r_m.median()
        m_eff = float(contact.disc_mass_kg(r_med, cfg)) / 2
        omega0 = np.sqrt(contact.normal_stiffness_N_m(cfg, PRESSURE) / m_eff)
        ln_e = np.log(RESTITUTION_MEDIAN_PAIR)
        gamma_n = 2 * omega0 * (-ln_e) / np.sqrt(np.pi**2 + ln_e**2)
        for theta in THETAS:
            # Resumable: a finished (pack, theta) keeps both engines' rows on disk.
            done = WORK / f"rows_{rep}_{theta:g}.json"
            if not done.exists():
                lmp_stats, cell = run_lammps(cfg, pack, theta, gamma_n, WORK / f"lammps_{rep}_{theta:g}")
                lig_stats = run_liggghts(cfg, pack, theta, gamma_n, cell, WORK / f"liggghts_{rep}_{theta:g}")
                done.write_text(json.dumps([{"replica": rep, "theta_deg": theta, "engine": engine, **st}
                                            for engine, st in (("LAMMPS", lmp_stats), ("LIGGGHTS", lig_stats))]))
            rows += json.loads(done.read_text())
            print(rows[-2], rows[-1], flush=True)
    df = pd.DataFrame(rows)
    (HERE / "results.json").write_text(df.to_json(orient="records", indent=2))
    (HERE / "collisions.json").write_text(json.dumps(binary_collisions(), indent=2))
    write_report(df)


def paired(d: pd.DataFrame, q: str) -> dict:
    """Both engines' means ± standard errors over packs of ``q`` and their paired difference
    (per pack: its scatter over packs is its error), formatted for the table."""
    a = d[d.engine == "LAMMPS"].sort_values("replica")[q].to_numpy()
    b = d[d.engine == "LIGGGHTS"].sort_values("replica")[q].to_numpy()
    diff = b - a
    se_a, se_b = a.std(ddof=1) / np.sqrt(len(a)), b.std(ddof=1) / np.sqrt(len(b))
    se_d = diff.std(ddof=1) / np.sqrt(len(diff))
    return {"lammps": f"{a.mean():.4g} ± {se_a:.2g}", "liggghts": f"{b.mean():.4g} ± {se_b:.2g}",
            "diff": f"{diff.mean():+.3g} ± {se_d:.2g}",
            "within": "yes" if abs(diff.mean()) <= 2 * max(se_d, 1e-300) else "no"}


def relative_difference(df: pd.DataFrame, q: str) -> float:
    """LIGGGHTS minus LAMMPS over packs and theta, relative to LAMMPS's mean."""
    key = ["replica", "theta_deg"]
    lmp = df[df.engine == "LAMMPS"].sort_values(key)[q].to_numpy()
    lig = df[df.engine == "LIGGGHTS"].sort_values(key)[q].to_numpy()
    return float((lig - lmp).mean() / lmp.mean())


def write_report(df: pd.DataFrame):
    lines = ["# Engine cross-check: LAMMPS against LIGGGHTS on the shear cell", "",
             "Made by `make crosscheck` (`bench/crosscheck/run.py`). The default config's largest floe set "
             f"(alpha {ALPHA}, beta {BETA:g} m), p = {PRESSURE:g} Pa, version A, stiffness number 800, "
             f"{len(df.replica.unique())} independent packs, spin-up {SPINUP_S:g} s and window {WINDOW_S:g} s at each "
             "theta. Both engines run the same pack with the same time step and a matched law: linear normal spring "
             "with damping eta_n = gamma_n m_eff (LAMMPS `damping mass_velocity`, LIGGGHTS `hooke/stiffness`), "
             "gamma_n set for restitution 0.5 of two median floes, tangential spring with Coulomb cap and no "
             "tangential damping (LIGGGHTS does not cap it). Contact stress from the summed per-floe "
             "stress/atom of the sheared layer in both; gamma_dot here is V_top over the layer thickness.", "",
             "| theta [deg] | quantity | LAMMPS (mean ± s.e. over packs) | LIGGGHTS | difference | within 2 s.e. | "
             "LAMMPS before | LIGGGHTS before | difference before |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    before = pd.read_json(BEFORE / "results.json")
    for theta, d in df.groupby("theta_deg"):
        for q in QUANTITIES:
            now = paired(d, q)
            b = paired(before[before.theta_deg == theta], q)
            lines.append(f"| {theta:g} | {q} | {now['lammps']} | {now['liggghts']} | {now['diff']} | {now['within']} | "
                         f"{b['lammps']} | {b['liggghts']} | {b['diff']} |")
    d_mu, d_p, d_g = (relative_difference(df, q) for q in QUANTITIES)
    b_mu, b_p, b_g = (relative_difference(before, q) for q in QUANTITIES)
    coll_path = HERE / "collisions.json"
    if coll_path.exists():
        lines += ["", "## Binary collisions with the same law", "",
                  "Two floes (r = 2 m and 3 m, 1 m/s) in both engines, same dt; largest relative difference of the "
                  "final velocities and spins:", "", "| collision | max relative difference | before |",
                  "| --- | --- | --- |"]
        coll0 = {c["case"]: c["max_rel_difference"] for c in json.loads((BEFORE / "collisions.json").read_text())}
        lines += [f"| {c['case']} | {c['max_rel_difference']:.1e} | {coll0.get(c['case'], float('nan')):.1e} |"
                  for c in json.loads(coll_path.read_text())]
    outside = [f"{q} at {t:g} deg" for t, d in df.groupby("theta_deg") for q in QUANTITIES
               if paired(d, q)["within"] == "no"]
    outside0 = [f"{q} at {t:g} deg" for t, d in before.groupby("theta_deg") for q in QUANTITIES
                if paired(d, q)["within"] == "no"]
    lines += ["", "## Reading", "",
              f"Averaged over packs and theta, LIGGGHTS differs from LAMMPS by {100 * d_p:+.1f} % in p^c, "
              f"{100 * d_mu:+.1f} % in mu and {100 * d_g:+.0f} % in gamma_dot (before: {100 * b_p:+.1f} %, "
              f"{100 * b_mu:+.1f} % and {100 * b_g:+.0f} %). "
              + (f"Beyond twice their paired error now: {', '.join(outside)}. " if outside else
                 "Every paired difference is now within twice its error. ")
              + (f"Before: {', '.join(outside0)}. " if outside0 else "")
              + "The packs are prepared anew by the present preparation deck (with the blow-up guard), the LAMMPS "
              "runs carry the present guard and the default pair style (`floe2d` since the runs of \"before\", "
              "`granular` in them), and both decks pass the top force as numbers set per theta step; "
              + ("the difference that the former packs showed (less shear resistance and faster shear in LIGGGHTS) "
                 "does not recur on these packs, so with three packs it was not a resolved engine difference. "
                 if outside0 and not outside else "")
              + "The binary collisions locate what does differ: contacts that slide throughout are identical in "
              "the two engines to round-off, damped or not, so the normal law, the damping and the Coulomb cap "
              "match; as soon as a contact sticks, the results part by a few 1e-3 per collision (the elastic "
              "tangential spring, how its displacement history is accumulated and turned with the contact, is "
              "implemented differently). In creep (theta = 18 deg) gamma_dot is a small difference of large "
              "fluctuations and its relative error is large.", "",
              "Raw numbers: `results.json`, `collisions.json`; before: `before/`."]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    if "--report-only" in sys.argv:
        write_report(pd.read_json(HERE / "results.json"))
    else:
        main()
