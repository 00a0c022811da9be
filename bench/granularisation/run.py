"""The granularisation experiment at full size and its confinement sweep.

1. The wind sweep of config/granularisation_full.yaml (~6200 frozen floes of ~4 km over
   400 x 400 km) through its Snakemake workflow; its table and figures are copied here.
2. A confinement sweep: a 100 x 100 km frozen pack of equal-strength joints squeezed
   biaxially at sigma_1 / sigma_2 = R (floerheo.granularisation.confinement), against
   the joint-level Coulomb theory and R_c.
3. Refreezing and a turned wind on the default pack (floerheo.granularisation.refreeze).
4. Why the crack angles are not at the conjugate angle (diagnose.py, small packs).
Writes README.md, confinement.csv, confinement.png, refreeze.csv, the diagnosis tables and
figure, and the copied figures.

    .venv/bin/python bench/granularisation/run.py [--reuse]       (make bench-granularisation)
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE.parent))

from common import loop_times, markdown_table, write_markdown  # noqa: E402

import diagnose  # noqa: E402

from floerheo.granularisation import config as gconfig  # noqa: E402
from floerheo.granularisation import confinement, joints, pack, refreeze  # noqa: E402
from floerheo.granularisation import run as grun  # noqa: E402

FULL = REPO / "config" / "granularisation_full.yaml"
CONFINEMENTS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
FIGURES = ["crack_angles.png", "aggregate_areas.png", "failure_modes.png", "anisotropy.png"]


def full_sweep(reuse: bool) -> tuple[pd.DataFrame, float, float]:
    cfg = gconfig.load(FULL)
    results = REPO / "results" / cfg["name"]
    start = time.time()
    if not (reuse and (results / "granularisation.csv").exists()):
        subprocess.run([str(Path(sys.executable).parent / "snakemake"), "-s", str(REPO / "rules/granularisation/Snakefile"),
                        "--profile", str(REPO / "profiles/local"), "--cores", "1", "--configfile", str(FULL)],
                       cwd=REPO, check=True, env=dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}"))
    wall = time.time() - start
    lammps_s = sum(t for log in (results / "wind").glob("*/log.lammps") for t, _, _ in loop_times(log.read_text()))
    for name in FIGURES:
        shutil.copy(results / name, HERE / name)
    return pd.read_csv(results / "granularisation.csv"), wall, lammps_s


def confinement_sweep() -> tuple[pd.DataFrame, dict]:
    cfg = gconfig.load(REPO / "config" / "granularisation.yaml")
    j = cfg["joints"]
    law = joints.JointLaw(j["k_n_Pa_m"], gconfig.shear_stiffness_Pa_m(cfg), j["tensile_strength_Pa"],
                          j["compressive_strength_Pa"], j["friction"])
    p = pack.build_pack(100e3, 100e3, cfg["domain"]["floe_spacing_m"], np.random.default_rng(cfg["seed"]))
    sigma_max, ramp = 2.0e5, 40000.0
    variables = {"h": cfg["ice"]["thickness_m"], "rho": cfg["ice"]["density_kg_m3"], "joint_k_n": law.k_n,
                 "joint_k_s": law.k_s, "joint_sigma_t": law.sigma_t, "joint_sigma_c": law.sigma_c,
                 "joint_mu": law.mu, "joint_zeta": j["damping_ratio"], "joint_weibull_m": 0,
                 "stiffness_scale": 2.0e-3, "dt": 2.0, "t_ramp": ramp, "sigma_max": sigma_max, "n_series": 200}
    rows, cpu = [], 0.0
    for r in CONFINEMENTS:
        out = REPO / "results" / "bench_confinement" / f"R~{r:g}"
        breaks = confinement.run(p, r, variables, out)
        cpu += sum(t for t, _, _ in loop_times((out / "log.lammps").read_text()))
        rows.append(confinement.reduce(breaks, p, r, law, sigma_max / ramp, cfg["domain"]["floe_spacing_m"]))
    table = pd.DataFrame(rows)
    table.to_csv(HERE / "confinement.csv", index=False)
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    for name in ("tension", "shear_opening", "shear_closing", "compression"):
        a.plot(table["confinement"], table[f"fraction_{name}"], "o-", label=name)
    r_c = joints.critical_confinement(law.mu)
    for ax in (a, b):
        ax.axvline(r_c, color="k", ls="--", lw=1)
        ax.set_xlabel("confinement R = σ1/σ2")
    a.set_ylabel("fraction of first interior breaks")
    a.legend(fontsize=7)
    b.semilogy(table["confinement"], table["sigma_2_first_interior_Pa"], "o-", label="DEM: first interior break")
    b.semilogy(table["confinement"], table["sigma_2_theory_Pa"], "s--", label="homogeneous joint theory")
    b.set_ylabel("σ2 [Pa]")
    b.legend(fontsize=7)
    fig.savefig(HERE / "confinement.png", dpi=120, bbox_inches="tight")
    return table, {"n_floes": p.n_floes, "n_joints": int(len(p.bonds)), "lammps_s": cpu, "R_c": r_c}


REFREEZE_FRACTIONS = [0.0, 0.25, 0.5, 0.75, 1.0]
REFREEZE_WIND_PA = 1.0


def refreeze_sweep() -> tuple[pd.DataFrame, float]:
    """The default pack broken by 1 Pa of wind, refrozen by each fraction, the wind turned 90 deg."""
    cfg = gconfig.load(REPO / "config" / "granularisation.yaml")
    work = REPO / "results" / "bench_refreeze"
    work.mkdir(parents=True, exist_ok=True)
    grun.write_pack(cfg, work / "pack.data", work / "floes.csv", work / "joints.csv", work / "pack.json")
    grun.run_wind(cfg, REFREEZE_WIND_PA, work / "pack.data", work / "floes.csv", work / "first", work / "first" / "log.lammps")
    rows = [refreeze.run_turned(cfg, REFREEZE_WIND_PA, work / "first", work / "joints.csv", work / "floes.csv", f,
                                work / f"refreeze~{f:g}") for f in REFREEZE_FRACTIONS]
    cpu = sum(t for log in work.glob("*/log.lammps") for t, _, _ in loop_times(log.read_text()))
    table = pd.DataFrame(rows)
    table.to_csv(HERE / "refreeze.csv", index=False)
    return table, cpu


def _distances(full: pd.DataFrame, prefix: str = "crack") -> np.ndarray:
    """Distance of each measured peak (crack lines or per joint) from its conjugate line
    (+theta, -theta) [deg]."""
    theta = full["conjugate_angle_deg"].to_numpy()
    return np.concatenate([np.abs(full[f"{prefix}_mode_pos_deg"] - theta),
                           np.abs(full[f"{prefix}_mode_neg_deg"] + theta)])


def break_maps(results: Path, path: Path) -> None:
    """The first half of the breaks of each full-size wind run, coloured by their order."""
    from matplotlib.collections import LineCollection

    from floerheo.granularisation.breaks import read_breaks

    runs = sorted(results.glob("wind/wind~*/breaks.txt"), key=lambda p: float(p.parent.name.split("~")[1]))
    fig, axes = plt.subplots(1, len(runs), figsize=(4.6 * len(runs), 4.6), squeeze=False)
    for ax, breaks_path in zip(axes[0], runs):
        b = read_breaks(breaks_path)
        first = b.iloc[: len(b) // 2]
        t = np.radians(first["psi_deg"] + 90.0)
        half = 2000.0    # half a crack segment [m]
        segments = np.stack([np.column_stack([first["x"] - half * np.cos(t), first["y"] - half * np.sin(t)]),
                             np.column_stack([first["x"] + half * np.cos(t), first["y"] + half * np.sin(t)])], axis=1)
        ax.add_collection(LineCollection(segments / 1e3, array=np.arange(len(first)), cmap="viridis", lw=0.9))
        ax.set_xlim(0, 400)
        ax.set_ylim(0, 400)
        ax.set_aspect("equal")
        ax.set_title(f"{breaks_path.parent.name}: first {len(first)} of {len(b)} breaks", fontsize=9)
        ax.set_xlabel("x [km] (wind towards +x, coast at x = 400 km)")
    axes[0][0].set_ylabel("y [km] (colour: order of breaking)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def diagnosis_section(diag: dict) -> list[str]:
    """Section 4 of the README: the hypotheses for the crack angles and their measurements."""
    meas, law, wind = diag["measurement"], diag["joints"], diag["wind"]
    lines_rows, joint_rows = meas[meas["measure"] == "crack lines"], meas[meas["measure"] == "per joint"]
    spec, equal = law.iloc[0], law.iloc[1]
    err = np.abs(np.concatenate([lines_rows["mode_pos_deg"] - diagnose.THETA, lines_rows["mode_neg_deg"] + diagnose.THETA]))
    return [
        "## 4. Crack angles: hypotheses and measurements",
        "",
        "`.venv/bin/python bench/granularisation/diagnose.py` (run by this script; small packs, "
        f"{diag['wind_lammps_s']:.0f} s of LAMMPS for its wind runs). Tables `diagnosis_*.csv`.",
        "",
        "**H1, the measurement** (accepted: it could not see faults). Six straight faults at +-theta across "
        "three 100 km Poisson-disc packs (`cracks.synthetic_faults`: the joints they cross), read joint by joint "
        f"(the old measure) and as crack lines: per joint, {int(joint_rows['bimodal'].sum())} of 3 bimodal, peaks "
        "scattered over +-35 deg with bootstrap errors of 14-21 deg, because a fault through a random pack crosses "
        "joints of every orientation and two conjugate faults add up to one broad peak about the axis; as crack "
        f"lines, 3 of 3 bimodal within {err.max():.1f} deg of +-theta. The reduction now reports the crack lines "
        "(`crack_*` columns) beside the per-joint angles (`joint_*`).",
        "",
        *markdown_table(meas, ["seed", "n_breaks", "measure", "mode_pos_deg", "mode_pos_se_deg", "mode_neg_deg",
                          "mode_neg_se_deg", "dip_ratio", "bimodal"]),
        "",
        "**H2, the joint law in the network** (accepted for the per-joint angles). A joint does not see the stress "
        "on its plane but the strain across it (opening r0 eps_nn, slip r0 eps_nt), and a network of joints "
        "with k_s < k_n has a Poisson ratio nu = (1 - k_s/k_n) / (3 + k_s/k_n) (affine, Bathurst and Rothenburg) "
        "that opens the joints side by side under uniaxial compression. The joints that reach the Coulomb "
        "envelope first then open cracks at tan(2 theta_net) = k_s / (mu k_n), whatever the confinement "
        "(`joints.network_failure`): "
        f"{spec['network_theory_deg']:.1f} deg for the spec's k_s = k_n / (2 (1 + nu)) "
        f"(network nu = {spec['network_poisson_ratio']:.2f}), and theta = {equal['network_theory_deg']:.1f} deg only for "
        "k_s = k_n (nu = 0, when joint tractions are the plane's stress). Measured on elastic packs "
        f"(unbreakable joints, {int(spec['n_packs'])} packs of 60 x 60 km squeezed to 10 kPa, the 40 weakest "
        f"interior joints of each): median |angle| {spec['weakest40_median_abs_deg']:.1f} +- "
        f"{spec['weakest40_median_abs_sd_deg']:.1f} deg for the spec's k_s, {equal['weakest40_median_abs_deg']:.1f} +- "
        f"{equal['weakest40_median_abs_sd_deg']:.1f} deg for k_s = k_n (non-affine floe motion keeps it short of "
        "theta); `tests/test_granularisation_joint_loads.py` checks both. The per-joint peaks of the wind runs "
        "(section 1) straddle the spec's 16 deg.",
        "",
        *markdown_table(law, ["pack", "n_packs", "ks_over_kn", "network_poisson_ratio", "network_theory_deg",
                         "weakest40_median_abs_deg", "weakest40_median_abs_sd_deg", "weakest40_opening_share",
                         "first_failure_over_homogeneous", "load_spread"]),
        "",
        "**H3, the pack geometry** (accepted: the disc network shares its load too unevenly for faults to "
        "form). `load_spread`: std / mean of the joints' Coulomb load at one orientation, "
        f"{spec['load_spread']:.2f} in the Poisson-disc pack (the floes' non-affine motion in a disordered "
        "network), so the weakest joint breaks at "
        f"{spec['first_failure_over_homogeneous']:.2f} of the homogeneous theory's stress and the damage is "
        "diffuse, floe by floe, long before cracks interact. A triangular lattice jittered by 0.1 spacing shares "
        f"it better ({law.iloc[2]['load_spread']:.2f}; first failure at "
        f"{law.iloc[2]['first_failure_over_homogeneous']:.2f}) but its bond directions set the crack angles "
        f"(weakest joints at {law.iloc[2]['weakest40_median_abs_deg']:.0f} deg, along a lattice direction): the "
        "lattice bias the Poisson disc avoids.",
        "",
        "**H4, the loading** (rejected as the main cause). The default wind case at 1 Pa, with the spec's and "
        "equal joint stiffnesses, Weibull 4 and equal strengths: the crack lines of the early breaks have no "
        "peaks at +-theta in any variant (the map in panel 3: diffuse breaks over the whole pack, upwind too); "
        "squeezing a pack by boundary tractions, without the wind's stress gradient and the coast, gives the "
        "same diffuse damage (section 2, crack lines at R = 0). Equal strengths do not localise it either. "
        "At full size (`break_maps.png`) the first breaks gather at the two ends of the coast, where the open "
        "edges meet it, later a few long cracks run upwind at 0-30 deg to the wind (100-200 km long, from "
        "the damaged zone towards the open upwind edge); the damage near the coast stays diffuse and "
        "outweighs them in the angle histograms.",
        "",
        "![break maps](break_maps.png)",
        "",
        *markdown_table(wind, ["variant", "n_breaks", "confinement_ratio", "line_n", "line_mode_pos_deg",
                          "line_mode_neg_deg", "line_dip_ratio", "line_bimodal", "joint_mode_pos_deg",
                          "joint_mode_neg_deg", "joint_bimodal"]),
        "",
        "![diagnosis](diagnosis.png)",
        "",
        *loading_section(diag),
    ]


def loading_section(diag: dict) -> list[str]:
    """H5 of section 4: the faults seen by the lineation of the whole break pattern."""
    everything, wind = diag["loading"], diag["wind"]
    load = everything[everything["bending"] == 0.0]    # the joint band's bending is H6's

    def angles(rows):
        return np.abs(np.concatenate([rows["lineation_pos_deg"], rows["lineation_neg_deg"]]))

    def summary(rows):
        a = angles(rows)
        return (f"both sets above the random-draw level in {int(rows['lineation_two_sets'].sum())} of {len(rows)} "
                f"runs, |angle| median {np.median(a):.0f} deg (quartiles {np.percentile(a, 25):.0f}-"
                f"{np.percentile(a, 75):.0f})")

    platens, tractions = load[load["control"] == "platens"], load[load["control"] == "tractions"]
    n_floes = int(load["n_floes"].median())
    steeper = all(np.median(angles(rows)) > diagnose.THETA for rows in (platens, tractions, wind))
    verdict = ("open: two fault sets form, steeper than theta" if steeper else
               "open: two fault sets form; their angles against theta in the table")
    return [
        f"**H5, the pattern read as a whole** ({verdict}). Packs of about {n_floes} floes over {diagnose.LOADING_SIZE_M[0] / 1e3:.0f} x {diagnose.LOADING_SIZE_M[1] / 1e3:.0f} km (twice as "
        "long as wide, so a fault need not run corner to corner) shortened along x, by rigid platens at "
        f"{diagnose.V_PLATEN:g} m/s each (displacement control, `inputs/granularisation/uniaxial.lmp`) and by "
        "tractions on the end strips ramped in time (force control, `biaxial.lmp` at R = 0; it runs away after "
        "its peak and breaks nearly every joint, so its first breaks, as many as the platens made, are read); "
        f"{len(diagnose.LOADING_SEEDS)} packs for each of two joint laws, "
        f"{diag['loading_lammps_s']:.0f} s of LAMMPS. Read by the lineation (`cracks.lineation`: for each direction, "
        "std / mean over strips one spacing wide of the broken share of their joints; a fault concentrates "
        "breaks in a few strips along it; `tests/test_granularisation_cracks.py` recovers synthetic faults at "
        "+-29.5 deg within 3 deg and rejects as many randomly drawn joints), against the 95th percentile of "
        "its largest value over 40 random draws of as many joints (`lineation_null`). Platens: "
        f"{summary(platens)}; tractions: {summary(tractions)}; theta = {diagnose.THETA:.1f} deg. The crack "
        "lines of the same breaks (4 spacings' radius, `line_*`) peak at 0 in most runs: locally the breaks "
        "run along the compression (axial splitting), and only the whole pattern shows the two inclined sets. "
        "The wind runs of H4 (100 km square, coast downwind), read the same way over their early breaks: "
        f"{summary(wind)}. So the disc pack does fault in two inclined sets in all three loadings, by force "
        "or displacement alike, at angles that scatter from pack to pack about a median "
        + ("above" if steeper else "near") + " theta: not yet bimodal crack orientations within a stated "
        "tolerance of theta (the acceptance of this experiment).",
        "",
        *markdown_table(load, ["control", "law", "seed", "n_floes", "n_interior_breaks", "lineation_pos_deg",
                               "lineation_pos", "lineation_neg_deg", "lineation_neg", "lineation_null",
                               "lineation_two_sets", "line_mode_pos_deg", "line_mode_neg_deg"]),
        "",
        "![loading](diagnosis_loading.png)",
        "",
        *bending_section(everything, angles, diag["bending_lammps_s"]),
        *envelope_section(diag),
    ]


def bending_section(load: pd.DataFrame, angles, lammps_s: float) -> list[str]:
    """H6 of section 4: the joint band's bending stiffness (bond_style floe/joint ... bending F)."""
    rows = []
    for (control, law), g in load.groupby(["control", "law"], sort=False):
        a = angles(g)
        rows.append({"control": control, "law": law, "runs": len(g), "both_sets": int(g["lineation_two_sets"].sum()),
                     "n_interior_breaks_mean": g["n_interior_breaks"].mean(),
                     "median_abs_deg": np.median(a), "q25_deg": np.percentile(a, 25), "q75_deg": np.percentile(a, 75)})
    table = pd.DataFrame(rows)

    def medians(control):
        rows = load[load["control"] == control]
        bent = rows["bending"] > 0.0
        return np.median(angles(rows[bent])), np.median(angles(rows[~bent]))

    platens, tractions = medians("platens"), medians("tractions")
    n_runs = int(((load["control"] == "platens") & (load["bending"] > 0.0)).sum())
    return [
        "**H6, the joints roll freely** (not supported: bending steepens the platen runs' faults and leaves the "
        "traction runs' within their scatter). "
        "Two discs joined at one point can roll on each other without straining the joint, which floes frozen "
        "along an edge of length L cannot; in bonded-particle models that freedom lowers the assembly's "
        "friction, which would steepen its faults. `bond_style floe/joint ... bending F` gives the joint band "
        "the bending stiffness of a beam of width L, k_b = F k_n h L^3 / 12, and fails it on its edge stress "
        "F k_n (L/2) |dphi| (`tests/test_granularisation_joints.py`: the moment, the break at F = 1 and 0.5 and "
        f"the energy it held, against their closed forms). The H5 packs and controls with F = 1 ({lammps_s:.0f} s "
        "of LAMMPS; median |angle| of both sets over the runs):",
        "",
        *markdown_table(table, ["control", "law", "runs", "both_sets", "n_interior_breaks_mean", "median_abs_deg",
                                "q25_deg", "q75_deg"]),
        "",
        f"Pooled over both laws, the platen runs' faults lie {platens[0]:.1f} deg from the compressed axis with "
        f"bending against {platens[1]:.1f} without, the traction runs' {tractions[0]:.1f} against "
        f"{tractions[1]:.1f} ({n_runs} runs each, {2 * n_runs} angles): bending does not bring them nearer theta, and the "
        "bending runs break more joints (the edge stress adds to the tension). Whether bending raises the "
        "pack's friction was not measured (H7 is without it). The experiment keeps F = 0 (config "
        "`joints.bending_factor`).",
        "",
    ]


def envelope_section(diag: dict) -> list[str]:
    """H7 of section 4: the pack's own strength envelope and shear-band theory."""
    runs, levels = diag["envelope_runs"], diag["envelope"]
    first, last = levels.iloc[0], levels.iloc[-1]
    unconfined = runs[runs["sigma_1_Pa"] == first["sigma_1_Pa"]]
    sets = np.abs(np.r_[unconfined["lineation_pos_deg"], unconfined["lineation_neg_deg"]])
    confined = levels[levels["sigma_1_Pa"] >= 5000.0]
    above = levels[levels["fault_median_abs_deg"] > levels["roscoe_deg"]]
    clearly = levels[levels["fault_q25_deg"] > levels["roscoe_deg"]]
    return [
        "**H7, the pack's own friction and dilatancy** (open: the faults lie near or above the Roscoe end of "
        "the shear-band range). Theta comes from the friction of the material that faults; for a pack that is "
        "the friction of its strength envelope, which need not be the joint's mu. The H5 packs (spec law) "
        "shortened by the platens with their sides held at a confining stress sigma_1 "
        f"({', '.join(f'{v / 1e3:g}' for v in levels['sigma_1_Pa'])} kPa, ramped in over "
        f"{diagnose.T_CONFINE_S:g} s, `lateral_confinement.lmp`; `tests/test_granularisation_confinement.py` "
        f"checks the side force against sigma_1 h L, L the length between the platens), {len(runs)} runs, {diag['envelope_lammps_s']:.0f} s of "
        "LAMMPS: the peak platen stress sigma_2, the dilatancy psi through the peak (the side strips' widening "
        "against the platens' shortening, from 0.8 of the peak before it, after the ramp, to 0.8 after it; "
        "-90 where the sides close by more than a shear allows) and the faults (lineation, as H5). The "
        "envelope's local slope N = d sigma_2 / d sigma_1 (secants of the neighbouring levels, of the mean "
        "peaks; `friction_angle_packs_*`: pack by pack, those with N >= 1) gives the tangent friction angle "
        "phi_t by N = tan^2(45 + phi_t / 2), and shear-band theory gives the band's angle from the compressed "
        "axis between Coulomb's 45 - phi_t / 2 and Roscoe's 45 - psi / 2, with Arthur's 45 - (phi_t + psi) / 4 "
        "between them (Vermeer 1990, Geotechnique 40: the coarser the grains against the specimen, the nearer "
        "Roscoe). `fraction_*`: the failure modes of the interior breaks, mean over the packs.",
        "",
        *markdown_table(levels, ["sigma_1_Pa", "sigma_2_peak_mean_Pa", "envelope_slope", "friction_angle_deg",
                                 "friction_angle_packs_min_deg", "friction_angle_packs_max_deg", "pack_friction",
                                 "dilatancy_deg", "coulomb_deg", "arthur_deg", "roscoe_deg",
                                 "fault_median_abs_deg", "fault_q25_deg", "fault_q75_deg", "faults_within_15_of_90",
                                 "two_sets", "n_runs"]),
        "",
        *markdown_table(levels, ["sigma_1_Pa", "fraction_tension", "fraction_shear_opening", "fraction_shear_closing",
                                 "fraction_compression"]),
        "",
        f"Unconfined, the pack's own friction is {first['pack_friction']:.2f} (phi_t {first['friction_angle_deg']:.1f} "
        f"deg of the mean peaks, {first['friction_angle_packs_min_deg']:.0f}-{first['friction_angle_packs_max_deg']:.0f} "
        f"pack by pack), against the joint's 0.6 (31.0 deg): its Coulomb angle, "
        f"{first['coulomb_deg']:.1f} deg ({45 - first['friction_angle_packs_max_deg'] / 2:.0f}-"
        f"{45 - first['friction_angle_packs_min_deg'] / 2:.0f} pack by pack), lies at or below the faults' lower "
        "quartile, so a pack weaker in friction than its joints does not explain them. With the dilatancy it shows through the peak "
        f"(psi {first['dilatancy_deg']:.0f} deg) the band may lie up to Roscoe's {first['roscoe_deg']:.1f} deg; the "
        f"faults lie at {first['fault_median_abs_deg']:.0f} deg (quartiles {first['fault_q25_deg']:.1f}-"
        f"{first['fault_q75_deg']:.1f}), {first['fault_median_abs_deg'] - first['roscoe_deg']:.0f} deg above Roscoe "
        f"but within the scatter ({int(np.sum(sets <= first['roscoe_deg']))} of {len(sets)} sets at or below it), "
        "near where Vermeer's analysis puts a coarse material (this pack is "
        f"{diagnose.LOADING_SIZE_M[1] / diagnose.SPACING_M:.0f} floes across). With confinement the envelope "
        f"flattens (slope {first['envelope_slope']:.2f} to {last['envelope_slope']:.2f}), tension breaks give way to "
        f"shear with closing (fractions {first['fraction_tension']:.2f} to {last['fraction_tension']:.2f} and "
        f"{first['fraction_shear_closing']:.2f} to {last['fraction_shear_closing']:.2f}), the dilatancy through the "
        f"peak falls ({', '.join(f'{v:.0f}' for v in levels['dilatancy_deg'])} deg) and the fault medians rise "
        f"({', '.join(f'{v:.0f}' for v in levels['fault_median_abs_deg'])} deg), above Roscoe's angle at "
        f"{', '.join(f'{v / 1e3:g}' for v in above['sigma_1_Pa'])} kPa (its lower quartile above it at "
        f"{', '.join(f'{v / 1e3:g}' for v in clearly['sigma_1_Pa']) or 'none'}); "
        f"{int(confined['faults_within_15_of_90'].sum())} of {2 * int(confined['n_runs'].sum())} sets at "
        f"{', '.join(f'{v / 1e3:g}' for v in confined['sigma_1_Pa'])} kPa lie within 15 deg of the perpendicular "
        "to the load. Three packs a level scatter these medians by some 10-20 deg (in the previous revision of "
        "`diagnosis_envelope.csv`, whose side force was 3.4 % higher, the 2.5 and 5 kPa medians were 47 and 60.5 "
        "deg), so only the trend is measured. Where the slope "
        "falls below 1 no Coulomb angle exists (blank).",
        "",
        "![envelope](diagnosis_envelope.png)",
        "",
    ]


def main() -> None:
    reuse = "--reuse" in sys.argv
    full, wall, lammps_s = full_sweep(reuse)
    conf, info = confinement_sweep()
    refrozen, refreeze_cpu = refreeze_sweep()
    diag = diagnose.main()
    break_maps(REPO / "results" / gconfig.load(FULL)["name"], HERE / "break_maps.png")
    cfg = gconfig.load(FULL)
    pack_info = json.loads((REPO / "results" / cfg["name"] / "pack" / "pack.json").read_text())
    lines = [
        "# Granularisation benchmark",
        "",
        "Made by `make bench-granularisation` (`.venv/bin/python bench/granularisation/run.py`), on one core.",
        "",
        "## 1. Full size: `config/granularisation_full.yaml`",
        "",
        f"{pack_info['n_floes']} floes ({pack_info['n_coast']} land-fast), {pack_info['n_joints']} joints, mean "
        f"diameter {pack_info['mean_diameter_m']:.0f} m, disc concentration {pack_info['disc_concentration']:.2f}, "
        f"over 400 x 400 km; wind ramped over {cfg['wind']['ramp_s']:g} s and held {cfg['wind']['hold_s']:g} s. "
        f"CPU time: {lammps_s:.0f} s of LAMMPS for the {len(full)} wind runs"
        + (f" ({wall:.0f} s wall for the workflow)." if not reuse else "."),
        "",
        *markdown_table(full, ["wind_stress_Pa", "n_breaks", "broken_fraction", "confinement_ratio", "n_crack_lines",
                          "crack_mode_pos_deg", "crack_mode_pos_se_deg", "crack_mode_neg_deg",
                          "crack_mode_neg_se_deg", "crack_dip_ratio", "crack_bimodal", "conjugate_angle_deg"]),
        "",
        "Crack lines (`crack_*`): the straight runs of connected early breaks (first half) through each break "
        "(`floerheo/granularisation/cracks.py`, 4 floe spacings' radius), their peaks with bootstrap errors; "
        "bimodal: two peaks away from 0 and +-90 deg with a dip between them below 0.8 of the lower "
        "(`crack_dip_ratio`). Per joint, the early shear ruptures (`joint_*`) against the network theory of "
        "the first-failing joints (`joint_theory_angle_deg`):",
        "",
        *markdown_table(full, ["wind_stress_Pa", "n_early_shear", "joint_mode_pos_deg", "joint_mode_pos_se_deg",
                          "joint_mode_neg_deg", "joint_mode_neg_se_deg", "joint_bimodal", "joint_theory_angle_deg"]),
        "",
        *markdown_table(full, ["wind_stress_Pa", "n_aggregates", "outline_mode_pos_deg", "outline_mode_neg_deg",
                          "outline_bimodal", "aggregate_exponent_k", "aggregate_k_ci95_lo",
                          "aggregate_k_ci95_hi", "aggregate_fit_status"]),
        "",
        "Aggregate shapes (`reduced/wind~T/shapes.csv`, aggregates of at least 5 floes): the two directions "
        "holding most of each outline's perimeter and the acute inner angle between them, against a diamond "
        "bounded by the conjugate lines (2 theta); the median share of the perimeter along those two directions.",
        "",
        *markdown_table(full, ["wind_stress_Pa", "n_aggregate_shapes", "aggregate_acute_angle_median_deg",
                          "diamond_angle_deg", "aggregate_two_direction_share"]),
        "",
        *markdown_table(full, ["wind_stress_Pa", "fraction_tension", "fraction_shear_opening", "fraction_shear_closing",
                          "fraction_compression", "dominant_mode"]),
        "",
        "![crack angles](crack_angles.png)",
        "",
        "![aggregate areas](aggregate_areas.png)",
        "",
        "![failure modes](failure_modes.png)",
        "",
        *markdown_table(full, ["wind_stress_Pa", "crack_anisotropy", "crack_direction_deg", "joint_fabric_anisotropy",
                          "k_mech_per_s"]),
        "",
        "![anisotropy](anisotropy.png)",
        "",
        "## 2. Confinement sweep",
        "",
        f"A {info['n_floes']}-floe, {info['n_joints']}-joint frozen pack (100 x 100 km, equal joint strengths) "
        f"squeezed by edge tractions, sigma_2 ramped to 200 kPa over 40 000 s, sigma_1 = R sigma_2; the first 40 "
        f"breaks more than two floe spacings from an edge. R_c = {info['R_c']:.3f}. CPU time: "
        f"{info['lammps_s']:.0f} s of LAMMPS.",
        "",
        *markdown_table(conf, ["confinement", "sigma_2_first_interior_Pa", "sigma_2_theory_Pa", "theory_mode",
                          "fraction_tension", "fraction_shear_opening", "fraction_shear_closing",
                          "fraction_compression", "shear_near_conjugate", "joint_mode_pos_deg",
                          "joint_mode_neg_deg", "crack_mode_pos_deg", "crack_mode_neg_deg", "crack_bimodal"]),
        "",
        "`shear_near_conjugate`: the share of shear ruptures whose crack lies within 10 deg of +-theta "
        f"({40 / 180:.3f} for uniformly spread cracks); `joint_mode_*`: their peaks; `crack_mode_*`: the peaks "
        "of the crack lines through the first 200 interior breaks.",
        "",
        "![confinement](confinement.png)",
        "",
        "## 3. Refreezing and a turned wind",
        "",
        f"The default pack (`config/granularisation.yaml`) broken by {REFREEZE_WIND_PA:g} Pa of wind against the coast; "
        "then the intact joints relax, a fraction of the broken joints whose floes lie within 1 km refreezes, "
        "every joint draws a new strength, and the same wind blows turned by 90 deg "
        f"(`floerheo/granularisation/refreeze.py`). CPU time: {refreeze_cpu:.0f} s of LAMMPS.",
        "",
        *markdown_table(refrozen, ["refreeze_fraction", "refrozen", "joints_second_run", "breaks_second_run",
                              "breaks_on_old_cracks", "breaks_new_cracks", "share_on_old_cracks",
                              "refrozen_broken_fraction", "original_broken_fraction"]),
        "",
        "`share_on_old_cracks`: the share of the second run's breaks on refrozen joints; the last two columns: "
        "the fraction of refrozen and of original joints that broke.",
        "",
        *diagnosis_section(diag),
        "## Reading the numbers",
        "",
        f"- Crack angles: the crack lines of the wind runs peak {_distances(full).min():.0f}-"
        f"{_distances(full).max():.0f} deg from the conjugate lines at +-{full['conjugate_angle_deg'].iloc[0]:.1f} deg, "
        f"{int(full['crack_bimodal'].sum())} of {len(full)} runs bimodal; the per-joint shear ruptures peak "
        f"{_distances(full, 'joint').min():.0f}-{_distances(full, 'joint').max():.0f} deg from them, near the "
        f"network theory's +-{full['joint_theory_angle_deg'].iloc[0]:.0f} deg. The acceptance criterion (bimodal "
        "crack orientations within a stated tolerance of +-theta) is not met: section 4 says why.",
        "- Failure modes: shear with opening dominates every run, the least-work mode of the joint theory "
        "(delta_s = delta_n / mu); tension (leads) is about a third, compression (ridges) under 1 % against "
        "the wind and 2-20 % in the confinement sweep above R_c.",
        "- Confinement: as R grows the first interior break needs more stress and the share of shear "
        "with opening falls while shear-closing and compressive failures grow, the trend of the theory; no "
        "sharp change at R_c is resolved with 40 breaks of one 400-floe pack.",
        "- Aggregate outlines and shapes: the long edges of the aggregates' convex outlines run along the "
        "compressive axis (table above), strips rather than diamonds bounded by +-theta; the median acute inner "
        f"angles ({full['aggregate_acute_angle_median_deg'].min():.0f}-{full['aggregate_acute_angle_median_deg'].max():.0f} "
        f"deg over {full['n_aggregate_shapes'].min()}-{full['n_aggregate_shapes'].max()} aggregates of 5 floes or "
        f"more) are not the diamond's {full['diamond_angle_deg'].iloc[0]:.0f} deg, and few aggregates are large "
        "enough to have a shape.",
        "- Aggregates: F_A is fitted only over less than a decade of area (the fit's status says so): the "
        "exponents are not constrained at this size.",
        "- Refreezing: the more leads refreeze, the larger the share of the turned wind's breaks on old "
        "cracks, and refrozen joints break more often than the joints that held (section 3). This counts "
        "breaks only: slip along leads left open (no joint to break) is deformation on old cracks that the "
        "table does not see, so the spec's statement (old cracks take up a new wind when refreezing is small, "
        "new cracks form when it is large) is not tested by it yet; the relative motion across open leads is "
        "the missing measure.",
        "- Anisotropy: the crack tensor aligns with the compressive axis (axial cracks) and the intact-joint "
        "fabric with it (joints along the load survive); k_mech is a transient fit (S taken as the last state).",
        "",
        "## Not done yet",
        "",
        "- Refreezing within one run (joints keeping their stress across the refreeze): `fix bond/create` "
        "after the hold made only 8-15 joints of ~400 broken even when every eligible pair was asked to freeze, "
        "most likely because it skips pairs still on each other's special list, where a broken joint leaves "
        "them. Section 3 restarts from the final state instead (intact joints relaxed); a refreezing rate "
        "rather than a fraction is not done.",
        "- The DEM fabric-stress relation against the EAP closure (sigma_r, sigma_s).",
        "- A pack whose faults lie at +-theta. Section 4 finds no support for the measurement (H1), the loading "
        "(H4, H5), free rolling at the joints (H6) or a pack weaker in friction than its joints (H7) as the "
        "cause, on three packs each; the faults lie near or above the Roscoe end of the shear-band range that the pack's own friction and dilatancy give, and the "
        "disc network shares its load unevenly (H3). Floes as polygons frozen along shared edges (no point "
        "joints, a load path through edges) are the candidate not yet built.",
    ]
    write_markdown(HERE, lines)


if __name__ == "__main__":
    main()
