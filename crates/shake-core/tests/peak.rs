//! Peak refinement ends and refuses what it cannot answer: at any frequency
//! up to the limit (a grid at 1e9 Hz, where a 1e-7 Hz bracket is below one
//! ulp) it returns a finite peak inside the band at least as large as the
//! grid's maximum; a band partly outside the grid, a one-point grid, a
//! solver of other output maps and response or input indices outside the
//! labels are argument errors naming the argument, never a panic.

mod common;

use shake_core::{find_peak, Error, ResponseId, SweepOptions, DEFAULT_PEAK_BAND_HZ};

fn argument(e: Error) -> shake_core::ArgumentError {
    match e {
        Error::Argument(a) => a,
        e => panic!("expected an argument error, got {e:?}"),
    }
}

#[test]
fn refinement_ends_on_a_grid_at_1e9_hz() {
    let model = common::hem();
    let solver = model.solver();
    let f = common::grid(1e9, 1e5, 11); // 1e9:1.001e9:1e5
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let band = (f[0], f[10]);
    for id in [
        ResponseId::parse("accel:seat.driver", &r.labels).unwrap(),
        ResponseId::parse("disp:body.z", &r.labels).unwrap(),
        ResponseId::parse("force:mount.right.z", &r.labels).unwrap(),
    ] {
        let p = find_peak(&solver, &r, id, 0, band).unwrap();
        let grid_max = (0..f.len())
            .map(|i| r.value(id, i, 0).norm())
            .fold(0.0, f64::max);
        assert!(p.magnitude.is_finite() && p.magnitude >= grid_max);
        assert!(p.frequency_hz >= band.0 && p.frequency_hz <= band.1);
        assert!(p.evaluations <= shake_core::analysis::MAX_PEAK_ITERATIONS + 4);
    }
}

#[test]
fn a_band_partly_outside_the_grid_is_an_error() {
    let model = common::hem();
    let solver = model.solver();
    let f = common::grid(5.0, 0.1, 101); // 5..15 Hz
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
    for band in [DEFAULT_PEAK_BAND_HZ, (4.0, 10.0), (6.0, 15.5)] {
        let e = argument(find_peak(&solver, &r, seat, 0, band).unwrap_err());
        assert_eq!(e.argument, "band");
        assert!(
            e.message.contains("not inside the grid's range 5..15"),
            "{}",
            e.message
        );
    }
    assert!(find_peak(&solver, &r, seat, 0, (5.0, 15.0)).is_ok());
}

#[test]
fn a_one_point_grid_is_an_error_about_the_grid() {
    let model = common::hem();
    let solver = model.solver();
    let r = solver.sweep(&[10.0], SweepOptions::default()).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", &r.labels).unwrap();
    let e = argument(find_peak(&solver, &r, seat, 0, (9.0, 11.0)).unwrap_err());
    assert_eq!(e.argument, "frequency_hz");
    assert!(
        e.message.contains("at least two frequencies"),
        "{}",
        e.message
    );
}

#[test]
fn a_solver_of_other_outputs_is_an_error() {
    let model = common::hem();
    let full = model.solver();
    let lean = full.without_mount_forces();
    let f = common::grid(5.0, 0.1, 101);
    let r = full.sweep(&f, SweepOptions::default()).unwrap();
    let force = ResponseId::parse("force:mount.right.z", &r.labels).unwrap();
    let e = argument(find_peak(&lean, &r, force, 0, (5.0, 15.0)).unwrap_err());
    assert_eq!(e.argument, "solver");
    let other = common::general().solver();
    let e = argument(find_peak(&other, &r, force, 0, (5.0, 15.0)).unwrap_err());
    assert_eq!(e.argument, "solver");
}

#[test]
fn indices_outside_the_labels_are_errors() {
    let model = common::hem();
    let solver = model.solver();
    let f = common::grid(5.0, 0.1, 101);
    let r = solver.sweep(&f, SweepOptions::default()).unwrap();
    let (nd, ns, nm) = (
        r.labels.dofs.len(),
        r.labels.seat_tracks.len(),
        r.labels.mounts.len(),
    );
    for id in [
        ResponseId::Displacement(nd),
        ResponseId::Acceleration(usize::MAX),
        ResponseId::SeatTrack(ns),
        ResponseId::MountForce { mount: nm, axis: 0 },
        ResponseId::MountForce { mount: 0, axis: 3 },
    ] {
        let e = argument(find_peak(&solver, &r, id, 0, (5.0, 15.0)).unwrap_err());
        assert_eq!(e.argument, "response", "{id:?}");
        assert!(e.message.contains("out of range"), "{}", e.message);
        // Naming an invalid id does not panic either.
        assert!(id.name(&r.labels).contains('#'));
        assert!(id.check(&r.labels).is_err());
    }
    let seat = ResponseId::SeatTrack(0);
    let e = argument(find_peak(&solver, &r, seat, 4, (5.0, 15.0)).unwrap_err());
    assert_eq!(e.argument, "input");
}
