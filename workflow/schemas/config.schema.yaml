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
    description: assembly seeds (at least one)
  estimator: {enum: [modal, resonance, cycle_count, tof_threshold, tof_xcorr]}
  figures:
    type: array
    items: {enum: [4, 6, 8, 10, 11, 12]}
    minItems: 1
    uniqueItems: true
  calibrations:
    type: array
    items: {enum: [two_parameter, one_parameter]}
    minItems: 1
    uniqueItems: true
  calibration:
    type: object
    additionalProperties: false
    properties:
      alpha_bounds:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 2
        maxItems: 2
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
