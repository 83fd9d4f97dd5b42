//! Excitation amplitude against engine speed, read from a CSV file
//! (`--torque-table`, `--force-table`): a header `rpm,amplitude`, then one
//! row per engine speed, rpm positive and strictly ascending, amplitude
//! finite and not negative (N m for a torque, N for a force). The core
//! interpolates it linearly in rpm and checks that it covers the rpm range.
//!
//! Parsing is strict: every problem is bad input naming the file and line
//! (`torque.csv:4: amplitude `x` is not a number`), and the file's size and
//! row count are capped, so a bad path (`/dev/zero`) costs bounded work
//! (the reading is `shake_core::csv`'s; this module words its errors).

use crate::error::{CliError, Result};
use crate::output::format::Num;
use shake_core::error::quote_found;
use shake_core::{csv, text_file};
use std::path::Path;

/// The header the file must start with.
pub const HEADER: &str = "rpm,amplitude";
/// Largest file accepted, bytes.
pub const MAX_BYTES: u64 = 8 << 20;
/// Most rows accepted.
pub const MAX_ROWS: usize = 100_000;

/// A parsed table: engine speeds (rpm, ascending) and amplitudes.
#[derive(Debug, Clone, PartialEq)]
pub struct AmplitudeTable {
    /// Engine speeds, rpm, > 0, strictly ascending.
    pub rpm: Vec<f64>,
    /// Amplitudes at those speeds (N m or N), finite, >= 0.
    pub amplitude: Vec<f64>,
}

/// Reads and parses the table at `path` (`flag` names the option in messages).
pub fn read(path: &Path, flag: &str) -> Result<AmplitudeTable> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(CliError::Input(format!(
            "{flag}: {shown} is a directory, not a CSV file"
        )));
    }
    let text = text_file::read_text(path, MAX_BYTES).map_err(|e| {
        CliError::Input(match e {
            text_file::ReadError::Open(e) => format!("{flag}: cannot open {shown}: {e}"),
            text_file::ReadError::Read(e) => format!("{flag}: cannot read {shown}: {e}"),
            text_file::ReadError::TooLarge => format!(
                "{flag}: {shown} is larger than {} MiB, too large for an amplitude table",
                MAX_BYTES >> 20
            ),
            text_file::ReadError::NotUtf8 { offset, .. } => {
                format!("{flag}: {shown} is not UTF-8 text (invalid byte at offset {offset})")
            }
        })
    })?;
    parse(&text).map_err(|(line, message)| match line {
        Some(line) => CliError::Input(format!("{shown}:{line}: {message}")),
        None => CliError::Input(format!("{shown}: {message}")),
    })
}

/// Parses the text of a table; an error is `(1-based line, message)`.
pub fn parse(text: &str) -> std::result::Result<AmplitudeTable, (Option<usize>, String)> {
    let format = csv::Format {
        headers: &[HEADER],
        skip_blank_and_comments: false,
        max_rows: MAX_ROWS,
    };
    let error = |e: csv::CsvError| match e {
        csv::CsvError::NoHeader => (None, format!("empty file; expected the header `{HEADER}`")),
        csv::CsvError::Header { line, text } => (
            Some(line),
            format!("expected the header `{HEADER}`, got {}", quote_found(&text)),
        ),
        csv::CsvError::TooManyRows { line } => (Some(line), format!("more than {MAX_ROWS} rows")),
        csv::CsvError::Fields { line, text, .. } if text.trim().is_empty() => (
            Some(line),
            format!("empty line; every line after the header is `{HEADER}`"),
        ),
        csv::CsvError::Fields { line, got, text } => (
            Some(line),
            format!(
                "expected 2 fields `{HEADER}`, got {got}: {}",
                quote_found(&text)
            ),
        ),
        csv::CsvError::NotANumber {
            line, name, text, ..
        } => (
            Some(line),
            format!("{name} {} is not a number", quote_found(&text)),
        ),
        csv::CsvError::NotFinite {
            line, name, text, ..
        } => (Some(line), format!("{name} must be finite, got {text}")),
    };
    let mut table = AmplitudeTable {
        rpm: Vec::new(),
        amplitude: Vec::new(),
    };
    for row in csv::rows(text, &format).map_err(error)? {
        let row = row.map_err(error)?;
        let err = |m: String| Err((Some(row.line), m));
        let (rpm, amplitude) = (row.values[0], row.values[1]);
        if rpm <= 0.0 {
            return err(format!("rpm must be > 0, got {}", Num(rpm)));
        }
        if let Some(&last) = table.rpm.last() {
            if rpm <= last {
                return err(format!(
                    "rpm must be strictly ascending, got {} after {}",
                    Num(rpm),
                    Num(last)
                ));
            }
        }
        if amplitude < 0.0 {
            return err(format!("amplitude must be >= 0, got {}", Num(amplitude)));
        }
        table.rpm.push(rpm);
        table.amplitude.push(amplitude);
    }
    if table.rpm.is_empty() {
        return Err((None, format!("no rows after the header `{HEADER}`")));
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> (Option<usize>, String) {
        parse(text).unwrap_err()
    }

    #[test]
    fn a_table() {
        let t = parse("rpm,amplitude\n600,40\n 800 , 55.5\r\n3000,70\n").unwrap();
        assert_eq!(t.rpm, [600.0, 800.0, 3000.0]);
        assert_eq!(t.amplitude, [40.0, 55.5, 70.0]);
        // A byte-order mark and no final newline are fine.
        let t = parse("\u{feff}rpm,amplitude\n600,1").unwrap();
        assert_eq!(t.rpm, [600.0]);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(err("").1, "empty file; expected the header `rpm,amplitude`");
        assert_eq!(err("rpm,torque\n600,1").0, Some(1));
        assert_eq!(
            err("rpm,amplitude\n600,1\n700,x\n"),
            (Some(3), "amplitude `x` is not a number".into())
        );
        assert_eq!(
            err("rpm,amplitude\n600,NaN\n"),
            (Some(2), "amplitude must be finite, got NaN".into())
        );
        assert_eq!(
            err("rpm,amplitude\n0,1\n"),
            (Some(2), "rpm must be > 0, got 0".into())
        );
        assert_eq!(
            err("rpm,amplitude\n700,1\n600,1\n"),
            (
                Some(3),
                "rpm must be strictly ascending, got 600 after 700".into()
            )
        );
        assert_eq!(
            err("rpm,amplitude\n700,-1\n"),
            (Some(2), "amplitude must be >= 0, got -1".into())
        );
        assert_eq!(err("rpm,amplitude\n700,1,2\n").0, Some(2));
        assert_eq!(err("rpm,amplitude\n700,1\n\n800,1\n").0, Some(3));
        assert_eq!(
            err("rpm,amplitude\n").1,
            "no rows after the header `rpm,amplitude`"
        );
    }

    #[test]
    fn rows_are_capped() {
        let mut text = String::from("rpm,amplitude\n");
        for i in 0..=MAX_ROWS {
            text.push_str(&format!("{},1\n", i + 1));
        }
        assert_eq!(
            err(&text),
            (Some(MAX_ROWS + 2), format!("more than {MAX_ROWS} rows"))
        );
    }
}
