# The Lees-Edwards runs of bench/paper_scale: the floe sets of config.yaml's 6 kPa wall groups
# (alpha 1.0 and 1.4, beta 50-200 m) in the rate-controlled cell at 6 kPa, target I from 1e-3 to
# 0.3 (issue's range), the `standard` level. Planned, not yet run: lees_edwards_plan.txt.
name: paper_scale_lees_edwards
fidelity: standard
description: the published floe sets at their own size in the Lees-Edwards cell (bench/paper_scale)
shear_mode: lees_edwards
sweep:
  alpha: [1.0, 1.4]
  beta_m: [50, 100, 200]
  pressure_Pa: [6000]
  version: [A, B]
fsd:
  kind: tapered_power_law
  total_area_m2: 2250000
  d_min_m: 2.0
  d_max_box_fraction: 0.6
  seed: 20220101
preparation:
  concentration_initial: 0.85
  concentration_final: 0.90
  compress_time_s: 500
  relax_height: true
lees_edwards:
  inertial_numbers: [0.001, 0.003, 0.01, 0.03, 0.1, 0.3]
run:
  mpi_tasks: 1
