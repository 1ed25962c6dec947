# The default study: Trent (1989) reproduced and linked to the continuum.
# Validated against workflow/schemas/config.schema.yaml. SI units.
results: ../results              # output folder (relative paths: to this file's folder)
seeds: [0, 1, 2, 3, 4]           # assemblies (one random packing per seed)
estimator: modal                 # resonance 4 L f of the linearised column, used for calibration (docs/calibration.md)
figures: [4, 6, 8, 10, 11, 12]   # paper experiments to run (config/paper/figNN.yaml)
calibrations: [two_parameter, one_parameter]
calibration:
  alpha_bounds: [0.02, 1.0]      # search interval for the bond half-width
paper_configs: paper             # where figNN.yaml live
snapshot_seed: 0                 # the seed drawn in the figures
paper_sweeps:                    # the paper study's sweeps: sensitivity to unstated choices, alpha scan
  - sweeps/sensitivity_pulse.yaml
  - sweeps/sensitivity_regions.yaml
  - sweeps/sensitivity_damping04.yaml
  - sweeps/sensitivity_damping06.yaml
  - sweeps/alpha_scan_fig08.yaml
  - sweeps/alpha_scan_fig11.yaml
  - sweeps/alpha_scan_fig12.yaml
sweeps: []                       # further sweep files, e.g. [sweeps/microstructure.yaml] (make sweep)
continuum:
  enabled: true
  mesh_size: 5.0e-4              # m, P1 triangles
size_convergence:                # study.size, docs/size_convergence.md; small version for make run
  figures: [8, 11]
  lengths: [0.032, 0.064, 0.128] # m; the full study (make size): config/size_full.yaml
  width_factors: [1]             # x the paper's width (47 mm)
  target: 0.03                   # relative half-width of the 95 % interval that stops the seeds
  min_seeds: 3
  max_seeds: 4                   # cap; the achieved interval is reported
  first_seed: 0
  stop_on: [line, modal]
  tof_min_length: 0.128          # m; time of flight only where the pulse is short against the transit
  tof_pulse: 2.0e-5              # s, half-sine of the time-of-flight runs
  alpha: 0.45                    # bond half-width (cement-admissible; docs/dispersion.md)
  density: 10000.0               # kg/m^3; speeds scale exactly as 1/sqrt(density)
  cells: {heights: [0.032], width_factors: [1], min_seeds: 3, max_seeds: 4}
  full: config/size_full.yaml
