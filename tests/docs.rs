//! The figures the documentation quotes are the reference numbers: the
//! README's seat-track peaks of the built-in pair (rounded as printed) and
//! the Python docstring examples' printed peaks are formed here from
//! `tests/data/reference.json` and must appear verbatim. The docs' links to
//! the theory and the model-file pages resolve.

#[path = "common/reference.rs"]
mod reference;

use reference::Reference;
use std::path::Path;

fn read(rel: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `text` with every run of whitespace (line breaks included) made one space.
fn squeeze(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn readme_quotes_the_reference_seat_track_peaks() {
    let r = Reference::load();
    let (rub_lf, hem_lf) = (
        r.seat_peak("sedan-rubber", "LF"),
        r.seat_peak("sedan-hem", "LF"),
    );
    let (rub_rf, hem_rf) = (
        r.seat_peak("sedan-rubber", "RF"),
        r.seat_peak("sedan-hem", "RF"),
    );
    let quoted = format!(
        "(LF {:.0} → {:.0} (m/s^2)/m, {:.2} → {:.2} Hz; RF {:.0} → {:.0}, {:.2} → {:.2} Hz)",
        rub_lf.magnitude,
        hem_lf.magnitude,
        rub_lf.frequency_hz,
        hem_lf.frequency_hz,
        rub_rf.magnitude,
        hem_rf.magnitude,
        rub_rf.frequency_hz,
        hem_rf.frequency_hz,
    );
    let readme = squeeze(&read("README.md"));
    assert!(
        readme.contains(&quoted),
        "README.md should quote the reference peaks as\n{quoted}"
    );
}

#[test]
fn python_docstring_examples_print_the_reference_peaks() {
    let r = Reference::load();
    let hem_lf = r.seat_peak("sedan-hem", "LF");
    let rub_lf = r.seat_peak("sedan-rubber", "LF");
    let package = read("crates/shake-py/python/shake/__init__.py");
    let quoted = format!(
        "{:.3} Hz, {:.2} (m/s^2)/m",
        hem_lf.frequency_hz, hem_lf.magnitude
    );
    assert!(package.contains(&quoted), "shake/__init__.py: {quoted}");
    let api = read("crates/shake-py/python/shake/_api.py");
    let quoted = format!(
        "{:.2} -> {:.2} (m/s^2)/m",
        rub_lf.magnitude, hem_lf.magnitude
    );
    assert!(api.contains(&quoted), "shake/_api.py: {quoted}");
}

#[test]
fn readme_points_to_the_theory_and_the_model_file() {
    let readme = read("README.md");
    for page in ["docs/theory.md", "docs/model-file.md"] {
        assert!(
            readme.contains(&format!("]({page})")),
            "README.md links {page}"
        );
        assert!(
            Path::new(env!("CARGO_MANIFEST_DIR")).join(page).is_file(),
            "{page} exists"
        );
    }
}
