//! Frequency grids (`START:STOP:STEP`) and peak bands (`LO:HI`), in Hz, and
//! engine-speed grids in rpm ([`Grid::parse_rpm`]: the same grid, START > 0).
//!
//! Grid points are `START + i STEP` for `i = 0..n`, computed by
//! multiplication, never by repeated addition, so the points do not drift.
//! STOP is included when it lies on the grid (within 1e-9 of a step), and
//! no point ever lies above STOP (a table measured to STOP covers the grid).

use crate::output::format::{sig, Num};
use std::fmt;

/// Largest grid accepted; beyond this a sweep writes gigabytes of CSV.
pub const MAX_POINTS: usize = 200_000;

/// How close to a grid point STOP must be to count as on the grid, in steps.
const ON_GRID: f64 = 1e-9;

/// A uniform grid: frequencies in Hz, or engine speeds in rpm when made by
/// [`Grid::parse_rpm`] (the unit below).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// First point, Hz (rpm).
    pub start: f64,
    /// Upper limit, Hz (rpm), as given.
    pub stop: f64,
    /// Spacing, Hz (rpm).
    pub step: f64,
    n: usize,
}

/// `s` (trimmed) as a finite number; errors name `what`.
pub(crate) fn number(what: &str, s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{what} `{}` is not a number", s.trim()))?;
    if !v.is_finite() {
        return Err(format!("{what} must be finite, got {}", s.trim()));
    }
    Ok(v)
}

impl Grid {
    /// A grid from `start` to `stop` (inclusive when on the grid) by `step`,
    /// in `unit` (for messages).
    pub fn new_in(start: f64, stop: f64, step: f64, unit: &str) -> Result<Self, String> {
        for (what, v) in [("START", start), ("STOP", stop), ("STEP", step)] {
            if !v.is_finite() {
                return Err(format!("{what} must be finite, got {}", Num(v)));
            }
        }
        if start < 0.0 {
            return Err(format!("START must be >= 0 {unit}, got {}", Num(start)));
        }
        if step <= 0.0 {
            return Err(format!("STEP must be > 0 {unit}, got {}", Num(step)));
        }
        if stop <= start {
            return Err(format!(
                "STOP must be greater than START, got {}:{}",
                Num(start),
                Num(stop)
            ));
        }
        let steps = ((stop - start) / step + ON_GRID).floor();
        // Compare as f64 first: a tiny step would overflow a usize cast.
        if steps + 1.0 > MAX_POINTS as f64 {
            return Err(format!(
                "{}:{}:{} has {} points, more than the limit of {MAX_POINTS}; \
                 use a larger STEP or a narrower range",
                Num(start),
                Num(stop),
                Num(step),
                sig(steps + 1.0, 3)
            ));
        }
        Ok(Self {
            start,
            stop,
            step,
            n: steps as usize + 1,
        })
    }

    /// Parses `START:STOP:STEP` in Hz.
    pub fn parse(s: &str) -> Result<Self, String> {
        Self::parse_in(s, "Hz", "0.5:30:0.05")
    }

    /// Parses an engine-speed grid `START:STOP:STEP` in rpm; START must be
    /// > 0 (an engine order at 0 rpm excites nothing).
    pub fn parse_rpm(s: &str) -> Result<Self, String> {
        let g = Self::parse_in(s, "rpm", "600:3000:10")?;
        if g.start <= 0.0 {
            return Err(format!("START must be > 0 rpm, got {}", Num(g.start)));
        }
        Ok(g)
    }

    fn parse_in(s: &str, unit: &str, example: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(':').collect();
        let [start, stop, step] = parts[..] else {
            return Err(format!(
                "expected START:STOP:STEP in {unit}, e.g. {example}, got `{s}`"
            ));
        };
        Self::new_in(
            number("START", start)?,
            number("STOP", stop)?,
            number("STEP", step)?,
            unit,
        )
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.n
    }

    /// The i-th point, Hz: `START + i STEP`, never above STOP (the last
    /// point of a grid whose STOP lies on it is STOP exactly, not STOP plus
    /// a rounding error).
    pub fn point(&self, i: usize) -> f64 {
        (self.start + i as f64 * self.step).min(self.stop)
    }

    /// Every point, Hz, ascending.
    pub fn points(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.point(i)).collect()
    }

    /// The last point, Hz.
    pub fn last(&self) -> f64 {
        self.point(self.n - 1)
    }

    /// The band for peaks: `band` checked against the grid, or by default
    /// [`shake_core::DEFAULT_PEAK_BAND_HZ`] clipped to the grid, or the whole grid when the grid
    /// lies outside the default band.
    pub fn peak_band(&self, band: Option<Band>) -> Result<Band, String> {
        let (g0, g1) = (self.start, self.last());
        let slack = ON_GRID * self.step;
        match band {
            Some(b) => {
                if b.lo < g0 - slack || b.hi > g1 + slack {
                    return Err(format!(
                        "band {b} Hz reaches outside the frequency grid {}..{} Hz",
                        Num(g0),
                        Num(g1)
                    ));
                }
                if !self.has_point_in(b) {
                    return Err(format!(
                        "band {b} Hz contains no grid point; widen it or use a finer --freq step"
                    ));
                }
                Ok(b)
            }
            None => {
                let (d0, d1) = shake_core::DEFAULT_PEAK_BAND_HZ;
                let (lo, hi) = (d0.max(g0), d1.min(g1));
                let clipped = Band { lo, hi };
                Ok(if lo < hi && self.has_point_in(clipped) {
                    clipped
                } else {
                    Band { lo: g0, hi: g1 }
                })
            }
        }
    }

    fn has_point_in(&self, b: Band) -> bool {
        (0..self.n).any(|i| (b.lo..=b.hi).contains(&self.point(i)))
    }
}

impl fmt::Display for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}",
            Num(self.start),
            Num(self.stop),
            Num(self.step)
        )
    }
}

/// A frequency band `lo..=hi`, Hz, `0 <= lo < hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lower edge, Hz.
    pub lo: f64,
    /// Upper edge, Hz.
    pub hi: f64,
}

impl Band {
    /// Parses `LO:HI`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(':').collect();
        let [lo, hi] = parts[..] else {
            return Err(format!("expected LO:HI in Hz, e.g. 4:25, got `{s}`"));
        };
        let (lo, hi) = (number("LO", lo)?, number("HI", hi)?);
        if lo < 0.0 {
            return Err(format!("LO must be >= 0 Hz, got {}", Num(lo)));
        }
        if hi <= lo {
            return Err(format!(
                "HI must be greater than LO, got {}:{}",
                Num(lo),
                Num(hi)
            ));
        }
        Ok(Self { lo, hi })
    }

    /// As a tuple for shake-core.
    pub fn tuple(self) -> (f64, f64) {
        (self.lo, self.hi)
    }
}

impl fmt::Display for Band {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", Num(self.lo), Num(self.hi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(s: &str) -> String {
        Grid::parse(s).unwrap_err()
    }

    #[test]
    fn default_grid_includes_stop() {
        let g = Grid::parse("0.5:30:0.05").unwrap();
        assert_eq!(g.len(), 591);
        let p = g.points();
        assert_eq!(p[0], 0.5);
        assert!((p[590] - 30.0).abs() < 1e-12);
        // Multiplication, not accumulation.
        assert_eq!(p[123], 0.5 + 123.0 * 0.05);
    }

    #[test]
    fn no_point_lies_above_stop() {
        // 0.4 + 1992 * 0.05 is 100.00000000000001 in binary.
        let (start, step) = (0.4, 0.05);
        assert!(start + 1992.0 * step > 100.0);
        for (s, stop) in [
            ("0.4:100:0.05", 100.0),
            ("0.1:40:0.1", 40.0),
            ("0:1:0.1", 1.0),
        ] {
            let g = Grid::parse(s).unwrap();
            assert!(g.points().iter().all(|&p| p <= stop), "{s}");
            assert_eq!(g.last(), stop, "{s}: the last point is STOP itself");
        }
    }

    #[test]
    fn stop_off_grid_is_excluded() {
        let g = Grid::parse("0:1:0.3").unwrap();
        assert_eq!(g.points().len(), 4);
        assert!(g.last() <= 1.0);
        // 0.1 steps do not land exactly on 1.0 in binary, yet 1.0 is included.
        let g = Grid::parse("0:1:0.1").unwrap();
        assert_eq!(g.len(), 11);
    }

    #[test]
    fn zero_or_negative_step() {
        assert!(err("0:10:0").contains("STEP must be > 0"));
        assert!(err("0:10:-1").contains("STEP must be > 0"));
    }

    #[test]
    fn negative_start() {
        assert!(err("-1:10:1").contains("START must be >= 0"));
    }

    #[test]
    fn reversed_or_empty_range() {
        assert!(err("10:1:1").contains("STOP must be greater than START"));
        assert!(err("5:5:1").contains("STOP must be greater than START"));
    }

    #[test]
    fn non_finite_and_garbage() {
        assert!(err("NaN:10:1").contains("finite"));
        assert!(err("0:inf:1").contains("finite"));
        assert!(err("0:10:nan").contains("finite"));
        assert!(err("0:ten:1").contains("not a number"));
        assert!(err("0:10").contains("START:STOP:STEP"));
        assert!(err("0:10:1:2").contains("START:STOP:STEP"));
        assert!(err("").contains("START:STOP:STEP"));
    }

    #[test]
    fn too_large() {
        assert!(err("0:200000:0.5").contains("more than the limit"));
        // Numbers in messages stay short, in exponent form when tiny or huge.
        assert_eq!(
            err("0:1:1e-300"),
            "0:1:1e-300 has 1.00e300 points, more than the limit of 200000; \
             use a larger STEP or a narrower range"
        );
        // Exactly at the limit is fine.
        assert_eq!(
            Grid::parse("0:199999:1").unwrap().len(),
            MAX_POINTS,
            "200000 points"
        );
    }

    #[test]
    fn rpm_grids() {
        let g = Grid::parse_rpm("600:3000:10").unwrap();
        assert_eq!(g.len(), 241);
        assert_eq!(g.last(), 3000.0);
        assert_eq!(
            Grid::parse_rpm("0:3000:10").unwrap_err(),
            "START must be > 0 rpm, got 0"
        );
        assert!(Grid::parse_rpm("-5:3000:10")
            .unwrap_err()
            .contains(">= 0 rpm"));
        assert!(Grid::parse_rpm("600:3000:0")
            .unwrap_err()
            .contains("STEP must be > 0 rpm"));
        assert!(Grid::parse_rpm("600:nan:10")
            .unwrap_err()
            .contains("finite"));
        assert!(Grid::parse_rpm("600")
            .unwrap_err()
            .contains("START:STOP:STEP in rpm, e.g. 600:3000:10"));
    }

    #[test]
    fn bands() {
        assert_eq!(Band::parse("4:25").unwrap(), Band { lo: 4.0, hi: 25.0 });
        assert!(Band::parse("25:4")
            .unwrap_err()
            .contains("HI must be greater"));
        assert!(Band::parse("4:4")
            .unwrap_err()
            .contains("HI must be greater"));
        assert!(Band::parse("-1:4").unwrap_err().contains(">= 0"));
        assert!(Band::parse("nan:4").unwrap_err().contains("finite"));
        assert!(Band::parse("4").unwrap_err().contains("LO:HI"));
    }

    #[test]
    fn default_band_is_clipped_to_the_grid() {
        let g = Grid::parse("0.5:30:0.05").unwrap();
        assert_eq!(g.peak_band(None).unwrap(), Band { lo: 4.0, hi: 25.0 });
        let g = Grid::parse("10:40:0.1").unwrap();
        assert_eq!(g.peak_band(None).unwrap(), Band { lo: 10.0, hi: 25.0 });
        // Grid outside 4..25: the whole grid.
        let g = Grid::parse("30:60:1").unwrap();
        assert_eq!(g.peak_band(None).unwrap(), Band { lo: 30.0, hi: 60.0 });
        // A coarse grid with no point in 4..25: the whole grid.
        let g = Grid::parse("0:30:29").unwrap();
        assert_eq!(g.peak_band(None).unwrap(), Band { lo: 0.0, hi: 29.0 });
    }

    #[test]
    fn user_band_must_lie_in_the_grid() {
        let g = Grid::parse("0.5:30:0.05").unwrap();
        let b = |s| g.peak_band(Some(Band::parse(s).unwrap()));
        assert!(b("5:20").is_ok());
        assert!(b("0.5:30").is_ok());
        assert!(b("0:20").unwrap_err().contains("outside"));
        assert!(b("5:31").unwrap_err().contains("outside"));
        assert!(b("10.01:10.02").unwrap_err().contains("no grid point"));
    }
}
