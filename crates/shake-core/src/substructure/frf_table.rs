//! A body's FRFs as a long CSV table, one value per line:
//!
//! ```text
//! frequency_hz,response_point,response_direction,input_point,input_direction,real,imag,unit
//! 10,P1,z,P1,z,-1.2e-7,3.4e-9,m/N
//! 10,seat,z,road,LF,0.98,-0.01,m/m
//! ```
//!
//! A point is a name or a node number (text without commas); a direction
//! is `x`, `y` or `z` (VCS); a road input is the point `road` with the
//! wheel's name as its direction. The unit says what the value is:
//! receptance `m/N`, mobility `(m/s)/N` or accelerance `(m/s^2)/N` per
//! force, `m/m`, `(m/s)/m` or `(m/s^2)/m` per road displacement; values
//! are converted to displacement (`Y = V / (j w) = A / (-w^2)`).
//!
//! Invariants: every FRF (a response and an input) has the same
//! frequencies, increasing, with no gaps; no FRF appears twice; every error
//! names the table's source and its line, or the FRF and point that is
//! missing.

use super::BodyFrf;
use crate::error::ArgumentError;
use ndarray::Array3;
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::TAU;

/// The columns of the table, in order.
pub const COLUMNS: [&str; 8] = [
    "frequency_hz",
    "response_point",
    "response_direction",
    "input_point",
    "input_direction",
    "real",
    "imag",
    "unit",
];

/// Most lines read (a bounded table).
pub const MAX_ROWS: usize = 20_000_000;

/// The point name of road inputs.
pub const ROAD: &str = "road";

/// Relative difference beyond which two reciprocal FRFs disagree: of the
/// larger of the two and the geometric mean of the driving-point FRFs of
/// their two ends.
pub const RECIPROCITY_TOLERANCE: f64 = 0.05;

/// One end of an FRF: a point and a direction (or a road input's wheel).
type End = (String, String);

/// One FRF read: its values per frequency (displacement per unit input)
/// and the line it started on.
#[derive(Debug, Clone)]
struct Frf {
    values: Vec<Complex64>,
    frequency_hz: Vec<f64>,
    line: usize,
}

/// The FRFs of a table, by (response, input).
#[derive(Debug, Clone)]
pub struct FrfTable {
    source: String,
    frequency_hz: Vec<f64>,
    frfs: HashMap<(End, End), Frf>,
}

/// The factor that turns a value of `unit` at `w` into a displacement per
/// unit input, and whether the input is a force.
fn conversion(unit: &str, w: f64) -> Option<(Complex64, bool)> {
    let (response, input) = unit.rsplit_once('/')?;
    let force = match input {
        "N" => true,
        "m" => false,
        _ => return None,
    };
    let factor = match response {
        "m" => Complex64::new(1.0, 0.0),
        "(m/s)" => 1.0 / Complex64::new(0.0, w),
        "(m/s^2)" => Complex64::new(-1.0 / (w * w), 0.0),
        _ => return None,
    };
    Some((factor, force))
}

impl FrfTable {
    /// Reads the table `text` (`source` names it in errors).
    pub fn parse(text: &str, source: &str) -> Result<Self, ArgumentError> {
        let fail =
            |line: usize, m: String| ArgumentError::new("frf", format!("{source}:{line}: {m}"));
        let mut lines = text
            .strip_prefix('\u{feff}')
            .unwrap_or(text)
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !(l.trim().is_empty() || l.trim_start().starts_with('#')));
        let Some((n, header)) = lines.next() else {
            return Err(ArgumentError::new(
                "frf",
                format!("{source}: empty: expected the header {}", COLUMNS.join(",")),
            ));
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        if names != COLUMNS {
            return Err(fail(n, format!("the header must be {}", COLUMNS.join(","))));
        }
        let mut frfs: HashMap<(End, End), Frf> = HashMap::new();
        let mut units: HashMap<(End, End), String> = HashMap::new();
        let mut rows = 0usize;
        for (n, line) in lines {
            rows += 1;
            if rows > MAX_ROWS {
                return Err(fail(n, format!("more than {MAX_ROWS} lines")));
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != COLUMNS.len() {
                return Err(fail(
                    n,
                    format!("{} fields, the header has {}", cells.len(), COLUMNS.len()),
                ));
            }
            let number = |k: usize| -> Result<f64, ArgumentError> {
                match cells[k].parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(fail(
                        n,
                        format!(
                            "{}: {} is not a finite number",
                            COLUMNS[k],
                            crate::error::quote_found(cells[k])
                        ),
                    )),
                }
            };
            let f = number(0)?;
            if f < 0.0 {
                return Err(fail(n, format!("frequency_hz: {f} Hz is negative")));
            }
            let (re, im) = (number(5)?, number(6)?);
            let unit = cells[7];
            let w = TAU * f;
            let Some((factor, force)) = conversion(unit, w) else {
                return Err(fail(
                    n,
                    format!(
                        "unit {}: expected m/N, (m/s)/N, (m/s^2)/N per force or m/m, (m/s)/m, \
                         (m/s^2)/m per road displacement",
                        crate::error::quote_found(unit)
                    ),
                ));
            };
            if w == 0.0 && unit != "m/N" && unit != "m/m" {
                return Err(fail(
                    n,
                    format!("{unit} at 0 Hz cannot be converted to a displacement"),
                ));
            }
            let road = cells[3] == ROAD;
            if road == force {
                return Err(fail(
                    n,
                    if road {
                        format!("a road input's unit is per m, got {unit}")
                    } else {
                        format!("a force input's unit is per N, got {unit}")
                    },
                ));
            }
            for (k, what) in [(2, "response"), (4, "input")] {
                let direction = cells[k];
                let valid = (k == 4 && road && !direction.is_empty())
                    || ["x", "y", "z"].contains(&direction);
                if !valid {
                    return Err(fail(
                        n,
                        format!(
                            "{what}_direction {}: expected x, y or z{}",
                            crate::error::quote_found(direction),
                            if k == 4 {
                                " (a wheel's name for the point `road`)"
                            } else {
                                ""
                            }
                        ),
                    ));
                }
            }
            if cells[1].is_empty() || cells[3].is_empty() || cells[1] == ROAD {
                return Err(fail(
                    n,
                    "a response point is a named point, an input point a point or `road`".into(),
                ));
            }
            let key = (
                (cells[1].to_string(), cells[2].to_string()),
                (cells[3].to_string(), cells[4].to_string()),
            );
            let frf = frfs.entry(key.clone()).or_insert_with(|| Frf {
                values: Vec::new(),
                frequency_hz: Vec::new(),
                line: n,
            });
            match units.get(&key) {
                Some(u) if u != unit => {
                    return Err(fail(
                        n,
                        format!("unit {unit}: this FRF's earlier lines say {u}"),
                    ))
                }
                Some(_) => {}
                None => {
                    units.insert(key.clone(), unit.to_string());
                }
            }
            if let Some(&last) = frf.frequency_hz.last() {
                if f <= last {
                    return Err(fail(
                        n,
                        format!(
                            "{} Hz after {} Hz for this FRF: each FRF's frequencies increase \
                             (and appear once)",
                            f, last
                        ),
                    ));
                }
            }
            frf.frequency_hz.push(f);
            frf.values.push(Complex64::new(re, im) * factor);
        }
        // One grid for every FRF: the union of their frequencies, which
        // each must have.
        if frfs.is_empty() {
            return Err(ArgumentError::new(
                "frf",
                format!("{source}: no FRFs after the header"),
            ));
        }
        let mut grid: Vec<f64> = frfs
            .values()
            .flat_map(|f| f.frequency_hz.iter().copied())
            .collect();
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        if grid.len() < 2 {
            return Err(ArgumentError::new(
                "frf",
                format!("{source}: an FRF needs at least 2 frequencies"),
            ));
        }
        let mut sorted: Vec<(&(End, End), &Frf)> = frfs.iter().collect();
        sorted.sort_by_key(|(_, f)| f.line);
        for ((r, i), frf) in sorted {
            if frf.frequency_hz.len() != grid.len() {
                let missing = grid
                    .iter()
                    .find(|f| !frf.frequency_hz.contains(f))
                    .copied()
                    .unwrap_or(f64::NAN);
                return Err(ArgumentError::new(
                    "frf",
                    format!(
                        "{source}:{}: the FRF from {} {} to {} {} lacks {missing} Hz, which \
                         other FRFs have: a grid with gaps",
                        frf.line, i.0, i.1, r.0, r.1,
                    ),
                ));
            }
        }
        Ok(FrfTable {
            source: source.to_string(),
            frequency_hz: grid,
            frfs,
        })
    }

    /// The table's frequencies, Hz.
    pub fn frequency_hz(&self) -> &[f64] {
        &self.frequency_hz
    }

    /// The FRF from `input` to `response`, or by reciprocity (when
    /// `reciprocal` and only the reverse is given) the reverse; with both
    /// given and `reciprocal`, they must agree to
    /// [`RECIPROCITY_TOLERANCE`].
    fn get(
        &self,
        response: &End,
        input: &End,
        reciprocal: bool,
    ) -> Result<Option<&Frf>, ArgumentError> {
        let direct = self.frfs.get(&(response.clone(), input.clone()));
        if !reciprocal || response == input {
            return Ok(direct);
        }
        let reverse = self.frfs.get(&(input.clone(), response.clone()));
        if let (Some(a), Some(b)) = (direct, reverse) {
            // Measured against the pair and the two driving points (a
            // cross FRF near zero is noise, not a claim).
            let driving = |e: &End| self.frfs.get(&(e.clone(), e.clone()));
            let (dr, di) = (driving(response), driving(input));
            for (k, (u, v)) in a.values.iter().zip(&b.values).enumerate() {
                let points = match (dr, di) {
                    (Some(p), Some(q)) => (p.values[k].norm() * q.values[k].norm()).sqrt(),
                    _ => 0.0,
                };
                let scale = u.norm().max(v.norm()).max(points);
                if (u - v).norm() > RECIPROCITY_TOLERANCE * scale {
                    return Err(ArgumentError::new(
                        "frf",
                        format!(
                            "{}:{} and line {}: the FRFs between {} {} and {} {} differ by {:.0} % \
                             at {} Hz: not reciprocal, though reciprocity is claimed",
                            self.source,
                            a.line,
                            b.line,
                            response.0,
                            response.1,
                            input.0,
                            input.1,
                            100.0 * (u - v).norm() / scale,
                            self.frequency_hz[k]
                        ),
                    ));
                }
            }
        }
        Ok(direct.or(reverse))
    }

    /// The body of these FRFs at `frequency_hz` (within the table's range;
    /// linear interpolation of real and imaginary parts between its
    /// points): `interface` pairs each connector with its point, `receivers`
    /// each receiver with its point (vertical, z), `wheels` names the road
    /// inputs (empty: engine inputs only). `reciprocal`: an FRF may be given
    /// one way only (and both ways must agree).
    pub fn body(
        &self,
        interface: &[(String, String)],
        receivers: &[(String, String)],
        wheels: &[String],
        reciprocal: bool,
        frequency_hz: &[f64],
    ) -> Result<BodyFrf, ArgumentError> {
        crate::frequency::check_frequencies(frequency_hz)?;
        let (lo, hi) = (
            self.frequency_hz[0],
            *self.frequency_hz.last().expect("2 or more"),
        );
        if let Some(f) = frequency_hz.iter().find(|&&f| f < lo || f > hi) {
            return Err(ArgumentError::new(
                "frequency_hz",
                format!(
                    "{f} Hz is outside the FRFs of {} ({lo} to {hi} Hz): choose a grid within it",
                    self.source
                ),
            ));
        }
        let axes = ["x", "y", "z"];
        let interface_ends: Vec<End> = interface
            .iter()
            .flat_map(|(_, p)| axes.iter().map(move |a| (p.clone(), a.to_string())))
            .collect();
        let receiver_ends: Vec<End> = receivers
            .iter()
            .map(|(_, p)| (p.clone(), "z".to_string()))
            .collect();
        let road_ends: Vec<End> = wheels
            .iter()
            .map(|w| (ROAD.to_string(), w.clone()))
            .collect();
        let nf = frequency_hz.len();
        let lookup = |response: &End,
                      input: &End,
                      needed_by: &str|
         -> Result<Vec<Complex64>, ArgumentError> {
            let frf = self.get(response, input, reciprocal)?.ok_or_else(|| {
                ArgumentError::new(
                    "frf",
                    format!(
                        "{}: no FRF from {} {} to {} {} ({needed_by}){}",
                        self.source,
                        input.0,
                        input.1,
                        response.0,
                        response.1,
                        if reciprocal { ", nor the reverse" } else { "" }
                    ),
                )
            })?;
            Ok(frequency_hz
                .iter()
                .map(|&f| interpolate(&self.frequency_hz, &frf.values, f))
                .collect())
        };
        let fill = |target: &mut Array3<Complex64>,
                    rows: &[End],
                    cols: &[End],
                    what: &dyn Fn(usize, usize) -> String|
         -> Result<(), ArgumentError> {
            for (a, r) in rows.iter().enumerate() {
                for (b, c) in cols.iter().enumerate() {
                    let values = lookup(r, c, &what(a, b))?;
                    for (i, v) in values.into_iter().enumerate() {
                        target[[i, a, b]] = v;
                    }
                }
            }
            Ok(())
        };
        let np = interface_ends.len();
        let (nr, nw) = (receiver_ends.len(), road_ends.len());
        let mut body = BodyFrf {
            frequency_hz: frequency_hz.to_vec(),
            interface: interface.iter().map(|(c, _)| c.clone()).collect(),
            receivers: receivers.iter().map(|(r, _)| r.clone()).collect(),
            interface_receptance: Array3::zeros((nf, np, np)),
            receiver_receptance: Array3::zeros((nf, nr, np)),
            interface_road: Array3::zeros((nf, np, nw)),
            receiver_road: Array3::zeros((nf, nr, nw)),
        };
        let connector = |k: usize| format!("the interface of `{}`", interface[k / 3].0);
        let receiver = |k: usize| format!("receiver `{}`", receivers[k].0);
        let wheel = |j: usize| format!("the road under `{}`", wheels[j]);
        fill(
            &mut body.interface_receptance,
            &interface_ends,
            &interface_ends,
            &|a, b| format!("from {} to {}", connector(b), connector(a)),
        )?;
        fill(
            &mut body.receiver_receptance,
            &receiver_ends,
            &interface_ends,
            &|a, b| format!("from {} to {}", connector(b), receiver(a)),
        )?;
        fill(
            &mut body.interface_road,
            &interface_ends,
            &road_ends,
            &|a, j| format!("from {} to {}", wheel(j), connector(a)),
        )?;
        fill(
            &mut body.receiver_road,
            &receiver_ends,
            &road_ends,
            &|a, j| format!("from {} to {}", wheel(j), receiver(a)),
        )?;
        Ok(body)
    }
}

/// `values` (at `grid`) at `f` within the grid: linear in the real and
/// imaginary parts between the neighbouring points.
fn interpolate(grid: &[f64], values: &[Complex64], f: f64) -> Complex64 {
    let k = grid.partition_point(|&g| g < f);
    if k < grid.len() && grid[k] == f {
        return values[k];
    }
    let (a, b) = (k - 1, k);
    let t = (f - grid[a]) / (grid[b] - grid[a]);
    values[a] * (1.0 - t) + values[b] * t
}
