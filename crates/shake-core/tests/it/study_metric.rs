//! Metrics: every kind parses, its canonical name parses back to the same
//! metric, bad names are errors naming the problem; each value equals an
//! independent reference (a peak: the maximum of a dense 0.001 Hz grid;
//! natural_hz: `Model::natural_frequencies_hz`; powertrain_hz and
//! decoupling: `Model::powertrain_modes`; loss_angle_peak_hz: a dense grid
//! of the mount's dynamic stiffness; idle: `Model::order_response`;
//! ride_aw: `Model::ride`).

use crate::common;

use shake_core::analysis::Amplitude;
use shake_core::ride::{speed_m_s_from_kmh, Coherence, Road, Weighting};
use shake_core::study::metric::{ModeMetric, ModePick, ModeQuantity};
use shake_core::{Metric, Model, ResponseId, Study, SweepOptions};

fn grid() -> Vec<f64> {
    (0..=590).map(|i| 0.5 + 0.05 * i as f64).collect()
}

fn one(m: &Model, metric: &str) -> f64 {
    let s = Study::new(m, &["powertrain.mass"], &[metric], &grid(), (4.0, 25.0)).unwrap();
    s.evaluate_one(&s.base_values()).unwrap()[0]
}

#[test]
fn every_kind_parses_and_round_trips() {
    let m = common::general();
    let names = [
        "peak:accel:seat.driver:LF+RF",
        "peak_hz:accel:seat.rear:RR",
        "peak:disp:powertrain.rx:LF+LR+RR",
        "peak:force:mount.a.z:LF",
        "natural_hz:1",
        "natural_hz:15",
        "powertrain_hz:z",
        "powertrain_hz:roll",
        "decoupling:rx",
        "decoupling:roll",
        "loss_angle_peak_hz:b",
        "ride_aw:driver:C:60",
        "ride_aw:rear:A:72.5",
        "idle:accel:seat.driver:800:2",
        "idle:disp:powertrain.z:750:1.5",
    ];
    for n in names {
        let metric = Metric::parse(n, &m).unwrap();
        let canonical = metric.name(&m);
        assert_eq!(Metric::parse(&canonical, &m).unwrap(), metric, "{n}");
        assert!(!metric.unit(&m).is_empty());
    }
    assert_eq!(
        Metric::parse("idle:accel:seat.driver:800", &m)
            .unwrap()
            .name(&m),
        "idle:accel:seat.driver:800:2"
    );
    assert_eq!(
        Metric::parse("decoupling:roll", &m).unwrap(),
        Metric::PowertrainMode(ModeMetric {
            mode: ModePick::Roll,
            consistent: false,
            quantity: ModeQuantity::Share,
        })
    );
    let u = |n: &str| Metric::parse(n, &m).unwrap().unit(&m);
    assert_eq!(u("peak:accel:seat.driver:LF"), "(m/s^2)/m");
    assert_eq!(u("natural_hz:2"), "Hz");
    assert_eq!(u("decoupling:z"), "%");
    assert_eq!(u("ride_aw:driver:B:40"), "m/s^2");
    assert_eq!(u("idle:accel:seat.driver:800"), "m/s^2/(N m)");
}

#[test]
fn bad_names_say_why() {
    let m = common::hem();
    let msg = |n: &str| {
        let e = Metric::parse(n, &m).unwrap_err();
        assert_eq!(e.argument, "metrics");
        e.message
    };
    assert!(msg("peek:accel:seat.driver:LF").contains("unknown metric"));
    assert!(msg("peak:accel:seat.nobody:LF").contains("unknown response"));
    assert!(msg("peak:accel:seat.driver:LF+ZZ").contains("unknown input `ZZ`"));
    assert!(msg("peak:accel:seat.driver:LF+LF").contains("twice"));
    assert!(msg("natural_hz:0").contains("1..14"));
    assert!(msg("natural_hz:15").contains("1..14"));
    assert!(msg("powertrain_hz:yaw").contains("unknown mode"));
    assert!(msg("loss_angle_peak_hz:left").contains("no lumped hydraulic mount"));
    assert!(msg("ride_aw:driver:Z:60").contains("Z"));
    assert!(msg("ride_aw:driver:C:-5").contains("speed"));
    assert!(msg("idle:accel:seat.driver:0").contains("engine speed"));
    assert!(msg("idle:accel:seat.driver:800:2:nothing").contains("unknown excitation"));
}

/// The refined peak is the top of the response: no point of a 0.001 Hz grid
/// exceeds it (beyond rounding), and it exceeds that grid's maximum by at
/// most the curvature over half a step.
#[test]
fn peak_is_the_dense_grid_maximum() {
    for m in [common::hem(), common::general()] {
        let solver = m.solver().without_mount_forces();
        let labels = solver.outputs().labels().clone();
        let seat = ResponseId::parse("accel:seat.driver", &labels).unwrap();
        let dense: Vec<f64> = (0..=21_000).map(|i| 4.0 + 0.001 * i as f64).collect();
        let r = solver.sweep(&dense, SweepOptions::default()).unwrap();
        let (mut best, mut at) = (0.0, 0.0);
        for input in [0, 1] {
            for (i, &f) in dense.iter().enumerate() {
                let v = r.value(seat, i, input).norm();
                if v > best {
                    (best, at) = (v, f);
                }
            }
        }
        let peak = one(&m, "peak:accel:seat.driver:LF+RF");
        let peak_hz = one(&m, "peak_hz:accel:seat.driver:LF+RF");
        assert!(peak >= best * (1.0 - 1e-12), "{peak} < {best}");
        assert!(peak <= best * (1.0 + 1e-5), "{peak} >> {best}");
        assert!((peak_hz - at).abs() <= 0.001, "{peak_hz} vs {at}");
    }
}

#[test]
fn modes_equal_the_modal_analyses() {
    for m in [common::hem(), common::rubber(), common::general()] {
        let f = m.natural_frequencies_hz().unwrap();
        for k in [1, 4, 9] {
            assert_eq!(one(&m, &format!("natural_hz:{k}")), f[k - 1]);
        }
        let pm = m.powertrain_modes(None).unwrap();
        let roll = pm.roll_mode;
        assert_eq!(one(&m, "powertrain_hz:roll"), pm.frequency_hz[roll]);
        let share = (0..6)
            .map(|i| pm.energy_percent[(i, roll)])
            .fold(0.0, f64::max);
        assert_eq!(one(&m, "decoupling:roll"), share);
        for (d, name) in ["x", "y", "z", "rx", "ry", "rz"].iter().enumerate() {
            let j = (0..6)
                .max_by(|&a, &b| pm.energy_percent[(d, a)].total_cmp(&pm.energy_percent[(d, b)]))
                .unwrap();
            assert_eq!(
                one(&m, &format!("powertrain_hz:{name}")),
                pm.frequency_hz[j]
            );
            assert_eq!(
                one(&m, &format!("decoupling:{name}")),
                pm.energy_percent[(d, j)]
            );
            assert!(pm.energy_percent[(d, j)] > 100.0 / 6.0);
        }
    }
}

/// sedan-hem's right mount is tuned to a loss-angle peak near 9.63 Hz; the
/// refined frequency is the maximum of a dense 0.0005 Hz grid of its phase.
#[test]
fn loss_angle_peak_is_the_dense_phase_maximum() {
    let m = common::hem();
    let dense: Vec<f64> = (0..=42_000).map(|i| 4.0 + 0.0005 * i as f64).collect();
    let k = m.hydraulic_mount_stiffness("right", &dense).unwrap();
    let (i, _) = k
        .iter()
        .map(|z| z.im.atan2(z.re))
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let f = one(&m, "loss_angle_peak_hz:right");
    assert!((f - dense[i]).abs() <= 0.0005, "{f} vs {}", dense[i]);
    assert!((f - 9.63).abs() < 0.01, "{f}");
}

#[test]
fn idle_is_the_order_response() {
    for (m, rpm, order) in [
        (common::hem(), 850.0, 2.0),
        (common::general(), 1200.0, 1.5),
    ] {
        let r = m
            .order_response(&[rpm], order, &Amplitude::Constant(1.0), None)
            .unwrap();
        for name in ["accel:seat.driver", "disp:powertrain.rx"] {
            let id = ResponseId::parse(name, r.labels()).unwrap();
            let want = r.response(id)[0].norm();
            let got = one(&m, &format!("idle:{name}:{rpm}:{order}"));
            assert_eq!(got, want, "{name}");
            assert!(got > 0.0);
        }
    }
}

#[test]
fn ride_aw_is_the_ride_analysis() {
    let m = common::hem();
    let f: Vec<f64> = (0..=1992).map(|i| 0.4 + 0.05 * i as f64).collect();
    for (class, kmh) in [("C", 60.0), ("B", 100.0)] {
        let ride = m
            .ride(
                &Road::iso8608(class).unwrap(),
                speed_m_s_from_kmh(kmh),
                &f,
                Coherence::Isotropic,
            )
            .unwrap();
        let seat = ResponseId::parse("accel:seat.driver", ride.labels()).unwrap();
        let want = ride.weighted_rms(seat, Weighting::Wk).unwrap();
        let got = one(&m, &format!("ride_aw:driver:{class}:{kmh}"));
        assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    }
}
