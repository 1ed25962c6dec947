# The run config of the tiny sweep: 40 discs, 8 mm, undamped.
assembly: {source: random, random: {n: 40, radius: 1.0e-3, length: 8.0e-3}}
bonds: {cutoff_gap: 2.5e-4, modulus: 2.0e10, intact_fraction: 0.95, alpha: 0.9, fracture: "off"}
material: {density: 27400.0}
damping: {type: none}
drive: [{name: bottom, select: {lowest: 4}, history: {shape: square, velocity: [0.0, -10.0], duration: 1.0e-5}}]
time: {t_end: 2.0e-4}
output: {interval: 5.0e-7, regions: {n: 6, thickness: 1.0e-3}}
