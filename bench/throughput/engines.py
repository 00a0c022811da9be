"""Contact pair styles and engines side by side on the same shear cell: pair_style granular
(the reference), pair_style floe2d (the floerheo plugin) and LIGGGHTS 3.8, on the same prepared
pack, law, time step and steps (theta = 24 deg, version A, spin-up + window of the default
config). Writes engines.json here; run.py puts the table into README.md.

    .venv/bin/python bench/throughput/engines.py      (make bench-engines; LIGGGHTS rows need
                                                        the Debian package liggghts)

Cost per floe-step is the engine's `Loop time` (all timed loops of the run) per floe and step;
cost per contact-step is the Pair time per contact and step, the contacts counted in the
granular run's frames (touching pairs the pair style evaluates: intra-layer pairs of the frozen
bottom and the rigid top are excluded from the lists).
"""

from __future__ import annotations

import json
import os
import platform
import re
import shutil
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import LEAN_OUTPUTS, loop_times, make_cfg, prepared, timed_shear  # noqa: E402
from crosscheck.run import run_liggghts  # noqa: E402

from floerheo import config, contact, dumps  # noqa: E402

WORK = HERE / "work" / "engines"
THETA = 24.0
PRESSURE = 6000.0
ALPHA, BETA = 1.8, 20.0
# (label, total area [m^2]): the default config's largest set, and the same FSD on 4x the area
PACKS = [("default box 400^2 m^2", 400.0**2), ("box 800^2 m^2", 800.0**2)]
MATCHED = "matched (mass_velocity, no tangential damping)"
DEFAULT_LAW = "default (coeff_restitution, x_gamma_t 0.5)"
# A shorter spin-up + window than the default config's 100 s + 300 s: every variant is run
# REPEATS times in turn on this shared machine.
SPINUP_S, WINDOW_S = 20.0, 40.0
REPEATS = 3


def _timing_sections(log: str) -> dict:
    """Seconds per task (Pair, Neigh, Comm, Modify, ...) summed over every timed loop of a log:
    LAMMPS's 'Section | min time | avg time | ...' table or LIGGGHTS's 'Pair  time (%) = t (p)'."""
    out: dict[str, float] = {}
    for section in log.split("MPI task timing breakdown")[1:]:
        for line in section.splitlines()[3:10]:
            parts = [p.strip() for p in line.split("|")]
            if len(parts) == 6:
                out[parts[0]] = out.get(parts[0], 0.0) + float(parts[2])
    for name, t in re.findall(r"^(\w+)\s+time \(%\) = ([0-9.eE+-]+)", log, re.M):
        out[name] = out.get(name, 0.0) + float(t)
    return out


def _contacts(frames_path: Path, L_x1_m: float) -> float:
    """Mean number of touching pairs the pair style evaluates, over the frames of a run."""
    counts = []
    for fr in dumps.read_frames(frames_path):
        y = fr.y_m - fr.y_m.min()
        span = 4 * (y.max() + 2 * fr.radius_m.max())
        tree = cKDTree(np.c_[np.mod(fr.x_m, L_x1_m), y], boxsize=[L_x1_m, span])
        pairs = tree.query_pairs(2 * fr.radius_m.max(), output_type="ndarray")
        i, j = pairs[:, 0], pairs[:, 1]
        d = tree.data[i] - tree.data[j]
        d[:, 0] -= L_x1_m * np.round(d[:, 0] / L_x1_m)
        touching = np.hypot(d[:, 0], d[:, 1]) < fr.radius_m[i] + fr.radius_m[j]
        same_layer = (fr.types[i] == fr.types[j]) & (fr.types[i] != 2)
        counts.append(int(np.sum(touching & ~same_layer)))
    return float(np.mean(counts))


def _row(engine, pair, law, pack_label, log, mpi_tasks, contacts):
    loops = [lt for lt in loop_times(log) if lt[1] > 0]
    seconds = mpi_tasks * sum(lt[0] for lt in loops)  # core-seconds
    steps = sum(lt[1] for lt in loops)
    atoms = loops[-1][2]
    sections = {k: mpi_tasks * v for k, v in _timing_sections(log).items()}
    if "Modify" not in sections and "Other" in sections:
        sections["Modify"] = sections.pop("Other")  # LIGGGHTS 3.8 books its fixes under Other
    total = sum(sections.values()) or float("nan")
    return {"pack": pack_label, "engine": engine, "pair": pair, "law": law, "mpi_tasks": mpi_tasks, "atoms": atoms,
            "steps": steps, "seconds": seconds, "ns_per_floe_step": 1e9 * seconds / (steps * atoms),
            "contacts": contacts, "ns_per_contact_step": 1e9 * sections.get("Pair", np.nan) / (steps * contacts),
            "percent": {k: 100 * sections.get(k, np.nan) / total for k in ("Pair", "Neigh", "Comm", "Modify")}}


def _damping_rate(cfg, pack) -> float:
    """gamma_n = eta_n / m_eff of the matched law: restitution 0.5 for two median floes [1/s]
    (as bench/crosscheck)."""
    r_med = pd.read_csv(pack / "floes.csv").r_m.median()
    m_eff = float(contact.disc_mass_kg(r_med, cfg)) / 2
    omega0 = np.sqrt(contact.normal_stiffness_N_m(cfg, PRESSURE) / m_eff)
    ln_e = np.log(0.5)
    return float(2 * omega0 * (-ln_e) / np.sqrt(np.pi**2 + ln_e**2))


def run_pack(label: str, area_m2: float, with_liggghts: bool) -> list[dict]:
    """Every variant on one pack, REPEATS times in turn (the machine is shared: the fastest
    repeat of each is kept, the least disturbed)."""
    sweep = {"alpha": [ALPHA], "beta_m": [BETA], "pressure_Pa": [PRESSURE], "version": ["A"]}
    sections = {"sweep": sweep, "fsd": {"total_area_m2": area_m2}, "shear": {"spinup_s": SPINUP_S, "window_s": WINDOW_S}}
    base = make_cfg(**sections)
    work = pack_dir(label)
    pack = prepared(base, ALPHA, BETA, work)
    group = config.RunGroup(ALPHA, BETA, PRESSURE, "A")
    gamma_n = _damping_rate(base, pack)
    lean = {"theta_start": THETA, "n_theta": 1, "dump_contacts": 0, "timeseries_per_window": 10}
    laws = {DEFAULT_LAW: {}, MATCHED: {"damping": "mass_velocity", "e_n": gamma_n, "x_gamma_t": 0.0}}
    # the contacts: frames of one granular run
    out = work / "contacts"
    run = timed_shear(make_cfg(**sections), pack, out, group,
                      extra={**lean, "dump_frames": 1, "frames_per_window": 4},
                      publish=LEAN_OUTPUTS + ["frames_0.dump"])
    cell = run["cell"]
    contacts = _contacts(out / "frames_0.dump", cell["L_x1_m"])
    best: dict[tuple, dict] = {}
    for rep in range(REPEATS):
        for law, law_vars in laws.items():
            for pair in ("granular", "floe2d"):
                cfg = make_cfg(**sections, numerics={"contact_pair": pair})
                out = work / f"{pair}_{'matched' if law == MATCHED else 'default'}"
                run = timed_shear(cfg, pack, out, group, extra={**lean, **law_vars, "dump_frames": 0},
                                  publish=LEAN_OUTPUTS)
                _keep(best, _row("LAMMPS", pair, law, label, run["log"], 1, contacts))
        if with_liggghts:
            out = work / "liggghts_matched"
            run_liggghts(base, pack, THETA, gamma_n, cell, out)
            _keep(best, _row("LIGGGHTS 3.8", "gran hooke/stiffness", MATCHED, label,
                             (out / "log.liggghts").read_text(), 1, contacts))
    return list(best.values())


def pack_dir(label: str) -> Path:
    return WORK / re.sub(r"[^a-z0-9]+", "_", label.lower())


def _keep(best: dict, row: dict) -> None:
    key = (row["engine"], row["pair"], row["law"])
    row["repeats"] = best.get(key, {}).get("repeats", 0) + 1
    if key not in best or row["seconds"] < best[key]["seconds"]:
        best[key] = row
    else:
        best[key]["repeats"] = row["repeats"]
    print(row["engine"], row["pair"], row["law"], f"{row['ns_per_floe_step']:.1f} ns/floe-step", flush=True)


def main():
    with_liggghts = shutil.which("liggghts") is not None
    if not with_liggghts:
        print("liggghts not found (apt-get install liggghts): LIGGGHTS rows left out", flush=True)
    load_before = os.getloadavg()[1]
    rows = [r for label, area in PACKS for r in run_pack(label, area, with_liggghts)]
    result = {"machine": f"{platform.machine()}, {platform.node()}", "theta_deg": THETA, "rows": rows,
              "load_average_5min": [load_before, os.getloadavg()[1]], "cores": os.cpu_count()}
    (HERE / "engines.json").write_text(json.dumps(result, indent=2))
    import run as report  # noqa: E402 (bench/throughput/run.py writes README.md)

    report.write_report(json.loads((HERE / "results.json").read_text()))


if __name__ == "__main__":
    main()
