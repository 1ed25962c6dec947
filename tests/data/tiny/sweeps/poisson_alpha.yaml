# A tiny sweep over parameters the shipped sweeps do not vary (the figures must follow any
# sweep's dimensions): bond Poisson ratio x bond half-width, 40 discs, 2 seeds.
name: tiny_poisson_alpha
base: base.yaml
grid:
  bonds.poisson: [0.1, 0.3]
  bonds.alpha: [0.6, 0.9]
seeds: [0, 1]
alpha_rho: {source: fixed, alpha: 0.9, density: 27400.0}
fem: {enabled: true, mesh_size: 1.0e-3}
validity: {min_rigid_fraction: 0.9}
batch: 4
