# Trent (1989) Fig. 8: undamped, E = 20 GPa, R/4 bonds, 95 % intact; paper: 1460 m/s.
include: base.yaml
name: fig08
bonds: {cutoff_gap: 2.5e-4, modulus: 2.0e10, intact_fraction: 0.95}
damping: {type: none}
