$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  A sweep over run parameters (config/sweeps/*.yaml; study/pipeline/sweeps.py). Paths are dotted DEM
  run-config paths (dem/schemas/run.json); every point's full run config is validated too.
type: object
additionalProperties: false
required: [name, base, seeds, alpha_rho]
oneOf:
  - required: [grid]
  - required: [points]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: results/<name>/ holds the sweep's outputs
  description: {type: string}
  base:
    type: string
    description: the run config every point starts from, relative to the sweep file
  grid:
    type: object
    minProperties: 1
    description: "dotted path -> list of values; the points are their Cartesian product"
    propertyNames: {pattern: "^[a-z_]+(\\.([a-z_]+|[0-9]+))*$"}
    additionalProperties:
      type: array
      minItems: 1
      uniqueItems: true
  points:
    type: array
    minItems: 1
    uniqueItems: true
    description: "explicit points, each {dotted path: value}; every point sets the same paths, no point twice"
    items:
      type: object
      minProperties: 1
      propertyNames: {pattern: "^[a-z_]+(\\.([a-z_]+|[0-9]+))*$"}
  seeds:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 0}
    description: assembly seeds; every point runs once per seed
  alpha_rho:
    description: where the bond half-width alpha and the disc density come from
    oneOf:
      - type: object
        additionalProperties: false
        required: [source, alpha, density]
        properties:
          source: {const: fixed}
          alpha: {type: number, exclusiveMinimum: 0, maximum: 1}
          density: {type: number, exclusiveMinimum: 0}
      - type: object
        additionalProperties: false
        required: [source, route]
        properties:
          source: {const: calibration}
          route: {enum: [admissible, one_parameter, two_parameter]}
  fem:
    type: object
    additionalProperties: false
    description: the homogenised FEM twin of every point
    properties:
      enabled: {type: boolean, default: true}
      mesh_size: {type: number, exclusiveMinimum: 0, default: 1.0e-3, description: "m; coarse on purpose (docs)"}
  validity:
    type: object
    additionalProperties: false
    properties:
      min_rigid_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.9
        description: share of the discs that must sit on the rigid cluster spanning driven layer to free surface
  modal:
    type: boolean
    default: true
    description: the modal resonance speed of the linearised column
  moduli:
    type: boolean
    default: true
    description: the quasi-static moduli and the affine bound (the FEM twin needs them)
  paper_assemblies:
    type: boolean
    default: false
    description: use the paper study's packings results/assemblies/seedS.csv (assembly not swept)
  products:
    type: array
    items: {enum: [tables, figures]}
    uniqueItems: true
    default: [tables, figures]
    description: the speed-against-microstructure table and figures of the sweep
  dynamics:
    type: boolean
    default: true
    description: run the DEM in time (every estimator); false keeps only the modal speed and the moduli
  estimator:
    enum: [line_modes, modal, line, resonance, cycle_count, tof_threshold, tof_xcorr]
    default: line_modes
    description: >-
      the headline estimator of the tables and figures (every estimator is in sweep.nc; the modal
      band mean is kept beside the headline in the tables): line_modes, the dominant line of the
      free-surface velocity from the modes (the headline, docs/wavespeed.md; also without dynamics);
      line, the same line read off the DEM record
  batch:
    type: integer
    minimum: 1
    default: 10
    description: points per job (short runs are batched so a cluster is not flooded)
