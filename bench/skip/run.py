"""What each optional output and physics term costs: one theta step of the default
config's largest floe set (alpha 1.8, beta 20 m, 536 floes) in the flowing regime,
run lean and then with one extra switched on at a time. Writes results.json and README.md.

    .venv/bin/python bench/skip/run.py        (make bench-skip)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from common import LEAN_OUTPUTS, loop_times, make_cfg, prepared, timed_shear, write_markdown  # noqa: E402

from floerheo import config  # noqa: E402

WORK = HERE / "work"
LEAN = {"dump_frames": 0, "dump_contacts": 0, "theta_start": 24.0, "n_theta": 1}
# (label, deck variables over the lean run, version, what asks for it in the workflow)
CASES = [
    ("lean (the default): in-situ records, no frames, version A", {}, "A", "-"),
    ("+ floe frames, 30 per window", {"dump_frames": 1}, "A",
     "output.floe_frames (trajectories, snapshots, the frame-based reduction)"),
    ("+ contact frames, 30 per window", {"dump_contacts": 1}, "A", "output.contact_frames (per-contact forces)"),
    ("+ drag fix (version B)", {}, "B", "version B only"),
    ("+ thermo output every 100 steps", {"thermo_per_step": 10000}, "A", "never by default (4 lines a theta step)"),
    ("+ time series every 10 steps", {"timeseries_per_window": 6000}, "A", "never by default (400 a window)"),
    ("+ floe and contact frames every 100 steps", {"dump_frames": 1, "dump_contacts": 1, "frames_per_window": 600}, "A",
     "never by default"),
]
REPEATS = 3


def main():
    cfg = make_cfg(shear={"spinup_s": 20.0, "window_s": 200.0})
    pack = prepared(cfg, 1.8, 20.0, WORK / "pack")
    rows = []
    for label, extra, version, asked in CASES:
        times = []
        for rep in range(REPEATS):
            run = timed_shear(cfg, pack, WORK / f"case{len(rows)}_{rep}", config.RunGroup(1.8, 20.0, 6000.0, version),
                              extra={**LEAN, "frames_per_window": 30, **extra}, publish=LEAN_OUTPUTS)
            seconds, steps, atoms = loop_times(run["log"])[-1]  # the averaging window
            times.append(seconds)
        rows.append({"case": label, "asked_for_by": asked, "window_s_cpu": min(times), "steps": steps, "floes": atoms})
    lean = rows[0]["window_s_cpu"]
    for r in rows:
        r["ratio_to_lean"] = r["window_s_cpu"] / lean
    (HERE / "results.json").write_text(json.dumps(rows, indent=2))
    lines = ["# What a scene pays for each optional output and physics term", "",
             "Made by `make bench-skip` (`.venv/bin/python bench/skip/run.py`): one averaging window (200 s, "
             f"{rows[0]['steps']} steps) of the flowing shear cell (theta = 24 deg, {rows[0]['floes']} floes, "
             f"default config numerics), best of {REPEATS}, timed by LAMMPS.", "",
             "| case | window CPU [s] | / lean | switched on by |", "| --- | --- | --- | --- |"]
    lines += [f"| {r['case']} | {r['window_s_cpu']:.2f} | {r['ratio_to_lean']:.3f} | {r['asked_for_by']} |" for r in rows]
    lines += ["", "Every run, the lean one included, sums the in-situ records (contact stress with both "
              "off-diagonals, contact lines, profile moments, phi) on each of `output.frames_per_window` frame "
              "steps: the reduction reads them, so there is no case without them. The drag fix exists only in "
              "version B runs; thermo and time-series output stay at a few lines per theta step and 400 samples "
              "per window unless the config asks for more; floe and contact frames are written only when "
              "`output.floe_frames` / `output.contact_frames` ask, only inside averaging windows (never during "
              "spin-up) and only as often as `output.frames_per_window` says.", "",
             "Raw numbers: `results.json`."]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
