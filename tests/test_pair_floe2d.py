"""pair_style floe2d (lmp_plugins/pair_floe2d.cpp) against pair_style granular with the same law
(inputs/include/floe_contact.lmp, `-var contact_pair`): binary collisions, a dense pack's forces,
stress identity, restart and MPI ranks, and the shear cell's reduced numbers."""

import json
import subprocess

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import config, contact, lammps_run, lees_edwards, prepare, reduce, shear
from floerheo.dumps import column, read_custom_dump

from .conftest import DECKS, REPO, run_lmp

K_N = 5.0e9 * 0.5  # E h [N/m], faithful stiffness
STATE = ("x", "y", "vx", "vy", "omegaz")
PACK_STATE = ("xu", "yu", "vx", "vy", "omegaz")


def _collision(tmp_path, pair, r1, r2, e_n, b, mu_g, damping="coeff_restitution"):
    """Trajectory of a binary collision (tests/decks/two_floes.lmp) with one pair style."""
    m1, m2 = (920 * 0.5 * np.pi * r**2 for r in (r1, r2))
    t_c = contact.binary_contact_time_s(m1 * m2 / (m1 + m2), K_N)
    dt = 0.005 * contact.binary_contact_time_s(min(m1, m2) / 2, K_N)
    n_steps = int(2.5 * t_c / dt) + int(2.0e-3 * r1 / dt) + 50
    run_dir = tmp_path / pair
    run_dir.mkdir()
    run_lmp(DECKS / "two_floes.lmp", run_dir, {"r1": r1, "r2": r2, "b": b, "e_n": e_n, "mu_g": mu_g,
                                               "damping": damping, "dt_safety": 0.005, "n_steps": n_steps,
                                               "contact_pair": pair})
    frames = read_custom_dump(run_dir / "state.dump")
    return {name: column(frames, name)[1] for name in ("radius",) + STATE}


# (impact parameter b / (r1 + r2), restitution, friction, damping): head-on damped, a grazing
# impact sliding throughout, a low-angle impact with a high friction that sticks, and the
# engine cross-check's mass_velocity dashpot (e_n is then eta_n / m_eff [1/s]).
CASES = {
    "damped": (0.0, 0.5, 0.7, "coeff_restitution"),
    "sliding": (0.8, 0.9, 0.3, "coeff_restitution"),
    "sticking": (0.3, 0.5, 10.0, "coeff_restitution"),
    "mass_velocity": (0.5, 300.0, 0.5, "mass_velocity"),
}


@pytest.mark.parametrize("ratio", [1, 10, 1000])
@pytest.mark.parametrize("case", sorted(CASES))
def test_binary_collision_equals_granular(tmp_path, ratio, case):
    b, e_n, mu_g, damping = CASES[case]
    ref = _collision(tmp_path, "granular", 1.0, float(ratio), e_n, b, mu_g, damping)
    new = _collision(tmp_path, "floe2d", 1.0, float(ratio), e_n, b, mu_g, damping)
    dist = np.hypot(ref["x"][:, 0] - ref["x"][:, 1], ref["y"][:, 0] - ref["y"][:, 1])
    assert (dist < ref["radius"][0].sum()).any() and dist[-1] > ref["radius"][0].sum()  # touched, parted
    if b > 0:
        assert np.abs(ref["omegaz"][-1, 0]) > 1e-3  # the tangential law acted (rad/s)
    for name in STATE:
        scale = np.abs(ref[name]).max()
        # dumps carry 15 significant digits; the two styles differ by round-off only
        assert_allclose(new[name], ref[name], rtol=1e-12, atol=1e-13 * scale, err_msg=name)


# A dense periodic pack of discs of 1.0-1.1 m diameter on a hexagonal lattice of 1 m,
# overlapping by up to 10 %, with a shear flow and random velocities and spins: hundreds of
# contacts, sticking and sliding, crossing rank boundaries and the periodic images.


def _write_pack_data(path, nx=12, ny=14, seed=4711):
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    x = (i + 0.5 * (j % 2) + 0.25).ravel()
    y = (j * np.sqrt(3) / 2 + 0.25).ravel()
    n = len(x)
    d = 1.0 + 0.1 * rng.random(n)
    lx, ly = float(nx), float(ny * np.sqrt(3) / 2)
    vx = 0.05 * (y - ly / 2) + 0.02 * rng.standard_normal(n)  # a shear flow [m/s]
    vy = 0.02 * rng.standard_normal(n)
    wz = 0.05 * rng.standard_normal(n)  # [rad/s]
    lines = [f"dense pack\n\n{n} atoms\n1 atom types\n0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n-0.5 0.5 zlo zhi\n",
             "Atoms # sphere\n"]
    lines += [f"{k + 1} 1 {d[k]:.17g} 1000.0 {x[k]:.17g} {y[k]:.17g} 0.0" for k in range(n)]
    lines += ["\nVelocities\n"]
    lines += [f"{k + 1} {vx[k]:.17g} {vy[k]:.17g} 0.0 0.0 0.0 {wz[k]:.17g}" for k in range(n)]
    path.write_text("\n".join(lines) + "\n")
PACK_DECK = """
include ${inputs}/include/setup.lmp
include ${inputs}/include/floe_params.lmp
boundary p p p
read_data pack.data
include ${inputs}/include/floe_mass.lmp
include ${inputs}/include/floe_contact.lmp
include ${inputs}/include/neighbors.lmp
include ${inputs}/include/timestep.lmp
include pack_run.lmp
if "${restart_at} > 0" then "jump SELF restart"
run ${n_steps}
jump SELF finish
label restart
run ${restart_at}
if "${via_file} == yes" then "write_restart pack.restart" "clear" "read_restart pack.restart" &
  "include ${inputs}/include/neighbors.lmp" "include pack_run.lmp"
variable n_rest equal ${n_steps}-${restart_at}
run ${n_rest}
label finish
dump state all custom 1 state.dump id xu yu vx vy omegaz
dump_modify state sort id format float %.17g
dump contacts all local 1 contacts.dump c_c[1] c_c[2] c_c[3] c_c[4] c_c[5] c_c[6]
dump_modify contacts format float %.17g
run 0
print "floerheo: pack $(c_p[1]:%.17g) $(c_p[2]:%.17g) $(c_p[4]:%.17g) $(c_s_sum[1]:%.17g) $(c_s_sum[2]:%.17g) $(c_s_sum[3]:%.17g) $(vol:%.17g)"
"""
PACK_RUN = """
fix integrate all nve/sphere disc
fix plane all enforce2d
compute p all pressure NULL pair
compute s all stress/atom NULL pair
compute s_sum all reduce sum c_s[1] c_s[2] c_s[4]
compute c all pair/local fx fy p1 p2 p10 p11 cutoff radius
thermo_style custom step c_p[1] c_p[2] c_p[4] c_s_sum[1] c_s_sum[2] c_s_sum[3]
thermo 100
"""


def _pack(tmp_path, name, pair, mpi_tasks=1, restart_at=0, via_file="yes", neighbor="bin", n_steps=400):
    """Run the dense pack; return its final state, the contacts (pair/local) and the pressure
    tensor (xx, yy, xy) [N/m], summed stress/atom (xx, yy, xy) [N] and area [m^2]."""
    run_dir = tmp_path / name
    run_dir.mkdir()
    (run_dir / "pack.lmp").write_text(PACK_DECK)
    (run_dir / "pack_run.lmp").write_text(PACK_RUN)
    _write_pack_data(run_dir / "pack.data")
    # soft contacts (overlaps of ~10 % relax without a blow-up); multi: two size collections
    variables = {"contact_pair": pair, "stiffness_scale": 1.0e-5, "skin": 0.3, "neighbor_style": neighbor,
                 "n_collections": 2, "collection_bounds": "1.05 1.2", "restart_at": restart_at, "via_file": via_file,
                 "n_steps": n_steps}
    log = run_lmp(run_dir / "pack.lmp", run_dir, variables, mpi_tasks)
    state = read_custom_dump(run_dir / "state.dump")
    cols = {n: column(state, n)[1][-1] for n in PACK_STATE}
    rows = [ln.split() for ln in (run_dir / "contacts.dump").read_text().splitlines()]
    start = max(k for k, r in enumerate(rows) if r[:2] == ["ITEM:", "ENTRIES"]) + 1
    contacts = np.array(rows[start:], dtype=float)
    line = [ln for ln in log.splitlines() if ln.startswith("floerheo: pack ")][-1]
    return cols, contacts, np.array(line.split()[2:], dtype=float)


def _assert_same_state(a, b, rtol):
    for name in PACK_STATE:
        assert_allclose(b[name], a[name], rtol=rtol, atol=rtol * np.abs(a[name]).max(), err_msg=name)


def test_dense_pack_equals_granular_and_stress_identity(tmp_path):
    ref, ref_contacts, ref_thermo = _pack(tmp_path, "granular", "granular")
    new, contacts, thermo = _pack(tmp_path, "floe2d", "floe2d")
    assert len(contacts) > 150  # a dense pack: most floes touch 4-6 others
    # 400 steps of a dense pack amplify round-off; it stays far below any physical scale
    _assert_same_state(ref, new, 1e-9)
    assert len(contacts) == len(ref_contacts)
    assert_allclose(thermo, ref_thermo, rtol=1e-9)
    # Stress identity: per-contact sum of r (x) F over the area = LAMMPS's pair virial, and the
    # summed stress/atom = -virial (re-evaluated at `run 0`, the same velocities).
    fx, fy = contacts[:, 0] + contacts[:, 2], contacts[:, 1] + contacts[:, 3]
    dx, dy = contacts[:, 4], contacts[:, 5]
    area = thermo[6]
    p_xx, p_yy, p_xy = thermo[0:3]
    assert_allclose([np.sum(dx * fx) / area, np.sum(dy * fy) / area, np.sum(dx * fy) / area],
                    [p_xx, p_yy, p_xy], rtol=1e-6, atol=1e-6 * abs(p_xx))
    assert_allclose(thermo[3:6], -area * thermo[0:3], rtol=1e-6, atol=1e-6 * abs(area * p_xx))
    # the tangential part is in the columns (without it sigma_xy loses its friction share)
    assert np.abs(contacts[:, 2:4]).max() > 1e-3 * np.abs(contacts[:, 0:2]).max()


def test_restart_multi_and_two_ranks_keep_the_history(tmp_path):
    """The spring displacements live in fix NEIGH_HISTORY: a restart file half-way gives the
    run split there without one exactly, and size-collection lists and two MPI ranks
    (contacts across the rank boundary, floes migrating) give the one-rank run to round-off.
    (Splitting a run itself moves floes by ~1e-6 m here: the new run's setup evaluates the
    dashpots with full-step velocities. pair_style granular, restarted with bin lists, loses
    its contacts altogether: its cutoff comes back as 0, field notes.)"""
    ref, _, _ = _pack(tmp_path, "one", "floe2d")
    split, _, _ = _pack(tmp_path, "split", "floe2d", restart_at=200, via_file="no")
    restarted, _, _ = _pack(tmp_path, "restart", "floe2d", restart_at=200)
    _assert_same_state(split, restarted, 1e-14)
    _assert_same_state(ref, split, 1e-4)
    multi, _, _ = _pack(tmp_path, "multi", "floe2d", neighbor="multi")
    _assert_same_state(ref, multi, 1e-9)
    two, _, _ = _pack(tmp_path, "two_ranks", "floe2d", mpi_tasks=2)
    _assert_same_state(ref, two, 1e-9)


def test_bad_coefficients_are_refused_with_the_field_named(tmp_path):
    deck = tmp_path / "bad.lmp"
    deck.write_text("include ${inputs}/include/setup.lmp\nregion b block 0 1 0 1 -0.5 0.5\ncreate_box 1 b\n"
                    "pair_style floe2d\npair_coeff * * hooke 1e6 1.5 tangential linear_history 1e6 0.5 0.7\n")
    proc = subprocess.run(lammps_run.command(deck, {"inputs": str(lammps_run.INPUTS_DIR)}), cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "restitution e_n must be in (0, 1], got 1.5" in (tmp_path / "log.lammps").read_text()


# Trajectory spread of the test config's shear run (3 theta steps), measured over 12 runs
# (granular and floe2d, 6 neighbour skins each, which only reorders the force sums): standard
# deviations across runs at the most sheared step. The two styles' means agreed within
# 1.3 standard errors (mu 0.371 vs 0.385, p^c 5084 vs 5176 Pa, phi 0.845 vs 0.846).
TRAJECTORY_SD = {"mu": 0.021, "p_c_Pa": 190.0, "gamma_dot_per_s": 4e-4, "phi": 0.0016}
SE_COLUMN = {"mu": "mu_se", "p_c_Pa": "p_c_se", "gamma_dot_per_s": "gamma_dot_se", "phi": "phi_se"}


def test_shear_cell_matches_granular_within_statistical_error(sheared_run, prepared_pack, test_cfg, tmp_path):
    """The test config's shear run (floe2d, the default) against the same run with granular:
    their time series are equal until the flow's chaos amplifies round-off (~3000 steps here),
    and the reduced mu, p^c, shear rate and phi lie within 3 combined standard errors of the two
    runs (at least the trajectory spread above)."""
    assert test_cfg["numerics"]["contact_pair"] == "floe2d"
    cfg = config.validate({**_raw(test_cfg), "numerics": {**_raw(test_cfg)["numerics"], "contact_pair": "granular"}})
    group = config.RunGroup(1.5, 10.0, 6000.0, "A")
    shear.run_shear(cfg, group, prepared_pack / "floes.csv", prepared_pack / "prepared.data", tmp_path,
                    tmp_path / "log.lammps")
    assert "pair_style  granular" in (tmp_path / "log.lammps").read_text()
    ref_ts, new_ts = (np.loadtxt(d / "timeseries.txt") for d in (tmp_path, sheared_run))
    assert ref_ts.shape == new_ts.shape
    early = ref_ts[:, 0] < 3000  # steps
    assert early.sum() >= 8
    scale = np.abs(ref_ts[early]).max(axis=0)  # per column, the stress components' against
    scale[-3:] = scale[-3:].max()  # the tensor's largest (S_xy alone is near 0 at theta = 0)
    # The blow-up guard re-evaluates every contact through compute pair/local every 2 contact
    # times, which nudges granular's trajectory at round-off (its single() touches the contact
    # state; floe2d's does not): the series agree to 1e-5 before chaos amplifies that. Measured
    # on this pack: identical to the last digit for 1500 steps, then at most 2e-6 by step 3000,
    # growing ~2.5x every 370 steps.
    assert np.all(np.abs(new_ts[early] - ref_ts[early]) <= 1e-5 * scale)
    info = json.loads((prepared_pack / "fsd.json").read_text())
    ref, _ = reduce.reduce_run(tmp_path, info, cfg)
    new, _ = reduce.reduce_run(sheared_run, info, test_cfg)
    # Within 3 combined standard errors of the two runs' own estimates (the autocorrelation-time
    # errors the replica study confirms, bench/replicas), and never tighter than the trajectory
    # spread measured above.
    for name, sd in TRAJECTORY_SD.items():
        se = np.hypot(new[SE_COLUMN[name]], ref[SE_COLUMN[name]])
        print(name, new[name].tolist(), ref[name].tolist(), (3 * se).tolist())
        assert np.all(np.abs(new[name] - ref[name]) <= np.maximum(3 * se, 3 * np.sqrt(2) * sd)), name


def test_lees_edwards_mode_equals_granular_until_chaos(tmp_path):
    """The rate-controlled mode (triclinic box, fix deform remap v: ghost velocities carry the
    shear) gives granular's time series until round-off is amplified (3 samples here)."""
    raw = _raw(config.load(REPO / ".test" / "lees_edwards.yaml"))
    cfg = config.validate(raw)
    prepare.write_floe_set(cfg, 1.5, 10.0, tmp_path / "floes.csv", tmp_path / "fsd.json")
    prepare.prepare_pack(cfg, tmp_path / "floes.csv", tmp_path / "fsd.json", tmp_path / "prepared.data",
                         tmp_path / "prep.log")
    series = {}
    for pair in ("granular", "floe2d"):
        run = tmp_path / pair
        run.mkdir()
        pair_cfg = config.validate({**raw, "numerics": {**raw["numerics"], "contact_pair": pair}})
        lees_edwards.run_shear(pair_cfg, config.RunGroup(1.5, 10.0, 6000.0, "B"), tmp_path / "floes.csv",
                               tmp_path / "fsd.json", tmp_path / "prepared.data", run, run / "log.lammps")
        assert f"pair_style  {pair}" in (run / "log.lammps").read_text()
        series[pair] = np.loadtxt(next(run.glob("timeseries*.txt")))
    ref, new = series["granular"], series["floe2d"]
    assert ref.shape == new.shape and len(ref) > 8
    # Samples equal to 1e-5 of the largest value (the guard's contact re-evaluation nudges
    # granular's trajectory, see the wall test) until round-off has grown: the first 3
    # (measured 0, 8e-7, 8e-7, then 1.5e-5).
    rel = np.abs(new - ref).max(axis=1) / np.abs(ref).max()
    print("relative difference per sample:", np.array2string(rel[:12], precision=2))
    assert rel[:3].max() <= 1e-5


def _raw(cfg: dict) -> dict:
    """A validated config as raw input again (validate refuses nothing it filled in)."""
    return json.loads(json.dumps(cfg))


@pytest.mark.parametrize("pair", ["floe2d", "granular"])
def test_shear_cell_stays_in_plane_without_enforce2d(tmp_path, test_cfg, prepared_pack, pair):
    """The shear deck drops fix enforce2d with floe2d (its forces have no z component and its
    torques no in-plane one, nor has any other force of the cell: forcing, rigid top, drag):
    z, v_z, f_z, omega_x, omega_y and the in-plane torques stay exactly 0 through a version-B
    shear run (drag on) and 2000 steps more, written every 100. granular keeps the fix."""
    cfg = config.validate({**_raw(test_cfg), "numerics": {**_raw(test_cfg)["numerics"], "contact_pair": pair}})
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, "B"), radii)
    variables.update(theta_start=20.0, n_theta=1, spinup_time=10.0, window_time=20.0, dump_contacts=0)
    run = lammps_run.run_deck(DECKS / "shear_in_plane.lmp", {**variables, "data_in": "prepared.data"},
                              {name: tmp_path / name for name in ("plane.dump", "frames_0.dump")},
                              tmp_path / "log.lammps", inputs={"prepared.data": prepared_pack / "prepared.data"})
    fixes = [line.split()[3] for line in run.log_text.splitlines() if line.startswith("fix ")]
    assert ("enforce2d" in fixes) == (pair == "granular") and "floe/drag" in fixes
    after = read_custom_dump(tmp_path / "plane.dump")
    assert len(after) >= 20  # every 100 steps of the 2000
    for name in ("z", "vz", "fz", "omegax", "omegay", "tqx", "tqy"):
        assert np.all(column(after, name)[1] == 0.0), name
    during = read_custom_dump(tmp_path / "frames_0.dump")
    for name in ("z", "vz"):
        assert np.all(column(during, name)[1] == 0.0), name
    # The layer flows and spins: these zeros are not those of a pack at rest [m/s, rad/s].
    assert np.abs(column(during, "vx")[1][-1]).max() > 1e-3
    assert np.abs(column(during, "omegaz")[1][-1]).max() > 1e-4
