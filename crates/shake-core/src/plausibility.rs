//! Plausibility of a valid model: the checks that catch a model in the
//! wrong units before anyone reads its results. A model can satisfy every
//! rule of the model file (positive masses, a positive-definite inertia)
//! and still be wrong by a factor of a thousand: inertia in kg m^2 in a
//! millimetre file is a million times too small, and puts the powertrain's
//! rotational modes at tens of kilohertz. Each check compares a quantity
//! with the model's own geometry or with the range every car has, and
//! gives a [`Note`] naming the field; none is an error (an unusual rig may
//! be meant).
//!
//! - A rigid body's radius of gyration `r = sqrt(I / m)` lies within a
//!   factor of [`GYRATION_FACTOR`] of the spread of what holds it (the
//!   powertrain: its mounts' largest distance from its centre of gravity;
//!   the body: half its track for roll, half its wheelbase for pitch).
//! - The powertrain's six modes on its mounts (body held) lie in
//!   [`MOUNTING_HZ`]; real mounting systems sit at about 5 to 25 Hz.
//! - A loss factor (rubber's `eta`) is at least [`MIN_LOSS_FACTOR`]:
//!   engineering rubbers have about 0.05 (natural rubber) to 0.3 and more
//!   (butyl, highly filled compounds).
//! - A static curve's mean slope over its data lies within a factor of
//!   [`CURVE_RATE_FACTOR`] of the axis's `stiffness` (a CSV whose header
//!   says m where its numbers are mm is a thousand times off).

use crate::model::Model;
use crate::note::Note;

/// A radius of gyration beyond this factor of its body's spread is noted.
pub const GYRATION_FACTOR: f64 = 5.0;

/// The range of plausible powertrain mounting-system frequencies, Hz.
pub const MOUNTING_HZ: (f64, f64) = (1.0, 300.0);

/// Loss factors below this are noted (0 means none and is not).
pub const MIN_LOSS_FACTOR: f64 = 0.01;

/// A static curve's mean slope beyond this factor of its axis's `stiffness` is noted.
pub const CURVE_RATE_FACTOR: f64 = 10.0;

/// The plausibility notes of `model`, in file order of the fields they name.
pub fn warnings(model: &Model) -> Vec<Note> {
    let mut out = Vec::new();
    gyration(model, &mut out);
    mounting_frequencies(model, &mut out);
    loss_factors(model, &mut out);
    curve_rates(model, &mut out);
    out
}

fn curve_rates(model: &Model, out: &mut Vec<Note>) {
    for (k, m) in model.mounts().iter().enumerate() {
        for (a, c) in m.static_curves.iter().enumerate() {
            let Some(c) = c else { continue };
            let (d, f) = c.points();
            let n = d.len() - 1;
            let mean = (f[n] - f[0]) / (d[n] - d[0]);
            let ratio = mean / m.stiffness[a];
            if m.stiffness[a] > 0.0
                && !(1.0 / CURVE_RATE_FACTOR..=CURVE_RATE_FACTOR).contains(&ratio)
            {
                let axis = crate::model::MOUNT_AXES[a];
                out.push(Note::new(
                    format!("mounts[{k}].static_curve.{axis}"),
                    format!(
                        "the curve's mean slope, {} N/m, is {} times the axis's stiffness                          ({} N/m): check the curve's units (a CSV header in m for numbers in mm                          is a thousand times off)",
                        sig(mean),
                        sig(ratio),
                        sig(m.stiffness[a])
                    ),
                ));
            }
        }
    }
}

/// `v` to three significant digits, for messages.
fn sig(v: f64) -> String {
    if v != 0.0 && (1e-3..1e5).contains(&v.abs()) {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

/// The note for field `path` when `r = sqrt(i / m)` is not within
/// [`GYRATION_FACTOR`] of `spread`, m (`what` names the spread).
fn radius_against(path: &str, what: &str, i: f64, m: f64, spread: f64) -> Option<Note> {
    let r = (i / m).sqrt();
    let ratio = r / spread;
    let plausible = (1.0 / GYRATION_FACTOR..=GYRATION_FACTOR).contains(&ratio);
    (spread > 0.0 && r.is_finite() && !plausible).then(|| {
        Note::new(
            path,
            format!(
                "the radius of gyration sqrt(I/m) = {} m is {} times {what} ({} m): check the \
                 inertia's unit (kg m^2 in a file whose `units:` say otherwise is the usual cause)",
                sig(r),
                sig(ratio),
                sig(spread)
            ),
        )
    })
}

fn gyration(model: &Model, out: &mut Vec<Note>) {
    let p = model.powertrain();
    let spread = model
        .mounts()
        .iter()
        .map(|m| (m.position - p.cog).norm())
        .fold(0.0, f64::max);
    let moments = p.inertia.symmetric_eigen().eigenvalues;
    let (small, large) = (moments.min(), moments.max());
    let what = "the mounts' largest distance from the powertrain CoG";
    out.extend(
        radius_against("powertrain.inertia", what, small, p.mass, spread)
            .or_else(|| radius_against("powertrain.inertia", what, large, p.mass, spread)),
    );
    let Some(body) = model.body() else { return };
    let wheels = model.wheels();
    let half_extent = |axis: usize| {
        let (lo, hi) = wheels
            .iter()
            .map(|w| w.position[axis])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        (hi - lo) / 2.0
    };
    out.extend(radius_against(
        "body.roll_inertia",
        "half the track",
        body.roll_inertia,
        body.mass,
        half_extent(1),
    ));
    out.extend(radius_against(
        "body.pitch_inertia",
        "half the wheelbase",
        body.pitch_inertia,
        body.mass,
        half_extent(0),
    ));
}

fn mounting_frequencies(model: &Model, out: &mut Vec<Note>) {
    let Ok(modes) = crate::modes::powertrain::powertrain_modes(model, None) else {
        return;
    };
    let (lo, hi) = MOUNTING_HZ;
    let outside: Vec<String> = modes
        .frequency_hz
        .iter()
        .zip(&modes.rigid_body)
        .filter(|&(&f, &rigid)| !rigid && !(lo..=hi).contains(&f))
        .map(|(&f, _)| format!("{} Hz", sig(f)))
        .collect();
    if !outside.is_empty() {
        out.push(Note::new(
            "mounts",
            format!(
                "the powertrain's mode(s) on its mounts at {} lie outside {lo} to {hi} Hz (real \
                 mounting systems: about 5 to 25 Hz): check the units of the stiffness, mass \
                 and inertia",
                outside.join(", ")
            ),
        ));
    }
}

fn loss_factors(model: &Model, out: &mut Vec<Note>) {
    let file = model.file();
    let mut tiny = |path: String, eta: f64| {
        if eta > 0.0 && eta < MIN_LOSS_FACTOR {
            out.push(Note::new(
                path,
                format!(
                    "a loss factor of {} is far below rubber's (about 0.05 for natural rubber \
                     to 0.3 and more for butyl or filled compounds): is it a percentage or a \
                     damping ratio (eta = 2 zeta)?",
                    sig(eta)
                ),
            ));
        }
    };
    for (k, m) in file.mounts.iter().enumerate() {
        for (a, &eta) in m.loss_factor.iter().flatten().enumerate() {
            tiny(format!("mounts[{k}].loss_factor[{a}]"), eta);
        }
        for (a, &eta) in m.rotational_loss_factor.iter().flatten().enumerate() {
            tiny(format!("mounts[{k}].rotational_loss_factor[{a}]"), eta);
        }
    }
    for (k, l) in file.links.iter().enumerate() {
        if let Some(eta) = l.loss_factor {
            tiny(format!("links[{k}].loss_factor"), eta);
        }
    }
}
