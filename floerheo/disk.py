"""What a shear run writes to disk [bytes], by kind, from its record counts.

The counts follow from the config and the run's time steps (floerheo/preflight.py): per window
(theta step or target rate) ``output.frames_per_window`` frames and ``output.timeseries_per_window``
time-series samples (the spin-up samples at the same interval); per frame of a wall window one
in-situ record row and a row per x2 bin (``reduce.profile_bins``), and, where the config asks for
them, a floe-frame row per floe and the contact frames (about one contact row per floe, measured as
bytes per floe). Lees-Edwards: a profile of 10 x2 bins per sample of each window. The sizes per
record were measured on real runs (bench/disk/README.md, with the command that made them); text
records of %.17g (in-situ) or %.10g (frames) numbers vary a few per cent with their values, and the
frames with the flow (zeros print short) and the contacts per floe, so the prediction is good to
about 5 % for the default outputs (3 % measured on a published floe set at the published record
counts) and to tens of per cent for the frames (measured 22 % and a factor 2 above that same run's
floe and contact frames).
"""

from __future__ import annotations

# Bytes per record (bench/disk: the demo's alpha 1.8, beta 20 m run groups of both shear modes and
# the test config's run; the log's share per window from the demo and test-config wall runs).
RECORD_BYTES = {
    "in-situ row": 415.0,             # insitu_<k>.txt, one per frame (22 numbers)
    "bin row": 203.0,                 # bins_<k>.txt, one per x2 bin and frame (12 numbers)
    "bin block header": 10.0,         # bins_<k>.txt, "step rows" per frame
    "records headers": 600.0,         # insitu_<k>.txt and bins_<k>.txt comment lines, per window
    "wall time-series row": 112.0,    # timeseries.txt of the wall deck
    # frames_<k>.dump, per floe and frame (output.floe_frames): 85-87 B on flowing packs, 67 B on a
    # pack mostly at rest (zeros print short).
    "floe frame row": 85.6,
    # contacts_<k>.dump, per floe and frame (output.contact_frames): contacts per floe vary with
    # the pack (measured 50 B on a demo pack at k_n = E h, 68 B on the softer, denser test pack,
    # 26 B on a published floe set prepared below its target concentration).
    "contact frames per floe": 55.0,
    "frame header": 230.0,            # a dump frame's ITEM lines
    "Lees-Edwards time-series row": 155.0,
    "Lees-Edwards profile sample": 220.0,  # profile_<k>.txt, per sample: 10 x2 bins and a header
    # log.lammps of the wall deck: its echo, and each theta step's loop, thermo lines and echoed
    # includes (the test config's run with 1 and 3 theta steps: 45 803 and 69 768 B).
    "log": 33800.0,
    "log per window": 12000.0,
    "Lees-Edwards log": 20000.0,
    "Lees-Edwards log per window": 10500.0,  # each rate's loop and thermo lines
}
KINDS = ("records", "timeseries", "cell", "log", "floe_frames", "contact_frames")


def run_bytes(cfg: dict, n_floes: int, windows: list[tuple[float, float]]) -> dict[str, float]:
    """Bytes one shear run of ``cfg``'s mode writes, by kind (KINDS); ``windows``: the (spin-up,
    window) time steps of each theta step or target rate. A kind the config does not write is 0."""
    b, out = RECORD_BYTES, cfg["output"]
    per_window = out["timeseries_per_window"]
    samples = sum(per_window * (1.0 + spinup / window) for spinup, window in windows)
    n = len(windows)
    sizes = dict.fromkeys(KINDS, 0.0)
    sizes["cell"] = 500.0
    if cfg["shear_mode"] == "lees_edwards":
        sizes["log"] = b["Lees-Edwards log"] + n * b["Lees-Edwards log per window"]
        sizes["timeseries"] = samples * b["Lees-Edwards time-series row"]
        sizes["records"] = n * per_window * b["Lees-Edwards profile sample"]
        return sizes
    sizes["log"] = b["log"] + n * b["log per window"]
    frames = n * out["frames_per_window"]
    sizes["timeseries"] = samples * b["wall time-series row"]
    sizes["records"] = (frames * (b["in-situ row"] + b["bin block header"] + cfg["reduce"]["profile_bins"] * b["bin row"])
                        + n * b["records headers"])
    if out["floe_frames"]:
        sizes["floe_frames"] = frames * (b["frame header"] + n_floes * b["floe frame row"])
    if out["contact_frames"]:
        sizes["contact_frames"] = frames * (b["frame header"] + n_floes * b["contact frames per floe"])
    return sizes
