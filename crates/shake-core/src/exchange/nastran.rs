//! The mounts and links of a model as a Nastran bulk-data include: per
//! element two GRIDs (its powertrain-side and body-side points), a CORD2R
//! with its own axes, a CBUSH in those axes, a PBUSH with its static rates
//! and viscous damping and, where the element's stiffness depends on
//! frequency (a loss factor, a measured table, a hydraulic mount), a
//! PBUSHT whose TABLED1s give, at the frequencies asked,
//!
//! ```text
//! K(f) = Re K*(f),   B(f) = Im K*(f) / (2 pi f),   so K(f) + j 2 pi f B(f) = K*(f),
//! ```
//!
//! the element's own dynamic stiffness per axis (a hydraulic mount's axial
//! one with its fluid DOF condensed, body held fixed: exact for a
//! two-terminal element). Units SI (m, N, s; N/m, N s/m, N m/rad, N m s/rad),
//! large-field format (10 significant digits), ids numbered as
//! the repository's docs/exchange.md says, offset by [`NastranOptions::id_offset`].
//! Everything is checked (frequencies, table coverage, finite values, ids
//! within eight digits) before the deck is formed.

use super::bushing::{bushes_of, check_tables_cover, Bush, BushKind};
use crate::error::ArgumentError;
use crate::model::Model;
use num_complex::Complex64;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Largest id a Nastran field holds (eight digits).
const MAX_ID: u64 = 99_999_999;

/// Most table frequencies (a bounded deck).
pub const MAX_TABLE_POINTS: usize = 10_000;

/// What the deck is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct NastranOptions {
    /// Frequencies of the PBUSHT tables, Hz: finite, `> 0`, increasing.
    pub frequency_hz: Vec<f64>,
    /// Added to every id (GRID, CBUSH, PBUSH, CORD2R, TABLED1), so the
    /// include does not collide with the model it joins.
    pub id_offset: u64,
}

/// A Nastran real in at most 16 characters, 10 significant digits.
fn real(v: f64) -> String {
    if v == 0.0 {
        return "0.0".into();
    }
    (0..=9)
        .rev()
        .map(|d| format!("{v:.d$E}"))
        .map(|s| {
            // `1E5` is an integer to Nastran: a real needs its point.
            if s.contains('.') {
                s
            } else {
                s.replacen('E', ".E", 1)
            }
        })
        .find(|s| s.len() <= 16)
        .unwrap_or_else(|| format!("{v:.0E}"))
}

/// A field of a card.
enum Field {
    Int(u64),
    Real(f64),
    Text(&'static str),
    Blank,
}

impl Field {
    fn text(&self) -> String {
        match self {
            Field::Int(i) => i.to_string(),
            Field::Real(v) => real(*v),
            Field::Text(s) => (*s).to_string(),
            Field::Blank => String::new(),
        }
    }
}

/// Writes a card in large-field format: `fields` laid out as the
/// small-field card (eight a line), four a physical line.
fn card(out: &mut String, name: &str, lines: &[Vec<Field>]) {
    let mut fields: Vec<String> = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let mut line: Vec<String> = line.iter().map(Field::text).collect();
        if i + 1 < lines.len() {
            line.resize(8, String::new());
        }
        fields.extend(line);
    }
    let mut rows: Vec<String> = fields
        .chunks(4)
        .enumerate()
        .map(|(i, chunk)| {
            let head = if i == 0 {
                format!("{name}*")
            } else {
                "*".to_string()
            };
            let mut row = format!("{head:<8}");
            for f in chunk {
                let _ = write!(row, "{f:<16}");
            }
            row.trim_end().to_string()
        })
        .collect();
    // Blank fields at the end need no line of their own.
    while rows.len() > 1 && rows.last().is_some_and(|r| r == "*") {
        rows.pop();
    }
    for row in rows {
        out.push_str(&row);
        out.push('\n');
    }
}

/// A comment line: printable ASCII, cut to 80 columns.
fn comment(out: &mut String, text: &str) {
    let text: String = text
        .chars()
        .map(|c| if (' '..='~').contains(&c) { c } else { '?' })
        .take(78)
        .collect();
    out.push_str(format!("$ {text}").trim_end());
    out.push('\n');
}

/// The ids of bush `k` (0-based) of kind block `block` (1 mounts, 3 links).
struct Ids {
    powertrain_grid: u64,
    body_grid: u64,
    element: u64,
    table: u64,
}

fn ids(offset: u64, block: u64, k: usize) -> Result<Ids, ArgumentError> {
    let k = k as u64 + 1;
    let too_many = || {
        ArgumentError::new(
            "nastran",
            "more than 999 mounts or links: their ids would overlap",
        )
    };
    if k > 999 {
        return Err(too_many());
    }
    let table = offset + 100_000 * block + 100 * k;
    if table + 99 > MAX_ID {
        return Err(ArgumentError::new(
            "id_offset",
            format!("{offset} makes ids above {MAX_ID}, the largest a Nastran field holds"),
        ));
    }
    Ok(Ids {
        powertrain_grid: offset + 1000 * block + k,
        body_grid: offset + 1000 * (block + 1) + k,
        element: offset + 1000 * block + k,
        table,
    })
}

/// The bulk-data include of `model`'s mounts and links (the module docs).
pub fn bulk_data(model: &Model, options: &NastranOptions) -> Result<String, ArgumentError> {
    let f = &options.frequency_hz;
    check_table_frequencies(f)?;
    check_tables_cover(model, "frequency_hz", f)?;

    let mut bushes: Vec<(Bush, Ids)> = Vec::new();
    let mut counts = [0usize; 2];
    for bush in bushes_of(model) {
        // Id blocks: 1 for mounts, 3 for links.
        let (block, count) = match bush.kind {
            BushKind::Mount => (1, &mut counts[0]),
            BushKind::Link => (3, &mut counts[1]),
        };
        let id = ids(options.id_offset, block, *count)?;
        *count += 1;
        bushes.push((bush, id));
    }

    let mut out = String::new();
    comment(
        &mut out,
        &format!(
            "shake {}: the mounts and links of model `{}`, a bulk-data include.",
            env!("CARGO_PKG_VERSION"),
            model.name()
        ),
    );
    for line in [
        "Units SI: m, N, s (N/m, N s/m; N m/rad, N m s/rad).",
        "Axes: VCS (X rearward, Y right, Z up).",
        "Each element: GRID GA (powertrain side) and GB (body side), a CBUSH in its own",
        "axes (CORD2R: x = u, y = v, z = w for a mount; x along a link), a PBUSH with its",
        "static rates and viscous damping, and for directions whose stiffness depends on",
        "frequency a PBUSHT: K(f) = Re K*(f), B(f) = Im K*(f) / (2 pi f) (TABLED1).",
        "Connect GA to the powertrain and GB to the body (RBE2, or the FE nodes).",
    ] {
        comment(&mut out, line);
    }
    for (bush, id) in &bushes {
        write_bush(&mut out, bush, id, f)?;
    }
    Ok(out)
}

/// Table frequencies: 2 to [`MAX_TABLE_POINTS`], finite, `> 0`, increasing.
fn check_table_frequencies(f: &[f64]) -> Result<(), ArgumentError> {
    let bad = |m: String| Err(ArgumentError::new("frequency_hz", m));
    if f.len() < 2 || f.len() > MAX_TABLE_POINTS {
        return bad(format!(
            "a table needs 2 to {MAX_TABLE_POINTS} frequencies, got {}",
            f.len()
        ));
    }
    if let Some(v) = f.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return bad(format!(
            "{v} Hz: table frequencies are finite and > 0 Hz (the damping is Im K* / 2 pi f)"
        ));
    }
    if f.windows(2).any(|w| w[1] <= w[0]) {
        return bad("table frequencies must increase".into());
    }
    Ok(())
}

fn write_bush(out: &mut String, bush: &Bush, id: &Ids, f: &[f64]) -> Result<(), ArgumentError> {
    use Field::{Blank, Int, Real, Text};
    out.push_str("$\n");
    comment(out, &format!("{} `{}`", bush.what, bush.name));
    let (x, z) = (bush.axes.column(0), bush.axes.column(2));
    let (a, b, c) = (
        bush.powertrain_point,
        bush.powertrain_point + z,
        bush.powertrain_point + x,
    );
    card(
        out,
        "CORD2R",
        &[
            vec![
                Int(id.element),
                Int(0),
                Real(a.x),
                Real(a.y),
                Real(a.z),
                Real(b.x),
                Real(b.y),
                Real(b.z),
            ],
            vec![Real(c.x), Real(c.y), Real(c.z)],
        ],
    );
    for (grid, p) in [
        (id.powertrain_grid, bush.powertrain_point),
        (id.body_grid, bush.body_point),
    ] {
        card(
            out,
            "GRID",
            &[vec![Int(grid), Blank, Real(p.x), Real(p.y), Real(p.z)]],
        );
    }
    card(
        out,
        "CBUSH",
        &[vec![
            Int(id.element),
            Int(id.element),
            Int(id.powertrain_grid),
            Int(id.body_grid),
            Blank,
            Blank,
            Blank,
            Int(id.element),
        ]],
    );
    let field = |v: Option<f64>| v.map_or(Blank, Real);
    let mut k_line = vec![Int(id.element), Text("K")];
    // A continuation's flag is in field 3, field 2 blank.
    let mut b_line = vec![Blank, Text("B")];
    for d in &bush.directions {
        k_line.push(field(d.as_ref().map(|d| d.k)));
        b_line.push(field(d.as_ref().map(|d| d.b)));
    }
    card(out, "PBUSH", &[k_line, b_line]);

    let dynamic: Vec<(usize, &dyn Fn(f64) -> Complex64)> = bush
        .directions
        .iter()
        .enumerate()
        .filter_map(|(i, d)| Some((i, d.as_ref()?.dynamic.as_deref()?)))
        .collect();
    if dynamic.is_empty() {
        return Ok(());
    }
    let mut tk = vec![Int(id.element), Text("K")];
    let mut tb = vec![Blank, Text("B")];
    let mut tables = Vec::new();
    for i in 0..6 {
        match dynamic.iter().find(|(j, _)| *j == i) {
            Some((_, k_of)) => {
                let values: Vec<Complex64> = f.iter().map(|&fi| k_of(fi)).collect();
                if let Some((fi, _)) = f.iter().zip(&values).find(|(_, v)| !v.is_finite()) {
                    return Err(ArgumentError::new(
                        "frequency_hz",
                        format!(
                            "{fi} Hz: the dynamic stiffness of `{}` is not finite there (an \
                             undamped resonance of its fluid column): choose other frequencies",
                            bush.name
                        ),
                    ));
                }
                let (k_id, b_id) = (id.table + 1 + i as u64, id.table + 11 + i as u64);
                tk.push(Int(k_id));
                tb.push(Int(b_id));
                let storage: Vec<f64> = values.iter().map(|v| v.re).collect();
                let damping: Vec<f64> = f
                    .iter()
                    .zip(&values)
                    .map(|(&fi, v)| v.im / (TAU * fi))
                    .collect();
                tables.push((k_id, storage));
                tables.push((b_id, damping));
            }
            None => {
                tk.push(Blank);
                tb.push(Blank);
            }
        }
    }
    card(out, "PBUSHT", &[tk, tb]);
    for (tid, y) in tables {
        let mut lines = vec![vec![Int(tid), Text("LINEAR"), Text("LINEAR")]];
        let mut values: Vec<Field> = f
            .iter()
            .zip(&y)
            .flat_map(|(&x, &y)| [Real(x), Real(y)])
            .collect();
        values.push(Text("ENDT"));
        let mut it = values.into_iter().peekable();
        while it.peek().is_some() {
            lines.push(it.by_ref().take(8).collect());
        }
        card(out, "TABLED1", &lines);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_fit_sixteen_columns_with_ten_digits() {
        assert_eq!(real(1.0), "1.000000000E0");
        assert_eq!(real(-123456.789), "-1.234567890E5");
        assert_eq!(real(-1.5e-100), "-1.50000000E-100");
        assert_eq!(real(0.0), "0.0");
        for v in [1e300, -1e-300, 3.0e7, std::f64::consts::PI] {
            let s = real(v);
            assert!(s.len() <= 16 && s.contains('.'), "{s}");
            let back: f64 = s.parse().unwrap();
            assert!((back - v).abs() <= 1e-9 * v.abs(), "{s}");
        }
    }

    #[test]
    fn large_field_cards_lay_out_small_field_lines() {
        use Field::*;
        let mut s = String::new();
        card(
            &mut s,
            "PBUSH",
            &[
                vec![
                    Int(7),
                    Text("K"),
                    Real(1.0),
                    Blank,
                    Blank,
                    Blank,
                    Blank,
                    Blank,
                ],
                vec![Blank, Text("B"), Real(2.0)],
            ],
        );
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(
            lines[0],
            "PBUSH*  7               K               1.000000000E0"
        );
        assert_eq!(lines.len(), 3, "{s}");
        assert_eq!(
            lines[2],
            "*                       B               2.000000000E0"
        );
    }
}
