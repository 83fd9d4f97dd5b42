//! The figures the documentation quotes are the reference numbers: the
//! README's seat-track peaks of the built-in pair (rounded as printed) and
//! the Python docstring examples' printed peaks are formed here from
//! `tests/data/reference.json` and must appear verbatim. The README links the
//! theory and the model-file pages, and every relative link of the README
//! files and docs/ resolves to a file (and heading, for `#anchor` links). The
//! README's idle figures of the built-in pair are the solver's (the order
//! response at the idle speed, rounded as printed) and its idle picture is
//! compare's idle overlay of that pair. The
//! README names every package the test command installs (the Python
//! package's build backend, runtime and test dependencies). The constants
//! docs/theory.md quotes (default band, peak tolerance and step cap,
//! frequency limit, the modal form's bounds) are the code's, and every `cargo bench --bench NAME` the
//! README and docs/performance.md name is a bench of the root package.

use crate::reference;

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
fn readme_quotes_the_idle_figures_of_the_solver() {
    use shake_core::{Amplitude, Model, ResponseId};
    // The README's case: order 2 of 60 N m about the crank axis at 750 rpm.
    let at_idle = |name: &str| {
        let o = Model::example(name)
            .unwrap()
            .order_response(&[750.0], 2.0, &Amplitude::Constant(60.0), None)
            .unwrap();
        assert_eq!(o.frequency_hz, [25.0]);
        let seat = ResponseId::parse("accel:seat.driver", o.labels()).unwrap();
        let right = ResponseId::parse("force:mount.right.w", o.labels()).unwrap();
        (
            o.response(seat)[0].norm(),
            o.resultant_force_magnitude()[0],
            o.value(right, 0).norm(),
        )
    };
    let ((seat_a, force_a, right_a), (seat_b, force_b, right_b)) =
        (at_idle("sedan-rubber"), at_idle("sedan-hem"));
    let quoted = format!(
        "At 750 rpm (25 Hz) the hydraulic mount triples the force the right mount (the hydraulic \
         one) puts on the body along its own axis w ({right_a:.2} → {right_b:.2} N): that \
         per-mount force, in the mount's axes, is the measure for the mount and its bracket. The \
         resultant of all mount forces on the body, the body's rigid-body load, doubles \
         ({force_a:.2} → {force_b:.2} N); under a torque the mounts' forces largely cancel in it, \
         so it understates what each mount passes on. The driver's seat-track acceleration, what \
         the customer feels, falls ({seat_a:.5} → {seat_b:.5} m/s^2)"
    );
    assert!((2.9..3.2).contains(&(right_b / right_a)), "\"triples\"");
    assert!((1.95..2.25).contains(&(force_b / force_a)), "\"doubles\"");
    assert!(seat_b < seat_a, "\"falls\"");
    let readme = squeeze(&read("README.md"));
    assert!(
        readme.contains(&quoted),
        "README.md should quote the idle figures as\n{quoted}"
    );
    let svg = read("docs/img/compare_idle.svg");
    for text in [
        "sedan-rubber (A) vs sedan-hem (B): order 2 of crank_torque",
        "Engine speed (rpm)",
        "accel:seat.driver",
        "|force| (N)",
    ] {
        assert!(
            svg.contains(text),
            "docs/img/compare_idle.svg lacks {text:?}"
        );
    }
}

/// docs/idle.md's table of the three measures for the built-in pair at
/// 750 rpm is the solver's, rounded as printed.
#[test]
fn idle_md_quotes_the_three_measures_of_the_solver() {
    use shake_core::{Amplitude, Model, ResponseId};
    let at_idle = |name: &str, response: &str| {
        let o = Model::example(name)
            .unwrap()
            .order_response(&[750.0], 2.0, &Amplitude::Constant(60.0), None)
            .unwrap();
        match ResponseId::parse(response, o.labels()) {
            Ok(id) => o.value(id, 0).norm(),
            Err(_) => o.resultant_force_magnitude()[0],
        }
    };
    let doc = read("docs/idle.md");
    let mut rows = Vec::new();
    for (label, response, unit, digits) in [
        (
            "`force:mount.right.w`, the hydraulic mount's own axis",
            "force:mount.right.w",
            "N",
            2,
        ),
        ("`force:mount.left.w`", "force:mount.left.w", "N", 2),
        ("resultant `|F_R|`", "|F_R|", "N", 2),
        ("`accel:seat.driver`", "accel:seat.driver", "m/s^2", 5),
    ] {
        let (a, b) = (
            at_idle("sedan-rubber", response),
            at_idle("sedan-hem", response),
        );
        let row = format!(
            "| {label} | {a:.digits$} {unit} | {b:.digits$} {unit} | {:.2} |",
            b / a
        );
        if !doc.contains(&row) {
            rows.push(row);
        }
    }
    assert!(
        rows.is_empty(),
        "docs/idle.md should have the rows\n{}",
        rows.join("\n")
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

/// GitHub's anchor of a Markdown heading: lower case, punctuation dropped,
/// spaces to hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The relative link targets `](target)` of a Markdown text.
fn links(text: &str) -> Vec<String> {
    text.split("](")
        .skip(1)
        .filter_map(|rest| rest.split(')').next())
        .filter(|t| !t.contains("://") && !t.is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn relative_links_of_the_docs_resolve_to_files_and_headings() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut docs: Vec<std::path::PathBuf> = vec![
        root.join("README.md"),
        root.join("crates/shake-py/README.md"),
    ];
    for e in std::fs::read_dir(root.join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            docs.push(p);
        }
    }
    let mut checked = 0;
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        for link in links(&text) {
            let (file, anchor) = link.split_once('#').unwrap_or((&link, ""));
            let target = if file.is_empty() {
                doc.clone()
            } else {
                doc.parent().unwrap().join(file)
            };
            assert!(
                target.exists(),
                "{}: link {link} has no target",
                doc.display()
            );
            if !anchor.is_empty() {
                let headings: Vec<String> = std::fs::read_to_string(&target)
                    .unwrap()
                    .lines()
                    .filter(|l| l.starts_with('#'))
                    .map(|l| slug(l.trim_start_matches('#')))
                    .collect();
                assert!(
                    headings.iter().any(|h| h == anchor),
                    "{}: no heading #{anchor} in {}",
                    doc.display(),
                    target.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} links found");
}

/// The package names of a TOML string-array line `key = ["a>=1", "b"]`.
fn names_in_array(toml: &str, key: &str) -> Vec<String> {
    let line = toml
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{key} = [")))
        .unwrap_or_else(|| panic!("pyproject.toml has no `{key} = [...]` line"));
    line.split('"')
        .skip(1)
        .step_by(2)
        .map(|spec| package_name(spec).to_string())
        .collect()
}

/// The package name at the start of a requirement (`dask[distributed]>=1` -> `dask`).
fn package_name(spec: &str) -> &str {
    spec.split(|c: char| !(c.is_alphanumeric() || c == '-' || c == '_' || c == '.'))
        .next()
        .unwrap_or(spec)
}

#[test]
fn readme_names_what_the_test_command_installs() {
    let pyproject = read("crates/shake-py/pyproject.toml");
    let readme = read("README.md");
    let mut names = names_in_array(&pyproject, "requires");
    names.extend(names_in_array(&pyproject, "dependencies"));
    // The test suite's own dependencies (not a published extra), and the
    // pyNastran environment's.
    for file in ["requirements-test.txt", "requirements-nastran.txt"] {
        let requirements = read(&format!("crates/shake-py/{file}"));
        names.extend(
            requirements
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .map(|l| package_name(l).to_string()),
        );
    }
    assert!(names.len() >= 8, "{names:?}");
    for name in names {
        assert!(
            readme.contains(&name),
            "README.md does not name {name}, which the test command installs"
        );
    }
}

#[test]
fn theory_quotes_the_code_constants() {
    let theory = squeeze(&read("docs/theory.md"));
    let (lo, hi) = shake_core::DEFAULT_PEAK_BAND_HZ;
    for quoted in [
        format!("`DEFAULT_PEAK_BAND_HZ` = {lo}-{hi} Hz"),
        format!(
            "`PEAK_TOLERANCE_HZ` = {:e} Hz",
            shake_core::analysis::PEAK_TOLERANCE_HZ
        ),
        format!(
            "`MAX_PEAK_ITERATIONS` = {}",
            shake_core::analysis::MAX_PEAK_ITERATIONS
        ),
        format!("`MAX_FREQUENCY_HZ` = {:e} Hz", shake_core::MAX_FREQUENCY_HZ),
        format!(
            "`MAX_MODAL_CONDITION` = {:e}",
            shake_core::solve::modal::MAX_MODAL_CONDITION
        ),
        format!(
            "`MIN_POLE_SEPARATION` = {:e}",
            shake_core::solve::modal::MIN_POLE_SEPARATION
        ),
        format!("`ZERO_POLE` = {:e}", shake_core::solve::modal::ZERO_POLE),
        format!(
            "`RESIDUAL_BOUND` = {:e}",
            shake_core::solve::modal::RESIDUAL_BOUND
        ),
    ] {
        assert!(
            theory.contains(&quoted),
            "docs/theory.md should say {quoted}"
        );
    }
}

#[test]
fn the_bench_commands_the_docs_name_exist() {
    let mut named = 0;
    for doc in ["README.md", "docs/performance.md"] {
        let text = squeeze(&read(doc));
        assert!(
            !text.contains("cargo bench -p"),
            "{doc}: benches live at the root"
        );
        for rest in text.split("cargo bench --bench ").skip(1) {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-')
                .collect();
            let bench = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("benches/{name}.rs"));
            assert!(bench.is_file(), "{doc} names `cargo bench --bench {name}`");
            named += 1;
        }
    }
    assert!(named > 0, "the README names the bench command");
}

#[test]
fn every_package_is_licensed_mit_or_apache_and_carries_both_texts() {
    let root_toml = read("Cargo.toml");
    assert!(
        root_toml.contains("license = \"MIT OR Apache-2.0\""),
        "the workspace licence expression"
    );
    let (mit, apache) = (read("LICENSE-MIT"), read("LICENSE-APACHE"));
    assert!(mit.starts_with("Copyright (c)") && mit.contains("Permission is hereby granted"));
    assert!(apache.contains("Apache License") && apache.contains("Version 2.0, January 2004"));
    for krate in ["crates/shake-core", "crates/shake-cli", "crates/shake-py"] {
        let toml = read(&format!("{krate}/Cargo.toml"));
        assert!(
            toml.contains("license.workspace = true"),
            "{krate}: license from the workspace"
        );
        // `cargo package` takes files from the crate's own directory only.
        assert_eq!(read(&format!("{krate}/LICENSE-MIT")), mit, "{krate}");
        assert_eq!(read(&format!("{krate}/LICENSE-APACHE")), apache, "{krate}");
    }
    let pyproject = read("crates/shake-py/pyproject.toml");
    assert!(pyproject.contains("license = \"MIT OR Apache-2.0\""));
    assert!(pyproject.contains("license-files = [\"LICENSE-MIT\", \"LICENSE-APACHE\"]"));
    assert!(read("README.md").contains("## Licence"));
}

#[test]
fn the_model_file_layer_does_not_import_the_model_layer() {
    // lib.rs: the pipeline is one-way, model file -> model.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/shake-core/src/model_file");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
            assert!(
                !line.contains("crate::model::") && !line.contains("crate::model::{"),
                "{}: {line}",
                path.display()
            );
        }
    }
}

/// The library's API documentation is read on docs.rs, where a bare
/// `docs/theory.md` is a dead path: every doc comment of shake-core that
/// names a page of docs/ says it is the repository's (and the page exists).
#[test]
fn library_doc_comments_name_docs_pages_as_the_repositorys() {
    fn visit(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                visit(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    visit(&root.join("crates/shake-core/src"), &mut files);
    let mut named = 0;
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines() {
            let doc = line.trim_start();
            if !(doc.starts_with("//!") || doc.starts_with("///")) {
                continue;
            }
            for (at, _) in doc.match_indices("docs/") {
                let page: String = doc[at..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || "/-_.".contains(*c))
                    .collect();
                let page = page.trim_end_matches('.');
                if !page.ends_with(".md") {
                    continue;
                }
                named += 1;
                let before = doc[..at].trim_end_matches('`');
                assert!(
                    before.ends_with("the repository's "),
                    "{}: {line}",
                    path.display()
                );
                assert!(root.join(page).is_file(), "{}: no {page}", path.display());
            }
        }
    }
    assert!(named > 20, "{named} pages named");
}

/// docs/statics.md's table of the built-in sedan under gravity is the
/// solver's, rounded as printed.
#[test]
fn statics_md_quotes_the_solver() {
    use shake_core::statics::{static_response, LoadCase, Support};
    let model = shake_core::Model::example("sedan-hem").unwrap();
    let r = static_response(&model, &[LoadCase::gravity()], Support::BodyHeld).unwrap();
    let doc = read("docs/statics.md");
    let mut missing = Vec::new();
    for (j, label) in ["right (hydraulic)", "left", "front", "rear"]
        .iter()
        .enumerate()
    {
        let row = format!(
            "| {label} | {:.3} | {:.1} |",
            r.mount_deflection[[0, j, 2]] * 1e3,
            r.mount_load[[0, j, 2]]
        );
        if !doc.contains(&row) {
            missing.push(row);
        }
    }
    let sink = format!("sinks {:.3} mm", -r.powertrain_displacement[[0, 2]] * 1e3);
    if !doc.contains(&sink) {
        missing.push(sink);
    }
    assert!(
        missing.is_empty(),
        "docs/statics.md should have\n{}",
        missing.join("\n")
    );
}

/// docs/statics.md's table of sedan-hem-i4's curve axes under `drive_1st`
/// and the mode its operating point moves are the solver's.
#[test]
fn statics_md_quotes_the_curves_and_the_operating_point() {
    use shake_core::modes::vehicle::natural_frequencies_hz;
    use shake_core::statics::{
        at_operating_point, cases, operating_case, static_response, Field, Support,
    };
    let model = shake_core::Model::example("sedan-hem-i4").unwrap();
    let c = cases(&model, Field::None, &[], &["drive_1st"]).unwrap();
    let r = static_response(&model, &c, Support::BodyHeld).unwrap();
    let doc = read("docs/statics.md");
    let mut missing = Vec::new();
    for (label, j, a) in [("left.w", 1, 2), ("front.u", 2, 0), ("rear.u", 3, 0)] {
        let curve = model.mounts()[j].static_curves[a].as_ref().unwrap();
        let d = r.mount_deflection[[0, j, a]];
        let row = format!(
            "| {label} | {:.3} | {:.1} | {:.1} | {:.1} | {:.3} |",
            d * 1e3,
            r.mount_load[[0, j, a]],
            r.mount_rate[[0, j, a]] * 1e-3,
            curve.dynamic_rate(d).0 * 1e-3,
            r.mount_clearance[[0, j, a]] * 1e3
        );
        if !doc.contains(&row) {
            missing.push(row);
        }
    }
    let case = operating_case(&model, "drive:drive_1st").unwrap();
    let (at, _) = at_operating_point(&model, &case).unwrap();
    let before = natural_frequencies_hz(&model).unwrap();
    let after = natural_frequencies_hz(&at).unwrap();
    // The fore-aft mode: the fifth of the full vehicle in both.
    let modes = format!("rises from {:.3} Hz to {:.3} Hz", before[4], after[4]);
    if !doc.contains(&modes) {
        missing.push(modes);
    }
    assert!(
        missing.is_empty(),
        "docs/statics.md should have\n{}",
        missing.join("\n")
    );
}
