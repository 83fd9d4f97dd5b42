//! Frequency-based substructuring: the powertrain on its mounts coupled to
//! a body known only by its frequency response functions (measured, or
//! from an FE model), and the transfer paths of the coupled response.
//!
//! The two substructures meet at the interface: the body-side point of
//! each mount and link ("connector" `c`), three translations each (VCS),
//! and three rotations at a mount with rotational rates. The unknowns at
//! each frequency are the powertrain's six DOFs `q` and the interface
//! forces `g` (the force, and moment, of each connector on the body, N and
//! N m: the Lagrange multipliers of the compatibility at the interface).
//! With
//!
//! ```text
//! Z_P = -w^2 M_P                    the free powertrain (6 x 6),
//! K_c(w) = sum_a k*_a(w) e_a e_a^T  connector c's two-terminal dynamic stiffness
//!                                   (a hydraulic mount's fluid DOF condensed),
//! T_c                               its powertrain point's kinematics (3 x 6; 6 x 6 with the rotations),
//! Y_ii, Y_ri                        the body's receptances at the interface and
//!                                   from it to the receivers (m/N, or the
//!                                   receiver's unit per N),
//! H_i, H_r                          the body's response to road displacement at the
//!                                   interface and at the receivers (m/m),
//! ```
//!
//! equilibrium of the powertrain, the connectors' force laws and the
//! body's response give, for an excitation `f` on the powertrain and road
//! displacements `z` under the wheels,
//!
//! ```text
//! [ Z_P      T^T        ] [q]   [ f          ]
//! [ -K T     I + K Y_ii ] [g] = [ -K H_i z   ],
//!
//! y_r = Y_ri g + H_r z,
//! ```
//!
//! `K` block-diagonal over the connectors. Invariants: compatibility (each
//! connector's force is its stiffness times the difference of its two
//! ends' motions) and equilibrium (the powertrain takes `-g`, the body
//! `+g`) hold exactly, so with the body's FRFs taken from shake's own rigid
//! body ([`BodyFrf::of_model`]) the coupled result is the assembled
//! full-vehicle model's; and the receiver response is exactly the sum of
//! its paths ([`Coupled::path`]; the paths' tables are [`crate::analysis::paths`]): `Y_ri[:, c, axis] g_c,axis` per connector
//! and axis, plus the road's direct path `H_r z` through the suspension.
//! The derivation is in the repository's docs/substructuring.md.

mod body;
mod coupling;
pub mod frf_table;
mod solver;

pub use body::BodyFrf;
pub use coupling::{couple, Coupled};
pub use frf_table::FrfTable;
pub use solver::{read_body, response_labels, CoupledSolver};
