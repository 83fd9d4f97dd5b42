//! Designs of experiments: which designs a study evaluates.
//!
//! A design is one value per parameter; a design array is row-major,
//! `n_designs x n_params`. Each generator is bounded by [`MAX_DESIGNS`].
//!
//! **Full factorial.** Parameter `j` takes `L_j >= 2` levels evenly spaced
//! over its bounds, `x_jk = lo_j + k (hi_j - lo_j) / (L_j - 1)`, `k = 0..L_j`
//! (both bounds exactly); the designs are every combination, `prod_j L_j`
//! rows, the last parameter varying fastest.
//!
//! **Latin hypercube** of `n` designs. Each parameter's range is cut into `n`
//! strata of equal width; for each parameter, an independent random
//! permutation `pi_j` of `0..n` gives design `i` the stratum `pi_j(i)` and a
//! uniform point inside it, `x_ij = lo_j + (pi_j(i) + u_ij) (hi_j - lo_j) / n`,
//! `0 <= u_ij < 1`. So every stratum of every parameter holds exactly one
//! design. Random numbers: ChaCha8 (`rand_chacha`) seeded by
//! `seed_from_u64(seed)`; uniform `u = (bits >> 11) 2^-53`; each permutation
//! by Fisher-Yates with unbiased integers (rejection sampling of
//! `next_u64`), parameter by parameter, then the `u_ij` design by design.
//! Only integer operations and one multiply-add per value: the same designs,
//! bit for bit, on every platform.
//!
//! **Design table**: a CSV whose header names the study's parameter paths
//! (each once, any order) and whose rows are the designs, read by the one
//! strict CSV reader ([`crate::csv`]: finite numbers only, `#` comments and
//! blank lines skipped), at most [`MAX_DESIGNS`] rows. The columns are put in
//! the study's parameter order. The numbers are whatever the caller says
//! they are (SI values, or factors of the base values under `scale`).

use super::Parameter;
use crate::csv::{self, CsvError, Format};
use crate::error::{ArgumentError, Hz};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Most designs one design of experiments may produce (full factorial,
/// Latin hypercube, or rows of a table): a million, about 100 s of
/// evaluation at 10 000 designs per second.
pub const MAX_DESIGNS: usize = 1_000_000;

/// Checks bounds: finite, `lo <= hi` (`lo == hi` fixes the parameter).
/// Errors name the entry, `bounds[j]`.
pub fn check_bounds(bounds: &[(f64, f64)]) -> Result<(), ArgumentError> {
    if bounds.is_empty() {
        return Err(ArgumentError::new("bounds", "no parameters"));
    }
    for (j, &(lo, hi)) in bounds.iter().enumerate() {
        if !lo.is_finite() || !hi.is_finite() {
            return Err(ArgumentError::new(
                format!("bounds[{j}]"),
                format!("must be finite, got [{}, {}]", Hz(lo), Hz(hi)),
            ));
        }
        if lo > hi {
            return Err(ArgumentError::new(
                format!("bounds[{j}]"),
                format!("lower bound {} is above upper bound {}", Hz(lo), Hz(hi)),
            ));
        }
    }
    Ok(())
}

/// Every combination of `levels[j]` evenly spaced values of each parameter
/// over `bounds[j]` (module docs), row-major, last parameter fastest.
pub fn full_factorial(bounds: &[(f64, f64)], levels: &[usize]) -> Result<Vec<f64>, ArgumentError> {
    check_bounds(bounds)?;
    if levels.len() != bounds.len() {
        return Err(ArgumentError::new(
            "levels",
            format!("{} entries for {} parameters", levels.len(), bounds.len()),
        ));
    }
    let mut n: usize = 1;
    for (j, &l) in levels.iter().enumerate() {
        if l < 2 {
            return Err(ArgumentError::new(
                format!("levels[{j}]"),
                format!("must be at least 2, got {l}"),
            ));
        }
        n = match n.checked_mul(l) {
            Some(n) if n <= MAX_DESIGNS => n,
            _ => {
                return Err(ArgumentError::new(
                    "levels",
                    format!("the full factorial has more than {MAX_DESIGNS} designs"),
                ))
            }
        };
    }
    let p = bounds.len();
    let mut designs = vec![0.0; n * p];
    for (i, row) in designs.chunks_exact_mut(p).enumerate() {
        let mut rest = i;
        for j in (0..p).rev() {
            let k = rest % levels[j];
            rest /= levels[j];
            row[j] = level(bounds[j], k, levels[j]);
        }
    }
    Ok(designs)
}

/// Level `k` of `l` over `(lo, hi)`: both ends exact.
fn level((lo, hi): (f64, f64), k: usize, l: usize) -> f64 {
    if k == l - 1 {
        hi
    } else {
        lo + (hi - lo) * (k as f64 / (l - 1) as f64)
    }
}

/// `n` designs, one per stratum per parameter (module docs), seeded.
pub fn latin_hypercube(
    bounds: &[(f64, f64)],
    n: usize,
    seed: u64,
) -> Result<Vec<f64>, ArgumentError> {
    check_bounds(bounds)?;
    if n == 0 {
        return Err(ArgumentError::new("n", "must be at least 1, got 0"));
    }
    if n > MAX_DESIGNS {
        return Err(ArgumentError::new(
            "n",
            format!("must be at most {MAX_DESIGNS}, got {n}"),
        ));
    }
    let p = bounds.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut strata: Vec<Vec<usize>> = Vec::with_capacity(p);
    for _ in 0..p {
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let k = below(&mut rng, i as u64 + 1) as usize;
            perm.swap(i, k);
        }
        strata.push(perm);
    }
    let mut designs = vec![0.0; n * p];
    for (i, row) in designs.chunks_exact_mut(p).enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            let (lo, hi) = bounds[j];
            let t = (strata[j][i] as f64 + u) / n as f64;
            // Rounding could put `t` at 1 exactly; keep it inside the range.
            *x = (lo + t * (hi - lo)).min(hi);
        }
    }
    Ok(designs)
}

/// A uniform integer in `0..m` (`m >= 1`), unbiased: rejection of the top
/// partial block of `u64`.
fn below(rng: &mut ChaCha8Rng, m: u64) -> u64 {
    let zone = u64::MAX - (u64::MAX % m + 1) % m;
    loop {
        let v = rng.next_u64();
        if v <= zone {
            return v % m;
        }
    }
}

/// The designs of a CSV table whose header names the paths of `params`
/// (module docs), row-major in the order of `params`.
pub fn read_design_table(text: &str, params: &[Parameter]) -> Result<Vec<f64>, ArgumentError> {
    let paths: Vec<&str> = params.iter().map(Parameter::path).collect();
    read_table(text, &paths)
}

/// The designs of a CSV table whose header names the parameter `paths`
/// (module docs), row-major in the order of `paths`. Errors (argument
/// `table`) give the line and the column.
pub fn read_table(text: &str, paths: &[&str]) -> Result<Vec<f64>, ArgumentError> {
    let err = |m: String| ArgumentError::new("table", m);
    // The header as written (the first line that is not blank or a comment).
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Some(header) = body
        .lines()
        .map(|l| l.trim_end_matches('\r'))
        .find(|l| !(l.trim().is_empty() || l.trim().starts_with('#')))
    else {
        return Err(err(format!(
            "empty: expected a header naming the parameters ({})",
            paths.join(",")
        )));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    // Column c of the file is parameter order[c].
    let mut order = Vec::with_capacity(names.len());
    for name in &names {
        match paths.iter().position(|p| p == name) {
            Some(j) if !order.contains(&j) => order.push(j),
            Some(_) => {
                return Err(err(format!(
                    "column {} appears twice",
                    crate::error::quote_found(name)
                )))
            }
            None => {
                return Err(err(format!(
                    "the header's column {} is not a parameter of the study ({})",
                    crate::error::quote_found(name),
                    paths.join(", ")
                )))
            }
        }
    }
    if let Some(missing) = (0..paths.len()).find(|j| !order.contains(j)) {
        return Err(err(format!("no column for parameter `{}`", paths[missing])));
    }
    let joined = names.join(",");
    let format = Format {
        headers: &[joined.as_str()],
        skip_blank_and_comments: true,
        max_rows: MAX_DESIGNS,
    };
    let column = |c: usize| names.get(c).copied().unwrap_or("?");
    let csv_error = |e: CsvError| match e {
        CsvError::NoHeader | CsvError::Header { .. } => err("unreadable header".into()),
        CsvError::TooManyRows { line } => {
            err(format!("line {line}: more than {MAX_DESIGNS} designs"))
        }
        CsvError::Fields { line, got, .. } => err(format!(
            "line {line}: {got} fields, the header has {}",
            names.len()
        )),
        CsvError::NotANumber {
            line,
            column: c,
            text,
            ..
        } => err(format!(
            "line {line}, column `{}`: {} is not a number",
            column(c),
            crate::error::quote_found(&text)
        )),
        CsvError::NotFinite {
            line,
            column: c,
            text,
            ..
        } => err(format!(
            "line {line}, column `{}`: `{text}` is not finite",
            column(c)
        )),
    };
    let p = paths.len();
    let mut designs = Vec::new();
    for row in csv::rows(text, &format).map_err(csv_error)? {
        let row = row.map_err(csv_error)?;
        let start = designs.len();
        designs.resize(start + p, 0.0);
        for (c, v) in row.values.into_iter().enumerate() {
            designs[start + order[c]] = v;
        }
    }
    if designs.is_empty() {
        return Err(err("no designs: the table has a header but no rows".into()));
    }
    Ok(designs)
}
