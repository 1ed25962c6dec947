# The full size-convergence study (make size -> results/size_full/): every length x width, seeds
# drawn until the 95 % interval of the line and modal means is within +-3 % (cap max_seeds).
size_convergence:
  figures: [8, 11]
  lengths: [0.032, 0.064, 0.128, 0.256]
  width_factors: [1, 2]
  target: 0.03
  min_seeds: 5
  max_seeds: 16
  first_seed: 0
  stop_on: [line, modal]
  tof_min_length: 0.128
  tof_pulse: 2.0e-5
  alpha: 0.45
  density: 10000.0
  cells: {heights: [0.032, 0.064], width_factors: [1, 2], min_seeds: 5, max_seeds: 12}
  mechanisms: {lengths: [0.032, 0.064, 0.128], seeds: 8}   # size_mechanisms rule
