"""Contact pair styles and engines side by side on the same shear cell: pair_style granular
(the reference), pair_style floe2d (the floerheo plugin, the default) and LIGGGHTS 3.8, on the
same prepared pack, law, time step and steps (theta = 24 deg, version A, spin-up + window of the
default config), each in the former cell (top force by equal-style variables, fix enforce2d) and
in the lean cell the decks ship (the top force as numbers; no enforce2d with floe2d). Writes
engines.json here; run.py puts the table into README.md.

    .venv/bin/python bench/throughput/engines.py      (make bench-engines; LIGGGHTS rows need
                                                        the Debian package liggghts)

Cost per floe-step is the CPU time of the engine's timed loops (LAMMPS: its own per-loop CPU use;
LIGGGHTS: its run's CPU time less that of the same deck with no steps) per floe and step;
cost per contact-step is the Pair time per contact and step, the contacts counted in the
frames of a floe2d run (touching pairs the pair style evaluates: intra-layer pairs of the
frozen bottom and the rigid top are excluded from the lists). Packs: the default config's
largest set and the same FSD on 4x the area, prepared here; the published sets of ~9 000 and
~30 000 floes where the preparation or the paper-size benchmark has prepared them (read only).
"""

from __future__ import annotations

import json
import os
import platform
import re
import resource
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import LEAN_OUTPUTS, loop_cpu_seconds, loop_times, make_cfg, prepared, timed_shear  # noqa: E402
from crosscheck.run import LIGGGHTS_DECK, run_liggghts  # noqa: E402

from floerheo import config, contact, dumps  # noqa: E402
from floerheo.lammps_run import INPUTS_DIR  # noqa: E402

WORK = HERE / "work" / "engines"
THETA = 24.0
PRESSURE = 6000.0
ALPHA, BETA = 1.8, 20.0
MATCHED = "matched (mass_velocity, no tangential damping)"
DEFAULT_LAW = "default (coeff_restitution, x_gamma_t 0.5)"


@dataclass
class Pack:
    """A pack to time: prepared here (``area_m2`` of the default FSD) or copied from a
    prepared set of the preparation benchmark (``source``, a folder with prepared.data,
    floes.csv, fsd.json). Spin-up + window [s] and repeats are per pack: every variant runs
    ``repeats`` times in turn on this shared machine, the fastest kept."""

    label: str
    area_m2: float | None = None
    source: Path | None = None    # alpha~A/beta~B of a published set (see PREPARED_SETS)
    alpha: float = ALPHA
    beta: float = BETA
    spinup_s: float = 20.0
    window_s: float = 40.0
    repeats: int = 3


# Published floe sets prepared by the preparation benchmark, or by the paper-size benchmark (the
# same config and protocol: config/herman2022.yaml at the standard level), whichever has them.
PREPARED_SETS = [HERE.parent / "preparation" / "work" / "frictionless_then_friction",
                 HERE.parent / "paper_scale" / "work" / "results" / "paper_scale"]
# A shorter spin-up + window than the default config's 100 s + 300 s; the published sets have
# floes 3x smaller (a 3x shorter time step), so fewer seconds give as many steps.
PACKS = [
    Pack("default box 400^2 m^2", area_m2=400.0**2, repeats=12),
    Pack("box 800^2 m^2", area_m2=800.0**2, repeats=12),
    Pack("published alpha 1.4, beta 20 m", source=Path("alpha~1.4") / "beta~20", alpha=1.4,
         spinup_s=10.0, window_s=40.0, repeats=2),
    Pack("published alpha 2.0, beta 20 m", source=Path("alpha~2") / "beta~20", alpha=2.0,
         spinup_s=4.0, window_s=16.0, repeats=2),
]
# The former cell, as inputs/shear_wall.lmp and the LIGGGHTS deck ran before the lean cell:
# (text of the shipped deck, what the former deck had there); each text occurs once.
FORMER_FORCING = [
    ("fix drive top addforce 0.0 0.0 0.0", "fix drive top addforce v_fx_floe v_fy_floe 0.0"),
    ("  include ${inputs}/include/theta_step_forcing.lmp\n",  # its theta step without the per-step force
     "  variable theta_index equal $(v_k-1)\n  variable theta equal $(v_theta_start+(v_k-1)*v_theta_step)\n"),
]
FORMER_ENFORCE2D = [('if "${contact_pair} != floe2d" then "fix plane all enforce2d"', "fix plane all enforce2d")]
FORMER_LAMMPS = FORMER_FORCING + FORMER_ENFORCE2D
# The former cell's fixes besides: LAMMPS's nve/sphere disc and fix rigid single (the deck's
# reference fixes) instead of floe/nve2d and floe/plate, and the in-situ floe sums as the atom-style
# variables they were (former/: the two include files as they were, put into a copy of inputs/).
FORMER_INCLUDES = HERE / "former"


def former_inputs(work: Path) -> Path:
    """A copy of the decks' folder with the former in-situ includes (FORMER_INCLUDES) in it."""
    tree = work / "former_inputs"
    if tree.exists():
        shutil.rmtree(tree)
    shutil.copytree(INPUTS_DIR, tree)
    for path in FORMER_INCLUDES.glob("*.lmp"):
        shutil.copy(path, tree / "include" / path.name)
    return tree


def former_variables(work: Path) -> dict:
    return {"lammps_fixes": 1, "inputs": str(former_inputs(work))}
FORMER_LIGGGHTS = [("fix drive top addforce ${fx_floe} ${fy_floe} 0.0", "fix drive top addforce v_fx_floe v_fy_floe 0.0")]
# LIGGGHTS's 3d contact vectors keep z at 0 in a 2d pack too: its deck could drop enforce2d as
# floe2d's does; timed as a bound, the cell LIGGGHTS would run with that cut as well.
NO_ENFORCE2D_LIGGGHTS = [("fix plane all enforce2d\n", "")]
CELLS = {"former": "former (forcing by variables, enforce2d; LAMMPS: nve/sphere, fix rigid, in-situ sums by "
                   "atom-style variables)",
         "lean": "lean (forcing as numbers; floe2d: no enforce2d, floe/nve2d, floe/plate, compute "
                 "floe/layer_sums)",
         "lean, no enforce2d": "LIGGGHTS lean without its enforce2d"}
# (engine, pair style, law, cell) of every timed variant, in the order they run
VARIANTS = [
    ("LAMMPS", "granular", DEFAULT_LAW, "former"),  # the former default cell
    ("LAMMPS", "floe2d", DEFAULT_LAW, "lean"),  # the default cell
    ("LAMMPS", "granular", MATCHED, "lean"),
    ("LAMMPS", "floe2d", MATCHED, "former"),
    ("LAMMPS", "floe2d", MATCHED, "lean"),
    ("LIGGGHTS 3.8", "gran hooke/stiffness", MATCHED, "former"),
    ("LIGGGHTS 3.8", "gran hooke/stiffness", MATCHED, "lean"),
    ("LIGGGHTS 3.8", "gran hooke/stiffness", MATCHED, "lean, no enforce2d"),
]


def variant_deck(deck: Path, edits: list[tuple[str, str]], path: Path) -> Path:
    """``deck`` with each (text, replacement) of ``edits`` applied, written to ``path``."""
    text = deck.read_text()
    for old, new in edits:
        if text.count(old) != 1:
            raise SystemExit(f"{deck}: expected one {old!r}, found {text.count(old)}: update {__file__}")
        text = text.replace(old, new)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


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


class CpuShare:
    """CPU time (``cpu``, user + system of waited-for children) and CPU time / wall time
    (``share``) of the engine processes run inside a ``with`` block."""

    def __enter__(self):
        self.t0, self.r0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
        return self

    def __exit__(self, *exc):
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        self.cpu = (r.ru_utime - self.r0.ru_utime) + (r.ru_stime - self.r0.ru_stime)
        self.share = min(1.0, self.cpu / (time.perf_counter() - self.t0))


def liggghts_loop_cpu(base, folder, gamma_n, cell, out, deck) -> tuple[float, float]:
    """Core-seconds of LIGGGHTS's timed loops, and its process's CPU share: the CPU time of the
    run less that of the same deck with no steps (its start: reading the pack, setting up).
    LIGGGHTS prints no per-loop CPU use, and its process idles for part of its start (0.3 s
    of a 0.4 s start measured here), so its loops' wall time times the process's CPU share
    (what this benchmark took before) charged it 0.65-0.86 of its loops' cost."""
    with CpuShare() as start:
        run_liggghts(base, folder, THETA, gamma_n, {**cell, "n_spinup": 0, "n_window": 0}, out / "start", deck=deck)
    with CpuShare() as full:
        run_liggghts(base, folder, THETA, gamma_n, cell, out, deck=deck)
    return max(full.cpu - start.cpu, 0.0), full.share


def _row(engine, pair, law, pack_label, log, mpi_tasks, contacts, cell="lean", loop_cpu: float | None = None):
    """One timed run's core-seconds of its timed loops: LAMMPS's own CPU use of each loop
    (printed after it), or, for LIGGGHTS (which prints none), ``loop_cpu`` (liggghts_loop_cpu)."""
    loops = [lt for lt in loop_times(log) if lt[1] > 0]
    steps = sum(lt[1] for lt in loops)
    wall = mpi_tasks * sum(lt[0] for lt in loops)
    own = [cpu for cpu, n in loop_cpu_seconds(log) if n > 0]
    if len(own) == len(loops):
        seconds = mpi_tasks * sum(own)  # core-seconds
    elif loop_cpu is not None:
        seconds = loop_cpu
    else:
        raise ValueError(f"{engine}: no per-loop CPU use in its log and no loop CPU measured")
    atoms = loops[-1][2]
    sections = {k: mpi_tasks * v for k, v in _timing_sections(log).items()}
    if "Modify" not in sections and "Other" in sections:
        sections["Modify"] = sections.pop("Other")  # LIGGGHTS 3.8 books its fixes under Other
    total = sum(sections.values()) or float("nan")
    pair_seconds = sections.get("Pair", np.nan) * seconds / wall  # the section's wall time, as core-time
    return {"pack": pack_label, "engine": engine, "pair": pair, "law": law, "cell": cell, "mpi_tasks": mpi_tasks,
            "atoms": atoms, "steps": steps, "seconds": seconds, "wall_seconds": wall, "cpu_share": seconds / wall,
            "ns_per_floe_step": 1e9 * seconds / (steps * atoms),
            "contacts": contacts, "ns_per_contact_step": 1e9 * pair_seconds / (steps * contacts),
            "percent": {k: 100 * sections.get(k, np.nan) / total for k in ("Pair", "Neigh", "Comm", "Modify")}}


def _damping_rate(cfg, pack) -> float:
    """gamma_n = eta_n / m_eff of the matched law: restitution 0.5 for two median floes [1/s]
    (as bench/crosscheck)."""
    r_med = pd.read_csv(pack / "floes.csv").r_m.median()
    m_eff = float(contact.disc_mass_kg(r_med, cfg)) / 2
    omega0 = np.sqrt(contact.normal_stiffness_N_m(cfg, PRESSURE) / m_eff)
    ln_e = np.log(0.5)
    return float(2 * omega0 * (-ln_e) / np.sqrt(np.pi**2 + ln_e**2))


def pack_folder(pack: Pack) -> Path | None:
    """The prepared pack's folder: prepared here, or copied from the preparation benchmark's
    (None while that one has not prepared it yet)."""
    work = pack_dir(pack.label)
    if pack.source is None:
        sweep = {"alpha": [pack.alpha], "beta_m": [pack.beta], "pressure_Pa": [PRESSURE], "version": ["A"]}
        return prepared(make_cfg(sweep=sweep, fsd={"total_area_m2": pack.area_m2}), pack.alpha, pack.beta, work)
    if not (work / "prepared.data").exists():
        found = published_set(pack.source)
        if found is None:
            return None
        work.mkdir(parents=True, exist_ok=True)
        for name, src in zip(("floes.csv", "fsd.json", "prepared.data"), found):  # prepared.data last
            shutil.copy(src, work / name)
    return work


def published_set(source: Path) -> tuple[Path, Path, Path] | None:
    """floes.csv, fsd.json and prepared.data of a published set in the first of PREPARED_SETS that
    has it (the preparation benchmark keeps the three together, the workflow's results apart)."""
    for root in PREPARED_SETS:
        together = [root / source / name for name in ("floes.csv", "fsd.json", "prepared.data")]
        apart = [root / "floes" / source / "floes.csv", root / "floes" / source / "fsd.json",
                 root / "prepared" / source / "prepared.data"]
        for files in (together, apart):
            if all(f.exists() for f in files):
                return tuple(files)
    return None


def run_pack(pack: Pack, folder: Path, with_liggghts: bool) -> list[dict]:
    """Every variant on one pack, pack.repeats times in turn (the machine is shared: the
    fastest repeat of each is kept, the least disturbed)."""
    sweep = {"alpha": [pack.alpha], "beta_m": [pack.beta], "pressure_Pa": [PRESSURE], "version": ["A"]}
    shear_s = {"spinup_s": pack.spinup_s, "window_s": pack.window_s}
    base = make_cfg(sweep=sweep, shear=shear_s)
    group = config.RunGroup(pack.alpha, pack.beta, PRESSURE, "A")
    gamma_n = _damping_rate(base, folder)
    lean = {"theta_start": THETA, "n_theta": 1, "dump_contacts": 0, "timeseries_per_window": 10}
    laws = {DEFAULT_LAW: {}, MATCHED: {"damping": "mass_velocity", "e_n": gamma_n, "x_gamma_t": 0.0}}
    work = pack_dir(pack.label)
    decks = {("LAMMPS", "lean"): INPUTS_DIR / "shear_wall.lmp", ("LIGGGHTS 3.8", "lean"): LIGGGHTS_DECK,
             ("LAMMPS", "former"): variant_deck(INPUTS_DIR / "shear_wall.lmp", FORMER_LAMMPS,
                                                work / "former" / "shear_wall.lmp"),
             ("LIGGGHTS 3.8", "former"): variant_deck(LIGGGHTS_DECK, FORMER_LIGGGHTS,
                                                      work / "former" / "shear_wall.liggghts"),
             ("LIGGGHTS 3.8", "lean, no enforce2d"): variant_deck(LIGGGHTS_DECK, NO_ENFORCE2D_LIGGGHTS,
                                                                  work / "no_enforce2d" / "shear_wall.liggghts")}
    # the contacts: frames of one floe2d run
    out = work / "contacts"
    # (the timed runs' frame interval, so that LIGGGHTS, which takes this run's cell, runs their steps)
    run = timed_shear(base, folder, out, group, extra={**lean, "dump_frames": 1},
                      publish=LEAN_OUTPUTS + ["frames_0.dump"])
    cell = run["cell"]
    contacts = _contacts(out / "frames_0.dump", cell["L_x1_m"])
    best: dict[tuple, dict] = {}
    for _ in range(pack.repeats):
        for engine, pair, law, which in VARIANTS:
            law_name = "matched" if law == MATCHED else "default"
            out = work / re.sub(r"[^a-z0-9]+", "_", f"{engine} {pair} {law_name} {which}".lower())
            deck = decks[(engine, which)]
            if engine == "LAMMPS":
                cfg = make_cfg(sweep=sweep, shear=shear_s, numerics={"contact_pair": pair})
                former = former_variables(out) if which == "former" else {}
                run = timed_shear(cfg, folder, out, group, extra={**lean, **laws[law], "dump_frames": 0, **former},
                                  publish=LEAN_OUTPUTS, deck=deck)
                log = run["log"]
            elif with_liggghts:
                loop_cpu, _ = liggghts_loop_cpu(base, folder, gamma_n, cell, out, deck)
                log = (out / "log.liggghts").read_text()
                _keep(best, _row(engine, pair, law, pack.label, log, 1, contacts, which, loop_cpu))
                continue
            else:
                continue
            _keep(best, _row(engine, pair, law, pack.label, log, 1, contacts, which))
        if pack.source is not None:    # the published sizes: the default cell on 2 ranks too
            cfg = make_cfg(sweep=sweep, shear=shear_s, numerics={"contact_pair": "floe2d"})
            out = work / "lammps_floe2d_default_lean_2_ranks"
            run = timed_shear(cfg, folder, out, group, extra={**lean, "dump_frames": 0}, publish=LEAN_OUTPUTS,
                              mpi_tasks=2)
            _keep(best, _row("LAMMPS", "floe2d", DEFAULT_LAW, pack.label, run["log"], 2, contacts))
    return list(best.values())


def pack_dir(label: str) -> Path:
    return WORK / re.sub(r"[^a-z0-9]+", "_", label.lower())


def keep_fastest(best: dict, key, row: dict) -> None:
    """Keep the fastest repeat of each variant (``key``) in ``best``, with every repeat's
    ns / floe-step in turn (``rounds``: the k-th entries of two variants ran in the same round)."""
    rounds = best.get(key, {}).get("rounds", []) + [row["ns_per_floe_step"]]
    if key not in best or row["seconds"] < best[key]["seconds"]:
        best[key] = row
    best[key]["repeats"], best[key]["rounds"] = len(rounds), rounds


def _keep(best: dict, row: dict) -> None:
    keep_fastest(best, (row["engine"], row["pair"], row["law"], row["cell"], row["mpi_tasks"]), row)
    print(row["engine"], row["pair"], row["law"], row["cell"], f"{row['mpi_tasks']} rank(s)",
          f"{row['ns_per_floe_step']:.1f} ns/floe-step",
          f"(CPU share {row['cpu_share']:.2f})", flush=True)


def main():
    with_liggghts = shutil.which("liggghts") is not None
    if not with_liggghts:
        print("liggghts not found (apt-get install liggghts): LIGGGHTS rows left out", flush=True)
    load = [os.getloadavg()[1]]
    rows, not_measured = [], []
    for pack in PACKS:
        folder = pack_folder(pack)
        if folder is None:
            not_measured.append(pack.label)
            print(f"{pack.label}: not prepared yet ({pack.source / 'prepared.data'} missing): left out", flush=True)
            continue
        rows += run_pack(pack, folder, with_liggghts)
        load.append(os.getloadavg()[1])
    result = {"machine": f"{platform.machine()}, {platform.node()}", "theta_deg": THETA, "rows": rows,
              "load_average_5min": load, "cores": os.cpu_count(), "not_measured": not_measured,
              "cells": CELLS}
    (HERE / "engines.json").write_text(json.dumps(result, indent=2))
    import run as report  # noqa: E402 (bench/throughput/run.py writes README.md)

    report.write_report(json.loads((HERE / "results.json").read_text()))


if __name__ == "__main__":
    main()
