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

/// Largest FRF file read, bytes (2 GiB).
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// The UFF specific data type of a motion, if `t` is one (8 displacement,
/// 11 velocity, 12 acceleration).
fn motion_type(t: i64) -> Option<i64> {
    matches!(t, 8 | 11 | 12).then_some(t)
}

/// The point name of road inputs.
pub const ROAD: &str = "road";

/// The direction of a scalar response: a microphone's sound pressure (in
/// the CSV table; UFF direction 0).
pub const SCALAR: &str = "s";

/// Relative difference beyond which two reciprocal FRFs disagree: of the
/// larger of the two and the geometric mean of the driving-point FRFs of
/// their two ends.
pub const RECIPROCITY_TOLERANCE: f64 = 0.05;

/// One end of an FRF: a point and a direction (or a road input's wheel).
type End = (String, String);

/// One FRF read: its values per frequency (displacement per unit input)
/// and where it starts (`body.csv:12`, `body.uff: record 3 (line 40)`).
#[derive(Debug, Clone)]
struct Frf {
    /// A sound pressure's FRF (Pa per unit input, unconverted).
    pressure: bool,
    values: Vec<Complex64>,
    frequency_hz: Vec<f64>,
    at: String,
    order: usize,
}

/// The FRFs of a table, by (response, input).
#[derive(Debug, Clone)]
pub struct FrfTable {
    source: String,
    frequency_hz: Vec<f64>,
    frfs: HashMap<(End, End), Frf>,
    /// A UFF file's entity names, each of the node it names (a point may be
    /// given by either).
    names: HashMap<String, String>,
}

/// What a response of a CSV row is: a translation (m), a rotation (rad),
/// or a microphone's sound pressure (Pa).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Measured {
    Translation,
    Rotation,
    Pressure,
}

/// What the input of a CSV row is: a force (N), a moment (N m) or the
/// road's displacement (m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Driven {
    Force,
    Moment,
    Road,
}

/// The factor that turns a value of `unit` at `w` into a displacement (or
/// rotation) per unit input (a sound pressure, `Pa/..`, as it is), and what
/// the response and the input are.
fn conversion(unit: &str, w: f64) -> Option<(Complex64, Measured, Driven)> {
    let (response, input) = unit.rsplit_once('/')?;
    let driven = match input {
        "N" => Driven::Force,
        "(N m)" => Driven::Moment,
        "m" => Driven::Road,
        _ => return None,
    };
    let (measured, rate) = match response {
        "m" => (Measured::Translation, 0),
        "(m/s)" => (Measured::Translation, 1),
        "(m/s^2)" => (Measured::Translation, 2),
        "rad" => (Measured::Rotation, 0),
        "(rad/s)" => (Measured::Rotation, 1),
        "(rad/s^2)" => (Measured::Rotation, 2),
        "Pa" => (Measured::Pressure, 0),
        _ => return None,
    };
    let factor = match rate {
        0 => Complex64::new(1.0, 0.0),
        1 => 1.0 / Complex64::new(0.0, w),
        _ => Complex64::new(-1.0 / (w * w), 0.0),
    };
    Some((factor, measured, driven))
}

/// What a CSV direction names: a translation (x, y, z), a rotation (rx,
/// ry, rz) or a scalar ([`SCALAR`]).
fn measured_by(direction: &str) -> Option<Measured> {
    match direction {
        "x" | "y" | "z" => Some(Measured::Translation),
        "rx" | "ry" | "rz" => Some(Measured::Rotation),
        SCALAR => Some(Measured::Pressure),
        _ => None,
    }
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
            let Some((factor, measured, driven)) = conversion(unit, w) else {
                return Err(fail(
                    n,
                    format!(
                        "unit {}: expected m/N, (m/s)/N, (m/s^2)/N per force or m/m, (m/s)/m, \
                         (m/s^2)/m per road displacement (rad for a rotation, /(N m) per \
                         moment, Pa/N, Pa/m for a microphone)",
                        crate::error::quote_found(unit)
                    ),
                ));
            };
            let pressure = measured == Measured::Pressure;
            if measured_by(cells[2]) != Some(measured) {
                return Err(fail(
                    n,
                    format!(
                        "response_direction {} with unit {unit}: a translation (m) is x, y or \
                         z, a rotation (rad) rx, ry or rz, a microphone's sound pressure (Pa/N, \
                         Pa/m) `{SCALAR}`",
                        crate::error::quote_found(cells[2])
                    ),
                ));
            }
            if w == 0.0 && unit.starts_with('(') {
                return Err(fail(
                    n,
                    format!("{unit} at 0 Hz cannot be converted to a displacement"),
                ));
            }
            let road = cells[3] == ROAD;
            let input_ok = match driven {
                Driven::Road => road && !cells[4].is_empty(),
                Driven::Force => !road && ["x", "y", "z"].contains(&cells[4]),
                Driven::Moment => !road && ["rx", "ry", "rz"].contains(&cells[4]),
            };
            if !input_ok {
                return Err(fail(
                    n,
                    format!(
                        "input {} {} with unit {unit}: a road input (the point `road`, a \
                         wheel's name as direction) is per m, a force (x, y, z) per N, a \
                         moment (rx, ry, rz) per N m",
                        crate::error::quote_found(cells[3]),
                        crate::error::quote_found(cells[4])
                    ),
                ));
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
                pressure,
                values: Vec::new(),
                frequency_hz: Vec::new(),
                at: format!("{source}:{n}"),
                order: n,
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
        Self::from_frfs(source, frfs, HashMap::new())
    }

    /// The table of `frfs`, checked: one grid for every FRF, with no gaps.
    fn from_frfs(
        source: &str,
        frfs: HashMap<(End, End), Frf>,
        names: HashMap<String, String>,
    ) -> Result<Self, ArgumentError> {
        // One grid for every FRF: the union of their frequencies, which
        // each must have.
        if frfs.is_empty() {
            return Err(ArgumentError::new("frf", format!("{source}: no FRFs")));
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
        sorted.sort_by_key(|(_, f)| f.order);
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
                        "{}: the FRF from {} {} to {} {} lacks {missing} Hz, which \
                         other FRFs have: a grid with gaps",
                        frf.at, i.0, i.1, r.0, r.1,
                    ),
                ));
            }
        }
        Ok(FrfTable {
            source: source.to_string(),
            frequency_hz: grid,
            frfs,
            names,
        })
    }

    /// Reads the FRFs (function types 4, FRF, and 5, transmissibility; any
    /// other record, a coherence or a spectrum, is skipped) of a universal
    /// file, ASCII or binary (`source` names it in errors). A point is the
    /// record's node number (as text), or its entity name where that names
    /// one node; directions 1, 2, 3 are x, y, z (negative: reversed, the
    /// value's sign changed). The numerator's data type says the response
    /// (8 displacement, 11 velocity, 12 acceleration; 15 a microphone's
    /// pressure, Pa, a scalar whatever its direction), the denominator's the
    /// input (9 or 13 a force, 8, 11 or 12 a motion of the road), in SI
    /// units.
    pub fn from_uff58(bytes: &[u8], source: &str) -> Result<Self, ArgumentError> {
        let records = crate::exchange::uff58::read::read(bytes, source)?;
        let mut frfs: HashMap<(End, End), Frf> = HashMap::new();
        let mut names: HashMap<String, String> = HashMap::new();
        let mut ambiguous: Vec<String> = Vec::new();
        for r in records.iter().filter(|r| matches!(r.function_type, 4 | 5)) {
            let at = format!("{source}: record {} (line {})", r.number, r.line);
            let fail = |m: String| ArgumentError::new("frf", format!("{at}: {m}"));
            let end = |(entity, node, direction): &(String, i64, i64), what: &str| {
                let axis = match direction.abs() {
                    1 => "x",
                    2 => "y",
                    3 => "z",
                    4 => "rx",
                    5 => "ry",
                    6 => "rz",
                    0 => "s",
                    d => return Err(fail(format!("{what} direction {d}: expected -6 to 6"))),
                };
                Ok((
                    (entity.clone(), node.to_string()),
                    axis.to_string(),
                    if *direction < 0 { -1.0 } else { 1.0 },
                ))
            };
            let ((re_name, re_node), re_axis, re_sign) = end(&r.response, "response")?;
            let ((in_name, in_node), in_axis, in_sign) = end(&r.reference, "reference")?;
            for (name, node) in [(re_name, &re_node), (in_name, &in_node)] {
                if name.is_empty() || name == "NONE" {
                    continue;
                }
                match names.get(&name) {
                    Some(n) if n != node => ambiguous.push(name),
                    Some(_) => {}
                    None => {
                        names.insert(name, node.clone());
                    }
                }
            }
            // 15: a microphone's sound pressure, Pa, taken as it is.
            let pressure = r.numerator_type == 15;
            let response = if pressure {
                15
            } else {
                motion_type(r.numerator_type).ok_or_else(|| {
                    fail(format!(
                        "the response's data type {} (record 9): expected 8 displacement, \
                         11 velocity, 12 acceleration or 15 pressure",
                        r.numerator_type
                    ))
                })?
            };
            let input = match r.denominator_type {
                9 | 13 => None,
                t => Some(motion_type(t).ok_or_else(|| {
                    fail(format!(
                        "the input's data type {t} (record 10): expected 9 or 13 (a force) or \
                         8, 11, 12 (a motion)"
                    ))
                })?),
            };
            for (unit, what) in [
                (&r.numerator_unit, "response"),
                (&r.denominator_unit, "input"),
            ] {
                let u = unit.to_ascii_lowercase();
                if [
                    "g", "mm", "mm/s", "mm/s^2", "mm/s2", "in", "in/s", "lbf", "kn",
                ]
                .contains(&u.as_str())
                {
                    return Err(fail(format!(
                        "the {what}'s unit is {unit}: FRFs are read in SI units (m, m/s, m/s^2, N)"
                    )));
                }
            }
            // A pressure is a scalar whatever direction the record gives it.
            let re_axis = if pressure {
                SCALAR.to_string()
            } else {
                re_axis
            };
            let key = ((re_node, re_axis), (in_node, in_axis));
            if let Some(first) = frfs.get(&key) {
                return Err(fail(format!(
                    "the FRF from {} {} to {} {} is given twice (first at {})",
                    key.1 .0, key.1 .1, key.0 .0, key.0 .1, first.at
                )));
            }
            let mut frequency_hz = Vec::with_capacity(r.abscissa.len());
            let mut values = Vec::with_capacity(r.values.len());
            for (&f, &v) in r.abscissa.iter().zip(&r.values) {
                if f < 0.0 || frequency_hz.last().is_some_and(|&l| f <= l) {
                    return Err(fail(format!(
                        "its frequencies must be 0 Hz or more and increase, {f} Hz is not"
                    )));
                }
                let w = TAU * f;
                let to_displacement = |t: i64| match t {
                    11 => Complex64::new(0.0, w),
                    12 => Complex64::new(-w * w, 0.0),
                    _ => Complex64::new(1.0, 0.0),
                };
                let factor = input.map_or(Complex64::new(1.0, 0.0), to_displacement)
                    / to_displacement(response);
                if !factor.is_finite() || factor.norm() == 0.0 {
                    return Err(fail(format!(
                        "at {f} Hz its velocity or acceleration cannot be converted to a \
                         displacement"
                    )));
                }
                frequency_hz.push(f);
                values.push(v * factor * (re_sign * in_sign));
            }
            let order = frfs.len();
            frfs.insert(
                key,
                Frf {
                    pressure,
                    values,
                    frequency_hz,
                    at,
                    order,
                },
            );
        }
        for name in ambiguous {
            names.remove(&name);
        }
        Self::from_frfs(source, frfs, names)
    }

    /// Reads a body's FRFs from `path`: a universal file (dataset 58,
    /// ASCII or binary: the file starts with `    -1`), else a long CSV
    /// table; at most [`MAX_FILE_BYTES`] are read.
    pub fn read(path: &std::path::Path) -> Result<Self, ArgumentError> {
        use std::io::Read;
        let source = path.display().to_string();
        let fail = |m: String| ArgumentError::new("frf", format!("{source}: {m}"));
        let file = std::fs::File::open(path).map_err(|e| fail(format!("cannot open: {e}")))?;
        let mut bytes = Vec::new();
        file.take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| fail(format!("cannot read: {e}")))?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(fail(format!(
                "larger than {} MiB, the most read",
                MAX_FILE_BYTES >> 20
            )));
        }
        let first = bytes
            .split(|&b| b == b'\n')
            .find(|l| !l.iter().all(u8::is_ascii_whitespace));
        if first.is_some_and(|l| l.trim_ascii() == b"-1") {
            return Self::from_uff58(&bytes, &source);
        }
        let text = crate::text_file::text_from_bytes(bytes, MAX_FILE_BYTES).map_err(|_| {
            fail("neither a universal file (it would start with `    -1`) nor UTF-8 text".into())
        })?;
        Self::parse(&text, &source)
    }

    /// The point `p` names in this table: itself, or the node a UFF entity
    /// name stands for.
    fn point(&self, p: &str) -> String {
        let known = self.frfs.keys().any(|((a, _), (b, _))| a == p || b == p);
        match self.names.get(p) {
            Some(node) if !known => node.clone(),
            _ => p.to_string(),
        }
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
                            "{} and {}: the FRFs between {} {} and {} {} differ by {:.0} % \
                             at {} Hz: not reciprocal, though reciprocity is claimed",
                            a.at,
                            b.at.strip_prefix(&format!("{}:", self.source))
                                .map_or(b.at.clone(), |l| format!("line {l}")),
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
    /// each receiver with its point (vertical, z), `road` each wheel with
    /// the point of its road input (vertical; [`ROAD`], the CSV's `road`
    /// with the wheel's name as direction; empty: engine inputs only).
    /// `reciprocal`: an FRF may be given one way only (and both ways must
    /// agree). Translations only at the interface, no microphones: see
    /// [`FrfTable::body_at`].
    pub fn body(
        &self,
        interface: &[(String, String)],
        receivers: &[(String, String)],
        road: &[(String, String)],
        reciprocal: bool,
        frequency_hz: &[f64],
    ) -> Result<BodyFrf, ArgumentError> {
        let points = BodyPoints {
            interface,
            rotations: &[],
            receivers,
            microphones: &[],
            road,
        };
        self.body_at(&points, reciprocal, frequency_hz)
    }

    /// As [`FrfTable::body`] for every kind of point [`BodyPoints`] names:
    /// an interface point's rotations too where asked (rx, ry, rz: rad per
    /// N m of moment and per N, m per N m), microphones as receivers after
    /// the receivers (Pa per N and per m, direction [`SCALAR`]).
    pub fn body_at(
        &self,
        points: &BodyPoints<'_>,
        reciprocal: bool,
        frequency_hz: &[f64],
    ) -> Result<BodyFrf, ArgumentError> {
        let BodyPoints {
            interface,
            rotations,
            receivers,
            microphones,
            road,
        } = *points;
        check_within(&self.frequency_hz, frequency_hz, &self.source)?;
        let axes = ["x", "y", "z", "rx", "ry", "rz"];
        let dims: Vec<usize> = (0..interface.len())
            .map(|k| {
                if rotations.get(k) == Some(&true) {
                    6
                } else {
                    3
                }
            })
            .collect();
        let interface_ends: Vec<End> = interface
            .iter()
            .zip(&dims)
            .flat_map(|((_, p), &d)| {
                let p = self.point(p);
                axes[..d].iter().map(move |a| (p.clone(), a.to_string()))
            })
            .collect();
        // The connector of each interface row.
        let row_owner: Vec<usize> = dims
            .iter()
            .enumerate()
            .flat_map(|(k, &d)| std::iter::repeat_n(k, d))
            .collect();
        let receiver_ends: Vec<End> = receivers
            .iter()
            .map(|(_, p)| (self.point(p), "z".to_string()))
            .chain(
                microphones
                    .iter()
                    .map(|(_, p)| (self.point(p), SCALAR.to_string())),
            )
            .collect();
        let named: Vec<&(String, String)> = receivers.iter().chain(microphones).collect();
        let road_ends: Vec<End> = road
            .iter()
            .map(|(w, p)| match p.as_str() {
                ROAD => (ROAD.to_string(), w.clone()),
                p => (self.point(p), "z".to_string()),
            })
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
            if (response.1 == SCALAR) != frf.pressure {
                return Err(ArgumentError::new(
                    "frf",
                    format!(
                        "{}: the FRF to {} {} ({needed_by}) is {}",
                        frf.at,
                        response.0,
                        response.1,
                        if frf.pressure {
                            "a sound pressure, where a motion is needed"
                        } else {
                            "a motion, where a microphone's sound pressure (Pa) is needed"
                        }
                    ),
                ));
            }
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
            dims,
            receivers: named.iter().map(|(r, _)| r.clone()).collect(),
            pressure: (0..nr).map(|k| k >= receivers.len()).collect(),
            interface_receptance: Array3::zeros((nf, np, np)),
            receiver_receptance: Array3::zeros((nf, nr, np)),
            interface_road: Array3::zeros((nf, np, nw)),
            receiver_road: Array3::zeros((nf, nr, nw)),
        };
        let connector = |k: usize| format!("the interface of `{}`", interface[row_owner[k]].0);
        let receiver = |k: usize| {
            let what = if k < receivers.len() {
                "receiver"
            } else {
                "microphone"
            };
            format!("{what} `{}`", named[k].0)
        };
        let wheel = |j: usize| format!("the road under `{}`", road[j].0);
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

/// The points of an FRF table a coupled body is read at ([`FrfTable::body_at`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct BodyPoints<'a> {
    /// Each connector (mount, then link) and its body-side point.
    pub interface: &'a [(String, String)],
    /// Per connector: whether its point's rotations are read too (a mount
    /// with rotational rates); shorter (or empty): translations only.
    pub rotations: &'a [bool],
    /// Each receiver (vertical motion) and its point.
    pub receivers: &'a [(String, String)],
    /// Each microphone (sound pressure) and its point.
    pub microphones: &'a [(String, String)],
    /// Each wheel and the point of its road input; empty: engine inputs only.
    pub road: &'a [(String, String)],
}

/// Checks `frequency_hz` ([`crate::frequency::check_frequencies`]) and
/// that it lies within `grid` (ascending, 2 or more), the FRFs of `source`.
pub(super) fn check_within(
    grid: &[f64],
    frequency_hz: &[f64],
    source: &str,
) -> Result<(), ArgumentError> {
    crate::frequency::check_frequencies(frequency_hz)?;
    let (lo, hi) = (grid[0], *grid.last().expect("2 or more"));
    match frequency_hz.iter().find(|&&f| f < lo || f > hi) {
        Some(f) => Err(ArgumentError::new(
            "frequency_hz",
            format!(
                "{f} Hz is outside the FRFs of {source} ({lo} to {hi} Hz): choose a grid within it"
            ),
        )),
        None => Ok(()),
    }
}

/// `values` (at `grid`) at `f` within the grid: linear in the real and
/// imaginary parts between the neighbouring points.
fn interpolate(grid: &[f64], values: &[Complex64], f: f64) -> Complex64 {
    let (a, b, t) = bracket(grid, f);
    values[a] * (1.0 - t) + values[b] * t
}

/// The neighbours `a <= b` of `f` in `grid` (ascending, `f` within it) and
/// the weight `t` of `b`: linear interpolation is `(1 - t) v_a + t v_b`
/// (`t = 0` at a grid point).
pub(super) fn bracket(grid: &[f64], f: f64) -> (usize, usize, f64) {
    let k = grid.partition_point(|&g| g < f);
    if k < grid.len() && grid[k] == f {
        return (k, k, 0.0);
    }
    let (a, b) = (k - 1, k);
    (a, b, (f - grid[a]) / (grid[b] - grid[a]))
}

/// Named points of a body's FRFs: (connector or receiver, point) pairs.
pub type Points = Vec<(String, String)>;

/// The points [`write_csv`] gives a model's connectors and receivers: the
/// node numbers of shake's UFF numbering (mount `m` 4001 + m, link `l`
/// 6001 + l, seat track `s` 3001 + s), as the model file's
/// `body.interface` and `body.receivers` name them.
pub fn model_points(body: &BodyFrf, mounts: usize) -> (Points, Points) {
    let interface = body
        .interface
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let node = if k < mounts {
                4001 + k
            } else {
                6001 + k - mounts
            };
            (c.clone(), node.to_string())
        })
        .collect();
    let receivers = body
        .receivers
        .iter()
        .enumerate()
        .map(|(s, r)| (r.clone(), (3001 + s).to_string()))
        .collect();
    (interface, receivers)
}

/// `body` as a long CSV table ([`COLUMNS`]; receptance `m/N`, road `m/m`,
/// numbers exact: shortest round-trip digits): interface and receiver
/// points named by `points` ([`model_points`]), road inputs by `wheels`
/// (the point `road`, the wheel's name as direction). Refused: a wheel
/// name with a comma, which the table's fields cannot hold.
pub fn write_csv(
    body: &BodyFrf,
    (interface, receivers): &(Points, Points),
    wheels: &[String],
) -> Result<String, ArgumentError> {
    use std::fmt::Write as _;
    if let Some(w) = wheels.iter().find(|w| w.contains([',', '\n', '\r'])) {
        return Err(ArgumentError::new(
            "wheels",
            format!("wheel `{w}`: a name with a comma or line break cannot be a CSV field"),
        ));
    }
    if wheels.len() != body.n_road() {
        return Err(ArgumentError::new(
            "wheels",
            format!("{} names for {} road inputs", wheels.len(), body.n_road()),
        ));
    }
    let axes = ["x", "y", "z"];
    let ends: Vec<(&str, &str)> = interface
        .iter()
        .flat_map(|(_, p)| axes.iter().map(move |a| (p.as_str(), *a)))
        .collect();
    let mut s = format!("{}\n", COLUMNS.join(","));
    let mut line = |f: f64, r: (&str, &str), i: (&str, &str), v: Complex64, unit: &str| {
        let _ = writeln!(
            s,
            "{f:?},{},{},{},{},{:?},{:?},{unit}",
            r.0, r.1, i.0, i.1, v.re, v.im
        );
    };
    for (n, &f) in body.frequency_hz.iter().enumerate() {
        for (a, &r) in ends.iter().enumerate() {
            for (b, &i) in ends.iter().enumerate() {
                line(f, r, i, body.interface_receptance[[n, a, b]], "m/N");
            }
            for (j, w) in wheels.iter().enumerate() {
                line(f, r, (ROAD, w), body.interface_road[[n, a, j]], "m/m");
            }
        }
        for (k, (_, p)) in receivers.iter().enumerate() {
            for (b, &i) in ends.iter().enumerate() {
                line(f, (p, "z"), i, body.receiver_receptance[[n, k, b]], "m/N");
            }
            for (j, w) in wheels.iter().enumerate() {
                line(f, (p, "z"), (ROAD, w), body.receiver_road[[n, k, j]], "m/m");
            }
        }
    }
    Ok(s)
}
