//! A model whose body is given by FRFs answers every analysis that reads a
//! frequency response (sweep, peaks, comparison, engine-order response)
//! through the coupling: with shake's own rigid body written as the FRF
//! file, each response it names equals the assembled model's, response by
//! response and input by input.

use super::substructure::{model, with_frf_body_and_road};
use num_complex::Complex64;
use shake_core::{FrequencyResponse, Model, ResponseId, ResponseSolver, SweepOptions};

/// The largest `|a - b|` over the largest `|b|` of one response's values
/// (both zero: 0).
fn worst(a: &[Complex64], b: &[Complex64]) -> f64 {
    let size = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    if size == 0.0 {
        diff
    } else {
        diff / size
    }
}

/// Every response of `coupled` against the same-named response of
/// `assembled`, each input: the largest relative difference and the
/// number of (response, input) series compared.
fn against(coupled: &FrequencyResponse, assembled: &FrequencyResponse) -> (f64, usize) {
    let n = coupled.frequency_hz.len();
    let (mut e, mut count) = (0.0f64, 0);
    for id in coupled.response_ids() {
        let name = id.name(&coupled.labels);
        let other = ResponseId::parse(&name, &assembled.labels)
            .unwrap_or_else(|e| panic!("{name} is no assembled response: {e}"));
        for (j, input) in coupled.labels.inputs.iter().enumerate() {
            let k = assembled.input_index(input).unwrap();
            let a: Vec<_> = (0..n).map(|i| coupled.value(id, i, j)).collect();
            let b: Vec<_> = (0..n).map(|i| assembled.value(other, i, k)).collect();
            let d = worst(&a, &b);
            assert!(d < 1e-9, "{name} for {input}: {d:e}");
            e = e.max(d);
            count += 1;
        }
    }
    (e, count)
}

fn coupled_model(m: &Model, f: &[f64], name: &str, road: bool) -> (Model, std::path::PathBuf) {
    with_frf_body_and_road(m, f, name, road)
}

#[test]
fn a_coupled_sweep_names_the_assembled_responses_and_equals_them() {
    let m = model();
    let table: Vec<f64> = (0..=200).map(|i| 0.5 + 0.15 * i as f64).collect();
    let (cm, dir) = coupled_model(&m, &table, "sweep", true);
    let solver = ResponseSolver::of(&cm).unwrap();
    assert!(solver.is_coupled());
    // A grid on the table's points: interpolation is exact there.
    let f: Vec<f64> = table.iter().step_by(2).copied().collect();
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let full = m.frequency_response(&f).unwrap();
    assert_eq!(r.labels.inputs, full.labels.inputs);
    assert_eq!(r.labels.seat_tracks, ["driver"]);
    assert_eq!(r.labels.dofs.len(), 6);
    let (_, count) = against(&r, &full);
    assert_eq!(count, r.response_ids().len() * 6);
    // Every assembled response but the body's, wheels' and fluid's DOFs.
    let names = |x: &FrequencyResponse| -> Vec<String> {
        x.response_ids()
            .iter()
            .map(|id| id.name(&x.labels))
            .collect()
    };
    let kept: Vec<String> = names(&full)
        .into_iter()
        .filter(|n| {
            !n.starts_with("disp:") && !n.starts_with("accel:")
                || n.contains("powertrain.")
                || n.starts_with("accel:seat.")
        })
        .collect();
    assert_eq!(names(&r), kept);
    let h = worst(
        r.hydraulic_stiffness.as_slice().unwrap(),
        full.hydraulic_stiffness.as_slice().unwrap(),
    );
    assert!(h < 1e-12, "hydraulic stiffness: {h:e}");

    // Peaks refined off the grid through the coupling (linear
    // interpolation of the body between its points) are the assembled
    // model's within that interpolation's error.
    let seat = ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
    let front = ResponseId::parse("force:mount.front.z", &r.labels).unwrap();
    let requests: Vec<(ResponseId, usize)> = [seat, front]
        .into_iter()
        .flat_map(|id| (0..r.labels.inputs.len()).map(move |j| (id, j)))
        .collect();
    let band = (4.0, 25.0);
    let options = SweepOptions { parallel: true };
    let coupled = solver.find_peaks(&r, &requests, band, options).unwrap();
    let assembled = ResponseSolver::from(m.solver())
        .find_peaks(&full, &requests, band, options)
        .unwrap();
    for ((c, a), (id, j)) in coupled.iter().zip(&assembled).zip(&requests) {
        let what = format!("{} for {}", id.name(&r.labels), r.labels.inputs[*j]);
        assert!(
            (c.frequency_hz - a.frequency_hz).abs() < 0.02,
            "{what}: {} against {} Hz",
            c.frequency_hz,
            a.frequency_hz
        );
        assert!(
            (c.magnitude - a.magnitude).abs() < 1e-3 * a.magnitude,
            "{what}: {} against {}",
            c.magnitude,
            a.magnitude
        );
    }

    // A grid outside the FRFs is refused, naming the file.
    let e = solver
        .sweep(&[0.2, 1.0], SweepOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("outside the FRFs of") && e.contains("body.csv"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_order_response_and_the_comparison_go_through_the_coupling() {
    use shake_core::{Amplitude, Load};
    let m = model();
    let rpm: Vec<f64> = (0..40).map(|i| 600.0 + 75.0 * i as f64).collect();
    let f: Vec<f64> = rpm.iter().map(|r| 2.0 * r / 60.0).collect();
    // Without road FRFs: engine inputs only.
    let (cm, dir) = coupled_model(&m, &f, "order", false);
    let loads = super::substructure::two_loads();
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let coupled = shake_core::order_response_of_loads(&cm, &rpm, 2.0, &loads, &go_on).unwrap();
    let assembled = shake_core::order_response_of_loads(&m, &rpm, 2.0, &loads, &go_on).unwrap();
    assert_eq!(coupled.labels().dofs.len(), 6);
    let mut compared = 0;
    for id in coupled.unit_response().response_ids() {
        let name = id.name(coupled.labels());
        let other = ResponseId::parse(&name, assembled.labels()).unwrap();
        let d = worst(&coupled.response(id), &assembled.response(other));
        assert!(d < 1e-9, "{name}: {d:e}");
        compared += 1;
    }
    assert!(compared > 60, "{compared}");
    // The idle speed, on a table point, solved again through the coupling.
    let idle = coupled.value_at_rpm(rpm[3]).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", idle.labels()).unwrap();
    let d = (idle.value(seat, 0) - coupled.value(seat, 3)).norm();
    assert!(d <= 1e-12 * coupled.value(seat, 3).norm(), "{d:e}");

    // The road inputs are not the coupled system's without road FRFs.
    let e = shake_core::order_response_of_loads(
        &cm,
        &rpm,
        2.0,
        &[Load {
            excitation: "nosuch".into(),
            amplitude: Amplitude::Constant(1.0),
            phase_deg: 0.0,
        }],
        &go_on,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("nosuch"), "{e}");

    // A comparison of the coupled model with the assembled one: no change.
    let e = shake_core::compare(&cm, &m, &f, Some((20.0, 80.0)), SweepOptions::default());
    let e = e.unwrap_err().to_string();
    assert!(e.contains("same inputs"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();

    let grid: Vec<f64> = (0..=120).map(|i| 2.0 + 0.25 * i as f64).collect();
    let (cm, dir) = coupled_model(&m, &grid, "compare", true);
    let c =
        shake_core::compare(&cm, &m, &grid, Some((4.0, 25.0)), SweepOptions::default()).unwrap();
    assert!(c.rows.len() > 100, "{}", c.rows.len());
    // The coupled peaks are refined on the body interpolated linearly
    // between its points 0.25 Hz apart: within 1 % of the assembled ones.
    for row in &c.rows {
        assert!(
            row.magnitude_change_percent.abs() < 1.0,
            "{} {}: {} %",
            row.response,
            row.input,
            row.magnitude_change_percent
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_study_of_a_body_given_by_frfs_couples_every_design_to_the_same_body() {
    use shake_core::Study;
    let m = model();
    let table: Vec<f64> = (0..=160).map(|i| 2.0 + 0.15 * i as f64).collect();
    let (cm, dir) = coupled_model(&m, &table, "study", true);
    let params = ["mounts.rear.stiffness.w", "mounts.front.stiffness.w"];
    let metrics = [
        "peak:accel:seat.driver:LF+RF",
        "peak_hz:accel:seat.driver:LF",
        "peak:force:mount.rear.z:engine_torque",
        "idle:accel:seat.driver:510:2:engine_torque",
        "powertrain_hz:rz",
    ];
    // the grid on the table's points: a design's sweep is the assembled one
    let f: Vec<f64> = table.to_vec();
    let coupled = Study::new(&cm, &params, &metrics, &f, (4.0, 25.0)).unwrap();
    let assembled = Study::new(&m, &params, &metrics, &f, (4.0, 25.0)).unwrap();
    let designs = [60e3, 200e3, 90e3, 150e3, 140e3, 120e3];
    let a = assembled.evaluate_direct(&designs).unwrap();
    let c = coupled.evaluate(&designs).unwrap();
    assert!(c.errors.is_empty(), "{:?}", c.errors);
    for (k, (x, y)) in c.values.iter().zip(&a.values).enumerate() {
        // peaks refined on the body interpolated between its points
        let tol = if k % metrics.len() < 3 { 2e-3 } else { 1e-9 };
        assert!(
            (x - y).abs() <= tol * y.abs(),
            "design {} `{}`: {x} against {y}",
            k / metrics.len(),
            metrics[k % metrics.len()]
        );
    }
    // the designs move the coupled metrics
    assert!((c.values[0] - c.values[metrics.len()]).abs() > 1e-3 * c.values[0]);
    // the gradient: central differences, against the assembled analytic one
    let g = coupled.gradient(&designs[..2]).unwrap();
    let ga = assembled.gradient(&designs[..2]).unwrap();
    // (not the peak frequency's: between the body's points it moves with
    // the linear interpolation's kinks)
    for (k, (x, y)) in g.values.iter().zip(&ga.values).enumerate() {
        if k / 2 == 1 {
            continue;
        }
        let scale = ga
            .values
            .chunks(2)
            .nth(k / 2)
            .unwrap()
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max);
        assert!(
            (x - y).abs() <= 0.05 * scale,
            "gradient {k}: {x} against {y}"
        );
    }
    // refused: the rigid body's fields and the whole vehicle's modes
    let e = Study::new(&cm, &["body.mass"], &metrics, &f, (4.0, 25.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("body.mass") && e.contains("FRFs"), "{e}");
    let e = Study::new(&cm, &params, &["natural_hz:1"], &f, (4.0, 25.0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("natural_hz:1") && e.contains("rigid body"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// The acoustic factor of the test's microphone: its sound pressure per
/// metre of the seat's vertical displacement at `f` Hz, Pa/m (complex,
/// frequency-dependent, invented).
fn acoustic(f: f64) -> Complex64 {
    Complex64::new(2.0e4, 150.0 * f)
}

#[test]
fn a_microphone_couples_like_a_receiver_in_pascal() {
    use super::substructure::{frf_csv, interface_of};
    use shake_core::model_file::PointName;
    use shake_core::substructure::BodyFrf;
    let m = model();
    let f: Vec<f64> = (0..=120).map(|i| 2.0 + 0.25 * i as f64).collect();
    // The rigid body's table, and a microphone whose FRFs are the seat's
    // times the acoustic factor: Pa/N from every interface force, Pa/m
    // from the road.
    let body = BodyFrf::of_model(&m, &f).unwrap();
    let mut text = frf_csv(&m, &f, false);
    let point = |k: usize| format!("P{}", 100 + k);
    for b in 0..body.interface_receptance.dim().1 {
        for (i, &fi) in f.iter().enumerate() {
            let v = body.receiver_receptance[[i, 0, b]] * acoustic(fi);
            let axis = ["x", "y", "z"][b % 3];
            text += &format!(
                "{fi},mic,s,{},{axis},{},{},Pa/N\n",
                point(b / 3),
                v.re,
                v.im
            );
        }
    }
    for (j, wheel) in ["LF", "RF", "LR", "RR"].iter().enumerate() {
        for (i, &fi) in f.iter().enumerate() {
            let v = body.receiver_road[[i, 0, j]] * acoustic(fi);
            text += &format!("{fi},mic,s,road,{wheel},{},{},Pa/m\n", v.re, v.im);
        }
    }
    let dir = std::env::temp_dir().join(format!("shake-mic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("body.csv"), &text).unwrap();
    let mut file = m.file().clone();
    let b = file.body.as_mut().unwrap();
    b.frf = Some("body.csv".into());
    for (connector, p) in interface_of(&m) {
        b.interface.insert(connector, PointName(p));
    }
    b.receivers
        .insert("driver".into(), PointName("seat".into()));
    b.microphones.insert("ear".into(), PointName("mic".into()));
    for w in m.wheels() {
        b.road.insert(w.name.clone(), PointName("road".into()));
    }
    let cm = Model::from_file_in(file.clone(), Some(&dir)).unwrap();

    let r = ResponseSolver::of(&cm)
        .unwrap()
        .sweep(&f, SweepOptions::default())
        .unwrap();
    let full = m.frequency_response(&f).unwrap();
    assert_eq!(r.labels.microphones, ["ear"]);
    let ear = ResponseId::parse("pressure:mic.ear", &r.labels).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", &full.labels).unwrap();
    for (j, input) in r.labels.inputs.iter().enumerate() {
        let want: Vec<Complex64> = (0..f.len())
            .map(|i| {
                let w2 = (std::f64::consts::TAU * f[i]).powi(2);
                full.value(seat, i, j) / -w2 * acoustic(f[i])
            })
            .collect();
        let got: Vec<Complex64> = (0..f.len()).map(|i| r.value(ear, i, j)).collect();
        let d = worst(&got, &want);
        assert!(d < 1e-9, "{input}: {d:e}");
        let unit = r.labels.response_unit(ear, j);
        assert_eq!(
            unit,
            ["Pa/m", "Pa/m", "Pa/m", "Pa/m", "Pa/(N m)", "Pa/N"][j]
        );
    }
    // the microphone's transfer paths, in Pa, sum to its response
    let body = shake_core::substructure::read_body(&cm, Some(&f), true).unwrap();
    assert_eq!(body.receivers, ["driver", "ear"]);
    let c = shake_core::substructure::couple(&cm, &body).unwrap();
    let p =
        shake_core::analysis::paths::frequency_paths(&cm, &c, "ear", "engine_vertical").unwrap();
    assert_eq!(p.unit, "Pa/N");
    for i in 0..f.len() {
        let sum: Complex64 = p.contribution.row(i).iter().sum::<Complex64>() + p.direct[i];
        assert!(
            (sum - p.total[i]).norm() <= 1e-12 * p.total[i].norm(),
            "{i}"
        );
    }
    // a microphone's row given as a motion, and a motion given in Pa: refused
    let bad = text.replacen(",mic,s,P100,x,", ",mic,z,P100,x,", 1);
    let e = shake_core::substructure::FrfTable::parse(&bad, "body.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body.csv:") && e.contains("response_direction `z` with unit Pa/N"),
        "{e}"
    );
    // a name that is a receiver and a microphone
    let mut twice = file.clone();
    let b = twice.body.as_mut().unwrap();
    b.microphones
        .insert("driver".into(), PointName("mic".into()));
    let e = Model::from_file_in(twice, Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(e.contains("body.microphones.driver"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// The test model with rotational rates on two mounts (one with a loss
/// factor on them): their moments load the body.
fn with_rotational_rates(m: &Model) -> Model {
    let mut file = m.file().clone();
    file.mounts[0].rotational_stiffness = Some([2.0e3, 2.5e3, 3.0e3]);
    file.mounts[0].rotational_damping = Some([2.0, 2.0, 2.0]);
    file.mounts[2].rotational_stiffness = Some([1.5e3, 1.0e3, 4.0e3]);
    file.mounts[2].rotational_loss_factor = Some([0.1, 0.1, 0.1]);
    Model::from_file(file).unwrap()
}

#[test]
fn mounts_with_rotational_rates_put_their_moments_through_the_bodys_rotations() {
    let m = with_rotational_rates(&model());
    let f: Vec<f64> = (0..=160).map(|i| 2.0 + 0.25 * i as f64).collect();
    // The rigid body as FRFs: rotations (rx, ry, rz) at the two mounts'
    // points, rad per N m and per N, m per N m.
    let (cm, dir) = coupled_model(&m, &f, "rotations", true);
    let r = ResponseSolver::of(&cm)
        .unwrap()
        .sweep(&f, SweepOptions::default())
        .unwrap();
    let full = m.frequency_response(&f).unwrap();
    let (e, count) = against(&r, &full);
    let moments = r
        .response_ids()
        .iter()
        .filter(|id| matches!(id, ResponseId::MountMoment { .. }))
        .count();
    assert_eq!(moments, 6, "{e:e} over {count}");
    eprintln!("rotations: {e:e} over {count} series");
    // every path, moments included, sums to the total
    let body = shake_core::substructure::read_body(&cm, Some(&f), true).unwrap();
    assert_eq!(body.dims, [6, 3, 6, 3, 3]);
    let c = shake_core::substructure::couple(&cm, &body).unwrap();
    let p =
        shake_core::analysis::paths::frequency_paths(&cm, &c, "driver", "engine_torque").unwrap();
    assert_eq!(p.paths.len(), 6 + 3 + 6 + 3 + 3);
    assert_eq!(p.paths[3], ("right".to_string(), "rx"));
    for i in 0..f.len() {
        let sum: Complex64 = p.contribution.row(i).iter().sum();
        assert!(
            (sum - p.total[i]).norm() <= 1e-12 * p.total[i].norm(),
            "{i}"
        );
    }
    // the moment paths carry something: the body's rotation under a moment
    let moment_share = (0..f.len())
        .map(|i| p.contribution[[i, 3]].norm() / p.total[i].norm())
        .fold(0.0, f64::max);
    assert!(moment_share > 1e-4, "{moment_share:e}");
    std::fs::remove_dir_all(&dir).unwrap();

    // FRFs without the rotations: refused, naming the point
    let (plain, dir) = coupled_model(&model(), &f, "no-rotations", true);
    let mut file = m.file().clone();
    file.body = plain.file().body.clone();
    let without = Model::from_file_in(file, Some(&dir)).unwrap();
    let e = ResponseSolver::of(&without).unwrap_err().to_string();
    assert!(
        e.contains("no FRF from P100 rx") && e.contains("body.csv"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_body_whose_arrays_disagree_is_an_error_not_a_panic() {
    use shake_core::substructure::{couple, BodyFrf, CoupledSolver};
    let m = model();
    let f = [5.0, 6.0, 7.0];
    let good = BodyFrf::of_model(&m, &f).unwrap();
    type Mangle = Box<dyn Fn(&mut BodyFrf)>;
    let cases: [(&str, Mangle); 4] = [
        (
            "frequencies",
            Box::new(|b| b.frequency_hz = vec![6.0, 5.0, 7.0]),
        ),
        ("DOF counts", Box::new(|b| b.dims[0] = 4)),
        ("pressure flag", Box::new(|b| b.pressure.clear())),
        (
            "receiver_receptance has shape",
            Box::new(|b| b.receiver_receptance = ndarray::Array3::zeros((3, 1, 2))),
        ),
    ];
    for (needle, mangle) in cases {
        let mut b = good.clone();
        mangle(&mut b);
        let e = couple(&m, &b).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
        let e = CoupledSolver::with_body(&m, std::sync::Arc::new(b), "x").unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
}

#[test]
fn a_coupled_sweep_is_the_same_in_parallel_and_stops_when_told() {
    use shake_core::substructure::{BodyFrf, CoupledSolver};
    use std::ops::ControlFlow;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let m = model();
    let f: Vec<f64> = (0..=400).map(|i| 2.0 + 0.1 * i as f64).collect();
    let body = BodyFrf::of_model(&m, &f).unwrap();
    let c = CoupledSolver::with_body(&m, std::sync::Arc::new(body), "body").unwrap();
    let go = |_: usize| ControlFlow::Continue(());
    let serial = c
        .sweep_controlled(&f, SweepOptions { parallel: false }, &go)
        .unwrap();
    let parallel = c
        .sweep_controlled(&f, SweepOptions { parallel: true }, &go)
        .unwrap();
    assert_eq!(serial, parallel);
    // Break after the first block: interrupted, within one block per thread
    let blocks = AtomicUsize::new(0);
    let stop = |_: usize| {
        blocks.fetch_add(1, Ordering::Relaxed);
        ControlFlow::Break(())
    };
    for parallel in [false, true] {
        blocks.store(0, Ordering::Relaxed);
        let e = c.sweep_controlled(&f, SweepOptions { parallel }, &stop);
        assert!(matches!(e, Err(shake_core::Error::Interrupted)), "{e:?}");
        assert!(blocks.load(Ordering::Relaxed) <= 2, "{parallel}");
    }
}
