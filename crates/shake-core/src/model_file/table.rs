//! Measured complex-stiffness tables in the model file: inline columns or a
//! CSV file, and the CSV reader (bounded: at most [`MAX_TABLE_FILE_BYTES`]
//! read and [`MAX_TABLE_POINTS`] rows).
//!
//! A table gives, at strictly increasing frequencies (Hz), either the
//! storage stiffness (N/m, or N m/rad for a rotation) and the loss angle
//! (degrees), or the real and imaginary parts of the complex stiffness. A
//! CSV file has a header naming its columns and stating the stiffness unit,
//! the same names as the identification input of `shake-cli fit-mount`:
//! `frequency_hz,storage_n_per_m,loss_angle_deg` or
//! `frequency_hz,real_n_per_m,imag_n_per_m`, with `n_per_mm`, `n_per_cm`,
//! `kn_per_m` or `kn_per_mm` in place of `n_per_m` ([`CSV_HEADERS`]). A CSV
//! file's numbers never take the model file's `units:`: the header says what
//! they are, and the bare legacy header `frequency_hz,real,imag` (N/m) is
//! refused in a model file whose stiffness unit is not N/m, where it would be
//! read 1000 times too soft or stiff without a word. Blank lines and lines
//! starting with `#` are skipped ([`crate::csv`] reads it). The values are
//! validated with the model (`crate::model`), where every error names the
//! field path, and for a CSV file its line.

use super::number;
use crate::csv;
use crate::error::ModelError;
use crate::text_file;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Largest table CSV file read, bytes (4 MiB).
pub const MAX_TABLE_FILE_BYTES: u64 = 4 * 1024 * 1024;

/// Header of a table CSV of storage stiffness (N/m) and loss angle (deg).
pub const STORAGE_LOSS_HEADER: &str = "frequency_hz,storage_n_per_m,loss_angle_deg";
/// Header of a table CSV of the real and imaginary parts (N/m).
pub const REAL_IMAG_HEADER: &str = "frequency_hz,real_n_per_m,imag_n_per_m";
/// The legacy header of real and imaginary parts, N/m without saying so:
/// accepted only where the model file's stiffness unit is N/m.
pub const BARE_REAL_IMAG_HEADER: &str = "frequency_hz,real,imag";

/// One accepted header of a stiffness table CSV: its text, the form of its
/// second and third columns, and the factor that takes its stiffness
/// columns to N/m (exact powers of ten: one correctly rounded product).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvHeader {
    /// The header line, comma-separated column names.
    pub text: &'static str,
    /// Storage and loss angle, or real and imaginary parts.
    pub form: TableForm,
    /// N/m per unit of the stiffness columns.
    pub to_n_per_m: f64,
    /// The header states its unit (false only for [`BARE_REAL_IMAG_HEADER`]).
    pub states_unit: bool,
}

const fn header(text: &'static str, form: TableForm, to_n_per_m: f64) -> CsvHeader {
    CsvHeader {
        text,
        form,
        to_n_per_m,
        states_unit: true,
    }
}

/// Every accepted header (the first two are the SI ones a file is written with).
pub const CSV_HEADERS: [CsvHeader; 11] = [
    header(STORAGE_LOSS_HEADER, TableForm::StorageLoss, 1.0),
    header(REAL_IMAG_HEADER, TableForm::RealImag, 1.0),
    header(
        "frequency_hz,storage_n_per_mm,loss_angle_deg",
        TableForm::StorageLoss,
        1e3,
    ),
    header(
        "frequency_hz,storage_n_per_cm,loss_angle_deg",
        TableForm::StorageLoss,
        1e2,
    ),
    header(
        "frequency_hz,storage_kn_per_m,loss_angle_deg",
        TableForm::StorageLoss,
        1e3,
    ),
    header(
        "frequency_hz,storage_kn_per_mm,loss_angle_deg",
        TableForm::StorageLoss,
        1e6,
    ),
    header(
        "frequency_hz,real_n_per_mm,imag_n_per_mm",
        TableForm::RealImag,
        1e3,
    ),
    header(
        "frequency_hz,real_n_per_cm,imag_n_per_cm",
        TableForm::RealImag,
        1e2,
    ),
    header(
        "frequency_hz,real_kn_per_m,imag_kn_per_m",
        TableForm::RealImag,
        1e3,
    ),
    header(
        "frequency_hz,real_kn_per_mm,imag_kn_per_mm",
        TableForm::RealImag,
        1e6,
    ),
    CsvHeader {
        text: BARE_REAL_IMAG_HEADER,
        form: TableForm::RealImag,
        to_n_per_m: 1.0,
        states_unit: false,
    },
];

/// The texts of [`CSV_HEADERS`], in order (for [`crate::csv::Format`]).
pub const CSV_HEADER_TEXTS: [&str; 11] = {
    let mut t = [""; 11];
    let mut i = 0;
    while i < CSV_HEADERS.len() {
        t[i] = CSV_HEADERS[i].text;
        i += 1;
    }
    t
};

/// The accepted headers in a sentence, for messages.
pub fn csv_headers_described() -> String {
    format!(
        "`{STORAGE_LOSS_HEADER}` or `{REAL_IMAG_HEADER}` (or with n_per_mm, n_per_cm, \
         kn_per_m or kn_per_mm in place of n_per_m)"
    )
}

/// Most points of one table (inline or CSV).
pub const MAX_TABLE_POINTS: usize = 100_000;

/// What a table does outside its frequency range (`extrapolate:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExtrapolateFile {
    /// A frequency outside the table is an error (the default).
    Error,
    /// The end values hold outside the table.
    Hold,
}

/// A measured complex stiffness against frequency: `file`, or inline
/// `frequency_hz` with `storage` and `loss_angle_deg`, or with `real` and `imag`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableFile {
    /// CSV file, relative to the model file's directory or absolute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Hz, strictly increasing.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub frequency_hz: Option<Vec<f64>>,
    /// Storage stiffness, N/m (N m/rad), `> 0`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub storage: Option<Vec<f64>>,
    /// Loss angle, degrees, `0 <= delta < 90`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub loss_angle_deg: Option<Vec<f64>>,
    /// Real part, N/m (N m/rad), `> 0`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub real: Option<Vec<f64>>,
    /// Imaginary part, N/m (N m/rad), `>= 0`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "number::optional_list"
    )]
    pub imag: Option<Vec<f64>>,
    /// Outside the range: `error` (default) or `hold`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extrapolate: Option<ExtrapolateFile>,
}

/// `mounts[i].measured`: a table per local axis (each optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredAxesFile {
    /// Along u.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub u: Option<TableFile>,
    /// Along v.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v: Option<TableFile>,
    /// Along w.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w: Option<TableFile>,
}

impl MeasuredAxesFile {
    /// The three axes' tables, u, v, w.
    pub fn axes(&self) -> [Option<&TableFile>; 3] {
        [self.u.as_ref(), self.v.as_ref(), self.w.as_ref()]
    }
}

/// How a table's second and third columns are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableForm {
    /// Storage stiffness and loss angle, degrees.
    StorageLoss,
    /// Real and imaginary parts.
    RealImag,
}

/// A table's columns as read, not yet validated, with where each row came
/// from (for messages).
#[derive(Debug, Clone, PartialEq)]
pub struct TableColumns {
    /// The form of `a` and `b`.
    pub form: TableForm,
    /// Hz.
    pub frequency_hz: Vec<f64>,
    /// Storage or real part.
    pub a: Vec<f64>,
    /// Loss angle (degrees) or imaginary part.
    pub b: Vec<f64>,
    /// Per row, the CSV line (1-based); empty for an inline table.
    pub csv_lines: Vec<usize>,
    /// The CSV file read, if any.
    pub csv: Option<PathBuf>,
    /// The CSV file's header (`None` for an inline table). Stiffness
    /// columns are in N/m whatever it said.
    pub csv_header: Option<CsvHeader>,
}

impl TableColumns {
    /// The names of the three columns in the model file (inline) or CSV.
    pub fn names(&self) -> [&'static str; 3] {
        match (self.form, self.csv_header) {
            (_, Some(h)) => {
                let mut names = h.text.split(',');
                [(); 3].map(|()| names.next().unwrap_or(""))
            }
            (TableForm::StorageLoss, None) => ["frequency_hz", "storage", "loss_angle_deg"],
            (TableForm::RealImag, None) => ["frequency_hz", "real", "imag"],
        }
    }
}

/// Where a model file's table CSVs are read and what unit the file's own
/// stiffness numbers are in.
#[derive(Debug, Clone, Copy, Default)]
pub struct CsvContext<'a> {
    /// The model file's directory (relative `file:` paths resolve there).
    pub base_dir: Option<&'a Path>,
    /// The model file's stiffness unit when it is not N/m (e.g. `N/mm`).
    pub stiffness_unit: Option<&'a str>,
}

/// The columns of table `t` at field path `path`: inline, or read from its
/// CSV file relative to `csv.base_dir`. Errors name `path` (and, for a CSV,
/// the file and its line). A CSV with the bare header
/// `frequency_hz,real,imag` is refused unless the file's stiffness unit is
/// N/m.
pub fn columns(t: &TableFile, path: &str, csv: CsvContext<'_>) -> Result<TableColumns, ModelError> {
    let inline = [
        ("frequency_hz", t.frequency_hz.is_some()),
        ("storage", t.storage.is_some()),
        ("loss_angle_deg", t.loss_angle_deg.is_some()),
        ("real", t.real.is_some()),
        ("imag", t.imag.is_some()),
    ];
    if let Some(file) = &t.file {
        if let Some((name, _)) = inline.iter().find(|(_, given)| *given) {
            return Err(ModelError::new(
                format!("{path}.{name}"),
                "give the table either as `file` or inline, not both",
            ));
        }
        return read_csv(file, &format!("{path}.file"), csv);
    }
    let form = match (
        t.storage.is_some() || t.loss_angle_deg.is_some(),
        t.real.is_some() || t.imag.is_some(),
    ) {
        (true, true) => {
            return Err(ModelError::new(
                path,
                "give storage and loss_angle_deg, or real and imag, not both forms",
            ))
        }
        (true, false) => TableForm::StorageLoss,
        (false, true) => TableForm::RealImag,
        (false, false) => {
            return Err(ModelError::new(
                path,
                "a table needs `file`, or frequency_hz with storage and loss_angle_deg \
                 (or with real and imag)",
            ))
        }
    };
    let (an, bn, a, b) = match form {
        TableForm::StorageLoss => ("storage", "loss_angle_deg", &t.storage, &t.loss_angle_deg),
        TableForm::RealImag => ("real", "imag", &t.real, &t.imag),
    };
    let need = |name: &str, v: &Option<Vec<f64>>| {
        v.clone()
            .ok_or_else(|| ModelError::new(format!("{path}.{name}"), "required field is missing"))
    };
    let frequency_hz = need("frequency_hz", &t.frequency_hz)?;
    let (a, b) = (need(an, a)?, need(bn, b)?);
    for (name, v) in [("frequency_hz", &frequency_hz), (an, &a), (bn, &b)] {
        if v.len() != frequency_hz.len() {
            return Err(ModelError::new(
                format!("{path}.{name}"),
                format!(
                    "has {} values, frequency_hz has {}: the columns must be as long",
                    v.len(),
                    frequency_hz.len()
                ),
            ));
        }
        if v.len() > MAX_TABLE_POINTS {
            return Err(ModelError::new(
                format!("{path}.{name}"),
                format!("at most {MAX_TABLE_POINTS} points, got {}", v.len()),
            ));
        }
    }
    Ok(TableColumns {
        form,
        frequency_hz,
        a,
        b,
        csv_lines: Vec::new(),
        csv: None,
        csv_header: None,
    })
}

/// The rows of a numeric CSV named by the `file` field at `path` of a model
/// file (relative to `base_dir`), read bounded ([`MAX_TABLE_FILE_BYTES`],
/// [`MAX_TABLE_POINTS`] rows). `headers` are the accepted headers, described
/// for messages by `described`. Every error names `path`, the file and its
/// line.
pub(super) struct CsvRows {
    /// The file read.
    pub full: PathBuf,
    /// Index of its header in `headers`.
    pub header: usize,
    /// Its data rows.
    pub rows: Vec<csv::Row>,
}

/// Reads the CSV `file` of field `path` (see [`CsvRows`]).
pub(super) fn read_rows(
    file: &str,
    path: &str,
    base_dir: Option<&Path>,
    headers: &[&str],
    described: &str,
) -> Result<CsvRows, ModelError> {
    let given = Path::new(file);
    let full = if given.is_absolute() {
        given.to_path_buf()
    } else {
        match base_dir {
            Some(dir) => dir.join(given),
            None => {
                return Err(ModelError::new(
                    path,
                    format!(
                        "`{file}` is a relative path, and this model was not read from a file, \
                         so there is no directory to resolve it in: give an absolute path, or \
                         read the model from its file"
                    ),
                ))
            }
        }
    };
    let cannot = |e: std::io::Error| {
        ModelError::new(
            path,
            format!("cannot read table file {}: {e}", full.display()),
        )
    };
    let at = |line: usize, message: String| {
        ModelError::new(path, format!("{} line {line}: {message}", full.display()))
    };
    let text = text_file::read_text(&full, MAX_TABLE_FILE_BYTES).map_err(|e| match e {
        text_file::ReadError::Open(e) | text_file::ReadError::Read(e) => cannot(e),
        text_file::ReadError::TooLarge => ModelError::new(
            path,
            format!(
                "table file {} is larger than the limit of {MAX_TABLE_FILE_BYTES} bytes (4 MiB)",
                full.display()
            ),
        ),
        text_file::ReadError::NotUtf8 { offset, line } => at(
            line,
            format!("not UTF-8 text: invalid byte at offset {offset}"),
        ),
    })?;
    let format = csv::Format {
        headers,
        skip_blank_and_comments: true,
        max_rows: MAX_TABLE_POINTS,
    };
    let error = |e: csv::CsvError| match e {
        csv::CsvError::NoHeader => ModelError::new(
            path,
            format!("table file {} is empty: no header", full.display()),
        ),
        csv::CsvError::Header { line, text } => at(
            line,
            format!(
                "the header must be {described}, got {}",
                crate::error::quote_found(&text)
            ),
        ),
        csv::CsvError::TooManyRows { line } => at(line, format!("at most {MAX_TABLE_POINTS} rows")),
        csv::CsvError::Fields { line, got, .. } => at(
            line,
            format!(
                "expected {} comma-separated values, got {got}",
                headers.first().map_or(0, |h| h.split(',').count())
            ),
        ),
        csv::CsvError::NotANumber { line, text, .. } => at(
            line,
            format!("{} is not a number", crate::error::quote_found(&text)),
        ),
        csv::CsvError::NotFinite {
            line, name, value, ..
        } => at(line, format!("{name} must be a finite number, got {value}")),
    };
    let rows = csv::rows(&text, &format).map_err(error)?;
    let header = rows.header();
    let rows = rows
        .map(|r| r.map_err(error))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CsvRows { full, header, rows })
}

/// Reads a table CSV (see the module docs); `path` is the `file` field.
fn read_csv(file: &str, path: &str, csv: CsvContext<'_>) -> Result<TableColumns, ModelError> {
    let CsvRows { full, header, rows } = read_rows(
        file,
        path,
        csv.base_dir,
        &CSV_HEADER_TEXTS,
        &csv_headers_described(),
    )?;
    let at = |line: usize, message: String| {
        ModelError::new(path, format!("{} line {line}: {message}", full.display()))
    };
    let header = CSV_HEADERS[header];
    if let (false, Some(unit)) = (header.states_unit, csv.stiffness_unit) {
        return Err(at(
            1,
            format!(
                "the header `{BARE_REAL_IMAG_HEADER}` does not state a unit, and this model file's \
                 stiffness unit is {unit}; a CSV's numbers never take the file's units: name the \
                 unit in the header, e.g. `frequency_hz,real_n_per_mm,imag_n_per_mm` \
                 (or `{REAL_IMAG_HEADER}`)"
            ),
        ));
    }
    let form = header.form;
    let b_scale = match form {
        TableForm::StorageLoss => 1.0,
        TableForm::RealImag => header.to_n_per_m,
    };
    let mut cols = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for row in rows {
        cols.0.push(row.values[0]);
        cols.1.push(row.values[1] * header.to_n_per_m);
        cols.2.push(row.values[2] * b_scale);
        cols.3.push(row.line);
    }
    Ok(TableColumns {
        form,
        frequency_hz: cols.0,
        a: cols.1,
        b: cols.2,
        csv_lines: cols.3,
        csv: Some(full),
        csv_header: Some(header),
    })
}
