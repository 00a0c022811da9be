# Smallest granularisation case, for the workflow test (seconds per rule).
experiment: granularisation
name: test_granularisation
domain:
  width_m: 40000
  height_m: 40000
  floe_spacing_m: 4000
  coast_width_m: 6000
  margin_m: 20000
wind:
  stress_Pa: [2.0]
  ramp_s: 10000
  hold_s: 2000
