# Minimise the driver seat-track peak over the vertical rates of the front
# and rear mounts of sedan-hem, holding the powertrain bounce mode between
# 8.2 and 9 Hz and the roll mode at least 57 % decoupled (docs/study-cli.md).
parameters:
  - path: mounts.front.stiffness.w
    scale: [0.5, 2.0]    # factors of the base value
  - path: mounts.rear.stiffness.w
    scale: [0.5, 2.0]
metrics:
  - peak:accel:seat.driver:LF+RF
grid: "0.5:30:0.05"
band: "4:25"
optimize:
  objective: {min: peak:accel:seat.driver:LF+RF}
  constraints:
    powertrain_hz:z: [8.2, 9]
    decoupling:roll: {min: 57}
  method: differential_evolution
  seed: 1
  population: 12
  generations: 10
