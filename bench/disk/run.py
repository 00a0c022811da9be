"""Disk per run group: what a shear run writes with the default outputs (in-situ records) and
with the floe and contact frames the decks wrote before (output.floe_frames, output.contact_frames).
Writes results.json and README.md.

    PYTHONPATH=$PWD .venv/bin/python bench/disk/run.py

Measured: one real run per case with every output on (frames included), its files summed by kind;
"before" is what the former default wrote (time series, cell, log, floe and contact frames),
"after" what the default writes now (time series, cell, log, in-situ records). The per-record sizes
of floerheo/disk.py come from the demo cases; the test-config case checks them on another run;
the published sweep's largest group is floerheo.disk's prediction from its planned record counts
(floerheo plan), not a run. Resumable: a case in results.json is not run again.
"""

from __future__ import annotations

import copy
import json
import sys
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import REPO, default_raw, prepared, write_markdown  # noqa: E402

from floerheo import config, disk, lees_edwards, plan, shear  # noqa: E402

WORK = HERE / "work"
RESULTS = HERE / "results.json"
ALL_FRAMES = {"floe_frames": True, "contact_frames": True}
# A published floe set at the published sweep's record counts (17 theta steps of 40 frames and 400
# samples, 12 profile bins), run short: windows of 9000 time steps, the contact softened 1000x so
# that its preparation takes a minute (what the records hold does not depend on either).
PAPER_COUNTS = {"sweep": {"alpha": [1.0], "beta_m": [100], "pressure_Pa": [600], "version": ["A"]},
                "numerics": {"stiffness_scale": 1e-3}, "run": {"mpi_tasks": 1},
                "shear": {"spinup_s": 5.0, "window_s": 10.0}}
# (case, config file or None for config/config.yaml, shear mode, alpha, beta_m, overrides): the demo's
# largest floe set, the test config's, and a published one.
CASES = [("demo wall", None, "wall", 1.8, 20.0, {}), ("demo lees_edwards", None, "lees_edwards", 1.8, 20.0, {}),
         ("test-config wall", REPO / ".test" / "config.yaml", "wall", 1.5, 10.0, {}),
         ("herman2022 floe set (alpha 1, beta 100 m), its record counts", REPO / "config" / "herman2022.yaml",
          "wall", 1.0, 100.0, PAPER_COUNTS)]
KINDS = {"timeseries.txt": "timeseries", "cell.json": "cell", "log.lammps": "log", "insitu_": "records",
         "bins_": "records", "frames_": "floe_frames", "contacts_": "contact_frames", "profile_": "records",
         "window_means.txt": "records"}
BEFORE = ("timeseries", "cell", "log", "floe_frames", "contact_frames")
AFTER = ("timeseries", "cell", "log", "records")


def _kind(name: str) -> str:
    return next(kind for prefix, kind in KINDS.items() if name.startswith(prefix))


def _with_frames(path: Path | None, overrides: dict | None = None) -> dict:
    """The validated config (config/config.yaml when None), sections updated by ``overrides``,
    with every output on."""
    raw = copy.deepcopy(yaml.safe_load(path.read_text()) if path else default_raw())
    for section, values in (overrides or {}).items():
        raw[section] = {**raw.get(section, {}), **values}
    raw["output"] = {**raw.get("output", {}), **ALL_FRAMES}
    return config.validate(raw)


def measure(case: str, path: Path | None, mode: str, alpha: float, beta_m: float, overrides: dict) -> dict:
    full = _with_frames(path, overrides)
    cfg = config.for_mode(full, mode)
    pack = prepared(cfg, alpha, beta_m, WORK / case.replace(" ", "_") / "pack")
    out = WORK / case.replace(" ", "_") / "run"
    group = config.RunGroup(alpha, beta_m, cfg["sweep"]["pressure_Pa"][0], "A")
    if mode == "wall":
        shear.run_shear(cfg, group, pack / "floes.csv", pack / "prepared.data", out, out / "log.lammps")
    else:
        lees_edwards.run_shear(cfg, group, pack / "floes.csv", pack / "fsd.json", pack / "prepared.data", out,
                               out / "log.lammps")
    sizes = {}
    for f in sorted(out.iterdir()):
        sizes[_kind(f.name)] = sizes.get(_kind(f.name), 0) + f.stat().st_size
    return {"case": case, "mode": mode, "alpha": alpha, "beta_m": beta_m, "pressure_Pa": group.pressure_Pa,
            "bytes": sizes}


def predicted(path: Path | None, mode: str, alpha: float, beta_m: float, pressure_Pa: float, overrides: dict):
    """floerheo plan's group of a measured case (every output on): its floes and disk by kind."""
    g = next(g for g in plan.plan(_with_frames(path, overrides), None)
             if (g.mode, g.alpha, g.beta_m, g.pressure_Pa, g.version) == (mode, alpha, beta_m, pressure_Pa, "A"))
    return g.n_floes, g.disk


def paper_group() -> dict:
    """The published sweep's largest run group, from its planned record counts (not a run)."""
    path = REPO / "config" / "herman2022.yaml"
    before = plan.plan(_with_frames(path), None)
    after = plan.plan(config.validate(yaml.safe_load(path.read_text())), None)
    big = max(range(len(after)), key=lambda i: (after[i].n_floes, after[i].shear_steps))
    return {"case": "herman2022 largest group (predicted)", "mode": after[big].mode, "alpha": after[big].alpha,
            "beta_m": after[big].beta_m, "pressure_Pa": after[big].pressure_Pa, "n_floes": after[big].n_floes,
            "predicted": before[big].disk, "default_bytes": sum(after[big].disk[k] for k in AFTER),
            "n_runs": len(after), "sweep_before_GB": sum(sum(g.disk[k] for k in BEFORE) for g in before) / 1e9,
            "sweep_after_GB": sum(sum(g.disk[k] for k in AFTER) for g in after) / 1e9,
            "largest_after_MB": max(sum(g.disk[k] for k in AFTER) for g in after) / 1e6}


def _mb(x: float) -> str:
    return f"{x / 1e6:.3g}"


def main() -> None:
    done = json.loads(RESULTS.read_text()) if RESULTS.is_file() else {}
    for case in CASES:
        if case[0] not in done:
            done[case[0]] = measure(*case)
            RESULTS.write_text(json.dumps(done, indent=1) + "\n")
    paper = paper_group()
    done[paper["case"]] = paper
    lines = ["# Disk per run group: in-situ records against floe and contact frames", "",
             "Made by `PYTHONPATH=$PWD .venv/bin/python bench/disk/run.py` (resumable; `results.json` holds "
             "every number). One real run per measured case, version A at the config's first pressure, every "
             "output on: *before* sums the files the former default wrote (time series, cell.json, log, floe "
             "and contact frames), *after* those the default writes now (time series, cell.json, log, in-situ "
             "records: `insitu_<k>.txt`, `bins_<k>.txt`; Lees-Edwards: `profile_<k>.txt`, "
             "`window_means.txt`, unchanged). A run's restart files live in its checkpoint folder and go when it "
             "finishes; the prepared pack is shared by the run groups of a floe set and not counted. "
             "*predicted*: floerheo/disk.py (what `floerheo plan` prints), whose per-record sizes were "
             "measured on these runs: each record's size on the demo cases, the log's share per window from "
             "the two wall runs, the contact frames' size per floe between the two wall packs' (50 B on the demo "
             "pack, 68 B on the softer, denser test pack); tests/test_disk.py holds the prediction to a fresh "
             "test-config run (5 %, contact frames 25 %). The frames' sizes depend on the pack's state: on the "
             "herman2022 floe set below, mostly at rest and prepared below its target concentration, a floe row "
             "takes 67 B and the contact frames 26 B per floe, so *predicted before* overestimates its frames "
             "1.5x; the default outputs are predicted to 3 %. The Lees-Edwards deck wrote no frames before either: "
             "its reduction was in situ already (pressure tensor, kinetic stress about the imposed profile, "
             "rotational energy, phi, profiles), so its before and after are the same files. The herman2022 case is a published floe set "
             "run with the published sweep's record counts (17 theta steps, 40 frames and 400 samples per window, "
             "spin-up half a window, 12 bins) but windows of 9000 time steps and the contact softened 1000x (only "
             "the steps between records change): the measured size of a paper-size group's default outputs, "
             "which do not grow with the floes.", "",
             "| case | floes | before [MB] | after [MB] | predicted before [MB] | predicted after [MB] | "
             "records | time series | log | floe frames | contact frames |", "| --- | " + "--- | " * 10]
    for case, path, *_, overrides in CASES:
        r = done[case]
        n_floes, p = predicted(path, r["mode"], r["alpha"], r["beta_m"], r["pressure_Pa"], overrides)
        r.update(n_floes=n_floes, predicted=p)
        b = r["bytes"]
        before = AFTER if r["mode"] == "lees_edwards" else BEFORE  # its outputs are unchanged
        lines.append(f"| {case} | {n_floes} | {_mb(sum(b.get(k, 0) for k in before))} | "
                     f"{_mb(sum(b.get(k, 0) for k in AFTER))} | {_mb(sum(p[k] for k in before))} | "
                     f"{_mb(sum(p[k] for k in AFTER))} | " + " | ".join(_mb(b.get(k, 0)) for k in
                     ("records", "timeseries", "log", "floe_frames", "contact_frames")) + " |")
    p = paper["predicted"]
    lines.append(f"| {paper['case']}: alpha {paper['alpha']:g}, beta {paper['beta_m']:g} m, "
                 f"{paper['pressure_Pa']:g} Pa | {paper['n_floes']} | - | - | {_mb(sum(p[k] for k in BEFORE))} | "
                 f"{_mb(paper['default_bytes'])} | " + " | ".join(_mb(p[k]) for k in
                 ("records", "timeseries", "log", "floe_frames", "contact_frames")) + " |")
    measured = done[CASES[-1][0]]["bytes"]
    lines += ["", f"Measured with the published record counts: {_mb(sum(measured.get(k, 0) for k in AFTER))} MB "
              f"with the default outputs. The published sweep (`config/herman2022.yaml`, {paper['n_runs']} shear "
              f"runs), predicted: {paper['sweep_before_GB']:.4g} GB before, {paper['sweep_after_GB']:.3g} GB "
              f"after; its largest group with the default outputs {paper['largest_after_MB']:.3g} MB "
              f"(acceptance: <= 20 MB). The records' size does not grow with the floes (a row of sums per frame, "
              f"a row per x2 bin and frame); the frames' grows with floes x frames.", "",
              "Per-record sizes (floerheo/disk.py): " + ", ".join(
                  f"{name} {value:g} B" for name, value in disk.RECORD_BYTES.items()) + "."]
    RESULTS.write_text(json.dumps(done, indent=1) + "\n")
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
