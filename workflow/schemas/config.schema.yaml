$schema: "https://json-schema.org/draft/2020-12/schema"
description: bondwave study configuration (config/config.yaml)
type: object
additionalProperties: false
properties:
  results: {type: string, format: path, description: "output folder (relative: to this config file's folder)"}
  seeds:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
    description: seeds with full DEM dynamics runs (histories, figures, FEM twin); each must be a calibration or validation seed
  calibration_seeds:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
    default: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    description: assembly seeds on which alpha and rho are fitted (disjoint from validation_seeds)
  validation_seeds:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
    default: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
    description: assembly seeds on which the predictions are checked (disjoint from calibration_seeds)
  estimator:
    enum: [line_modes, modal]
    description: headline estimator of the calibration and the tables (computed from the modes, no time integration)
  figures:
    type: array
    items: {enum: [4, 6, 8, 10, 11, 12]}
    minItems: 1
    uniqueItems: true
  calibrations:
    type: array
    items: {enum: [admissible, one_parameter, two_parameter]}
    minItems: 1
    uniqueItems: true
    contains: {const: admissible}
    description: calibration routes to compute; admissible is the headline (docs/calibration.md)
  calibration:
    type: object
    additionalProperties: false
    default: {}
    description: the fit of alpha and rho (study.paper.calibration, docs/calibration.md)
    properties:
      alpha_bounds:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
        default: [0.02, 1.0]
        description: search interval [low, high] for the bond half-width alpha
      bootstrap: {type: integer, minimum: 100, default: 2000, description: bootstrap resamples of the seeds}
      bootstrap_seed: {type: integer, minimum: 0, default: 0, description: seed of the bootstrap RNG}
  paper_configs: {type: string, format: path, description: "folder of the paper's figNN.yaml (relative: to this config file's folder)"}
  snapshot_seed: {type: [integer, "null"], minimum: 0, default: null,
                  description: "the seed drawn in the figures: one of seeds; null = the first of seeds"}
  paper_sweeps:
    type: array
    items: {type: string, format: path}
    uniqueItems: true
    default: []
    description: the paper study's own sweeps (sensitivity, alpha scan), run by make run
  sweeps:
    type: array
    items: {type: string, format: path}
    uniqueItems: true
    default: []
    description: sweep files (config/sweeps/*.yaml) to run and collect, relative to this config file's folder (on the command line, --config, to the working directory)
  continuum:
    type: object
    additionalProperties: false
    default: {}
    description: the FEM twin of the DEM runs (effective moduli, continuum column, comparison; docs/continuum.md)
    properties:
      enabled: {type: boolean, default: true, description: "make run builds results/continuum/ (comparison table and figures)"}
      mesh_size: {type: number, exclusiveMinimum: 0, default: 5.0e-4, description: "element size h in m of the FEM column (P1 triangles)"}
  dispersion:
    type: object
    additionalProperties: false
    default: {}
    description: Bloch dispersion of doubly periodic cells of the paper's packings (docs/dispersion.md)
    properties:
      enabled: {type: boolean, default: true, description: "make run builds results/paper/dispersion.nc and its figures"}
      figures:
        type: array
        items: {enum: [4, 6, 8, 10, 11, 12]}
        minItems: 1
        uniqueItems: true
        default: [8, 11, 12]
        description: >-
          paper figures whose bonds are analysed; 4, 6 and 10 share Fig. 8's network and differ only
          in E (speeds scale as sqrt(E)), so the default leaves them out
      seeds:
        type: [array, "null"]
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
        default: null
        description: cell seeds (null = the study's seeds)
      calibration:
        type: [string, "null"]
        default: null
        description: route of results/paper/calibration.json giving alpha and rho (null = the first of calibrations)
      n_k:
        type: integer
        minimum: 2
        default: 6
        description: geometric wavenumbers from 1/4 to 8 times the column's fundamental (plus it and its 3rd harmonic)
  effective_medium:
    type: object
    additionalProperties: false
    default: {}
    description: moduli and P speed against coordination with the affine bound and a threshold-law fit (docs/effective_medium.md)
    properties:
      enabled: {type: boolean, default: true}
      figure: {enum: [4, 6, 8, 10, 11, 12], default: 11, description: paper figure giving E and nu of the bonds}
      cutoffs:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1.5}
        minItems: 2
        uniqueItems: true
        default: [0.125, 0.25, 0.375, 0.5, 0.75]
        description: bond cut-off gaps in disc radii
      intact_fractions:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 1
        uniqueItems: true
        default: [1.0, 0.95, 0.8, 0.6]
      seeds:
        type: [array, "null"]
        items: {type: integer, minimum: 0}
        minItems: 2
        uniqueItems: true
        default: null
        description: cell seeds (null = the study's seeds; at least 2 for the intervals)
      calibration:
        type: [string, "null"]
        default: null
        description: route of results/paper/calibration.json giving alpha and rho (null = the first of calibrations)
  size_convergence:
    type: object
    additionalProperties: false
    default: {}
    description: size-convergence study (study.paper.size, docs/size_convergence.md); the defaults are the small version of make run
    properties:
      figures: {type: array, items: {enum: [4, 6, 8, 10, 11, 12]}, minItems: 1, uniqueItems: true, default: [8, 11]}
      lengths: {type: array, items: {type: number, exclusiveMinimum: 0.004}, minItems: 1, uniqueItems: true,
                default: [0.032, 0.064, 0.128], description: column lengths in m}
      width_factors: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true,
                      default: [1], description: widths as multiples of the paper's (47 mm)}
      target: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.03,
               description: relative half-width of the 95 % interval at which seeds stop}
      min_seeds: {type: integer, minimum: 2, default: 3}
      max_seeds: {type: integer, minimum: 2, default: 4, description: cap on seeds; the achieved interval is reported}
      first_seed: {type: integer, minimum: 0, default: 0}
      stop_on:
        type: array
        items: {enum: [line_modes, modal, tof_threshold, tof_xcorr]}
        minItems: 1
        uniqueItems: true
        default: [line_modes, modal]
        description: estimators whose intervals stop the seeds
      tof_min_length: {type: number, minimum: 0, default: 0.128, description: shortest L (m) with a time-of-flight run}
      tof_pulse: {type: number, exclusiveMinimum: 0, default: 2.0e-5, description: half-sine duration (s) of those runs}
      tof_max_seeds: {type: integer, minimum: 1, default: 8,
                      description: time-of-flight runs on the first this many seeds of a column (the costly part)}
      calibration:
        type: [string, "null"]
        default: null
        description: route of results/paper/calibration.json giving alpha and rho (null = the first of calibrations); unused when alpha and density are both set
      alpha: {type: number, exclusiveMinimum: 0, maximum: 1,
              description: fixed bond half-width instead of the calibration route (set density too)}
      density: {type: number, exclusiveMinimum: 0,
                description: fixed disc density in kg/m^3 instead of the calibration route (set alpha too)}
      cells:
        type: object
        additionalProperties: false
        default: {}
        description: periodic cells for c_inf
        properties:
          heights: {type: array, items: {type: number, exclusiveMinimum: 0.008}, minItems: 1, uniqueItems: true,
                    default: [0.032], description: cell heights in m}
          width_factors: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true,
                          default: [1]}
          min_seeds: {type: integer, minimum: 2, default: 3}
          max_seeds: {type: integer, minimum: 2, default: 4}
      full: {type: string, default: config/size_full.yaml,
             description: config file whose size_convergence block (over these values) is the full study (make size)}
      mechanisms:
        type: object
        additionalProperties: false
        default: {}
        description: size-effect diagnostics (rule size_mechanisms)
        properties:
          lengths: {type: array, items: {type: number, exclusiveMinimum: 0.004}, minItems: 1, default: [0.032, 0.064]}
          seeds: {type: integer, minimum: 2, default: 4}
  material:
    type: object
    additionalProperties: false
    default: {}
    description: the material speed of the paper's microstructures (study.paper.material, study.paper.column_check, docs/material_speed.md); the defaults are the small ladder of make run
    properties:
      enabled: {type: boolean, default: true, description: build the material speed and the column check in the default target}
      figures: {type: array, items: {enum: [8, 10, 11, 12]}, minItems: 1, uniqueItems: true, default: [8, 10, 11, 12]}
      sizes: {type: array, items: {type: number, exclusiveMinimum: 0.008}, minItems: 1, uniqueItems: true,
              default: [0.047, 0.094], description: sides (m) of the square periodic cells of the ladder, increasing}
      seeds:
        type: [integer, array]
        minimum: 2
        items: {type: integer, minimum: 2}
        default: 3
        description: cells per size (a fixed count, no stopping rule); one number or one per size
      first_seed: {type: integer, minimum: 20, default: 1000,
                   description: seeds of size k are first_seed + 1000 k + 0, 1, ...; disjoint from the paper's 0-19}
      tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.02,
                  description: a size is converged when the mean changes by less than this per doubling and its 95 % interval is within +- this}
      solver: {enum: [superlu, cholmod, amg], default: superlu,
               description: sparse solver of the relaxed moduli (dem.homogenise.periodic_solver)}
      calibration:
        type: [string, "null"]
        default: null
        description: route of results/paper/calibration.json giving alpha and rho (null = the first of calibrations); unused when alpha and density are both set
      alpha: {type: number, exclusiveMinimum: 0, maximum: 1,
              description: fixed bond half-width instead of the calibration route (set density too)}
      density: {type: number, exclusiveMinimum: 0,
                description: fixed disc density in kg/m^3 instead of the calibration route (set alpha too)}
      column:
        type: object
        additionalProperties: false
        default: {}
        description: static column check (clamped base, free top, body-force compliance)
        properties:
          lengths: {type: array, items: {type: number, exclusiveMinimum: 0.004}, minItems: 1, uniqueItems: true,
                    default: [0.128], description: column lengths in m}
          width_factors: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true,
                          default: [2], description: widths as multiples of the paper's (47 mm)}
          seeds: {type: integer, minimum: 2, default: 4, description: columns per (length, width)}
          first_seed: {type: integer, minimum: 20, default: 1000, description: seeds first_seed, first_seed + 1, ...}
      seam_check:
        type: object
        additionalProperties: false
        default: {}
        description: a cell twice as tall cut from the same deposit (study.paper.material.seam_pair_records)
        properties:
          size: {type: number, exclusiveMinimum: 0.008, default: 0.047, description: cell width S in m (cells S x S and S x 2S)}
          seeds: {type: integer, minimum: 2, default: 3, description: deposits; seeds first_seed + 900 + 0, 1, ...}
      full: {type: string, default: config/material_full.yaml,
             description: config file whose material block (over these values) is the full ladder (snakemake material_full)}
  include:
    type: [string, array]
    items: {type: string}
    description: config file(s) to start from, relative to this file (this file's values win)
required: [results, seeds, estimator, figures, calibrations, paper_configs]
