name: gap
description: "Table I read literally: alpha [0.5, 0.7), an empty gap, beta [0.9, 1.1); two free surfaces that later collide"
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.5, Ca: 0.25}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 0.7]}
  - {material: beta,  x: [0.9, 1.1]}
n_per_length: 400
t_end: 0.35
output_times: [0.1, 0.2, 0.35]
numerics: {scheme: paper, alpha_u: 1.0, eta: 1.2, kappa: 4.0, dt: 1.0e-4}
effects: {variable_h: on, viscosity: on, mass_flux: on}
