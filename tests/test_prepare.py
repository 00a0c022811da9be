"""The preparation stage (floerheo/prepare.py, inputs/prepare.lmp) on a reduced-area pack with
the published FSD shape: placed at 0.85, compressed to 0.90, relaxed.

The sample: S_tot = 200^2 m^2 (1/56 of the published area), d_min = 2 m, d_max from the taper
with the published box fraction 0.6, alpha 1.4, beta 20 m: 177 floes. Compressed with friction
0.7 throughout (the former protocol) it comes to 0.90 under a contact pressure of ~1400 Pa and
creeps on under it; compressed frictionless it relaxes fully (measured 5.8 s, with friction
switched on for the last chunk).
"""

import re

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from floerheo import config, prepare
from floerheo.lammps_run import LammpsError

PRESSURE_PA = 600.0  # the sweep's smallest pressure sets k_n (stiffness number 800) and the tolerance


def _cfg(**preparation) -> dict:
    return config.validate({
        "name": "t", "fidelity": "quick",
        "sweep": {"alpha": [1.4], "beta_m": [20], "pressure_Pa": [PRESSURE_PA], "version": ["A"]},
        "fsd": {"total_area_m2": 200.0**2, "d_min_m": 2.0, "d_max_box_fraction": 0.6},
        "preparation": {"concentration_initial": 0.85, "concentration_final": 0.90, "compress_time_s": 60,
                        "relax_chunk_s": 10, **preparation}})


def _prepare(cfg: dict, work) -> str:
    """Prepare the sample in ``work``; return the LAMMPS log (raises LammpsError as the stage does)."""
    prepare.write_floe_set(cfg, 1.4, 20.0, work / "floes.csv", work / "fsd.json")
    prepare.prepare_pack(cfg, work / "floes.csv", work / "fsd.json", work / "prepared.data", work / "log.lammps")
    return (work / "log.lammps").read_text()


def _compression_pressure_Pa(log: str) -> float:
    return float(re.search(r"^floerheo: compressed to concentration \S+ with friction \S+: rms speed \S+ m/s, "
                           r"contact pressure (\S+) Pa", log, re.MULTILINE).group(1))


def _read_data(path):
    """Box sides [m] and (x, y, r, vx, vy) of a prepared.data file."""
    text = path.read_text()
    lo_hi = [tuple(map(float, re.search(rf"(\S+) (\S+) {a}lo {a}hi", text).groups())) for a in "xy"]
    atoms = text.split("Atoms")[1].split("Velocities")[0].strip().splitlines()[1:]
    a = np.array([ln.split()[:7] for ln in atoms if ln.strip()], dtype=float)  # id type d rho x y z
    vel = text.split("Velocities")[1].strip().splitlines()
    v = np.array([ln.split()[1:3] for ln in vel if ln.strip()], dtype=float)
    return [hi - lo for lo, hi in lo_hi], a[:, 4], a[:, 5], a[:, 2] / 2, v


@pytest.fixture(scope="module")
def frictionless_prepared(tmp_path_factory):
    cfg = _cfg()
    work = tmp_path_factory.mktemp("prepare")
    return cfg, work, _prepare(cfg, work)


def test_published_fsd_shape_prepares_at_090_and_relaxes(frictionless_prepared):
    cfg, work, log = frictionless_prepared
    assert cfg["preparation"]["compression_friction"] == 0.0  # the default
    sides, x, y, r, v = _read_data(work / "prepared.data")
    floes = pd.read_csv(work / "floes.csv")
    assert len(r) == len(floes) == 177
    # The final box holds S_tot at 0.90 (the box is set by the deck; the floes are the placed ones).
    assert_allclose(sides, [np.sqrt(200.0**2 / 0.90)] * 2, rtol=1e-9)
    assert_allclose(np.sum(np.pi * r**2) / (sides[0] * sides[1]), 0.90, rtol=1e-9)
    assert np.all(v == 0.0)
    # Relaxed with the floes' friction on: the last chunk ran at mu_g = 0.7 and ended at rest and unloaded.
    final = re.search(r"^floerheo: relaxed: concentration (\S+), rms speed (\S+) m/s < \S+ m/s, contact pressure "
                      r"(\S+) Pa < (\S+) Pa, kinetic energy \S+ J, friction (\S+)$", log, re.MULTILINE)
    assert final, log[-2000:]
    conc, speed, pressure, tol, friction = map(float, final.groups())
    assert_allclose(conc, 0.90, atol=5e-6)
    assert friction == 0.7 and "(friction 0.7)" in log
    assert speed < cfg["preparation"]["relax_speed_tol_m_s"]
    assert tol == pytest.approx(0.01 * PRESSURE_PA) and abs(pressure) < tol
    # No floe overlaps another by more than what the tolerance pressure allows (a loose pack: ~0).
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    dx -= sides[0] * np.round(dx / sides[0])
    dy -= sides[1] * np.round(dy / sides[1])
    gap = np.hypot(dx, dy) - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    assert gap.min() > -1e-3 * 2 * r.min()


def test_friction_while_compressing_cannot_relax_at_090(frictionless_prepared, tmp_path):
    """The former protocol (friction 0.7 from the start) stops with a diagnosis: a frictional
    pack jams below 0.90, and the contact pressure left after compression is several times the
    frictionless pack's (measured ~1400 Pa against ~300 Pa)."""
    _, _, frictionless_log = frictionless_prepared
    cfg = _cfg(compression_friction=0.7, relax_max_chunks=5)
    with pytest.raises(LammpsError, match=r"pack (not relaxed after 5 chunks|jammed).* with friction 0\.7"):
        _prepare(cfg, tmp_path)
    frictional_log = (tmp_path / "log.lammps.failed").read_text()
    assert _compression_pressure_Pa(frictional_log) > 3 * _compression_pressure_Pa(frictionless_log)
    assert not (tmp_path / "prepared.data").exists()


def test_pack_jammed_even_frictionless_is_diagnosed(tmp_path):
    """Beyond the frictionless jamming concentration no relaxation helps: the stage names the knob."""
    cfg = _cfg(concentration_final=0.95)
    with pytest.raises(LammpsError, match=r"pack jammed: floes at rest with contact pressure \S+ Pa > 6\.0 Pa at the "
                                          r"final concentration 0\.95000 with friction 0\.0; lower "
                                          r"preparation\.concentration_final"):
        _prepare(cfg, tmp_path)


@pytest.fixture(scope="module")
def height_relaxed(tmp_path_factory):
    """The sample compressed past its frictionless jam (to 0.95) with relax_height on."""
    work = tmp_path_factory.mktemp("height")
    return work, _prepare(_cfg(concentration_final=0.95, relax_height=True), work)


def test_pack_jammed_even_frictionless_relaxes_its_height_when_asked(height_relaxed):
    """preparation.relax_height: the jammed pack's L_x2 expands (L_x1 kept) until it is at rest
    and unloaded, as the shear cell's free height would; it is prepared below the target, and
    says so (measured: this sample's frictionless jam at 0.9093)."""
    work, log = height_relaxed
    sides, x, y, r, v = _read_data(work / "prepared.data")
    assert_allclose(sides[0], np.sqrt(200.0**2 / 0.95), rtol=1e-9)
    concentration = np.sum(np.pi * r**2) / (sides[0] * sides[1])
    assert 0.90 < concentration < 0.95 - 0.01  # at its jamming concentration, above the 0.90 it relaxes at
    assert f"prepared below the final concentration: {concentration:.5f} < 0.95000" in log
    assert "height relaxation 1 (friction 0.0)" in log and "relaxation chunk 1 (friction 0.7)" in log
    pressure, tol = map(float, re.search(r"^floerheo: relaxed: .* contact pressure (\S+) Pa < (\S+) Pa", log,
                                         re.MULTILINE).groups())
    assert abs(pressure) < tol and np.all(v == 0.0)


def test_softer_preparation_contact_then_the_runs(height_relaxed, tmp_path):
    """preparation.stiffness_number: compressed past its jam, the pack's contact pressure grows with
    k_n (here 4x softer: 200 p h against the run's 800 p h), so a stiff run contact (k_n = E h)
    can be prepared at a soft one; the pack is then relaxed last at the run's k_n and written at rest
    and unloaded there, its height relaxed about as at the run's contact (measured 0.9072 against
    0.9093: the floes rearrange differently; to 5e-3)."""
    work, stiff_log = height_relaxed
    cfg = _cfg(concentration_final=0.95, relax_height=True, stiffness_number=200.0)
    log = _prepare(cfg, tmp_path)
    k_run = 800.0 * PRESSURE_PA * cfg["floe"]["thickness_m"]
    stiffened = re.search(r"^floerheo: contact stiffened from k_n = (\S+) N/m to k_n = (\S+) N/m \(the run contact\)",
                          log, re.MULTILINE)
    assert stiffened, log[-2000:]
    assert_allclose([float(k) for k in stiffened.groups()], [k_run / 4, k_run], rtol=1e-9)
    assert "stiffened" not in stiff_log
    # Past the jam the pressure is ~k_n times the excess strain: a quarter (0.15-0.5: the floes
    # rearrange differently at the two stiffnesses).
    assert 0.15 < _compression_pressure_Pa(log) / _compression_pressure_Pa(stiff_log) < 0.5
    last = log[stiffened.end():]
    assert "relaxation chunk 1 (friction 0.7)" in last
    pressure, tol = map(float, re.search(r"^floerheo: relaxed: .* contact pressure (\S+) Pa < (\S+) Pa", last,
                                         re.MULTILINE).groups())
    assert abs(pressure) < tol
    sides, x, y, r, v = _read_data(tmp_path / "prepared.data")
    stiff_sides, _, _, stiff_r, _ = _read_data(work / "prepared.data")
    assert np.all(v == 0.0)
    assert_allclose(np.sum(np.pi * r**2) / np.prod(sides), np.sum(np.pi * stiff_r**2) / np.prod(stiff_sides),
                    atol=5e-3)
