//! The units a model file is written in: `units: {length, mass, force}`,
//! each optional (default m, kg, N; the second is always the unit of time).
//! Every other quantity's unit is derived from these three, as a
//! [`Dimension`]: stiffness force/length, damping force s/length, inertia
//! mass length^2, hydraulic compliance length^5/force, and so on. All units
//! are powers of ten of SI, so a value converts by one correctly rounded
//! multiplication or division by `10^n` (relative error at most 1.1e-16):
//! `1.5 mm` becomes the double nearest 0.0015 m, `110 N/mm` exactly 110000 N/m.

use serde::{Deserialize, Serialize};

/// `units.length`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LengthUnit {
    /// Metre (default).
    #[default]
    #[serde(rename = "m")]
    Metre,
    /// Centimetre, 1e-2 m.
    #[serde(rename = "cm")]
    Centimetre,
    /// Millimetre, 1e-3 m.
    #[serde(rename = "mm")]
    Millimetre,
}

/// `units.mass`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MassUnit {
    /// Kilogram (default).
    #[default]
    #[serde(rename = "kg")]
    Kilogram,
    /// Tonne, 1e3 kg.
    #[serde(rename = "t")]
    Tonne,
    /// Gram, 1e-3 kg.
    #[serde(rename = "g")]
    Gram,
}

/// `units.force`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ForceUnit {
    /// Newton (default).
    #[default]
    #[serde(rename = "N")]
    Newton,
    /// Kilonewton, 1e3 N.
    #[serde(rename = "kN")]
    Kilonewton,
}

impl LengthUnit {
    fn decade(self) -> i32 {
        match self {
            Self::Metre => 0,
            Self::Centimetre => -2,
            Self::Millimetre => -3,
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            Self::Metre => "m",
            Self::Centimetre => "cm",
            Self::Millimetre => "mm",
        }
    }
}

impl MassUnit {
    fn decade(self) -> i32 {
        match self {
            Self::Kilogram => 0,
            Self::Tonne => 3,
            Self::Gram => -3,
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            Self::Kilogram => "kg",
            Self::Tonne => "t",
            Self::Gram => "g",
        }
    }
}

impl ForceUnit {
    fn decade(self) -> i32 {
        match self {
            Self::Newton => 0,
            Self::Kilonewton => 3,
        }
    }
    fn symbol(self) -> &'static str {
        match self {
            Self::Newton => "N",
            Self::Kilonewton => "kN",
        }
    }
}

/// `units`: the file's base units; a key left out is SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitsFile {
    /// Unit of every length (and of areas, volumes, ... through their dimension).
    #[serde(default)]
    pub length: LengthUnit,
    /// Unit of every mass.
    #[serde(default)]
    pub mass: MassUnit,
    /// Unit of every force.
    #[serde(default)]
    pub force: ForceUnit,
}

/// A physical dimension as exponents of the file's base units (length,
/// mass, force) and of the second, e.g. stiffness `force^1 length^-1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    /// Exponent of length.
    pub length: i8,
    /// Exponent of mass.
    pub mass: i8,
    /// Exponent of force.
    pub force: i8,
    /// Exponent of time (the second; never scaled, only shown).
    pub time: i8,
}

impl Dimension {
    const fn new(length: i8, mass: i8, force: i8, time: i8) -> Self {
        Self {
            length,
            mass,
            force,
            time,
        }
    }
    /// A pure number (direction cosines, angles, ratios).
    pub const NONE: Self = Self::new(0, 0, 0, 0);
    /// m.
    pub const LENGTH: Self = Self::new(1, 0, 0, 0);
    /// m^2.
    pub const AREA: Self = Self::new(2, 0, 0, 0);
    /// kg.
    pub const MASS: Self = Self::new(0, 1, 0, 0);
    /// kg m^2.
    pub const INERTIA: Self = Self::new(2, 1, 0, 0);
    /// N.
    pub const FORCE: Self = Self::new(0, 0, 1, 0);
    /// N m.
    pub const TORQUE: Self = Self::new(1, 0, 1, 0);
    /// N/m.
    pub const STIFFNESS: Self = Self::new(-1, 0, 1, 0);
    /// N s/m.
    pub const DAMPING: Self = Self::new(-1, 0, 1, 1);
    /// N m/rad.
    pub const ROTATIONAL_STIFFNESS: Self = Self::new(1, 0, 1, 0);
    /// N m s/rad.
    pub const ROTATIONAL_DAMPING: Self = Self::new(1, 0, 1, 1);
    /// m^5/N (hydraulic chamber compliance).
    pub const COMPLIANCE: Self = Self::new(5, 0, -1, 0);
    /// Hz (never scaled).
    pub const FREQUENCY: Self = Self::new(0, 0, 0, -1);
    /// m/s^2.
    pub const ACCELERATION: Self = Self::new(1, 0, 0, -2);
}

impl UnitsFile {
    /// Whether every base unit is SI (nothing to convert).
    pub fn is_si(&self) -> bool {
        *self == Self::default()
    }

    /// The power of ten that turns a value of dimension `d` in these units into SI.
    pub fn decade(&self, d: Dimension) -> i32 {
        i32::from(d.length) * self.length.decade()
            + i32::from(d.mass) * self.mass.decade()
            + i32::from(d.force) * self.force.decade()
    }

    /// `value` of dimension `d`, in SI: one correctly rounded operation.
    pub fn to_si(&self, d: Dimension, value: f64) -> f64 {
        scale(value, self.decade(d))
    }

    /// `value` in SI, of dimension `d`, in these units (the inverse of [`UnitsFile::to_si`]).
    pub fn from_si(&self, d: Dimension, value: f64) -> f64 {
        scale(value, -self.decade(d))
    }

    /// The symbol of dimension `d` in these units, e.g. `N/mm`, `kg mm^2`,
    /// `N s/mm`, `mm^5/N`; empty for a pure number.
    pub fn symbol(&self, d: Dimension) -> String {
        let parts = [
            (self.force.symbol(), d.force),
            (self.mass.symbol(), d.mass),
            (self.length.symbol(), d.length),
            ("s", d.time),
        ];
        let term = |s: &str, e: i8| {
            if e == 1 {
                s.to_string()
            } else {
                format!("{s}^{e}")
            }
        };
        let up: Vec<String> = parts
            .iter()
            .filter(|p| p.1 > 0)
            .map(|p| term(p.0, p.1))
            .collect();
        let down: Vec<String> = parts
            .iter()
            .filter(|p| p.1 < 0)
            .map(|p| term(p.0, -p.1))
            .collect();
        match (up.is_empty(), down.is_empty()) {
            (_, true) => up.join(" "),
            (true, false) => format!("1/{}", down.join(" ")),
            (false, false) => format!("{}/{}", up.join(" "), down.join(" ")),
        }
    }
}

/// `value * 10^decade`, rounded once (`10^n` is exact for `n <= 22`; the
/// units give at most 15).
fn scale(value: f64, decade: i32) -> f64 {
    let p = 10f64.powi(decade.abs());
    if decade >= 0 {
        value * p
    } else {
        value / p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_and_their_symbols() {
        let u = UnitsFile {
            length: LengthUnit::Millimetre,
            mass: MassUnit::Kilogram,
            force: ForceUnit::Newton,
        };
        assert_eq!(u.symbol(Dimension::STIFFNESS), "N/mm");
        assert_eq!(u.symbol(Dimension::DAMPING), "N s/mm");
        assert_eq!(u.symbol(Dimension::INERTIA), "kg mm^2");
        assert_eq!(u.symbol(Dimension::COMPLIANCE), "mm^5/N");
        assert_eq!(u.symbol(Dimension::FREQUENCY), "1/s");
        assert_eq!(u.symbol(Dimension::NONE), "");
        assert_eq!(u.to_si(Dimension::STIFFNESS, 110.0), 110.0e3);
        assert_eq!(u.to_si(Dimension::INERTIA, 12.5e6), 12.5);
        assert_eq!(u.to_si(Dimension::AREA, 150.0), 1.5e-4);
        assert_eq!(u.to_si(Dimension::COMPLIANCE, 1.25e5), 1.25e-10);
        assert_eq!(u.to_si(Dimension::LENGTH, 1.5), 0.0015);
        let t = UnitsFile {
            length: LengthUnit::Centimetre,
            mass: MassUnit::Tonne,
            force: ForceUnit::Kilonewton,
        };
        assert_eq!(t.to_si(Dimension::MASS, 1.15), 1150.0);
        assert_eq!(t.to_si(Dimension::STIFFNESS, 1.25), 1.25e5);
        assert_eq!(t.from_si(Dimension::STIFFNESS, 1.25e5), 1.25);
        assert_eq!(t.symbol(Dimension::INERTIA), "t cm^2");
        assert!(!t.is_si() && UnitsFile::default().is_si());
    }
}
