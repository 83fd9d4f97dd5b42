//! Reading UFF dataset 58 records, ASCII (`58`) and binary (`58b`), as a
//! test lab's software or an FE post-processor writes them.
//!
//! A file is a sequence of datasets between `    -1` delimiter lines; the
//! datasets other than 58 (geometry 15 or 2411, units 164, header 151) are
//! skipped. Of a record the reader keeps what an FRF needs: function type,
//! response and reference points (entity name, node, direction), the
//! numerator's and denominator's specific data types (displacement,
//! velocity, acceleration, force), the abscissa and the complex values.
//!
//! Invariants: a record is read as a whole or refused with an error naming
//! the source, the record (its number among the file's 58 records) and
//! its line; a binary record's byte count is checked against its header
//! before any value is read; no more values are read than the header
//! states, and the work is bounded by the file's size.

use crate::error::ArgumentError;
use num_complex::Complex64;

/// One function read: a dataset 58 record.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadRecord {
    /// Its number among the file's dataset 58 records, from 1.
    pub number: usize,
    /// The 1-based line its `    58` header is on.
    pub line: usize,
    /// UFF function type (1 general, 4 FRF, 5 transmissibility, ...).
    pub function_type: i64,
    /// ID line 1 (the function's description).
    pub description: String,
    /// Response entity name, node and direction.
    pub response: (String, i64, i64),
    /// Reference (input) entity name, node and direction.
    pub reference: (String, i64, i64),
    /// Specific data type of the numerator (8 displacement, 11 velocity,
    /// 12 acceleration, 9 or 13 force, 0 unknown).
    pub numerator_type: i64,
    /// The numerator's unit label (record 9), trimmed.
    pub numerator_unit: String,
    /// Specific data type of the denominator (record 10).
    pub denominator_type: i64,
    /// The denominator's unit label, trimmed.
    pub denominator_unit: String,
    /// The abscissa (Hz for an FRF), one per value.
    pub abscissa: Vec<f64>,
    /// The ordinate (real data has a zero imaginary part).
    pub values: Vec<Complex64>,
}

/// Most values in one record (bounded work whatever the header claims).
pub const MAX_VALUES: usize = 10_000_000;

/// The file's lines with their byte offsets (the binary data sits between
/// lines, so the reader walks bytes).
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl<'a> Cursor<'a> {
    /// The next line (without its `\n` or `\r\n`) and its 1-based number.
    fn line(&mut self) -> Option<(usize, &'a str)> {
        if self.at >= self.bytes.len() {
            return None;
        }
        let rest = &self.bytes[self.at..];
        let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        self.at += (end + 1).min(rest.len());
        self.line += 1;
        let raw = &rest[..end];
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        // Non-UTF-8 text (a name in Latin-1) reads as `?`, never fails.
        Some((self.line, std::str::from_utf8(raw).unwrap_or("?")))
    }

    /// Whether a dataset's closing delimiter (after a line break or not)
    /// follows the next `n` bytes, and after it the end of the file or the
    /// next dataset's opening delimiter (so that the next dataset's opening
    /// is not taken for this one's closing).
    fn delimiter_after(&self, n: usize) -> bool {
        let Some(rest) = self.at.checked_add(n).and_then(|end| self.bytes.get(end..)) else {
            return false;
        };
        let rest = rest.strip_prefix(b"\r").unwrap_or(rest);
        let rest = rest.strip_prefix(b"\n").unwrap_or(rest);
        let mut lines = rest
            .split(|&b| b == b'\n')
            .map(<[u8]>::trim_ascii)
            .filter(|l| !l.is_empty());
        lines.next() == Some(b"-1") && lines.next().is_none_or(|l| l == b"-1")
    }

    /// `n` raw bytes, counting the newlines among them.
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let chunk = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        self.line += chunk.iter().filter(|&&b| b == b'\n').count();
        Some(chunk)
    }
}

fn is_delimiter(line: &str) -> bool {
    line.trim() == "-1"
}

/// Characters `from..to` of `line` (ASCII columns; short lines pad blank).
fn field(line: &str, from: usize, to: usize) -> &str {
    let to = to.min(line.len());
    if from >= to || !line.is_char_boundary(from) || !line.is_char_boundary(to) {
        return "";
    }
    line[from..to].trim()
}

/// Reads every dataset 58 record of `bytes` (`source` names it in errors).
pub fn read(bytes: &[u8], source: &str) -> Result<Vec<ReadRecord>, ArgumentError> {
    let mut cursor = Cursor {
        bytes,
        at: 0,
        line: 0,
    };
    let mut records = Vec::new();
    let fail = |line: usize, m: String| ArgumentError::new("frf", format!("{source}:{line}: {m}"));
    // Each dataset starts at a delimiter.
    while let Some((n, line)) = cursor.line() {
        if line.trim().is_empty() {
            continue;
        }
        if !is_delimiter(line) {
            return Err(fail(
                n,
                "expected `    -1`, the start of a dataset: not a universal file".into(),
            ));
        }
        // Consecutive delimiters (some writers double them) open nothing.
        let (n, header) = loop {
            match cursor.line() {
                Some((_, l)) if is_delimiter(l) => {}
                Some(found) => break found,
                None => return finish(records, source),
            }
        };
        let kind = field(header, 0, 6);
        let binary = header.get(6..7) == Some("b");
        if kind != "58" {
            // Skip another dataset, ASCII, to its closing delimiter (a
            // binary one other than 58b is skipped by its byte count).
            if binary {
                skip_binary(&mut cursor, header, n, source)?;
            }
            loop {
                match cursor.line() {
                    Some((_, l)) if is_delimiter(l) => break,
                    Some(_) => {}
                    None => {
                        return Err(fail(n, format!("dataset {kind} is not closed by `    -1`")))
                    }
                }
            }
            continue;
        }
        let number = records.len() + 1;
        let record = read_record(&mut cursor, header, binary, n, number)
            .map_err(|m| fail(n, format!("record {number} (dataset 58): {m}")))?;
        records.push(record);
    }
    finish(records, source)
}

/// `records`, unless there are none.
fn finish(records: Vec<ReadRecord>, source: &str) -> Result<Vec<ReadRecord>, ArgumentError> {
    if records.is_empty() {
        return Err(ArgumentError::new(
            "frf",
            format!("{source}: no dataset 58 (function at nodal DOF) records"),
        ));
    }
    Ok(records)
}

/// The binary header's byte order (little endian?) and byte count.
fn binary_header(header: &str) -> Result<(bool, usize), String> {
    let number = |from: usize, to: usize, what: &str| -> Result<i64, String> {
        field(header, from, to)
            .parse::<i64>()
            .map_err(|_| format!("the binary header's {what} is not a number: {header:?}"))
    };
    let little = match number(7, 13, "byte order")? {
        1 => true,
        2 => false,
        other => return Err(format!("byte order {other}: expected 1 (LSB) or 2 (MSB)")),
    };
    let format = number(13, 19, "floating-point format")?;
    if format != 2 {
        return Err(format!(
            "floating-point format {format}: only 2 (IEEE 754) is read"
        ));
    }
    let bytes = number(31, 43, "byte count")?;
    let bytes = usize::try_from(bytes).map_err(|_| format!("byte count {bytes} is negative"))?;
    Ok((little, bytes))
}

fn skip_binary(
    cursor: &mut Cursor<'_>,
    header: &str,
    n: usize,
    source: &str,
) -> Result<(), ArgumentError> {
    let fail = |m: String| ArgumentError::new("frf", format!("{source}:{n}: {m}"));
    let (_, count) = binary_header(header).map_err(fail)?;
    let lines = field(header, 19, 31).parse::<usize>().unwrap_or(0);
    for _ in 0..lines {
        cursor
            .line()
            .ok_or_else(|| fail("a binary dataset cut short".into()))?;
    }
    cursor
        .take(count)
        .ok_or_else(|| fail(format!("a binary dataset of {count} bytes cut short")))?;
    Ok(())
}

fn read_record(
    cursor: &mut Cursor<'_>,
    header: &str,
    binary: bool,
    header_line: usize,
    number: usize,
) -> Result<ReadRecord, String> {
    let binary_layout = if binary {
        Some(binary_header(header)?)
    } else {
        None
    };
    let mut text = Vec::with_capacity(11);
    for _ in 0..11 {
        let (n, l) = cursor.line().ok_or("cut short in its header")?;
        if is_delimiter(l) {
            return Err(format!("line {n}: the header ends before its 11 lines"));
        }
        text.push((n, l));
    }
    let int = |(n, l): (usize, &str), from: usize, to: usize, what: &str| -> Result<i64, String> {
        let f = field(l, from, to);
        if f.is_empty() {
            return Ok(0);
        }
        f.parse::<i64>()
            .map_err(|_| format!("line {n}: {what} {f:?} is not an integer"))
    };
    let real = |(n, l): (usize, &str), from: usize, to: usize, what: &str| -> Result<f64, String> {
        let f = field(l, from, to);
        if f.is_empty() {
            return Ok(0.0);
        }
        parse_number(f).ok_or_else(|| format!("line {n}: {what} {f:?} is not a finite number"))
    };
    let r6 = text[5];
    let function_type = int(r6, 0, 5, "the function type")?;
    let response = (
        field(r6.1, 31, 41).to_string(),
        int(r6, 41, 51, "the response node")?,
        int(r6, 51, 55, "the response direction")?,
    );
    let reference = (
        field(r6.1, 56, 66).to_string(),
        int(r6, 66, 76, "the reference node")?,
        int(r6, 76, 80, "the reference direction")?,
    );
    let r7 = text[6];
    let data_type = int(r7, 0, 10, "the ordinate data type")?;
    let count = int(r7, 10, 20, "the number of values")?;
    let even = int(r7, 20, 30, "the abscissa spacing")?;
    let (min, step) = (
        real(r7, 30, 43, "the abscissa minimum")?,
        real(r7, 43, 56, "the abscissa increment")?,
    );
    let count = usize::try_from(count)
        .ok()
        .filter(|&c| (1..=MAX_VALUES).contains(&c))
        .ok_or_else(|| format!("line {}: {count} values: expected 1 to {MAX_VALUES}", r7.0))?;
    let (complex, double) = match data_type {
        2 => (false, false),
        4 => (false, true),
        5 => (true, false),
        6 => (true, true),
        other => {
            return Err(format!(
                "line {}: ordinate data type {other}: expected 2, 4 (real) or 5, 6 (complex)",
                r7.0
            ))
        }
    };
    let even = match even {
        0 => false,
        1 => true,
        other => {
            return Err(format!(
                "line {}: abscissa spacing {other}: expected 0 (uneven) or 1 (even)",
                r7.0
            ))
        }
    };
    let (numerator_type, denominator_type) = (
        int(text[8], 0, 10, "the ordinate's data type")?,
        int(text[9], 0, 10, "the denominator's data type")?,
    );
    let unit = |(_, l): (usize, &str)| field(l, 47, 67).to_string();
    let per_value = if complex { 2 } else { 1 } + usize::from(!even);
    let numbers = match binary_layout {
        None => ascii_numbers(cursor, count * per_value, double, complex, even)?,
        Some((little, bytes)) => {
            // The values the header states fix the data's length; the
            // header's byte count is taken where the closing delimiter
            // follows it, else the length of the values stated (some
            // writers count one number per complex value), else refused.
            let size = if double { 8 } else { 4 };
            let stated = count * per_value * size;
            let single_x = count * (4 + (per_value - 1) * size);
            let candidates = [bytes, stated, single_x];
            let bytes = candidates
                .into_iter()
                .find(|&n| cursor.delimiter_after(n))
                .ok_or_else(|| {
                    format!(
                        "its binary data, closed by `    -1`, is neither the {bytes} bytes its \
                         header states nor the {stated} bytes of its {count} values"
                    )
                })?;
            let chunk = cursor
                .take(bytes)
                .ok_or_else(|| format!("its {bytes} bytes of binary data are cut short"))?;
            binary_numbers(chunk, count, per_value, (double, even), little)?
        }
    };
    if binary_layout.is_some() {
        // The closing delimiter follows the data (after a newline or not).
        match cursor.line() {
            Some((_, l)) if l.trim().is_empty() || is_delimiter(l) => {
                if l.trim().is_empty() {
                    let closed = cursor.line().is_some_and(|(_, l)| is_delimiter(l));
                    if !closed {
                        return Err("no `    -1` after its binary data".into());
                    }
                }
            }
            _ => return Err("no `    -1` after its binary data".into()),
        }
    }
    if let Some(bad) = numbers.iter().find(|v| !v.is_finite()) {
        return Err(format!("a value is not finite ({bad})"));
    }
    let mut abscissa = Vec::with_capacity(count);
    let mut values = Vec::with_capacity(count);
    for (i, chunk) in numbers.chunks_exact(per_value).enumerate() {
        let (x, y) = if even {
            (min + i as f64 * step, chunk)
        } else {
            (chunk[0], &chunk[1..])
        };
        abscissa.push(x);
        values.push(Complex64::new(y[0], if complex { y[1] } else { 0.0 }));
    }
    Ok(ReadRecord {
        number,
        line: header_line,
        function_type,
        description: text[0].1.trim().to_string(),
        response,
        reference,
        numerator_type,
        numerator_unit: unit(text[8]),
        denominator_type,
        denominator_unit: unit(text[9]),
        abscissa,
        values,
    })
}

/// A Fortran real: `1.5E+00`, `1.5D+00`, or `1.5-100` (a three-digit
/// exponent that took the `E`'s column).
fn parse_number(s: &str) -> Option<f64> {
    let t = s.replace(['D', 'd'], "E");
    if let Ok(v) = t.parse::<f64>() {
        return v.is_finite().then_some(v);
    }
    let split = t
        .char_indices()
        .skip(1)
        .find(|&(i, c)| (c == '-' || c == '+') && !t[..i].ends_with(['E', 'e']))?
        .0;
    let v = format!("{}E{}", &t[..split], &t[split..])
        .parse::<f64>()
        .ok()?;
    v.is_finite().then_some(v)
}

/// The ASCII data lines up to the closing delimiter: `expected` numbers,
/// separated by blanks, or in the format's fixed columns where they run
/// together.
fn ascii_numbers(
    cursor: &mut Cursor<'_>,
    expected: usize,
    double: bool,
    complex: bool,
    even: bool,
) -> Result<Vec<f64>, String> {
    let mut lines = Vec::new();
    let mut chars = 0usize;
    loop {
        let (n, l) = cursor.line().ok_or("no `    -1` after its data")?;
        if is_delimiter(l) {
            break;
        }
        chars += l.len();
        // Each number takes at least 2 characters: anything longer is not
        // the record the header states.
        if chars > 40 * expected + 80 {
            return Err(format!(
                "line {n}: more data than the {expected} numbers its header states"
            ));
        }
        lines.push((n, l));
    }
    // Sized by what was read (a header may claim more than a file holds).
    let mut numbers = Vec::with_capacity(expected.min(chars / 2 + 1));
    let by_blanks = lines
        .iter()
        .flat_map(|(_, l)| l.split_whitespace())
        .map(parse_number)
        .collect::<Option<Vec<f64>>>();
    if let Some(v) = by_blanks.filter(|v| v.len() == expected) {
        return Ok(v);
    }
    // Fixed columns: the abscissa of an uneven record in E13.5, values in
    // E13.5 (single) or E20.12 (double).
    let width = if double { 20 } else { 13 };
    let per_value = if complex { 2 } else { 1 };
    let pattern: Vec<usize> = if even {
        vec![width]
    } else {
        std::iter::once(13)
            .chain(std::iter::repeat_n(width, per_value))
            .collect()
    };
    let mut k = 0usize;
    for (n, l) in &lines {
        let mut at = 0;
        while at < l.len() {
            let w = pattern[k % pattern.len()];
            let f = field(l, at, at + w);
            if f.is_empty() {
                break;
            }
            numbers
                .push(parse_number(f).ok_or_else(|| format!("line {n}: {f:?} is not a number"))?);
            k += 1;
            at += w;
        }
    }
    if numbers.len() != expected {
        return Err(format!(
            "{} numbers in its data, its header states {expected}",
            numbers.len()
        ));
    }
    Ok(numbers)
}

/// The binary data: `count` values of `per_value` numbers, IEEE 754 in the
/// stated byte order; the abscissa of an uneven record single or double.
fn binary_numbers(
    chunk: &[u8],
    count: usize,
    per_value: usize,
    (double, even): (bool, bool),
    little: bool,
) -> Result<Vec<f64>, String> {
    let size = if double { 8 } else { 4 };
    // An uneven record's abscissa is a single-precision number in some
    // writers, of the ordinate's precision in others: the byte count says
    // which.
    let x_size = if chunk.len() == count * per_value * size {
        size
    } else if !even && double && chunk.len() == count * (4 + (per_value - 1) * size) {
        4
    } else {
        return Err(format!(
            "{} bytes of binary data for {count} values of {per_value} numbers of {size} bytes",
            chunk.len()
        ));
    };
    let read = |b: &[u8]| -> f64 {
        match (b.len(), little) {
            (4, true) => f32::from_le_bytes(b.try_into().expect("4 bytes")) as f64,
            (4, false) => f32::from_be_bytes(b.try_into().expect("4 bytes")) as f64,
            (_, true) => f64::from_le_bytes(b.try_into().expect("8 bytes")),
            (_, false) => f64::from_be_bytes(b.try_into().expect("8 bytes")),
        }
    };
    let mut numbers = Vec::with_capacity(count * per_value);
    let mut at = 0;
    for _ in 0..count {
        for j in 0..per_value {
            let w = if j == 0 && !even { x_size } else { size };
            numbers.push(read(&chunk[at..at + w]));
            at += w;
        }
    }
    Ok(numbers)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_numbers() {
        assert_eq!(parse_number("1.5E+00"), Some(1.5));
        assert_eq!(parse_number("-2.5D-03"), Some(-2.5e-3));
        assert_eq!(parse_number("-1.00000-120"), Some(-1e-120));
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number("1e999"), None);
    }
}
