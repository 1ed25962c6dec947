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
  size_convergence:
    type: object
    additionalProperties: false
    description: size-convergence study (study.size); speeds vs column length, periodic cells
    properties:
      figures: {type: array, items: {enum: [4, 6, 8, 10, 11, 12]}, minItems: 1, uniqueItems: true}
      lengths: {type: array, items: {type: number, exclusiveMinimum: 0.004}, minItems: 1, uniqueItems: true,
                description: column lengths in m}
      width_factors: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true,
                      description: widths as multiples of the paper's (47 mm)}
      target: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
               description: relative half-width of the 95 % interval at which seeds stop}
      min_seeds: {type: integer, minimum: 2}
      max_seeds: {type: integer, minimum: 2}
      first_seed: {type: integer, minimum: 0}
      stop_on:
        type: array
        items: {enum: [line, modal, tof_threshold, tof_xcorr]}
        minItems: 1
        uniqueItems: true
      tof_min_length: {type: number, minimum: 0, description: shortest L (m) with a time-of-flight run}
      tof_pulse: {type: number, exclusiveMinimum: 0, description: half-sine duration (s) of those runs}
      alpha: {type: number, exclusiveMinimum: 0, maximum: 1}
      density: {type: number, exclusiveMinimum: 0, description: disc density in kg/m^3}
      cells:
        type: object
        additionalProperties: false
        properties:
          heights: {type: array, items: {type: number, exclusiveMinimum: 0.008}, minItems: 1, uniqueItems: true}
          width_factors: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true}
          min_seeds: {type: integer, minimum: 2}
          max_seeds: {type: integer, minimum: 2}
        required: [heights, width_factors, min_seeds, max_seeds]
      full: {type: string, description: config file with the full study's block (make size)}
      mechanisms:
        type: object
        additionalProperties: false
        description: size-effect diagnostics (rule size_mechanisms)
        properties:
          lengths: {type: array, items: {type: number, exclusiveMinimum: 0.004}, minItems: 1}
          seeds: {type: integer, minimum: 2}
    required: [figures, lengths, width_factors, target, min_seeds, max_seeds, first_seed, stop_on,
               tof_min_length, tof_pulse, alpha, density, cells]
  include:
    type: [string, array]
    items: {type: string}
    description: config file(s) to start from, relative to this file (this file's values win)
required: [results, seeds, estimator, figures, calibrations, paper_configs]
