//! Control of a sweep and of its memory: a sweep whose control callback
//! breaks stops early (fewer blocks solved than the grid has) and returns
//! `Error::Interrupted`, serially and in parallel; a result too large to
//! allocate is `Error::OutOfMemory` with its true size, never an abort;
//! sweeping into a result checks every axis of every array; frequencies past
//! `MAX_FREQUENCY_HZ` are argument errors and those below it give finite
//! results (the response and a hydraulic mount's K* alike).

use crate::common;

use shake_core::solve::BLOCK;
use shake_core::{Error, FrequencyResponse, Labels, SweepOptions, MAX_FREQUENCY_HZ};
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};

#[test]
fn a_broken_sweep_stops_early_and_says_interrupted() {
    let solver = common::hem().solver();
    let blocks = 200;
    let f = common::grid(0.5, 0.001, BLOCK * blocks);
    for parallel in [false, true] {
        let mut r =
            FrequencyResponse::try_zeros(f.clone(), solver.outputs().labels().clone()).unwrap();
        let solved = AtomicUsize::new(0);
        let e = solver
            .sweep_into_controlled(&mut r, SweepOptions { parallel }, &|n| {
                solved.fetch_add(n, Ordering::Relaxed);
                ControlFlow::Break(())
            })
            .unwrap_err();
        assert_eq!(e, Error::Interrupted);
        let done = solved.load(Ordering::Relaxed);
        // Serially exactly one block; in parallel at most a few per thread.
        let limit = if parallel {
            BLOCK * 4 * rayon::current_num_threads()
        } else {
            BLOCK
        };
        assert!(
            done <= limit && done < f.len(),
            "parallel={parallel}: {done} of {} frequencies solved after Break",
            f.len()
        );
    }
}

#[test]
fn a_sweep_that_continues_is_the_plain_sweep() {
    let solver = common::general().solver();
    let f = common::grid(0.5, 0.05, 300);
    let plain = solver.sweep(&f, SweepOptions::default()).unwrap();
    let mut r = FrequencyResponse::try_zeros(f, solver.outputs().labels().clone()).unwrap();
    let ticks = AtomicUsize::new(0);
    solver
        .sweep_into_controlled(&mut r, SweepOptions::default(), &|n| {
            ticks.fetch_add(n, Ordering::Relaxed);
            ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(ticks.load(Ordering::Relaxed), 300);
    assert_eq!(r, plain);
}

fn labels(dofs: usize, inputs: usize) -> Labels {
    Labels {
        dofs: vec![String::new(); dofs],
        dof_kinds: vec![shake_core::model::DofKind::Generic; dofs],
        inputs: vec![String::new(); inputs],
        input_kinds: vec![shake_core::InputKind::Road; inputs],
        seat_tracks: vec![String::new(); 2],
        microphones: Vec::new(),
        mounts: vec![String::new(); 4],
        mount_moments: vec![false; 4],
        links: Vec::new(),
        body: true,
        hydraulic_mounts: vec![String::new(); 1],
    }
}

#[test]
fn a_result_too_large_for_memory_is_out_of_memory() {
    // 1e5 frequencies x 1e4 DOFs x 1e4 inputs: 1.6e14 bytes of displacement
    // alone, beyond any address space this test runs in.
    let (nf, nd, ni) = (100_000u128, 10_000u128, 10_000u128);
    let f = vec![1.0; nf as usize];
    let e = FrequencyResponse::try_zeros(f, labels(nd as usize, ni as usize)).unwrap_err();
    // displacement, 2 seat tracks, 4 mounts' VCS forces, their 12
    // connection rows each and the resultant's 6, one hydraulic stiffness
    let bytes = 16 * (nf * nd * ni + nf * 2 * ni + nf * 4 * 3 * ni + nf * (4 * 12 + 6) * ni + nf);
    assert_eq!(
        e,
        Error::OutOfMemory {
            bytes,
            advice: shake_core::error::OOM_FREQUENCIES
        }
    );
    let message = e.to_string();
    assert!(message.contains("GB"), "{message}");
    assert!(message.len() < 120, "{message}");
}

#[test]
fn a_small_result_is_allocated_with_every_shape() {
    let r = FrequencyResponse::try_zeros(vec![1.0, 2.0, 3.0], labels(5, 2)).unwrap();
    assert_eq!(r.displacement.shape(), &[3, 5, 2]);
    assert_eq!(r.seat_track_acceleration.shape(), &[3, 2, 2]);
    assert_eq!(r.mount_force.shape(), &[3, 4, 3, 2]);
    assert_eq!(r.hydraulic_stiffness.shape(), &[3, 1]);
}

#[test]
fn sweep_into_checks_every_axis_of_every_array() {
    let solver = common::general().solver();
    let f = common::grid(1.0, 1.0, 5);
    let fresh = || FrequencyResponse::try_zeros(f.clone(), solver.outputs().labels().clone());
    type Break = fn(&mut FrequencyResponse);
    let breaks: [(&str, Break); 6] = [
        ("displacement", |r| {
            r.displacement = ndarray::Array3::zeros((5, r.labels.dofs.len() + 1, 4))
        }),
        ("displacement", |r| {
            r.displacement = ndarray::Array3::zeros((5, r.labels.dofs.len(), 3))
        }),
        ("seat_track_acceleration", |r| {
            r.seat_track_acceleration = ndarray::Array3::zeros((5, 2, 3))
        }),
        ("mount_force", |r| {
            r.mount_force = ndarray::Array4::zeros((5, 4, 2, 4))
        }),
        ("mount_force", |r| {
            r.mount_force = ndarray::Array4::zeros((5, 3, 3, 4))
        }),
        ("hydraulic_stiffness", |r| {
            r.hydraulic_stiffness = ndarray::Array2::zeros((5, 1))
        }),
    ];
    for (array, spoil) in breaks {
        let mut r = fresh().unwrap();
        spoil(&mut r);
        let e = solver
            .sweep_into(&mut r, SweepOptions::default(), &|_| {})
            .unwrap_err();
        let Error::Argument(e) = e else {
            panic!("{array}: {e:?}")
        };
        assert!(e.message.contains(array), "{array}: {}", e.message);
    }
}

#[test]
fn frequencies_past_the_limit_are_argument_errors() {
    let model = common::hem();
    for f in [MAX_FREQUENCY_HZ * 1.000001, 1e154, 1e300] {
        let Error::Argument(e) = model.frequency_response(&[1.0, f]).unwrap_err() else {
            panic!("{f} Hz accepted")
        };
        assert_eq!(e.argument, "frequency_hz");
        assert!(e.message.contains("entry 1"), "{}", e.message);
        assert!(e.message.contains("at most 1e12 Hz"), "{}", e.message);
        assert!(e.message.len() < 100, "{}", e.message);
    }
}

#[test]
fn high_frequencies_up_to_the_limit_give_finite_results() {
    // The grid `1e9:1.001e9:1e5` and the limit itself: every output finite,
    // and the response falls as the mass line 1 / (w^2 m) does.
    let model = common::hem();
    let mut f = common::grid(1e9, 1e5, 11);
    f.push(MAX_FREQUENCY_HZ);
    let r = model.frequency_response(&f).unwrap();
    assert!(r.displacement.iter().all(|v| v.is_finite()));
    assert!(r.mount_force.iter().all(|v| v.is_finite()));
    assert!(r.seat_track_acceleration.iter().all(|v| v.is_finite()));
    assert!(r.hydraulic_stiffness.iter().all(|v| v.is_finite()));
    // Far past every resonance the path to the body is the undamped tire's
    // spring into the wheel's mass line (1 / w^2), the suspension's damper
    // (j w c) and the body's mass line (1 / w^2): body bounce falls as f^-3,
    // nine decades from 1e9 Hz to 1e12 Hz.
    let z = r.labels.dofs.iter().position(|d| d == "body.z").unwrap();
    let ratio = r.displacement[[0, z, 0]].norm() / r.displacement[[11, z, 0]].norm();
    assert!((ratio.log10() - 9.0).abs() < 0.01, "{ratio:e}");
}

#[test]
fn mount_stiffness_past_the_limit_is_an_error_and_finite_below_it() {
    let model = common::hem();
    let e = model
        .hydraulic_mount_stiffness("right", &[1e160])
        .unwrap_err();
    assert_eq!(e.argument, "frequency_hz");
    let k = model
        .hydraulic_mount_stiffness("right", &[1e9, MAX_FREQUENCY_HZ])
        .unwrap();
    assert!(k.iter().all(|k| k.is_finite()), "{k:?}");
}
