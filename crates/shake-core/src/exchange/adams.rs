//! The mounts and links of a model as Adams bushing property files
//! (TeimOrbit `.bus`, one per element): the header, the units (SI: meter,
//! radians, newton, kg, second), a nominal shape, six linear force (or
//! torque) against deflection curves and six viscous damping constants,
//! the element's own axes (u, v, w of a mount, x along a link; the file
//! says them and both points in its comments, since a property file holds
//! no geometry).
//!
//! An Adams bushing is linear, `F = K x + C v` per direction, so one file
//! states one frequency: at [`AdamsOptions::at_hz`] `f`, per direction
//!
//! ```text
//! K = Re K*(f),   C = Im K*(f) / (2 pi f),   so K + j 2 pi f C = K*(f),
//! ```
//!
//! exact at `f` for every mount shake has (a hydraulic mount's axial one
//! with its fluid DOF condensed, body held fixed); without it, the static
//! rates and viscous damping (a hydraulic mount's `K*(0)`, the fluid at
//! rest), the PBUSH of the Nastran deck. Numbers with 17 significant
//! digits (they read back to the bit). A file's blocks are in
//! the repository's docs/exchange.md.

use super::bushing::{bushes_of, check_tables_cover, Bush, BushKind};
use crate::error::ArgumentError;
use crate::frequency::check_frequency;
use crate::model::Model;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Half range of the translational curves, m (11 points from `-x` to `x`).
pub const TRANSLATION_RANGE_M: f64 = 0.01;
/// Half range of the rotational curves, rad.
pub const ROTATION_RANGE_RAD: f64 = 0.1;
/// Points per curve.
pub const CURVE_POINTS: usize = 11;

/// What the files state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AdamsOptions {
    /// The frequency, Hz, whose `K*` the linear bushings equal (`> 0`, at
    /// most [`crate::MAX_FREQUENCY_HZ`]); `None`: static rates and viscous
    /// damping.
    pub at_hz: Option<f64>,
}

/// One property file.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyFile {
    /// The element's name.
    pub element: String,
    /// `mount` or `link`.
    pub kind: &'static str,
    /// The I point (powertrain side), VCS, m.
    pub powertrain_point: Vector3<f64>,
    /// The J point (body side), VCS, m; the I point for a mount.
    pub body_point: Vector3<f64>,
    /// The bushing's axes, columns x, y, z (unit vectors, VCS).
    pub axes: Matrix3<f64>,
    /// The file's text.
    pub text: String,
}

/// The block names of the six curves, u v w then rotations.
const CURVES: [&str; 6] = [
    "X_FORCE", "Y_FORCE", "Z_FORCE", "X_TORQUE", "Y_TORQUE", "Z_TORQUE",
];
/// The damping keys of the six directions.
const DAMPING: [&str; 6] = ["TX", "TY", "TZ", "RX", "RY", "RZ"];

/// A number that reads back to the same `f64`, with a point or exponent
/// (`1` would be an integer to some readers).
fn real(v: f64) -> String {
    let s = format!("{v:.16E}");
    // Shortest exact form where it is shorter.
    let short = format!("{v:E}");
    let s = if short.parse::<f64>() == Ok(v) {
        short
    } else {
        s
    };
    if s.contains('.') {
        s
    } else {
        s.replacen('E', ".0E", 1)
    }
}

/// A comment line of the file's header block: a quoted string, printable
/// ASCII, quotes replaced, at most 78 characters.
fn comment_string(text: &str) -> String {
    let text: String = text
        .chars()
        .map(|c| match c {
            '\'' => '`',
            c if (' '..='~').contains(&c) => c,
            _ => '?',
        })
        .take(78)
        .collect();
    format!(" '{text}'\n")
}

fn rule(out: &mut String, block: &str) {
    let _ = writeln!(out, "${block:->79}");
    let _ = writeln!(out, "[{block}]");
}

/// The property file of every mount (file order), then every link.
pub fn bushing_files(
    model: &Model,
    options: &AdamsOptions,
) -> Result<Vec<PropertyFile>, ArgumentError> {
    if let Some(f) = options.at_hz {
        check_frequency("at_hz", f)?;
        if f == 0.0 {
            return Err(ArgumentError::new(
                "at_hz",
                "0 Hz: the frequency must be > 0 Hz (C = Im K* / 2 pi f); leave it out for \
                 static rates",
            ));
        }
        check_tables_cover(model, "at_hz", &[f])?;
    }
    bushes_of(model)
        .iter()
        .map(|bush| property_file(model, bush, options))
        .collect()
}

/// `(K, C)` of each direction at the options' frequency (zero where the
/// element has no rate).
fn rates(bush: &Bush, options: &AdamsOptions) -> Result<[(f64, f64); 6], ArgumentError> {
    let mut out = [(0.0, 0.0); 6];
    for (o, d) in out.iter_mut().zip(&bush.directions) {
        let Some(d) = d else { continue };
        *o = match options.at_hz {
            None => (d.k, d.b),
            Some(f) => {
                let k = d.at(f);
                (k.re, k.im / (TAU * f))
            }
        };
        if !(o.0.is_finite() && o.1.is_finite()) {
            return Err(ArgumentError::new(
                "at_hz",
                format!(
                    "the dynamic stiffness of `{}` is not finite there (an undamped resonance \
                     of its fluid column): choose another frequency",
                    bush.name
                ),
            ));
        }
    }
    Ok(out)
}

fn property_file(
    model: &Model,
    bush: &Bush,
    options: &AdamsOptions,
) -> Result<PropertyFile, ArgumentError> {
    let rates = rates(bush, options)?;
    let mut out = String::new();
    rule(&mut out, "MDI_HEADER");
    out.push_str(" FILE_TYPE     =  'bus'\n FILE_VERSION  =  2.0\n FILE_FORMAT   =  'ASCII'\n");
    out.push_str("(COMMENTS)\n{comment_string}\n");
    let (p, q) = (bush.powertrain_point, bush.body_point);
    let axis = |i: usize| {
        let c = bush.axes.column(i);
        format!("[{}, {}, {}]", c.x, c.y, c.z)
    };
    for line in [
        format!(
            "shake {}: {} `{}` of model `{}`",
            env!("CARGO_PKG_VERSION"),
            bush.what,
            bush.name,
            model.name()
        ),
        match options.at_hz {
            Some(f) => format!("linear at f = {f} Hz: K = Re K*(f), C = Im K*(f)/(2 pi f)"),
            None => "static rates and viscous damping".to_string(),
        },
        "I part: the powertrain, J part: the body; axes VCS (X rearward, Y right, Z up)".into(),
        format!("I point (m): [{}, {}, {}]", p.x, p.y, p.z),
        format!("J point (m): [{}, {}, {}]", q.x, q.y, q.z),
        format!("bushing x axis: {}", axis(0)),
        format!("bushing y axis: {}", axis(1)),
        format!("bushing z axis: {}", axis(2)),
    ] {
        out.push_str(&comment_string(&line));
    }
    rule(&mut out, "UNITS");
    out.push_str(
        " LENGTH  =  'meter'\n ANGLE   =  'radians'\n FORCE   =  'newton'\n \
         MASS    =  'kg'\n TIME    =  'second'\n",
    );
    rule(&mut out, "SHAPE");
    // For the graphics only: a nominal 40 mm by 40 mm bush.
    out.push_str("{radius  width}\n 0.02  0.04\n");
    rule(&mut out, "DAMPING");
    for (key, (_, c)) in DAMPING.iter().zip(&rates) {
        let _ = writeln!(out, " {key}  =  {}", real(*c));
    }
    for (i, (block, (k, _))) in CURVES.iter().zip(&rates).enumerate() {
        rule(&mut out, block);
        let (range, head) = if i < 3 {
            (TRANSLATION_RANGE_M, "{disp  force}")
        } else {
            (ROTATION_RANGE_RAD, "{angle  torque}")
        };
        let _ = writeln!(out, "{head}");
        let half = (CURVE_POINTS / 2) as f64;
        for j in 0..CURVE_POINTS {
            let x = range * (j as f64 - half) / half;
            let _ = writeln!(out, " {}  {}", real(x), real(k * x));
        }
    }
    Ok(PropertyFile {
        element: bush.name.to_string(),
        kind: match bush.kind {
            BushKind::Mount => "mount",
            BushKind::Link => "link",
        },
        powertrain_point: bush.powertrain_point,
        body_point: bush.body_point,
        axes: bush.axes,
        text: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_read_back_to_the_bit_and_are_never_integers() {
        for v in [1.0, -0.01, 0.1 * 3.0, 2.0e5, 1e-300, -123456.789, 0.0] {
            let s = real(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
            assert!(s.contains('.'), "{s}");
        }
    }

    #[test]
    fn comments_are_one_quoted_printable_line() {
        assert_eq!(comment_string("a 'b'\nc"), " 'a `b`?c'\n");
        assert_eq!(comment_string(&"x".repeat(200)).len(), 78 + 4);
    }
}
