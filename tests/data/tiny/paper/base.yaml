assembly: {source: random, random: {n: 40, radius: 1.0e-3, length: 8.0e-3}}
bonds: {alpha: 0.9, fracture: "off"}
drive: [{name: bottom, select: {lowest: 4}, history: {shape: square, velocity: [0.0, -10.0], duration: 1.0e-5}}]
time: {t_end: 1.0e-4}
output: {interval: 5.0e-7, regions: {n: 6, thickness: 1.0e-3}}
