# The small default sweep: the science of the published experiment on fewer,
# softer floes, finishing in minutes on 2 cores. Every reduction against the
# published set-up (config/herman2022.yaml) is named here:
#   R1 fsd.total_area_m2 = 400^2 m^2 instead of 1500^2 (same FSD shape, ~200-600 floes)
#   R2 fsd.d_min_m = 6 m instead of 2 m, and d_max capped at 0.25 of the box side
#   R3 numerics.stiffness_scale = 1e-3: k_n = 1e-3 E h (stiffness number k_n/(p h) ~ 800 at 6 kPa)
#   R4 preparation: 0.80 -> 0.85 instead of 0.85 -> 0.90 (the smaller, narrower sets jam below 0.90)
#   R5 theta 0 -> 24 deg by 3 deg instead of 1.5 deg; spin-up 100 s and window 300 s per step
name: default
description: small default sweep (2 alpha x 2 beta x 1 pressure x versions A and B)
sweep:
  alpha: [1.2, 1.8]
  beta_m: [20, 30]
  pressure_Pa: [6000]
  version: [A, B]
fsd:
  kind: tapered_power_law
  total_area_m2: 160000
  d_min_m: 6.0
  d_max_box_fraction: 0.25
  seed: 20220101
numerics:
  stiffness_scale: 1.0e-3
  dt_safety: 0.02
preparation:
  concentration_initial: 0.80
  concentration_final: 0.85
  compress_time_s: 100
shear:
  theta_start_deg: 0
  theta_stop_deg: 24
  theta_step_deg: 3
  spinup_s: 100
  window_s: 300
output:
  frames_per_window: 30
