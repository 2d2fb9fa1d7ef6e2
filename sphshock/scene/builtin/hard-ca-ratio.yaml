name: hard-ca-ratio
description: "Hard case: the paper's sandwich with a soft inner layer beta (Ca 100:1 of alpha, same rho0); set materials.beta.Ca from 1e-4 (stiff) to 100"
# Stability suite (tests/test_hard_cases.py). Only the stiffness differs: beta's Cauchy
# number is the override materials.beta.Ca (1.0e-4: c = 100, a stiff layer that costs 100x
# smaller time steps; 100: c = 0.1, a soft layer the transmitted shock compresses several
# times). The impedance ratio is 1/sqrt(Ca ratio).
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 1.0, Ca: 100.0}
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
