name: hard-long-run
description: "Hard case: the paper's sandwich run to t = 2: the waves reflect from the free ends again and again"
# Stability suite (tests/test_hard_cases.py). The paper stops at t = 0.35, when the
# first shocks reach the free ends; here they reflect as rarefactions (tension), cross the
# interfaces and each other many times.
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.5, Ca: 0.25}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 0.7]}
  - {material: beta,  x: [0.7, 0.9]}
  - {material: alpha, x: [0.9, 1.1]}
n_per_length: 200
t_end: 2.0
output_times: [0.35, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
