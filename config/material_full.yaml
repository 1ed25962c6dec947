# The full material-speed ladder (snakemake material_full -> results/material_full/): square periodic
# cells of 47-376 mm (about 400-25 000 discs), a fixed seed count per size, and static columns of
# 128-512 mm at 2 and 4 x the paper's width. alpha and rho: the calibration route (material.calibration).
material:
  figures: [8, 10, 11, 12]
  sizes: [0.047, 0.094, 0.188, 0.376]
  seeds: [24, 12, 20, 10]
  first_seed: 1000
  tolerance: 0.02
  column:
    lengths: [0.128, 0.256, 0.512]
    width_factors: [2, 4]
    seeds: 10
    first_seed: 1000
  seam_check: {size: 0.094, seeds: 6}
