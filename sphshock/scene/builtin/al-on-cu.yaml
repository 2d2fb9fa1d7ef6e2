name: al-on-cu
description: "Plate impact by impedance matching: a 2 mm Al 6061-T6 flyer at 2 km/s on a 4 mm Cu target (Mie-Grueneisen, Steinberg 1996)"
units: {length: mm, time: us, mass: mg}
materials:
  flyer: {library: al6061}
  target: {library: cu}
layers:
  - {material: flyer, x: ["0 mm", "2 mm"], u: "2 km/s"}
  - {material: target, x: ["2 mm", "6 mm"]}
n_per_length: 100
t_end: "0.3 us"
output_times: [0.1, 0.2]
