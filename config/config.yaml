# The default study: Trent (1989) reproduced and linked to the continuum.
# Validated against workflow/schemas/config.schema.yaml. SI units.
results: ../results              # output folder (relative paths: to this file's folder)
calibration_seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]             # alpha and rho are fitted on these
validation_seeds: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]     # predictions are checked on these (disjoint)
seeds: [0, 1, 2, 10, 11, 12]     # seeds with full DEM dynamics runs (histories, figures, FEM twin); from the two lists above
estimator: line_modes            # headline estimator of the calibration and the tables (docs/calibration.md)
figures: [4, 6, 8, 10, 11, 12]   # paper experiments to run (config/paper/figNN.yaml)
calibrations: [admissible, one_parameter, two_parameter]   # the first is the headline route
calibration:
  alpha_bounds: [0.02, 1.0]      # search interval for the bond half-width
  bootstrap: 2000                # resamples of the seeds for the 95 % intervals
  bootstrap_seed: 0              # RNG seed of the bootstrap
paper_configs: paper             # where figNN.yaml live
snapshot_seed: 0                 # the seed drawn in the figures
paper_sweeps:                    # the paper study's sweeps: sensitivity to unstated choices, alpha scan
  - sweeps/sensitivity_pulse.yaml
  - sweeps/sensitivity_regions.yaml
  - sweeps/sensitivity_damping04.yaml
  - sweeps/sensitivity_damping06.yaml
  - sweeps/sensitivity_contacts.yaml
  - sweeps/alpha_scan_fig08.yaml
  - sweeps/alpha_scan_fig11.yaml
  - sweeps/alpha_scan_fig12.yaml
sweeps: []                       # further sweep files, e.g. [sweeps/microstructure.yaml] (make sweep)
continuum:
  enabled: true
  mesh_size: 5.0e-4              # m, P1 triangles
size_convergence:                # study.paper.size, docs/size_convergence.md; defaults (the schema): the small
  figures: [8, 11]               # version of make run (L = 32, 64, 128 mm at 1x width, 3-4 seeds, 32 mm cells).
  full: config/size_full.yaml    # the full study (make size)
material:                        # study.paper.material, docs/material_speed.md; defaults (the schema): the small
  full: config/material_full.yaml  # ladder of make run (47 and 94 mm cells, 3 seeds; 128 mm x 2W columns).
