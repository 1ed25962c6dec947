# Trent (1989) Fig. 10: undamped, E = 10 GPa, R/4 bonds, 95 % intact; paper: 1050 m/s.
include: base.yaml
name: fig10
bonds: {cutoff_gap: 2.5e-4, modulus: 1.0e10, intact_fraction: 0.95}
damping: {type: none}
