//! The powertrain mounting system: the powertrain's 6 DOFs on its mounts
//! with the body held fixed.
//!
//! - Mount stiffness: the mounts' 6 x 6 stiffness at the powertrain CoG,
//!   with each hydraulic mount's fluid DOF condensed out: statically
//!   (`w -> 0`) or at a reference frequency, keeping the real (storage) part,
//!   `K_pp - sum_f g_f g_f^T Re(1 / (kappa_f - w^2 m_f + j w b_f))` with
//!   `g_f` the stiffness coupling of fluid DOF `f` to the powertrain (the
//!   fluid couples through stiffness only). It is built from the mounts and
//!   the fluid condensation alone (no `w^2 M` added and taken away again), so
//!   it stays exact at any finite frequency and tends to the blocked-fluid
//!   stiffness as `w -> inf`. Just below a lightly damped fluid resonance
//!   the storage stiffness of a hydraulic mount can be negative: the
//!   powertrain then has no real modes, and [`powertrain_modes`] says so.
//! - Torque roll axis: the direction the powertrain turns about under a
//!   torque about the crank axis `e`, the unit vector along `I^-1 e` (`I`
//!   the inertia tensor at the CoG), signed to point along `e`.
//! - Torque-roll mode: of the six modes, the one whose rotation is most
//!   nearly about the torque roll axis, weighted by how rotational it is:
//!   the largest `s_j |cos a_j|`, with `s_j` the rotational share of the
//!   mode's kinetic energy (`powertrain.rx`, `.ry`, `.rz` rows, fraction)
//!   and `a_j` the angle between the mode's rotation vector
//!   `(phi_rx, phi_ry, phi_rz)` and the torque roll axis. A mode that turns
//!   exactly about the torque roll axis has `a = 0` and, when decoupled from
//!   the translations, `s = 1`. The angle `a` of the chosen mode is reported.
//! - Mode names use the crank-relative rotation words (roll about the crank
//!   axis, see [`super::naming`]); the DOFs stay VCS `powertrain.x` ... `.rz`.
//! - The kinetic-energy table also in the crank frame: with `T = diag(R, R)`,
//!   `R`'s columns the crank frame's axes (VCS), the shares of
//!   `(T^T phi) . (T^T M T) (T^T phi)`; the total is the same, so each
//!   column sums to 100 in both frames.

use super::eigen::{energy_percent, undamped, Undamped};
use super::naming::{mode_names, CrankFrame};
use super::stiffness::{fixed_point, ModeStiffness};
use crate::assembly::assemble;
use crate::element::hydraulic_mount::fluid_compliance;
use crate::error::{ArgumentError, Error, SolveError};
use crate::frequency::check_frequency;
use crate::model::{Model, Powertrain, POWERTRAIN};
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::TAU;

/// Rows of [`PowertrainModes::energy_percent_crank`]: the crank frame of
/// [`CrankFrame`], `x_crank` along the crank axis, `y_crank` the pitch
/// axis, `z_crank` the yaw axis (VCS Z made perpendicular to the crank).
pub const CRANK_FRAME_ROWS: [&str; 6] = ["x_crank", "y_crank", "z_crank", "roll", "pitch", "yaw"];

/// The powertrain mounting-system modes: 6 DOFs, body held fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct PowertrainModes {
    /// `powertrain.x` ... `powertrain.rz`.
    pub dof_names: Vec<String>,
    /// Frequencies, Hz, ascending (6; 0 for a rigid-body mode).
    pub frequency_hz: Vec<f64>,
    /// Mass-normalised shapes, (6 dofs, 6 modes).
    pub shapes: DMatrix<f64>,
    /// True for a rigid-body mode (no mount stiffness along its shape).
    pub rigid_body: Vec<bool>,
    /// Kinetic-energy distribution, percent, (6 dofs, 6 modes); columns sum to 100.
    pub energy_percent: DMatrix<f64>,
    /// The same distribution in the crank frame ([`CRANK_FRAME_ROWS`]:
    /// translations along the crank axis, the pitch and the yaw axis, then
    /// roll, pitch and yaw rotations about them), percent; columns sum to 100.
    pub energy_percent_crank: DMatrix<f64>,
    /// Plain names of the modes, rotations relative to the crank axis.
    pub names: Vec<String>,
    /// Unit vector along `I^-1 e`, VCS, pointing along the crank axis `e`.
    pub torque_roll_axis: [f64; 3],
    /// Index of the torque-roll mode: the largest rotational energy share
    /// times |cos| of the angle between its rotation and the torque roll axis.
    pub roll_mode: usize,
    /// Angle between the roll mode's rotation axis and the torque roll axis, degrees (0-90).
    pub roll_axis_angle_deg: f64,
    /// Reference frequency of the mount stiffness, Hz (`None`: static, or consistent).
    pub at_hz: Option<f64>,
    /// Each mode at its own frequency ([`ModeStiffness::Consistent`]).
    pub consistent: bool,
    /// Per mode, the fixed-point iterations it took (all 0 unless consistent).
    pub iterations: Vec<usize>,
}

/// The torque roll axis of `pt`: unit vector along `I^-1 e`, pointing along
/// the crank axis `e`.
pub fn torque_roll_axis(pt: &Powertrain) -> Vector3<f64> {
    let e = pt.crank_axis;
    let t = pt
        .inertia
        .cholesky()
        .expect("a validated inertia tensor is positive definite")
        .solve(&e)
        .normalize();
    if t.dot(&e) < 0.0 {
        -t
    } else {
        t
    }
}

/// Angular frequency of a reference frequency (`None`: 0).
fn omega(at_hz: Option<f64>) -> Result<f64, ArgumentError> {
    match at_hz {
        None => Ok(0.0),
        Some(f) => check_frequency("at_hz", f).map(|()| TAU * f),
    }
}

/// The 6 x 6 mount stiffness seen by the powertrain with the body held
/// fixed, fluid DOFs condensed at `at_hz` (`None`: static); at a frequency,
/// the real (storage) part of the condensed dynamic stiffness.
pub fn mount_stiffness(model: &Model, at_hz: Option<f64>) -> Result<DMatrix<f64>, ArgumentError> {
    let w = omega(at_hz)?;
    let s = assemble(model);
    // Frequency-dependent mounts: their storage stiffness at `at_hz`.
    let base = match at_hz {
        None => s.k.clone(),
        Some(f) => {
            s.check_coverage("at_hz", &[f])?;
            s.stiffness_at(f)
        }
    };
    let p: Vec<usize> = POWERTRAIN.collect();
    let mut k = DMatrix::from_fn(6, 6, |i, j| base[(p[i], p[j])]);
    for (i, _, h) in model.hydraulic_mounts() {
        let f = model
            .dofs()
            .fluid(i)
            .expect("a hydraulic mount has a fluid DOF");
        let g = DVector::from_fn(6, |r, _| s.k[(p[r], f)]);
        let c = fluid_compliance(h, w);
        if !(c.re.is_finite() && c.im.is_finite()) {
            // Only at the undamped resonance of a fluid column (b_i = 0).
            return Err(ArgumentError::new(
                "at_hz",
                format!(
                    "{} Hz is the undamped resonance of a hydraulic mount's fluid column: \
                     its condensed stiffness is unbounded there",
                    at_hz.unwrap_or(0.0)
                ),
            ));
        }
        k -= &g * g.transpose() * c.re;
    }
    Ok(k)
}

/// Modes of the powertrain on its mounts, body held fixed, mount stiffness
/// static (`at_hz = None`) or at a reference frequency.
///
/// Errors: an argument error for a bad `at_hz`, or one at which the
/// condensed mount stiffness has a negative direction (just below a lightly
/// damped fluid resonance: no real modes there).
pub fn powertrain_modes(model: &Model, at_hz: Option<f64>) -> Result<PowertrainModes, Error> {
    powertrain_modes_with(model, ModeStiffness::from_options(at_hz, false))
}

/// As [`powertrain_modes`], with the mount stiffness chosen by `stiffness`
/// ([`super::stiffness`]): consistent modes iterate each mode's frequency
/// on the mount stiffness at that frequency (tables and condensed fluid
/// alike).
pub fn powertrain_modes_with(
    model: &Model,
    stiffness: ModeStiffness,
) -> Result<PowertrainModes, Error> {
    let s = assemble(model);
    let m = s.m.view((0, 0), (6, 6)).into_owned();
    let at_hz = match stiffness {
        ModeStiffness::At(f) => Some(f),
        _ => None,
    };
    let solve = |at: Option<f64>, argument: &str| -> Result<Undamped, Error> {
        let k = mount_stiffness(model, at).map_err(|e| ArgumentError::new(argument, e.message))?;
        undamped(&m, &k).map_err(|e| match (e, at) {
            (SolveError::NegativeStiffness { stiffness }, Some(f)) => {
                Error::Argument(ArgumentError::new(
                    argument,
                    format!(
                        "at {f} Hz the mount stiffness with the fluid condensed is negative along \
                         one direction ({stiffness:.4e} N/m or N m/rad): a hydraulic mount's storage \
                         stiffness is negative just below its fluid resonance, so the powertrain has \
                         no real modes there; choose another reference frequency"
                    ),
                ))
            }
            (e, _) => Error::Solve(e),
        })
    };
    let mut und = solve(at_hz, "at_hz")?;
    let mut iterations = vec![0; 6];
    let consistent = stiffness == ModeStiffness::Consistent;
    if consistent {
        for j in 0..6 {
            let (f, n) = fixed_point(und.frequency_hz[j], |f| {
                Ok(solve(Some(f), "consistent")?.frequency_hz[j])
            })?;
            let at_f = solve(Some(f), "consistent")?;
            und.frequency_hz[j] = at_f.frequency_hz[j];
            und.shapes.set_column(j, &at_f.shapes.column(j));
            und.rigid_body[j] = at_f.rigid_body[j];
            iterations[j] = n;
        }
    }
    let Undamped {
        frequency_hz,
        shapes: phi,
        rigid_body,
    } = und;
    let energy = energy_percent(&m, &phi);
    let rows: Vec<usize> = POWERTRAIN.collect();
    let tra = torque_roll_axis(model.powertrain());
    let score = |j: usize| {
        let theta = Vector3::new(phi[(3, j)], phi[(4, j)], phi[(5, j)]);
        let rot_share: f64 = (3..6).map(|i| energy[(i, j)]).sum::<f64>() / 100.0;
        let cos = if theta.norm() > 0.0 {
            theta.normalize().dot(&tra).abs()
        } else {
            0.0
        };
        (rot_share * cos, cos.min(1.0).acos().to_degrees())
    };
    let roll_mode = (0..6)
        .max_by(|&a, &b| score(a).0.total_cmp(&score(b).0))
        .unwrap_or(0);
    let roll_axis_angle_deg = score(roll_mode).1 + 0.0;
    let frame = CrankFrame::new(&model.powertrain().crank_axis);
    // q_vcs = T q_crank, T = diag(R, R) with R's columns the crank frame: the
    // same energy, shared out along the crank frame's axes.
    let r = frame.matrix();
    let mut t = DMatrix::zeros(6, 6);
    t.view_mut((0, 0), (3, 3)).copy_from(&r);
    t.view_mut((3, 3), (3, 3)).copy_from(&r);
    let energy_crank = energy_percent(&(t.transpose() * &m * &t), &(t.transpose() * &phi));
    Ok(PowertrainModes {
        names: mode_names(model.dofs(), &rows, &m, &phi, &frame, &rigid_body),
        dof_names: model.dofs().names()[POWERTRAIN].to_vec(),
        frequency_hz,
        shapes: phi,
        rigid_body,
        energy_percent: energy,
        energy_percent_crank: energy_crank,
        torque_roll_axis: [tra.x, tra.y, tra.z],
        roll_mode,
        roll_axis_angle_deg,
        at_hz,
        consistent,
        iterations,
    })
}
