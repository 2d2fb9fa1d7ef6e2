name: sod
description: "Sod's shock tube: ideal gas (gamma = 1.4), rho, p = 1, 1 | 0.125, 0.1 (Toro 2009, test 1); the energy equation"
materials:
  gas: {eos: ideal_gas, gamma: 1.4, rho0: 1.0, p0: 1.0}
layers:
  - {material: gas, x: [0.0, 1.0]}
  - {material: gas, x: [1.0, 2.0], rho: 0.125, p: 0.1}
n_per_length: 400
t_end: 0.2
output_times: [0.1, 0.15]
effects: {mass_flux: auto}  # one gas on both sides: no material interface
