//! The modal form of `D(w)^-1` is the direct solve: for every built-in
//! model and every model file under the test data without a measured
//! table (loss factors included), the modal `X(w)` and the projected
//! responses equal the LU solution to 1e-9 of the largest |X| of each
//! column over 0.1-100 Hz; closed forms (SDOF viscous and hysteretic,
//! 2-DOF) hold; the poles are the damped modes of `Model::modes()`; a
//! critically damped DOF (a defective double pole), a free part (a zero
//! pole) and a measured table are refused while the direct solve stays
//! right.

use crate::common;

use faer::Mat;
use nalgebra::DMatrix;
use num_complex::Complex64;
use shake_core::assembly::FrequencyDependentTerm;
use shake_core::model::{ComplexStiffness, Extrapolate, StiffnessTable};
use shake_core::response::OutputMaps;
use shake_core::solve::{ModalFailure, ModalForm};
use shake_core::{assemble, Model, ResponseId, Solver, SystemMatrices, EXAMPLES};
use std::f64::consts::TAU;
use std::sync::Arc;

const TOL: f64 = 1e-9;

/// 0.1 to 100 Hz, logarithmic, with the grid points of a fine linear grid
/// near the resonances as well.
fn frequencies() -> Vec<f64> {
    let mut f: Vec<f64> = (0..=400)
        .map(|i| 0.1 * 1000f64.powf(i as f64 / 400.0))
        .collect();
    f.extend((1..=600).map(|i| 0.05 * i as f64));
    f
}

/// The built-in models without frequency-dependent mounts (the modal form's
/// domain: the hysteretic pair's loss factors are not).
fn frequency_independent_examples() -> impl Iterator<Item = (&'static str, Model)> {
    EXAMPLES
        .iter()
        .map(|&name| (name, Model::example(name).unwrap()))
        .filter(|(_, model)| !model.is_frequency_dependent())
}

/// Whether `model` has a measured table (no modal form).
fn has_table(model: &Model) -> bool {
    assemble(model)
        .frequency_dependent
        .iter()
        .any(|t| t.stiffness.table().is_some())
}

/// The modal form's domain: the built-ins, the test data and the general
/// model, without measured tables (loss factors included).
fn models() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = EXAMPLES
        .iter()
        .map(|&name| (name.to_string(), Model::example(name).unwrap()))
        .collect();
    assert!(
        v.iter().any(|(_, m)| m.is_frequency_dependent()),
        "a built-in with loss factors"
    );
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for dir in [
        "tests/data",
        "crates/shake-core/tests/data",
        "crates/shake-cli/tests/data",
        "crates/shake-py/tests/data",
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        let mut paths: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        paths.sort();
        for path in paths {
            if path.extension().is_some_and(|e| e == "yaml" || e == "yml") {
                let text = std::fs::read_to_string(&path).unwrap();
                if let Ok(model) = Model::from_yaml_str(&text) {
                    if !has_table(&model) {
                        v.push((path.display().to_string(), model));
                    }
                }
            }
        }
    }
    v.push(("general".into(), common::general()));
    // Engine excitations: force inputs (F_u), six inputs in all.
    let text = format!(
        "{}excitations:\n  - {{name: crank, torque: crank}}\n  - {{name: f, force: [0, 0, 1], at: [0.2, 0.1, 0.7]}}\n",
        common::GENERAL
    );
    v.push((
        "general with excitations".into(),
        Model::from_yaml_str(&text).unwrap(),
    ));
    assert!(v.len() >= 4, "models found: {}", v.len());
    v
}

/// max over frequencies and entries of |X_modal - X_direct| / max|X_direct|
/// of the column.
fn compare_full(s: &SystemMatrices, solver: &Solver, form: &ModalForm, f: &[f64]) -> f64 {
    let (n, n_in) = (form.n_dof(), form.n_inputs());
    let mut ws = solver.workspace();
    let mut x = Mat::<Complex64>::zeros(n, n_in);
    let mut direct = vec![vec![Complex64::new(0.0, 0.0); n * n_in]; f.len()];
    let mut modal = direct.clone();
    for (i, &fi) in f.iter().enumerate() {
        solver.solve_in_place(fi, &mut ws).unwrap();
        let xd = ws.solution();
        form.solve_into(TAU * fi, &mut x);
        for j in 0..n_in {
            for d in 0..n {
                direct[i][j * n + d] = xd[(d, j)];
                modal[i][j * n + d] = x[(d, j)];
            }
        }
    }
    let _ = s;
    let mut worst = 0.0f64;
    for j in 0..n_in {
        let scale = direct
            .iter()
            .flat_map(|x| x[j * n..(j + 1) * n].iter())
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        for (a, b) in direct.iter().zip(&modal) {
            for d in 0..n {
                worst = worst.max((a[j * n + d] - b[j * n + d]).norm() / scale);
            }
        }
    }
    worst
}

#[test]
fn modal_form_equals_direct_solve_on_every_model() {
    let f = frequencies();
    for (name, model) in models() {
        let s = assemble(&model);
        let form = ModalForm::new(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(form.has_loss(), model.is_frequency_dependent(), "{name}");
        let solver = model.solver();
        let err = compare_full(&s, &solver, &form, &f);
        assert!(err < TOL, "{name}: modal X differs from the LU by {err:e}");
    }
}

#[test]
fn projected_responses_equal_direct_solve_on_every_model() {
    let f = frequencies();
    for (name, model) in models() {
        let s = assemble(&model);
        let form = ModalForm::new(&s).unwrap();
        let solver = model.solver();
        let maps = OutputMaps::new(&model);
        let inputs: Vec<usize> = (0..model.n_inputs()).collect();
        let mut ws = solver.workspace();
        for response in ResponseId::all(maps.labels()) {
            if !response.is_linear() {
                // An isolation (a ratio) has no modal form.
                assert!(form.projected(&maps, response, &inputs).is_err());
                continue;
            }
            let p = match form.projected(&maps, response, &inputs) {
                Ok(p) => p,
                // A force through a mount with a loss factor: its row has
                // the complex stiffness, not a polynomial in j w.
                Err(e) if model.is_frequency_dependent() => {
                    assert!(e.to_string().contains("frequency-dependent terms"), "{e}");
                    continue;
                }
                Err(e) => panic!("{name}: {e}"),
            };
            let mut values = vec![Complex64::new(0.0, 0.0); inputs.len()];
            let mut magnitudes = vec![0.0; f.len() * inputs.len()];
            p.magnitudes_into(&f, &mut magnitudes);
            for (i, &fi) in f.iter().enumerate() {
                for &j in &inputs {
                    let m = magnitudes[i * inputs.len() + j];
                    assert_eq!(
                        m,
                        p.value(TAU * fi, j).norm(),
                        "magnitudes_into is value, to the bit"
                    );
                }
            }
            for &j in &inputs {
                let direct: Vec<Complex64> = f
                    .iter()
                    .map(|&fi| solver.response_at(fi, response, j, &mut ws).unwrap())
                    .collect();
                let scale = direct.iter().map(|v| v.norm()).fold(0.0, f64::max);
                if scale == 0.0 {
                    continue;
                }
                for (&fi, d) in f.iter().zip(&direct) {
                    let m = p.value(TAU * fi, j);
                    let err = (m - d).norm() / scale;
                    assert!(
                        err < TOL,
                        "{name} {} input {j} at {fi} Hz: {m} vs {d} ({err:e})",
                        response.name(maps.labels())
                    );
                    p.values(TAU * fi, &mut values);
                    assert_eq!(values[j], m, "values() and value() agree to the bit");
                }
            }
        }
    }
}

/// A bare system from its matrices.
fn system(m: &[f64], c: &[f64], k: &[f64], ku: &[f64], cu: &[f64], n: usize) -> SystemMatrices {
    let n_in = ku.len() / n;
    SystemMatrices {
        m: DMatrix::from_row_slice(n, n, m),
        c: DMatrix::from_row_slice(n, n, c),
        k: DMatrix::from_row_slice(n, n, k),
        ku: DMatrix::from_row_slice(n, n_in, ku),
        cu: DMatrix::from_row_slice(n, n_in, cu),
        fu: DMatrix::zeros(n, n_in),
        frequency_dependent: Vec::new(),
    }
}

#[test]
fn sdof_base_excitation_closed_form() {
    // m x'' + c x' + k x = k z + c z': X/Z = (k + j w c) / (k - w^2 m + j w c),
    // poles -zeta wn +- j wn sqrt(1 - zeta^2).
    let (m, c, k) = (2.0, 3.0, 5000.0);
    let s = system(&[m], &[c], &[k], &[k], &[c], 1);
    let form = ModalForm::new(&s).unwrap();
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let mut poles = form.poles();
    poles.sort_by(|a, b| a.im.total_cmp(&b.im));
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    for (p, e) in poles.iter().zip([
        Complex64::new(-zeta * wn, -wd),
        Complex64::new(-zeta * wn, wd),
    ]) {
        assert!((p - e).norm() < 1e-12 * wn, "{p} vs {e}");
    }
    let maps = OutputMaps::bare(vec!["x".into()], vec!["z".into()]);
    let proj = form
        .projected(&maps, ResponseId::Acceleration(0), &[0])
        .unwrap();
    let mut x = Mat::<Complex64>::zeros(1, 1);
    for f in [0.0, 1.0, wn / TAU, 20.0, 100.0] {
        let w = TAU * f;
        let exact = Complex64::new(k, w * c) / Complex64::new(k - w * w * m, w * c);
        form.solve_into(w, &mut x);
        assert!((x[(0, 0)] - exact).norm() < 1e-13 * exact.norm().max(1.0));
        let a = proj.value(w, 0);
        assert!((a - exact * (-w * w)).norm() <= 1e-12 * (exact * w * w).norm().max(1.0));
    }
}

#[test]
fn two_dof_closed_form() {
    // Two masses in series: m1 on k1 to the ground, m2 on k2 to m1, the
    // ground moved by z. X = D^-1 [k1 + j w c1, 0]^T by Cramer's rule.
    let (m1, m2, k1, k2, c1, c2) = (40.0, 300.0, 2.0e5, 2.5e4, 150.0, 1800.0);
    let s = system(
        &[m1, 0.0, 0.0, m2],
        &[c1 + c2, -c2, -c2, c2],
        &[k1 + k2, -k2, -k2, k2],
        &[k1, 0.0],
        &[c1, 0.0],
        2,
    );
    let form = ModalForm::new(&s).unwrap();
    let mut x = Mat::<Complex64>::zeros(2, 1);
    for f in [0.0, 0.7, 1.3, 5.0, 11.0, 12.3, 40.0, 100.0] {
        let w = TAU * f;
        let jw = Complex64::new(0.0, w);
        let d11 = k1 + k2 - w * w * m1 + jw * (c1 + c2);
        let d12 = -k2 - jw * c2;
        let d22 = k2 - w * w * m2 + jw * c2;
        let r = k1 + jw * c1;
        let det = d11 * d22 - d12 * d12;
        let exact = [r * d22 / det, -d12 * r / det];
        form.solve_into(w, &mut x);
        for i in 0..2 {
            let e = (x[(i, 0)] - exact[i]).norm() / exact[0].norm().max(exact[1].norm());
            assert!(
                e < 1e-12,
                "{f} Hz dof {i}: {} vs {} ({e:e})",
                x[(i, 0)],
                exact[i]
            );
        }
    }
}

#[test]
fn poles_are_the_damped_modes() {
    for (name, model) in frequency_independent_examples() {
        let form = ModalForm::new(&assemble(&model)).unwrap();
        let modes = model.modes().unwrap();
        let poles = form.poles();
        assert_eq!(poles.len(), 2 * modes.frequency_hz.len());
        for j in 0..modes.frequency_hz.len() {
            if modes.overdamped[j] || modes.rigid_body[j] {
                continue;
            }
            let wd = TAU * modes.damped_frequency_hz[j];
            let zeta = modes.damping_ratio[j];
            // The damped mode's pole: wn = wd / sqrt(1 - zeta^2).
            let wn = wd / (1.0 - zeta * zeta).sqrt();
            let expected = Complex64::new(-zeta * wn, wd);
            let nearest = poles
                .iter()
                .map(|p| (p - expected).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-8 * wn,
                "{name} mode {j}: no pole within 1e-8 of {expected} ({nearest:e})"
            );
        }
    }
}

#[test]
fn critically_damped_dof_is_refused_and_the_direct_solve_is_right() {
    // DOF 2 alone on k, c = 2 sqrt(k m): a defective double pole -wn.
    let (m, k) = (3.0f64, 1.2e4f64);
    let c = 2.0 * (k * m).sqrt();
    let s = system(
        &[50.0, 0.0, 0.0, m],
        &[40.0, 0.0, 0.0, c],
        &[4.0e5, 0.0, 0.0, k],
        &[4.0e5, 0.0, 0.0, k],
        &[40.0, 0.0, 0.0, c],
        2,
    );
    let failure = ModalForm::new(&s).unwrap_err();
    assert!(
        matches!(
            failure,
            ModalFailure::NearDefective { .. } | ModalFailure::ClosePoles { .. }
        ),
        "{failure}"
    );
    let maps = OutputMaps::bare(vec!["a".into(), "b".into()], vec!["za".into(), "zb".into()]);
    let solver = Solver::from_matrices(&s, maps);
    let mut ws = solver.workspace();
    let wn = (k / m).sqrt();
    for f in [0.0, 0.5 * wn / TAU, wn / TAU, 30.0] {
        let w = TAU * f;
        solver.solve_in_place(f, &mut ws).unwrap();
        let exact = Complex64::new(k, w * c) / Complex64::new(k - w * w * m, w * c);
        let got = ws.solution()[(1, 1)];
        assert!(
            (got - exact).norm() < 1e-14 * exact.norm(),
            "{got} vs {exact}"
        );
    }
}

#[test]
fn loss_factors_take_the_modal_form_and_tables_are_refused() {
    let text = common::GENERAL.replacen(
        "    damping: [40.0, 30.0, 30.0]\n",
        "    loss_factor: [0.1, 0.1, 0.1]\n",
        1,
    );
    let model = Model::from_yaml_str(&text).unwrap();
    assert!(model.is_frequency_dependent());
    let mut s = assemble(&model);
    let form = ModalForm::new(&s).unwrap();
    assert!(form.has_loss());
    assert_eq!(form.poles().len(), 2 * model.dofs().len());
    let err = compare_full(&s, &model.solver(), &form, &frequencies());
    assert!(err < TOL, "{err:e}");
    // The same coordinates with a measured stiffness: refused.
    let table = StiffnessTable::new(
        "table".into(),
        vec![1.0, 10.0, 100.0],
        vec![2.0e5, 2.2e5, 2.5e5],
        vec![5.0, 8.0, 10.0],
        Extrapolate::Hold,
    )
    .unwrap();
    s.frequency_dependent[0].stiffness = ComplexStiffness::Table(Arc::new(table));
    assert_eq!(
        ModalForm::new(&s).unwrap_err(),
        ModalFailure::FrequencyDependent
    );
}

#[test]
fn sdof_hysteretic_closed_form() {
    // m x'' + c x' + k (1 + j eta) x = f: X/F = 1 / (k (1 + j eta) - w^2 m + j w c),
    // poles the roots of m s^2 + c s + k (1 + j eta) (no conjugate pairs).
    let (m, c, k, eta) = (2.0, 3.0, 5000.0, 0.12);
    let mut s = system(&[m], &[c], &[k], &[0.0], &[0.0], 1);
    s.fu[(0, 0)] = 1.0;
    s.frequency_dependent.push(FrequencyDependentTerm {
        b: vec![(0, 1.0)],
        stiffness: ComplexStiffness::LossFactor {
            stiffness: k,
            loss_factor: eta,
        },
    });
    let form = ModalForm::new(&s).unwrap();
    let k_star = Complex64::new(k, k * eta);
    let root = (Complex64::new(c * c, 0.0) - 4.0 * m * k_star).sqrt();
    let mut expected = [(-c + root) / (2.0 * m), (-c - root) / (2.0 * m)];
    let mut poles = form.poles();
    poles.sort_by(|a, b| a.im.total_cmp(&b.im));
    expected.sort_by(|a, b| a.im.total_cmp(&b.im));
    assert!(expected[0].im < 0.0 && expected[1].im > 0.0);
    assert!(
        (expected[0].conj() - expected[1]).norm() > 1e-3,
        "not a conjugate pair"
    );
    for (p, e) in poles.iter().zip(expected) {
        assert!((p - e).norm() < 1e-12 * e.norm(), "{p} vs {e}");
    }
    let maps = OutputMaps::bare(vec!["x".into()], vec!["f".into()]);
    let proj = form
        .projected(&maps, ResponseId::Displacement(0), &[0])
        .unwrap();
    let mut x = Mat::<Complex64>::zeros(1, 1);
    for f in [0.0, 1.0, (k / m).sqrt() / TAU, 20.0, 100.0] {
        let w = TAU * f;
        let exact = 1.0 / (k_star - w * w * m + Complex64::new(0.0, w * c));
        form.solve_into(w, &mut x);
        assert!((x[(0, 0)] - exact).norm() < 1e-13 * exact.norm(), "{f} Hz");
        assert!(
            (proj.value(w, 0) - exact).norm() < 1e-13 * exact.norm(),
            "{f} Hz"
        );
        assert!(form.residual(&s, f) < 1e-14, "{f} Hz");
    }
}

/// The driver seat-track peak over LF and RF in 4-25 Hz of every model: the
/// one refinement (`refine_with`) on the direct solve is `find_peak` to the
/// bit, and on the projected modal response it finds the same peak (the
/// magnitude to 1e-9; the frequency to 1e-4 Hz, the flat top's resolution
/// for values that agree to 1e-10).
#[test]
fn modal_peak_refinement_finds_the_direct_peak() {
    let f: Vec<f64> = (10..=600).map(|i| i as f64 * 0.05).collect();
    let band = shake_core::DEFAULT_PEAK_BAND_HZ;
    for (name, model) in models() {
        let solver = model.solver();
        let r = solver
            .sweep(&f, shake_core::SweepOptions::default())
            .unwrap();
        let form = ModalForm::new(&assemble(&model)).unwrap();
        let responses = [ResponseId::SeatTrack(0), ResponseId::Acceleration(2)];
        for response in responses {
            if response.check(&r.labels).is_err() {
                continue;
            }
            let inputs = [0usize, 1];
            let p = form.projected(solver.outputs(), response, &inputs).unwrap();
            for &j in &inputs {
                let direct = shake_core::find_peak(&solver, &r, response, j, band).unwrap();
                let grid: Vec<f64> = (0..f.len())
                    .map(|i| r.value(response, i, j).norm())
                    .collect();
                let mut ws = solver.workspace();
                let same = shake_core::analysis::refine_with(
                    &f,
                    &grid,
                    band,
                    |x| -> Result<f64, shake_core::Error> {
                        Ok(solver.response_at(x, response, j, &mut ws)?.norm())
                    },
                )
                .unwrap();
                assert_eq!(same, direct, "{name}: one refinement for both paths");
                let mut modal_grid = vec![0.0; f.len() * inputs.len()];
                p.magnitudes_into(&f, &mut modal_grid);
                let k = inputs.iter().position(|&i| i == j).unwrap();
                let grid: Vec<f64> = modal_grid
                    .iter()
                    .skip(k)
                    .step_by(inputs.len())
                    .copied()
                    .collect();
                let modal = shake_core::analysis::refine_with(
                    &f,
                    &grid,
                    band,
                    |x| -> Result<f64, shake_core::Error> { Ok(p.value(TAU * x, j).norm()) },
                )
                .unwrap();
                let dm = (modal.magnitude - direct.magnitude).abs() / direct.magnitude;
                assert!(
                    dm < TOL,
                    "{name} input {j}: peak {} vs {} ({dm:e})",
                    modal.magnitude,
                    direct.magnitude
                );
                assert!(
                    (modal.frequency_hz - direct.frequency_hz).abs() < 1e-4,
                    "{name} input {j}: peak at {} vs {} Hz",
                    modal.frequency_hz,
                    direct.frequency_hz
                );
            }
        }
    }
}

#[test]
fn a_free_part_is_refused() {
    // Mass 2 on a damper only (no stiffness path to ground): a zero pole,
    // D(0) singular. The direct solve refuses 0 Hz; the modal form refuses
    // the model.
    let s = system(
        &[50.0, 0.0, 0.0, 2.0],
        &[40.0, 0.0, 0.0, 30.0],
        &[4.0e5, 0.0, 0.0, 0.0],
        &[4.0e5, 0.0, 0.0, 0.0],
        &[40.0, 0.0, 0.0, 30.0],
        2,
    );
    let failure = ModalForm::new(&s).unwrap_err();
    assert!(
        matches!(failure, ModalFailure::ZeroPole { .. }),
        "{failure}"
    );
    let maps = OutputMaps::bare(vec!["a".into(), "b".into()], vec!["za".into(), "zb".into()]);
    let solver = Solver::from_matrices(&s, maps);
    assert!(solver.solve_in_place(0.0, &mut solver.workspace()).is_err());
}

#[test]
fn the_forms_are_shared_between_threads() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<ModalForm>();
    send_sync::<shake_core::solve::Projected>();
    // And used from several threads at once they give what one thread gives.
    let s = system(&[2.0], &[3.0], &[5000.0], &[5000.0], &[3.0], 1);
    let form = ModalForm::new(&s).unwrap();
    let one = |w: f64| {
        let mut x = Mat::<Complex64>::zeros(1, 1);
        form.solve_into(w, &mut x);
        x[(0, 0)]
    };
    let ws: Vec<f64> = (0..64).map(|i| TAU * 0.5 * i as f64).collect();
    let alone: Vec<Complex64> = ws.iter().map(|&w| one(w)).collect();
    let shared: Vec<Vec<Complex64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|_| scope.spawn(|| ws.iter().map(|&w| one(w)).collect::<Vec<_>>()))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for got in shared {
        assert_eq!(got, alone);
    }
}

#[test]
fn extra_check_frequencies_are_checked() {
    let s = assemble(&common::hem());
    let form = ModalForm::with_check(&s, &[4.0, 14.5, 25.0]).unwrap();
    for f in [4.0, 14.5, 25.0] {
        assert!(form.residual(&s, f) <= shake_core::solve::modal::RESIDUAL_BOUND);
    }
    // A non-finite check frequency cannot pass.
    assert!(matches!(
        ModalForm::with_check(&s, &[f64::NAN]),
        Err(ModalFailure::Residual { .. })
    ));
}
