//! Features of measured `K*(f)` and the starting values they give.
//!
//! The lumped mount's storage stiffness rises from the static value `K_0` to
//! the blocked-fluid value `K_0 + Delta`; between them lies the fluid
//! resonance `f_n`, near which the loss angle peaks. At `f_n` the fluid term
//! is `j Delta w_n / beta`, so `tan(phi_max) ~ Delta / (2 zeta (K_0 + Delta))`.
//! `K_0` and `K_0 + Delta` are read as the storage stiffness at the first and
//! last points. Starting values are formed for `f_n` at and somewhat above
//! the loss-angle peak (the peak lies below the fluid resonance when the
//! track is well damped) and for `zeta` around its estimate; the fit runs
//! from each and keeps the best.

use super::data::MeasuredStiffness;
use super::groups::{HemCharacteristic, RubberDamping};
use crate::error::{ArgumentError, Hz};
use std::f64::consts::TAU;

/// Fewest points a fit takes (six groups, two residuals per point).
pub const MIN_POINTS: usize = 10;

/// The loss angle must fall by this share of its maximum on both sides of
/// the peak, within the data, for the peak to count as inside the data.
pub const PEAK_DROP: f64 = 0.1;

/// What the starting values are made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// Storage stiffness at the lowest frequency, N/m.
    pub low_storage_n_per_m: f64,
    /// Storage stiffness at the highest frequency, N/m.
    pub high_storage_n_per_m: f64,
    /// Frequency of the largest loss angle, Hz.
    pub peak_hz: f64,
    /// The largest loss angle, deg.
    pub peak_deg: f64,
}

/// Finds the features, or says why the data cannot support the lumped model.
pub fn features(data: &MeasuredStiffness) -> Result<Features, ArgumentError> {
    let n = data.frequency_hz.len();
    let f = &data.frequency_hz;
    if n < MIN_POINTS {
        return Err(ArgumentError::new(
            "frequency_hz",
            format!(
                "has {n} points; fitting the six groups of the lumped hydraulic mount needs at \
                 least {MIN_POINTS}, spread across its loss-angle peak"
            ),
        ));
    }
    let phi = data.loss_angle_deg();
    let (ip, &peak) = phi
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("n >= MIN_POINTS");
    let range = format!("{}..{} Hz", Hz(f[0]), Hz(f[n - 1]));
    let drop = PEAK_DROP * peak;
    if ip == 0 || ip == n - 1 || phi[0] > peak - drop || phi[n - 1] > peak - drop {
        // Say what the data do: no maximum inside, or one that does not
        // fall far enough towards an end of the range.
        let where_ = if ip == 0 {
            "falls from the lowest frequency".to_string()
        } else if ip == n - 1 {
            "rises towards the highest frequency".to_string()
        } else {
            let side = if phi[0] > peak - drop {
                "lowest"
            } else {
                "highest"
            };
            format!("has its maximum inside the range but does not fall off towards the {side} frequency")
        };
        return Err(ArgumentError::new(
            "stiffness",
            format!(
                "no loss-angle peak inside the data's range {range}: the loss angle {where_} \
                 (largest {:.3} deg at {} Hz; a peak must fall by {:.0} % on both sides), so \
                 the fluid resonance of the lumped hydraulic mount cannot be located; measure \
                 across the peak",
                peak,
                Hz(f[ip]),
                PEAK_DROP * 100.0
            ),
        ));
    }
    let k = &data.stiffness;
    let (low, high) = (k[0].re, k[n - 1].re);
    if high <= low {
        return Err(ArgumentError::new(
            "stiffness",
            format!(
                "the storage stiffness does not rise across the data's range {range} \
                 ({} N/m at the lowest frequency, {} N/m at the highest), as the lumped \
                 hydraulic mount's does from static to blocked fluid",
                Hz(low),
                Hz(high)
            ),
        ));
    }
    Ok(Features {
        low_storage_n_per_m: low,
        high_storage_n_per_m: high,
        peak_hz: f[ip],
        peak_deg: peak,
    })
}

/// Starting values from the features: `K_0` and `Delta` from the storage
/// stiffness at the ends, `f_n` at and above the loss-angle peak, `zeta`
/// from the peak's height, the rubber's damping (`c_w`, or `h_w` for a
/// loss factor) from the loss stiffness the fluid leaves at the last point
/// (see the module docs).
pub fn starting_values(
    data: &MeasuredStiffness,
    ft: &Features,
    rubber: RubberDamping,
) -> Vec<HemCharacteristic> {
    let k0 = ft.low_storage_n_per_m;
    let delta = ft.high_storage_n_per_m - k0;
    let tan_peak = ft.peak_deg.to_radians().tan().max(1e-6);
    let zeta = delta / (2.0 * (k0 + delta) * tan_peak);
    let last = data.frequency_hz.len() - 1;
    let (w_last, k_last) = (TAU * data.frequency_hz[last], data.stiffness[last]);
    let mut out = Vec::new();
    for shift in [1.0, 1.15, 1.3, 1.6] {
        for zeta_factor in [0.5, 1.0, 2.0] {
            // The fluid's own loss at the last point, with a negligible rubber.
            let tiny = match rubber {
                RubberDamping::Viscous => 1e-9 * k0 / w_last,
                RubberDamping::LossFactor => 1e-9 * k0,
            };
            let p = [k0, delta, tiny, ft.peak_hz * shift, zeta * zeta_factor];
            let q = HemCharacteristic::from_array_as(p, rubber);
            let rest = (k_last.im - q.dynamic_stiffness(w_last).im)
                .max(0.01 * k_last.im)
                .max(1e-9 * k0);
            let loss = match rubber {
                RubberDamping::Viscous => rest / w_last,
                RubberDamping::LossFactor => rest,
            };
            out.push(HemCharacteristic::from_array_as(
                [p[0], p[1], loss, p[3], p[4]],
                rubber,
            ));
        }
    }
    out
}
