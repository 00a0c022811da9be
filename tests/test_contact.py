"""The floe contact law against analytic binary collisions (linear spring-dashpot
with Coulomb friction): restitution, contact duration, energy, tangential impulse."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from floerheo import config, contact
from floerheo.dumps import column, read_custom_dump

from .conftest import DECKS, run_lmp

K_N = 5.0e9 * 0.5  # E h [N/m], faithful stiffness


def _collide(tmp_path, r1, r2, e_n, b=0.0, v0=1.0, mu_g=0.7, dt_safety=0.005):
    m1, m2 = (920 * 0.5 * np.pi * r**2 for r in (r1, r2))
    m_eff = m1 * m2 / (m1 + m2)
    t_c = contact.binary_contact_time_s(m_eff, K_N, e_n)
    dt = dt_safety * contact.binary_contact_time_s(min(m1, m2) / 2, K_N)
    n_steps = int(2.0 * t_c / dt) + int(2.0e-3 * r1 / v0 / dt) + 50
    run_lmp(DECKS / "two_floes.lmp", tmp_path, {"r1": r1, "r2": r2, "v0": v0, "b": b, "e_n": e_n, "mu_g": mu_g,
                                                "dt_safety": dt_safety, "n_steps": n_steps})
    frames = read_custom_dump(tmp_path / "state.dump")
    cols = {name: column(frames, name)[1] for name in ("mass", "radius", "x", "y", "vx", "vy", "omegaz")}
    steps = column(frames, "x")[0]
    return steps * dt, cols, t_c, m_eff


@pytest.mark.lammps
@pytest.mark.parametrize("ratio", [1, 10, 100, 1000])
@pytest.mark.parametrize("e_n", [0.5, 0.9])
def test_head_on_restitution_and_duration(tmp_path, ratio, e_n):
    t, c, t_c, _ = _collide(tmp_path, 1.0, float(ratio), e_n)
    dist = np.hypot(c["x"][:, 0] - c["x"][:, 1], c["y"][:, 0] - c["y"][:, 1])
    touching = dist < c["radius"][0, 0] + c["radius"][0, 1]
    assert touching.any() and not touching[-1]
    duration = touching.sum() * (t[1] - t[0])
    assert_allclose(duration, t_c, rtol=0.01)  # resolution: dt = t_c / 200
    rel_before = c["vx"][0, 0] - c["vx"][0, 1]
    rel_after = c["vx"][-1, 0] - c["vx"][-1, 1]
    assert_allclose(-rel_after / rel_before, e_n, rtol=6e-3)
    # Momentum is conserved exactly.
    p = np.sum(c["mass"] * c["vx"], axis=1)
    assert_allclose(p[-1], p[0], rtol=1e-10)


@pytest.mark.lammps
def test_elastic_collision_conserves_energy(tmp_path):
    t, c, _, _ = _collide(tmp_path, 1.0, 3.0, 1.0)
    ke = 0.5 * np.sum(c["mass"] * (c["vx"] ** 2 + c["vy"] ** 2), axis=1)
    assert_allclose(ke[-1], ke[0], rtol=1e-3)  # dt = t_c / 200


@pytest.mark.lammps
@pytest.mark.parametrize("ratio", [1, 10, 1000])
def test_oblique_sliding_collision_tangential_impulse(tmp_path, ratio):
    """A grazing impact slides throughout: tangential impulse = mu_g x normal impulse
    (Coulomb cap), never more. Elastic normal law: with damping the normal force turns
    slightly attractive just before separation while the cap uses |F_n|."""
    mu_g = 0.3
    t, c, _, _ = _collide(tmp_path, 2.0, 2.0 * ratio, 1.0, b=0.8, mu_g=mu_g)
    # Normal and tangent at first contact; the contact turns little in a stiff, short collision.
    dist = np.hypot(c["x"][:, 0] - c["x"][:, 1], c["y"][:, 0] - c["y"][:, 1])
    k = int(np.argmax(dist < c["radius"][0].sum()))
    n = np.array([c["x"][k, 1] - c["x"][k, 0], c["y"][k, 1] - c["y"][k, 0]])
    n /= np.linalg.norm(n)
    tang = np.array([-n[1], n[0]])
    dv = np.array([c["vx"][-1, 1] - c["vx"][0, 1], c["vy"][-1, 1] - c["vy"][0, 1]])
    j_n, j_t = c["mass"][0, 1] * dv @ n, c["mass"][0, 1] * dv @ tang
    assert j_n > 0
    assert abs(j_t) <= mu_g * j_n * (1 + 1e-3)
    assert abs(j_t) / j_n == pytest.approx(mu_g, rel=0.02)


@pytest.mark.lammps
def test_time_step_rule_matches_the_deck(tmp_path):
    cfg = config.validate({"name": "t", "sweep": {"alpha": [1.4], "beta_m": [20], "pressure_Pa": [1], "version": ["A"]},
                           "fsd": {"total_area_m2": 1e5}})
    log = run_lmp(DECKS / "two_floes.lmp", tmp_path, {"r1": 1.0, "r2": 1.0, "n_steps": 1})
    line = [ln for ln in log.splitlines() if ln.startswith("floerheo: binary contact time")][0]
    dt_deck = float(line.split("= ")[-1].split()[0])
    assert_allclose(dt_deck, contact.time_step_s(cfg, 1.0), rtol=1e-10)
    # The measured contact time of the notes: 1.69 ms for r = 1 m at k_n = E h.
    assert_allclose(contact.binary_contact_time_s(920 * 0.5 * np.pi / 2, K_N), 1.69e-3, rtol=0.01)


@pytest.mark.lammps
def test_deck_refuses_a_time_step_above_the_limit_it_is_passed(tmp_path):
    """The deck's refusal uses the limit the workflow passes (contact.DT_SAFETY_MAX), not its own copy."""
    import subprocess

    from floerheo import lammps_run

    def run(dt_safety, dt_safety_max):
        cmd = lammps_run.command(DECKS / "two_floes.lmp", {"inputs": str(lammps_run.INPUTS_DIR), "n_steps": 1,
                                                             "dt_safety": dt_safety, "dt_safety_max": dt_safety_max})
        return subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)

    assert run(0.05, 0.04).returncode != 0
    assert "dt_safety = 0.05 exceeds the stability limit 0.04" in (tmp_path / "log.lammps").read_text()
    assert run(0.05, contact.DT_SAFETY_MAX).returncode == 0


# -- The contact and time-step rules in closed form (no LAMMPS) --------------------------------

def rules_cfg(**numerics):
    """E 1 GPa, h 0.5 m, nu 0.3, rho 920 kg/m^3; pressures 6 and 2 kPa; ocean at (0.3, 0.4) m/s."""
    return {"floe": {"youngs_modulus_Pa": 1.0e9, "thickness_m": 0.5, "poisson_ratio": 0.3, "density_kg_m3": 920.0,
                     "friction": 0.7, "restitution": 0.5, "tangential_damping_ratio": 0.25},
            "numerics": {"stiffness_scale": 1.0e-3, "dt_safety": 0.02, "neighbor": "multi", "skin_d_min": 0.5,
                         "contact_pair": "granular", **numerics},
            "sweep": {"pressure_Pa": [6000.0, 2000.0]},
            "ocean": {"density_kg_m3": 1027.0, "drag_coefficient": 5.0e-3, "velocity_m_s": [0.3, 0.4]}}


def test_stiffness_rules_in_closed_form():
    cfg = rules_cfg()
    assert contact.stiffness_scale(cfg, 6000.0) == 1.0e-3
    assert_allclose(contact.normal_stiffness_N_m(cfg), 1.0e-3 * 1.0e9 * 0.5)
    assert_allclose(contact.tangential_stiffness_N_m(cfg), 5.0e5 * 2 * (1 - 0.09) / (1.7 * 1.3))
    assert_allclose(contact.stiffness_number(cfg, 6000.0), 5.0e5 / (6000.0 * 0.5))
    # k_n = kappa p h: the sweep's smallest pressure without one, never stiffer than E h.
    by_number = rules_cfg(stiffness_number=200.0)
    assert_allclose([contact.stiffness_scale(by_number), contact.stiffness_scale(by_number, 6000.0)], [4.0e-4, 1.2e-3])
    assert_allclose(contact.stiffness_number(by_number, 6000.0), 200.0)
    assert contact.stiffness_scale(rules_cfg(stiffness_number=1.0e9), 6000.0) == 1.0


def test_contact_time_and_time_step_in_closed_form():
    assert_allclose(contact.binary_contact_time_s(2.0, 8.0), np.pi / 2)          # omega_0 = 2 rad/s
    assert_allclose(contact.binary_contact_time_s(2.0, 8.0, 1.0), np.pi / 2)
    assert_allclose(contact.binary_contact_time_s(2.0, 8.0, 0.5), np.sqrt(np.pi**2 + np.log(0.5) ** 2) / 2)
    assert_allclose(contact.disc_mass_kg([1.0, 2.0], rules_cfg()), 920.0 * 0.5 * np.pi * np.array([1.0, 4.0]))
    m = 920.0 * 0.5 * np.pi * 1.5**2  # two floes of the smallest radius 1.5 m: m_eff = m / 2
    assert_allclose(contact.time_step_s(rules_cfg(), 1.5), 0.02 * np.pi * np.sqrt(m / 2 / 5.0e5))
    assert_allclose(contact.time_step_s(rules_cfg(stiffness_number=200.0), 1.5, 6000.0),
                    0.02 * np.pi * np.sqrt(m / 2 / (200.0 * 6000.0 * 0.5)))


def test_drag_rate_in_closed_form():
    """rho_w C_dw (|u_ocean| + sqrt(p / rho)) / (rho h); |u_ocean| = 0.5 m/s."""
    speed = 0.5 + np.sqrt(6000.0 / 920.0)
    assert_allclose(contact.drag_rate_per_s(rules_cfg(), 6000.0), 1027.0 * 5.0e-3 * speed / (920.0 * 0.5))


def test_deck_variables():
    cfg = rules_cfg()
    assert contact.material_variables(cfg, 6000.0) == {
        "h": 0.5, "rho": 920.0, "E": 1.0e9, "nu": 0.3, "mu_g": 0.7, "e_n": 0.5, "x_gamma_t": 0.25,
        "stiffness_scale": 1.0e-3, "dt_safety": 0.02, "dt_safety_max": contact.DT_SAFETY_MAX, "contact_pair": "granular"}
    # Collections by factors of 2 from d_min = 2 m, the last just above d_max = 5 m.
    assert contact.collection_bounds_m(2.0, 5.0) == [4.0, 5.0 * 1.001]
    assert contact.collection_bounds_m(1.0, 9.0) == [2.0, 4.0, 8.0, 9.0 * 1.001]
    assert contact.neighbor_variables(cfg, [1.0, 2.5, 1.2]) == {
        "neighbor_style": "multi", "skin": 1.0, "n_collections": 2, "collection_bounds": "4 5.005"}
    assert contact.neighbor_variables(rules_cfg(neighbor="bin"), [1.0, 2.5]) == {"neighbor_style": "bin", "skin": 1.0}


def test_preflight_names_each_too_soft_pressure_with_the_way_out():
    problems = contact.preflight_problems(rules_cfg(stiffness_scale=1.0e-4))  # kappa 16.7 and 50
    assert len(problems) == 2
    assert problems[0] == ("stiffness number k_n/(p h) = 16.7 at sweep.pressure_Pa = 6000 is below 100: overlaps "
                           "would exceed ~1 % of a diameter; raise numerics.stiffness_scale (now 0.0001) to at least "
                           "0.0006, or set numerics.stiffness_number (at least 100)")
    assert "k_n/(p h) = 50 at sweep.pressure_Pa = 2000" in problems[1]
    soft = rules_cfg(stiffness_scale=1.0)
    soft["floe"]["youngs_modulus_Pa"] = 1.0e5  # even k_n = E h is too soft at 6 and 2 kPa
    assert contact.preflight_problems(soft)[0].endswith(
        "even the faithful k_n = E h gives only E/p = 16.7: lower sweep.pressure_Pa to at most 1000 Pa or raise "
        "floe.youngs_modulus_Pa to at least 6e+05 Pa")
    assert contact.preflight_problems(rules_cfg()) == []  # kappa 167 and 500


def test_rules_at_a_given_pressure_and_on_their_edges():
    by_number = rules_cfg(stiffness_number=200.0)  # k_n = 200 p h: 6e5 N/m at 6 kPa
    factor = 2 * (1 - 0.09) / (1.7 * 1.3)
    assert_allclose(contact.tangential_stiffness_N_m(by_number, 6000.0), 200.0 * 6000.0 * 0.5 * factor)
    assert_allclose(contact.material_variables(by_number, 6000.0)["stiffness_scale"], 1.2e-3)
    # A largest floe exactly a power of 2 of the smallest gets no empty collection.
    assert contact.collection_bounds_m(1.0, 4.0) == [2.0, 4.0 * 1.001]
    assert contact.neighbor_variables(rules_cfg(), [0.5, 2.0])["skin"] == 0.5 * 1.0  # skin_d_min d_min
    # kappa exactly at the limit is allowed.
    assert contact.preflight_problems(rules_cfg(stiffness_number=100.0)) == []
    # The advice names the scale of the refused pressure, not the sweep's smallest.
    problems = contact.preflight_problems(rules_cfg(stiffness_number=50.0))
    assert "raise numerics.stiffness_scale (now 0.0003) to at least 0.0006" in problems[0]
    # Exactly E = 100 p: the faithful stiffness just suffices, so the advice is to use it.
    edge = rules_cfg(stiffness_scale=0.5)
    edge["floe"]["youngs_modulus_Pa"] = 6.0e5
    assert "raise numerics.stiffness_scale (now 0.5) to at least 1," in contact.preflight_problems(edge)[0]
