//! The identifiable groups of the lumped hydraulic mount and its axial
//! dynamic stiffness in terms of them.
//!
//! Dividing numerator and denominator of the fluid term by `a^2`,
//!
//! ```text
//! K*(w) = k_w + j w c_w + k1 - k1^2 / (k1 + k2 - w^2 M + j w B),
//! M = m_i / a^2,   B = b_i / a^2,   a = A_i / A_p,
//! ```
//!
//! so `K*` depends on the areas only through the six groups `k_w, c_w, k1,
//! k2, M, B` ([`HemGroups`]): any piston and track areas with the same `M`
//! and `B` (and `C_1 = A_p^2 / k1`, `C_2 = A_p^2 / k2`) give the same `K*`.
//! Even the six are one too many. With `Omega = (k1 + k2) / M` and
//! `Delta = k1^2 / (k1 + k2)`,
//!
//! ```text
//! K*(w) = K_0 + Delta + j w c_w - Delta Omega / (Omega - w^2 + j w beta),
//! K_0 = k_w + k1 k2 / (k1 + k2),   beta = B / M,
//! ```
//!
//! so a measurement of `K*` determines five quantities ([`HemCharacteristic`]):
//! the static stiffness `K_0`, the fluid's stiffness step `Delta` (from
//! static to blocked fluid), `c_w`, the fluid resonance
//! `f_n = sqrt(Omega) / (2 pi)` and its damping ratio
//! `zeta = beta / (2 sqrt(Omega))`. Every `k1` in `(Delta, K_0 + Delta)`
//! with `k2 = k1^2 / Delta - k1`, `k_w = K_0 + Delta - k1`, `M = (k1 + k2) /
//! Omega`, `B = beta M` gives the same `K*`; one more fact splits them:
//! the chamber ratio `rho = k2 / k1 = C_1 / C_2` ([`HemCharacteristic::groups`]).
//!
//! **Rubber damping.** The main rubber's damping is viscous (`j w c_w`, the
//! paper's form) or hysteretic, a constant loss factor (`k_w (1 + j
//! eta_w)`, what filled rubbers show: [`RubberDamping`]). The hysteretic
//! form's loss stiffness `h_w = eta_w k_w` (N/m) is what `K*` determines:
//! `K* = K_0 + Delta + j h_w - Delta Omega / (Omega - w^2 + j w beta)`; the
//! split then gives `eta_w = h_w / k_w`, which depends on `rho`.
//! The stiffness itself is evaluated by the one function the solver uses,
//! [`crate::element::hydraulic_mount::axial_dynamic_stiffness`], on a mount
//! with `a = 1`.

use crate::element::hydraulic_mount::axial_dynamic_stiffness;
use crate::model::{ComplexStiffness, Hydraulic, Mount};
use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;

/// Number of groups of the lumped model.
pub const N_GROUPS: usize = 6;

/// Number of quantities a measurement of `K*` determines.
pub const N_IDENTIFIED: usize = 5;

/// How the main rubber damps: the form of its part of `K*`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RubberDamping {
    /// `k_w + j w c_w` (viscous: loss growing with frequency).
    #[default]
    Viscous,
    /// `k_w (1 + j eta_w)` (hysteretic: a constant loss factor).
    LossFactor,
}

impl RubberDamping {
    /// Names of the identified quantities of this form
    /// ([`HemCharacteristic::to_array`] order).
    pub fn identified_names(self) -> [&'static str; N_IDENTIFIED] {
        match self {
            Self::Viscous => IDENTIFIED_NAMES,
            Self::LossFactor => [
                "static_stiffness",
                "fluid_stiffness",
                "rubber_loss_stiffness",
                "fluid_frequency_hz",
                "fluid_damping_ratio",
            ],
        }
    }

    /// SI units of the identified quantities of this form.
    pub fn identified_units(self) -> [&'static str; N_IDENTIFIED] {
        match self {
            Self::Viscous => IDENTIFIED_UNITS,
            Self::LossFactor => ["N/m", "N/m", "N/m", "Hz", "1"],
        }
    }

    /// Names of the groups of this form ([`HemGroups::to_array`] order).
    pub fn group_names(self) -> [&'static str; N_GROUPS] {
        match self {
            Self::Viscous => GROUP_NAMES,
            Self::LossFactor => ["k_w", "eta_w", "k1", "k2", "m_i/a^2", "b_i/a^2"],
        }
    }

    /// SI units of the groups of this form.
    pub fn group_units(self) -> [&'static str; N_GROUPS] {
        match self {
            Self::Viscous => GROUP_UNITS,
            Self::LossFactor => ["N/m", "1", "N/m", "N/m", "kg", "N s/m"],
        }
    }
}

/// Names of the identified quantities, in [`HemCharacteristic::to_array`]
/// order, of the viscous form ([`RubberDamping::identified_names`]).
pub const IDENTIFIED_NAMES: [&str; N_IDENTIFIED] = [
    "static_stiffness",
    "fluid_stiffness",
    "c_w",
    "fluid_frequency_hz",
    "fluid_damping_ratio",
];

/// SI units of the identified quantities, in [`HemCharacteristic::to_array`] order.
pub const IDENTIFIED_UNITS: [&str; N_IDENTIFIED] = ["N/m", "N/m", "N s/m", "Hz", "1"];

/// Names of the groups, in [`HemGroups::to_array`] order (as in outputs).
pub const GROUP_NAMES: [&str; N_GROUPS] = ["k_w", "c_w", "k1", "k2", "m_i/a^2", "b_i/a^2"];

/// SI units of the groups, in [`HemGroups::to_array`] order.
pub const GROUP_UNITS: [&str; N_GROUPS] = ["N/m", "N s/m", "N/m", "N/m", "kg", "N s/m"];

/// The groups of a lumped hydraulic mount (all SI, all > 0 in a fit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemGroups {
    /// Axial stiffness of the main rubber `k_w`, N/m.
    pub k_w: f64,
    /// Axial damping of the main rubber `c_w`, N s/m (0 when hysteretic).
    pub c_w: f64,
    /// Loss factor of the main rubber `eta_w` (0 when viscous).
    pub eta_w: f64,
    /// Upper-chamber stiffness `k1 = A_p^2 / C_1`, N/m.
    pub k1: f64,
    /// Lower-chamber stiffness `k2 = A_p^2 / C_2`, N/m.
    pub k2: f64,
    /// Track fluid mass over the squared area ratio, `m_i / a^2`, kg.
    pub mass_per_a2: f64,
    /// Track damping over the squared area ratio, `b_i / a^2`, N s/m.
    pub damping_per_a2: f64,
}

impl HemGroups {
    /// The groups of a mount's axial characteristic (its `w` rates and fluid).
    pub fn of(mount: &Mount, h: &Hydraulic) -> Self {
        let a2 = h.area_ratio() * h.area_ratio();
        let eta_w = match &mount.complex_stiffness[2] {
            Some(ComplexStiffness::LossFactor { loss_factor, .. }) => *loss_factor,
            _ => 0.0,
        };
        Self {
            k_w: mount.stiffness[2],
            c_w: mount.damping[2],
            eta_w,
            k1: h.k1(),
            k2: h.k2(),
            mass_per_a2: h.track_mass / a2,
            damping_per_a2: h.track_damping / a2,
        }
    }

    /// The form of the rubber's damping: hysteretic when it has a loss
    /// factor and no viscous damping.
    pub fn rubber(&self) -> RubberDamping {
        if self.eta_w > 0.0 && self.c_w == 0.0 {
            RubberDamping::LossFactor
        } else {
            RubberDamping::Viscous
        }
    }

    /// `[k_w, c_w or eta_w (as `rubber`), k1, k2, m_i/a^2, b_i/a^2]`.
    pub fn to_array(&self) -> [f64; N_GROUPS] {
        [
            self.k_w,
            match self.rubber() {
                RubberDamping::Viscous => self.c_w,
                RubberDamping::LossFactor => self.eta_w,
            },
            self.k1,
            self.k2,
            self.mass_per_a2,
            self.damping_per_a2,
        ]
    }

    /// From `[k_w, c_w, k1, k2, m_i/a^2, b_i/a^2]` (viscous).
    pub fn from_array(p: [f64; N_GROUPS]) -> Self {
        Self {
            k_w: p[0],
            c_w: p[1],
            eta_w: 0.0,
            k1: p[2],
            k2: p[3],
            mass_per_a2: p[4],
            damping_per_a2: p[5],
        }
    }

    /// The fluid part for given piston and track areas (m^2):
    /// `C_1 = A_p^2 / k1`, `C_2 = A_p^2 / k2`, `m_i = M a^2`, `b_i = B a^2`.
    pub fn hydraulic(&self, piston_area: f64, track_area: f64) -> Hydraulic {
        let a = track_area / piston_area;
        Hydraulic {
            piston_area,
            track_area,
            track_mass: self.mass_per_a2 * a * a,
            track_damping: self.damping_per_a2 * a * a,
            upper_compliance: piston_area * piston_area / self.k1,
            lower_compliance: piston_area * piston_area / self.k2,
        }
    }

    /// Axial dynamic stiffness `K*(w)`, N/m, at angular frequency `omega`
    /// (rad/s), body held fixed: the solver's own function on a mount with
    /// unit areas (`a = 1`, `m_i = M`, `b_i = B`).
    pub fn dynamic_stiffness(&self, omega: f64) -> Complex64 {
        let mount = Mount {
            name: String::new(),
            position: Vector3::zeros(),
            axes: Matrix3::identity(),
            stiffness: [0.0, 0.0, self.k_w],
            damping: [0.0, 0.0, self.c_w],
            hydraulic: None,
            complex_stiffness: [
                None,
                None,
                (self.eta_w > 0.0).then_some(ComplexStiffness::LossFactor {
                    stiffness: self.k_w,
                    loss_factor: self.eta_w,
                }),
            ],
            measured_hydraulic: false,
            rotational: None,
            static_curves: [None, None, None],
            data_range_hz: None,
        };
        axial_dynamic_stiffness(&mount, &self.hydraulic(1.0, 1.0), omega)
    }

    /// `K*(0) = k_w + k1 k2 / (k1 + k2)`, N/m.
    pub fn static_stiffness(&self) -> f64 {
        self.k_w + self.k1 * self.k2 / (self.k1 + self.k2)
    }

    /// Natural frequency of the fluid column with the structure held,
    /// `sqrt((k1 + k2) / M) / (2 pi)`, Hz.
    pub fn fluid_frequency_hz(&self) -> f64 {
        ((self.k1 + self.k2) / self.mass_per_a2).sqrt() / std::f64::consts::TAU
    }
}

/// What a measurement of `K*` determines (see the module docs); all > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemCharacteristic {
    /// `K_0 = K*(0) = k_w + k1 k2 / (k1 + k2)`, N/m.
    pub static_stiffness: f64,
    /// `Delta = k1^2 / (k1 + k2)`, N/m: blocked-fluid minus static stiffness.
    pub fluid_stiffness: f64,
    /// `c_w`, N s/m (viscous form; 0 otherwise).
    pub c_w: f64,
    /// `h_w = eta_w k_w`, N/m: the rubber's loss stiffness (hysteretic form;
    /// 0 otherwise).
    pub rubber_loss_stiffness: f64,
    /// `f_n = sqrt((k1 + k2) / M) / (2 pi)`, Hz.
    pub fluid_frequency_hz: f64,
    /// `zeta = B / (2 sqrt((k1 + k2) M))`.
    pub fluid_damping_ratio: f64,
    /// Which of `c_w` and `h_w` the rubber has.
    pub rubber: RubberDamping,
}

impl HemCharacteristic {
    /// The characteristic of `g`.
    pub fn of(g: &HemGroups) -> Self {
        let s = g.k1 + g.k2;
        Self {
            static_stiffness: g.static_stiffness(),
            fluid_stiffness: g.k1 * g.k1 / s,
            c_w: g.c_w,
            rubber_loss_stiffness: g.eta_w * g.k_w,
            fluid_frequency_hz: g.fluid_frequency_hz(),
            fluid_damping_ratio: g.damping_per_a2 / (2.0 * (s * g.mass_per_a2).sqrt()),
            rubber: g.rubber(),
        }
    }

    /// `[K_0, Delta, c_w or h_w (as `rubber`), f_n, zeta]`.
    pub fn to_array(&self) -> [f64; N_IDENTIFIED] {
        [
            self.static_stiffness,
            self.fluid_stiffness,
            self.rubber_damping(),
            self.fluid_frequency_hz,
            self.fluid_damping_ratio,
        ]
    }

    /// `c_w` (viscous) or `h_w` (hysteretic): the third identified quantity.
    pub fn rubber_damping(&self) -> f64 {
        match self.rubber {
            RubberDamping::Viscous => self.c_w,
            RubberDamping::LossFactor => self.rubber_loss_stiffness,
        }
    }

    /// From `[K_0, Delta, c_w, f_n, zeta]` (viscous).
    pub fn from_array(p: [f64; N_IDENTIFIED]) -> Self {
        Self::from_array_as(p, RubberDamping::Viscous)
    }

    /// From `[K_0, Delta, c_w or h_w, f_n, zeta]` of the form `rubber`.
    pub fn from_array_as(p: [f64; N_IDENTIFIED], rubber: RubberDamping) -> Self {
        let (c_w, h_w) = match rubber {
            RubberDamping::Viscous => (p[2], 0.0),
            RubberDamping::LossFactor => (0.0, p[2]),
        };
        Self {
            static_stiffness: p[0],
            fluid_stiffness: p[1],
            c_w,
            rubber_loss_stiffness: h_w,
            fluid_frequency_hz: p[3],
            fluid_damping_ratio: p[4],
            rubber,
        }
    }

    /// The groups for chamber ratio `rho = k2 / k1`: `k1 = Delta (1 + rho)`,
    /// `k2 = rho k1`, `k_w = K_0 - rho Delta`, `M = (k1 + k2) / Omega`,
    /// `B = 2 zeta sqrt(Omega) M`. `k_w` is positive only for
    /// `rho < K_0 / Delta`.
    pub fn groups(&self, rho: f64) -> HemGroups {
        let k1 = self.fluid_stiffness * (1.0 + rho);
        let k2 = rho * k1;
        let wn = std::f64::consts::TAU * self.fluid_frequency_hz;
        let mass = (k1 + k2) / (wn * wn);
        let k_w = self.static_stiffness - rho * self.fluid_stiffness;
        HemGroups {
            k_w,
            c_w: self.c_w,
            eta_w: self.rubber_loss_stiffness / k_w,
            k1,
            k2,
            mass_per_a2: mass,
            damping_per_a2: 2.0 * self.fluid_damping_ratio * wn * mass,
        }
    }

    /// `K*(w)`, N/m, at `omega` (rad/s): [`HemGroups::dynamic_stiffness`] of
    /// a split with a positive `k_w` (`rho = K_0 / (2 Delta)`; every split
    /// gives the same `K*`).
    pub fn dynamic_stiffness(&self, omega: f64) -> Complex64 {
        self.groups(0.5 * self.static_stiffness / self.fluid_stiffness)
            .dynamic_stiffness(omega)
    }

    /// `dK*/d(ln q)` for each quantity `q` (N/m), at `omega` (rad/s). With
    /// `E = Omega - w^2 + j w beta`: `dK/dK_0 = 1`, `dK/dDelta = 1 - Omega/E`,
    /// `dK/dc_w = j w` (or `dK/dh_w = j`), `dK/d(ln f_n) = 2 Omega (-Delta/E + Delta Omega (1 +
    /// j w beta / (2 Omega)) / E^2)`, `dK/dzeta = Delta Omega j w 2 sqrt(Omega) / E^2`.
    pub fn log_gradient(&self, omega: f64) -> [Complex64; N_IDENTIFIED] {
        let wn = std::f64::consts::TAU * self.fluid_frequency_hz;
        let big = wn * wn;
        let beta = 2.0 * self.fluid_damping_ratio * wn;
        let delta = self.fluid_stiffness;
        let e = Complex64::new(big - omega * omega, omega * beta);
        let jw = Complex64::new(0.0, omega);
        let one = Complex64::new(1.0, 0.0);
        let d_big = -delta / e + (one + jw * (beta / (2.0 * big))) * (delta * big) / (e * e);
        let d_zeta = jw * (2.0 * wn * delta * big) / (e * e);
        [
            one * self.static_stiffness,
            (one - big / e) * delta,
            match self.rubber {
                RubberDamping::Viscous => jw * self.c_w,
                RubberDamping::LossFactor => Complex64::new(0.0, self.rubber_loss_stiffness),
            },
            d_big * (2.0 * big),
            d_zeta * self.fluid_damping_ratio,
        ]
    }

    /// `d(group)/d(ln q)` at chamber ratio `rho`: row `i` a group
    /// ([`HemGroups::to_array`] order), column `j` a quantity (this type's
    /// order), for propagating the covariance of the fit to the groups.
    pub fn groups_log_jacobian(&self, rho: f64) -> [[f64; N_IDENTIFIED]; N_GROUPS] {
        let g = self.groups(rho);
        let (ks, delta) = (self.static_stiffness, self.fluid_stiffness);
        // eta_w = h_w / k_w, k_w = K_0 - rho Delta.
        let rubber = match self.rubber {
            RubberDamping::Viscous => [0.0, 0.0, g.c_w, 0.0, 0.0],
            RubberDamping::LossFactor => {
                let e = g.eta_w;
                [-e * ks / g.k_w, e * rho * delta / g.k_w, e, 0.0, 0.0]
            }
        };
        [
            [ks, -rho * delta, 0.0, 0.0, 0.0],
            rubber,
            [0.0, g.k1, 0.0, 0.0, 0.0],
            [0.0, g.k2, 0.0, 0.0, 0.0],
            [0.0, g.mass_per_a2, 0.0, -2.0 * g.mass_per_a2, 0.0],
            [
                0.0,
                g.damping_per_a2,
                0.0,
                -g.damping_per_a2,
                g.damping_per_a2,
            ],
        ]
    }
}
