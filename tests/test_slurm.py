"""The workflow on a real SLURM cluster, through `profiles/slurm`: every job is submitted
with `sbatch`, runs in a job step of `srun`, and gives the same results as the local executor.

Needs a running cluster: `make slurm-up` (root) starts a single-node one on this machine
(tools/slurm/slurm-up.sh). Without one every test here is skipped, saying so. `make test-slurm`
starts it and runs this module; its output is kept in tests/slurm/test-slurm.log.

Where each job runs is read back from SLURM itself: `scontrol show job` (BatchFlag=1: a batch
job, i.e. sbatch; NumTasks) and slurmd's log (`launch task StepId=<job>.0`: a step started by
srun inside that job). A one-rank job has no `mpi` resource, so the executor wraps it in
`srun -n1`; a two-rank job has one, and its rule starts LAMMPS with tools/slurm/srun-pmi2.

A shear job given a time limit shorter than its run (`--set-resources
"shear_wall:runtime=1+29*(attempt>1)" --retries 1`: 1 min, then 30) is signalled by SLURM (SIGTERM, then SIGKILL KillWait = 30 s later:
tools/slurm/slurm-up.sh), keeps its checkpoints, is resubmitted and finishes from the newest
(that a resumed run's rows agree with an uninterrupted one's: tests/test_checkpoint.py).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from .conftest import REPO

SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
TEST_CONFIG = REPO / ".test" / "config.yaml"
# The test cluster has no accounting database: job states come from squeue (finished jobs
# stay listed: MinJobAge), no account is asked for, and states are polled every few seconds.
TEST_CLUSTER_ARGS = ["--slurm-status-command", "squeue", "--slurm-no-account",
                     "--slurm-init-seconds-before-status-checks", "2", "--seconds-between-status-checks", "2"]
RUN_TIMEOUT_S = 1200


def _slurmd_log() -> Path | None:
    """slurmd's log file when a SLURM cluster answers and has a usable node, else None."""
    if shutil.which("sinfo") is None:
        return None
    try:
        # scontrol ping answers at once when no controller runs (sinfo retries for seconds).
        ping = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=20)
        if "is UP" not in ping.stdout:
            return None
        states = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=20)
        conf = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired:
        return None
    if states.returncode or not {"idle", "mixed", "allocated"} & set(states.stdout.split()):
        return None
    found = re.search(r"^SlurmdLogFile\s*=\s*(\S+)", conf.stdout, re.M)
    return Path(found.group(1)) if found else None


SLURMD_LOG = _slurmd_log()
pytestmark = [
    pytest.mark.skipif(SLURMD_LOG is None or not SLURMD_LOG.is_file(),
                       reason="no SLURM cluster is running here (sinfo shows no usable node, or slurmd's "
                              "log is not readable): start one with `make slurm-up` (root), or run `make test-slurm`"),
    pytest.mark.skipif(importlib.util.find_spec("snakemake_executor_plugin_slurm") is None,
                       reason="snakemake-executor-plugin-slurm is not installed: pip install -r envs/requirements.txt"),
]


def _run(workdir: Path, profile: str, config_file: Path, *targets: str, extra: tuple = ()) -> str:
    """Run the workflow (or its `targets`) in `workdir` through `profiles/<profile>`, with the
    Snakemake options `extra`; return what Snakemake printed."""
    cmd = [SNAKEMAKE, *targets, "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
           "--profile", str(REPO / "profiles" / profile), "--configfile", str(config_file), *extra]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}")
    if profile == "local":  # a truly local run, even when pytest itself runs inside a SLURM job
        env = {k: v for k, v in env.items() if not k.startswith("SLURM_")}
    else:
        cmd += TEST_CLUSTER_ARGS
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=RUN_TIMEOUT_S)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-6000:]
    return out


def _slurm_jobs(snakemake_output: str) -> dict[int, dict]:
    """Each job the SLURM executor submitted: its rule, how SLURM ran it, and its job steps."""
    submitted = re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*/slurm_logs/rule_(\w+)/", snakemake_output)
    assert submitted, "no job was submitted to SLURM:\n" + snakemake_output[-3000:]
    slurmd = SLURMD_LOG.read_text(errors="replace")
    jobs = {}
    for job_id, rule in submitted:
        show = subprocess.run(["scontrol", "show", "job", job_id], capture_output=True, text=True, timeout=20).stdout
        fields = dict(re.findall(r"(\w+)=(\S*)", show))
        jobs[int(job_id)] = {
            "rule": rule,
            "batch": fields.get("BatchFlag") == "1" and f"Launching batch job {job_id} " in slurmd,
            "state": fields.get("JobState"),
            "tasks": int(fields.get("NumTasks", 0)),
            "steps": sorted(set(re.findall(rf"launch task StepId=({job_id}\.\d+)", slurmd))),
        }
    return jobs


def _print_jobs(title: str, jobs: dict[int, dict]) -> None:
    """The evidence, for the log of `make test-slurm`."""
    print(f"\n{title}")
    print(f"{'SLURM job':>9}  {'rule':<8} {'sbatch':<6} {'state':<9} {'tasks':>5}  srun steps")
    for job_id, job in sorted(jobs.items()):
        print(f"{job_id:>9}  {job['rule']:<8} {str(job['batch']):<6} {job['state']:<9} {job['tasks']:>5}  "
              f"{' '.join(job['steps']) or '-'}")


def _result_files(results: Path) -> list[Path]:
    return sorted(p.relative_to(results) for p in results.rglob("*")
                  if p.is_file() and p.suffix in {".csv", ".json", ".data"})


def _assert_same_results(local: Path, slurm: Path) -> None:
    """Every table, fit and pack of the two runs is byte-identical; of a floe set's summary,
    all but the wall time its placement took."""
    files = _result_files(local)
    assert files and files == _result_files(slurm)
    for rel in files:
        a, b = local / rel, slurm / rel
        if rel.name == "fsd.json":
            a, b = (json.loads(p.read_text()) for p in (a, b))
            a.pop("placement_time_s"), b.pop("placement_time_s")
            assert a == b, rel
        else:
            assert a.read_bytes() == b.read_bytes(), f"{rel} differs between the local and the SLURM run"
    print(f"\n{len(files)} result files identical (local executor vs SLURM): " + ", ".join(map(str, files)))


def _mpi_ranks(lammps_log: Path) -> int:
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", lammps_log.read_text())
    assert grid, f"no processor grid in {lammps_log}"
    return int(grid[1]) * int(grid[2]) * int(grid[3])


def test_smallest_sweep_through_slurm_equals_local(tmp_path):
    """.test/config.yaml (one MPI rank a LAMMPS run): every job through sbatch and srun."""
    local_out = _run(tmp_path / "local", "local", TEST_CONFIG)
    out = _run(tmp_path / "slurm", "slurm", TEST_CONFIG)
    jobs = _slurm_jobs(out)
    _print_jobs("smallest sweep (.test/config.yaml, run.mpi_tasks = 1) through profiles/slurm:", jobs)
    # Every job the local run ran went to SLURM, but the target rule `all` (nothing to run).
    local_jobs = [rule for rule in re.findall(r"^localrule (\w+):", local_out, re.M) if rule != "all"]
    assert sorted(job["rule"] for job in jobs.values()) == sorted(local_jobs)
    assert {"prepare", "shear_wall"} <= set(local_jobs)
    for job_id, job in jobs.items():
        # One task each (the one-rank LAMMPS jobs included), run in the srun step the executor starts.
        assert job["batch"] and job["state"] == "COMPLETED" and job["tasks"] == 1, (job_id, job)
        assert job["steps"] == [f"{job_id}.0"], (job_id, job)
    _assert_same_results(tmp_path / "local" / "results" / "test", tmp_path / "slurm" / "results" / "test")


def test_two_rank_lammps_run_under_srun(tmp_path):
    """A two-rank preparation: srun starts the ranks under SLURM, mpiexec locally; same pack."""
    config_file = tmp_path / "two_ranks.yaml"
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg.setdefault("run", {})["mpi_tasks"] = 2
    config_file.write_text(yaml.safe_dump(cfg))
    target = "results/test/prepared/alpha~1.5/beta~10/prepared.data"
    _run(tmp_path / "local", "local", config_file, target)
    out = _run(tmp_path / "slurm", "slurm", config_file, target)
    jobs = _slurm_jobs(out)
    _print_jobs("two-rank preparation (run.mpi_tasks = 2) through profiles/slurm:", jobs)
    (prepare_id, prepare), = [(i, j) for i, j in jobs.items() if j["rule"] == "prepare"]
    # An MPI job: SLURM allocated two tasks and the rule's launcher (srun) started its one step.
    assert prepare["batch"] and prepare["state"] == "COMPLETED" and prepare["tasks"] == 2, prepare
    assert prepare["steps"] == [f"{prepare_id}.0"], prepare
    pack = Path(target).parent
    for run in ("local", "slurm"):
        assert _mpi_ranks(tmp_path / run / pack / "log.lammps") == 2, run
    assert (tmp_path / "local" / target).read_bytes() == (tmp_path / "slurm" / target).read_bytes()
    print(f"\n{target}: 2 MPI ranks in both runs (mpiexec locally, srun under SLURM), byte-identical")


def test_shear_job_past_its_time_limit_resumes_from_its_checkpoint(tmp_path):
    """A wall shear run of ~2.5 min on an idle 2-core node (version A, 3 theta steps of 20 s + 8000 s;
    measured 49 s of LAMMPS loops at 2500 s, and with 1000 s it finished inside its 1 min limit when
    the machine was idle) with checkpoints every 6 s and a 1 min limit for its first job: SLURM ends it (TIMEOUT),
    Snakemake submits it again (--retries 1) with 30 min, and that job resumes from the newest
    checkpoint and finishes. (A job that finishes just before its limit can still be ended by it
    while Snakemake stores its outputs; its retry then starts afresh, since a finished run keeps no
    checkpoint: the retry's generous limit keeps the test clear of that race.)"""
    config_file = tmp_path / "time_limit.yaml"
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["sweep"]["version"] = ["A"]
    cfg["shear"]["window_s"] = 8000
    cfg["run"] = {"checkpoint_minutes": 0.1}
    config_file.write_text(yaml.safe_dump(cfg))
    group = "alpha~1.5/beta~10/p~6000/version~A"
    target = f"results/test/shear/mode~wall/{group}/timeseries.txt"
    out = _run(tmp_path / "slurm", "slurm", config_file, target,
               extra=("--set-resources", "shear_wall:runtime=1+29*(attempt>1)", "--retries", "1"))
    jobs = _slurm_jobs(out)
    _print_jobs("shear run with a 1 min time limit, resubmitted with 30 min (--retries 1):", jobs)
    shear_jobs = [job for _, job in sorted(jobs.items()) if job["rule"] == "shear_wall"]
    states = [job["state"] for job in shear_jobs]
    assert states == ["TIMEOUT", "COMPLETED"], shear_jobs
    rule_log = (tmp_path / "slurm" / f"results/test/logs/shear/mode~wall/{group}.log").read_text()
    resumed = re.search(r"resuming from checkpoint-(\d+)\.restart \(step \d+\)", rule_log)
    assert resumed, rule_log[-3000:]
    run_dir = tmp_path / "slurm" / Path(target).parent
    lammps_log = (run_dir / "log.lammps").read_text()
    assert lammps_log.count("LAMMPS (") == len(states) and f"read_restart checkpoint-{resumed[1]}.restart" in lammps_log
    assert not (run_dir.parent / ".version~A.checkpoint").exists()
    steps = [int(line.split()[0]) for line in (run_dir / "timeseries.txt").read_text().splitlines()
             if not line.startswith("#")]
    assert steps == sorted(set(steps))  # no sample written twice across the two jobs
    print(f"\nshear jobs {[i for i, j in sorted(jobs.items()) if j['rule'] == 'shear_wall']}: {states}; the last "
          f"resumed from checkpoint-{resumed[1]}.restart; {len(steps)} time-series rows, none twice")
