$schema: "https://json-schema.org/draft/2020-12/schema"
title: sphshock parameter study
description: >
  The workflow config (config/config.yaml). The study is the union of the grids; each
  grid is the product of its axes. See sphshock/studies/grid.py for how a case becomes a scene.
type: object
additionalProperties: false
required: [t_end, output_times, layouts, grids]

$defs:
  positive_numbers:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
  dotted_overrides:
    description: scene keys (dotted, as for `sphshock run --set`) and their values
    type: object
    propertyNames: {pattern: "^[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z0-9_]+)*$"}

properties:
  t_end:
    description: end time of every run (non-dimensional)
    type: number
    exclusiveMinimum: 0
  output_times:
    description: times at which every run writes its particles (besides 0 and t_end)
    type: array
    minItems: 1
    items: {type: number, minimum: 0}
  time_step:
    type: object
    additionalProperties: false
    default: {}
    properties:
      cfl:
        description: safety factor omega of eq. (20); dt follows the resolution
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
      adaptive:
        description: >
          the schemes whose cases step adaptively (numerics.cfl: eq. 20 on every step's
          state); the others take a fixed step, cfl times the limit (20) of the initial
          state, as the paper did
        type: array
        uniqueItems: true
        default: [riemann]
        items: {enum: [paper, riemann]}
  overrides:
    $ref: "#/$defs/dotted_overrides"
    default: {}

  layouts:
    description: layer geometries by name; alpha layers are outer material, beta inner
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [scene]
      properties:
        scene:
          description: a built-in scene (`sphshock scenes`) or the path of a scene YAML file
          type: string
          minLength: 1
        description: {type: string}
        layers:
          description: layers replacing the scene's (as in a scene file)
          type: array
          minItems: 1
          items:
            type: object
            required: [material, x]
        stack:
          description: replace the scene's layers on [x0, x1) by equal layers of alternating materials
          type: object
          additionalProperties: false
          required: [layers, x]
          properties:
            layers: {type: integer, minimum: 1}
            x:
              type: array
              minItems: 2
              maxItems: 2
              items: {type: number, minimum: 0}
            materials:
              type: array
              minItems: 1
              items: {type: string}
              default: [alpha, beta]
        overrides:
          $ref: "#/$defs/dotted_overrides"

  grids:
    description: products of axes; the study is their union
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, layout, Ca_ratio, alpha_rho, n_per_length]
      properties:
        name:
          type: string
          pattern: "^[A-Za-z0-9_-]+$"
        layout:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: string}
        Ca_ratio:
          description: Cauchy number of beta over alpha's
          $ref: "#/$defs/positive_numbers"
        impedance_ratio:
          description: >
            acoustic impedance rho0*c = rho0/sqrt(Ca) of beta over alpha's (default [1.0]:
            equal impedance, a weakly reflecting interface); density_ratio = Z sqrt(Ca_ratio)
          $ref: "#/$defs/positive_numbers"
        density_ratio:
          description: >
            instead of impedance_ratio: reference densities of beta over alpha's; each becomes
            impedance_ratio = density_ratio / sqrt(Ca_ratio)
          $ref: "#/$defs/positive_numbers"
        alpha_rho:
          description: strength of the dissipative mass flux, eq. (23) (of the treatment chosen)
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: number, minimum: 0}
        scheme:
          description: >
            numerics.scheme: paper = the paper's eqs. (13), (14), (22), (23); riemann =
            impedance-weighted pair Riemann problems (docs/scheme.md), which takes only
            mass_flux_form paper
          type: array
          minItems: 1
          uniqueItems: true
          default: [paper]
          items: {enum: [paper, riemann]}
        mass_flux_form:
          description: >
            interface treatments (effects.mass_flux_form): paper = eq. (23); volume = (23)
            with the density relaxed to the particle spacing (no plateau bias); delta =
            delta-SPH density diffusion in pressure form
          type: array
          minItems: 1
          uniqueItems: true
          default: [paper]
          items: {enum: [paper, volume, delta]}
        n_per_length:
          description: particles per unit length, eq. (18)
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: integer, minimum: 1}

  summary:
    type: object
    additionalProperties: false
    default: {}
    properties:
      margin_h:
        description: plateau interiors exclude this many smoothing lengths at each end
        type: number
        minimum: 0
        default: 4
      reference_cells:
        description: >
          cells of the Godunov reference (used where the chained exact solution does not
          reach) for the paper's case, scaled down for faster sound speeds; null: the default
          of sphshock.exact (16000)
        type: [integer, "null"]
        minimum: 100
        default: null

  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_per_length:
        description: resolution of the error-vs-alpha_rho and stability figures (default the first grid's first)
        type: integer
        minimum: 1
      momentum_alpha_rho:
        description: alpha_rho values of the runs in the momentum-drift figure
        type: array
        items: {type: number, minimum: 0}
        default: [0.4]

  figure_format:
    description: >
      the file format of every figure the workflow draws, by its suffix: png (raster, 120
      dpi) or pdf / svg (vector)
    enum: [png, pdf, svg]
    default: png

  accuracy:
    description: >
      the accuracy and cost study (sphshock/studies/accuracy.py; `snakemake -j2 accuracy_cost`):
      its own grids of cases (expanded like the study's), the error measure and thresholds
      of the cheapest-setting table, and the effect runs
    type: object
    additionalProperties: false
    required: [grids]
    properties:
      grids:
        description: as the study's grids; each layout must have one (Ca_ratio, impedance_ratio)
        $ref: "#/properties/grids"
      variable:
        description: the variable whose errors are measured
        enum: [rho, p, u]
        default: rho
      target:
        description: the error measure of the cheapest-setting table
        enum: [plateau_mean, plateau_max, l1, oscillation]
        default: plateau_mean
      thresholds:
        description: error thresholds of the cheapest-setting table (relative)
        $ref: "#/$defs/positive_numbers"
        default: [0.01, 0.005, 0.001]
      cost:
        description: >
          the time of the work-precision axis, the Pareto fronts and the cheapest settings:
          the solver's wall or CPU time of the time loop, or the whole job's wall time
        enum: [wall_seconds, cpu_seconds, job_wall_seconds]
        default: wall_seconds
      fit_min_n_per_length:
        description: convergence orders and cost exponents are fitted over n_per_length >= this
        type: number
        minimum: 0
        default: 0
      reference_cells:
        description: cells of the Godunov reference (as summary.reference_cells); null the default
        type: [integer, "null"]
        minimum: 100
        default: null
      effects:
        description: each effect switched off in turn for one layout at a few resolutions
        type: object
        additionalProperties: false
        required: [layout, n_per_length, alpha_rho, switches, variants]
        properties:
          layout: {type: string}
          n_per_length:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 1}
          alpha_rho: {type: number, minimum: 0}
          repeats:
            description: runs per effect case; the one with the smallest solver CPU time is kept
            type: integer
            minimum: 1
            default: 1
          switches:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [variable_h, viscosity, mass_flux]}
          variants:
            description: variant name -> scene overrides (dotted keys)
            type: object
            minProperties: 1
            propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
            additionalProperties:
              $ref: "#/$defs/dotted_overrides"

  paper_profiles:
    description: the paper's benchmark case whose profiles (Figs. 2-6) are drawn; null for none
    type: [object, "null"]
    default: null
    additionalProperties: false
    required: [layout, n_per_length, Ca_ratio, impedance_ratio, alpha_rho, times]
    properties:
      layout: {type: string}
      n_per_length: {type: integer, minimum: 1}
      Ca_ratio: {type: number, exclusiveMinimum: 0}
      impedance_ratio: {type: number, exclusiveMinimum: 0}
      alpha_rho:
        type: array
        minItems: 1
        items: {type: number, minimum: 0}
      times:
        type: array
        minItems: 1
        items: {type: number, minimum: 0}

  stability:
    description: >
      the stability map (sphshock/studies/stability.py; `snakemake -j2 stability_map`): its own grids
      of cases (expanded like the study's, with its t_end, output_times and time step), and the
      error measure and threshold above which a completed case counts as inaccurate
    type: object
    additionalProperties: false
    required: [grids]
    properties:
      grids:
        description: as the study's grids (density_ratio or impedance_ratio, Ca_ratio, alpha_rho)
        $ref: "#/properties/grids"
      measure:
        description: >
          error variable of the summary (the error table of sphshock.analysis.plateau_errors, e.g. p_mean_rel_error,
          rho_mean_rel_error), taken worst over the output times and the headline plateaus
        type: string
        default: p_mean_rel_error
      threshold:
        description: a completed case whose worst measure is above this is inaccurate
        type: number
        exclusiveMinimum: 0
        default: 0.1
      n_per_length:
        description: resolution of the map's main rows (default the first case's)
        type: integer
        minimum: 1
      reference_cells:
        description: cells of the Godunov reference (as summary.reference_cells; default that)
        type: [integer, "null"]
        minimum: 100

  treatments:
    description: >
      interface treatments side by side (sphshock/studies/treatments.py; `snakemake -j2 treatments`):
      grids like the study's, with mass_flux_form as an axis
    type: object
    additionalProperties: false
    required: [grids]
    properties:
      grids:
        $ref: "#/properties/grids"
      headline_layout:
        description: layout of the headline check on the paper's benchmark
        type: string
        default: sandwich
      headline_n_per_length:
        description: resolution of the headline check
        type: integer
        minimum: 1
        default: 400

  impact:
    description: >
      the plate-impact study (sphshock/studies/impact.py; part of the default sweep): flyer
      material x flyer velocity x layer stack, each case one run of a real-material scene,
      measured against the chained exact solution (docs/impact.md); null for none
    type: [object, "null"]
    additionalProperties: false
    required: [flyer, velocity, stacks]
    properties:
      scene:
        description: >
          base scene with units (a built-in name or a YAML path); the study replaces its
          materials, layers, n_per_length, t_end and output_times
        type: string
        default: plate-impact
      flyer:
        description: flyer materials, keys of the material library (sphshock/thermo/materials.yaml)
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
      flyer_thickness:
        description: flyer thickness, in the base scene's length unit (mm for plate-impact)
        type: number
        exclusiveMinimum: 0
        default: 2.0
      velocity:
        description: flyer velocities, in the base scene's velocity unit (km/s for plate-impact)
        $ref: "#/$defs/positive_numbers"
      stacks:
        description: >
          named stacks (names of letters, digits, - and _; they become part of a path), each
          a list of [library key, thickness] from the impact face to the rear free surface,
          thickness in the scene's length unit
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties:
          type: array
          minItems: 1
          items:
            type: array
            prefixItems:
              - {type: string, pattern: "^[A-Za-z0-9_]+$"}
              - {type: number, exclusiveMinimum: 0}
            minItems: 2
            maxItems: 2
      n_per_length:
        description: particles per unit length (per mm for plate-impact)
        type: integer
        minimum: 1
        default: 100
      t_end:
        description: end time of every run, in the scene's time unit (us for plate-impact)
        type: number
        exclusiveMinimum: 0
        default: 1.0
      output_interval:
        description: >
          time between output times (the face stresses are sampled only there); in the
          scene's time unit
        type: number
        exclusiveMinimum: 0
        default: 0.02
      p_min:
        description: >
          the spall pressure of every material (materials.*.p_min; the scene's pressure
          unit, <= 0): 0 carries no tension, so releases that meet spall the layer instead of
          breaking particle order; null for no cut-off
        type: [number, "null"]
        maximum: 0
        default: 0.0
      margin_h:
        description: smoothing lengths left out behind a shock front and beside a face
        type: number
        minimum: 0
        default: 4
      overrides:
        description: further scene keys for every impact case, applied last
        $ref: "#/$defs/dotted_overrides"
        default: {}
