# Wave speed against microstructure: bond cut-off x damage x bond modulus x 5 seeds (200 points).
# Every point runs the DEM (Fig. 8 settings, undamped), every wave-speed estimator, the
# quasi-static moduli with the affine bound and a coarse FEM twin. Validated against
# workflow/schemas/sweep.schema.yaml and every point against dem/schemas/run.json.
name: microstructure
description: cut-off in {R/8, R/4, 3R/8, R/2, 3R/4} x intact fraction x E in {10, 20} GPa, 5 seeds
base: ../paper/fig08.yaml            # relative to this file
grid:
  bonds.cutoff_gap: [1.25e-4, 2.5e-4, 3.75e-4, 5.0e-4, 7.5e-4]     # m; R = 1 mm
  bonds.intact_fraction: [1.0, 0.95, 0.8, 0.6]
  bonds.modulus: [1.0e10, 2.0e10]                                  # Pa
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: calibration, route: admissible}                 # the headline calibration (docs/calibration.md)
fem: {enabled: true, mesh_size: 1.0e-3}                            # coarse on purpose (study/pipeline/point.py)
validity: {min_rigid_fraction: 0.9}
estimator: line_modes             # the headline (docs/wavespeed.md); the modal band mean beside it
batch: 10
