"""The plugin's code against an earlier revision of it, on the same deck, pack and steps: the small
pack's default cell (pair_style floe2d, default law, theta = 24 deg, as engines.py and
modify_costs.py) run with the plugin built from ``--base`` (a git revision of lmp_plugins/) and
with the working tree's build, in turn, ``--repeats`` times. Measures what changes inside the
plugin's styles buy, which no deck switch can show. Writes builds_ab.json here; run.py puts the
table into README.md.

    .venv/bin/python bench/throughput/builds_ab.py --base 8239ab8     (after engines.py: it reuses
                                                                       its pack)

Both builds run the current deck with -var plate_addforce 1 (fix addforce drives the plate: a
plugin from before floe/plate took the force itself has no ``force`` keyword). Each build is put
alone on LAMMPS_PLUGIN_PATH and the wheel's lmp binary is started directly (the ``lmp`` entry
point would put the installed build first).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(HERE.parent))

import engines  # noqa: E402
from common import loop_cpu_seconds, loop_times, make_cfg  # noqa: E402

from floerheo import config, shear  # noqa: E402
from floerheo.lammps_run import INPUTS_DIR, command  # noqa: E402

WORK = engines.WORK / "builds"


def build(revision: str | None) -> Path:
    """The plugin folder built from ``revision``'s lmp_plugins/ (None: the working tree's, as
    installed by `make plugins`)."""
    if revision is None:
        return REPO / "floerheo" / "lammps_plugins"
    rev = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", revision], check=True,
                         capture_output=True, text=True).stdout.strip()
    folder = WORK / rev
    if (folder / "lib" / "floerheoplugin.so").exists():
        return folder / "lib"
    source = folder / "src"
    source.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(["git", "-C", str(REPO), "archive", rev, "lmp_plugins"], check=True,
                             capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(source)], input=archive, check=True)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}"}
    wheel = Path(__import__("lammps").__file__).parent
    subprocess.run(["cmake", "-S", str(source / "lmp_plugins"), "-B", str(folder / "build"),
                    f"-DLAMMPS_WHEEL_DIR={wheel}", f"-DCMAKE_INSTALL_PREFIX={folder}"], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(folder / "build"), "-j", "2"], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    (folder / "lib").mkdir(exist_ok=True)
    built = next((folder / "build").rglob("floerheoplugin.so"))
    (folder / "lib" / "floerheoplugin.so").write_bytes(built.read_bytes())
    return folder / "lib"


def timed(plugin_dir: Path, variables: dict, pack: Path) -> tuple[float, str, str]:
    """CPU seconds of the timed loops of one run with the plugins of ``plugin_dir``, its log and its
    time series (text)."""
    import lammps.executable  # sets LD_LIBRARY_PATH for the wheel's MPICH

    cmd = command(INPUTS_DIR / "shear_wall.lmp", variables)
    cmd[0] = os.path.join(lammps.executable.ROOT_DIR, "lmp")
    env = {**os.environ, "LAMMPS_PLUGIN_PATH": str(plugin_dir)}
    with tempfile.TemporaryDirectory(dir=WORK) as scratch:
        os.symlink(INPUTS_DIR, Path(scratch) / "inputs")
        os.symlink(pack / "prepared.data", Path(scratch) / "prepared.data")
        subprocess.run(cmd, cwd=scratch, env=env, check=True, capture_output=True)
        log = (Path(scratch) / "log.lammps").read_text()
        series = (Path(scratch) / "timeseries.txt").read_text()
    if f"Loaded 1 plugins from {plugin_dir}" not in log:
        raise SystemExit(f"the run did not load the plugin of {plugin_dir}")
    return sum(cpu for cpu, n in loop_cpu_seconds(log) if n > 0), log, series


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", required=True, help="git revision whose lmp_plugins/ is the baseline")
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    WORK.mkdir(parents=True, exist_ok=True)
    small = engines.PACKS[0]
    cfg = make_cfg(sweep={"alpha": [small.alpha], "beta_m": [small.beta], "pressure_Pa": [engines.PRESSURE],
                          "version": ["A"]},
                   shear={"spinup_s": small.spinup_s, "window_s": small.window_s}, numerics={"contact_pair": "floe2d"})
    pack = engines.pack_folder(small)
    group = config.RunGroup(small.alpha, small.beta, engines.PRESSURE, "A")
    radii = pd.read_csv(pack / "floes.csv").r_m
    variables = {**shear.shear_variables(cfg, group, radii), "theta_start": engines.THETA, "n_theta": 1,
                 "dump_contacts": 0, "dump_frames": 0, "timeseries_per_window": 10, "plate_addforce": 1,
                 "inputs": "inputs", "data_in": "prepared.data"}
    head = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], check=True, capture_output=True,
                          text=True).stdout.strip()
    edited = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "lmp_plugins"], check=True,
                            capture_output=True, text=True).stdout.strip()
    builds = {f"base ({args.base})": build(args.base),
              f"working tree ({head}{', lmp_plugins/ edited' if edited else ''})": build(None)}
    ns: dict[str, list[float]] = {name: [] for name in builds}
    series: dict[str, set[str]] = {name: set() for name in builds}
    for _ in range(args.repeats):
        for name, folder in builds.items():
            seconds, log, text = timed(folder, variables, pack)
            series[name].add(text)
            loops = [lt for lt in loop_times(log) if lt[1] > 0]
            ns[name].append(1e9 * seconds / (sum(lt[1] for lt in loops) * loops[-1][2]))
            print(name, f"{ns[name][-1]:.1f} ns/floe-step", flush=True)
    base, new = (np.array(v) for v in ns.values())
    result = {"machine": f"{platform.machine()}, {platform.node()}", "pack": small.label, "base": args.base,
              "ns_per_floe_step": ns, "repeats": args.repeats, "load_average_5min": os.getloadavg()[1],
              "cores": os.cpu_count(),
              # the same trajectory: every run of both builds wrote the same time series, to the bit
              "time_series_identical": len(set.union(*series.values())) == 1,
              "ratio_of_fastest": float(base.min() / new.min()),
              "median_of_round_ratios": float(np.median(base / new))}
    (HERE / "builds_ab.json").write_text(json.dumps(result, indent=2))
    print(f"base / working tree: fastest {result['ratio_of_fastest']:.3f}, "
          f"median round {result['median_of_round_ratios']:.3f}")


if __name__ == "__main__":
    main()
