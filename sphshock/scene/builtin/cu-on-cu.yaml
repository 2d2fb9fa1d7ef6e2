name: cu-on-cu
description: "Symmetric plate impact: a 2 mm Cu flyer at 1 km/s on a 4 mm Cu target (Mie-Grueneisen, Steinberg 1996)"
units: {length: mm, time: us, mass: mg}
materials:
  flyer: {library: cu}
  target: {library: cu}
layers:
  - {material: flyer, x: ["0 mm", "2 mm"], u: "1 km/s"}
  - {material: target, x: ["2 mm", "6 mm"]}
n_per_length: 100
t_end: "0.4 us"
output_times: [0.1, 0.2, 0.3]
