name: hard-soft-target
description: "Hard case: a stiff projectile (Ca = 1, u = 1) into a soft target (Ca = 9): the target is compressed 5.2 times"
# Stability suite (tests/test_hard_cases.py). Exact impact state (sphshock exact
# hard-soft-target --time 0.1): u* = 0.614, p* = 0.467; the projectile is compressed to
# rho = 1.467, the target to rho = 5.204. The compressed target's smoothing length falls
# 5.2 times, so the CFL factor (20) of the initial state (cfl) is 5.2 times larger there.
materials:
  alpha: {rho0: 1.0, Ca: 9.0}
  gamma: {rho0: 1.0, Ca: 1.0}
layers:
  - {material: gamma, x: [0.0, 0.5], u: 1.0}
  - {material: alpha, x: [0.5, 1.1]}
n_per_length: 200
t_end: 0.35
output_times: [0.1, 0.2, 0.35]
numerics: {alpha_u: 1.0, eta: 1.2, kappa: 4.0, cfl: 0.1}
effects: {variable_h: on, viscosity: on, mass_flux: on}
