# A homogeneous plane-strain column driven like the DEM sample (continuum/schemas/run.json).
# Here the bond material of Eq. 3 (3008 m/s); the workflow writes the fitted ones itself.
geometry: {W: 47.0e-3, L: 31.0e-3}
material: {rho: 2400.0, E: 20.0e9, nu: 0.18}
boundary: {lateral: rollers}
mesh: {h: 5.0e-4}
drive: {shape: square, velocity: [0.0, -10.0], duration: 5.0e-5}
time: {t_end: 2.0e-4}
output: {interval: 2.0e-7}
snapshots: {times: [2.5e-5, 5.0e-5, 1.0e-4]}
