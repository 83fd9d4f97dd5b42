//! Identifying a hydraulic engine mount from measured dynamic stiffness.
//!
//! The lumped model of a hydraulic mount (the repository's docs/theory.md, "Hydraulic engine
//! mount") has the axial dynamic stiffness, body held fixed,
//!
//! ```text
//! K*(w) = k_w + j w c_w + k1 - k1^2 / (k1 + k2 - w^2 M + j w B),
//! ```
//!
//! which depends on six groups only: `k_w`, `c_w`, `k1 = A_p^2 / C_1`,
//! `k2 = A_p^2 / C_2`, `M = m_i / a^2`, `B = b_i / a^2` ([`groups`]), and
//! through them on five quantities only ([`HemCharacteristic`]: static
//! stiffness `K_0`, fluid stiffness step `Delta`, `c_w`, fluid resonance
//! `f_n` and damping ratio `zeta`). Given measured `K*(f)` ([`data`]),
//! [`fit_hydraulic_mount`] finds the five by non-linear least squares on the
//! relative complex residuals, in log-parameters (so each stays positive),
//! from starting values read off the data's features ([`start`]): static and
//! high-frequency storage stiffness, frequency and height of the loss-angle
//! peak. It reports each one's standard uncertainty from the Jacobian at the
//! optimum (`cov = s^2 (J^T J)^-1`) and the RMS error in storage stiffness
//! (%) and loss angle (deg). The six groups follow for a chosen chamber ratio
//! `rho = k2 / k1 = C_1 / C_2` (the one fact `K*` cannot give), with the
//! uncertainty propagated at fixed `rho`, and the model-file fields for
//! chosen piston and track areas `A_p`, `A_i`: `C_1 = A_p^2 / k1`,
//! `C_2 = A_p^2 / k2`, `m_i = M a^2`, `b_i = B a^2` (the areas and `rho`
//! change how the groups are split, never `K*`).
//!
//! Data that cannot support the model are refused with the reason: fewer
//! than [`MIN_POINTS`] points, no loss-angle peak inside the data's range, a
//! storage stiffness that does not rise; a group the data do not determine
//! (relative uncertainty above [`MAX_RELATIVE_UNCERTAINTY`]) or a poor fit
//! gives a warning in [`MountFit::warnings`]. Formulas and units:
//! the repository's docs/fit-mount.md.

pub mod data;
pub mod groups;
mod least_squares;
mod snippet;
pub mod start;

pub use data::MeasuredStiffness;
pub use groups::{
    HemCharacteristic, HemGroups, RubberDamping, GROUP_NAMES, GROUP_UNITS, IDENTIFIED_NAMES,
    IDENTIFIED_UNITS, N_GROUPS, N_IDENTIFIED,
};
pub use start::{Features, MIN_POINTS};

use crate::error::{ArgumentError, Hz};
use crate::frequency::check_frequencies;
use crate::model::Hydraulic;
use crate::response::phase_deg;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Default equivalent piston area `A_p`, m^2 (that of the built-in `sedan-hem`).
pub const DEFAULT_PISTON_AREA_M2: f64 = 5.0e-3;
/// Default inertia-track area `A_i`, m^2 (that of the built-in `sedan-hem`).
pub const DEFAULT_TRACK_AREA_M2: f64 = 1.5e-4;

/// Default chamber ratio `rho = k2 / k1 = C_1 / C_2` (that of the built-in
/// `sedan-hem`: a lower bellows 40 times as compliant as the upper chamber).
pub const DEFAULT_CHAMBER_RATIO: f64 = 0.025;

/// A quantity whose relative standard uncertainty exceeds this is reported as
/// not determined by the data.
pub const MAX_RELATIVE_UNCERTAINTY: f64 = 0.5;

/// An RMS error in storage stiffness above this (%) is reported as a poor fit.
pub const POOR_FIT_STORAGE_PERCENT: f64 = 10.0;
/// An RMS error in loss angle above this (deg) is reported as a poor fit.
pub const POOR_FIT_LOSS_ANGLE_DEG: f64 = 5.0;

/// A runs test `z` below this (fewer sign changes of the residuals along
/// frequency than chance gives, one-sided p about 0.001) is reported as a
/// model form that does not fit.
pub const STRUCTURED_RUNS_Z: f64 = -3.0;

/// An RMS relative residual below this is an exact fit (data of the model
/// itself), whose residual structure is rounding and not reported.
pub const EXACT_FIT_RESIDUAL: f64 = 1e-6;

/// The chamber ratio and areas the fitted quantities are split with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// `rho = k2 / k1 = C_1 / C_2`, > 0 and < `K_0 / Delta` (so `k_w > 0`).
    pub chamber_ratio: f64,
    /// `A_p`, m^2, > 0.
    pub piston_area: f64,
    /// `A_i`, m^2, > 0.
    pub track_area: f64,
    /// The form of the main rubber's damping to fit (viscous, the paper's,
    /// by default).
    pub rubber: RubberDamping,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            chamber_ratio: DEFAULT_CHAMBER_RATIO,
            piston_area: DEFAULT_PISTON_AREA_M2,
            track_area: DEFAULT_TRACK_AREA_M2,
            rubber: RubberDamping::Viscous,
        }
    }
}

/// A fitted lumped hydraulic mount.
#[derive(Debug, Clone, PartialEq)]
pub struct MountFit {
    /// The fitted quantities (what the data determine).
    pub characteristic: HemCharacteristic,
    /// Standard uncertainty of each quantity, in its unit
    /// ([`IDENTIFIED_UNITS`], [`HemCharacteristic::to_array`] order);
    /// infinite when not determined.
    pub characteristic_uncertainty: [f64; N_IDENTIFIED],
    /// Relative standard uncertainty of each quantity (0.01 = 1 %).
    pub relative_uncertainty: [f64; N_IDENTIFIED],
    /// The chamber ratio the groups were split with.
    pub chamber_ratio: f64,
    /// The groups for [`MountFit::chamber_ratio`].
    pub groups: HemGroups,
    /// Standard uncertainty of each group at that fixed ratio, in its unit
    /// ([`GROUP_UNITS`], [`HemGroups::to_array`] order).
    pub uncertainty: [f64; N_GROUPS],
    /// The model-file fields of the fluid part for the chosen areas.
    pub hydraulic: Hydraulic,
    /// RMS over the points of `(Re K_fit - Re K) / Re K`, %.
    pub rms_storage_percent: f64,
    /// RMS over the points of the loss-angle error, deg.
    pub rms_loss_angle_deg: f64,
    /// The residuals' lag-1 autocorrelation `rho` (0 for noise; near 1 when
    /// the model form does not fit); the uncertainties include the factor
    /// `sqrt((1 + rho) / (1 - rho))` it gives.
    pub residual_correlation: f64,
    /// The runs test's `z` of the storage-side (real) and loss-side
    /// (imaginary) residuals along frequency; below [`STRUCTURED_RUNS_Z`]
    /// is a warning.
    pub residual_runs_z: [f64; 2],
    /// Why the result should be read with care (empty for a sound fit).
    pub warnings: Vec<String>,
    /// The features the starting values came from.
    pub features: Features,
    /// Residual evaluations of the optimiser, over all starts.
    pub evaluations: usize,
    /// The data fitted.
    pub data: MeasuredStiffness,
}

/// A main-rubber stiffness `k_w` below this fraction of `K_0` (a chamber
/// ratio near its bound) is warned about.
pub const SOFT_RUBBER_FRACTION: f64 = 1e-3;

/// Refuses areas (or a chamber ratio) that make a field of the snippet a
/// number no model file can hold (`track_mass: .inf` from a piston area of
/// 1e-300 m^2): every group and field must be finite, positive (the track
/// damping may be 0) and within the model's range
/// ([`crate::model::MAX_COEFFICIENT`] and its inverse).
fn check_representable(
    groups: &HemGroups,
    h: &crate::model::Hydraulic,
) -> Result<(), ArgumentError> {
    let max = crate::model::MAX_COEFFICIENT;
    let values = [
        ("k_w", groups.k_w),
        ("c_w", groups.c_w),
        ("eta_w", groups.eta_w),
        ("k1", groups.k1),
        ("k2", groups.k2),
    ]
    .into_iter()
    .chain(h.fields());
    for (name, v) in values {
        let zero_ok = matches!(name, "track_damping" | "c_w" | "eta_w") && v == 0.0;
        if !(zero_ok || (v.is_finite() && v >= 1.0 / max && v <= max)) {
            return Err(ArgumentError::new(
                "areas",
                format!(
                    "the piston area, track area and chamber ratio give {name} = {}, which no \
                     model can hold (finite, between {:e} and {max:e} in SI units): give the \
                     mount's real areas (about 1e-3 m^2 for the piston, 1e-4 m^2 for the track)",
                    Hz(v),
                    1.0 / max
                ),
            ));
        }
    }
    Ok(())
}

/// Fits the lumped hydraulic mount to `data` (see the module docs).
pub fn fit_hydraulic_mount(
    data: &MeasuredStiffness,
    options: FitOptions,
) -> Result<MountFit, ArgumentError> {
    for (name, v) in [
        ("piston_area", options.piston_area),
        ("track_area", options.track_area),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ArgumentError::new(
                name,
                format!("must be finite and > 0 m^2, got {}", Hz(v)),
            ));
        }
    }
    let rho = options.chamber_ratio;
    if !(rho.is_finite() && rho > 0.0) {
        return Err(ArgumentError::new(
            "chamber_ratio",
            format!("must be finite and > 0, got {}", Hz(rho)),
        ));
    }
    let features = start::features(data)?;
    let mut best: Option<least_squares::Solution> = None;
    let mut evaluations = 0;
    for s in start::starting_values(data, &features, options.rubber) {
        if let Some(sol) = least_squares::fit_from(data, &s) {
            evaluations += sol.evaluations;
            if best.as_ref().is_none_or(|b| sol.cost < b.cost) {
                best = Some(sol);
            }
        }
    }
    let best = best.ok_or_else(|| {
        ArgumentError::new(
            "stiffness",
            "the lumped hydraulic mount could not be fitted: the model could not be evaluated \
             from any starting value (are the data those of a hydraulic mount?)",
        )
    })?;
    let q = best.quantities;
    let rho_max = q.static_stiffness / q.fluid_stiffness;
    if rho >= rho_max {
        return Err(ArgumentError::new(
            "chamber_ratio",
            format!(
                "{} leaves the main rubber no stiffness (k_w = K_0 - rho Delta <= 0); with the \
                 fitted K_0 = {} N/m and Delta = {} N/m it must be below {:.6}",
                Hz(rho),
                Hz(q.static_stiffness),
                Hz(q.fluid_stiffness),
                rho_max
            ),
        ));
    }
    let qa = q.to_array();
    let cov = &best.covariance;
    let relative_uncertainty: [f64; N_IDENTIFIED] = std::array::from_fn(|i| cov[i][i].sqrt());
    let characteristic_uncertainty = std::array::from_fn(|i| qa[i] * relative_uncertainty[i]);
    let groups = q.groups(rho);
    // Delta method at fixed rho: var(g_i) = T_i cov T_i^T, T = dg/d(ln q).
    let t = q.groups_log_jacobian(rho);
    let uncertainty = std::array::from_fn(|i| {
        let mut v = 0.0;
        for a in 0..N_IDENTIFIED {
            for b in 0..N_IDENTIFIED {
                if t[i][a] != 0.0 && t[i][b] != 0.0 {
                    v += t[i][a] * cov[a][b] * t[i][b];
                }
            }
        }
        v.abs().sqrt()
    });
    let hydraulic = groups.hydraulic(options.piston_area, options.track_area);
    check_representable(&groups, &hydraulic)?;
    let (rms_storage_percent, rms_loss_angle_deg) = rms_errors(&groups, data);

    let mut warnings = Vec::new();
    if groups.k_w < SOFT_RUBBER_FRACTION * q.static_stiffness {
        warnings.push(format!(
            "the chamber ratio {} leaves the main rubber almost no stiffness (k_w = {} N/m, \
             {:.2e} of K_0 = {} N/m; at most {:.6} is possible): check the chamber ratio",
            Hz(rho),
            Hz(groups.k_w),
            groups.k_w / q.static_stiffness,
            Hz(q.static_stiffness),
            rho_max
        ));
    }
    if !best.converged {
        warnings.push(format!(
            "the optimiser stopped before its convergence test was met ({} evaluations)",
            best.evaluations
        ));
    }
    for (i, &rel) in relative_uncertainty.iter().enumerate() {
        if rel.is_nan() || rel > MAX_RELATIVE_UNCERTAINTY {
            let amount = if rel.is_finite() {
                format!("its relative uncertainty is {:.0} %", rel * 100.0)
            } else {
                "its uncertainty is unbounded (J^T J is singular)".to_string()
            };
            warnings.push(format!(
                "{} is not determined by the data: {amount}; the data do not support the \
                 full lumped model (more points or a wider frequency range around the \
                 loss-angle peak may)",
                q.rubber.identified_names()[i]
            ));
        }
    }
    let worst_z = best.runs_z[0].min(best.runs_z[1]);
    // Residuals at rounding level (data of the model itself) have a
    // structure of no consequence.
    let rms_relative = (best.cost / (2 * data.frequency_hz.len()) as f64).sqrt();
    if worst_z < STRUCTURED_RUNS_Z && rms_relative > EXACT_FIT_RESIDUAL {
        warnings.push(format!(
            "the residuals are structured along frequency (runs test z = {worst_z:.1}, lag-1 \
             correlation {:.2}): the lumped model's form does not fit the data (a rubber with a \
             loss factor, a second resonance?); the uncertainties are widened {:.1} times for \
             it, and the fitted mount is a curve fit, not the mount's physics",
            best.residual_correlation,
            ((1.0 + best.residual_correlation) / (1.0 - best.residual_correlation)).sqrt()
        ));
    }
    if rms_storage_percent > POOR_FIT_STORAGE_PERCENT
        || rms_loss_angle_deg > POOR_FIT_LOSS_ANGLE_DEG
    {
        warnings.push(format!(
            "the lumped model fits the data poorly (RMS error {rms_storage_percent:.2} % in \
             storage stiffness, {rms_loss_angle_deg:.2} deg in loss angle): the mount may not \
             behave as one inertia track between two chambers"
        ));
    }
    Ok(MountFit {
        characteristic: q,
        characteristic_uncertainty,
        relative_uncertainty,
        chamber_ratio: rho,
        groups,
        uncertainty,
        hydraulic,
        rms_storage_percent,
        rms_loss_angle_deg,
        residual_correlation: best.residual_correlation,
        residual_runs_z: best.runs_z,
        warnings,
        features,
        evaluations,
        data: data.clone(),
    })
}

/// RMS storage-stiffness error (%) and loss-angle error (deg) of `g` on `data`.
fn rms_errors(g: &HemGroups, data: &MeasuredStiffness) -> (f64, f64) {
    let n = data.frequency_hz.len() as f64;
    let (mut s, mut a) = (0.0, 0.0);
    for (&f, &k) in data.frequency_hz.iter().zip(&data.stiffness) {
        let m = g.dynamic_stiffness(TAU * f);
        s += ((m.re - k.re) / k.re).powi(2);
        a += (phase_deg(m) - phase_deg(k)).powi(2);
    }
    (100.0 * (s / n).sqrt(), (a / n).sqrt())
}

impl MountFit {
    /// Names of the identified quantities of this fit's rubber form
    /// ([`RubberDamping::identified_names`]).
    pub fn identified_names(&self) -> [&'static str; N_IDENTIFIED] {
        self.characteristic.rubber.identified_names()
    }

    /// Their SI units.
    pub fn identified_units(&self) -> [&'static str; N_IDENTIFIED] {
        self.characteristic.rubber.identified_units()
    }

    /// Names of the groups of this fit's rubber form.
    pub fn group_names(&self) -> [&'static str; N_GROUPS] {
        self.characteristic.rubber.group_names()
    }

    /// Their SI units.
    pub fn group_units(&self) -> [&'static str; N_GROUPS] {
        self.characteristic.rubber.group_units()
    }

    /// Columns of [`MountFit::rows`] (`fit.csv`, `to_pandas()`): per data
    /// point, measured and fitted storage stiffness (N/m) and loss angle (deg).
    pub const COLUMNS: [&'static str; 5] = [
        "frequency_hz",
        "storage_n_per_m",
        "loss_angle_deg",
        "fit_storage_n_per_m",
        "fit_loss_angle_deg",
    ];

    /// One row per data point, in [`MountFit::COLUMNS`] order.
    pub fn rows(&self) -> impl Iterator<Item = [f64; 5]> + '_ {
        self.data
            .frequency_hz
            .iter()
            .zip(&self.data.stiffness)
            .map(|(&f, &k)| {
                let m = self.groups.dynamic_stiffness(TAU * f);
                [f, k.re, phase_deg(k), m.re, phase_deg(m)]
            })
    }

    /// The fitted `K*` (N/m) at `frequency_hz` (checked like every grid).
    pub fn dynamic_stiffness(&self, frequency_hz: &[f64]) -> Result<Vec<Complex64>, ArgumentError> {
        check_frequencies(frequency_hz)?;
        Ok(frequency_hz
            .iter()
            .map(|f| self.groups.dynamic_stiffness(TAU * f))
            .collect())
    }

    /// A model-file snippet: a mount entry with the fitted axial rates and
    /// fluid part, its position and radial rates left as placeholders that
    /// are not numbers (the repository's docs/fit-mount.md). `source` names the data in its
    /// comment.
    pub fn to_yaml(&self, source: &str) -> String {
        snippet::mount_yaml(self, source)
    }
}
