name: plate-impact
description: "A 2 mm Al 6061-T6 flyer at 2 km/s on an Al|PMMA|Cu stack (1, 2, 2 mm): the first shock through each layer"
units: {length: mm, time: us, mass: mg}
materials:
  flyer: {library: al6061}
  front: {library: al6061}
  middle: {library: pmma}
  back: {library: cu}
layers:
  - {material: flyer, x: ["0 mm", "2 mm"], u: "2 km/s"}
  - {material: front, x: ["2 mm", "3 mm"]}
  - {material: middle, x: ["3 mm", "5 mm"]}
  - {material: back, x: ["5 mm", "7 mm"]}
n_per_length: 100
t_end: "2 us"
output_times: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75]
