# Trent (1989) Fig. 11: undamped, E = 10 GPa, R/2 bonds (83 more), 95 % intact; paper: 1440 m/s.
include: base.yaml
name: fig11
bonds: {cutoff_gap: 5.0e-4, modulus: 1.0e10, intact_fraction: 0.95}
damping: {type: none}
