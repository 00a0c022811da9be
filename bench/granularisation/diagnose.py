"""Why the crack angles of the granularisation experiment are not at the conjugate angle:
each hypothesis with the measurement that accepts or rejects it, on small packs.

1. Measurement: faults of known angle (+-theta) through a random pack, read joint by
   joint and as crack lines (floerheo.granularisation.cracks).
2. Joint law in the network: elastic packs (unbreakable joints) squeezed uniaxially;
   the orientation of the joints that would fail first against the network theory
   (joints.network_failure) and the Coulomb angle, for k_s = k_n / 2.66 and k_s = k_n,
   and how evenly the joints share the load (Poisson disc against a jittered lattice).
3. Loading and heterogeneity: the default wind case (config/granularisation.yaml, 1 Pa)
   with the spec's and equal joint stiffnesses, Weibull 4 and equal strengths (the
   confinement sweep of run.py squeezes a pack by boundary tractions instead: no stress
   gradient, no coast).
4. Loading by force or by displacement: packs twice as long as wide (240 x 120 km, rectangles
   so that a fault need not run corner to corner) shortened along x, either by tractions on
   their end strips ramped in time (force control, as the confinement sweep and the wind) or
   by the end strips moved as rigid platens at a constant speed (displacement control); the
   lineation of all interior breaks (cracks.lineation) against its random-draw level.
Writes diagnosis_{measurement,joints,wind,loading}.csv, diagnosis.png and
diagnosis_loading.png here; runs in
results/bench_diagnosis/ (a finished run is reused).

    .venv/bin/python bench/granularisation/diagnose.py
"""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE.parent))

from common import loop_times  # noqa: E402

from floerheo.granularisation import config as gconfig  # noqa: E402
from floerheo.granularisation import confinement, cracks, joint_loads, joints, pack  # noqa: E402
from floerheo.granularisation import run as grun  # noqa: E402
from floerheo.granularisation.breaks import read_breaks  # noqa: E402
from floerheo.granularisation.reduce import read_series  # noqa: E402

WORK = REPO / "results" / "bench_diagnosis"
SIZE_M, SPACING_M = 100e3, 4000.0
RADIUS_M, BAND_M, SMOOTH_DEG = 4 * SPACING_M, 0.75 * SPACING_M, 5.0
SPEC_KS = 1.0 / (2.0 * 1.33)    # k_s / k_n = 1 / (2 (1 + nu)), nu = 0.33
THETA = math.degrees(joints.conjugate_angle_rad(0.6))


def _modes(angles) -> dict:
    m = cracks.modes_deg(np.asarray(angles, dtype=float), SMOOTH_DEG)
    return {k: m[k] for k in ("n", "mode_pos_deg", "mode_neg_deg", "mode_pos_se_deg", "mode_neg_se_deg", "dip_ratio",
                              "bimodal")}


def measurement() -> tuple[pd.DataFrame, dict]:
    """Six faults at +-theta through three Poisson-disc packs, read both ways."""
    rows, example = [], {}
    for seed in (1, 2, 3):
        p = pack.build_pack(SIZE_M, SIZE_M, SPACING_M, np.random.default_rng(seed))
        faults = cracks.synthetic_faults(p, [(x, 50e3, s * THETA, 200e3) for x in (10e3, 50e3, 90e3) for s in (1, -1)])
        per_joint = cracks.crack_angles_deg(faults, 0.0)
        lines = cracks.line_angles(faults, RADIUS_M, BAND_M)["line_deg"].to_numpy()
        for measure, angles in (("per joint", per_joint), ("crack lines", lines)):
            rows.append({"seed": seed, "n_breaks": len(faults), "measure": measure, **_modes(angles)})
        if seed == 2:
            example = {"per joint": per_joint, "crack lines": lines}
    return pd.DataFrame(rows), example


def _elastic(p: pack.BondedPack, ks_over_kn: float, out: Path, applied_pa: float = 1.0e4):
    """Unbreakable joints squeezed to ``applied_pa`` along x (biaxial.lmp, R = 0)."""
    law = joints.JointLaw(5e3, 5e3 * ks_over_kn, 2e4, 2e5, 0.6)
    if not (out / "final.dump").exists():
        variables = {"h": 1.0, "rho": 917.0, "joint_k_n": law.k_n, "joint_k_s": law.k_s, "joint_sigma_t": 1e12,
                     "joint_sigma_c": 1e12, "joint_mu": law.mu, "joint_zeta": 0.3, "joint_weibull_m": 0,
                     "stiffness_scale": 2e-3, "dt": 2.0, "t_ramp": 20000.0, "sigma_max": applied_pa, "n_series": 1000}
        confinement.run(p, 0.0, variables, out)
    table = joint_loads.loads(p.x_m, p.y_m, p.r_m, p.bonds, joint_loads.read_orientation_dump(out / "final.dump"), law)
    m = 2 * SPACING_M
    inner = table[(table.x > m) & (table.x < p.width_m - m) & (table.y > m) & (table.y < p.height_m - m)].copy()
    inner["failure_Pa"] = joint_loads.failure_stress(inner, law, applied_pa)
    return inner.sort_values("failure_Pa"), law


def _load_spread(inner: pd.DataFrame) -> float:
    """Median over 10-deg bins of |crack angle| of std / mean of the Coulomb load, over the
    bins whose joints head for failure (mean load > 0): how unevenly joints of one
    orientation share the load (0: a homogeneous pack)."""
    bins = np.floor(np.abs(inner["crack_deg"]) / 10.0)
    spread = [g.std() / g.mean() for _, g in inner["coulomb_load_Pa"].groupby(bins) if len(g) > 5 and g.mean() > 0]
    return float(np.median(spread))


SEEDS = (1, 2, 3, 4, 5)
ELASTIC_SIZE_M = 60e3


def joint_law() -> tuple[pd.DataFrame, dict]:
    """Five 60 x 60 km Poisson-disc packs for each k_s and one jittered lattice: the 40
    weakest interior joints of each (mean and standard deviation over the packs)."""
    rows, weakest = [], {}
    for placement, ks in (("Poisson disc", SPEC_KS), ("Poisson disc", 1.0), ("lattice, jitter 0.1", SPEC_KS)):
        per_pack = []
        for seed in (SEEDS if placement == "Poisson disc" else SEEDS[:1]):
            rng = np.random.default_rng(seed)
            points = None if placement == "Poisson disc" else pack.jittered_lattice(
                ELASTIC_SIZE_M, ELASTIC_SIZE_M, SPACING_M, 0.1, np.random.default_rng(seed))
            p = pack.build_pack(ELASTIC_SIZE_M, ELASTIC_SIZE_M, SPACING_M, rng, points=points)
            tag = f"{placement.split(',')[0].replace(' ', '_')}_seed{seed}_ks{ks:.3f}"
            inner, law = _elastic(p, ks, WORK / "elastic" / tag)
            first = inner.iloc[:40]
            per_pack.append({"median_abs_deg": float(np.median(np.abs(first["crack_deg"]))),
                             "opening_share": float(np.mean(first["delta_n"] > 0)),
                             "first_over_homogeneous": float(inner["failure_Pa"].iloc[0]
                                                             / joints.homogeneous_failure_stress(0.0, law)[0]),
                             "load_spread": _load_spread(inner), "n_joints": len(p.bonds)})
            if placement == "Poisson disc":
                weakest.setdefault(ks, []).append(first["crack_deg"].to_numpy())
        t = pd.DataFrame(per_pack)
        rows.append({"pack": placement, "n_packs": len(t), "joints_per_pack": float(t["n_joints"].mean()),
                     "ks_over_kn": ks, "network_poisson_ratio": joints.network_poisson_ratio(ks),
                     "network_theory_deg": joints.network_failure(ks, 0.6)[0], "coulomb_deg": THETA,
                     "weakest40_median_abs_deg": t["median_abs_deg"].mean(),
                     "weakest40_median_abs_sd_deg": t["median_abs_deg"].std(ddof=1) if len(t) > 1 else math.nan,
                     "weakest40_opening_share": t["opening_share"].mean(),
                     "first_failure_over_homogeneous": t["first_over_homogeneous"].mean(),
                     "load_spread": t["load_spread"].mean()})
    return pd.DataFrame(rows), {ks: np.concatenate(v) for ks, v in weakest.items()}


WIND_VARIANTS = {"spec k_s, Weibull 4": {}, "k_s = k_n, Weibull 4": {"k_s_Pa_m": 5000.0},
                 "spec k_s, equal": {"weibull_modulus": 0.0}, "k_s = k_n, equal": {"k_s_Pa_m": 5000.0,
                                                                                   "weibull_modulus": 0.0}}


def _lineation(breaks: pd.DataFrame, joints_in: np.ndarray, seed: int) -> tuple[pd.DataFrame, float, dict]:
    """The lineation profile of these breaks against the joints they could have come from, its
    random-draw level and its two fault sets (cracks.lineation, lineation_null, lineation_modes)."""
    null = cracks.lineation_null(joints_in, len(breaks), SPACING_M, np.random.default_rng(seed))
    profile = cracks.lineation(breaks[["x", "y"]].to_numpy(), joints_in, SPACING_M)
    return profile, null, cracks.lineation_modes(profile, null)


def _wind_lineation(out: Path, first: pd.DataFrame) -> dict:
    """Lineation (cracks.lineation) of a wind run's early breaks more than two spacings from the
    domain's edges, against the joints there (floes.csv, joints.csv of the run): angles from +x,
    the wind's direction and the compressive axis."""
    floes = pd.read_csv(out / "floes.csv")
    row_of = pd.Series(np.arange(len(floes)), index=floes["id"])
    bonds = pd.read_csv(out / "joints.csv")
    joint_xy = pack.joint_points_of(floes["x_m"], floes["y_m"], floes["r_m"],
                                    np.column_stack([row_of[bonds["id_i"]], row_of[bonds["id_j"]]]))
    m, width, height = 2 * SPACING_M, floes["x_m"].max(), floes["y_m"].max()

    def inside(x, y):
        return (x > m) & (x < width - m) & (y > m) & (y < height - m)

    breaks = first[inside(first["x"], first["y"])]
    joints_in = joint_xy[inside(joint_xy[:, 0], joint_xy[:, 1])]
    return _lineation(breaks, joints_in, 0)[2]


def wind() -> tuple[pd.DataFrame, dict, float]:
    rows, early, cpu = [], {}, 0.0
    raw = gconfig.shared.read_yaml(REPO / "config" / "granularisation.yaml")
    for name, joint_keys in WIND_VARIANTS.items():
        cfg = gconfig.validate({**raw, "joints": {**raw["joints"], **joint_keys}})
        out = WORK / "wind" / name.replace(" ", "_").replace(",", "").replace("=", "eq")
        out.mkdir(parents=True, exist_ok=True)
        if not (out / "breaks.txt").exists():
            grun.write_pack(cfg, out / "pack.data", out / "floes.csv", out / "joints.csv", out / "pack.json")
            grun.run_wind(cfg, 1.0, out / "pack.data", out / "floes.csv", out, out / "log.lammps")
        cpu += sum(t for t, _, _ in loop_times((out / "log.lammps").read_text()))
        breaks, series = read_breaks(out / "breaks.txt"), read_series(out / "series.txt")
        stats, first = cracks.summary(breaks, series, 0.6, 0.5, SMOOTH_DEG, RADIUS_M, BAND_M)
        lineation = _wind_lineation(out, first)
        rows.append({"variant": name, "n_breaks": len(breaks), "n_early": stats["n_early"],
                     "confinement_ratio": stats["confinement_ratio"], "line_fraction": stats["line_fraction"],
                     **{f"line_{k}": v for k, v in stats["lines"].items()},
                     **{f"joint_{k}": v for k, v in stats["shear"].items()}, **lineation})
        early[name] = first
    return pd.DataFrame(rows), early, cpu


# Loading (hypothesis 4): two joint laws, three packs each, both controls.
LOADING_SIZE_M = (240e3, 120e3)
LOADING_SEEDS = (1, 2, 3)
# law: (k_s / k_n, Weibull modulus, bending factor of the joint band)
LOADING_LAWS = {"spec k_s, Weibull 4": (SPEC_KS, 4, 0.0), "k_s = k_n, equal strengths": (1.0, 0, 0.0),
                "spec k_s, Weibull 4, bending": (SPEC_KS, 4, 1.0),
                "k_s = k_n, equal strengths, bending": (1.0, 0, 1.0)}
T_LOADING_S, V_PLATEN, SIGMA_TRACTION_PA = 40000.0, 0.01, 2.0e5    # platens: 0.33 % shortening over the run
LOADING_MARGIN_M = 2 * SPACING_M    # breaks and joints this far from every edge are the interior's


@functools.lru_cache(maxsize=None)
def _loading_pack(seed: int) -> tuple[pack.BondedPack, np.ndarray]:
    """The H5 pack of this seed and its interior joints' points [m] (shared by every law and test)."""
    p = pack.build_pack(*LOADING_SIZE_M, SPACING_M, np.random.default_rng(seed))
    joint_xy = pack.joint_points_m(p)
    interior = confinement.interior(pd.DataFrame(joint_xy, columns=["x", "y"]), p, LOADING_MARGIN_M)
    return p, np.ascontiguousarray(interior[["x", "y"]].to_numpy())    # row-major, as joint_points_m gives


def loading() -> tuple[pd.DataFrame, dict, dict]:
    """Uniaxial compression of the same packs by platens and by tractions; per run the lineation of
    the interior breaks (more than two spacings from every edge; with tractions the first of them,
    as many as the platens made) and its random-draw level; the LAMMPS CPU seconds per bending factor."""
    cfg = gconfig.load(REPO / "config" / "granularisation.yaml")
    rows, maps, profiles, cpu = [], {}, {}, {}
    for law_name, (ks_over_kn, weibull, bending) in LOADING_LAWS.items():
        for seed in LOADING_SEEDS:
            p, joints_in = _loading_pack(seed)
            variables = _loading_variables(cfg, ks_over_kn, weibull, bending, seed)
            n_platens = None
            for control in ("platens", "tractions"):
                out = WORK / "loading" / f"{control}_{law_name.replace(' ', '_').replace(',', '').replace('=', 'eq')}_seed{seed}"
                if not (out / "breaks.txt").exists():
                    if control == "platens":
                        confinement.run_platens(p, {**variables, "v_platen": V_PLATEN}, out)
                    else:
                        confinement.run(p, 0.0, {**variables, "sigma_max": SIGMA_TRACTION_PA}, out)
                cpu[bending] = cpu.get(bending, 0.0) + sum(t for t, _, _ in loop_times((out / "log.lammps").read_text()))
                breaks = confinement.interior(read_breaks(out / "breaks.txt"), p, LOADING_MARGIN_M)
                if control == "platens":
                    n_platens = len(breaks)
                else:    # force control runs away after its peak and breaks nearly every joint: its first
                    breaks = breaks.iloc[:n_platens]    # breaks, as many as the platens made, are compared
                profile, null, modes = _lineation(breaks, joints_in, seed)
                profiles[(control, law_name, seed)] = (profile, null)
                lines = _modes(cracks.line_angles(breaks, RADIUS_M, BAND_M)["line_deg"].to_numpy())
                rows.append({"control": control, "law": law_name, "bending": bending, "seed": seed, "n_floes": p.n_floes,
                             "n_interior_breaks": len(breaks), **modes,
                             **{f"line_{k}": v for k, v in lines.items() if k in ("mode_pos_deg", "mode_neg_deg",
                                                                                  "bimodal")}})
                if seed == LOADING_SEEDS[0] and bending == 0.0:
                    maps[(control, law_name)] = (breaks, p)
    return pd.DataFrame(rows), (maps, profiles), cpu


# The pack's own strength envelope (hypothesis 7): platen tests at constant confining stress.
ENVELOPE_SIGMA_1_PA = (0.0, 1000.0, 2500.0, 5000.0, 10000.0)
ENVELOPE_LAW = "spec k_s, Weibull 4"
STRIP_M = SPACING_M      # the platens' and side strips' width
T_CONFINE_S = 2000.0     # the confining stress is ramped in over this time


def _loading_variables(cfg: dict, ks_over_kn: float, weibull: float, bending: float, seed: int) -> dict:
    j = cfg["joints"]
    return {"h": cfg["ice"]["thickness_m"], "rho": cfg["ice"]["density_kg_m3"],
            "joint_k_n": j["k_n_Pa_m"], "joint_k_s": ks_over_kn * j["k_n_Pa_m"],
            "joint_sigma_t": j["tensile_strength_Pa"], "joint_sigma_c": j["compressive_strength_Pa"],
            "joint_mu": j["friction"], "joint_zeta": j["damping_ratio"], "joint_weibull_m": weibull,
            "joint_bending": bending, "joint_seed": seed,
            "stiffness_scale": 2.0e-3, "dt": 2.0, "t_ramp": T_LOADING_S, "n_series": 200, "strip_m": STRIP_M}


def dilatancy_angle_deg(series: pd.DataFrame, length_m: float, v_platen: float, level: float = 0.8,
                        t_start_s: float = T_CONFINE_S) -> float:
    """The pack's dilatancy angle through its peak (2d), sin psi = (d eps_l - d eps_a) / (d eps_l + d eps_a),
    over the loading from ``level`` of the peak stress before it (not before ``t_start_s``, the end of
    the confinement's ramp) to ``level`` after it (or the end); eps_a the shortening between the
    platens (2 v t / length), eps_l the widening of the side strips. Sides that close by more than the
    volume change a shear allows (ratio below -1, or sides closing faster than the platens) give -90 deg."""
    time, width = series["time"].to_numpy(), series["width_y"].to_numpy()
    stress = -series["sigma_2"].to_numpy()
    peak = int(np.argmax(stress))
    below = np.nonzero((stress[:peak + 1] < level * stress[peak]) & (time[:peak + 1] >= t_start_s))[0]
    before = int(below[-1]) if below.size else int(np.searchsorted(time, t_start_s))
    fallen = np.nonzero(stress[peak:] <= level * stress[peak])[0]
    after = peak + int(fallen[0]) if fallen.size else len(stress) - 1
    d_axial = 2.0 * v_platen * (time[after] - time[before]) / length_m
    d_lateral = (width[after] - width[before]) / width[0]
    if d_lateral + d_axial <= 0.0:    # the sides close at least as fast as the platens: compaction
        return -90.0
    return math.degrees(math.asin(max(-1.0, (d_lateral - d_axial) / (d_lateral + d_axial))))


def _friction_angle_deg(slope):
    """phi from the principal-stress envelope's slope N = tan^2(45 + phi/2); NaN below N = 1."""
    slope = np.asarray(slope, dtype=float)
    return np.where(slope >= 1.0, np.degrees(np.arcsin(np.clip((slope - 1.0) / (slope + 1.0), 0.0, 1.0))), np.nan)


def envelope() -> tuple[pd.DataFrame, pd.DataFrame, dict, float]:
    """Platen tests of the H5 packs (spec law) with the sides held at a confining stress sigma_1: each
    run's peak sigma_2, post-peak dilatancy and fault directions (lineation); per sigma_1 the pack's
    tangent friction angle phi_t from the mean envelope's local slope and the shear-band angles
    that theory gives from it: Coulomb 45 - phi_t/2, Arthur 45 - (phi_t + psi)/4, Roscoe 45 - psi/2."""
    cfg = gconfig.load(REPO / "config" / "granularisation.yaml")
    ks_over_kn, weibull, bending = LOADING_LAWS[ENVELOPE_LAW]
    rows, maps, cpu = [], {}, 0.0
    for seed in LOADING_SEEDS:
        p, joints_in = _loading_pack(seed)
        for sigma_1 in ENVELOPE_SIGMA_1_PA:
            out = WORK / "envelope" / f"sigma1_{sigma_1:g}_seed{seed}"
            if not (out / "breaks.txt").exists():
                confinement.run_platens(p, {**_loading_variables(cfg, ks_over_kn, weibull, bending, seed),
                                            "v_platen": V_PLATEN, "sigma_lateral": sigma_1,
                                            "t_confine": T_CONFINE_S}, out)
            cpu += sum(t for t, _, _ in loop_times((out / "log.lammps").read_text()))
            series = pd.read_csv(out / "series.txt", sep=" ")
            breaks = confinement.interior(read_breaks(out / "breaks.txt"), p, LOADING_MARGIN_M)
            modes = _lineation(breaks, joints_in, seed)[2]
            rows.append({"sigma_1_Pa": sigma_1, "seed": seed, "n_interior_breaks": len(breaks),
                         "sigma_2_peak_Pa": float(-series["sigma_2"].min()),
                         "dilatancy_deg": dilatancy_angle_deg(series, p.width_m - 2 * STRIP_M, V_PLATEN),
                         **{f"fraction_{name}": float(np.mean(breaks["mode"] == code))
                            for code, name in joints.MODES.items()}, **modes})
            if seed == LOADING_SEEDS[0]:
                maps[sigma_1] = (breaks, p)
    runs = pd.DataFrame(rows)
    sigma_1 = np.asarray(ENVELOPE_SIGMA_1_PA)
    by = runs.groupby("sigma_1_Pa")
    mean_peak = by["sigma_2_peak_Pa"].mean().to_numpy()
    # the envelope's local slope N = d sigma_2 / d sigma_1 (neighbouring levels' secants), of the mean
    # peaks and pack by pack
    slope = np.gradient(mean_peak, sigma_1, edge_order=1)
    per_pack = np.array([np.gradient(g.sort_values("sigma_1_Pa")["sigma_2_peak_Pa"].to_numpy(), sigma_1, edge_order=1)
                         for _, g in runs.groupby("seed")])
    phi_t = _friction_angle_deg(slope)
    phi_packs = _friction_angle_deg(per_pack)

    def fault_abs(g):
        return np.abs(np.r_[g["lineation_pos_deg"], g["lineation_neg_deg"]])

    psi = by["dilatancy_deg"].median().to_numpy()
    levels = pd.DataFrame({
        "sigma_1_Pa": sigma_1, "sigma_2_peak_mean_Pa": mean_peak, "envelope_slope": slope,
        "friction_angle_deg": phi_t, "friction_angle_packs_min_deg": np.nanmin(phi_packs, axis=0),
        "friction_angle_packs_max_deg": np.nanmax(phi_packs, axis=0), "pack_friction": np.tan(np.radians(phi_t)),
        "dilatancy_deg": psi, "coulomb_deg": 45.0 - phi_t / 2, "arthur_deg": 45.0 - (phi_t + psi) / 4,
        "roscoe_deg": 45.0 - psi / 2,
        "fault_median_abs_deg": [float(np.median(fault_abs(g))) for _, g in by],
        "fault_q25_deg": [float(np.percentile(fault_abs(g), 25)) for _, g in by],
        "fault_q75_deg": [float(np.percentile(fault_abs(g), 75)) for _, g in by],
        "faults_within_15_of_90": [int(np.sum(fault_abs(g) >= 75.0)) for _, g in by],
        "two_sets": by["lineation_two_sets"].sum().to_numpy(), "n_runs": by.size().to_numpy(),
        **{f"fraction_{name}": by[f"fraction_{name}"].mean().to_numpy() for name in joints.MODES.values()}})
    return runs, levels, maps, cpu


def envelope_figure(runs: pd.DataFrame, levels: pd.DataFrame, maps: dict, path: Path) -> None:
    fig, axes = plt.subplots(1, 5, figsize=(21, 4.2), gridspec_kw={"width_ratios": [1, 1, 1.05, 1.05, 1.25]})
    a = axes[0]
    for seed, g in runs.groupby("seed"):
        a.plot(g["sigma_1_Pa"] / 1e3, g["sigma_2_peak_Pa"] / 1e3, "o-", ms=4, lw=0.6, label=f"pack {seed}")
    a.plot(levels["sigma_1_Pa"] / 1e3, levels["sigma_2_peak_mean_Pa"] / 1e3, "ks-", lw=1.2, label="mean")
    s1 = np.linspace(0, levels["sigma_1_Pa"].max(), 50)
    n_joint = math.tan(math.radians(45 + math.degrees(math.atan(0.6)) / 2)) ** 2
    ucs = levels["sigma_2_peak_mean_Pa"].iloc[0]
    a.plot(s1 / 1e3, (ucs + n_joint * s1) / 1e3, "k:", lw=1, label=f"Coulomb, joint mu 0.6 (slope {n_joint:.2f})")
    a.set_xlabel("confining stress sigma_1 [kPa]")
    a.set_ylabel("peak platen stress sigma_2 [kPa]")
    a.set_title("the pack's strength envelope", fontsize=9)
    a.legend(fontsize=7)
    b = axes[1]
    x = levels["sigma_1_Pa"] / 1e3
    for i, (seed, g) in enumerate(runs.groupby("seed")):
        for col in ("lineation_pos_deg", "lineation_neg_deg"):
            b.plot(g["sigma_1_Pa"] / 1e3, g[col].abs(), "o", ms=3.5, color="0.6",
                   label="each run's two fault sets" if i == 0 and col == "lineation_pos_deg" else None)
    b.plot(x, levels["fault_median_abs_deg"], "ks-", label="faults (lineation), median")
    b.plot(x, levels["coulomb_deg"], "-", color="tab:blue", label="Coulomb 45 - phi_t/2")
    b.plot(x, levels["arthur_deg"], "-", color="tab:green", label="Arthur 45 - (phi_t + psi)/4")
    b.plot(x, levels["roscoe_deg"], "-", color="tab:red", label="Roscoe 45 - psi/2")
    b.axhline(THETA, color="k", ls="--", lw=0.8, label=f"theta of the joint's mu ({THETA:.1f})")
    b.set_ylim(0, 92)
    b.set_xlabel("confining stress sigma_1 [kPa]")
    b.set_ylabel("|fault direction| from the compressed axis [deg]")
    b.set_title("fault angles against shear-band theory (median psi, phi_t of the mean)", fontsize=8)
    b.legend(fontsize=6)
    shown = (levels["sigma_1_Pa"].iloc[0], 5000.0, levels["sigma_1_Pa"].iloc[-1])
    for k, (ax, sigma_1) in enumerate(zip(axes[2:], shown)):
        breaks, p = maps[sigma_1]
        ax.scatter(p.x_m / 1e3, p.y_m / 1e3, s=1.5, c="0.8")
        points = ax.scatter(breaks["x"] / 1e3, breaks["y"] / 1e3, s=4, c=breaks["time"] / 1e3, cmap="viridis",
                            vmin=0.0, vmax=T_LOADING_S / 1e3)    # one time scale for the three maps
        ax.set_aspect("equal")
        ax.set_xlabel("x [km] (compressed)")
        ax.set_ylabel("y [km]")
        ax.set_title(f"sigma_1 = {sigma_1 / 1e3:g} kPa, pack {LOADING_SEEDS[0]}: interior breaks", fontsize=8)
        if k == len(shown) - 1:
            fig.colorbar(points, ax=ax, shrink=0.6, label="time of break [ks]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def loading_figure(maps: dict, profiles: dict, path: Path) -> None:
    fig, axes = plt.subplots(2, 3, figsize=(15, 5.6), gridspec_kw={"width_ratios": [1, 1, 0.8]})
    for ax, ((control, law), (breaks, p)) in zip(axes[:, :2].ravel(), sorted(maps.items())):
        ax.scatter(p.x_m / 1e3, p.y_m / 1e3, s=1.5, c="0.8")
        ax.scatter(breaks["x"] / 1e3, breaks["y"] / 1e3, s=4, c=breaks["time"], cmap="viridis")
        for sign in (-1, 1):    # the conjugate directions through the centre
            t = math.radians(sign * THETA)
            ax.plot([120 - 60 * math.cos(t), 120 + 60 * math.cos(t)], [60 - 60 * math.sin(t), 60 + 60 * math.sin(t)],
                    "k--", lw=0.8)
        ax.set_aspect("equal")
        ax.set_title(f"{control}, {law}, seed {LOADING_SEEDS[0]} (colour: time of break)", fontsize=8)
        ax.set_xlabel("x [km] (compressed)")
    colours = dict(zip(LOADING_LAWS, ("tab:blue", "tab:orange", "tab:green", "tab:red")))
    for ax, control in zip(axes[:, 2], ("platens", "tractions")):
        for (c, law, seed), (profile, null) in profiles.items():
            if c == control:
                ax.plot(profile["angle_deg"], profile["contrast"] / null, lw=0.9, color=colours[law],
                        label=law if seed == LOADING_SEEDS[0] else None)
        ax.axhline(1.0, color="k", lw=0.8)
        for sign in (-1, 1):
            ax.axvline(sign * THETA, color="k", ls="--", lw=0.8)
        ax.set_xlim(-90, 90)
        ax.set_xlabel("direction from the compressed axis [deg]")
        ax.set_ylabel("lineation / random-draw level")
        n_runs = sum(c == control for c, _, _ in profiles)
        ax.set_title(f"{control}: {n_runs} runs", fontsize=8)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure(example: dict, weakest: dict, early: dict, path: Path) -> None:
    fig, axes = plt.subplots(2, 2, figsize=(10, 8.4))
    bins = np.arange(-90, 91, 7.5)
    a = axes[0, 0]
    for (name, angles), colour in zip(example.items(), ("tab:orange", "tab:blue")):
        a.hist(angles[np.isfinite(angles)], bins=bins, histtype="step", lw=1.8, color=colour, label=name)
    a.set_title("1. faults at ±θ through a random pack (synthetic)", fontsize=9)
    b = axes[0, 1]
    for (ks, angles), colour in zip(weakest.items(), ("tab:green", "tab:purple")):
        b.hist(angles, bins=bins, histtype="step", lw=1.8, color=colour,
               label=f"k_s/k_n = {ks:.2f}: 40 weakest joints x {len(SEEDS)} packs")
        for sign in (-1, 1):
            b.axvline(sign * joints.network_failure(ks, 0.6)[0], color=colour, ls=":", lw=1.2)
    b.set_title("2. first-failing joints, elastic pack, uniaxial (dotted: network theory)", fontsize=9)
    c = axes[1, 0]
    first = early["spec k_s, Weibull 4"]
    colours = {1: "tab:blue", 2: "k", 3: "tab:red", 4: "tab:purple"}
    for _, r in first.iterrows():
        t = math.radians(r["psi_deg"] + 90.0)
        c.plot([r["x"] - 2e3 * math.cos(t), r["x"] + 2e3 * math.cos(t)],
               [r["y"] - 2e3 * math.sin(t), r["y"] + 2e3 * math.sin(t)], color=colours[int(r["mode"])], lw=1.2)
    c.set_aspect("equal")
    c.set_title("3. default wind 1 Pa: first half of the breaks (blue tension, red/purple shear)", fontsize=9)
    c.set_xlabel("x [m] (wind towards +x, coast at the right)")
    d = axes[1, 1]
    for name, first in early.items():
        d.hist(first["line_deg"].dropna(), bins=bins, histtype="step", lw=1.5, label=name)
    d.set_title("3. crack lines of the early wind breaks", fontsize=9)
    for ax in (a, b, d):
        for sign in (-1, 1):
            ax.axvline(sign * THETA, color="k", ls="--", lw=1)
        ax.set_xlim(-90, 90)
        ax.set_xlabel("angle from the compressive axis [deg]")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> dict:
    WORK.mkdir(parents=True, exist_ok=True)
    meas, example = measurement()
    law, weakest = joint_law()
    wind_table, early, cpu = wind()
    loading_table, (maps, profiles), loading_cpu = loading()
    envelope_runs, envelope_levels, envelope_maps, envelope_cpu = envelope()
    for name, table in (("measurement", meas), ("joints", law), ("wind", wind_table), ("loading", loading_table),
                        ("envelope_runs", envelope_runs), ("envelope", envelope_levels)):
        table.to_csv(HERE / f"diagnosis_{name}.csv", index=False)
    figure(example, weakest, early, HERE / "diagnosis.png")
    loading_figure(maps, profiles, HERE / "diagnosis_loading.png")
    envelope_figure(envelope_runs, envelope_levels, envelope_maps, HERE / "diagnosis_envelope.png")
    return {"envelope_runs": envelope_runs, "envelope": envelope_levels, "envelope_lammps_s": envelope_cpu,
            "measurement": meas, "joints": law, "wind": wind_table, "wind_lammps_s": cpu, "loading": loading_table,
            "loading_lammps_s": loading_cpu[0.0], "bending_lammps_s": sum(loading_cpu.values()) - loading_cpu[0.0]}


if __name__ == "__main__":
    main()
