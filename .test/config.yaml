# Smallest end-to-end case, for the workflow test and CI (seconds per rule).
name: test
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
  # Friction on while compressing (the former protocol): the shear tests' tolerances were
  # measured on this pack (tests/test_prepare.py tests the frictionless default).
  compression_friction: 0.7
shear:
  theta_start_deg: 0
  theta_stop_deg: 20
  theta_step_deg: 10
  spinup_s: 20
  window_s: 40
output:
  frames_per_window: 10
  timeseries_per_window: 40
  # The reduction reads the in-situ records; the tests also read the floe and contact frames
  # (the frame-based reduction, the results API's frames and MDAnalysis Universe).
  floe_frames: true
  contact_frames: true
