"""Energy bookkeeping of a breaking frozen pack (bond_style floe/joint, spec section 2)."""

import numpy as np
import pytest
import pandas as pd
from numpy.testing import assert_allclose

from floerheo.granularisation import pack
from floerheo.granularisation.breaks import read_breaks

from .conftest import DECKS, run_lmp


def _energy_error(tmp_path, p, dt):
    tmp_path.mkdir(parents=True, exist_ok=True)
    pack.write_data(tmp_path / "pack.data", p, 920.0, 10e3)
    run_lmp(DECKS / "breaking_pack.lmp", tmp_path,
            {"h": 1.0, "joint_k_n": 5.0e3, "joint_sigma_t": 2.0e4, "joint_sigma_c": 2.0e5, "joint_zeta": 0.0,
             "joint_weibull_m": 4, "stiffness_scale": 2.0e-3, "dt": dt, "n_steps": round(2000 / dt),
             "n_out": round(25 / dt)})
    energy = pd.read_csv(tmp_path / "energy.txt", sep=r"\s+")
    breaks = read_breaks(tmp_path / "breaks.txt")
    assert (energy["contacts"] == 0).all()
    assert len(breaks) >= 10, "the test needs joints that break"
    broken = np.array([breaks.loc[breaks["step"] <= s, "energy_J"].sum() for s in energy["step"]])
    total = energy["ke"] + energy["erot"] + energy["ebond"] + broken
    assert energy["ebond"].max() > 0.2 * total.iloc[0] and energy["erot"].max() > 1e-4 * total.iloc[0]
    return float(np.max(np.abs(total / total.iloc[0] - 1.0)))


def test_energy_closes_while_joints_break(tmp_path):
    """Undamped joints, no drag, no contacts: kinetic + rotational + elastic joint energy plus the
    energy the broken joints held (their records) stays at its initial value.

    A joint that breaks in step s loses the second half of that step's kick, an error of about
    F v dt / 2 per break: the balance closes to first order in dt (measured 4.2e-3 at dt = 0.5 s,
    1/280 of the lightest joint period, and 1.0e-3 at 0.125 s, with 30 of 119 joints broken). The floes move a
    few metres, far less than their gaps, so no contact (whose spring energy LAMMPS does not tally)
    forms."""
    p = pack.build_pack(40e3, 30e3, 4e3, np.random.default_rng(5))
    coarse = _energy_error(tmp_path / "coarse", p, 0.5)
    fine = _energy_error(tmp_path / "fine", p, 0.125)
    assert fine < 1.5e-3
    assert 3.0 < coarse / fine < 5.0    # first order in dt: it closes as dt -> 0


@pytest.mark.mpi
def test_same_breaks_on_two_mpi_ranks(tmp_path):
    """Joints live on one floe and migrate with it: 2 ranks break the same joints at the same steps."""
    p = pack.build_pack(40e3, 30e3, 4e3, np.random.default_rng(5))
    tables = []
    for ranks in (1, 2):
        d = tmp_path / f"n{ranks}"
        d.mkdir()
        pack.write_data(d / "pack.data", p, 920.0, 10e3)
        run_lmp(DECKS / "breaking_pack.lmp", d,
                {"h": 1.0, "joint_k_n": 5.0e3, "joint_sigma_t": 2.0e4, "joint_sigma_c": 2.0e5, "joint_zeta": 0.0,
                 "joint_weibull_m": 4, "stiffness_scale": 2.0e-3, "dt": 0.5, "n_steps": 4000, "n_out": 100},
                mpi_tasks=ranks)
        tables.append(read_breaks(d / "breaks.txt"))
    one, two = tables
    assert len(one) >= 10
    assert one[["step", "id_i", "id_j", "mode"]].equals(two[["step", "id_i", "id_j", "mode"]])
    assert_allclose(one["energy_J"], two["energy_J"], rtol=1e-9)
