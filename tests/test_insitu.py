"""In-situ reduction of the wall cell (floerheo/insitu.py): the records LAMMPS sums on every frame
step give the same rows and profiles as the floe and contact frames of the same run."""

import copy
import json
import shutil

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import checkpoint, config, dumps, reduce, shear
from floerheo.dumps import TruncatedOutputError

from .conftest import shear_run

RTOL = 1e-6  # in-situ against frame-based, every quantity (measured: 4e-8 at worst, phi_se)


@pytest.fixture(scope="module")
def drag_run(tmp_path_factory, test_cfg, prepared_pack):
    """A version-B run of the test config (drag on every moving floe), frames and contacts written."""
    return shear_run(tmp_path_factory, test_cfg, prepared_pack, "B", "shear_b")


def _assert_same_tables(a: pd.DataFrame, b: pd.DataFrame, skip=()):
    assert list(a.columns) == list(b.columns)
    for col in a.columns:
        if col in skip:
            continue
        if a[col].dtype.kind in "fc":
            assert_allclose(a[col].to_numpy(), b[col].to_numpy(), rtol=RTOL, atol=0, equal_nan=True, err_msg=col)
        else:
            assert a[col].tolist() == b[col].tolist(), col


@pytest.mark.parametrize("version", ["A", "B"])
def test_in_situ_and_frame_based_reductions_agree(version, sheared_run, drag_run, prepared_pack, test_cfg):
    """Every column of steps.csv and profiles.csv, both versions (B: the drag term), from the
    same LAMMPS run: the in-situ records against the floe and contact frames, to 1e-6."""
    run = {"A": sheared_run, "B": drag_run}[version]
    info = json.loads((prepared_pack / "fsd.json").read_text())
    steps, profiles = reduce.reduce_run(run, info, test_cfg, version)
    ref_steps, ref_profiles = reduce.reduce_run(run, info, test_cfg, version, source="frames")
    assert set(steps.contact_stress_source) == {"in-situ contact sums"}
    assert set(ref_steps.contact_stress_source) == {"contact frames"}
    _assert_same_tables(steps, ref_steps, skip=("contact_stress_source",))
    _assert_same_tables(profiles, ref_profiles)
    # Not vacuous: the quantities compared move (flow, drag, both off-diagonals differ); the last
    # theta step flows several times faster than the first (measured with floe2d: 3.9x in B).
    assert steps.v_top_mean.iloc[-1] > 2 * abs(steps.v_top_mean.iloc[0])
    assert (steps.p_k_Pa > 0).all() and (steps.p_rot_Pa < 0).all() and (steps.tau_c_antisym_Pa != 0).all()
    assert (steps.drag_shear_Pa != 0).all() if version == "B" else (steps.drag_shear_Pa == 0).all()


@pytest.mark.mpi
def test_two_ranks_sum_every_contact_once(tmp_path, prepared_pack, test_cfg):
    """Under mpiexec -n 2 the plugin's sums are reduced over the ranks (each contact counted once,
    on the rank owning its floe i): the in-situ rows agree with the frames' as on one rank."""
    group = config.RunGroup(1.5, 10.0, 6000.0, "B")
    shear.run_shear(test_cfg, group, prepared_pack / "floes.csv", prepared_pack / "prepared.data", tmp_path,
                    tmp_path / "log.lammps", mpi_tasks=2)
    assert "on 2 procs" in (tmp_path / "log.lammps").read_text()
    info = json.loads((prepared_pack / "fsd.json").read_text())
    steps, profiles = reduce.reduce_run(tmp_path, info, test_cfg, "B")
    ref_steps, ref_profiles = reduce.reduce_run(tmp_path, info, test_cfg, "B", source="frames")
    _assert_same_tables(steps, ref_steps, skip=("contact_stress_source",))
    _assert_same_tables(profiles, ref_profiles)


def test_records_are_sums_of_the_frames(sheared_run, test_cfg):
    """Record by record: LAMMPS's sums (plugin compute floe/contact_sums, the deck's reduce and
    reduce/chunk computes) against the same sums of the frames written on those steps."""
    from floerheo import insitu

    cell = dumps.read_cell(sheared_run / "cell.json")
    counts = dumps.wall_counts(cell)
    record, bins = dumps.read_insitu_window(sheared_run, 2, counts.frames[2])
    frames = dumps.read_frames(sheared_run / "frames_2.dump", counts.frames[2])
    contacts = dumps.read_contacts(sheared_run / "contacts_2.dump", counts.frames[2])
    sums, ref_bins = insitu.frame_sums(frames, contacts, cell, test_cfg, test_cfg["reduce"]["profile_bins"])
    assert record.step.tolist() == sums.step.tolist() == [f.step for f in frames]
    for col in sums.columns:
        if col in ("F_bottom_N", "F_top_N"):  # the plugin keeps the sign of the force on the layer
            assert_allclose(np.abs(record[col]), sums[col], rtol=1e-8, err_msg=col)
        elif col != "step":
            assert_allclose(record[col], sums[col], rtol=1e-7, atol=1e-9 * np.abs(sums[col]).max(), err_msg=col)
    assert_allclose(bins, ref_bins, rtol=1e-7, atol=1e-9 * np.abs(ref_bins).max())
    # sigma_12 != sigma_21: tangential forces make the contact sum asymmetric.
    assert np.all(np.abs(record.S_12_Nm - record.S_21_Nm) > 1e-6 * np.abs(record.S_12_Nm))


def test_mean_branch_length_and_its_inertial_number(sheared_run, prepared_pack, test_cfg):
    """Each window's mean branch length lies between the shortest and longest branch of its
    contacts (the contact frames), and I with it is l gamma_dot sqrt(rho / p_c)."""
    info = json.loads((prepared_pack / "fsd.json").read_text())
    steps, _ = reduce.reduce_run(sheared_run, info, test_cfg)
    counts = dumps.wall_counts(dumps.read_cell(sheared_run / "cell.json"))
    col = {name: k for k, name in enumerate(dumps.CONTACT_COLUMNS)}
    for k, row in steps.iterrows():
        contacts = dumps.read_contacts(sheared_run / f"contacts_{k}.dump", counts.frames[k])
        lengths = np.concatenate([np.hypot(c[:, col["dx"]], c[:, col["dy"]]) for c in contacts.values()])
        assert lengths.min() < row.branch_length_m < lengths.max()
        assert 0.9 * info["d_min_m"] < row.branch_length_m < info["d_max_m"]  # two smallest to two largest
        assert_allclose(row.inertial_number_branch, row.branch_length_m * row.shear_rate_per_s
                        * np.sqrt(test_cfg["floe"]["density_kg_m3"] / row.p_c_Pa), rtol=1e-12)


def test_default_outputs_are_the_records_only(raw_default_cfg, test_cfg):
    """The default config writes no floe or contact frames; asking for them adds them."""
    cfg = config.validate(copy.deepcopy(raw_default_cfg))
    assert cfg["output"]["floe_frames"] is False and cfg["output"]["contact_frames"] is False
    names = shear.output_names(cfg)
    n = len(config.theta_steps_deg(cfg))
    assert names == ["timeseries.txt", "cell.json"] + [f"{kind}_{k}.txt" for k in range(n) for kind in ("insitu", "bins")]
    assert {"frames_0.dump", "contacts_0.dump"} <= set(shear.output_names(test_cfg))
    variables = shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, "A"), np.array([5.0, 10.0]))
    assert variables["dump_frames"] == 0 and variables["dump_contacts"] == 0
    assert variables["profile_bins"] == cfg["reduce"]["profile_bins"]


def test_frame_based_reduction_asks_for_the_frames(sheared_run, prepared_pack, test_cfg, tmp_path):
    lean = tmp_path / "lean"
    lean.mkdir()
    for f in sheared_run.iterdir():
        if not f.name.endswith(".dump"):
            (lean / f.name).symlink_to(f)
    info = json.loads((prepared_pack / "fsd.json").read_text())
    assert len(reduce.reduce_run(lean, info, test_cfg)[0]) == 3  # the records suffice
    with pytest.raises(FileNotFoundError, match="set output.floe_frames: true"):
        reduce.reduce_run(lean, info, test_cfg, source="frames")
    with pytest.raises(ValueError, match="source = 'dumps'"):
        reduce.reduce_run(lean, info, test_cfg, source="dumps")


def _cut(path, n_lines):
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:n_lines]))


def test_readers_refuse_cut_records(sheared_run, tmp_path):
    run = shutil.copytree(sheared_run, tmp_path / "run")
    counts = dumps.check_run_dir(run)
    n_bins = dumps.read_insitu_bins(run / "bins_1.txt")[1].shape[1]
    _cut(run / "bins_1.txt", 3 + (1 + n_bins) * 2 + 4)  # two whole blocks and a part
    with pytest.raises(TruncatedOutputError, match="bins_1.txt: the block of step"):
        dumps.check_run_dir(run)
    _cut(run / "bins_1.txt", 3 + (1 + n_bins) * 2)
    with pytest.raises(TruncatedOutputError, match=f"bins_1.txt: holds 2 frames, the run wrote {counts.frames[1]}"):
        dumps.check_run_dir(run)
    _cut(run / "insitu_0.txt", 2 + 3)
    with pytest.raises(TruncatedOutputError, match=f"insitu_0.txt: holds 3 frames, the run wrote {counts.frames[0]}"):
        dumps.read_insitu(run / "insitu_0.txt", counts.frames[0])
    text = (run / "insitu_2.txt").read_text()
    (run / "insitu_2.txt").write_text(text + text.splitlines(keepends=True)[-1])
    with pytest.raises(TruncatedOutputError, match="insitu_2.txt: its steps do not increase"):
        dumps.read_insitu(run / "insitu_2.txt")


def test_records_are_cut_before_the_restart_step(sheared_run, tmp_path):
    """A resumed run's fix ave/time writes the record at its restart step again: rows and blocks
    from that step on go, comment lines stay."""
    for name in ("insitu_1.txt", "bins_1.txt"):
        path = tmp_path / name
        shutil.copy(sheared_run / name, path)
        steps = dumps.read_insitu(path).step if name.startswith("insitu") else dumps.read_insitu_bins(path)[0]
        checkpoint.trim_records(path, int(steps[3]))
        kept = dumps.read_insitu(path).step if name.startswith("insitu") else dumps.read_insitu_bins(path)[0]
        assert list(kept) == list(steps[:3])
        assert path.read_text().startswith("# Time-averaged data for fix")
