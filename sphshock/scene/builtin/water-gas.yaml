name: water-gas
description: "Water-gas shock tube (stiffened-gas water at 1000 kg/m^3 and 1 GPa against a gas at 50 kg/m^3 and 1 bar), as LLNL Spheral's Sod-planar-1d-WaterGas.py"
units: {length: mm, time: us, mass: mg}
materials:
  # Spheral tests/functional/Hydro/Sod/Sod-planar-1d-WaterGas.py: gamma 4.4, P0 6.6e8 Pa
  water: {eos: stiffened_gas, gamma: 4.4, p_inf: "6.6e8 Pa", rho0: "1000 kg/m^3", p0: "1 GPa", source: "Spheral Sod-planar-1d-WaterGas.py"}
  gas: {eos: ideal_gas, gamma: 1.4, rho0: "50 kg/m^3", p0: "1e5 Pa", source: "Spheral Sod-planar-1d-WaterGas.py"}
# Spheral's tube is [-0.5, 0.2] m of water and [0.2, 0.5] m of gas between walls; here the
# interface is at 1.4 m with free ends far enough that their waves stay away to 240 us
layers:
  - {material: water, x: ["0 m", "1.4 m"]}
  - {material: gas, x: ["1.4 m", "2.0 m"]}
n_per_length: 2
t_end: "240 us"
output_times: [80, 160]
effects: {mass_flux: auto}
