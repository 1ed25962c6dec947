# Trent (1989) Fig. 4: damped response, E = 55 GPa (the text's "55 MPa" is a typo: the
# caption and "stiff limestone" say GPa), bonds for gaps < R/4, 95 % intact.
include: base.yaml
name: fig04
bonds: {cutoff_gap: 2.5e-4, modulus: 5.5e10, intact_fraction: 0.95}
damping: {type: rayleigh, mode: both, ratio: 0.1, frequency: 2.0e4}
time: {t_end: 2.0e-4}
# Figs. 5a-f: at rest, midway through the pulse, its end (the paper's 5c), then 100-200 us
output: {snapshots: [0.0, 1.15e-5, 2.3e-5, 1.0e-4, 1.5e-4, 2.0e-4]}
