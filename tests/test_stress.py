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
    assert_allclose(stress.rotational_stress(np.array([4.0, 2.0]), np.array([1.0, 2.0]), area_m2=2.0),
                    np.eye(2) * 0.5 * (4.0 + 8.0) / 2.0)  # sum M Omega^2 = 12 J


def test_pressure_is_minus_the_mean_normal_stress():
    sigma = np.array([[-3.0, 7.0], [11.0, -5.0]])  # off-diagonals apart from the diagonal
    assert stress.pressure(sigma) == 4.0 and stress.shear_stress(sigma) == 7.0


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


def test_contact_stress_of_no_contact_one_contact_and_unweighted():
    empty = np.zeros((0, 10))
    np.testing.assert_array_equal(stress.contact_stress(empty, 2.0), np.zeros((2, 2)))
    # One contact: force (1, 2) N on i, x_i - x_j = (-3, -4) m: sigma_ab = f_a l_b / V, weight 1.
    one = np.array([[1, 2, 2, 2, 0.5, 2.0, 0.5, 0.0, -3.0, -4.0]])
    assert_allclose(stress.contact_stress(one, 2.0), np.outer([1.0, 2.0], [3.0, 4.0]) / 2.0)
    assert_allclose(stress.contact_weights(one), [1.0])
    boundary = np.array([[1, 2, 2, 1, 0, 0, 0, 0, 0, 0], [1, 2, 3, 2, 0, 0, 0, 0, 0, 0], [1, 2, 1, 3, 0, 0, 0, 0, 0, 0]])
    assert_allclose(stress.contact_weights(boundary), [0.5, 0.5, 0.0])


def test_branch_length_sums_by_hand():
    """sum w |l| and sum w: branches (3, 4) m and (-6, 8) m, the second through the boundary (w 1/2)."""
    c = np.zeros((2, len(dumps.CONTACT_COLUMNS)))
    col = {name: k for k, name in enumerate(dumps.CONTACT_COLUMNS)}
    c[:, col["dx"]], c[:, col["dy"]] = [3.0, -6.0], [4.0, 8.0]
    assert stress.branch_length_sums(c) == (15.0, 2.0)
    total, weight = stress.branch_length_sums(c, np.array([1.0, 0.5]))
    assert (total, weight) == (10.0, 1.5)  # mean branch length 6.67 m


def test_binned_mean_velocity_edges_empty_bins_and_weights():
    """Mass-weighted bin means; floes outside the edges go to the end bins; an empty bin takes
    the linear interpolation between its filled neighbours' centres (unequal bins here)."""
    edges = np.array([0.0, 1.0, 3.0, 4.0])  # centres 0.5, 2, 3.5
    z = np.array([-0.5, 0.5, 3.5, 4.5])
    vx, vy = np.array([1.0, 3.0, 10.0, 20.0]), np.array([0.0, 2.0, 4.0, 4.0])
    m = np.array([0.25, 0.75, 0.5, 0.5])
    ux, uy, idx = stress.binned_mean_velocity(z, vx, vy, m, edges)
    assert idx.tolist() == [0, 0, 2, 2]
    assert_allclose(ux, [2.5, 2.5 + (15.0 - 2.5) * 1.5 / 3.0, 15.0])
    assert_allclose(uy, [1.5, 1.5 + (4.0 - 1.5) * 1.5 / 3.0, 4.0])
    ux, uy, idx = stress.binned_mean_velocity(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), edges)
    assert np.isnan(ux).all() and np.isnan(uy).all()
    # Floes in the first bin only: every bin of the edges, the empty ones at the nearest value.
    ux, uy, idx = stress.binned_mean_velocity(np.array([0.5]), np.array([2.0]), np.array([1.0]), np.array([1.0]), edges)
    assert ux.tolist() == [2.0, 2.0, 2.0] and uy.tolist() == [1.0, 1.0, 1.0]


def test_disc_area_below_a_line_and_drag_force():
    r = 2.0
    assert_allclose(stress.disc_area_below(r, [-3.0, -r, 0.0, r, 3.0]), [0.0, 0.0, 2 * np.pi, 4 * np.pi, 4 * np.pi])
    # Drag on the velocity relative to the ocean, (0.7, 0.6) m/s here.
    fx, fy = stress.drag_force(2.0, 1.0, 1.0, 1027.0, 5e-3, (0.3, 0.4))
    k = -np.pi * 4.0 * 1027.0 * 5e-3 * np.hypot(0.7, 0.6)
    assert_allclose([fx, fy], [k * 0.7, k * 0.6])


def test_contact_lines_count_the_tangential_x2_force():
    """Two contacts of layer floes (type 2, ids 1 and 2 at heights 1 and 1.5 m) on the frozen
    floe 3: x2 forces 1 + 1 N (normal + tangential) at branch midpoint 0.5 m, 2 + 0 N at 1 m."""
    c = np.array([[1, 3, 2, 1, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0],
                  [2, 3, 2, 1, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0]])
    lines = stress.contact_line_heights(c, np.array([1, 2, 3]), np.array([1.0, 1.5, 0.0]))
    assert_allclose([lines["z_bottom_m"], lines["force_bottom_N"]], [0.75, 4.0])
    assert np.isnan(lines["z_top_m"]) and lines["force_top_N"] == 0.0
