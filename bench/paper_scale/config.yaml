# The published set-up of spec sections 2-5 unchanged (config/herman2022.yaml: S_tot = 1500^2 m^2,
# d_min = 2 m, d_max from the taper with the published box fraction 0.6, 0.85 -> 0.90 with the
# published preparation, theta 0 -> 24 deg by 1.5 deg) at the `standard` fidelity level, on the
# floe sets and pressures bench/paper_scale/run.py runs (one run group at a time, cheapest first).
name: paper_scale
fidelity: standard
description: the published experiment at its own size, standard level (bench/paper_scale)
shear_mode: wall
sweep:
  alpha: [1.0, 1.4]
  beta_m: [20, 50, 100, 200]
  pressure_Pa: [600, 6000, 60000]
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
shear:
  theta_start_deg: 0
  theta_stop_deg: 24
  theta_step_deg: 1.5
run:
  mpi_tasks: 1
