name: hard-thin-layers
description: "Hard case: 16 layers alpha|beta of 0.025 each (5 particles, 4.2 h at n = 200) hit by projectile gamma"
# Stability suite (tests/test_hard_cases.py). The paper's materials (beta: rho0 0.5,
# Ca 0.25, the same impedance as alpha) in a stack of 16 layers on [0.5, 0.9), each only a
# few smoothing lengths thick (h = 1.2/n_per_length), then alpha behind it.
materials:
  alpha: {rho0: 1.0, Ca: 1.0}
  beta:  {rho0: 0.5, Ca: 0.25}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 0.525]}
  - {material: beta,  x: [0.525, 0.55]}
  - {material: alpha, x: [0.55, 0.575]}
  - {material: beta,  x: [0.575, 0.6]}
  - {material: alpha, x: [0.6, 0.625]}
  - {material: beta,  x: [0.625, 0.65]}
  - {material: alpha, x: [0.65, 0.675]}
  - {material: beta,  x: [0.675, 0.7]}
  - {material: alpha, x: [0.7, 0.725]}
  - {material: beta,  x: [0.725, 0.75]}
  - {material: alpha, x: [0.75, 0.775]}
  - {material: beta,  x: [0.775, 0.8]}
  - {material: alpha, x: [0.8, 0.825]}
  - {material: beta,  x: [0.825, 0.85]}
  - {material: alpha, x: [0.85, 0.875]}
  - {material: beta,  x: [0.875, 0.9]}
  - {material: alpha, x: [0.9, 1.1]}
n_per_length: 200
t_end: 0.35
output_times: [0.1, 0.2, 0.35]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
