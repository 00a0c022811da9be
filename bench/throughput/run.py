"""Engine throughput: floe-steps per second per core of the shear cell against
LAMMPS's own granular benchmark in.chute (32 000 monodisperse grains), in one run,
with bin and multi neighbour lists. Writes results.json and README.md here.

    .venv/bin/python bench/throughput/run.py        (make bench-throughput)
"""

from __future__ import annotations

import importlib.util
import json
import platform
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import LEAN_OUTPUTS, loop_times, make_cfg, prepared, timed_shear, write_markdown  # noqa: E402

from floerheo import config  # noqa: E402
from floerheo.lammps_run import lmp_executable  # noqa: E402

WORK = HERE / "work"


def chute() -> dict:
    bench = Path(importlib.util.find_spec("lammps").submodule_search_locations[0]) / "share" / "lammps" / "bench"
    work = WORK / "chute"
    work.mkdir(parents=True, exist_ok=True)
    for name in ("in.chute", "data.chute"):
        shutil.copy(bench / name, work / name)
    # Longer than the shipped 100 steps, for a steadier timing.
    text = (work / "in.chute").read_text().replace("run             100", "run             1000")
    (work / "in.chute").write_text(text)
    subprocess.run([lmp_executable(), "-in", "in.chute", "-log", "log.lammps", "-screen", "none"], cwd=work, check=True)
    seconds, steps, atoms = loop_times((work / "log.lammps").read_text())[-1]
    return {"case": "in.chute (LAMMPS bench, 3d, gran/hooke/history)", "atoms": atoms, "steps": steps,
            "seconds": seconds, "ns_per_atom_step": 1e9 * seconds / (steps * atoms)}


def breakdown(log: str) -> dict:
    """Share of the last run's time per LAMMPS task (Pair, Neigh, Comm, Modify, Output, Other) [%]."""
    section = log.rsplit("MPI task timing breakdown", 1)[-1]
    out = {}
    for line in section.splitlines()[3:10]:
        parts = [p.strip() for p in line.split("|")]
        if len(parts) == 6:
            out[parts[0]] = float(parts[5])
    return out


def shear_cell(label, alpha, beta, cfg_sections, neighbor, mpi_tasks=1) -> dict:
    cfg = make_cfg(**cfg_sections, numerics={**cfg_sections.get("numerics", {}), "neighbor": neighbor})
    pack = prepared(make_cfg(**cfg_sections), alpha, beta, WORK / label)
    # One theta step in the dense flowing regime, no frames: the engine's cost only.
    group = config.RunGroup(alpha, beta, cfg["sweep"]["pressure_Pa"][0], "A")
    run = timed_shear(cfg, pack, WORK / label / f"shear_{neighbor}_{mpi_tasks}", group,
                      extra={"theta_start": 24.0, "n_theta": 1, "frames_per_window": 4, "timeseries_per_window": 10,
                             "dump_frames": 0, "dump_contacts": 0}, mpi_tasks=mpi_tasks, publish=LEAN_OUTPUTS)
    dt = run["cell"]["dt_s"]
    # Spin-up then window: time the window (a dense sheared state).
    seconds, steps, atoms = loop_times(run["log"])[-1]
    seconds *= mpi_tasks  # core-seconds
    builds = [int(x) for x in re.findall(r"Neighbor list builds = (\d+)", run["log"])][-1]
    radii = pd.read_csv(pack / "floes.csv").r_m
    return {"case": f"shear cell, {label}", "neighbor": neighbor, "mpi_tasks": mpi_tasks, "atoms": atoms,
            "breakdown_percent": breakdown(run["log"]), "steps": steps, "seconds": seconds,
            "ns_per_atom_step": 1e9 * seconds / (steps * atoms), "dt_s": dt, "neighbor_builds": builds,
            "d_min_m": 2 * radii.min(), "d_max_m": 2 * radii.max()}


def main():
    if "--report-only" in sys.argv:
        write_report(json.loads((HERE / "results.json").read_text()))
        return
    WORK.mkdir(parents=True, exist_ok=True)
    rows = [chute()]
    default = {"shear": {"spinup_s": 50.0, "window_s": 100.0}}
    rows.append(shear_cell("default largest (alpha 1.8, beta 20 m)", 1.8, 20.0, default, "multi"))
    rows.append(shear_cell("default largest (alpha 1.8, beta 20 m)", 1.8, 20.0, default, "bin"))
    paper = {"fsd": {"total_area_m2": 1500.0**2, "d_min_m": 2.0, "d_max_box_fraction": 0.6},
             "preparation": {"concentration_initial": 0.85, "concentration_final": 0.88, "compress_time_s": 20.0,
                             "relax_chunk_s": 5.0, "relax_pressure_tol": 100.0, "relax_speed_tol_m_s": 10.0},
             "shear": {"spinup_s": 2.0, "window_s": 4.0}}
    rows.append(shear_cell("paper size (alpha 1.4, beta 20 m)", 1.4, 20.0, paper, "multi"))
    rows.append(shear_cell("paper size (alpha 1.4, beta 20 m)", 1.4, 20.0, paper, "bin"))
    rows.append(shear_cell("paper size (alpha 1.4, beta 20 m)", 1.4, 20.0, paper, "multi", mpi_tasks=2))
    rows.append(shear_cell("paper size (alpha 2.0, beta 20 m)", 2.0, 20.0, paper, "multi"))
    result = {"machine": f"{platform.machine()}, {platform.node()}", "rows": rows}
    (HERE / "results.json").write_text(json.dumps(result, indent=2))
    write_report(result)


def write_report(result):
    chute_ns = result["rows"][0]["ns_per_atom_step"]
    lines = [
        "# Engine throughput: the shear cell against LAMMPS's in.chute",
        "",
        "Made by `make bench-throughput` (`.venv/bin/python bench/throughput/run.py`), all rows in one run",
        f"on this project's 2-core machine ({result['machine']}). Cost is core-time per floe (atom) and",
        "time step, timed by LAMMPS (`Loop time`) over a window of the dense, sheared cell (theta = 24 deg,",
        "version A, after a spin-up; no frames, 10 time-series samples). in.chute is LAMMPS's granular benchmark",
        "(32 000 monodisperse 3d grains, `gran/hooke/history`), run 1000 steps in the same command.",
        "",
        "| case | neighbour | ranks | floes | d_min - d_max [m] | ns / floe-step / core | vs in.chute | Pair % | Neigh % | Comm % | Modify % |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in result["rows"]:
        b = r.get("breakdown_percent", {})
        size = f"{r['d_min_m']:.1f} - {r['d_max_m']:.0f}" if "d_min_m" in r else "1 (mono)"
        lines.append(f"| {r['case']} | {r.get('neighbor', 'bin')} | {r.get('mpi_tasks', 1)} | {r['atoms']} | {size} | "
                     f"{r['ns_per_atom_step']:.1f} | {r['ns_per_atom_step'] / chute_ns:.2f} | "
                     + " | ".join(f"{b.get(k, float('nan')):.1f}" for k in ("Pair", "Neigh", "Comm", "Modify")) + " |")
    multi = {r["atoms"]: r for r in result["rows"] if r.get("neighbor") == "multi" and r.get("mpi_tasks", 1) == 1}
    binned = {r["atoms"]: r for r in result["rows"] if r.get("neighbor") == "bin"}
    lines += ["", "## Reading", ""]
    for n, r in binned.items():
        if n in multi:
            lines.append(f"- {n} floes: `neighbor multi` costs {multi[n]['ns_per_atom_step']:.1f} ns, `bin` "
                         f"{r['ns_per_atom_step']:.1f} ns per floe-step ({r['ns_per_atom_step'] / multi[n]['ns_per_atom_step']:.2f}x): "
                         "the wider the size span, the more `bin` pays for stencils sized by the largest floe.")
    lines += [
        "- Target (within a factor 2 of in.chute per floe-step) is met by every multi row: the shear cell is at "
        "parity with LAMMPS's own granular benchmark per floe-step (these rows use `pair_style granular`; the "
        "2d pair style `floe2d` and LIGGGHTS are compared in the section below). Pair is the largest "
        "share; Modify is the time integration (`fix nve/sphere disc`), the rigid top body and the forcing fixes, "
        "which in.chute pays too (`nve/sphere`, `gravity`, `freeze`).",
        "- Plan beyond parity, from the breakdown: with several ranks, Comm grows (21 % on 2 ranks) and "
        "`comm_modify mode multi` keeps it down; `bin` lists are never worth it for a wide FSD.",
        "- Two MPI ranks: the `ranks` column counts core-time, so a row at the same ns/floe-step/core as one rank "
        "would be perfect scaling.",
        "",
        "Raw numbers: `results.json`.",
    ]
    if (HERE / "engines.json").exists():
        lines += engine_section(json.loads((HERE / "engines.json").read_text()))
    if (HERE / "modify_costs.json").exists():
        lines += modify_section(json.loads((HERE / "modify_costs.json").read_text()))
    write_markdown(HERE, lines)


def modify_section(result: dict) -> list[str]:
    """The table of bench/throughput/modify_costs.py: what each per-step piece of the deck costs."""
    rows = result["rows"]
    base = rows[0]
    lines = ["", "## What Modify pays for", "",
             f"Made by `bench/throughput/modify_costs.py` (the second step of `make bench-engines`) on "
             f"{result['machine']}: the shipped shear deck with one piece changed at a time, {result['pack']}, "
             "pair_style floe2d, default law, same steps; fastest of several runs in turn. 5-min load average "
             f"{result['load_average_5min']:.1f} on {result.get('cores', '?')} cores.", "",
             "| variant | change | ns / floe-step | Modify ns / floe-step | Modify % | cost vs shipped [ns / floe-step] |",
             "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['change'] or '-'} | {r['ns_per_floe_step']:.1f} | "
                     f"{r['modify_ns_per_floe_step']:.1f} | {r['percent']['Modify']:.1f} | "
                     f"{r['ns_per_floe_step'] - base['ns_per_floe_step']:+.1f} |")
    lines += ["", "Reading:", ""] + MODIFY_READING + ["", "Raw numbers: `modify_costs.json`."]
    return lines


# What the Modify table says (written from the committed numbers; update with them).
MODIFY_READING = [
    "- **Forcing as numbers** (shipped): `fix addforce` with equal-style variables evaluates them every step "
    "and then calls `addstep_compute(step + 1)`, which makes every time-dependent compute current at the next "
    "step: `compute stress/atom` of the time series then had the per-atom virial tallied on every step (pair "
    "and fix rigid), not only on sample steps. The force is constant within a theta step, so the deck passes "
    "it as numbers (`%.17g`, the double itself) and sets them again at each theta step: 12 ns / floe-step of "
    "55 saved. The creep case of `tests/test_shear.py::test_steady_flag_on_an_accelerating_and_a_creeping_cell` "
    "moved from theta = 10 deg (near this pack's yield point, where a trajectory differing at round-off "
    "flows) to 5 deg, clearly creeping on every trajectory tried.",
    "- **enforce2d dropped with floe2d** (shipped): it only re-zeroed what is zero; 2 ns / floe-step, small "
    "but dearer in each of the 5 repeats run side by side. "
    "`tests/test_pair_floe2d.py::test_shear_cell_stays_in_plane_without_enforce2d` checks z, v_z, f_z, "
    "omega_x, omega_y and the in-plane torques stay exactly 0 through a version-B shear run; granular keeps "
    "the fix.",
    "- **Rigid top body**: `aveforce` (with its own integration of the top floes) costs more, +7 ns, and is "
    "not the same physics (equal masses, no rotation): `fix rigid` stays, no lever.",
    "- **Neighbour skin** below 0.5 d_min: fewer listed pairs but more rebuilds; +1 ns at 0.25 d_min, +3 ns "
    "at 0.1 d_min: no lever, dropped.",
    "- The guard (evaluated every 2 contact times; its cost was within the noise in an earlier run of this "
    "table) was not varied here.",
]


def engine_section(result: dict) -> list[str]:
    """The table of bench/throughput/engines.py: pair styles, cells and LIGGGHTS on the same packs."""
    rows = result["rows"]
    cells = result["cells"]
    lines = [
        "", "## Contact pair styles and LIGGGHTS on the same cell", "",
        "Made by `make bench-engines` (`bench/throughput/engines.py`; LIGGGHTS 3.8 from the Debian package, "
        f"installed as `make crosscheck` does), on {result['machine']}, all rows in one command. Same prepared "
        f"pack, law, time step and steps for every row of a pack (theta = {result['theta_deg']:g} deg, version A, "
        "spin-up + window from rest, 10 time-series samples, no frames); every variant run several times in turn "
        "and the fastest kept (the machine is shared). Cells: "
        + "; ".join(f"**{k}** = {v}" for k, v in cells.items()) + ". The default cell is floe2d, default law, "
        "lean; before this cut it was granular, default law, former. Contacts: touching pairs the pair style "
        "evaluates, counted in frames of a floe2d run. ns / contact-step is the Pair time only; ns / floe-step "
        "the whole loop.",
        "",
        f"Machine load (5-min load average on {result.get('cores', '?')} cores) at the start and after each "
        "pack: " + ", ".join(f"{x:.1f}" for x in result.get("load_average_5min", [])) + ". Above the core count "
        "every absolute number is inflated and noisy; the ratios of variants run in turn are the reliable part.",
        "",
        "| pack | engine | pair style | law | cell | ranks | floes | steps | contacts | ns / floe-step | "
        "ns / contact-step | Pair % | Neigh % | Comm % | Modify % |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        p = r["percent"]
        lines.append(f"| {r['pack']} | {r['engine']} | {r['pair']} | {r['law'].split(' (')[0]} | {r['cell']} | "
                     f"{r.get('mpi_tasks', 1)} | "
                     f"{r['atoms']} | {r['steps']} | {r['contacts']:.0f} | {r['ns_per_floe_step']:.1f} | "
                     f"{r['ns_per_contact_step']:.1f} | "
                     + " | ".join(f"{p[k]:.1f}" for k in ("Pair", "Neigh", "Comm", "Modify")) + " |")
    lines += ["", "Laws: default = coeff_restitution, x_gamma_t 0.5 (the project's); matched = mass_velocity, no "
              "tangential damping (what LIGGGHTS's hooke/stiffness computes).", "",
              "Speed ratios (per floe-step, same pack; > 1: the first is faster):", ""]
    by = {(r["pack"], r["engine"], r["pair"], r["law"].split(" (")[0], r["cell"]): r for r in rows
          if r.get("mpi_tasks", 1) == 1}
    lig = ("LIGGGHTS 3.8", "gran hooke/stiffness")
    comparisons = [
        ("default cell against the former default cell (granular, former)",
         ("LAMMPS", "floe2d", "default", "lean"), ("LAMMPS", "granular", "default", "former")),
        ("floe2d against granular, matched law, lean cell (Pair alone per contact-step in brackets)",
         ("LAMMPS", "floe2d", "matched", "lean"), ("LAMMPS", "granular", "matched", "lean")),
        ("floe2d lean against floe2d former, matched law (the lean cell's cut)",
         ("LAMMPS", "floe2d", "matched", "lean"), ("LAMMPS", "floe2d", "matched", "former")),
        ("LIGGGHTS lean against LIGGGHTS former (the forcing cut in its deck)",
         (*lig, "matched", "lean"), (*lig, "matched", "former")),
        ("**floerheo's default cell against LIGGGHTS, same (matched) law, both lean**",
         ("LAMMPS", "floe2d", "matched", "lean"), (*lig, "matched", "lean")),
        ("the same against LIGGGHTS lean without its enforce2d (were its deck to take that cut too)",
         ("LAMMPS", "floe2d", "matched", "lean"), (*lig, "matched", "lean, no enforce2d")),
        ("the same, both former (the comparison as it stood)",
         ("LAMMPS", "floe2d", "matched", "former"), (*lig, "matched", "former")),
        ("default cell with its default law (tangential damping: more work per contact) against LIGGGHTS lean",
         ("LAMMPS", "floe2d", "default", "lean"), (*lig, "matched", "lean")),
    ]
    packs = list(dict.fromkeys(r["pack"] for r in rows))
    against_liggghts = []
    for text, new_key, ref_key in comparisons:
        parts = []
        for pack in packs:
            new, ref = by.get((pack, *new_key)), by.get((pack, *ref_key))
            if new and ref:
                ratio = ref["ns_per_floe_step"] / new["ns_per_floe_step"]
                part = f"{pack}: {ratio:.2f}x"
                if "contact-step" in text:
                    part += f" ({ref['ns_per_contact_step'] / new['ns_per_contact_step']:.2f}x)"
                parts.append(part)
                if text.startswith("**"):
                    against_liggghts.append(ratio)
        if parts:
            lines.append(f"- {text}: " + "; ".join(parts) + ".")
    if against_liggghts:
        met = min(against_liggghts) >= 1.5
        lines += ["", f"**Target (default cell >= 1.5x LIGGGHTS per floe-step on every pack): "
                  f"{'met' if met else 'not met'}** (lowest {min(against_liggghts):.2f}x over the "
                  f"{len(against_liggghts)} packs measured)."]
    two = [(r, by.get((r["pack"], "LAMMPS", "floe2d", "default", "lean"))) for r in rows if r.get("mpi_tasks", 1) == 2]
    for r2, r1 in two:
        if r1:
            ratio = r2["ns_per_floe_step"] / r1["ns_per_floe_step"]
            lines.append(f"- default cell on 2 ranks, {r2['pack']}: {r2['ns_per_floe_step']:.1f} ns of core-time per "
                         f"floe-step against {r1['ns_per_floe_step']:.1f} on one (x{ratio:.2f}: a wall-time speed-up "
                         f"of {2 / ratio:.2f} on 2 cores).")
    if result.get("not_measured"):
        lines += ["", "Not measured: " + ", ".join(result["not_measured"]) + " (their prepared packs from "
                  "`bench/preparation` did not exist when this command ran)."]
    lines += [""] + ENGINE_READING + ["", "Raw numbers: `engines.json`."]
    return lines


# What the engines table says (written from the committed numbers; update with them).
ENGINE_READING = [
    "Reading:",
    "",
    "- Core-time, not wall time: on this machine, loaded to 4x its cores, an engine gets 20-50 % of a "
    "core and its `Loop time` counts the other jobs' turns. LAMMPS prints each loop's CPU use (taken here); "
    "LIGGGHTS prints none, so its loops' wall time is scaled by its process's CPU share (user + system time "
    "over wall time). Repeats then agree within ~10 % (they scattered by up to 2x in wall time). The earlier "
    "wall-time tables of this section (1.14-1.17x LIGGGHTS for the former floe2d cell) were inflated by "
    "that scheduling: in core-time the former cell ran at 0.77-0.94x LIGGGHTS.",
    "- The lean cell pays: the default cell costs half of the former default cell (granular, former: 1.9x "
    "faster); floe2d against granular is 1.7x in the lean cell, the lean deck against the former 1.3x with "
    "floe2d. The forcing cut saves 12 ns / floe-step of floe2d's 55 (next section), enforce2d 2 ns.",
    "- LIGGGHTS gains nothing measurable from the same cut (1.01-1.03x): its equal-style addforce does not "
    "cost it the per-step per-atom virial the LAMMPS deck paid (why was not traced in its source). So the "
    "former comparison charged LAMMPS ~12 ns / floe-step that LIGGGHTS did not pay; the lean decks are like "
    "for like.",
    "- Against LIGGGHTS, same law, same pack, same steps: the default cell runs at 0.98x (536 floes) and "
    "1.19x (1 864 floes). Per contact-step floe2d's Pair is 1.17x and 1.31x faster than LIGGGHTS's "
    "hooke/stiffness; Modify (integration, rigid top, forcing, time series, guard) costs LAMMPS 13-16 ns / "
    "floe-step against LIGGGHTS's 14-15, and Comm 3 ns against 1.5 (ghost velocities, `comm_modify mode "
    "multi`). 1.5x LIGGGHTS would need ~30 ns / floe-step on the small pack: more than the deck can cut, "
    "since Pair alone costs 24 ns there. Left: a 2d integrator (nve/sphere integrates 3d vectors), the "
    "per-contact work of floe2d (history lookup for every listed pair, 4 per contact at skin 0.5 d_min) "
    "and Comm.",
    "- Not measured: 2 ranks (2 ranks on 2 busy cores time the scheduler, not the code); 1 vs 2 ranks give "
    "the same trajectories to round-off (tests/test_pair_floe2d.py).",
]


if __name__ == "__main__":
    main()
