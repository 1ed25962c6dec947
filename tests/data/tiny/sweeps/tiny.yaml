# A tiny sweep for the end-to-end test: 40 discs, 2 cut-offs x 1 damage x 2 moduli x 2 seeds.
name: tiny_sweep
base: base.yaml
grid:
  bonds.cutoff_gap: [1.25e-4, 5.0e-4]
  bonds.intact_fraction: [0.95]
  bonds.modulus: [1.0e10, 2.0e10]
seeds: [0, 1]
alpha_rho: {source: fixed, alpha: 0.9, density: 27400.0}
fem: {enabled: true, mesh_size: 1.0e-3}
validity: {min_rigid_fraction: 0.9}
batch: 4
