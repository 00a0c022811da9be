"""Stress reduction: contact stress from per-contact output against LAMMPS's own virial;
kinetic and rotational parts against hand-computed values."""

import numpy as np
import pytest
import pandas as pd
from numpy.testing import assert_allclose

from floerheo import contact, dumps, stress
from floerheo.dumps import read_custom_dump

from .conftest import DECKS, run_lmp


@pytest.mark.lammps
def test_contact_stress_equals_summed_stress_atom(tmp_path, test_cfg, prepared_pack):
    radii = pd.read_csv(prepared_pack / "floes.csv").r_m
    variables = {**contact.material_variables(test_cfg), **contact.neighbor_variables(test_cfg, radii),
                 "data_in": str(prepared_pack / "prepared.data")}
    run_lmp(DECKS / "stress_check.lmp", tmp_path, variables)
    contacts = dumps.read_contacts(tmp_path / "contacts.dump")
    c = contacts[max(contacts)]
    assert len(c) > 50
    tangential = np.hypot(c[:, 6], c[:, 7])
    assert np.median(tangential) > 1e-3 * np.median(np.hypot(c[:, 4], c[:, 5]))  # friction is in play
    cols, s = read_custom_dump(tmp_path / "stress.dump")[max(contacts)]
    middle = s[:, 1] == 2
    # LAMMPS stress/atom = -(1/2) sum_j r_ij (x) f_ij, components xx, yy, xy = r_x f_y [N m].
    lammps_sum = -s[middle][:, 2:5].sum(axis=0)
    # stress.contact_stress with area 1 is sum w f (x) (x_j - x_i) = -sum w f_a r_b:
    ours = -stress.contact_stress(c, 1.0, stress.contact_weights(c, region_type=2))
    assert_allclose([ours[0, 0], ours[1, 1], ours[1, 0]], lammps_sum, rtol=1e-6)
    assert ours[0, 0] > 0 and ours[1, 1] > 0  # compressed


def test_kinetic_stress_by_hand():
    m = np.array([2.0, 3.0])
    u = np.array([1.0, -2.0])
    v = np.array([0.5, 0.0])
    sig = stress.kinetic_stress(m, u, v, area_m2=10.0)
    assert_allclose(sig, -np.array([[2 * 1 + 3 * 4, 2 * 0.5], [2 * 0.5, 2 * 0.25]]) / 10.0)
    rot = stress.rotational_stress(np.array([4.0]), np.array([0.5]), area_m2=2.0)
    assert_allclose(rot, np.eye(2) * 0.25)  # (1/2V) M Omega^2, tensile
    assert stress.pressure(rot) < 0 and stress.shear_stress(rot) == 0


def test_binned_profile_removes_a_linear_shear_flow():
    rng = np.random.default_rng(0)
    z = rng.uniform(0, 100, 5000)
    vx = 0.01 * z + rng.normal(0, 0.05, z.size)
    vy = rng.normal(0, 0.05, z.size)
    ux, uy, idx = stress.binned_mean_velocity(z, vx, vy, np.ones_like(z), np.linspace(0, 100, 51))
    # ~100 samples a bin with noise 0.05 m/s: standard error 0.005 m/s; 5 sigma allowed.
    assert_allclose(ux, 0.01 * (np.arange(50) + 0.5) * 2, atol=0.025)
    # Fluctuations about the profile have the imposed thermal variance, not the shear's.
    assert_allclose(np.var(vx - ux[idx]), 0.05**2, rtol=0.1)


def test_layer_rate_is_mass_weighted():
    """Three floes: the mass-weighted least-squares slope, worked out by hand."""
    z, u, m = np.array([0.0, 1.0, 3.0]), np.array([0.0, 0.1, 0.2]), np.array([1.0, 1.0, 2.0])
    # weighted means z 1.75, u 0.125; slope = sum m dz du / sum m dz^2 = 0.425 / 6.75
    assert_allclose(stress.velocity_gradient(z, u, m), 0.425 / 6.75)
