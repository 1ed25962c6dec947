# The alpha scan of the calibration record (docs/calibration.md): Fig. 08's modal speed over
# the bond half-width. Part of make run; results/paper/alpha_scan.csv is made from it.
name: alpha_scan_fig08
base: ../paper/fig08.yaml
grid:
  bonds.alpha: [0.02, 0.16, 0.30, 0.41, 0.44, 0.58, 0.72, 0.86, 1.0]   # 0.41: about the admissibility bound
seeds: [0, 1, 2, 3, 4]
alpha_rho: {source: fixed, alpha: 0.42, density: 2400.0}   # alpha is swept; rho = 2400 (the one-parameter target)
paper_assemblies: true
dynamics: false
moduli: false
fem: {enabled: false}
products: []
batch: 40
