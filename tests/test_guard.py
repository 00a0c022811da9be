"""The blow-up guard of every deck (inputs/include/guard.lmp) and its overlap measure, compute
floe/overlap (lmp_plugins/compute_floe_overlap.h): the compute against the overlaps of placed
and colliding floes, injected instabilities stop the run with the reason, healthy runs at the
demo's and at faithful stiffness do not trip it."""

import json
import re
import subprocess

import numpy as np
import pandas as pd
import pytest
import yaml
from numpy.testing import assert_allclose

from floerheo import config, contact, fsd, lammps_data, lammps_run, lees_edwards, prepare, shear
from floerheo.dumps import column, read_custom_dump
from floerheo.lammps_run import INPUTS_DIR, LammpsError, run_deck

from .conftest import DECKS, REPO

# The demo's stiffness (stiffness number 833 at 6 kPa for the test config) and faithful k_n = E h.
STIFFNESS = {"demo": 1e-3, "faithful": 1.0}
HALT = re.compile(r"Fix halt condition for fix-id guard met on step (\d+) with value (\d+)")
GUARD_LINE = re.compile(r"blow-up guard every (\d+) steps \(([\d.]+) t_c\): contact overlap > "
                        r"max\(([\d.eE+-]+) r_small, ([\d.eE+-]+) r_large\)")
# guard.txt columns (guard_trace 1): step, largest overlap / r_small, largest overlap / its limit,
# kinetic-energy growth, evaluations of the compute so far.
STEP, OVER_R, OVER_LIMIT, GROWTH, EVALUATIONS = range(5)


def _wall_variables(test_cfg, prepared_pack, stiffness_scale, **extra):
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    v = shear.shear_variables(test_cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), radii)
    v.update(stiffness_scale=stiffness_scale, dump_frames=0, dump_contacts=0, **extra)
    return v


def _stopped_by_guard(deck, variables, tmp_path, data_path, output):
    """Run ``deck`` on ``data_path``, which the guard must stop: (message, halt step, reason code,
    check interval in steps); ``output`` must not be published."""
    with pytest.raises(LammpsError) as exc:
        run_deck(INPUTS_DIR / deck, {**variables, "data_in": "in.data"}, {output: tmp_path / output},
                 tmp_path / "log.lammps", inputs={"in.data": data_path})
    step, code = map(int, HALT.search(str(exc.value)).groups())
    n_guard = int(GUARD_LINE.search((tmp_path / "log.lammps.failed").read_text()).group(1))
    assert "diagnosis: the run went unstable" in str(exc.value) and not (tmp_path / output).exists()
    return str(exc.value), step, code, n_guard


# compute floe/overlap on three floes (tests/decks/floe_overlap.lmp): A (r 1 m) at the origin, B
# (r 1 m) overlapping it on the right, C (r 10 m) overlapping it on the left, across the boundary of
# two MPI ranks. floor 0.05, soft 0.06: the A-C allowance is 0.06 x 10 m, the A-B one 0.06 x 1 m, so
# the largest overlap per smaller radius (A-C) and per allowance (A-B) come from different pairs.
OVERLAP_DECK = {"r_a": 1.0, "r_b": 1.0, "r_c": 10.0, "x_b": 1.9, "y_b": 0.0137, "x_c": -10.5, "y_c": -0.0911,
                "floor": 0.05, "soft": 0.06, "dt_safety": 0.02, "stiffness_scale": 1e-3}


def _run_overlap_deck(tmp_path, mpi_tasks=1, **variables):
    """The compute's vector per printed step (step, max delta/r_small, max delta/allowance,
    contacts, evaluations) and the dumped frames of tests/decks/floe_overlap.lmp."""
    cmd = lammps_run.command(DECKS / "floe_overlap.lmp", {"inputs": str(INPUTS_DIR), **OVERLAP_DECK, **variables},
                             mpi_tasks)
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return np.atleast_2d(np.loadtxt(tmp_path / "overlap.txt")), read_custom_dump(tmp_path / "state.dump")


def _expected_overlaps(x, y, r, floor, soft):
    """(max delta / r_small, max delta / allowance, touching pairs) of one frame, from positions [m]."""
    i, j = np.triu_indices(len(r), 1)
    delta = r[i] + r[j] - np.hypot(x[i] - x[j], y[i] - y[j])
    touch = delta > 0
    if not touch.any():
        return 0.0, 0.0, 0
    r_small, r_large = np.minimum(r[i], r[j])[touch], np.maximum(r[i], r[j])[touch]
    allowance = np.maximum(floor * r_small, soft * r_large)
    return (delta[touch] / r_small).max(), (delta[touch] / allowance).max(), touch.sum()


@pytest.mark.parametrize("mpi_tasks", [1, 2])
def test_floe_overlap_equals_the_placed_overlaps(tmp_path, mpi_tasks):
    values, _ = _run_overlap_deck(tmp_path, mpi_tasks)
    d = OVERLAP_DECK
    delta_ab = d["r_a"] + d["r_b"] - np.hypot(d["x_b"], d["y_b"])  # 0.1 m
    delta_ac = d["r_a"] + d["r_c"] - np.hypot(d["x_c"], d["y_c"])  # 0.5 m
    # Round-off of the distance of positions ~10 m: 1e-15 relative, stated as 1e-12.
    assert_allclose(values[0, 1], delta_ac / d["r_a"], rtol=1e-12)
    assert_allclose(values[0, 2], delta_ab / (d["soft"] * d["r_b"]), rtol=1e-12)
    assert values[0, 3] == 2  # each pair once, also when it crosses the ranks' boundary


def test_floe_overlap_follows_a_collision_and_runs_only_when_asked(tmp_path):
    # C runs into A at 2 m/s, A into B (k_n = 1e-3 E h, restitution 0.5); the compute is printed
    # every 3rd step of 600 (0.6 s).
    # Apart at the start: B 1 mm right of A, C 5 mm left of it.
    apart = {"x_b": float(np.sqrt(2.001**2 - OVERLAP_DECK["y_b"] ** 2)),
             "x_c": -float(np.sqrt(11.005**2 - OVERLAP_DECK["y_c"] ** 2))}
    values, frames = _run_overlap_deck(tmp_path, v_c=2.0, n_steps=600, n_every=3, **apart)
    x, y, r = (column(frames, name)[1] for name in ("x", "y", "radius"))
    expected = np.array([_expected_overlaps(x[k], y[k], r[k], OVERLAP_DECK["floor"], OVERLAP_DECK["soft"])
                         for k in range(len(values))])
    assert len(values) == 201 and (values[0, 1:4] == 0).all()
    assert expected[:, 2].max() == 2 and expected[:, 0].max() > 0.01  # both pairs touched, by cm
    # Positions dumped with 17 digits: the compute equals the overlaps of the dumped frames to
    # round-off (1e-15 m in a distance of ~10 m against overlaps of ~1 cm: 1e-13, stated as 1e-10).
    assert_allclose(values[:, 1:4], expected, rtol=1e-10, atol=1e-13)
    # Evaluated once per print, not every step: its evaluation count rises by one a printed step.
    np.testing.assert_array_equal(values[:, 4], np.arange(1, len(values) + 1))


def test_healthy_demo_run_does_not_trip_and_states_the_guard(sheared_run, test_cfg, prepared_pack):
    log = (sheared_run / "log.lammps").read_text()
    n_guard, contact_times, floor, soft = GUARD_LINE.search(log).groups()
    assert "shear run finished" in log
    # Checked every 2 binary contact times: 2 / dt_safety steps.
    assert float(contact_times) == 2.0 and int(n_guard) == int(np.ceil(2.0 / test_cfg["numerics"]["dt_safety"]))
    # Soft contact: a contact whose larger floe has radius R may overlap by the larger of a head-on
    # collision of two such floes at 20 sqrt(p/rho), 20 sqrt(pi / (2 kappa)) R, and a force chain of
    # 60 times the load p h 2 R, 120 R / kappa; any contact by 5 % of its smaller floe's radius.
    kappa = contact.stiffness_number(test_cfg, 6000.0)
    assert_allclose(float(soft), max(20 * np.sqrt(np.pi / (2 * kappa)), 120 / kappa), rtol=1e-6)
    assert float(floor) == 0.05


def _thermo_lines(log_text: str) -> int:
    """Thermo lines of a shear_wall.lmp log (thermo_style prints v_overlap_over_limit: each one
    evaluates the guard's compute)."""
    return len(re.findall(r"^\s+\d+(\s+[-\d.eE+]+){6}\s*$", log_text, re.M))


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_too_large_time_step_stops_the_wall_run_within_a_few_contact_times(tmp_path, test_cfg, prepared_pack,
                                                                            stiffness):
    # dt = 0.7 t_c (pre-flight limit lifted): omega dt = 0.7 pi > 2 on the stiffest contact, beyond
    # velocity Verlet's stability limit (dt < 2 / pi t_c = 0.64 t_c): the contact springs blow up.
    v = _wall_variables(test_cfg, prepared_pack, STIFFNESS[stiffness], dt_safety=0.7, dt_safety_max=10.0,
                        theta_start=20.0, n_theta=1)
    _, step, code, n_guard = _stopped_by_guard("shear_wall.lmp", v, tmp_path, prepared_pack / "prepared.data",
                                               "timeseries.txt")
    assert code > 0
    # The pack starts at rest: the instability grows from the first contacts, and the guard halts it
    # within 60 contact times of the start (step 0; dt = 0.7 t_c: 86 steps), long before a
    # physical flow could change (inertial time ~ 100 t_c).
    print(f"{stiffness}: halted on step {step} (checks every {n_guard} steps) with reason {code}")
    assert step <= 60 / 0.7 and step % n_guard == 0


@pytest.fixture(scope="module")
def demo_dense_pack(tmp_path_factory, raw_default_cfg):
    """The demo's dense floe set (alpha 1.8, beta 20 m; ~540 floes, stiffness number 800) prepared as
    the demo prepares it: the pack of the time-step sweep in bench/stability."""
    d = tmp_path_factory.mktemp("demo_dense")
    cfg = config.validate(raw_default_cfg)
    prepare.write_floe_set(cfg, 1.8, 20.0, d / "floes.csv", d / "fsd.json")
    prepare.prepare_pack(cfg, d / "floes.csv", d / "fsd.json", d / "prepared.data", d / "log.lammps")
    return cfg, d


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_half_a_contact_time_step_trips_the_overlap_test(tmp_path, test_cfg, prepared_pack, demo_dense_pack,
                                                         stiffness):
    # dt = 0.5 t_c (pre-flight limit 0.2 t_c lifted): inside Verlet's stability limit, but a contact of
    # the smallest floes lasts 2 steps, and their overlaps outgrow their allowance without the kinetic
    # energy growing 10-fold (at the demo's stiffness the former limit, 8.4 r_min, let this run
    # through to a wrong mu). Demo: the sweep's dense cell, theta 24 deg, whose flow overshoots
    # after ~230 t_c (measured: a contact beyond its limit at half the checks from then on);
    # faithful: the test pack, where the 5 % floor of the smaller radius trips within 100 t_c.
    if stiffness == "demo":
        cfg, pack = demo_dense_pack
        radii = pd.read_csv(pack / "floes.csv").r_m
        v = {**shear.shear_variables(cfg, config.RunGroup(1.8, 20.0, 6000.0, "A"), radii),
             "dump_frames": 0, "dump_contacts": 0, "theta_start": 24.0, "n_theta": 1}
        within_t_c = 300
    else:
        pack, within_t_c = prepared_pack, 100
        v = _wall_variables(test_cfg, pack, STIFFNESS[stiffness], theta_start=20.0, n_theta=1)
    v.update(dt_safety=0.5, dt_safety_max=10.0)
    message, step, code, n_guard = _stopped_by_guard("shear_wall.lmp", v, tmp_path, pack / "prepared.data",
                                                     "timeseries.txt")
    print(f"{stiffness}: halted on step {step} (checks every {n_guard} steps) with reason {code}")
    assert code & 1 and step <= within_t_c / 0.5 and step % n_guard == 0
    assert "guard: blow-up guard every" in message and "r_large" in message  # the limit it applied, named


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_healthy_wall_run_does_not_trip(tmp_path, test_cfg, prepared_pack, stiffness):
    # Flowing cell (theta 30 deg) for 100 guard checks, at the test's stiffness and at k_n = E h.
    t_c = contact.time_step_s({**test_cfg, "numerics": {**test_cfg["numerics"],
                                                        "stiffness_scale": STIFFNESS[stiffness]}},
                              pd.read_csv(prepared_pack / "floes.csv").r_m.min()) / test_cfg["numerics"]["dt_safety"]
    v = _wall_variables(test_cfg, prepared_pack, STIFFNESS[stiffness], theta_start=30.0, n_theta=1,
                        spinup_time=100 * t_c, window_time=100 * t_c, guard_trace=1)
    run_deck(INPUTS_DIR / "shear_wall.lmp", {**v, "data_in": "prepared.data"},
             {"timeseries.txt": tmp_path / "timeseries.txt", "guard.txt": tmp_path / "guard.txt"},
             tmp_path / "log.lammps", inputs={"prepared.data": prepared_pack / "prepared.data"})
    trace = np.loadtxt(tmp_path / "guard.txt")
    assert len(trace) >= 99
    print(f"{stiffness}: largest overlap {trace[:, OVER_R].max():.3g} r_small, {trace[:, OVER_LIMIT].max():.3g} of "
          f"its limit (trips at 1), largest kinetic-energy growth {trace[:, GROWTH].max():.3g} (limit 10)")
    assert trace[:, OVER_LIMIT].max() < 1.0 and trace[:, GROWTH].max() < 10.0
    # The compute runs on the guard's schedule only: at each check for the halt test and for this
    # trace, at the few thermo lines and at the start (an every-step evaluation: 100x more).
    log_text = (tmp_path / "log.lammps").read_text()
    assert trace[-1, EVALUATIONS] <= 2 * len(trace) + _thermo_lines(log_text) + 1


def test_the_guard_does_not_change_the_trajectory(tmp_path, test_cfg, prepared_pack):
    # compute floe/overlap reads positions only (the former compute pair/local re-evaluated each
    # contact and moved a trajectory at round-off level): a flowing cell checked every 2 t_c and
    # one checked never write the same time series, digit for digit.
    t_c = contact.time_step_s(test_cfg, pd.read_csv(prepared_pack / "floes.csv").r_m.min()) / \
        test_cfg["numerics"]["dt_safety"]
    series = {}
    for contact_times in (2.0, 1e6):
        v = _wall_variables(test_cfg, prepared_pack, STIFFNESS["demo"], theta_start=30.0, n_theta=1,
                            spinup_time=50 * t_c, window_time=50 * t_c, guard_contact_times=contact_times)
        out = tmp_path / f"every_{contact_times:g}"
        run_deck(INPUTS_DIR / "shear_wall.lmp", {**v, "data_in": "prepared.data"},
                 {"timeseries.txt": out / "timeseries.txt"}, out / "log.lammps",
                 inputs={"prepared.data": prepared_pack / "prepared.data"})
        series[contact_times] = (out / "timeseries.txt").read_text()
    assert len(series[2.0].splitlines()) > 10 and series[2.0] == series[1e6]


def test_rapid_rate_controlled_flow_of_the_widest_demo_floe_set_does_not_trip(tmp_path, raw_default_cfg):
    # The demo's widest floe set (alpha 1.2, beta 30 m: r 3-52 m) at its soft contact (stiffness number
    # 800), sheared at I = 0.4, 1 and 2 (the demo's fastest rates): large-floe contacts overlap by
    # more than 2 r_min (what forced the former r_min-based limit up to 8.4 r_min), and contacts
    # reach 1.35 of a smaller floe's radius. Measured: 0.64 of its pair's limit at the most (I = 2;
    # 1.06 with the impact allowance at 12 instead of 20 sqrt(p/rho)).
    raw = {**raw_default_cfg, "shear_mode": "lees_edwards",
           "lees_edwards": {**raw_default_cfg["lees_edwards"], "inertial_numbers": [0.4, 1.0, 2.0], "spinup_strain": 1.0,
                            "window_strain": 1.0},
           "output": {**raw_default_cfg["output"], "timeseries_per_window": 100}}
    cfg = config.validate(raw)
    prepare.write_floe_set(cfg, 1.2, 30.0, tmp_path / "floes.csv", tmp_path / "fsd.json")
    prepare.prepare_pack(cfg, tmp_path / "floes.csv", tmp_path / "fsd.json", tmp_path / "prepared.data",
                         tmp_path / "prepare.log")
    radii = pd.read_csv(tmp_path / "floes.csv").r_m.to_numpy()
    assert radii.max() / radii.min() > 12  # a wide set
    d_a, _ = fsd.inertial_length_m(json.loads((tmp_path / "fsd.json").read_text()), cfg["reduce"]["inertial_length"])
    v = lees_edwards.variables(cfg, config.RunGroup(1.2, 30.0, 6000.0, "A"), radii, d_a)
    run_deck(INPUTS_DIR / "shear_lees_edwards.lmp", {**v, "guard_trace": 1, "data_in": "prepared.data"},
             {"guard.txt": tmp_path / "guard.txt"}, tmp_path / "log.lammps",
             inputs={"prepared.data": tmp_path / "prepared.data"})
    trace = np.loadtxt(tmp_path / "guard.txt")
    print(f"largest overlap {trace[:, OVER_R].max():.3g} r_small, {trace[:, OVER_LIMIT].max():.3g} of its limit, "
          f"kinetic-energy growth {trace[:, GROWTH].max():.3g}")
    assert len(trace) > 1000 and trace[:, OVER_R].max() > 1.0  # beyond the 5 % floor: the soft allowance acts
    assert trace[:, OVER_LIMIT].max() < 1.0 and trace[:, GROWTH].max() < 10.0


def _kick_smallest_floe(data_in, data_out, speed_m_s):
    """Copy of a LAMMPS data file with the smallest floe moving at speed_m_s along x1."""
    lines = data_in.read_text().splitlines()
    atoms = lines.index("Atoms # sphere") + 2
    rows = []
    for line in lines[atoms:]:
        if not line.strip():
            break
        rows.append(line.split())
    smallest = min(rows, key=lambda r: float(r[2]))[0]  # id of the smallest diameter
    vel = lines.index("Velocities") + 2
    for k in range(vel, len(lines)):
        parts = lines[k].split()
        if parts and parts[0] == smallest:
            lines[k] = f"{smallest} {speed_m_s} 0 0 0 0 0"
    data_out.write_text("\n".join(lines) + "\n")


def _place_smallest_floe_onto(data_in, data_out, overlap_fraction):
    """Copy of a LAMMPS data file with the smallest floe of the commonest type moved to overlap the
    next smallest by overlap_fraction of its radius, along x1 (columns: id type d rho x y z ...)."""
    lines = data_in.read_text().splitlines()
    first = lines.index("Atoms # sphere") + 2
    end = next(k for k in range(first, len(lines)) if not lines[k].strip())
    rows = {k: lines[k].split() for k in range(first, end)}
    kind = pd.Series([r[1] for r in rows.values()]).mode()[0]  # the moving floes: no excluded pair
    k_small, k_next = sorted((k for k, r in rows.items() if r[1] == kind), key=lambda k: float(rows[k][2]))[:2]
    r_small, r_next = float(rows[k_small][2]) / 2, float(rows[k_next][2]) / 2
    row = rows[k_small]
    row[4] = repr(float(rows[k_next][4]) + r_small + r_next - overlap_fraction * r_small)
    row[5] = rows[k_next][5]
    lines[k_small] = " ".join(row)
    data_out.write_text("\n".join(lines) + "\n")


# Overlap of the placed floe in its own radius: at the demo's stiffness (limit ~0.9 r for two floes of
# about the same size) 1.5, half its radius inside the other; at k_n = E h twice the 5 % floor.
PLACED_OVERLAP = {"demo": 1.5, "faithful": 0.1}


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_a_floe_placed_overlapping_another_stops_the_run_at_the_start(tmp_path, test_cfg, prepared_pack, stiffness):
    _place_smallest_floe_onto(prepared_pack / "prepared.data", tmp_path / "placed.data", PLACED_OVERLAP[stiffness])
    v = _wall_variables(test_cfg, prepared_pack, STIFFNESS[stiffness], theta_start=20.0, n_theta=1)
    message, step, code, _ = _stopped_by_guard("shear_wall.lmp", v, tmp_path, tmp_path / "placed.data",
                                               "timeseries.txt")
    print(f"{stiffness}: halted on step {step} with reason {code}")
    assert step == 0 and code == 1 and "blow-up guard at the start" in message


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_a_floe_with_a_huge_velocity_stops_the_lees_edwards_run(tmp_path, test_cfg, prepared_pack, stiffness):
    raw = yaml.safe_load((REPO / ".test" / "lees_edwards.yaml").read_text())
    raw["numerics"]["stiffness_scale"] = STIFFNESS[stiffness]
    cfg = config.validate(raw)
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m.to_numpy()
    v = lees_edwards.variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), radii, 30.0)
    # 100 m/s, ~40 sqrt(p/rho): its kinetic energy alone is ~75x the guard's floor. A dense pack
    # with restitution 0.5 absorbs it within the first 2 contact times, so the start is tested too.
    _kick_smallest_floe(prepared_pack / "prepared.data", tmp_path / "kicked.data", 100.0)
    message, step, code, n_guard = _stopped_by_guard("shear_lees_edwards.lmp", v, tmp_path, tmp_path / "kicked.data",
                                                     "timeseries.txt")
    print(f"{stiffness}: halted on step {step} (checks every {n_guard} steps) with reason {code}")
    assert code & 2 and step == 0  # kinetic energy far above the floor, caught at the start
    assert "kinetic energy grew" in message


@pytest.mark.parametrize("stiffness", ["demo", "faithful"])
def test_too_large_time_step_stops_the_preparation(tmp_path, test_cfg, prepared_pack, stiffness):
    cfg = {**test_cfg, "numerics": {**test_cfg["numerics"], "stiffness_scale": STIFFNESS[stiffness]}}
    floes = pd.read_csv(prepared_pack / "floes.csv")
    info = json.loads((prepared_pack / "fsd.json").read_text())
    lammps_data.write_floes_data(tmp_path / "floes.data", floes.x_m, floes.y_m, floes.r_m,
                                         info["box_side_initial_m"], cfg["floe"]["density_kg_m3"])
    v = prepare.prepare_variables(cfg, floes.r_m, info["box_side_final_m"])
    v.update(dt_safety=0.7, dt_safety_max=10.0, pressure=6000.0)
    _, step, code, n_guard = _stopped_by_guard("prepare.lmp", v, tmp_path, tmp_path / "floes.data", "prepared.data")
    print(f"{stiffness}: preparation halted on step {step} (checks every {n_guard} steps) with reason {code}")
    assert code > 0
