//! The README's "Rubber damping decides the comparison": every figure of
//! its table is what shake-core gives for the viscous pair (the paper's
//! damping, `sedan-rubber` / `sedan-hem`) and the hysteretic pair (loss
//! factor 0.12, `sedan-rubber-hysteretic` / `sedan-hem-hysteretic`), formed
//! here and rounded as printed: the driver seat peaks in 4-25 Hz on the
//! CLI's default grid (0.5:30:0.05 Hz, refined), the a_w on a class C road
//! at 30 to 120 km/h in 5 km/h steps (the CLI's ride grid), and the idle
//! response at 750 rpm. The hysteretic examples differ from the viscous
//! ones only in the mounts' damping.

use shake_core::ride::{speed_m_s_from_kmh, Coherence, Road};
use shake_core::{Amplitude, Model, ResponseId, SweepOptions};
use std::path::Path;

const PAIRS: [(&str, &str); 2] = [
    ("sedan-rubber", "sedan-hem"),
    ("sedan-rubber-hysteretic", "sedan-hem-hysteretic"),
];

fn readme() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let text = std::fs::read_to_string(p).unwrap();
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `+4.7 %` / `−26.6 %` (a true minus sign, as the README prints).
fn percent(change: f64) -> String {
    let s = format!("{change:+.1} %");
    s.replacen('-', "−", 1)
}

fn seat_peaks(a: &str, b: &str) -> Vec<String> {
    let f: Vec<f64> = (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect();
    let (ma, mb) = (Model::example(a).unwrap(), Model::example(b).unwrap());
    let c = shake_core::compare(&ma, &mb, &f, Some((4.0, 25.0)), SweepOptions::default()).unwrap();
    ["LF", "RF"]
        .iter()
        .map(|input| {
            let row = c
                .rows
                .iter()
                .find(|r| r.response == "accel:seat.driver" && r.input == *input)
                .unwrap();
            format!(
                "{:.0} → {:.0} (m/s^2)/m, {}",
                row.a.magnitude,
                row.b.magnitude,
                percent(row.magnitude_change_percent)
            )
        })
        .collect()
}

const SPEEDS_KMH: usize = 19; // 30:120:5

fn a_w(model: &str) -> Vec<f64> {
    let m = Model::example(model).unwrap();
    let f: Vec<f64> = (0..1993).map(|i| 0.4 + 0.05 * i as f64).collect();
    let v: Vec<f64> = (0..SPEEDS_KMH)
        .map(|i| speed_m_s_from_kmh(30.0 + 5.0 * i as f64))
        .collect();
    let s = m
        .ride_speed_sweep(&Road::iso8608("C").unwrap(), &v, &f, Coherence::Isotropic)
        .unwrap();
    s.weighted_rms.column(0).to_vec()
}

/// "higher at 40, 45 km/h" or "lower at every speed but 40 km/h".
fn where_higher(a: &[f64], b: &[f64]) -> String {
    let up: Vec<String> = (0..SPEEDS_KMH)
        .filter(|&i| b[i] > a[i])
        .map(|i| format!("{}", 30 + 5 * i))
        .collect();
    match up.len() {
        0 => "lower at every speed".to_string(),
        1 | 2 => format!("lower at every speed but {} km/h", up.join(" and ")),
        _ => format!("higher at {} km/h", up.join(", ")),
    }
}

/// `(|F_R|, |a_seat|, |F_right,w|)` at 750 rpm under order 2 of 60 N m.
fn idle(model: &str) -> (f64, f64, f64) {
    let o = Model::example(model)
        .unwrap()
        .order_response(&[750.0], 2.0, &Amplitude::Constant(60.0), None)
        .unwrap();
    let seat = ResponseId::parse("accel:seat.driver", o.labels()).unwrap();
    let right = ResponseId::parse("force:mount.right.w", o.labels()).unwrap();
    (
        o.resultant_force_magnitude()[0],
        o.response(seat)[0].norm(),
        o.value(right, 0).norm(),
    )
}

#[test]
fn the_hysteretic_examples_differ_only_in_the_mounts_damping() {
    for (viscous, hysteretic) in [PAIRS[0].0, PAIRS[0].1]
        .into_iter()
        .zip([PAIRS[1].0, PAIRS[1].1])
    {
        let (mut v, h) = (
            Model::example(viscous).unwrap().file().clone(),
            Model::example(hysteretic).unwrap().file().clone(),
        );
        for m in &mut v.mounts {
            m.damping = None;
            m.loss_factor = Some([0.12; 3]);
        }
        v.name = h.name.clone();
        v.description = h.description.clone();
        assert_eq!(v, h, "{hysteretic}");
    }
}

#[test]
fn readme_quotes_both_damping_models_comparisons() {
    let readme = readme();
    let [(ra, rb), (ha, hb)] = PAIRS;
    let (viscous, hysteretic) = (seat_peaks(ra, rb), seat_peaks(ha, hb));
    let (va, vb, wa, wb) = (a_w(ra), a_w(rb), a_w(ha), a_w(hb));
    let at60 = 6;
    let aw60 = |a: &[f64], b: &[f64]| {
        format!(
            "{:.3} → {:.3} m/s^2, {}",
            a[at60],
            b[at60],
            percent(100.0 * (b[at60] - a[at60]) / a[at60])
        )
    };
    let (iva, ivb, iha, ihb) = (idle(ra), idle(rb), idle(ha), idle(hb));
    let rows = [
        format!(
            "| driver seat peak, LF input | {} | {} |",
            viscous[0], hysteretic[0]
        ),
        format!(
            "| driver seat peak, RF input | {} | {} |",
            viscous[1], hysteretic[1]
        ),
        format!(
            "| a_w, class C road, 30-120 km/h | {} | {} |",
            where_higher(&va, &vb),
            where_higher(&wa, &wb)
        ),
        format!(
            "| a_w, class C road, 60 km/h | {} | {} |",
            aw60(&va, &vb),
            aw60(&wa, &wb)
        ),
        format!(
            "| idle 750 rpm: right mount's force on the body, along its w | {:.2} → {:.2} N | {:.2} → {:.2} N |",
            iva.2, ivb.2, iha.2, ihb.2
        ),
        format!(
            "| idle 750 rpm: resultant force on the body | {:.2} → {:.2} N | {:.2} → {:.2} N |",
            iva.0, ivb.0, iha.0, ihb.0
        ),
        format!(
            "| idle 750 rpm: seat-track acceleration | {:.5} → {:.5} m/s^2 | {:.5} → {:.5} m/s^2 |",
            iva.1, ivb.1, iha.1, ihb.1
        ),
    ];
    let missing: Vec<&String> = rows
        .iter()
        .filter(|r| !readme.contains(r.as_str()))
        .collect();
    assert!(
        missing.is_empty(),
        "README.md should have these rows:\n{}",
        rows.join("\n")
    );
}
