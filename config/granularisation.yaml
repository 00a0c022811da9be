# Granularisation experiment, small default (spec: pack-ice fracture, section 2):
# ~400 floes of ~4 km over 100 x 100 km, frozen together, pushed by wind against a
# coast at x = 100 km. The full size (400 x 400 km) is config/granularisation_full.yaml.
experiment: granularisation
name: granularisation
seed: 12345
domain:
  width_m: 100000
  height_m: 100000
  floe_spacing_m: 4000
  coast_width_m: 6000
ice:
  thickness_m: 1.0
joints:
  k_n_Pa_m: 5000            # failure opening sigma_t / k_n = 4 m: strain 1e-3 of a 4 km floe
  tensile_strength_Pa: 20000
  compressive_strength_Pa: 200000
  friction: 0.6
  weibull_modulus: 4
wind:
  stress_Pa: [0.3, 0.6, 1.0]
  ramp_s: 20000
  hold_s: 5000
