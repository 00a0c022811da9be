"""The Snakemake workflow end to end on the smallest config; what reruns after an edit
(dry runs on top of one real run); crash safety after kill -9; dry runs and lint."""

import contextlib
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from floerheo import results as floerheo_results

from .conftest import REPO

SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
RHEOLOGY_COLUMNS = ["alpha", "beta", "pressure_target_Pa", "version", "theta_deg", "n_floes",
                    "d_a_closed_form_m", "d_a_truncated_m", "d_a_sample_m", "inertial_length_m",
                    "inertial_length_definition", "gamma_dot_per_s", "gamma_dot_se", "gamma_dot_layer_per_s",
                    "gamma_dot_layer_se", "shear_rate_per_s", "shear_rate_definition", "v_top_mean", "v_top_var",
                    "p_c_Pa", "tau_c_Pa", "mu", "mu_t", "inertial_number", "inertial_number_se",
                    "inertial_number_closed_form", "inertial_number_truncated", "inertial_number_sample",
                    "inertial_number_boundary_rate", "inertial_number_layer_rate", "phi", "sigma_22_over_p",
                    "quasi_static", "steady", "pressure_held", "phi_max", "phi_valid", "enough_floes", "drag_share",
                    "homogeneous_shear", "usable",
                    "unusable_reason", "mu_se", "spinup_s", "window_configured_s", "fsd_seed"]
FIGURES = ["mu_I.png", "phi_I.png", "tau_vs_gamma_dot.png", "velocity_profiles.png"]
# What a checkout needs to run the workflow (a copy is edited by the tests below).
WORKFLOW_FILES = ["Snakefile", "rules", "floerheo", "inputs", "profiles", "config", ".test", "envs", "report"]
GROUP = Path("alpha~1.5") / "beta~10"


def _snakemake(workdir, *args, repo=REPO, popen=False):
    cmd = [SNAKEMAKE, "-s", str(repo / "Snakefile"), "--directory", str(workdir), *args]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}", PYTHONPATH=str(repo))
    if popen:  # its own process group, to be killed as a scheduler would
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                                start_new_session=True)
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


def _check_contract(results: Path, n_rows: int) -> pd.DataFrame:
    res = floerheo_results.load(results)  # the results API, as the figures and notebooks read it
    df = res.rheology
    assert set(RHEOLOGY_COLUMNS) <= set(df.columns)
    assert len(df) == n_rows
    for version in ("A", "B"):
        mu, phi = res.fit(version, "mu"), res.fit(version, "phi")
        assert {"status", "n_points"} <= set(mu) and {"linear", "tanh"} <= set(phi)
        for figure in FIGURES:
            assert (results / f"version~{version}" / figure).stat().st_size > 10_000
    return df


def _job_counts(stdout: str) -> dict:
    """Jobs of a dry run by rule ({} for "Nothing to be done")."""
    counts = {}
    for line in stdout.split("Job stats:")[-1].splitlines() if "Job stats:" in stdout else []:
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
            counts[parts[0]] = int(parts[1])
    return counts


# Everything after the shear runs of the .test config (2 run groups, 2 versions).
AFTER_SHEAR = {"reduce_wall": 2, "collect": 1, "fit": 2, "figures": 2, "provenance": 1, "all": 1}


class Checkout:
    """A copy of the workflow with one finished run of the .test config in it."""

    def __init__(self, root: Path):
        self.repo, self.work = root / "repo", root / "work"
        self.results = self.work / "results" / "test"
        self.config = self.repo / ".test" / "config.yaml"

    def run(self, *args, config=None):
        return _snakemake(self.work, "--profile", str(self.repo / "profiles" / "local"), "--configfile",
                          str(config or self.config), *args, repo=self.repo)

    def dry_run(self, config=None) -> dict:
        proc = self.run("-n", config=config)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        return _job_counts(proc.stdout)

    def edited_config(self, old: str, new: str) -> Path:
        text = self.config.read_text()
        assert old in text
        path = self.work / f"edited_{hashlib.md5(new.encode()).hexdigest()[:8]}.yaml"
        path.write_text(text.replace(old, new))
        return path


def make_checkout(root: Path) -> Checkout:
    """A copy of the workflow under ``root`` with one finished run of the .test config."""
    co = Checkout(root)
    co.repo.mkdir()
    for name in WORKFLOW_FILES:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, co.repo / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, co.repo / name)
    co.work.mkdir()
    proc = co.run()
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    return co


@pytest.fixture(scope="module")
def checkout(workflow_checkout):
    return workflow_checkout  # one run per session, shared with the results, notebook and report tests


@pytest.mark.workflow
def test_smallest_config_end_to_end(checkout):
    results = checkout.results
    df = _check_contract(results, 2 * 3)  # versions A, B x 3 theta steps
    assert set(df.shear_mode) == {"wall"}
    # Every row says how it was made: configured spin-up, window and the FSD seed.
    assert (df.spinup_s == 20).all() and (df.window_configured_s == 40).all() and (df.fsd_seed == 20220101).all()
    # One LAMMPS log kept per LAMMPS run; version B ran the drag fix, version A did not.
    shear = results / "shear" / "mode~wall" / GROUP / "p~6000"
    assert "fix ocean_drag mobile floe/drag" in (shear / "version~B" / "log.lammps").read_text()
    assert "floe/drag" not in (shear / "version~A" / "log.lammps").read_text().split("read_data")[1]
    assert (results / "prepared" / GROUP / "log.lammps").exists()
    provenance = json.loads((results / "provenance.json").read_text())
    assert provenance["config"]["shear"]["window_s"] == 40 and provenance["config"]["name"] == "test"
    assert provenance["lammps"]["wheel"] == "2025.7.22.4.0"
    assert provenance["plugin"]["sha256"] and provenance["packages"]["snakemake"]
    assert checkout.dry_run() == {}  # finished: nothing to rerun


@pytest.mark.workflow
def test_window_edit_reruns_shear_and_descendants_only(checkout):
    counts = checkout.dry_run(checkout.edited_config("window_s: 40", "window_s: 50"))
    assert counts == {"shear_wall": 2, **AFTER_SHEAR}


@pytest.mark.workflow
def test_fsd_seed_edit_reruns_everything_from_the_floes(checkout):
    counts = checkout.dry_run(checkout.edited_config("d_min_m: 5.0", "d_min_m: 5.0\n  seed: 7"))
    assert counts == {"floes": 1, "prepare": 1, "shear_wall": 2, **AFTER_SHEAR}


@pytest.mark.workflow
def test_prepare_depends_on_the_smallest_pressure_only(checkout):
    # A larger pressure adds run groups on the same pack; a smaller one changes the pack.
    larger = checkout.edited_config("pressure_Pa: [6000]", "pressure_Pa: [6000, 9000]")
    assert checkout.dry_run(larger) == {"shear_wall": 2, **AFTER_SHEAR, "reduce_wall": 2}
    smaller = checkout.edited_config("pressure_Pa: [6000]", "pressure_Pa: [3000, 6000]")
    assert checkout.dry_run(smaller) == {"prepare": 1, "shear_wall": 4, **AFTER_SHEAR, "reduce_wall": 4}


@pytest.mark.workflow
def test_a_fit_knob_reruns_the_fits_only(checkout):
    counts = checkout.dry_run(checkout.edited_config("name: test", "name: test\nfit:\n  include_quasi_static: true"))
    assert counts == {"fit": 2, "figures": 2, "provenance": 1, "all": 1}


@contextlib.contextmanager
def _edited(path: Path):
    """``path`` with a comment line appended, restored afterwards (same text, newer time)."""
    text = path.read_text()
    path.write_text(text + "\n# edited\n")
    try:
        yield
    finally:
        path.write_text(text)


@pytest.mark.workflow
def test_deck_edits_rerun_the_rules_that_read_them(checkout):
    decks = checkout.repo / "inputs"
    with _edited(decks / "shear_wall.lmp"):  # the shear runs and what follows them
        assert checkout.dry_run() == {"shear_wall": 2, **AFTER_SHEAR}
    with _edited(decks / "include" / "timestep.lmp"):  # read by both decks: preparation too, not the floes
        assert checkout.dry_run() == {"prepare": 1, "shear_wall": 2, **AFTER_SHEAR}
    with _edited(decks / "shear_lees_edwards.lmp"):  # not read by a wall run
        assert checkout.dry_run() == {}


@pytest.mark.workflow
def test_code_edits_rerun_their_stage_and_a_touch_reruns_nothing(checkout):
    package = checkout.repo / "floerheo"
    with _edited(package / "reduce.py"):
        assert checkout.dry_run() == AFTER_SHEAR
    with _edited(package / "fit.py"):
        assert checkout.dry_run() == {"fit": 2, "figures": 2, "provenance": 1, "all": 1}
    with _edited(checkout.repo / "rules" / "scripts" / "shear.py"):
        assert checkout.dry_run() == {"shear_wall": 2, **AFTER_SHEAR}
    # Touching files (a checkout, a copy) changes no result: nothing reruns.
    later = time.time() + 5
    for path in [*package.glob("*.py"), *(checkout.repo / "rules" / "scripts").glob("*.py"),
                 *(checkout.repo / "inputs").rglob("*.lmp"), package / "lammps_plugins" / "floerheoplugin.so"]:
        os.utime(path, (later, later))
    assert checkout.dry_run() == {}


def _started(stdout: str, rule: str) -> bool:
    return re.search(rf"^(local)?rule {rule}:", stdout, re.M) is not None


def _kill_during(checkout, rule: str, ready, *args):
    """Start the workflow and kill -9 its whole process group once ``rule`` has started and
    ``ready()`` holds (polled; it says the job is mid-way, whatever the machine's speed)."""
    proc = _snakemake(checkout.work, "--profile", str(checkout.repo / "profiles" / "local"), "--configfile",
                      str(checkout.config), *args, repo=checkout.repo, popen=True)
    for line in proc.stdout:
        if _started(line, rule):
            deadline = time.monotonic() + 120.0
            while not ready() and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.01)
            os.killpg(proc.pid, signal.SIGKILL)
            break
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the workflow ended before it could be killed"
    assert any((checkout.work / ".snakemake" / "incomplete").iterdir()), "no job was running"
    assert _snakemake(checkout.work, "--unlock", repo=checkout.repo).returncode == 0


def _after(delay_s: float):
    """Ready ``delay_s`` after the first poll (the rule's start)."""
    start = []

    def ready():
        start.append(time.monotonic())
        return start[-1] - start[0] >= delay_s
    return ready


def _lammps_running(folder: Path):
    """Ready once LAMMPS has started writing its log in a scratch folder under ``folder``."""
    return lambda: any(log.stat().st_size > 0 for log in folder.glob(".lammps-*/log.lammps"))


def _snapshot(results: Path) -> dict:
    """The result files (not the logs, not provenance.json, not hidden scratch: a LAMMPS run
    killed with -9 cannot remove its scratch folder)."""
    files = (p for p in sorted(results.rglob("*")) if p.is_file() and p.name != "provenance.json"
             and p.suffix in (".csv", ".json", ".data", ".dump", ".txt"))
    return {p.relative_to(results): p.read_bytes() for p in files
            if not any(part.startswith(".") for part in p.relative_to(results).parts)}


@pytest.mark.workflow
def test_kill_during_reduce_then_rerun_gives_the_same_result(checkout):
    before = _snapshot(checkout.results)
    _kill_during(checkout, "reduce_wall", _after(0.5), "--forcerun", "reduce_wall")
    proc = checkout.run()
    assert proc.returncode == 0 and _started(proc.stderr, "reduce_wall"), proc.stderr[-3000:]
    assert _snapshot(checkout.results) == before  # reduced/ complete again, the table unchanged
    assert checkout.dry_run() == {}


@pytest.mark.workflow
def test_kill_during_prepare_then_rerun_gives_the_same_result(checkout):
    before = _snapshot(checkout.results)
    _kill_during(checkout, "prepare", _lammps_running(checkout.results / "prepared" / GROUP), "--forcerun",
                 "prepare")
    after_kill = _snapshot(checkout.results)
    # The pack being remade is missing, never partial; the runs made from it are untouched.
    assert Path("prepared") / GROUP / "prepared.data" not in after_kill
    assert all(after_kill[path] == before[path] for path in after_kill)
    proc = checkout.run()
    assert proc.returncode == 0 and _started(proc.stderr, "prepare"), proc.stderr[-3000:]
    assert _snapshot(checkout.results) == before  # bit-identical pack, runs and table
    assert checkout.dry_run() == {}


@pytest.mark.workflow
def test_failing_rerun_of_prepare_touches_no_finished_result(checkout):
    before = _snapshot(checkout.results)
    failing = checkout.edited_config("relax_chunk_s: 10", "relax_chunk_s: 10\n  relax_max_chunks: 1\n"
                                     "  relax_speed_tol_m_s: 1.0e-12")
    proc = checkout.run(config=failing)
    assert proc.returncode != 0
    log = (checkout.results / "logs" / "prepare" / "alpha~1.5" / "beta~10.log").read_text()
    assert "LammpsError" in log and "pack not relaxed after 1 chunks" in log  # the failure, in the rule's log
    after = _snapshot(checkout.results)
    assert set(before) - set(after) == {Path("prepared") / GROUP / "prepared.data"}  # removed, not kept as done
    assert all(after[path] == before[path] for path in after)  # the shear runs and the table are untouched
    # The next run, with either config, remakes the pack and what follows it.
    assert checkout.dry_run(failing) == checkout.dry_run() == {"prepare": 1, "shear_wall": 2, **AFTER_SHEAR}


@pytest.mark.workflow
def test_lees_edwards_mode_end_to_end(tmp_path):
    proc = _snakemake(tmp_path, "--profile", str(REPO / "profiles" / "local"),
                      "--configfile", str(REPO / ".test" / "lees_edwards.yaml"))
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    results = tmp_path / "results" / "test_lees_edwards"
    df = _check_contract(results, 2 * 2)  # versions A and B x 2 target inertial numbers
    assert set(df.shear_mode) == {"lees_edwards"}
    # Spin-up and window are strains (1.0 each): their time is strain / gamma_dot.
    # Spin-up strain 1, longer where 3 feedback times of the height loop take longer (the faster rate).
    assert (df.spinup_s * df.gamma_dot_per_s >= 1.0 - 1e-9).all()
    log_b = (results / "shear" / "mode~lees_edwards" / GROUP / "p~6000" / "version~B" / "log.lammps").read_text()
    assert "floe/drag rho_w 1027.0 cdw 0.005 shear" in log_b  # ocean moving with the mean shear


def test_config_values_on_top_of_the_default_config(tmp_path):
    proc = _snakemake(tmp_path, "-n", "--config", "name=other")
    assert proc.returncode == 0, proc.stderr[-3000:]
    counts = _job_counts(proc.stdout)  # the default sweep (both shear modes), under another name
    assert counts["shear_wall"] == counts["shear_lees_edwards"] == 8
    assert "results/other/rheology.csv" in proc.stdout


def test_an_empty_configfile_is_refused(tmp_path):
    empty = tmp_path / "empty.yaml"
    empty.write_text("{}\n")
    proc = _snakemake(tmp_path, "-n", "--configfile", str(empty))
    assert proc.returncode != 0 and "a configuration must be a non-empty mapping" in proc.stdout + proc.stderr


def test_herman2022_dry_run_lists_252_run_groups(tmp_path):
    proc = _snakemake(tmp_path, "-n", "--configfile", str(REPO / "config" / "herman2022.yaml"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    counts = _job_counts(proc.stdout)
    assert counts["shear_wall"] == 252 and counts["reduce_wall"] == 252 and counts["floes"] == 42


def test_bad_config_stops_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((REPO / ".test" / "config.yaml").read_text().replace("alpha: [1.5]", "alpha: [-1.5]"))
    proc = _snakemake(tmp_path, "--cores", "1", "--configfile", str(bad))
    assert proc.returncode != 0
    assert "sweep.alpha[0] = -1.5 is outside the allowed range (0, 3)" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()


def test_lint_is_clean(tmp_path):
    proc = _snakemake(REPO, "--lint")
    assert proc.returncode == 0 and "Congratulations" in proc.stdout + proc.stderr, proc.stdout + proc.stderr
