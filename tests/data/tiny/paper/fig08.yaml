include: base.yaml
name: fig08
bonds: {cutoff_gap: 2.5e-4, modulus: 2.0e10, intact_fraction: 0.95}
