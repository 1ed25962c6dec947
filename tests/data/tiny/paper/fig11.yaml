include: base.yaml
name: fig11
bonds: {cutoff_gap: 5.0e-4, modulus: 1.0e10, intact_fraction: 0.95}
