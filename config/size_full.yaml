# The full size-convergence study (make size -> results/size_full/): every length x width, seeds
# drawn until the 95 % interval of the line and modal means is within +-3 % (cap max_seeds), at the
# calibration route's alpha and rho (size_convergence.calibration, default: the first of calibrations).
# Each (L, W) is its own job: `make size` runs them on all cores and resumes after an interruption.
size_convergence:
  figures: [8, 11]
  lengths: [0.032, 0.064, 0.128, 0.256]
  width_factors: [1, 2]
  target: 0.03
  min_seeds: 5
  max_seeds: 200                  # a 1x column scatters 12-17 %: about 100-130 seeds for +-3 %
  tof_max_seeds: 8                # time-of-flight runs on the first 8 seeds of each L >= 128 mm
  first_seed: 0
  stop_on: [line_modes, modal]
  tof_min_length: 0.128
  tof_pulse: 2.0e-5
  cells: {heights: [0.032, 0.064], width_factors: [1, 2], min_seeds: 5, max_seeds: 12}
  mechanisms: {lengths: [0.032, 0.064, 0.128], seeds: 12}   # size_mechanisms rule
