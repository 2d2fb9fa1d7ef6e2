name: hard-receding
description: "Hard case: a receding projectile (u = -1) pulls on the paper's sandwich: tension, two rarefactions"
# Stability suite (tests/test_hard_cases.py). Exact state between the two fans:
# u* = -0.5, rho* = exp(-1/2) = 0.6065, p* = -0.3935 (tension; the EoS allows it down to
# p = -rho0/Ca). Tension is where SPH is prone to the tensile (clumping) instability.
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.5, Ca: 0.25}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: -1.0}
  - {material: alpha, x: [0.5, 0.7]}
  - {material: beta,  x: [0.7, 0.9]}
  - {material: alpha, x: [0.9, 1.1]}
n_per_length: 200
t_end: 0.35
output_times: [0.1, 0.2, 0.35]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
