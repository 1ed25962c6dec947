# Sensitivity of the paper study to a choice the paper does not state: damping ratio (Fig. 4): share of the input work dissipated.
# Part of make run (config/config.yaml paper_sweeps); results/paper/sensitivity.md is made from it.
name: sensitivity_damping04
base: ../paper/fig04.yaml
grid:
  damping.ratio: [0.05, 0.1, 0.2]
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: calibration, route: admissible}
paper_assemblies: true
modal: false
moduli: false
fem: {enabled: false}
products: []
batch: 10
