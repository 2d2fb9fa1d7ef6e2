name: hard-light-in-heavy
description: "Hard case: a light layer beta (rho0 1:100 of alpha, same Ca) in the paper's sandwich; set materials.beta.rho0 for 1:10 or 1:1000"
# Stability suite (tests/test_hard_cases.py). Only the density differs between the
# layers: beta has alpha's stiffness (Ca = 1, c = 1), so the impedance ratio equals the
# density ratio and the alpha|beta interface nearly acts as a free surface. The density ratio
# is the override materials.beta.rho0 (0.1, 0.01, 0.001); hard-heavy-in-light is the other order.
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.01, Ca: 1.0}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 0.7]}
  - {material: beta,  x: [0.7, 0.9]}
  - {material: alpha, x: [0.9, 1.1]}
n_per_length: 200
t_end: 0.35
output_times: [0.1, 0.2, 0.35]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
