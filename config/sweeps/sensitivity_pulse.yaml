# Sensitivity of the paper study to a choice the paper does not state: pulse length (Fig. 8): the estimators' speeds.
# Part of make run (config/config.yaml paper_sweeps); results/paper/sensitivity.md is made from it.
name: sensitivity_pulse
base: ../paper/fig08.yaml
grid:
  drive.0.history.duration: [1.0e-5, 2.3e-5, 5.0e-5, 1.0e-4]      # s, the square pulse (2.3e-5: the study's)
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: calibration, route: admissible}
paper_assemblies: true
modal: false
moduli: false
fem: {enabled: false}
products: []
batch: 10
