//! Numeric CSV input files: a header naming the columns, then one row of
//! finite numbers per line (`--profile road.csv`: `distance_m,left_m,right_m`;
//! `--road-table psd.csv`: `n_cycles_per_m,gd_m3`).
//!
//! Lines starting with `#` and blank lines are skipped. The header must be
//! exactly the expected column names (spaces around a name are allowed).
//! Every error is bad input (exit 2) and names the file and line, and the
//! column for a bad number. Bounded input, bounded work: the file may hold
//! at most [`MAX_TABLE_FILE_BYTES`] and [`MAX_TABLE_ROWS`] rows. What the
//! numbers must satisfy (increasing distance, positive PSD, ...) is checked
//! by shake-core, which names the argument. The reading is
//! `shake_core::csv`'s; this module words its errors.

use crate::error::{CliError, Result};
use shake_core::{csv, text_file};
use std::path::Path;

/// Largest input table read, bytes (64 MiB: about two million rows of three
/// numbers).
pub const MAX_TABLE_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// The command-line name of standard input, as an input file.
pub const STDIN: &str = "-";

/// How standard input is named in messages.
pub const STDIN_SHOWN: &str = "<stdin>";

/// `path` as messages show it (`<stdin>` for `-`).
pub fn shown(path: &Path) -> String {
    if path.as_os_str() == STDIN {
        STDIN_SHOWN.to_string()
    } else {
        path.display().to_string()
    }
}

/// Most data rows accepted.
pub const MAX_TABLE_ROWS: usize = 2_000_000;

/// The columns of a table, in header order.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// One vector per column, each with one value per data row.
    pub columns: Vec<Vec<f64>>,
    /// The 1-based file line of each data row.
    pub lines: Vec<usize>,
}

impl Table {
    /// A core error about this table's values, from `source`, with the
    /// `columns` it was read with: an argument `NAME[i]` (entry `i` of the
    /// column the core calls `NAME`, the first part of the header's column
    /// name) becomes `source:LINE: COLUMN: message`; any other names the file.
    pub fn error(&self, source: &str, columns: &[&str], e: shake_core::ArgumentError) -> CliError {
        let source = crate::error::printable(source);
        let entry = e.argument.strip_suffix(']').and_then(|a| a.split_once('['));
        if let Some((name, i)) = entry {
            let line = i.parse::<usize>().ok().and_then(|i| self.lines.get(i));
            let column = columns
                .iter()
                .find(|c| c.split('_').next() == Some(name))
                .copied()
                .unwrap_or(name);
            if let Some(line) = line {
                return CliError::Input(format!("{source}:{line}: {column}: {}", e.message));
            }
        }
        CliError::Input(format!("{source}: {e}"))
    }
}

/// Reads `path`, whose header must be `columns` (comma-separated).
pub fn read_table(path: &Path, columns: &[&str]) -> Result<Table> {
    let shown = shown(path);
    let text = read_text(path, &shown, MAX_TABLE_FILE_BYTES)?;
    parse_table(&text, &shown, columns)
}

/// Reads `path` (`shown` in messages) as UTF-8 text of at most `max_bytes`
/// (a whole number of MiB); `-` is standard input. Every failure is bad
/// input.
pub fn read_text(path: &Path, shown: &str, max_bytes: u64) -> Result<String> {
    let read = if path.as_os_str() == STDIN {
        text_file::read_stdin(max_bytes)
    } else {
        text_file::read_text(path, max_bytes)
    };
    read.map_err(|e| {
        CliError::Input(match e {
            text_file::ReadError::Open(e) | text_file::ReadError::Read(e) => {
                format!("cannot read {shown}: {e}")
            }
            text_file::ReadError::TooLarge => format!(
                "{shown}: larger than the limit of {max_bytes} bytes ({} MiB)",
                max_bytes >> 20
            ),
            text_file::ReadError::NotUtf8 { offset, .. } => {
                format!("{shown}: not UTF-8 text (invalid byte at offset {offset})")
            }
        })
    })
}

/// Parses `text` (from `source`, for messages) with header `columns`.
pub fn parse_table(text: &str, source: &str, columns: &[&str]) -> Result<Table> {
    let expected = columns.join(",");
    let bad = |line: usize, what: String| CliError::Input(format!("{source}:{line}: {what}"));
    let format = csv::Format {
        headers: &[&expected],
        skip_blank_and_comments: true,
        max_rows: MAX_TABLE_ROWS,
    };
    let error = |e: csv::CsvError| match e {
        csv::CsvError::NoHeader => {
            CliError::Input(format!("{source}: no header line; expected `{expected}`"))
        }
        csv::CsvError::Header { line, text } => bad(
            line,
            format!(
                "header must be `{expected}`, got {}",
                shake_core::error::quote_found(&text)
            ),
        ),
        csv::CsvError::TooManyRows { line } => bad(
            line,
            format!("more than the limit of {MAX_TABLE_ROWS} data rows"),
        ),
        csv::CsvError::Fields { line, got, .. } => bad(
            line,
            format!(
                "expected {} comma-separated numbers ({expected}), got {got} fields",
                columns.len()
            ),
        ),
        csv::CsvError::NotANumber {
            line, name, text, ..
        } => bad(
            line,
            format!(
                "{name}: {} is not a number",
                shake_core::error::quote_found(&text)
            ),
        ),
        csv::CsvError::NotFinite {
            line, name, text, ..
        } => bad(line, format!("{name}: must be finite, got {text}")),
    };
    let mut out = vec![Vec::new(); columns.len()];
    let mut lines = Vec::new();
    for row in csv::rows(text, &format).map_err(error)? {
        let row = row.map_err(error)?;
        lines.push(row.line);
        for (v, column) in row.values.into_iter().zip(out.iter_mut()) {
            column.push(v);
        }
    }
    Ok(Table {
        columns: out,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const COLS: [&str; 3] = ["distance_m", "left_m", "right_m"];

    fn err(text: &str) -> String {
        parse_table(text, "road.csv", &COLS)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn reads_columns_skipping_comments_and_blank_lines() {
        let t = parse_table(
            "# measured\ndistance_m, left_m ,right_m\r\n0,0.001,-0.002\n\n1.5,2e-3,0\n",
            "road.csv",
            &COLS,
        )
        .unwrap();
        assert_eq!(
            t.columns,
            vec![vec![0.0, 1.5], vec![0.001, 0.002], vec![-0.002, 0.0]]
        );
    }

    #[test]
    fn errors_name_the_file_line_and_column() {
        assert_eq!(
            err("distance_m,left_m,right_m\n0,0,0\n1,x,0\n"),
            "road.csv:3: left_m: `x` is not a number"
        );
        assert_eq!(
            err("distance_m,left_m,right_m\n0,NaN,0\n"),
            "road.csv:2: left_m: must be finite, got NaN"
        );
        assert!(err("distance_m,left_m\n").starts_with("road.csv:1: header must be"));
        assert!(err("distance_m,left_m,right_m\n0,0\n").contains("got 2 fields"));
        assert!(err("# only a comment\n").contains("no header line"));
    }
}
