//! Order analysis (engine-speed sweep of one engine order). Invariants:
//! each response equals the excitation's column of an independent dense
//! solve of `D(w) X = F_u` at `f = order rpm / 60`, scaled by the
//! amplitude (constant or interpolated linearly in rpm by hand here); the
//! resultant force is the sum of the mount (and link) forces on the body and obeys
//! Newton's law on the powertrain (`F_t = a d - m_p A_cog` for a force
//! `a d`, `-m_p A_cog` for a torque); a model without excitations is
//! analysed under a unit crank-axis torque `crank_torque` while its own
//! arrays keep four inputs; the value at an idle rpm is solved at exactly
//! that rpm; bad arguments are errors naming the argument (a table that
//! does not cover the rpm range names both ranges).

use crate::common;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use shake_core::{Amplitude, Error, Model, OrderResponse, ResponseId, DEFAULT_EXCITATION};
use std::f64::consts::TAU;

fn with(text: &str, block: &str) -> Model {
    Model::from_yaml_str(&format!("{text}excitations:\n{block}")).unwrap()
}

const TWO: &str = "  - {name: crank, torque: crank}
  - {name: vertical, force: [0, 0, 1], at: [0.25, -0.15, 0.80]}
";

/// The excitation column `input` of a dense complex solve of
/// `(K - w^2 M + j w C) x = K_u + j w C_u + F_u` (nalgebra's LU, not the
/// library's solver).
fn direct(model: &Model, f_hz: f64, input: usize) -> DVector<Complex64> {
    let s = shake_core::assemble(model);
    let w = TAU * f_hz;
    let n = s.k.nrows();
    let d = DMatrix::from_fn(n, n, |i, j| {
        Complex64::new(s.k[(i, j)] - w * w * s.m[(i, j)], w * s.c[(i, j)])
    });
    let b = DVector::from_fn(n, |i, _| {
        Complex64::new(s.ku[(i, input)] + s.fu[(i, input)], w * s.cu[(i, input)])
    });
    d.lu().solve(&b).unwrap()
}

fn close(a: Complex64, b: Complex64, scale: f64, what: &str) {
    assert!((a - b).norm() <= 1e-9 * scale, "{what}: {a} vs {b}");
}

/// Every DOF displacement and acceleration of `r` against the direct
/// solve of excitation column `input`, scaled by the amplitude.
fn check_dofs(model: &Model, r: &OrderResponse, input: usize) {
    for (i, &rpm) in r.rpm.iter().enumerate() {
        let f = r.order * rpm / 60.0;
        assert_eq!(r.frequency_hz[i], f);
        let x = direct(model, f, input);
        let scale = x.iter().map(|v| v.norm()).fold(0.0, f64::max) * r.amplitude[i];
        for d in 0..model.dofs().len() {
            let disp = r.response(ResponseId::Displacement(d))[i];
            close(
                disp,
                x[d] * r.amplitude[i],
                scale,
                &format!("disp {d} at {rpm} rpm"),
            );
            let acc = r.response(ResponseId::Acceleration(d))[i];
            let w2 = (TAU * f).powi(2);
            close(acc, -x[d] * w2 * r.amplitude[i], scale * w2, "accel");
        }
    }
}

#[test]
fn order_response_is_the_scaled_direct_solve_at_order_times_rpm() {
    let model = with(common::GENERAL, TWO);
    let rpm: Vec<f64> = (0..25).map(|i| 600.0 + 100.0 * i as f64).collect();
    for (name, input) in [("crank", 4), ("vertical", 5)] {
        let r = model
            .order_response(&rpm, 2.0, &Amplitude::Constant(60.0), Some(name))
            .unwrap();
        assert_eq!(r.excitation, name);
        assert_eq!(r.amplitude, vec![60.0; rpm.len()]);
        check_dofs(&model, &r, input);
        // The same as the full sweep's column, scaled.
        let full = model.frequency_response(&r.frequency_hz).unwrap();
        let seat = ResponseId::parse("accel:seat.driver", r.labels()).unwrap();
        for (i, v) in r.response(seat).iter().enumerate() {
            let want = full.value(seat, i, input) * 60.0;
            close(*v, want, want.norm(), "seat track");
        }
    }
    // Half orders and other orders map to their own frequency.
    let r = model
        .order_response(&[900.0], 1.5, &Amplitude::Constant(1.0), Some("crank"))
        .unwrap();
    assert_eq!(r.frequency_hz, [22.5]);
}

#[test]
fn a_table_amplitude_is_interpolated_linearly_in_rpm() {
    let model = with(common::GENERAL, TWO);
    let table = Amplitude::Table {
        rpm: vec![600.0, 1000.0, 3000.0],
        amplitude: vec![40.0, 80.0, 20.0],
    };
    let rpm = [600.0, 700.0, 1000.0, 2000.0, 2999.0, 3000.0];
    let want = [40.0, 50.0, 80.0, 50.0, 20.03, 20.0];
    let r = model
        .order_response(&rpm, 2.0, &table, Some("crank"))
        .unwrap();
    let unit = model
        .order_response(&rpm, 2.0, &Amplitude::Constant(1.0), Some("crank"))
        .unwrap();
    let seat = ResponseId::parse("accel:seat.driver", r.labels()).unwrap();
    let (a, b) = (r.response(seat), unit.response(seat));
    for i in 0..rpm.len() {
        assert!(
            (r.amplitude[i] - want[i]).abs() < 1e-12,
            "{:?}",
            r.amplitude
        );
        close(a[i], b[i] * want[i], a[i].norm(), "table scaling");
    }
}

/// Runs the crank torque and the vertical force of `model` (amplitude 35)
/// over an rpm sweep, asserts Newton's law on the powertrain for the
/// resultant force at every rpm and axis, and hands each case to `also`
/// with the resultant force and the mounts' sum.
fn check_newton(model: &Model, mut also: impl FnMut(&OrderResponse, usize, Complex64, Complex64)) {
    let rpm: Vec<f64> = (0..30).map(|i| 500.0 + 97.0 * i as f64).collect();
    let mp = model.powertrain().mass;
    for (name, force) in [("crank", [0.0; 3]), ("vertical", [0.0, 0.0, 1.0])] {
        let a = 35.0;
        let r = model
            .order_response(&rpm, 2.0, &Amplitude::Constant(a), Some(name))
            .unwrap();
        let ft = r.resultant_force();
        assert_eq!(ft.shape(), &[rpm.len(), 3]);
        for i in 0..rpm.len() {
            for axis in 0..3 {
                let acc = r.response(ResponseId::Acceleration(axis))[i];
                let newton = Complex64::new(a * force[axis], 0.0) - acc * mp;
                close(ft[[i, axis]], newton, newton.norm() + a, "Newton");
                let mounts: Complex64 = (0..model.mounts().len())
                    .map(|m| r.response(ResponseId::MountForce { mount: m, axis })[i])
                    .sum();
                also(&r, i, ft[[i, axis]], mounts);
            }
        }
    }
}

#[test]
fn the_resultant_force_sums_the_mounts_and_obeys_newton_on_the_powertrain() {
    let model = with(common::GENERAL, TWO);
    check_newton(&model, |r, i, ft, mounts| {
        close(ft, mounts, mounts.norm() + 1e-12, "sum of mounts");
        let f = r.resultant_force();
        let m2: f64 = (0..3).map(|k| f[[i, k]].norm_sqr()).sum();
        let mag = r.resultant_force_magnitude()[i];
        assert!((mag - m2.sqrt()).abs() <= 1e-12 * mag);
    });
}

#[test]
fn without_excitations_the_default_is_a_unit_crank_torque() {
    let plain = common::hem();
    let explicit = with(
        shake_core::example_yaml("sedan-hem").unwrap(),
        "  - {name: crank_torque, torque: crank}\n",
    );
    let rpm = [650.0, 750.0, 1800.0];
    let a = Amplitude::Constant(60.0);
    let r = plain.order_response(&rpm, 2.0, &a, None).unwrap();
    assert_eq!(r.excitation, DEFAULT_EXCITATION);
    assert_eq!(r.excitation_kind, shake_core::LoadKind::Torque);
    let same = plain
        .order_response(&rpm, 2.0, &a, Some(DEFAULT_EXCITATION))
        .unwrap();
    let e = explicit.order_response(&rpm, 2.0, &a, None).unwrap();
    check_dofs(&explicit, &r, 4);
    for id in r.unit_response().response_ids() {
        assert_eq!(r.response(id), same.response(id));
        let (x, y) = (r.response(id), e.response(id));
        for (p, q) in x.iter().zip(&y) {
            close(*p, *q, q.norm() + 1e-300, &id.name(r.labels()));
        }
    }
    // The model itself is unchanged: four road inputs.
    assert!(plain.excitations().is_empty());
    let fr = plain.frequency_response(&[25.0]).unwrap();
    assert_eq!(fr.labels.inputs.len(), 4);
    // The table's unit and labels name the excitation.
    assert_eq!(r.labels().inputs, [DEFAULT_EXCITATION]);
    assert_eq!(
        r.labels().response_unit(
            ResponseId::parse("accel:seat.driver", r.labels()).unwrap(),
            0
        ),
        "(m/s^2)/(N m)"
    );
}

#[test]
fn the_value_at_an_idle_rpm_is_solved_at_that_rpm() {
    let model = with(common::GENERAL, TWO);
    let rpm: Vec<f64> = (0..13).map(|i| 600.0 + 200.0 * i as f64).collect();
    let table = Amplitude::Table {
        rpm: vec![500.0, 3500.0],
        amplitude: vec![30.0, 90.0],
    };
    let r = model
        .order_response(&rpm, 2.0, &table, Some("crank"))
        .unwrap();
    let idle = r.value_at_rpm(750.0).unwrap();
    assert_eq!(
        (idle.rpm.as_slice(), idle.frequency_hz.as_slice()),
        (&[750.0][..], &[25.0][..])
    );
    assert!((idle.amplitude[0] - 35.0).abs() < 1e-12);
    check_dofs(&model, &idle, 4);
    // Outside the table: an error, as for the sweep.
    let e = r.value_at_rpm(400.0).unwrap_err();
    assert!(e.to_string().contains("500-3500 rpm"), "{e}");
}

#[test]
fn rows_hold_every_response_then_the_resultant_force_per_rpm() {
    let model = with(common::GENERAL, TWO);
    let rpm = [700.0, 800.0];
    let r = model
        .order_response(&rpm, 2.0, &Amplitude::Constant(10.0), Some("vertical"))
        .unwrap();
    assert_eq!(
        OrderResponse::COLUMNS,
        [
            "rpm",
            "frequency_hz",
            "response",
            "magnitude",
            "phase_deg",
            "unit"
        ]
    );
    let ids = r.unit_response().response_ids();
    let rows: Vec<_> = r.rows().collect();
    assert_eq!(rows.len(), rpm.len() * ids.len());
    let per = ids.len();
    let seat = ResponseId::parse("accel:seat.rear", r.labels()).unwrap();
    let k = ids.iter().position(|&i| i == seat).unwrap();
    let row = &rows[per + k];
    assert_eq!(
        (row.rpm, row.response.as_str(), row.unit),
        (800.0, "accel:seat.rear", "m/s^2")
    );
    assert_eq!(row.value, r.response(seat)[1]);
    assert_eq!(row.magnitude(), row.value.norm());
    // The resultant force z, then its moment x, y, z, end each rpm's rows.
    let force_z = &rows[2 * per - 4];
    assert_eq!(
        (force_z.response.as_str(), force_z.unit),
        ("force:body.resultant.z", "N")
    );
    assert_eq!(force_z.value, r.resultant_force()[[1, 2]]);
    let last = &rows[2 * per - 1];
    assert_eq!(
        (last.response.as_str(), last.unit),
        ("moment:body.resultant.z", "N m")
    );
}

fn argument(e: Error) -> (String, String) {
    match e {
        Error::Argument(a) => (a.argument, a.message),
        other => panic!("expected an argument error, got {other}"),
    }
}

#[test]
fn bad_arguments_are_errors_naming_the_argument() {
    let model = with(common::GENERAL, TWO);
    let c = Amplitude::Constant(60.0);
    let ok = [800.0, 900.0];
    let run = |m: &Model, rpm: &[f64], order: f64, a: &Amplitude, e: Option<&str>| {
        argument(m.order_response(rpm, order, a, e).unwrap_err())
    };
    let cases = [
        (
            run(&model, &[800.0, 0.0], 2.0, &c, Some("crank")),
            "rpm",
            "entry 1",
        ),
        (run(&model, &[-5.0], 2.0, &c, Some("crank")), "rpm", "> 0"),
        (
            run(&model, &[f64::NAN], 2.0, &c, Some("crank")),
            "rpm",
            "finite",
        ),
        (
            run(&model, &[], 2.0, &c, Some("crank")),
            "rpm",
            "at least one",
        ),
        (
            run(&model, &[1e300], 2.0, &c, Some("crank")),
            "rpm",
            "above the limit",
        ),
        (run(&model, &ok, 0.0, &c, Some("crank")), "order", "> 0"),
        (
            run(&model, &ok, f64::NAN, &c, Some("crank")),
            "order",
            "finite",
        ),
        (
            run(
                &model,
                &ok,
                2.0,
                &Amplitude::Constant(f64::NAN),
                Some("crank"),
            ),
            "amplitude",
            "finite",
        ),
        (
            run(&model, &ok, 2.0, &c, Some("nope")),
            "excitation",
            "crank, vertical",
        ),
        (
            run(&model, &ok, 2.0, &c, Some("LF")),
            "excitation",
            "unknown excitation `LF`",
        ),
        (
            run(&model, &ok, 2.0, &c, None),
            "excitation",
            "several excitations, name one of: crank, vertical",
        ),
        (
            run(&common::hem(), &ok, 2.0, &c, Some("crank")),
            "excitation",
            "has none",
        ),
    ];
    for ((argument, message), want_arg, want_msg) in cases {
        assert_eq!(argument, want_arg, "{message}");
        assert!(message.contains(want_msg), "{argument}: {message}");
    }
    let table = |rpm: Vec<f64>, amplitude: Vec<f64>| Amplitude::Table { rpm, amplitude };
    let tables = [
        (
            table(vec![850.0, 3000.0], vec![1.0, 2.0]),
            "the table covers 850-3000 rpm, not the rpm range asked, 800-900 rpm",
        ),
        (
            table(vec![500.0, 880.0], vec![1.0, 2.0]),
            "the table covers 500-880 rpm",
        ),
        (
            table(vec![500.0, 500.0], vec![1.0, 2.0]),
            "increase strictly",
        ),
        (
            table(vec![500.0, 3000.0], vec![1.0]),
            "one amplitude per rpm",
        ),
        (table(vec![], vec![]), "at least one row"),
        (table(vec![500.0, 3000.0], vec![1.0, -2.0]), "row 1"),
        (
            table(vec![0.0, 3000.0], vec![1.0, 2.0]),
            "row 0: rpm must be finite and > 0",
        ),
    ];
    for (t, want) in tables {
        let (argument, message) = run(&model, &ok, 2.0, &t, Some("crank"));
        assert_eq!(argument, "amplitude");
        assert!(message.contains(want), "{message}");
    }
}

/// Newton on the powertrain with links (torque struts) as well as mounts:
/// the resultant force then holds the links' forces on the body too (the
/// mounts' sum alone misses them and breaks Newton's law).
#[test]
fn the_resultant_force_holds_the_links_and_obeys_newton() {
    let links = "links:
  - {name: strut, powertrain_point: [0.25, 0.0, 0.45], body_point: [0.55, 0.05, 0.40], stiffness: 3.0e+5, damping: 200.0}
  - {name: upper, powertrain_point: [-0.2, 0.3, 0.9], body_point: [-0.2, 0.6, 1.1], stiffness: 1.0e+5, loss_factor: 0.2}
";
    let model = with(&format!("{}{links}", common::GENERAL), TWO);
    assert_eq!(model.links().len(), 2);
    let mut links_matter = 0.0f64;
    check_newton(&model, |_, _, ft, mounts| {
        links_matter = links_matter.max((mounts - ft).norm() / (ft.norm() + 35.0));
    });
    assert!(links_matter > 1e-3, "the links carry force: {links_matter}");
}

/// Forces and deflections scale with the excitation's amplitude; an
/// isolation, a ratio of two responses, does not.
#[test]
fn an_isolation_keeps_its_value_whatever_the_amplitude() {
    let model = with(common::GENERAL, TWO);
    let rpm = [800.0, 1500.0, 2600.0];
    let at = |a: f64| {
        model
            .order_response(&rpm, 2.0, &Amplitude::Constant(a), Some("crank"))
            .unwrap()
    };
    let (one, three) = (at(1.0), at(3.0));
    let labels = one.labels();
    let iso = ResponseId::parse("isolation:mount.c.w", labels).unwrap();
    for (a, b) in one.response(iso).iter().zip(three.response(iso)) {
        close(b, *a, a.norm(), "isolation");
    }
    assert_eq!(
        one.rows()
            .find(|r| r.response == "isolation:mount.c.w")
            .unwrap()
            .unit,
        "1"
    );
    for name in [
        "force:mount.c.w",
        "deflection:mount.c.w",
        "moment:body.resultant.y",
    ] {
        let id = ResponseId::parse(name, labels).unwrap();
        for (a, b) in one.response(id).iter().zip(three.response(id)) {
            close(b, a * 3.0, b.norm(), name);
        }
    }
}

/// Several excitations at once add coherently with their phases: each
/// response is `sum_e a_e e^(j phi_e) H_e`, the single analyses' values
/// summed with the weights; an isolation is the ratio of the two sides'
/// summed motions (not a sum of ratios); the value at one rpm is the
/// sweep's; bad loads are errors naming the load.
#[test]
fn several_excitations_sum_with_their_phases() {
    use shake_core::{order_response_of_loads, Load};
    use std::ops::ControlFlow;
    let model = with(common::GENERAL, TWO);
    let rpm: Vec<f64> = (0..12).map(|i| 650.0 + 211.0 * i as f64).collect();
    let go_on = |_: usize| ControlFlow::Continue(());
    let loads = [
        Load {
            excitation: "crank".into(),
            amplitude: Amplitude::Constant(35.0),
            phase_deg: 0.0,
        },
        Load {
            excitation: "vertical".into(),
            amplitude: Amplitude::Table {
                rpm: vec![500.0, 3500.0],
                amplitude: vec![10.0, 70.0],
            },
            phase_deg: 90.0,
        },
    ];
    let both = order_response_of_loads(&model, &rpm, 2.0, &loads, &go_on).unwrap();
    assert_eq!(both.loads.len(), 2);
    assert_eq!(both.labels().inputs, ["crank", "vertical"]);
    let single = |name: &str| {
        model
            .order_response(&rpm, 2.0, &Amplitude::Constant(1.0), Some(name))
            .unwrap()
    };
    let (crank, vertical) = (single("crank"), single("vertical"));
    let weight = |i: usize| {
        let a = 10.0 + 60.0 * (rpm[i] - 500.0) / 3000.0;
        (Complex64::new(35.0, 0.0), Complex64::new(0.0, a))
    };
    for id in both.unit_response().response_ids() {
        for i in 0..rpm.len() {
            let (wc, wv) = weight(i);
            let got = both.value(id, i);
            if id.is_linear() {
                let want = crank.value(id, i) * wc + vertical.value(id, i) * wv;
                close(got, want, want.norm() + 1e-300, &id.name(both.labels()));
            }
        }
    }
    // The isolation from the two sides' motions: body side b = delta / (I - 1).
    let (iso, defl) = (
        ResponseId::parse("isolation:mount.c.w", both.labels()).unwrap(),
        ResponseId::parse("deflection:mount.c.w", both.labels()).unwrap(),
    );
    for i in 0..rpm.len() {
        let (wc, wv) = weight(i);
        let side = |r: &OrderResponse| {
            let d = r.value(defl, i);
            (d, d / (r.value(iso, i) - 1.0))
        };
        let ((dc, bc), (dv, bv)) = (side(&crank), side(&vertical));
        let (d, b) = (dc * wc + dv * wv, bc * wc + bv * wv);
        let want = (d + b) / b;
        close(both.value(iso, i), want, want.norm(), "combined isolation");
    }
    // One rpm alone is the sweep's.
    let idle = both.value_at_rpm(rpm[3]).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", both.labels()).unwrap();
    close(
        idle.value(seat, 0),
        both.value(seat, 3),
        both.value(seat, 3).norm(),
        "idle",
    );
    // Bad loads name the load.
    let bad = |loads: &[Load]| match order_response_of_loads(&model, &rpm, 2.0, loads, &go_on) {
        Err(Error::Argument(a)) => (a.argument, a.message),
        other => panic!("{other:?}"),
    };
    let twice = [loads[0].clone(), loads[0].clone()];
    let (argument, message) = bad(&twice);
    assert_eq!(argument, "loads[1]");
    assert!(message.contains("given twice"), "{message}");
    let mut nan = loads.clone();
    nan[1].phase_deg = f64::NAN;
    assert!(bad(&nan).1.contains("phase of `vertical` must be finite"));
    let mut unknown = loads.clone();
    unknown[0].excitation = "nope".into();
    assert!(bad(&unknown).1.contains("unknown excitation `nope`"));
    let mut short = loads.clone();
    short[1].amplitude = Amplitude::Table {
        rpm: vec![700.0, 1000.0],
        amplitude: vec![1.0, 2.0],
    };
    let (argument, message) = bad(&short);
    assert_eq!(argument, "loads[1].amplitude");
    assert!(
        message.contains("`vertical`: the table covers 700-1000 rpm"),
        "{message}"
    );
    assert_eq!(bad(&[]).0, "loads");
}
