"""Refreezing and a change of wind direction (spec section 2).

After a wind run, the pack is taken as it stands at the end (final.dump): the wind drops,
the floes come to rest and the joints still intact are kept, relaxed (they form anew,
unstressed, in the new run). A fraction ``fraction`` of the broken joints whose floes are
still close (edge gap <= ``max_gap_m``) refreezes, also unstressed; the wind then blows
again, turned by ``turn_deg``. Each break of the second run is either an old crack taken up
again (a refrozen joint) or a new crack (a joint that held through the first run). All joints
of the second run draw new strengths (another seed), so refrozen and surviving joints are
alike but for where they lie.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from .. import lammps_run
from ..dumps import column, read_custom_dump
from . import aggregates
from . import pack as gpack
from . import run as grun
from .breaks import read_breaks


def refrozen_pack(final_dump, breaks: pd.DataFrame, joints: pd.DataFrame, fraction: float, max_gap_m: float,
                  rng: np.random.Generator, width_m: float, height_m: float) -> tuple[gpack.BondedPack, set]:
    """The pack at the end of a run with its intact joints and a refrozen fraction of the broken
    ones; returns it and the refrozen pairs (id_i, id_j), id_i < id_j."""
    frames = read_custom_dump(final_dump)
    _, ids = column(frames, "id")
    ids = ids[0].astype(int)
    if not (ids == np.arange(1, ids.size + 1)).all():
        raise ValueError(f"{final_dump}: floe ids are not 1..N in order")
    x, y = column(frames, "x")[1][0], column(frames, "y")[1][0]
    r, kind = column(frames, "radius")[1][0], column(frames, "type")[1][0].astype(int)
    intact = aggregates.intact_joints(joints, breaks)
    pairs = {tuple(sorted(p)) for p in zip(breaks["id_i"], breaks["id_j"])}
    def gap(i, j):    # edge gap of floes i, j (ids) [m]
        return math.hypot(x[j - 1] - x[i - 1], y[j - 1] - y[i - 1]) - r[i - 1] - r[j - 1]

    close = [p for p in sorted(pairs) if gap(*p) <= max_gap_m]
    chosen = {p for p, u in zip(close, rng.uniform(size=len(close))) if u < fraction}
    bonds = np.array(sorted({tuple(sorted(p)) for p in zip(intact["id_i"], intact["id_j"])} | chosen)) - 1
    return gpack.BondedPack(x, y, r, kind, bonds.reshape(-1, 2), width_m, height_m), chosen


def run_turned(cfg: dict, stress_pa: float, first_run_dir, joints_csv, floes_csv, fraction: float, out_dir,
               turn_deg: float = 90.0, max_gap_m: float | None = None) -> dict:
    """Refreeze after a wind run, turn the wind and break the pack again; returns the counts."""
    first_run_dir, out_dir = Path(first_run_dir), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    spacing = cfg["domain"]["floe_spacing_m"]
    max_gap = 0.25 * spacing if max_gap_m is None else max_gap_m
    breaks1 = read_breaks(first_run_dir / "breaks.txt")
    joints = pd.read_csv(joints_csv)
    p, refrozen = refrozen_pack(first_run_dir / "final.dump", breaks1, joints, fraction, max_gap,
                                np.random.default_rng(cfg["seed"] + 1), cfg["domain"]["width_m"],
                                cfg["domain"]["height_m"])
    ice = cfg["ice"]
    gpack.write_data(out_dir / "pack.data", p, ice["density_kg_m3"] * ice["thickness_m"], cfg["domain"]["margin_m"])
    variables = grun.deck_variables(cfg, stress_pa, pd.read_csv(floes_csv))
    variables["wind_dir_deg"] = cfg["wind"]["direction_deg"] + turn_deg
    # every joint of the second run draws a new strength: neither the survivors' strength nor the
    # weakness of the joints that broke carries over to the refrozen ice
    variables["joint_seed"] = cfg["seed"] + 1
    outputs = {name: out_dir / name for name in ("breaks.txt", "series.txt", "final.dump")}
    lammps_run.run_deck(grun.DECK, variables, outputs, out_dir / "log.lammps",
                        inputs={"pack.data": out_dir / "pack.data"})
    breaks2 = read_breaks(out_dir / "breaks.txt")
    pairs2 = [tuple(sorted(q)) for q in zip(breaks2["id_i"], breaks2["id_j"])]
    old = sum(q in refrozen for q in pairs2)
    n_original = len(p.bonds) - len(refrozen)
    return {"refreeze_fraction": fraction, "turn_deg": turn_deg, "max_gap_m": max_gap,
            "broken_first_run": int(len(breaks1)), "refrozen": len(refrozen), "joints_second_run": int(len(p.bonds)),
            "breaks_second_run": int(len(breaks2)), "breaks_on_old_cracks": int(old),
            "breaks_new_cracks": int(len(breaks2) - old),
            "share_on_old_cracks": old / len(breaks2) if len(breaks2) else math.nan,
            "refrozen_broken_fraction": old / len(refrozen) if refrozen else math.nan,
            "original_broken_fraction": (len(breaks2) - old) / n_original if n_original else math.nan}
