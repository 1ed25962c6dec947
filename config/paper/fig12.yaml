# Trent (1989) Fig. 12: undamped, E = 10 GPa, R/2 bonds, 80 % intact; paper: 1150 m/s.
include: base.yaml
name: fig12
bonds: {cutoff_gap: 5.0e-4, modulus: 1.0e10, intact_fraction: 0.80}
damping: {type: none}
