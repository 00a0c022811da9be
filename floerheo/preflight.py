"""Pre-flight estimates: can a schema-valid config give usable rows, at a cost that can run?

Every floe set of the sweep is drawn here exactly as its 'floes' job will draw it
(``fsd.floe_set_radii``, milliseconds even for 30 000 floes), so the floe counts, the
smallest floe (hence dt, as the decks compute it) and d_a are those of the runs. From
them and the cell geometry (box side sqrt(S_tot / c_final); wall mode: frozen bottom,
sheared layer, rigid top) follow the checks below, each refusing with its reason and
what to change. ``config.validate`` calls :func:`assess` after the schema and the
contact limits (``contact.preflight_problems``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from . import config, contact, disk, fsd  # config imports this module; used at call time only

# More floes than this in one set is beyond any run this workflow can carry (the published
# sweep's largest set has ~32 000); the estimate S_tot / <floe area> is checked before drawing.
MAX_FLOES = 1_000_000
# Time steps of one LAMMPS run (the published sweep's longest: ~8e8); 1e10 steps of
# 30 000 floes are ~10 core-years.
MAX_STEPS_PER_RUN = 1e10
# Floes expected (by area fraction) in the frozen bottom and in the rigid top: LAMMPS
# refuses a rigid body of one or zero floes, and a boundary of a few floes is no wall.
MIN_BOUNDARY_FLOES = 5.0
# MPI ranks: at most one per this many floes of the smallest floe set.
MIN_FLOES_PER_RANK = 10
# Frames, time-series samples and log lines at least this many steps apart: the decks
# round an interval up to whole steps, which lengthens a window by up to 1 / this.
MIN_STEPS_PER_OUTPUT = 10
# What one shear run may write [bytes] (floerheo/disk.py predicts it).
MAX_OUTPUT_BYTES_PER_RUN = 1e11


@dataclass
class FloeSet:
    """One floe set of the sweep as its 'floes' job will draw it (lengths in m)."""

    alpha: float
    beta_m: float
    n_floes: int
    r_min_m: float
    d_max_m: float
    d_a_m: float  # the inertial length of the reduction (reduce.inertial_length)
    box_side_m: float
    layer_height_m: float  # sheared layer (wall) or the whole cell (Lees-Edwards)
    # Floes of d_a across the layer below which the reduction flags every row
    # (reduce.min_floes_across): no velocity profile in a cell a couple of floes high.
    min_floes_across: float

    @property
    def label(self) -> str:
        return f"floe set alpha = {self.alpha:g}, beta = {self.beta_m:g} m"

    @property
    def floes_across_layer(self) -> float:
        return self.layer_height_m / self.d_a_m

    @property
    def unusable_reason(self) -> str:
        """Empty when the set can give usable rows, else why not."""
        if self.floes_across_layer < self.min_floes_across:
            return (f"the sheared layer is {self.layer_height_m:.4g} m high, {self.floes_across_layer:.3g} floes of "
                    f"d_a = {self.d_a_m:.3g} m ({self.n_floes} floes); at least {self.min_floes_across:g} are needed "
                    f"(reduce.min_floes_across)")
        if self.d_max_m >= self.layer_height_m:
            return (f"its largest floe (d_max = {self.d_max_m:.4g} m) spans the whole sheared layer "
                    f"({self.layer_height_m:.4g} m)")
        return ""


@dataclass
class Run:
    """Cost of one shear run (and of its floe set's preparation)."""

    floe_set: FloeSet
    pressure_Pa: float
    dt_s: float
    shear_steps: float
    prepare_steps: float
    output_bytes: float  # everything the shear run writes [bytes]
    disk: dict = field(default_factory=dict)  # the same by kind (floerheo.disk.run_bytes)


@dataclass
class Assessment:
    problems: list[str] = field(default_factory=list)
    floe_sets: list[FloeSet] = field(default_factory=list)
    runs: list[Run] = field(default_factory=list)

    @property
    def notes(self) -> list[str]:
        """Floe sets that run but whose rows will be flagged unusable."""
        return [f"{s.label}: {s.unusable_reason}" for s in self.floe_sets if s.unusable_reason]


def _layer_height_m(cfg: dict, box_side_m: float) -> float:
    if cfg["shear_mode"] == "lees_edwards":
        return box_side_m
    sh = cfg["shear"]
    return (1.0 - sh["frozen_fraction"] - sh["top_fraction"]) * box_side_m


def _draw_floe_set(cfg: dict, alpha: float, beta_m: float, problems: list[str]) -> FloeSet | None:
    f = cfg["fsd"]
    s_tot = f["total_area_m2"]
    label = f"floe set alpha = {alpha:g}, beta = {beta_m:g} m"
    box_side = np.sqrt(s_tot / cfg["preparation"]["concentration_final"])
    if f["kind"] == "tapered_power_law" and fsd.diameter_cap_m(cfg) <= f["d_min_m"]:
        problems.append(f"fsd.d_max_box_fraction = {f['d_max_box_fraction']:g} caps d_max at "
                        f"{fsd.diameter_cap_m(cfg):.4g} m (of the box side {box_side:.4g} m), not above fsd.d_min_m = "
                        f"{f['d_min_m']:g}: raise it above {f['d_min_m'] / box_side:.3g} (or lower fsd.d_min_m)")
        return None
    with np.errstate(all="ignore"):
        dist = fsd.floe_set_distribution(cfg, alpha, beta_m)
        mean_area = dist.mean_area_m2()
    if not np.isfinite(mean_area) or mean_area <= 0:
        problems.append(f"{label}: p(r) ~ r^-alpha exp(-r/beta) has no weight on [d_min/2, d_max/2] "
                        f"(check sweep.beta_m against fsd.d_min_m)")
        return None
    n_estimate = s_tot / mean_area
    if n_estimate > MAX_FLOES:
        problems.append(f"{label}: fsd.total_area_m2 = {s_tot:g} holds ~{n_estimate:.3g} floes, more than "
                        f"{MAX_FLOES:g}: lower fsd.total_area_m2 or raise fsd.d_min_m")
        return None
    radii, summary = fsd.floe_set_radii(cfg, alpha, beta_m)
    box_side = np.sqrt(summary.total_area_m2 / cfg["preparation"]["concentration_final"])
    d_a, _ = fsd.inertial_length_m(asdict(summary), cfg["reduce"]["inertial_length"])
    return FloeSet(alpha=alpha, beta_m=beta_m, n_floes=summary.n_floes, r_min_m=float(radii.min()),
                   d_max_m=summary.d_max_m, d_a_m=d_a, box_side_m=float(box_side),
                   layer_height_m=float(_layer_height_m(cfg, box_side)),
                   min_floes_across=cfg["reduce"]["min_floes_across"])


def _boundary_problems(cfg: dict, s: FloeSet) -> list[str]:
    if cfg["shear_mode"] == "lees_edwards":
        return []  # fully periodic: no boundary layers
    sh = cfg["shear"]
    fewest = min(sh["top_fraction"], sh["frozen_fraction"]) * s.n_floes
    if fewest >= MIN_BOUNDARY_FLOES:
        return []
    need = MIN_BOUNDARY_FLOES / min(sh["top_fraction"], sh["frozen_fraction"])
    return [f"{s.label}: {s.n_floes} floes leave ~{sh['top_fraction'] * s.n_floes:.1f} in the rigid top "
            f"(shear.top_fraction = {sh['top_fraction']:g}) and ~{sh['frozen_fraction'] * s.n_floes:.1f} in the frozen "
            f"bottom (shear.frozen_fraction = {sh['frozen_fraction']:g}); each needs at least {MIN_BOUNDARY_FLOES:g}: "
            f"raise fsd.total_area_m2 to at least ~{cfg['fsd']['total_area_m2'] * need / s.n_floes:.3g} m^2 "
            f"(~{need:.0f} floes)"]


def _time_step_words(cfg: dict, s: FloeSet, p: float, dt: float) -> str:
    """dt and what sets it, in words naming the fields."""
    k_from = ("numerics.stiffness_number x p h" if cfg["numerics"]["stiffness_number"] is not None
              else "numerics.stiffness_scale x floe.youngs_modulus_Pa x h")
    return (f"dt = {cfg['numerics']['dt_safety']:g} t_c = {dt:.3g} s for floes of r = {s.r_min_m:.3g} m "
            f"(mass {float(contact.disc_mass_kg(s.r_min_m, cfg)):.3g} kg from floe.density_kg_m3, floe.thickness_m) "
            f"and k_n = {contact.normal_stiffness_N_m(cfg, p):.3g} N/m ({k_from})")


def _output_problem(field_name: str, value: int, steps: float, what: str) -> list[tuple[str, str]]:
    if value * MIN_STEPS_PER_OUTPUT <= steps:
        return []
    return [(field_name, f"{field_name} = {value} puts outputs less than {MIN_STEPS_PER_OUTPUT} time steps apart "
             f"in {what} ({steps:.4g} steps): at most {int(steps // MIN_STEPS_PER_OUTPUT)} (the deck would "
             f"lengthen the window to fit and write a frame or sample every few steps)")]


def _windows(cfg: dict, s: FloeSet, p: float, dt: float) -> list[tuple[float, float]]:
    """(spin-up, window) time steps of each theta step or target rate of the run at ``p``."""
    if cfg["shear_mode"] == "lees_edwards":
        from . import lees_edwards  # imported here: it imports config, which imports this module

        le = cfg["lees_edwards"]
        tau_p = lees_edwards.pressure_time_s(cfg, p, s.d_a_m)
        out = []
        for inertial in le["inertial_numbers"]:
            # Rates from the sample's d_a: the inertial length the run uses differs by tens of
            # per cent, well inside the margins of these checks.
            rate = inertial * np.sqrt(p / cfg["floe"]["density_kg_m3"]) / s.d_a_m  # gamma_dot [1/s]
            # Spin-up and window last at least their feedback times in loop times, as the deck runs them.
            out.append((np.ceil(float(lees_edwards.spinup_s(cfg, rate, tau_p)) / dt),
                        float(lees_edwards.window_s(cfg, rate, tau_p)) / dt))
        return out
    sh = cfg["shear"]
    return [(np.ceil(sh["spinup_s"] / dt), sh["window_s"] / dt)] * len(config.theta_steps_deg(cfg))


def _shear_steps(cfg: dict, s: FloeSet, p: float, dt: float, problems: list) -> tuple[float, float, str]:
    """(time steps of the run, floe frames written, what sets the steps) and the output
    problems of the run at ``p``."""
    out = cfg["output"]
    where = f"{s.label}, p = {p:g} Pa, {_time_step_words(cfg, s, p, dt)}"
    if cfg["shear_mode"] == "lees_edwards":
        from . import lees_edwards  # imported here: it imports config, which imports this module

        le = cfg["lees_edwards"]
        tau_p = lees_edwards.pressure_time_s(cfg, p, s.d_a_m)
        windows = _windows(cfg, s, p, dt)
        total, fewest = sum(a + b for a, b in windows), min(b for _, b in windows)
        problems += _output_problem("output.timeseries_per_window", out["timeseries_per_window"], fewest,
                                    f"the shortest window ({where})")
        problems += _output_problem("output.thermo_per_step", out["thermo_per_step"], fewest,
                                    f"the shortest window ({where})")
        return total, 0.0, (f"lees_edwards.spinup_strain = {le['spinup_strain']:g} (at least "
                            f"spinup_feedback_times = {le['spinup_feedback_times']:g} x tau_p = {tau_p:.3g} s from "
                            f"lees_edwards.pressure_time_inertial = {le['pressure_time_inertial']:g}) + "
                            f"window_strain = {le['window_strain']:g} (at least window_feedback_times = "
                            f"{le['window_feedback_times']:g} x tau_p) at each of lees_edwards.inertial_numbers")
    sh = cfg["shear"]
    n_theta = len(config.theta_steps_deg(cfg))
    window = sh["window_s"] / dt
    per_step = np.ceil(sh["spinup_s"] / dt) + window
    for name in ("frames_per_window", "timeseries_per_window"):
        problems += _output_problem(f"output.{name}", out[name], window,
                                    f"a window of shear.window_s = {sh['window_s']:g} s ({where})")
    problems += _output_problem("output.thermo_per_step", out["thermo_per_step"], per_step,
                                f"a theta step ({where})")
    return n_theta * per_step, n_theta * out["frames_per_window"], (
        f"shear.spinup_s = {sh['spinup_s']:g} s + shear.window_s = {sh['window_s']:g} s, {n_theta} theta steps")


def relaxation_chunks_max(cfg: dict) -> int:
    """Most relaxation chunks inputs/prepare.lmp can run: up to relax_max_chunks per phase, a
    phase with the compression friction and, where it differs from floe.friction, one with the
    floes' own; each phase may go on with up to relax_max_chunks height steps (relax_height)."""
    prep = cfg["preparation"]
    friction_phases = 1 if prep["compression_friction"] == cfg["floe"]["friction"] else 2
    per_phase = prep["relax_max_chunks"] * (2 if prep["relax_height"] else 1)
    return friction_phases * per_phase


def _run_problems(cfg: dict, s: FloeSet, p: float, problems: list) -> Run:
    """Cost of the run at ``p``; its problems are appended to ``problems`` as (check, message)."""
    dt = contact.time_step_s(cfg, s.r_min_m, p)
    shear_steps, _, length = _shear_steps(cfg, s, p, dt, problems)
    prep = cfg["preparation"]
    dt_prepare = contact.time_step_s(cfg, s.r_min_m)  # prepared at the sweep's smallest pressure
    prepare_steps = (np.ceil(prep["compress_time_s"] / dt_prepare)
                     + relaxation_chunks_max(cfg) * np.ceil(prep["relax_chunk_s"] / dt_prepare))
    where = f"{s.label}, p = {p:g} Pa"
    if shear_steps > MAX_STEPS_PER_RUN:
        problems.append(("shear steps", f"shear run of {where}: ~{shear_steps:.3g} time steps of "
                        f"{_time_step_words(cfg, s, p, dt)}, more than "
                        f"{MAX_STEPS_PER_RUN:g} (years of compute; {length}): shorten the spin-up and window "
                        f"or soften the contact (numerics.stiffness_number)"))
    if prepare_steps > MAX_STEPS_PER_RUN:
        problems.append(("prepare steps", f"preparation of {s.label}: up to ~{prepare_steps:.3g} time steps of "
                        f"{_time_step_words(cfg, s, min(cfg['sweep']['pressure_Pa']), dt_prepare)} "
                        f"(preparation.compress_time_s + {relaxation_chunks_max(cfg)} chunks of relax_chunk_s: relax_max_chunks per "
                        f"relaxation phase), more than "
                        f"{MAX_STEPS_PER_RUN:g}: shorten them"))
    written = disk.run_bytes(cfg, s.n_floes, _windows(cfg, s, p, dt))
    output_bytes = sum(written.values())
    if output_bytes > MAX_OUTPUT_BYTES_PER_RUN:
        problems.append(("output bytes", f"shear run of {where}: ~{output_bytes / 1e9:.3g} GB of outputs, more than "
                         f"{MAX_OUTPUT_BYTES_PER_RUN / 1e9:g} GB: lower output.frames_per_window"
                         + (" or turn off output.floe_frames, output.contact_frames"
                            if written["floe_frames"] + written["contact_frames"] else "")))
    if "B" in cfg["sweep"]["version"] and contact.drag_rate_per_s(cfg, p) * dt > contact.DRAG_RATE_DT_MAX:
        problems.append(("drag", f"version B at {where}: the ocean drag relaxes a floe's velocity in "
                        f"{1 / contact.drag_rate_per_s(cfg, p):.3g} s, under {1 / contact.DRAG_RATE_DT_MAX:g} time "
                        f"steps of {dt:.3g} s (unstable): lower ocean.drag_coefficient, ocean.density_kg_m3 or "
                        f"ocean.velocity_m_s"))
    return Run(s, p, dt, shear_steps, prepare_steps, output_bytes, written)


def assess(cfg: dict) -> Assessment:
    """Pre-flight estimates of a schema-valid config (defaults filled in)."""
    out = Assessment()
    sw = cfg["sweep"]
    run_problems: list[tuple[str, str]] = []  # (check, message) of every run
    for alpha in dict.fromkeys(sw["alpha"]):
        for beta in dict.fromkeys(sw["beta_m"]):
            s = _draw_floe_set(cfg, float(alpha), float(beta), out.problems)
            if s is None:
                continue
            out.floe_sets.append(s)
            out.problems.extend(_boundary_problems(cfg, s))
            for p in sw["pressure_Pa"]:
                out.runs.append(_run_problems(cfg, s, float(p), run_problems))
    # Each run-level check once: its first run, and how many others break it.
    for check in dict.fromkeys(key for key, _ in run_problems):
        hits = [msg for key, msg in run_problems if key == check]
        out.problems.append(hits[0] + (f" (and {len(hits) - 1} other run(s))" if len(hits) > 1 else ""))
    if out.floe_sets and all(s.unusable_reason for s in out.floe_sets):
        out.problems += [f"no floe set can give usable rows: {note}" for note in out.notes]
    if out.floe_sets:
        fewest = min(s.n_floes for s in out.floe_sets)
        if cfg["run"]["mpi_tasks"] * MIN_FLOES_PER_RANK > fewest:
            out.problems.append(f"run.mpi_tasks = {cfg['run']['mpi_tasks']} exceeds one rank per "
                                f"{MIN_FLOES_PER_RANK} floes of the smallest floe set ({fewest} floes): at most "
                                f"{max(1, fewest // MIN_FLOES_PER_RANK)}")
        if cfg["shear_mode"] == "wall":
            thinnest = min(s.layer_height_m / (2 * s.r_min_m) for s in out.floe_sets)
            if cfg["reduce"]["profile_bins"] > thinnest:
                out.problems.append(f"reduce.profile_bins = {cfg['reduce']['profile_bins']} makes velocity-profile "
                                    f"bins thinner than the smallest floe: at most {int(thinnest)}")
    out.problems = list(dict.fromkeys(out.problems))  # a config-wide problem met by every floe set, once
    return out
