//! The built-in pair against an independent implementation of the model
//! (numbers, provenance and tolerance in `tests/data/reference.json` at the
//! repository root), the paper's qualitative result, and the grid
//! independence of refined peaks:
//! - undamped natural frequencies of sedan-hem and sedan-rubber,
//! - seat-track (driver) acceleration peaks 4-25 Hz,
//! - with the hydraulic mount the front-wheel peaks of body and seat-track
//!   acceleration fall and move up in frequency; rear-wheel peaks change
//!   little; the side away from the HEM (LF) responds more than RF,
//! - refined peaks agree to 1e-4 Hz between unrelated grid steps.

use crate::common;
use crate::reference;

use reference::Reference;
use shake_core::{compare, find_peak, Model, ResponseId, SweepOptions};

#[test]
fn natural_frequencies_match_the_reference() {
    let reference = Reference::load();
    assert_eq!(reference.models(), ["sedan-hem", "sedan-rubber"]);
    for name in reference.models() {
        let model = Model::example(&name).unwrap();
        let expected = reference.natural_frequencies_hz(&name);
        let f = model.natural_frequencies_hz().unwrap();
        assert_eq!(f.len(), expected.len(), "{name}");
        for (i, (a, b)) in f.iter().zip(&expected).enumerate() {
            reference.assert_frequency(*a, *b, &format!("{name} mode {i}"));
        }
    }
}

fn seat_peak(model: &Model, input: &str, step: f64) -> shake_core::Peak {
    peak_of(model, "accel:seat.driver", input, step)
}

fn peak_of(model: &Model, response: &str, input: &str, step: f64) -> shake_core::Peak {
    let f = common::grid(0.5, step, ((30.0 - 0.5) / step) as usize + 1);
    let solver = model.solver();
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let id = ResponseId::parse(response, &r.labels).unwrap();
    find_peak(&solver, &r, id, r.input_index(input).unwrap(), (4.0, 25.0)).unwrap()
}

#[test]
fn refined_peaks_of_every_kind_of_response_do_not_depend_on_the_grid() {
    // Stored (seat track, mount force, displacement) and derived
    // (acceleration) responses alike.
    for response in [
        "accel:body.z",
        "accel:powertrain.ry",
        "disp:body.ry",
        "force:mount.right.z",
        "accel:mount.right.fluid",
    ] {
        for input in ["LF", "RR"] {
            let a = peak_of(&common::hem(), response, input, 0.05);
            let b = peak_of(&common::hem(), response, input, 0.0137);
            assert!(
                (a.frequency_hz - b.frequency_hz).abs() < 1e-4,
                "{response} {input}: {} vs {}",
                a.frequency_hz,
                b.frequency_hz
            );
            assert!(
                (a.magnitude - b.magnitude).abs() < 1e-6 * a.magnitude,
                "{response} {input}: {} vs {}",
                a.magnitude,
                b.magnitude
            );
        }
    }
}

#[test]
fn seat_track_peaks_match_the_reference() {
    let reference = Reference::load();
    let response = format!("accel:seat.{}", reference.seat_track);
    let peaks = reference.seat_peaks();
    assert_eq!(peaks.len(), 4, "LF and RF of both models");
    for want in peaks {
        let model = Model::example(&want.model).unwrap();
        let f = common::grid(0.5, 0.05, 591);
        let solver = model.solver();
        let r = solver.sweep(&f, SweepOptions::default()).unwrap();
        let id = ResponseId::parse(&response, &r.labels).unwrap();
        let j = r.input_index(&want.input).unwrap();
        let p = find_peak(&solver, &r, id, j, reference.band_hz).unwrap();
        let what = format!("{} {}", want.model, want.input);
        reference.assert_frequency(p.frequency_hz, want.frequency_hz, &what);
        reference.assert_magnitude(p.magnitude, want.magnitude, &what);
        assert!(!p.at_band_edge, "{what}");
    }
}

#[test]
fn refined_peaks_do_not_depend_on_the_grid() {
    for input in ["LF", "RF", "LR", "RR"] {
        let a = seat_peak(&common::hem(), input, 0.05);
        let b = seat_peak(&common::hem(), input, 0.0137);
        assert!(
            (a.frequency_hz - b.frequency_hz).abs() < 1e-4,
            "{input}: {} vs {}",
            a.frequency_hz,
            b.frequency_hz
        );
        assert!((a.magnitude - b.magnitude).abs() < 1e-6 * a.magnitude);
        // The refined peak is at least as high as any grid point.
        let fine = common::grid(4.0, 0.001, 21001);
        let r = common::hem().frequency_response(&fine).unwrap();
        let j = r.input_index(input).unwrap();
        let grid_max = (0..fine.len())
            .map(|i| r.seat_track_acceleration[[i, 0, j]].norm())
            .fold(0.0, f64::max);
        assert!(
            a.magnitude >= grid_max * (1.0 - 1e-12),
            "{input}: {} < {grid_max}",
            a.magnitude
        );
    }
}

#[test]
fn hydraulic_mount_lowers_and_raises_front_peaks_rear_change_little() {
    let f = common::grid(0.5, 0.05, 591);
    let c = compare(
        &common::rubber(),
        &common::hem(),
        &f,
        Some((4.0, 25.0)),
        SweepOptions::default(),
    )
    .unwrap();
    let row = |resp: &str, input: &str| {
        c.rows
            .iter()
            .find(|r| r.response == resp && r.input == input)
            .unwrap()
            .clone()
    };
    for resp in ["accel:seat.driver", "accel:body.z"] {
        for input in ["LF", "RF"] {
            let r = row(resp, input);
            assert!(r.magnitude_change_percent < -20.0, "{resp} {input}: {r:?}");
            assert!(r.frequency_change_percent > 5.0, "{resp} {input}: {r:?}");
        }
        for input in ["LR", "RR"] {
            let r = row(resp, input);
            assert!(
                r.magnitude_change_percent.abs() < r_front(&c, resp),
                "{resp} {input}: {r:?}"
            );
        }
    }
    // The side away from the hydraulic mount (on the right) responds more.
    assert!(
        row("accel:seat.driver", "LF").b.magnitude
            > 1.5 * row("accel:seat.driver", "RF").b.magnitude
    );
    // Only responses both models have are compared: no fluid DOF rows.
    assert!(c.rows.iter().all(|r| !r.response.contains("fluid")));
}

/// The smallest front-wheel magnitude change (in absolute percent) of `resp`.
fn r_front(c: &shake_core::Comparison, resp: &str) -> f64 {
    c.rows
        .iter()
        .filter(|r| r.response == resp && (r.input == "LF" || r.input == "RF"))
        .map(|r| r.magnitude_change_percent.abs())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn peak_arguments_are_checked() {
    let model = common::hem();
    let solver = model.solver();
    let r = solver
        .sweep(&common::grid(1.0, 0.5, 20), SweepOptions::default())
        .unwrap();
    let id = ResponseId::parse("accel:body.z", &r.labels).unwrap();
    for band in [(5.0, 4.0), (-1.0, 4.0), (f64::NAN, 3.0), (20.0, 25.0)] {
        assert!(find_peak(&solver, &r, id, 0, band).is_err(), "{band:?}");
    }
    assert!(ResponseId::parse("accel:body.q", &r.labels).is_err());
    assert!(ResponseId::parse("force:mount.right.q", &r.labels).is_err());
    assert!(ResponseId::parse("deflection:mount.right.z", &r.labels).is_err());
    // No rotational rates: no moment.
    let e = ResponseId::parse("moment:mount.right.x", &r.labels).unwrap_err();
    assert!(e.message.contains("no rotational rates"), "{e}");
    assert_eq!(
        ResponseId::parse("force:mount.right.z", &r.labels)
            .unwrap()
            .name(&r.labels),
        "force:mount.right.z"
    );
}
