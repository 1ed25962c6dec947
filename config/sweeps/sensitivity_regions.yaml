# Sensitivity of the paper study to a choice the paper does not state: probe band thickness (Fig. 8): time-of-flight speeds.
# Part of make run (config/config.yaml paper_sweeps); results/paper/sensitivity.md is made from it.
name: sensitivity_regions
base: ../paper/fig08.yaml
grid:
  output.regions.thickness: [2.0e-3, 4.0e-3, 5.0e-3]             # m, the six probe bands
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: calibration, route: admissible}
paper_assemblies: true
modal: false
moduli: false
fem: {enabled: false}
products: []
batch: 10
