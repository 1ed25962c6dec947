# Trent (1989) Fig. 6: the same damped loading with a much softer bond, E = 1 GPa.
include: base.yaml
name: fig06
bonds: {cutoff_gap: 2.5e-4, modulus: 1.0e9, intact_fraction: 0.95}
damping: {type: rayleigh, mode: both, ratio: 0.1, frequency: 2.0e4}
time: {t_end: 2.0e-4}
# Figs. 7a-f: at rest, midway through the pulse, its end (the paper's 7c), then 100-200 us
output: {snapshots: [0.0, 1.15e-5, 2.3e-5, 1.0e-4, 1.5e-4, 2.0e-4]}
