# The reference vehicle, recorded once: a front-wheel-drive sedan with a
# transverse powertrain on four mounts and a hydraulic mount on the right
# (engine) side. Provenance: this is the parameter set the project adopted as
# its reference vehicle when the built-in example `sedan-hem` was written
# (typical of the class, not measured on one car; the hydraulic mount tuned to
# static axial stiffness 205 kN/m, a loss-angle peak of 52.7 deg at 9.63 Hz and
# a dynamic-stiffness peak of 564 kN/m near 13.8 Hz, body held fixed). It is
# kept here, apart from the crate's sources, so that tests/model_file.rs
# catches any change to the built-in example. Units SI; fields as in
# docs/model-file.md. Change it only together with the reference figures.
name: sedan-hem
description: Front-wheel-drive sedan, transverse powertrain on four mounts, hydraulic mount on the right (engine) side.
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
    stiffness: [110.0e3, 110.0e3, 200.0e3]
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
    stiffness: [100.0e3, 80.0e3, 180.0e3]
    damping: [60.0, 60.0, 100.0]
  - name: front
    position: [-0.35, 0.0, 0.40]
    stiffness: [60.0e3, 30.0e3, 40.0e3]
    damping: [40.0, 30.0, 30.0]
  - name: rear
    position: [0.30, 0.0, 0.35]
    axes: {u: [1.0, 0.0, 0.0], w: [0.0, 0.0, 1.0]}
    stiffness: [80.0e3, 30.0e3, 40.0e3]
    damping: [50.0, 30.0, 30.0]
wheels:
  - {name: LF, position: [0.0, -0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3, damping: 1800.0}, tire: {stiffness: 200.0e3}}
  - {name: RF, position: [0.0, 0.77], unsprung_mass: 40.0, suspension: {stiffness: 26.0e3, damping: 1800.0}, tire: {stiffness: 200.0e3}}
  - {name: LR, position: [2.70, -0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e3, damping: 1600.0}, tire: {stiffness: 200.0e3}}
  - {name: RR, position: [2.70, 0.76], unsprung_mass: 35.0, suspension: {stiffness: 22.0e3, damping: 1600.0}, tire: {stiffness: 200.0e3}}
seat_tracks:
  - {name: driver, position: [1.40, -0.37]}
