# The larger study, one file away from the default sweep:
#   snakemake --configfile config/full.yaml -j 8                   (a workstation)
#   snakemake --configfile config/full.yaml --workflow-profile profiles/slurm -j 200
# It replaces the grids of config/config.yaml (lists are replaced) and adds a layout.
# 2224 cases; most take 2-10 s, the n = 3200 and Ca ratio 1e-4 ones up to a few minutes.

t_end: 0.35
output_times: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35]
time_step: {cfl: 0.1}

layouts:
  # twelve layers of 0.05 (a few smoothing lengths at n = 200), alternating alpha and beta
  stack12:
    scene: zisis2013
    stack: {layers: 12, x: [0.5, 1.1], materials: [alpha, beta]}

grids:
  # where is alpha_rho best, and where does the scheme stop being stable (impedance matched)?
  - name: dissipation
    layout: [sandwich, bilayer, gap, stack, stack12]
    Ca_ratio: [0.0001, 0.001, 0.01, 0.04, 0.25, 1.0, 4.0, 25.0, 100.0]
    alpha_rho: [0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0]
    n_per_length: [200, 400]
  # strongly reflecting interfaces: impedance ratio and Ca ratio as independent axes
  - name: reflection
    layout: [sandwich, bilayer]
    Ca_ratio: [0.01, 0.25, 4.0]
    impedance_ratio: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0]
    alpha_rho: [0.0, 0.2, 0.4, 0.8]
    n_per_length: [200, 400]
  # accuracy and cost against resolution
  - name: resolution
    layout: [sandwich, stack]
    Ca_ratio: [0.01, 0.25, 4.0]
    alpha_rho: [0.0, 0.1, 0.4]
    n_per_length: [100, 200, 400, 800, 1600, 3200]

summary:
  margin_h: 4
  reference_cells: null      # the default of sphshock.exact (16000 cells for the paper's case)

figures:
  n_per_length: 400
  momentum_alpha_rho: [0.0, 0.4]

paper_profiles:
  layout: sandwich
  n_per_length: 400
  Ca_ratio: 0.25
  impedance_ratio: 1.0
  alpha_rho: [0.0, 0.1, 0.4]
  times: [0.1, 0.2, 0.35]
