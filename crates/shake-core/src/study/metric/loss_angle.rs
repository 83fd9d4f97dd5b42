//! `loss_angle_peak_hz:<mount>`: the frequency (Hz) of the peak of a
//! lumped hydraulic mount's loss angle `atan2(Im K*, Re K*)` in the study's
//! band, its axial dynamic stiffness `K*(w)` in closed form (body held).
//! No solve of the model: the grid maximum in the band refined by the one
//! peak refinement.
//!
//! Gradient: the implicit function theorem on `delta'(w) = 0` with the
//! closed-form jets of `K*` (`hydraulic_jet`); zero at the band's edge.

use super::{MetricKind, NameContext, Solves};
use crate::analysis::peak::PeakGrid;
use crate::element::hydraulic_mount::axial_dynamic_stiffness;
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::study::evaluate::DesignContext;
use crate::study::param::Target;
use crate::study::sensitivity::GradientContext;
use num_complex::Complex64;
use std::f64::consts::TAU;

pub(crate) const GRAMMAR: &str = "loss_angle_peak_hz:<mount>";

const ZERO: Complex64 = Complex64::new(0.0, 0.0);
const J: Complex64 = Complex64::new(0.0, 1.0);

/// The loss-angle peak of a lumped hydraulic mount.
#[derive(Debug, Clone, PartialEq)]
pub struct LossAngleMetric {
    /// Mount index.
    pub mount: usize,
}

impl LossAngleMetric {
    pub(crate) fn parse(rest: &str, cx: &NameContext<'_>) -> Result<Self, ArgumentError> {
        let model = cx.model;
        let lumped: Vec<&str> = model
            .hydraulic_mounts()
            .map(|(_, m, _)| m.name.as_str())
            .collect();
        model
            .hydraulic_mounts()
            .find(|(_, m, _)| m.name == rest)
            .map(|(mount, _, _)| Self { mount })
            .ok_or_else(|| {
                cx.bad(format!(
                    "no lumped hydraulic mount named `{rest}`; the model's: {}",
                    if lumped.is_empty() {
                        "none".to_string()
                    } else {
                        lumped.join(", ")
                    }
                ))
            })
    }
}

impl MetricKind for LossAngleMetric {
    fn name(&self, model: &Model) -> String {
        format!(
            "loss_angle_peak_hz:{}",
            model
                .mounts()
                .get(self.mount)
                .map_or_else(|| format!("#{}", self.mount), |m| m.name.clone())
        )
    }

    fn unit(&self, _model: &Model) -> String {
        "Hz".into()
    }

    fn solves(&self) -> Solves {
        Solves::Nothing
    }

    fn uses_band(&self) -> bool {
        true
    }

    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error> {
        let study = cx.study;
        loss_angle_peak_hz(
            cx.design.model(study)?,
            self.mount,
            study.frequency_hz(),
            study.band(),
        )
    }

    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error> {
        let (lo, hi) = cx.study.band();
        let f = loss_angle_peak_hz(cx.model, self.mount, cx.study.frequency_hz(), (lo, hi))?;
        let edge = 1e-6 * (hi - lo);
        Ok(if f - lo <= edge || hi - f <= edge {
            // The largest angle sits at the band's edge, which no parameter moves.
            vec![0.0; cx.targets.len()]
        } else {
            cx.targets
                .iter()
                .map(|&t| loss_angle_peak_derivative(cx.model, self.mount, t, f))
                .collect()
        })
    }
}

/// The loss angle of a lumped hydraulic mount's axial dynamic stiffness
/// (body held fixed), degrees: `atan2(Im K*, Re K*)`.
fn loss_angle_deg(
    mount: &crate::model::Mount,
    h: &crate::model::Hydraulic,
    frequency_hz: f64,
) -> Result<f64, Error> {
    let k = axial_dynamic_stiffness(mount, h, TAU * frequency_hz);
    if !(k.re.is_finite() && k.im.is_finite()) {
        return Err(ArgumentError::new(
            "metrics",
            format!(
                "the dynamic stiffness of mount `{}` is not finite at {} Hz",
                mount.name,
                crate::error::Hz(frequency_hz)
            ),
        )
        .into());
    }
    Ok(k.im.atan2(k.re).to_degrees())
}

/// The frequency of the loss-angle peak of lumped hydraulic mount `mount`,
/// Hz: the grid maximum in the band refined by the one peak refinement.
fn loss_angle_peak_hz(
    model: &Model,
    mount: usize,
    frequency_hz: &[f64],
    band: (f64, f64),
) -> Result<f64, Error> {
    let m = &model.mounts()[mount];
    let h = m
        .hydraulic
        .as_ref()
        .expect("a loss-angle metric is parsed for a lumped hydraulic mount");
    let grid = PeakGrid::new(frequency_hz, band)?;
    let (first, end) = grid.band_indices();
    let mut angle = vec![0.0; frequency_hz.len()];
    for i in first..end {
        angle[i] = loss_angle_deg(m, h, frequency_hz[i])?;
    }
    Ok(grid
        .refine(|i| angle[i], |f| loss_angle_deg(m, h, f))?
        .frequency_hz)
}

/// `K*`, `dK*/dw`, `d^2K*/dw^2`, `dK*/dp` and `d^2K*/(dw dp)` of the lumped
/// hydraulic mount `i`'s axial dynamic stiffness at `omega` (rad/s):
/// `K* = k_w (1 + j eta) + j w c_w + k1 - (k1 a)^2 g`, `g = 1 / den`,
/// `den = kappa - w^2 m_i + j w b_i`, so `g' = -g^2 den'`, `g'' = 2 g^3 den'^2 - g^2 den''`
/// (`den' = -2 w m_i + j b_i`, `den'' = -2 m_i`), and by the parameter
/// `dg = -g^2 dden`, `dg' = -2 g dg den' - g^2 dden'`.
fn hydraulic_jet(model: &Model, i: usize, target: Target, omega: f64) -> [Complex64; 5] {
    let m = &model.mounts()[i];
    let h = m.hydraulic.as_ref().expect("a lumped hydraulic mount");
    let w = omega;
    let (a, k1, k2) = (h.area_ratio(), h.k1(), h.k2());
    let (mi, bi) = (h.track_mass, h.track_damping);
    let kappa = (k1 + k2) * a * a;
    let den = Complex64::new(kappa - w * w * mi, w * bi);
    let den1 = Complex64::new(-2.0 * w * mi, bi);
    let den2 = Complex64::new(-2.0 * mi, 0.0);
    let g = den.inv();
    let g1 = -g * g * den1;
    let g2 = 2.0 * g * g * g * den1 * den1 - g * g * den2;
    let k1a = k1 * a;
    let loss = m.complex_stiffness[2]
        .as_ref()
        .map_or(ZERO, |k| k.beyond_static(w / TAU));
    let k = Complex64::new(m.stiffness[2] + k1, w * m.damping[2]) + loss - g * (k1a * k1a);
    let kw = J * m.damping[2] - g1 * (k1a * k1a);
    let kww = -g2 * (k1a * k1a);
    let (dk, dkw) = match target {
        Target::MountStiffness { mount, axis: 2 } if mount == i => {
            let unit = m.complex_stiffness[2]
                .as_ref()
                .and_then(|k| match k {
                    crate::model::ComplexStiffness::LossFactor { loss_factor, .. } => {
                        Some(Complex64::new(1.0, *loss_factor))
                    }
                    crate::model::ComplexStiffness::Table(_) => None,
                })
                .unwrap_or(Complex64::new(1.0, 0.0));
            (unit, ZERO)
        }
        Target::MountDamping { mount, axis: 2 } if mount == i => (J * w, J),
        Target::Hydraulic { mount, field } if mount == i => {
            let [da, dk1, dk2, dm, db] = crate::study::derivative::hydraulic_partials(h, field);
            let dk1a = dk1 * a + k1 * da;
            let dkappa = (dk1 + dk2) * a * a + 2.0 * (k1 + k2) * a * da;
            let dden = Complex64::new(dkappa - w * w * dm, w * db);
            let dden1 = Complex64::new(-2.0 * w * dm, db);
            let dg = -g * g * dden;
            let dg1 = -2.0 * g * dg * den1 - g * g * dden1;
            (
                Complex64::new(dk1, 0.0) - g * (2.0 * k1a * dk1a) - dg * (k1a * k1a),
                -g1 * (2.0 * k1a * dk1a) - dg1 * (k1a * k1a),
            )
        }
        _ => (ZERO, ZERO),
    };
    [k, kw, kww, dk, dkw]
}

/// `d f* / dp` of the loss-angle peak `f*` (Hz) of hydraulic mount `i`:
/// `delta = arg K*`, `delta' = Im(K'/K)`, `delta'' = Im(K''/K - (K'/K)^2)`,
/// `d delta'/dp = Im(dK'/K - K' dK / K^2)`, and at the peak (`delta' = 0`)
/// `dw*/dp = -(d delta'/dp) / delta''`.
fn loss_angle_peak_derivative(model: &Model, i: usize, target: Target, f: f64) -> f64 {
    let [k, kw, kww, dk, dkw] = hydraulic_jet(model, i, target, TAU * f);
    let r = kw / k;
    let d2 = (kww / k - r * r).im;
    let dp = (dkw / k - kw * dk / (k * k)).im;
    -dp / d2 / TAU
}
