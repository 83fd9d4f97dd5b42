# Reference vehicle for the built-in example `sedan-hem-i4`: `sedan-hem` with
# its engine given by the crank train, an inline four of 1.6 l (bore pitch
# 86.5 mm, stroke 81.5 mm, con-rod 136.5 mm), the crank webs' unbalance
# cancelled by the counterweights. Its second-order gas torque at part load is
# illustrative (50-70 N m, peaking 30 deg after top dead centre), not measured.
# The engine lowers into six inputs after the wheels, `i4.fx` .. `i4.mz`;
# `shake-cli engine example:sedan-hem-i4` prints its orders and
# `shake-cli idle example:sedan-hem-i4` sweeps them. docs/excitation.md of the
# shake repository, "An engine from its geometry".
# Units SI. Frames (VCS: X rearward, Y right, Z up), DOFs and equations:
# docs/theory.md of the shake repository; every field: docs/model-file.md.
name: sedan-hem-i4
description: sedan-hem with its inline-four engine given by the crank train (inertia forces and moments per order, second-order gas torque).
body:
  mass: 1150.0
  cog: [1.20, 0.0, 0.55]
  roll_inertia: 420.0
  pitch_inertia: 1650.0
powertrain:
  mass: 180.0
  cog: [-0.05, 0.05, 0.60]
  inertia: {ixx: 12.5, iyy: 7.2, izz: 11.6, ixy: 0.8, iyz: 0.4, izx: 1.5}
mounts:
  - name: right
    position: [-0.05, 0.45, 0.75]
    stiffness: [110.0e+3, 110.0e+3, 200.0e+3]
    damping: [80.0, 80.0, 150.0]
    hydraulic:
      piston_area: 5.0e-3
      track_area: 1.5e-4
      track_mass: 0.0325
      track_damping: 1.47
      upper_compliance: 1.25e-10
      lower_compliance: 5.0e-9
  - name: left
    position: [-0.05, -0.40, 0.70]
    stiffness: [100.0e+3, 80.0e+3, 180.0e+3]
    damping: [60.0, 60.0, 100.0]
    # The supplier's static curve along w (m, N; illustrative): 180 kN/m
    # about zero load, progressive in compression and rebound, stops at +-8 mm.
    # The dynamic rate is 1.25 times its slope (`--operating-point`).
    static_curve:
      w:
        deflection: [-0.010, -0.007, -0.005, -0.003, 0.0, 0.003, 0.005, 0.007]
        force: [-2600.0, -1500.0, -950.0, -540.0, 0.0, 540.0, 950.0, 1500.0]
        stops: [-0.008, 0.008]
        dynamic_ratio: 1.25
  - name: front
    position: [-0.35, 0.0, 0.40]
    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]
    damping: [40.0, 30.0, 30.0]
    # The roll restrictors take the drive torque along u: progressive, stops at +-6 mm.
    static_curve:
      u:
        deflection: [-0.008, -0.006, -0.004, -0.002, 0.0, 0.002, 0.004, 0.006, 0.008]
        force: [-1400.0, -600.0, -260.0, -120.0, 0.0, 120.0, 260.0, 600.0, 1400.0]
        stops: [-0.006, 0.006]
        dynamic_ratio: 1.3
  - name: rear
    position: [0.30, 0.0, 0.35]
    axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}
    stiffness: [80.0e+3, 30.0e+3, 40.0e+3]
    damping: [50.0, 30.0, 30.0]
    static_curve:
      u:
        deflection: [-0.008, -0.006, -0.004, -0.002, 0.0, 0.002, 0.004, 0.006, 0.008]
        force: [-1870.0, -800.0, -350.0, -160.0, 0.0, 160.0, 350.0, 800.0, 1870.0]
        stops: [-0.006, 0.006]
        dynamic_ratio: 1.3
# Static load cases (`shake-cli static --load-case NAME`, `--operating-point
# drive:NAME`): torques about the crank axis, N m, on top of gravity
# (illustrative: the engine's torque times the gear ratios, as the mounts see it).
load_cases:
  - {name: drive_1st, torque: 300.0}
  - {name: coast, torque: -120.0}
wheels:
  - {name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3, damping: 1800.0}, tire: {stiffness: 200.0e+3}}
  - {name: RF, position: [0.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e+3, damping: 1800.0}, tire: {stiffness: 200.0e+3}}
  - {name: LR, position: [2.70, -0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e+3, damping: 1600.0}, tire: {stiffness: 200.0e+3}}
  - {name: RR, position: [2.70, 0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e+3, damping: 1600.0}, tire: {stiffness: 200.0e+3}}
seat_tracks:
  - {name: driver, position: [1.40, -0.37]}
excitations:
  - name: i4
    engine:
      cylinders: 4
      firing_order: [1, 3, 4, 2]
      stroke: 0.0815
      con_rod_length: 0.1365
      reciprocating_mass: 0.45
      cylinder_spacing: 0.0865
      at: [-0.05, 0.05, 0.45]
      gas_torque:
        - {order: 2, rpm: [600, 1500, 3000, 6000], amplitude: [50, 55, 62, 70], phase_deg: -60}
