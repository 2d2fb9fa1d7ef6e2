name: hard-gap-collision
description: "Hard case: the gap layout (Table I read literally) run until after the two free surfaces meet"
# Stability suite (tests/test_hard_cases.py). gamma | alpha [0.5, 0.7) | vacuum |
# beta [0.9, 1.1). The shock reaches alpha's free surface at t = 0.156; the surface flies
# off at u = 1 and meets beta's at rest at t = 0.356 (sphshock exact hard-gap-collision
# --time 0.3); the outputs straddle the collision.
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.5, Ca: 0.25}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 0.7]}
  - {material: beta,  x: [0.9, 1.1]}
n_per_length: 200
t_end: 0.5
output_times: [0.1, 0.2, 0.3, 0.4, 0.5]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
