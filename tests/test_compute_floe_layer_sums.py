"""compute floe/layer_sums (lmp_plugins/compute_floe_layer_sums.cpp): the wall cell's in-situ floe
sums in one pass, against the atom-style variables and reduce computes they replace
(tests/decks/layer_sums_variables.lmp), on the same LAMMPS run."""

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import config, dumps, lammps_run, shear

from .conftest import DECKS
from .test_pair_floe2d import _raw

N_SUMS = 9      # m, m z, m z^2, m v_x, m z v_x, M Omega^2, drag share, drag on the top, strip area
N_BIN = 11


def _ave_time_rows(path, n_columns: int) -> np.ndarray:
    """Rows of a fix ave/time file with ``n_columns`` numbers (the data rows, not the headers)."""
    rows = [[float(v) for v in line.split()] for line in path.read_text().splitlines() if not line.startswith("#")]
    return np.array([r for r in rows if len(r) == n_columns])


def _assert_equal_to_scale(new, ref, tolerance: float = 1e-13):
    """|new - ref| <= tolerance x max |ref| of each column."""
    scale = np.abs(ref).max(axis=0)
    scale[scale == 0] = 1.0
    assert_allclose(new / scale, ref / scale, rtol=0, atol=tolerance)


@pytest.mark.parametrize("version, mpi_tasks", [("A", 1), ("B", 1), ("B", 2)])
def test_one_pass_sums_equal_the_variables(tmp_path, test_cfg, prepared_pack, version, mpi_tasks):
    """Every frame value (and every bin's 11 moments) of the plugin equals the variables' to
    1e-13 of its scale, through 600 steps of a flowing layer (version B: with drag; on 2 ranks
    too, each rank's sums reduced as compute reduce does)."""
    cfg = config.validate({**_raw(test_cfg), "numerics": {**_raw(test_cfg)["numerics"], "contact_pair": "floe2d"}})
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = shear.shear_variables(cfg, config.RunGroup(1.5, 10.0, 6000.0, version), radii)
    variables.update(theta_start=20.0, n_theta=1, spinup_time=4.0, window_time=6.0, dump_contacts=0, dump_frames=0,
                     data_in="prepared.data")
    lammps_run.run_deck(DECKS / "layer_sums_check.lmp", variables,
                        {name: tmp_path / name for name in ("layer_sums.txt", "bins.txt")}, tmp_path / "log.lammps",
                        inputs={"prepared.data": prepared_pack / "prepared.data"}, mpi_tasks=mpi_tasks)
    sums = _ave_time_rows(tmp_path / "layer_sums.txt", 1 + 2 * N_SUMS)[:, 1:]
    assert sums.shape == (6, 2 * N_SUMS)
    new, ref = sums[:, :N_SUMS], sums[:, N_SUMS:]
    _assert_equal_to_scale(new, ref)
    assert np.all(np.abs(ref[:, 3]) > 0) and np.all(ref[:, 8] > 0)    # the layer moves; its strip holds floes
    if version == "B":
        assert np.all(ref[:, 6] != 0) and np.all(ref[:, 7] != 0)      # drag in the layer and on the top
    bins = _ave_time_rows(tmp_path / "bins.txt", 1 + 2 * N_BIN)
    new_b, ref_b = bins[:, 1:1 + N_BIN], bins[:, 1 + N_BIN:]
    assert new_b.shape[0] == 6 * variables["profile_bins"]
    _assert_equal_to_scale(new_b, ref_b)
    assert ref_b[:, 0].sum() > 0
