# The small default sweep: the science of the published experiment on fewer,
# softer floes, finishing in minutes on 2 cores. Every reduction against the
# published set-up (config/herman2022.yaml) is named here:
#   R1 fsd.total_area_m2 = 400^2 m^2 instead of 1500^2 (same FSD shape, ~200-600 floes)
#   R2 fsd.d_min_m = 6 m instead of 2 m, and d_max capped at 0.25 of the box side
#   R3 fidelity: quick - stiffness number k_n/(p h) = 800 instead of the faithful k_n = E h
#      (8.3e5 at 6 kPa), dt = 0.02 t_c, spin-up 100 s and window 300 s per theta step;
#      its measured error and cost: bench/accuracy/README.md
#   R4 preparation: 0.80 -> 0.85 instead of 0.85 -> 0.90 (the smaller, narrower sets jam below 0.90)
#   R5 theta 0 -> 33 deg by 3 deg instead of 0 -> 24 by 1.5 deg: coarser, and extended past
#      24 deg because these small packs creep up to ~22 deg, so that their flowing branch
#      is sampled
# Beyond the published experiment, the same packs are also sheared at imposed rates
# (Lees-Edwards, target I = 0.05 to 2): the stress-controlled cell, stepped up in theta,
# creeps and then accelerates with few steady flowing steps, while the rate-controlled cell
# flows steadily at every I, so the fitted mu(I) rests on both modes' steady points.
name: default
fidelity: quick
description: small default sweep (2 alpha x 2 beta x 1 pressure x versions A and B, wall and Lees-Edwards)
shear_mode: [wall, lees_edwards]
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
preparation:
  concentration_initial: 0.80
  concentration_final: 0.85
  compress_time_s: 100
shear:
  theta_start_deg: 0
  theta_stop_deg: 33
  theta_step_deg: 3
output:
  frames_per_window: 30
lees_edwards:
  # Up to I = 2, so that the crossover I_0 of mu(I) (~0.7-0.9 on these packs) lies inside the
  # measured I range of both versions and mu_inf is approached; the fast rates are cheap (their
  # spin-up is the feedback floor, their window a strain of 2).
  inertial_numbers: [0.05, 0.15, 0.4, 1.0, 2.0]
  # Height feedback at 2 inertial times (the fastest the pre-flight check allows); each spin-up
  # lasts strain 1 and at least 3 feedback times (spinup_feedback_times, default), which at
  # high I is the longer; each window lasts strain 2 and at least 10 feedback times
  # (window_feedback_times, default: phi's and the layer rate's errors hold over that,
  # bench/replicas), the floor from I = 0.1 up.
  pressure_time_inertial: 2.0
  spinup_strain: 1.0
  window_strain: 2.0
