# The driver seat-track peak of sedan-hem against every mount parameter:
# rates, dampings and hydraulic fields +-10 %, positions +-10 mm (the
# tornado of docs/sensitivity.md). Two Latin-hypercube designs only: the
# tornado and sensitivity.csv are taken at the base design.
#   shake-cli study example:sedan-hem crates/shake-cli/tests/data/study/tornado.yaml --out tornado
parameters:
  - {path: mounts.right.stiffness.u, scale: [0.9, 1.1]}
  - {path: mounts.right.stiffness.v, scale: [0.9, 1.1]}
  - {path: mounts.right.stiffness.w, scale: [0.9, 1.1]}
  - {path: mounts.right.damping.u, scale: [0.9, 1.1]}
  - {path: mounts.right.damping.v, scale: [0.9, 1.1]}
  - {path: mounts.right.damping.w, scale: [0.9, 1.1]}
  - {path: mounts.right.position.x, lo: -0.06, hi: -0.04}
  - {path: mounts.right.position.y, lo: 0.44, hi: 0.46}
  - {path: mounts.right.position.z, lo: 0.74, hi: 0.76}
  - {path: mounts.right.hydraulic.piston_area, scale: [0.9, 1.1]}
  - {path: mounts.right.hydraulic.track_area, scale: [0.9, 1.1]}
  - {path: mounts.right.hydraulic.track_mass, scale: [0.9, 1.1]}
  - {path: mounts.right.hydraulic.track_damping, scale: [0.9, 1.1]}
  - {path: mounts.right.hydraulic.upper_compliance, scale: [0.9, 1.1]}
  - {path: mounts.right.hydraulic.lower_compliance, scale: [0.9, 1.1]}
  - {path: mounts.left.stiffness.u, scale: [0.9, 1.1]}
  - {path: mounts.left.stiffness.v, scale: [0.9, 1.1]}
  - {path: mounts.left.stiffness.w, scale: [0.9, 1.1]}
  - {path: mounts.left.damping.u, scale: [0.9, 1.1]}
  - {path: mounts.left.damping.v, scale: [0.9, 1.1]}
  - {path: mounts.left.damping.w, scale: [0.9, 1.1]}
  - {path: mounts.left.position.x, lo: -0.06, hi: -0.04}
  - {path: mounts.left.position.y, lo: -0.41, hi: -0.39}
  - {path: mounts.left.position.z, lo: 0.69, hi: 0.71}
  - {path: mounts.front.stiffness.u, scale: [0.9, 1.1]}
  - {path: mounts.front.stiffness.v, scale: [0.9, 1.1]}
  - {path: mounts.front.stiffness.w, scale: [0.9, 1.1]}
  - {path: mounts.front.damping.u, scale: [0.9, 1.1]}
  - {path: mounts.front.damping.v, scale: [0.9, 1.1]}
  - {path: mounts.front.damping.w, scale: [0.9, 1.1]}
  - {path: mounts.front.position.x, lo: -0.36, hi: -0.34}
  - {path: mounts.front.position.y, lo: -0.01, hi: 0.01}
  - {path: mounts.front.position.z, lo: 0.39, hi: 0.41}
  - {path: mounts.rear.stiffness.u, scale: [0.9, 1.1]}
  - {path: mounts.rear.stiffness.v, scale: [0.9, 1.1]}
  - {path: mounts.rear.stiffness.w, scale: [0.9, 1.1]}
  - {path: mounts.rear.damping.u, scale: [0.9, 1.1]}
  - {path: mounts.rear.damping.v, scale: [0.9, 1.1]}
  - {path: mounts.rear.damping.w, scale: [0.9, 1.1]}
  - {path: mounts.rear.position.x, lo: 0.29, hi: 0.31}
  - {path: mounts.rear.position.y, lo: -0.01, hi: 0.01}
  - {path: mounts.rear.position.z, lo: 0.34, hi: 0.36}
metrics:
  - peak:accel:seat.driver:LF+RF
grid: "0.5:30:0.05"
band: "4:25"
doe:
  latin_hypercube: {n: 2, seed: 1}
