//! Universal File Format dataset 58, "function at nodal DOF" (ASCII).
//!
//! One record per response and input:
//! - of a frequency response ([`Uff58::frequency_response`]): the FRF
//!   (function type 4; an isolation, a ratio of two accelerations, is a
//!   transmissibility, type 5) against frequency in Hz, the response per
//!   unit of the input (m, N or N m) as numerator and denominator;
//! - of an order analysis ([`Uff58::order_response`]): the order function
//!   (type 27) against engine speed in rpm, the complex amplitude in the
//!   response's SI unit, the order as the record's Z-axis value.
//!
//! Points are numbered as [`points`] says; the five ID lines name the
//! response and input in shake's words, the model, the writer and the
//! unit. Numbers as the format fixes them: ordinates complex, double
//! precision (type 6), 12 significant digits (`E20.11`: the exact value
//! rounded once); the abscissa even (its start and step, `E13.5`) where it
//! is an even grid, else each point (`E13.5`). An abscissa those six
//! significant digits cannot carry exactly is refused ([`Abscissa::of`]),
//! never rounded in silence, and so is a non-finite value. Text fields are
//! printable ASCII (anything else becomes `?`) cut to their width, so no
//! name can shift a column or start a line.

pub mod points;
pub mod read;

use crate::analysis::OrderResponse;
use crate::error::ArgumentError;
use crate::response::{FrequencyResponse, InputKind, Labels, Quantity, ResponseId};
use num_complex::Complex64;
use points::{input_point, response_point, Point};
use std::io::{self, Write};

/// UFF function types used here.
const FRF: u8 = 4;
const TRANSMISSIBILITY: u8 = 5;
const ORDER_FUNCTION: u8 = 27;

/// A record's abscissa: an even grid (start and step), or every point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Abscissa {
    /// `x_i = min + i step` (as a reader forms it, to a few ulps of the
    /// points given).
    Even {
        /// The first point.
        min: f64,
        /// The spacing.
        step: f64,
    },
    /// Each point written beside its value.
    Uneven,
}

impl Abscissa {
    /// How `x` (ascending, finite; `what` names it in errors, e.g.
    /// `frequency_hz`) is written: an even grid if six significant digits
    /// of its start and step give back every point to a few ulps, else
    /// point by point if six significant digits give back each point
    /// exactly, else an error that says so.
    pub fn of(x: &[f64], what: &str) -> Result<Abscissa, ArgumentError> {
        if x.is_empty() {
            return Err(ArgumentError::new(what, "no points to write"));
        }
        if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
            return Err(ArgumentError::new(what, format!("{bad} is not finite")));
        }
        let n = x.len();
        if n >= 2 {
            let min = short(x[0]);
            let step = short((x[n - 1] - x[0]) / (n - 1) as f64);
            let scale = x[0].abs().max(x[n - 1].abs());
            let even = step > 0.0
                && x.iter()
                    .enumerate()
                    .all(|(i, &v)| (min + i as f64 * step - v).abs() <= 8.0 * f64::EPSILON * scale);
            if even {
                return Ok(Abscissa::Even { min, step });
            }
        }
        match x.iter().find(|&&v| short(v) != v) {
            None => Ok(Abscissa::Uneven),
            Some(v) => Err(ArgumentError::new(
                what,
                format!(
                    "UFF 58 stores an abscissa with six significant digits: {v} is not one of \
                     them, and the points are no even grid whose start and step are (use a grid \
                     such as 0.5:30:0.05)"
                ),
            )),
        }
    }

    /// The points a reader forms from this abscissa for `x` (the points
    /// themselves when uneven).
    pub fn points(&self, x: &[f64]) -> Vec<f64> {
        match *self {
            Abscissa::Even { min, step } => (0..x.len()).map(|i| min + i as f64 * step).collect(),
            Abscissa::Uneven => x.to_vec(),
        }
    }
}

/// `v` rounded to six significant digits (what `E13.5` keeps).
fn short(v: f64) -> f64 {
    format!("{v:.5e}").parse().unwrap_or(f64::NAN)
}

/// `v` in Fortran-style `E` notation with `decimals` after the point,
/// right-aligned in `width` (a three-digit exponent takes the leading
/// blank: the field never widens for the values written here).
fn e_field(v: f64, decimals: usize, width: usize) -> String {
    let s = format!("{v:.decimals$e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let sign = if exponent < 0 { '-' } else { '+' };
    format!(
        "{:>width$}",
        format!("{mantissa}E{sign}{:02}", exponent.unsigned_abs())
    )
}

/// `s` as printable ASCII, cut to `width` characters.
fn text(s: &str, width: usize) -> String {
    s.chars()
        .map(|c| if (' '..='~').contains(&c) { c } else { '?' })
        .take(width)
        .collect()
}

/// A record's axis: UFF specific data type, length and force unit
/// exponents, label and unit label.
#[derive(Debug, Clone)]
struct AxisInfo {
    data_type: u32,
    length: i32,
    force: i32,
    label: String,
    unit: String,
}

impl AxisInfo {
    fn new(data_type: u32, length: i32, force: i32, label: &str, unit: &str) -> Self {
        Self {
            data_type,
            length,
            force,
            label: label.into(),
            unit: unit.into(),
        }
    }

    fn none() -> Self {
        Self::new(0, 0, 0, "NONE", "NONE")
    }

    /// The axis of a quantity (UFF types 8 displacement, 12 acceleration,
    /// 9 reaction force, 15 pressure, 1 general).
    fn quantity(q: Quantity, label: &str) -> Self {
        let (data_type, length, force) = match q {
            Quantity::Length => (8, 1, 0),
            Quantity::Angle => (8, 0, 0),
            Quantity::Acceleration => (12, 1, 0),
            Quantity::AngularAcceleration => (12, 0, 0),
            Quantity::Force => (9, 0, 1),
            Quantity::Moment => (9, 1, 1),
            Quantity::Ratio => (1, 0, 0),
            Quantity::Pressure => (15, 0, 0),
        };
        Self::new(data_type, length, force, label, q.unit())
    }

    /// The axis of an input (types 8 displacement, 13 excitation force).
    fn input(kind: InputKind, label: &str) -> Self {
        let (data_type, length, force) = match kind {
            InputKind::Road => (8, 1, 0),
            InputKind::Force => (13, 0, 1),
            InputKind::Torque => (13, 1, 1),
        };
        Self::new(data_type, length, force, label, kind.unit())
    }

    fn write(&self, w: &mut dyn Write) -> io::Result<()> {
        writeln!(
            w,
            "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}",
            self.data_type,
            self.length,
            self.force,
            0,
            text(&self.label, 20),
            text(&self.unit, 20)
        )
    }
}

/// One record, its values given separately.
struct Record {
    function_type: u8,
    id: [String; 5],
    response: Point,
    reference: Point,
    abscissa: AxisInfo,
    ordinate: AxisInfo,
    denominator: AxisInfo,
    z_axis: AxisInfo,
    z_value: f64,
}

impl Record {
    /// Writes the record: its number and load case, `x` the abscissa
    /// points, `y` the values.
    fn write(
        &self,
        w: &mut dyn Write,
        (number, load_case): (usize, u32),
        x: &[f64],
        grid: Abscissa,
        y: &[Complex64],
    ) -> io::Result<()> {
        writeln!(w, "{:>6}\n{:>6}{:74}", -1, 58, "")?;
        for line in &self.id {
            writeln!(w, "{:<80}", text(line, 80))?;
        }
        writeln!(
            w,
            "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}",
            self.function_type,
            number,
            0,
            load_case,
            text(&self.response.entity, 10),
            self.response.node,
            self.response.direction,
            text(&self.reference.entity, 10),
            self.reference.node,
            self.reference.direction,
        )?;
        let (even, min, step) = match grid {
            Abscissa::Even { min, step } => (1, min, step),
            Abscissa::Uneven => (0, 0.0, 0.0),
        };
        writeln!(
            w,
            "{:>10}{:>10}{:>10}{}{}{}",
            6,
            y.len(),
            even,
            e_field(min, 5, 13),
            e_field(step, 5, 13),
            e_field(self.z_value, 5, 13)
        )?;
        for axis in [
            &self.abscissa,
            &self.ordinate,
            &self.denominator,
            &self.z_axis,
        ] {
            axis.write(w)?;
        }
        match grid {
            Abscissa::Even { .. } => {
                for pair in y.chunks(2) {
                    for v in pair {
                        write!(w, "{}{}", e_field(v.re, 11, 20), e_field(v.im, 11, 20))?;
                    }
                    writeln!(w)?;
                }
            }
            Abscissa::Uneven => {
                for (xi, v) in x.iter().zip(y) {
                    writeln!(
                        w,
                        "{}{}{}",
                        e_field(*xi, 5, 13),
                        e_field(v.re, 11, 20),
                        e_field(v.im, 11, 20)
                    )?;
                }
            }
        }
        writeln!(w, "{:>6}", -1)
    }
}

/// UFF 58 records of a result, checked and ready to write: every abscissa
/// point, name and value has been checked when one exists, so
/// [`Uff58::write`] fails only when the writer does.
pub struct Uff58<'a> {
    source: Source<'a>,
    grid: Abscissa,
    records: Vec<(Record, ResponseId, usize)>,
    load_case: u32,
}

/// Where the values come from (read again when written: no copy of a
/// large result is held).
enum Source<'a> {
    Frequency(&'a FrequencyResponse),
    Order(&'a OrderResponse),
}

impl<'a> Uff58<'a> {
    /// Every response of `r` ([`FrequencyResponse::response_ids`]) for every
    /// input, response-major, `model` naming the model in the ID lines.
    pub fn frequency_response(
        r: &'a FrequencyResponse,
        model: &str,
    ) -> Result<Self, ArgumentError> {
        let labels = &r.labels;
        let grid = Abscissa::of(&r.frequency_hz, "frequency_hz")?;
        let mut records = Vec::new();
        for id in r.response_ids() {
            let name = id.name(labels);
            let response = response_point(id, labels)?;
            let quantity = id.quantity(labels);
            let ratio = quantity == Quantity::Ratio;
            for (j, input) in labels.inputs.iter().enumerate() {
                let unit = labels.response_unit(id, j);
                let record = Record {
                    function_type: if ratio { TRANSMISSIBILITY } else { FRF },
                    id: id_lines(
                        &name,
                        &format!("per {input}"),
                        model,
                        &format!("unit {unit}"),
                    ),
                    response: response.clone(),
                    reference: input_point(j, labels)?,
                    abscissa: AxisInfo::new(18, 0, 0, "frequency", "Hz"),
                    ordinate: AxisInfo::quantity(
                        if ratio {
                            Quantity::Acceleration
                        } else {
                            quantity
                        },
                        &name,
                    ),
                    denominator: if ratio {
                        AxisInfo::quantity(Quantity::Acceleration, "passive side")
                    } else {
                        AxisInfo::input(labels.input_kinds[j], input)
                    },
                    z_axis: AxisInfo::none(),
                    z_value: 0.0,
                };
                records.push((record, id, j));
            }
        }
        Self::checked(Source::Frequency(r), grid, records)
    }

    /// Every response of the order analysis `r` as an order function
    /// against rpm (the excitation its reference, the order its Z-axis
    /// value), `model` naming the model.
    pub fn order_response(r: &'a OrderResponse, model: &str) -> Result<Self, ArgumentError> {
        let grid = Abscissa::of(&r.rpm, "rpm")?;
        if !(r.order.is_finite() && short(r.order) == r.order) {
            return Err(ArgumentError::new(
                "order",
                format!(
                    "UFF 58 stores the order with six significant digits: {} is not one of them",
                    r.order
                ),
            ));
        }
        let labels: &Labels = r.labels();
        let excitation = r
            .loads
            .iter()
            .map(|l| l.excitation.as_str())
            .collect::<Vec<_>>()
            .join(" + ");
        let reference = Point {
            entity: excitation.clone(),
            node: 0,
            direction: 0,
        };
        let mut records = Vec::new();
        for id in r.unit_response().response_ids() {
            let name = id.name(labels);
            let quantity = id.quantity(labels);
            let record = Record {
                function_type: ORDER_FUNCTION,
                id: id_lines(
                    &name,
                    &format!("at order {} of {excitation}", r.order),
                    model,
                    &format!("unit {}", quantity.unit()),
                ),
                response: response_point(id, labels)?,
                reference: reference.clone(),
                abscissa: AxisInfo::new(19, 0, 0, "engine speed", "rpm"),
                ordinate: AxisInfo::quantity(quantity, &name),
                denominator: AxisInfo::none(),
                z_axis: AxisInfo::new(20, 0, 0, "order", "NONE"),
                z_value: r.order,
            };
            records.push((record, id, 0));
        }
        Self::checked(Source::Order(r), grid, records)
    }

    /// `records` of `source` once every value is finite.
    fn checked(
        source: Source<'a>,
        grid: Abscissa,
        records: Vec<(Record, ResponseId, usize)>,
    ) -> Result<Self, ArgumentError> {
        let this = Self {
            source,
            grid,
            records,
            load_case: 0,
        };
        for (record, id, j) in &this.records {
            if this.values(*id, *j).iter().any(|v| !v.is_finite()) {
                return Err(ArgumentError::new(
                    "uff58",
                    format!(
                        "`{}` has a non-finite value, which UFF 58 cannot hold",
                        record.id[0]
                    ),
                ));
            }
        }
        Ok(this)
    }

    fn abscissa(&self) -> &[f64] {
        match self.source {
            Source::Frequency(r) => &r.frequency_hz,
            Source::Order(r) => &r.rpm,
        }
    }

    fn values(&self, id: ResponseId, j: usize) -> Vec<Complex64> {
        match self.source {
            Source::Frequency(r) => (0..r.frequency_hz.len())
                .map(|i| r.value(id, i, j))
                .collect(),
            Source::Order(r) => r.response(id),
        }
    }

    /// The records with load case `case` (record 6's load case field, 0 by
    /// default): one number per model when several share a file.
    pub fn with_load_case(mut self, case: u32) -> Self {
        self.load_case = case;
        self
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether there is no record (a result without responses).
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// How the abscissa is written.
    pub fn grid(&self) -> Abscissa {
        self.grid
    }

    /// Writes the records, numbered from 1.
    pub fn write(&self, w: &mut dyn Write) -> io::Result<()> {
        let x = self.abscissa();
        for (number, (record, id, j)) in self.records.iter().enumerate() {
            let numbers = (number + 1, self.load_case);
            record.write(w, numbers, x, self.grid, &self.values(*id, *j))?;
        }
        Ok(())
    }
}

fn id_lines(response: &str, input: &str, model: &str, unit: &str) -> [String; 5] {
    [
        format!("{response} {input}"),
        format!("model {model}"),
        format!("shake {}", env!("CARGO_PKG_VERSION")),
        unit.to_string(),
        "NONE".to_string(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_fields_have_their_width() {
        assert_eq!(e_field(0.05, 5, 13), "  5.00000E-02");
        assert_eq!(e_field(-1.0e-120, 5, 13), "-1.00000E-120");
        assert_eq!(e_field(1.0, 11, 20), "   1.00000000000E+00");
        assert_eq!(e_field(-123.456, 11, 20), "  -1.23456000000E+02");
        assert_eq!(e_field(0.0, 11, 20).len(), 20);
    }

    #[test]
    fn text_fields_are_printable_and_cut() {
        assert_eq!(text("a\nb\u{e9}c", 80), "a?b?c");
        assert_eq!(text("0123456789abc", 10), "0123456789");
    }

    #[test]
    fn abscissa_even_uneven_or_refused() {
        let grid: Vec<f64> = (0..591).map(|i| 0.5 + i as f64 * 0.05).collect();
        assert_eq!(
            Abscissa::of(&grid, "f").unwrap(),
            Abscissa::Even {
                min: 0.5,
                step: 0.05
            }
        );
        assert_eq!(
            Abscissa::of(&[1.0, 2.0, 4.0], "f").unwrap(),
            Abscissa::Uneven
        );
        assert_eq!(Abscissa::of(&[3.0], "f").unwrap(), Abscissa::Uneven);
        let err = Abscissa::of(&[1.0, 2.0, 1.0 + 1.0 / 3.0 * 7.0], "frequency_hz").unwrap_err();
        assert_eq!(err.argument, "frequency_hz");
        assert!(err.message.contains("six significant digits"), "{err}");
        let fine: Vec<f64> = (0..10).map(|i| 1.0 + i as f64 / 3.0).collect();
        assert!(Abscissa::of(&fine, "f").is_err());
        assert!(Abscissa::of(&[], "f").is_err());
        assert!(Abscissa::of(&[1.0, f64::NAN], "f").is_err());
    }
}
