# The default sweep: `snakemake -j2` runs it in a few minutes on two cores.
# A larger study is one file away: `snakemake --configfile config/full.yaml -j N`
# (a --configfile replaces the lists below and adds to the mappings).
#
# How a case becomes a scene (sphshock/study.py):
#   layers of material alpha are the outer material (rho0 = 1, Ca = 1), layers of beta
#   the inner one. A case's Ca_ratio and impedance_ratio Z (beta's rho0*c = rho0/sqrt(Ca)
#   over alpha's; Z decides how strongly an interface reflects) give beta
#   Ca = Ca_ratio and rho0 = density_ratio = Z*sqrt(Ca_ratio). The default Z = 1 keeps the
#   impedance equal, as in the paper's benchmark (Ca ratio 0.25, density ratio 0.5).
#   A grid may give density_ratio values instead of impedance_ratio (Z = density/sqrt(Ca)).
#   The time step follows the resolution: adaptive (numerics.cfl = time_step.cfl, eq. 20 on
#   every step) for the schemes in time_step.adaptive, else fixed at cfl times the limit (20)
#   of the initial state (numerics.dt), as the paper did.
#   scheme: paper (the paper's, the default of every grid) or riemann (docs/scheme.md).

t_end: 0.35
output_times: [0.1, 0.2, 0.35]
time_step:
  cfl: 0.1            # safety factor of eq. (20); 0.1 gives dt = 1e-4 at n = 400 (zisis2013)
  adaptive: [riemann] # these schemes re-evaluate (20) every step; paper keeps the fixed step
overrides: {}         # further scene keys for every case, e.g. {numerics.alpha_u: 1.0}

layouts:
  sandwich:
    scene: zisis2013  # projectile gamma | alpha [0.5,0.7) | beta [0.7,0.9) | alpha [0.9,1.1)
  bilayer:
    scene: bilayer    # gamma | alpha [0.5,0.7) | beta [0.7,1.1)
  gap:
    scene: gap        # gamma | alpha [0.5,0.7) | vacuum | beta [0.9,1.1): free surfaces
  stack:
    scene: zisis2013  # gamma | six layers of 0.1, alpha and beta alternating, on [0.5,1.1)
    stack: {layers: 6, x: [0.5, 1.1], materials: [alpha, beta]}
  homogeneous:
    scene: homogeneous  # gamma | alpha [0.5,1.1): one material, no interface (accuracy study)
  stack12:
    scene: zisis2013  # gamma | twelve layers of 0.05 (10 particles at n = 200) on [0.5,1.1)
    stack: {layers: 12, x: [0.5, 1.1], materials: [alpha, beta]}

grids:
  # alpha_rho x Ca ratio x layout at one resolution (impedance ratio 1):
  # where is alpha_rho best, where does the scheme become unstable?
  - name: dissipation
    layout: [sandwich, bilayer, gap, stack]
    Ca_ratio: [0.0001, 0.01, 0.25, 4.0, 100.0]
    alpha_rho: [0.0, 0.1, 0.2, 0.4, 0.8]
    n_per_length: [200]
  # strongly reflecting interfaces: the impedance ratio as an axis at the paper's Ca ratio
  # (density ratios 0.0005, 0.005, 0.05, 0.5, 5: down to 1:2000)
  - name: reflection
    layout: [sandwich]
    Ca_ratio: [0.25]
    impedance_ratio: [0.001, 0.01, 0.1, 1.0, 10.0]
    alpha_rho: [0.0, 0.4]
    n_per_length: [200]
  # accuracy and cost against resolution for the paper's case
  - name: resolution
    layout: [sandwich]
    Ca_ratio: [0.25]
    alpha_rho: [0.0, 0.4]
    n_per_length: [100, 200, 400, 800, 1600]
  # the riemann scheme beside the paper's, at its own strength alpha_rho = 1
  - name: riemann
    layout: [sandwich, bilayer, gap, stack]
    Ca_ratio: [0.0001, 0.01, 0.25, 4.0, 100.0]
    scheme: [riemann]
    alpha_rho: [1.0]
    n_per_length: [200]
  - name: riemann-resolution
    layout: [sandwich]
    Ca_ratio: [0.25]
    scheme: [riemann]
    alpha_rho: [1.0]
    n_per_length: [100, 200, 400, 800, 1600]

summary:
  margin_h: 4         # plateau interiors exclude this many smoothing lengths at each end
  # Godunov reference (where the chained exact solution stops) with 4000 cells for the paper's
  # case instead of 16000: 16x cheaper; its self-convergence error (exact_uncertainty_* in the
  # summary, ~5e-4 in rho) stays far below the SPH errors at these resolutions. null: 16000.
  reference_cells: 4000

figures:
  n_per_length: 200   # resolution of the error-vs-alpha_rho and stability figures
  momentum_alpha_rho: [0.0, 0.4]   # the momentum-drift figure shows the runs with these alpha_rho
figure_format: png   # every figure of the workflow: png, or pdf / svg for vector figures

# Figs. 2-6 of the paper: profiles of the benchmark at n = 400 (needs sphshock.figures)
paper_profiles:
  layout: sandwich
  n_per_length: 400
  Ca_ratio: 0.25
  impedance_ratio: 1.0
  alpha_rho: [0.0, 0.4]
  times: [0.1, 0.2, 0.35]

# Accuracy and cost (sphshock/accuracy.py): `snakemake -j2 accuracy_cost`, not part of the
# default sweep. Work-precision over resolution and alpha_rho (runs under results/runs/, made
# by the simulate rule, dt following h through time_step.cfl), the cheapest setting per
# error threshold, and the cost of each effect; results/accuracy_cost.nc and .txt,
# figures under results/accuracy/figures/.
accuracy:
  grids:
    - name: accuracy
      layout: [sandwich, bilayer, homogeneous]   # one material pair per layout
      Ca_ratio: [0.25]
      alpha_rho: [0.0, 0.2, 0.4]
      # 6400 adds ~450 s of CPU time (9 runs of ~50 s) and one more point per curve
      n_per_length: [100, 200, 400, 800, 1600, 3200]
    - name: accuracy-riemann            # the riemann scheme's own scenes ("sandwich, riemann")
      layout: [sandwich, bilayer, homogeneous]
      Ca_ratio: [0.25]
      scheme: [riemann]
      alpha_rho: [1.0]
      n_per_length: [100, 200, 400, 800, 1600, 3200]
  variable: rho               # errors of rho (or p, u)
  target: plateau_mean        # the error of the cheapest-setting table
  thresholds: [0.01, 0.005, 0.001]
  cost: wall_seconds          # time axis: wall_seconds or cpu_seconds (solver), job_wall_seconds
  fit_min_n_per_length: 200   # convergence orders and cost exponents fitted over n >= this
  reference_cells: 16000      # Godunov reference where the chained exact solution stops
  effects:                    # each effect switched off in turn, one layout, two resolutions
    layout: sandwich
    n_per_length: [400, 1600]
    alpha_rho: 0.4
    repeats: 3                # each timed 3 times, the fastest kept (short runs time noisily)
    switches: [variable_h, viscosity, mass_flux]
    variants:                 # scene overrides per variant
      paper_impact: {}        # u = 1: without viscosity the particles cross within steps
      weak_impact: {layers.0.u: 0.1}   # u = 0.1: every switch can run

# Stability map (sphshock/stability.py): `snakemake -j2 stability_map`, not part of the default
# sweep. Density ratio x Ca ratio x alpha_rho on the bilayer and sandwich layouts at a coarse
# resolution, and at equal stiffness (Ca ratio 1) again at a finer one, where the limit moves.
# Runs under results/runs/ (the simulate rule; t_end, output_times and time step as above).
# A case is unstable (stopped by the stability guard), inaccurate (completed, but the worst
# `measure` over the headline plateaus and output times is above `threshold`) or stable.
# results/stability/: summary.nc, cases.csv, limits.csv, limits.txt (the limiting density
# ratio per alpha_rho, also printed), figures/stability_map.png.
stability:
  grids:
    - name: stability-map
      layout: [bilayer, sandwich]
      Ca_ratio: [0.0001, 1.0, 100.0]   # stiff (c = 100), equal, soft (c = 0.1) inner layer
      density_ratio: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
      alpha_rho: [0.0, 0.4, 0.8]
      n_per_length: [100]
    - name: stability-resolution
      layout: [bilayer, sandwich]
      Ca_ratio: [1.0]
      density_ratio: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
      alpha_rho: [0.0, 0.4, 0.8]
      n_per_length: [200]
    - name: stability-map-riemann      # the same map for the riemann scheme
      layout: [bilayer, sandwich]
      Ca_ratio: [0.0001, 1.0, 100.0]
      density_ratio: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
      scheme: [riemann]
      alpha_rho: [1.0]
      n_per_length: [100]
    - name: stability-resolution-riemann
      layout: [bilayer, sandwich]
      Ca_ratio: [1.0]
      density_ratio: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]
      scheme: [riemann]
      alpha_rho: [1.0]
      n_per_length: [200]
  measure: p_mean_rel_error   # relative error of p = relative error of the compression rho - rho0
  threshold: 0.1
  n_per_length: 100           # resolution of the map's main rows

# Interface treatments side by side (sphshock/studies/treatments.py):
# `snakemake -j2 treatments`, not part of the default target. Each treatment is a form of the
# dissipative density term (effects.mass_flux_form): paper = eq. (23); volume = (23) with the
# density relaxed to the particle spacing away from interfaces; delta = delta-SPH density
# diffusion in pressure form. alpha_rho is each one's strength. Runs under results/runs/;
# results/treatments/: summary.nc, measures.csv, headline.txt, work_precision.png.
treatments:
  grids:
    - name: treatments-paper-case        # the paper's benchmark, weakly reflecting (Z = 1)
      layout: [sandwich]
      Ca_ratio: [0.25]
      mass_flux_form: [paper, volume, delta]
      alpha_rho: [0.1, 0.4, 1.0]
      n_per_length: [200, 400, 800]
    - name: treatments-reflecting        # alpha into a ten times denser beta: strong reflection
      layout: [bilayer]
      Ca_ratio: [0.25]
      density_ratio: [10.0]
      mass_flux_form: [paper, volume, delta]
      alpha_rho: [0.1, 0.4, 1.0]
      n_per_length: [200, 400, 800]
    - name: treatments-stack             # twelve layers a few smoothing lengths thick
      layout: [stack12]
      Ca_ratio: [0.25]
      mass_flux_form: [paper, volume, delta]
      alpha_rho: [0.1, 0.4, 1.0]
      n_per_length: [200, 400, 800]
    - name: treatments-riemann           # the riemann scheme on the same three cases
      layout: [sandwich, stack12]
      Ca_ratio: [0.25]
      scheme: [riemann]
      alpha_rho: [0.4, 1.0]
      n_per_length: [200, 400, 800]
    - name: treatments-riemann-reflecting
      layout: [bilayer]
      Ca_ratio: [0.25]
      density_ratio: [10.0]
      scheme: [riemann]
      alpha_rho: [0.4, 1.0]
      n_per_length: [200, 400, 800]

# The plate-impact study (docs/impact.md), part of `snakemake -j2`: flyer x velocity x stack,
# runs under results/impact/runs/, the table results/impact/impact.{nc,csv,txt} and the
# figure results/figures/impact/transmitted_stress.png. Numbers in the base scene's units
# (plate-impact: mm, us, km/s). Set `impact: null` (as config/test.yaml) for none.
impact:
  scene: plate-impact
  flyer: [al6061, cu]
  flyer_thickness: 2.0       # mm
  velocity: [0.5, 1.0, 2.0, 3.0, 5.0]   # km/s
  stacks:
    Al-PMMA-Cu: [[al6061, 1.0], [pmma, 1.0], [cu, 1.0]]   # mm each
    Cu-Ta: [[cu, 1.0], [ta, 1.0]]
  n_per_length: 100          # per mm
  t_end: 1.0                 # us
  output_interval: 0.02      # us: the face stresses are sampled only at output times
  p_min: 0.0                 # GPa: no tensile strength, releases that meet spall the layer
  margin_h: 4
  overrides: {}
