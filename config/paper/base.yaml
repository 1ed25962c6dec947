# Shared choices of the paper study (SI units). Each figNN.yaml adds its own settings.
# Values the paper does not give are chosen here and justified in docs/calibration.md.
assembly:
  source: random          # dem.assembly.random_assembly: 270 discs, R = 1 mm, 32 mm long
  random: {n: 270, radius: 1.0e-3, length: 32.0e-3}
# Stand-ins (listed in `placeholders`): the workflow replaces both with the calibrated values
# (results/paper/calibration.json); `python -m dem run` warns while they are in use, and
# `--calibration results/paper/calibration.json` applies them (docs/cli.md).
placeholders: [material.density, bonds.alpha]
material:
  density: 27400.0        # kg/m^3; the calibration's rho replaces it
bonds:
  alpha: 0.42             # bond half-width near the admissibility bound; the calibration's alpha replaces it
  poisson: 0.18
  fracture: "off"         # the paper's runs: initial damage only, no growth
contacts:
  enabled: false          # the paper reports no contacts; effect of the other choice: config/sweeps/sensitivity_contacts.yaml
drive:
  - name: bottom
    select: {lowest: 20}  # "the lowermost 20 particles"
    components: [vx, vy, omega]
    history: {shape: square, velocity: [0.0, -10.0], duration: 2.3e-5}   # 10 m/s down, 23 us:
    # fitted to Fig. 7c at the admissible calibration ("at the end of the imposed velocity one half
    # of the particles are not yet moving"; cycle_convention.md, 2L/c reading: 23.0 +- 1.1 us over
    # six seeds). The calibration seeds' lines are the same with 50 us (docs/calibration.md).
time:
  t_end: 6.0e-4
  safety: 0.5
output:
  interval: 2.0e-7
  regions: {n: 6, thickness: 4.0e-3}
