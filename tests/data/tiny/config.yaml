# A tiny study for the end-to-end workflow test: 40 discs, one seed, one calibration.
results: RESULTS              # replaced by the test with a temporary folder
seeds: [0]
calibration_seeds: [0]
validation_seeds: [1]
estimator: modal
figures: [8, 11, 12]
calibrations: [admissible]
calibration: {alpha_bounds: [0.2, 1.0]}
paper_configs: paper           # relative to this file's folder
snapshot_seed: 0
continuum: {enabled: false}
paper_sweeps: []              # the paper sweeps (config/config.yaml) are too long for a test
material: {enabled: false}      # the material ladder (47-94 mm cells) is minutes, not a tiny test
