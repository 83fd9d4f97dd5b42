//! Road roughness: the vertical profile a wheel line follows, as a spatial
//! displacement PSD (ISO 8608 classes, a power law, a table) or as a
//! measured profile (for the time domain).
//!
//! A spectral road is the one-sided spatial displacement PSD `Gd(n)`, m^3
//! (m^2 per cycle/m), of the wavenumber `n`, cycles/m:
//! - ISO 8608 class A..H and power law: `Gd(n) = Gd(n0) (n / n0)^-w` with
//!   `n0 = 0.1` cycles/m, defined on the band `0.011 <= n <= 2.83` cycles/m
//!   and zero outside it, unless [`Road::extrapolate`] extends the power law
//!   to every `n > 0`. The classes have `w = 2` and the class mean values
//!   of [`ISO8608_CLASSES`].
//! - Table: points `(n_k, Gd_k)`, interpolated linearly in `log n` against
//!   `log Gd` (a power law between neighbouring points, exact for a power
//!   law); zero outside `[n_first, n_last]` unless extrapolated (the end
//!   segments' power laws continued).
//!
//! `Gd(0) = 0` for every road: a profile is measured about its mean, and the
//! power law's singularity at `n = 0` is no displacement any response sees.
//! At speed `v` (m/s) the wheel sees the temporal PSD
//! `G(f) = Gd(f / v) / v`, m^2/Hz.

use crate::error::{ArgumentError, Hz};

/// ISO 8608 reference wavenumber `n0`, cycles/m.
pub const ISO8608_N0: f64 = 0.1;
/// ISO 8608 waviness `w` of the classes.
pub const ISO8608_WAVINESS: f64 = 2.0;
/// ISO 8608 band on which the classes are defined, cycles/m.
pub const ISO8608_BAND: (f64, f64) = (0.011, 2.83);
/// ISO 8608 classes and their mean `Gd(n0)`, m^3.
pub const ISO8608_CLASSES: [(&str, f64); 8] = [
    ("A", 16e-6),
    ("B", 64e-6),
    ("C", 256e-6),
    ("D", 1024e-6),
    ("E", 4096e-6),
    ("F", 16384e-6),
    ("G", 65536e-6),
    ("H", 262144e-6),
];
/// Largest accepted waviness `w` (road measurements lie near 1.5..3.5).
pub const MAX_WAVINESS: f64 = 10.0;
/// Largest accepted speed, m/s (well beyond any road vehicle; it keeps
/// `f / v` and `1 / v` far from overflow and underflow).
pub const MAX_SPEED_M_S: f64 = 1e3;

/// Speed in m/s from km/h: the one conversion.
pub fn speed_m_s_from_kmh(kmh: f64) -> f64 {
    kmh / 3.6
}

/// Checks a speed, m/s: finite, `> 0` and at most [`MAX_SPEED_M_S`].
pub fn check_speed(speed_m_s: f64) -> Result<(), ArgumentError> {
    if speed_m_s.is_finite() && speed_m_s > 0.0 && speed_m_s <= MAX_SPEED_M_S {
        Ok(())
    } else {
        Err(ArgumentError::new(
            "speed_m_s",
            format!(
                "{} m/s: the speed must be finite, > 0 and at most {} m/s",
                Hz(speed_m_s),
                Hz(MAX_SPEED_M_S)
            ),
        ))
    }
}

/// A measured road profile: heights of the left and right wheel lines at
/// increasing distances (uniformly sampled or not). Made only by
/// [`Road::profile`], so it is valid: at least two points, distance strictly
/// increasing, every value finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    distance_m: Vec<f64>,
    left_m: Vec<f64>,
    right_m: Vec<f64>,
}

impl Profile {
    /// Distance along the road, m, strictly increasing.
    pub fn distance_m(&self) -> &[f64] {
        &self.distance_m
    }
    /// Height of the left line (VCS y < 0), m.
    pub fn left_m(&self) -> &[f64] {
        &self.left_m
    }
    /// Height of the right line (VCS y > 0), m.
    pub fn right_m(&self) -> &[f64] {
        &self.right_m
    }

    /// Length of the profile, m (last distance minus first).
    pub fn length_m(&self) -> f64 {
        self.distance_m[self.distance_m.len() - 1] - self.distance_m[0]
    }

    /// Height of a line (`0` left, `1` right) at distance `d` (m), linear
    /// between the samples; `d` must lie inside the profile (clamped).
    pub fn height_m(&self, line: usize, d: f64) -> f64 {
        let z = if line == 0 {
            &self.left_m
        } else {
            &self.right_m
        };
        let x = &self.distance_m;
        let k = x.partition_point(|&v| v <= d).clamp(1, x.len() - 1);
        let t = ((d - x[k - 1]) / (x[k] - x[k - 1])).clamp(0.0, 1.0);
        z[k - 1] + t * (z[k] - z[k - 1])
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    PowerLaw {
        class: Option<&'static str>,
        gd_n0_m3: f64,
        waviness: f64,
    },
    Table {
        ln_n: Vec<f64>,
        ln_gd: Vec<f64>,
    },
    Profile(Profile),
}

/// A road: a spatial PSD (spectral road) or a measured profile. Made only
/// by the validating constructors, so every road is valid.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    kind: Kind,
    extrapolate: bool,
}

fn positive(argument: &str, v: f64) -> Result<f64, ArgumentError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ArgumentError::new(
            argument,
            format!("must be finite and > 0, got {}", Hz(v)),
        ))
    }
}

impl Road {
    /// ISO 8608 class `class` ("A".."H", either case): `Gd(n0)` of the
    /// class, `w = 2`, band 0.011..2.83 cycles/m.
    pub fn iso8608(class: &str) -> Result<Road, ArgumentError> {
        let found = ISO8608_CLASSES
            .iter()
            .find(|(c, _)| c.eq_ignore_ascii_case(class.trim()));
        match found {
            Some(&(c, gd)) => Ok(Road {
                kind: Kind::PowerLaw {
                    class: Some(c),
                    gd_n0_m3: gd,
                    waviness: ISO8608_WAVINESS,
                },
                extrapolate: false,
            }),
            None => Err(ArgumentError::new(
                "class",
                format!(
                    "unknown ISO 8608 road class `{}`; expected one of A, B, C, D, E, F, G, H",
                    crate::error::one_line(class)
                ),
            )),
        }
    }

    /// A power law `Gd(n) = gd_n0_m3 (n / n0)^-waviness`, `n0 = 0.1`
    /// cycles/m, on the ISO 8608 band. `gd_n0_m3 > 0` (m^3) and
    /// `0 < waviness <= MAX_WAVINESS`.
    pub fn power_law(gd_n0_m3: f64, waviness: f64) -> Result<Road, ArgumentError> {
        positive("gd_n0", gd_n0_m3)?;
        positive("waviness", waviness)?;
        if waviness > MAX_WAVINESS {
            return Err(ArgumentError::new(
                "waviness",
                format!("must be at most {MAX_WAVINESS}, got {}", Hz(waviness)),
            ));
        }
        Ok(Road {
            kind: Kind::PowerLaw {
                class: None,
                gd_n0_m3,
                waviness,
            },
            extrapolate: false,
        })
    }

    /// A table of `Gd` (m^3, > 0) at wavenumbers `n_cycles_per_m` (> 0,
    /// strictly increasing, at least two), interpolated log-log.
    pub fn table(n_cycles_per_m: &[f64], gd_m3: &[f64]) -> Result<Road, ArgumentError> {
        if n_cycles_per_m.len() < 2 {
            return Err(ArgumentError::new(
                "n",
                format!(
                    "a road table needs at least two points, got {}",
                    n_cycles_per_m.len()
                ),
            ));
        }
        if gd_m3.len() != n_cycles_per_m.len() {
            return Err(ArgumentError::new(
                "gd",
                format!(
                    "has {} values for {} wavenumbers",
                    gd_m3.len(),
                    n_cycles_per_m.len()
                ),
            ));
        }
        for (i, (&n, &g)) in n_cycles_per_m.iter().zip(gd_m3).enumerate() {
            positive(&format!("n[{i}]"), n)?;
            positive(&format!("gd[{i}]"), g)?;
            if i > 0 && n <= n_cycles_per_m[i - 1] {
                return Err(ArgumentError::new(
                    format!("n[{i}]"),
                    format!(
                        "must be strictly increasing: entry {i} ({} cycles/m) follows {} cycles/m",
                        Hz(n),
                        Hz(n_cycles_per_m[i - 1])
                    ),
                ));
            }
        }
        Ok(Road {
            kind: Kind::Table {
                ln_n: n_cycles_per_m.iter().map(|n| n.ln()).collect(),
                ln_gd: gd_m3.iter().map(|g| g.ln()).collect(),
            },
            extrapolate: false,
        })
    }

    /// A measured profile: at least two points, distances strictly
    /// increasing, every value finite, three equal lengths.
    pub fn profile(
        distance_m: &[f64],
        left_m: &[f64],
        right_m: &[f64],
    ) -> Result<Road, ArgumentError> {
        if distance_m.len() < 2 {
            return Err(ArgumentError::new(
                "distance",
                format!(
                    "a road profile needs at least two points, got {}",
                    distance_m.len()
                ),
            ));
        }
        for (name, v) in [("left", left_m), ("right", right_m)] {
            if v.len() != distance_m.len() {
                return Err(ArgumentError::new(
                    name,
                    format!("has {} values for {} distances", v.len(), distance_m.len()),
                ));
            }
        }
        for (name, v) in [
            ("distance", distance_m),
            ("left", left_m),
            ("right", right_m),
        ] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ArgumentError::new(
                    format!("{name}[{i}]"),
                    format!("entry {i} is {}: values must be finite", v[i]),
                ));
            }
        }
        if let Some(i) = (1..distance_m.len()).find(|&i| distance_m[i] <= distance_m[i - 1]) {
            return Err(ArgumentError::new(
                format!("distance[{i}]"),
                format!(
                    "must be strictly increasing: entry {i} ({} m) follows {} m",
                    Hz(distance_m[i]),
                    Hz(distance_m[i - 1])
                ),
            ));
        }
        Ok(Road {
            kind: Kind::Profile(Profile {
                distance_m: distance_m.to_vec(),
                left_m: left_m.to_vec(),
                right_m: right_m.to_vec(),
            }),
            extrapolate: false,
        })
    }

    /// This road with its PSD extended beyond its band (`true`: the power
    /// law, or the table's end segments, continued to every `n > 0`).
    pub fn extrapolate(mut self, on: bool) -> Road {
        self.extrapolate = on;
        self
    }

    /// Whether the PSD is extended beyond its band.
    pub fn extrapolates(&self) -> bool {
        self.extrapolate
    }

    /// The ISO 8608 class, for a class road.
    pub fn class(&self) -> Option<&'static str> {
        match self.kind {
            Kind::PowerLaw { class, .. } => class,
            _ => None,
        }
    }

    /// The measured profile, for a profile road.
    pub fn measured_profile(&self) -> Option<&Profile> {
        match &self.kind {
            Kind::Profile(p) => Some(p),
            _ => None,
        }
    }

    /// Whether the road is a measured profile (no PSD: time domain only).
    pub fn is_profile(&self) -> bool {
        matches!(self.kind, Kind::Profile(_))
    }

    /// Wavenumber band on which the PSD is defined, cycles/m (`None` for a
    /// profile). With [`Road::extrapolate`] the PSD is non-zero beyond it too.
    pub fn band_cycles_per_m(&self) -> Option<(f64, f64)> {
        match &self.kind {
            Kind::PowerLaw { .. } => Some(ISO8608_BAND),
            Kind::Table { ln_n, .. } => Some((ln_n[0].exp(), ln_n[ln_n.len() - 1].exp())),
            Kind::Profile(_) => None,
        }
    }

    /// The waviness `w` used by the isotropic coherence: the power law's,
    /// and the ISO 8608 value 2 for a table or profile (whose local slope
    /// varies).
    pub fn waviness(&self) -> f64 {
        match self.kind {
            Kind::PowerLaw { waviness, .. } => waviness,
            _ => ISO8608_WAVINESS,
        }
    }

    /// A one-line description, e.g. `ISO 8608 class C (Gd(n0) = 2.56e-4 m^3, w = 2)`.
    pub fn describe(&self) -> String {
        let ext = if self.extrapolate {
            ", extrapolated"
        } else {
            ""
        };
        match &self.kind {
            Kind::PowerLaw {
                class: Some(c),
                gd_n0_m3,
                waviness,
            } => format!("ISO 8608 class {c} (Gd(n0) = {gd_n0_m3:e} m^3, w = {waviness}{ext})"),
            Kind::PowerLaw {
                class: None,
                gd_n0_m3,
                waviness,
            } => format!("power law (Gd(n0) = {gd_n0_m3:e} m^3, w = {waviness}{ext})"),
            Kind::Table { ln_n, .. } => format!("PSD table ({} points{ext})", ln_n.len()),
            Kind::Profile(p) => format!(
                "measured profile ({} points over {} m)",
                p.distance_m.len(),
                Hz(p.length_m())
            ),
        }
    }

    /// The error for a PSD asked of a measured profile.
    pub(crate) fn not_spectral(&self) -> ArgumentError {
        ArgumentError::new(
            "road",
            "a measured profile has no PSD: use it in the time domain (ride_time_history)",
        )
    }

    /// Spatial displacement PSD `Gd(n)` at `n` cycles/m, m^3 (0 at `n <= 0`
    /// and outside the band unless extrapolated). An error for a profile.
    pub fn spatial_psd(&self, n: f64) -> Result<f64, ArgumentError> {
        if !n.is_finite() {
            return Err(ArgumentError::new(
                "n",
                format!("the wavenumber must be finite, got {n}"),
            ));
        }
        if n <= 0.0 {
            return match self.kind {
                Kind::Profile(_) => Err(self.not_spectral()),
                _ => Ok(0.0),
            };
        }
        let gd = match &self.kind {
            Kind::PowerLaw {
                gd_n0_m3, waviness, ..
            } => {
                let (lo, hi) = ISO8608_BAND;
                if !self.extrapolate && !(lo..=hi).contains(&n) {
                    return Ok(0.0);
                }
                gd_n0_m3 * (n / ISO8608_N0).powf(-waviness)
            }
            Kind::Table { ln_n, ln_gd } => {
                let x = n.ln();
                let last = ln_n.len() - 1;
                if !self.extrapolate && (x < ln_n[0] || x > ln_n[last]) {
                    return Ok(0.0);
                }
                let k = ln_n.partition_point(|&v| v <= x).clamp(1, last);
                let t = (x - ln_n[k - 1]) / (ln_n[k] - ln_n[k - 1]);
                (ln_gd[k - 1] + t * (ln_gd[k] - ln_gd[k - 1])).exp()
            }
            Kind::Profile(_) => return Err(self.not_spectral()),
        };
        if gd.is_finite() {
            Ok(gd)
        } else {
            Err(ArgumentError::new(
                "frequency_hz",
                format!(
                    "the extrapolated road PSD overflows at {} cycles/m: use frequencies \
                     further from 0 Hz",
                    Hz(n)
                ),
            ))
        }
    }

    /// Temporal displacement PSD `G(f) = Gd(f / v) / v` a wheel sees at
    /// `f_hz` (finite, >= 0) and speed `speed_m_s`, m^2/Hz.
    pub fn temporal_psd(&self, f_hz: f64, speed_m_s: f64) -> Result<f64, ArgumentError> {
        check_speed(speed_m_s)?;
        crate::frequency::check_frequency("frequency_hz", f_hz)?;
        Ok(self.spatial_psd(f_hz / speed_m_s)? / speed_m_s)
    }
}
