"""Mutation testing of the modules that compute results (bench/mutation/README.md): one-line
changes to the physics must fail the fast tests. Both checks run the tests on a copy of the
package in a temporary folder, so the checkout itself is never changed."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import REPO

sys.path.insert(0, str(REPO / "bench" / "mutation"))
import score  # noqa: E402  (bench/mutation/score.py: the equivalent-mutant list and the scores)

# Mutants found by hand in a review of the wall-mode reduction: (what, original, mutant).
ISSUE_MUTANTS = [
    ("I with sqrt(2 rho / p)", "scale = np.sqrt(rho / p_Pa)", "scale = np.sqrt(2 * rho / p_Pa)"),
    ("gamma_dot halved", "gamma_dot = v_top.mean() / L_x2.mean()", "gamma_dot = v_top.mean() / (2 * L_x2.mean())"),
    ("quasi-static flag inverted", '"quasi_static": bool(v_top.var(ddof=1) > v_top.mean() ** 2)',
     '"quasi_static": bool(not v_top.var(ddof=1) > v_top.mean() ** 2)'),
    ("phi 10 % too large", '"phi": sums.strip_area_m2.to_numpy() / (L_x1 * strip_h),',
     '"phi": 1.1 * sums.strip_area_m2.to_numpy() / (L_x1 * strip_h),'),
    ("mu scaled by 1.1", '"mu": float(tau_c.mean() / p_mean)', '"mu": float(1.1 * tau_c.mean() / p_mean)'),
]
# The module of each reviewed mutant that is not in floerheo/reduce.py (the per-frame series
# moved to insitu.py, shared by the in-situ and the frame-based reduction).
MUTANT_MODULE = {"phi 10 % too large": "insitu.py"}


def _copy_checkout(dest: Path) -> Path:
    """The package, the tests and the configurations they read (no plugins, no caches)."""
    skip = shutil.ignore_patterns("__pycache__", "lammps_plugins", "*.pyc")
    for name in ("floerheo", "tests", ".test", "config", "inputs"):
        shutil.copytree(REPO / name, dest / name, ignore=skip)
    shutil.copy(REPO / "pyproject.toml", dest)
    return dest


def _fast_tests(root: Path, *tests: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *tests],
                          cwd=root, env=env, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def checkout_copy(tmp_path_factory):
    root = _copy_checkout(tmp_path_factory.mktemp("checkout"))
    assert _fast_tests(root, "tests/test_reduce.py").returncode == 0  # unchanged: the tests pass
    return root


@pytest.mark.parametrize("what,original,mutant", ISSUE_MUTANTS, ids=[m[0] for m in ISSUE_MUTANTS])
def test_the_reviewed_mutants_fail_the_reduction_tests(checkout_copy, what, original, mutant):
    path = checkout_copy / "floerheo" / MUTANT_MODULE.get(what, "reduce.py")
    source = path.read_text()
    assert source.count(original) == 1, f"the line of '{what}' changed: update ISSUE_MUTANTS"
    path.write_text(source.replace(original, mutant))
    try:
        proc = _fast_tests(checkout_copy, "tests/test_reduce.py")
    finally:
        path.write_text(source)
    assert proc.returncode == 1, f"'{what}' survived:\n{proc.stdout[-2000:]}"


# An equivalent mutant run beside the sample: it must come out as surviving, which shows the
# run can report a survivor (a broken copy failing every test would "kill" every mutant).
CONTROL = "floerheo.stress.x_contact_weights__mutmut_5"


@pytest.mark.mutation
def test_a_sample_of_mutants_is_killed(tmp_path):
    """The committed sample (bench/mutation/sample.txt) under mutmut: none may survive unless
    it is on the equivalent-mutant list; the control mutant must survive."""
    root = _copy_checkout(tmp_path)
    names = score.read_sample()
    equivalent = score.read_equivalent()
    assert CONTROL in equivalent and CONTROL not in names
    proc = subprocess.run([str(Path(sys.executable).with_name("mutmut")), "run", "--max-children", "1", *names,
                           CONTROL], cwd=root, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    status = score.statuses(root / "mutants")
    missing = [n for n in [*names, CONTROL] if n not in status]
    assert not missing, f"sample mutants no longer generated (re-pick bench/mutation/sample.txt): {missing}"
    assert status[CONTROL] == "survived", f"the control mutant {CONTROL} was {status[CONTROL]}: the run is broken"
    survivors = [n for n in names if status[n] not in score.KILLED and n not in equivalent]
    assert not survivors, f"mutants not killed by the tests: {survivors}"
