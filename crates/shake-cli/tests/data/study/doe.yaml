# A Latin hypercube over the vertical rates of the two rubber mounts of
# sedan-hem (docs/study-cli.md): 20 designs, seeded.
parameters:
  - path: mounts.left.stiffness.w
    lo: 1.2e5        # N/m
    hi: 2.4e5
  - path: mounts.front.stiffness.w
    scale: [0.8, 1.25]   # factors of the base value (40 kN/m)
metrics:
  - peak:accel:seat.driver:LF+RF
  - powertrain_hz:z
grid: "0.5:30:0.05"
band: "4:25"
doe:
  latin_hypercube: {n: 20, seed: 7}
