$schema: "https://json-schema.org/draft/2020-12/schema"
description: bondwave study configuration (config/config.yaml)
type: object
additionalProperties: false
properties:
  results: {type: string, description: output folder}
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
    enum: [line, modal]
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
    properties:
      alpha_bounds:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
      bootstrap: {type: integer, minimum: 100, default: 2000, description: bootstrap resamples of the seeds}
      bootstrap_seed: {type: integer, minimum: 0, default: 0, description: seed of the bootstrap RNG}
  paper_configs: {type: string}
  snapshot_seed: {type: integer, minimum: 0}
  paper_sweeps:
    type: array
    items: {type: string}
    uniqueItems: true
    default: []
    description: the paper study's own sweeps (sensitivity, alpha scan), run by make run
  sweeps:
    type: array
    items: {type: string}
    uniqueItems: true
    default: []
    description: sweep files (config/sweeps/*.yaml, relative to the repository) to run and collect
  continuum:
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean}
      mesh_size: {type: number, exclusiveMinimum: 0}
  include:
    type: [string, array]
    items: {type: string}
    description: config file(s) to start from, relative to this file (this file's values win)
required: [results, seeds, estimator, figures, calibrations, paper_configs]
