# Granularisation experiment at the spec's size: ~6900 floes of ~4 km over
# 400 x 400 km, frozen together, pushed by wind against a coast at x = 400 km.
# Each wind run is ~2 min on one core.
experiment: granularisation
name: granularisation_full
seed: 12345
domain:
  width_m: 400000
  height_m: 400000
  floe_spacing_m: 4000
  coast_width_m: 6000
  margin_m: 100000
ice:
  thickness_m: 1.0
joints:
  k_n_Pa_m: 5000
  tensile_strength_Pa: 20000
  compressive_strength_Pa: 200000
  friction: 0.6
  weibull_modulus: 4
wind:
  stress_Pa: [0.1, 0.2, 0.4]
  ramp_s: 40000
  hold_s: 10000
