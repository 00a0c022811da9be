# Smallest case of the rate-controlled (Lees-Edwards) mode, for its tests.
name: test_lees_edwards
shear_mode: lees_edwards
sweep:
  alpha: [1.5]
  beta_m: [10]
  pressure_Pa: [6000]
  version: [A, B]
fsd:
  total_area_m2: 40000
  d_min_m: 5.0
  d_max_box_fraction: 0.25
numerics:
  stiffness_scale: 1.0e-3
preparation:
  concentration_initial: 0.80
  concentration_final: 0.84
  compress_time_s: 40
  relax_chunk_s: 10
lees_edwards:
  inertial_numbers: [0.05, 0.2]
  spinup_strain: 1.0
  window_strain: 1.0
  # A floor of 3 loop times (default 10): it binds at I >= 1 in the tests, at a third of the cost.
  window_feedback_times: 3.0
output:
  timeseries_per_window: 100
