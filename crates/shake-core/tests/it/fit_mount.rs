//! Identification of the lumped hydraulic mount from its dynamic stiffness.
//!
//! Invariants: the fit recovers a lumped mount (the sedan-hem mount) from
//! its own noiseless `K*(f)` to 1e-6, and from `K*(f)` with 1 % seeded
//! complex noise to within that noise (every identified quantity and group
//! within 4 standard uncertainties of the truth, the RMS errors at the noise
//! level); the regrouped `K*` equals the solver's for the mount, and every
//! chamber ratio gives the same `K*` (why only five quantities are
//! identified); the Jacobian equals finite differences; the model-file snippet reproduces the fitted `K*`
//! through the model; data that cannot support the model are refused or
//! warned about with the reason; bad CSVs are refused at their line.

use num_complex::Complex64;
use shake_core::element::hydraulic_mount::axial_dynamic_stiffness;
use shake_core::fit::{
    self, FitOptions, HemCharacteristic, HemGroups, MeasuredStiffness, RubberDamping, GROUP_NAMES,
    IDENTIFIED_NAMES,
};
use shake_core::Model;
use std::f64::consts::TAU;

fn sedan_mount() -> (shake_core::model::Mount, shake_core::model::Hydraulic) {
    let m = Model::example("sedan-hem").unwrap();
    let (_, mount, h) = m.hydraulic_mounts().next().unwrap();
    (mount.clone(), h.clone())
}

/// 200 points, 0.5 .. 50 Hz, log-spaced.
fn grid() -> Vec<f64> {
    (0..200)
        .map(|i| 0.5 * 100f64.powf(i as f64 / 199.0))
        .collect()
}

/// SplitMix64 and Box-Muller: a seeded standard normal sequence.
struct Normal(u64);
impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

fn data_of(g: &HemGroups, f: &[f64], noise: f64, seed: u64) -> MeasuredStiffness {
    let mut rng = Normal(seed);
    let k = f
        .iter()
        .map(|&f| {
            let e = Complex64::new(rng.next(), rng.next()) * (noise / 2f64.sqrt());
            g.dynamic_stiffness(TAU * f) * (Complex64::new(1.0, 0.0) + e)
        })
        .collect();
    MeasuredStiffness::new(f.to_vec(), k).unwrap()
}

#[test]
fn regrouped_stiffness_is_the_solvers() {
    let (mount, h) = sedan_mount();
    let g = HemGroups::of(&mount, &h);
    for f in [0.0, 0.3, 5.0, 9.63, 13.8, 40.0, 1e4] {
        let w = TAU * f;
        let a = axial_dynamic_stiffness(&mount, &h, w);
        let b = g.dynamic_stiffness(w);
        assert!((a - b).norm() <= 1e-12 * a.norm(), "{f} Hz: {a} vs {b}");
    }
    // The characteristic with the mount's own chamber ratio gives its groups,
    // and any other ratio the same K*.
    let q = HemCharacteristic::of(&g);
    let rho = g.k2 / g.k1;
    for (x, y) in q.groups(rho).to_array().iter().zip(g.to_array()) {
        assert!((x - y).abs() <= 1e-12 * y, "{x} vs {y}");
    }
    for other in [0.001, 0.1, 0.5 * q.static_stiffness / q.fluid_stiffness] {
        let split = q.groups(other);
        assert!(split.to_array().iter().all(|v| *v > 0.0));
        for f in [0.0, 5.0, 9.63, 40.0] {
            let (a, b) = (
                split.dynamic_stiffness(TAU * f),
                g.dynamic_stiffness(TAU * f),
            );
            assert!(
                (a - b).norm() <= 1e-12 * b.norm(),
                "rho {other}, {f} Hz: {a} vs {b}"
            );
        }
    }
    // And back: the groups split with the mount's own areas give its fields.
    let back = g.hydraulic(h.piston_area, h.track_area);
    for (x, y) in [
        (back.track_mass, h.track_mass),
        (back.track_damping, h.track_damping),
        (back.upper_compliance, h.upper_compliance),
        (back.lower_compliance, h.lower_compliance),
    ] {
        assert!((x - y).abs() <= 1e-12 * y, "{x} vs {y}");
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let (mount, h) = sedan_mount();
    let q = HemCharacteristic::of(&HemGroups::of(&mount, &h));
    for f in [0.5, 9.6, 30.0] {
        let w = TAU * f;
        let d = q.log_gradient(w);
        for i in 0..5 {
            let step: f64 = 1e-6;
            let mut p = q.to_array();
            p[i] *= step.exp();
            let up = HemCharacteristic::from_array(p).dynamic_stiffness(w);
            let mut p = q.to_array();
            p[i] *= (-step).exp();
            let down = HemCharacteristic::from_array(p).dynamic_stiffness(w);
            let fd = (up - down) / (2.0 * step);
            let scale = q.dynamic_stiffness(w).norm();
            assert!(
                (fd - d[i]).norm() <= 1e-6 * scale,
                "{} at {f} Hz: {} vs {}",
                IDENTIFIED_NAMES[i],
                d[i],
                fd
            );
        }
    }
}

#[test]
fn noiseless_data_recover_the_groups_to_1e_6() {
    let (mount, h) = sedan_mount();
    let truth = HemGroups::of(&mount, &h);
    let data = data_of(&truth, &grid(), 0.0, 0);
    let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    let q = HemCharacteristic::of(&truth).to_array();
    for (i, (a, b)) in fit.characteristic.to_array().iter().zip(q).enumerate() {
        assert!(
            (a - b).abs() <= 1e-6 * b,
            "{}: {a} vs {b}",
            IDENTIFIED_NAMES[i]
        );
    }
    // The default chamber ratio is the sedan's, so its groups come back.
    assert_eq!(fit.chamber_ratio, truth.k2 / truth.k1);
    for (i, (a, b)) in fit
        .groups
        .to_array()
        .iter()
        .zip(truth.to_array())
        .enumerate()
    {
        assert!((a - b).abs() <= 1e-6 * b, "{}: {a} vs {b}", GROUP_NAMES[i]);
    }
    assert!(fit.rms_storage_percent < 1e-6 && fit.rms_loss_angle_deg < 1e-6);
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    // With the mount's own areas the model-file fields come back too.
    let own = FitOptions {
        chamber_ratio: h.upper_compliance / h.lower_compliance,
        piston_area: h.piston_area,
        track_area: h.track_area,
        ..FitOptions::default()
    };
    let fit = fit::fit_hydraulic_mount(&data, own).unwrap();
    assert!((fit.hydraulic.track_mass - h.track_mass).abs() <= 1e-6 * h.track_mass);
    assert!(
        (fit.hydraulic.upper_compliance - h.upper_compliance).abs() <= 1e-6 * h.upper_compliance
    );
}

#[test]
fn one_percent_noise_is_fitted_to_within_the_noise() {
    let (mount, h) = sedan_mount();
    let truth = HemGroups::of(&mount, &h);
    for seed in [1, 2, 3] {
        let data = data_of(&truth, &grid(), 0.01, seed);
        let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
        within_four_sigma(
            seed,
            &IDENTIFIED_NAMES,
            &fit.characteristic.to_array(),
            &fit.characteristic_uncertainty,
            &HemCharacteristic::of(&truth).to_array(),
        );
        within_four_sigma(
            seed,
            &GROUP_NAMES,
            &fit.groups.to_array(),
            &fit.uncertainty,
            &truth.to_array(),
        );
        // 1 % complex noise: about 0.71 % in storage stiffness and 0.71 %
        // of a radian (0.41 deg) in loss angle, around which the fit's
        // residual must lie (it cannot be much below the noise, and a fit
        // that misses the model would be far above).
        assert!(
            (0.5..0.9).contains(&fit.rms_storage_percent),
            "{}",
            fit.rms_storage_percent
        );
        assert!(
            (0.3..0.5).contains(&fit.rms_loss_angle_deg),
            "{}",
            fit.rms_loss_angle_deg
        );
        // The fitted K* is closer to the truth than the data are.
        let k = fit.dynamic_stiffness(&data.frequency_hz).unwrap();
        let err: f64 = k
            .iter()
            .zip(&data.frequency_hz)
            .map(|(k, &f)| {
                let t = truth.dynamic_stiffness(TAU * f);
                ((k - t) / t).norm_sqr()
            })
            .sum::<f64>()
            / k.len() as f64;
        assert!(err.sqrt() < 0.003, "{}", err.sqrt());
        assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    }
}

#[test]
fn data_without_the_loss_peak_are_refused() {
    let (mount, h) = sedan_mount();
    let truth = HemGroups::of(&mount, &h);
    let below: Vec<f64> = (0..40).map(|i| 0.5 + 0.15 * i as f64).collect(); // .. 6.35 Hz
    let e = fit::fit_hydraulic_mount(&data_of(&truth, &below, 0.0, 0), FitOptions::default())
        .unwrap_err();
    assert_eq!(e.argument, "stiffness");
    assert!(e
        .message
        .contains("no loss-angle peak inside the data's range 0.5..6.35 Hz"));
    assert!(
        e.message.contains("rises towards the highest frequency"),
        "{e}"
    );
    let above: Vec<f64> = (0..40).map(|i| 14.0 + i as f64).collect();
    let e = fit::fit_hydraulic_mount(&data_of(&truth, &above, 0.0, 0), FitOptions::default())
        .unwrap_err();
    assert!(e.message.contains("falls from the lowest frequency"), "{e}");
    // A sweep that ends just past the peak (9.6 Hz): its maximum is inside
    // the range, but the loss angle has not fallen off at the top.
    let just_past: Vec<f64> = (0..40).map(|i| 0.5 + 0.26 * i as f64).collect(); // .. 10.64 Hz
    let e = fit::fit_hydraulic_mount(&data_of(&truth, &just_past, 0.0, 0), FitOptions::default())
        .unwrap_err();
    assert!(
        e.message.contains(
            "has its maximum inside the range but does not fall off towards the highest frequency"
        ),
        "{e}"
    );
    assert!(!e.message.contains("rises towards"), "{e}");
}

#[test]
fn too_few_points_are_refused() {
    let (mount, h) = sedan_mount();
    let truth = HemGroups::of(&mount, &h);
    let f = [2.0, 5.0, 8.0, 9.6, 11.0, 14.0, 20.0, 30.0, 40.0];
    let e =
        fit::fit_hydraulic_mount(&data_of(&truth, &f, 0.0, 0), FitOptions::default()).unwrap_err();
    assert_eq!(e.argument, "frequency_hz");
    assert!(e.message.contains("has 9 points"), "{e}");
}

#[test]
fn an_undetermined_group_is_warned_about() {
    // A mount without rubber damping: c_w -> 0, which 1 % noise cannot
    // tell from a small c_w.
    let (mut mount, h) = sedan_mount();
    mount.damping[2] = 0.0;
    let mut truth = HemGroups::of(&mount, &h);
    truth.c_w = 0.0;
    // Noise on storage stiffness and (multiplicative) on loss angle, which
    // keeps every loss angle positive, as a measurement would.
    let mut rng = Normal(7);
    let f = grid();
    let (storage, loss): (Vec<f64>, Vec<f64>) = f
        .iter()
        .map(|&f| {
            let k = truth.dynamic_stiffness(TAU * f);
            (
                k.re * (1.0 + 0.01 * rng.next()),
                shake_core::phase_deg(k) * (1.0 + 0.01 * rng.next()),
            )
        })
        .unzip();
    let data = MeasuredStiffness::from_storage_loss(f, &storage, &loss).unwrap();
    let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    assert!(
        fit.warnings
            .iter()
            .any(|w| w.starts_with("c_w is not determined by the data")),
        "{:?}",
        fit.warnings
    );
}

#[test]
fn bad_areas_are_refused() {
    let (mount, h) = sedan_mount();
    let data = data_of(&HemGroups::of(&mount, &h), &grid(), 0.0, 0);
    let e = fit::fit_hydraulic_mount(
        &data,
        FitOptions {
            piston_area: -1.0,
            ..FitOptions::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.argument, "piston_area");
    // A chamber ratio that leaves the main rubber no stiffness.
    let e = fit::fit_hydraulic_mount(
        &data,
        FitOptions {
            chamber_ratio: 2.0,
            ..FitOptions::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.argument, "chamber_ratio");
    assert!(
        e.message.contains("leaves the main rubber no stiffness"),
        "{e}"
    );
}

/// sedan-hem with `snippet` in place of its hydraulic mount `right`, the
/// placeholders (position, radial rates) filled in.
fn placed(snippet: &str) -> String {
    let filled = snippet
        .replace("[X, Y, Z]", "[-0.05, 0.45, 0.75]")
        .replace("K_U, K_V", "110.0e+3, 110.0e+3")
        .replace("C_U, C_V", "80.0, 80.0");
    let entry: String = filled
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("  {l}\n"))
        .collect();
    let base = shake_core::example_yaml("sedan-hem").unwrap();
    let start = base.find("  - name: right").unwrap();
    let end = base.find("  - name: left").unwrap();
    format!("{}{}{}", &base[..start], entry, &base[end..])
}

#[test]
fn every_snippet_the_fit_gives_loads_as_a_model() {
    // Over areas from absurdly small to absurdly large and chamber ratios
    // up to their bound, the fit either refuses the options (naming them)
    // or gives a snippet that loads; never `.inf` or a value out of range.
    let (mount, h) = sedan_mount();
    let data = data_of(&HemGroups::of(&mount, &h), &grid(), 0.0, 0);
    let base = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    let q = base.characteristic;
    let rho_max = q.static_stiffness / q.fluid_stiffness;
    let areas = [1e-300, 1e-60, 1e-6, 5e-3, 1e3, 1e300];
    let ratios = [1e-300, 1e-6, 0.04, rho_max * (1.0 - 1e-9)];
    let (mut loaded, mut refused) = (0, 0);
    for &piston_area in &areas {
        for &track_area in &areas {
            for &chamber_ratio in &ratios {
                let options = FitOptions {
                    piston_area,
                    track_area,
                    chamber_ratio,
                    ..FitOptions::default()
                };
                match fit::fit_hydraulic_mount(&data, options) {
                    Ok(f) => {
                        let snippet = f.to_yaml("d.csv");
                        let fields = snippet.lines().filter(|l| !l.starts_with('#'));
                        assert!(
                            fields
                                .clone()
                                .all(|l| !l.contains("inf") && !l.contains("nan")),
                            "{snippet}"
                        );
                        Model::from_yaml_str(&placed(&snippet))
                            .unwrap_or_else(|e| panic!("{options:?}: {e}\n{snippet}"));
                        loaded += 1;
                    }
                    Err(e) => {
                        assert!(
                            ["areas", "chamber_ratio"].contains(&e.argument.as_str()),
                            "{options:?}: {e}"
                        );
                        refused += 1;
                    }
                }
            }
        }
    }
    assert!(
        loaded > 0 && refused > 0,
        "{loaded} loaded, {refused} refused"
    );
    // Near the ratio's bound the main rubber is almost gone: said.
    let near = FitOptions {
        chamber_ratio: rho_max * (1.0 - 1e-9),
        ..FitOptions::default()
    };
    let f = fit::fit_hydraulic_mount(&data, near).unwrap();
    assert!(
        f.warnings.iter().any(|w| w.contains("almost no stiffness")),
        "{:?}",
        f.warnings
    );
    assert!(base
        .warnings
        .iter()
        .all(|w| !w.contains("almost no stiffness")));
}

#[test]
fn the_snippet_reproduces_the_fit_through_the_model() {
    let (mount, h) = sedan_mount();
    let data = data_of(&HemGroups::of(&mount, &h), &grid(), 0.01, 11);
    let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    let snippet = fit.to_yaml("test data");
    assert!(snippet.contains("# Hydraulic mount identified by shake fit-mount from test data"));
    // Placed into the sedan in place of its hydraulic mount, with the
    // placeholders filled in, the model's K* is the fit's.
    let text = placed(&snippet);
    let model = Model::from_yaml_str(&text).unwrap();
    let (_, m, hm) = model.hydraulic_mounts().next().unwrap();
    for f in [1.0, 9.6, 25.0] {
        let a = axial_dynamic_stiffness(m, hm, TAU * f);
        let b = fit.dynamic_stiffness(&[f]).unwrap()[0];
        assert!((a - b).norm() <= 1e-12 * b.norm(), "{a} vs {b}");
    }
    // With the placeholders left in, the model is refused at the field.
    let base = shake_core::example_yaml("sedan-hem").unwrap();
    let (start, end) = (
        base.find("  - name: right").unwrap(),
        base.find("  - name: left").unwrap(),
    );
    let raw: String = snippet
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("  {l}\n"))
        .collect();
    let text = format!("{}{}{}", &base[..start], raw, &base[end..]);
    let e = Model::from_yaml_str(&text).unwrap_err();
    assert!(e.path.starts_with("mounts[0]"), "{e}");
}

#[test]
fn csv_in_both_forms_reads_the_same_data() {
    let (mount, h) = sedan_mount();
    let data = data_of(&HemGroups::of(&mount, &h), &grid()[..20], 0.0, 0);
    let mut a = String::from("frequency_hz,storage_n_per_m,loss_angle_deg\n");
    let mut b = String::from("frequency_hz,real,imag\r\n");
    for (f, k) in data.frequency_hz.iter().zip(&data.stiffness) {
        a.push_str(&format!("{f},{},{}\n", k.re, shake_core::phase_deg(*k)));
        b.push_str(&format!("{f}, {} ,{}\r\n", k.re, k.im));
    }
    let ra = MeasuredStiffness::from_csv_str(&a, "a.csv").unwrap();
    let rb = MeasuredStiffness::from_csv_str(&b, "b.csv").unwrap();
    assert_eq!(rb, data);
    for (x, y) in ra.stiffness.iter().zip(&data.stiffness) {
        assert!((x - y).norm() <= 1e-12 * y.norm());
    }
}

#[test]
fn bad_csvs_are_refused_at_their_line() {
    let head = "frequency_hz,storage_n_per_m,loss_angle_deg\n";
    let cases: &[(&str, &str)] = &[
        ("", "d.csv:1: the header must be"),
        ("frequency_hz,k\n1,2\n", "d.csv:1: the header must be"),
        (head, "d.csv: has a header but no data rows"),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,2e5,3\n2,2e5\n",
            "d.csv:3: expected 3 comma-separated numbers, got 2",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,2e5,3\n2,x,3\n",
            "d.csv:3: storage_n_per_m: `x` is not a finite number",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,2e5,3\n1,2e5,3\n",
            "d.csv:3: frequency_hz: frequencies must increase strictly",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,-2e5,3\n",
            "d.csv:2: storage_n_per_m: storage stiffness must be finite and > 0",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n1,2e5,95\n",
            "d.csv:2: loss_angle_deg: loss angle must be in 0..90 deg",
        ),
        (
            "frequency_hz,storage_n_per_m,loss_angle_deg\n-1,2e5,5\n",
            "d.csv:2: frequency_hz:",
        ),
        (
            "frequency_hz,real,imag\n1,2e5,-3\n",
            "d.csv:2: imag: loss stiffness (imaginary part) must be >= 0",
        ),
        (
            "frequency_hz,real,imag\n1,2e5,nan\n",
            "d.csv:2: imag: `nan` is not a finite number",
        ),
        (
            "frequency_hz,real,imag\n1,2e5,3\n\n2,2e5,3\n",
            "d.csv:3: expected 3 comma-separated numbers, got 1",
        ),
    ];
    for (text, want) in cases {
        let e = MeasuredStiffness::from_csv_str(text, "d.csv").unwrap_err();
        assert!(e.to_string().starts_with(want), "{text:?}: {e}");
    }
}

#[test]
fn array_input_is_checked() {
    let e = MeasuredStiffness::new(vec![1.0, 2.0], vec![Complex64::new(1.0, 0.0)]).unwrap_err();
    assert_eq!(e.argument, "stiffness");
    let e = MeasuredStiffness::new(
        vec![1.0, f64::NAN],
        vec![Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0)],
    )
    .unwrap_err();
    assert_eq!(e.argument, "frequency_hz[1]");
    let e = MeasuredStiffness::from_storage_loss(vec![1.0], &[1e5], &[90.0]).unwrap_err();
    assert_eq!(e.argument, "loss_angle_deg[0]");
}

/// The sedan mount with a rubber of constant loss factor 0.12 (filled
/// natural rubber) instead of viscous damping: `K* = k_w (1 + j eta) + k1 -
/// k1^2 / (k1 + k2 - w^2 M + j w B)`.
fn loss_factor_mount() -> HemGroups {
    let (mount, h) = sedan_mount();
    HemGroups {
        c_w: 0.0,
        eta_w: 0.12,
        ..HemGroups::of(&mount, &h)
    }
}

#[test]
fn the_loss_factor_mount_is_the_solvers() {
    // The groups' K* (the fit's model) against the solver's function on a
    // model-file mount with `loss_factor` on w, and the closed form.
    let g = loss_factor_mount();
    let (mut mount, h) = sedan_mount();
    mount.damping[2] = 0.0;
    mount.complex_stiffness[2] = Some(shake_core::model::ComplexStiffness::LossFactor {
        stiffness: mount.stiffness[2],
        loss_factor: 0.12,
    });
    for f in [0.5, 9.6, 40.0] {
        let w = TAU * f;
        let fluid = Complex64::new(g.k1 + g.k2 - w * w * g.mass_per_a2, w * g.damping_per_a2);
        let closed = Complex64::new(g.k_w, 0.12 * g.k_w) + g.k1 - g.k1 * g.k1 / fluid;
        let solver = axial_dynamic_stiffness(&mount, &h, w);
        for k in [g.dynamic_stiffness(w), solver] {
            assert!(
                (k - closed).norm() <= 1e-12 * closed.norm(),
                "{k} vs {closed}"
            );
        }
    }
}

/// Bench data of the loss-factor mount with 1 % seeded noise, fitted with
/// the viscous form: the viscous lumped model cannot follow it. The
/// residuals run in long stretches along frequency, the fit says so, and
/// its uncertainties widen until the truth of the static stiffness and of
/// the fluid step (the storage stiffness at 0 and its rise through the
/// fluid resonance, alike in both forms) lies within three of them
/// (without the widening: 4.3 and 8.8 standard uncertainties off).
#[test]
fn a_wrong_model_form_is_warned_about_and_widens_the_uncertainty() {
    let g = loss_factor_mount();
    let data = data_of(&g, &grid(), 0.01, 7);
    let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    let truth = HemCharacteristic::of(&g);
    let (k0, delta) = (truth.static_stiffness, truth.fluid_stiffness);
    let q = fit.characteristic;
    let s = fit.characteristic_uncertainty;
    eprintln!(
        "K0 {} +- {} (truth {k0}), Delta {} +- {} (truth {delta}), rho {}, z {:?}",
        q.static_stiffness,
        s[0],
        q.fluid_stiffness,
        s[1],
        fit.residual_correlation,
        fit.residual_runs_z
    );
    assert!(
        fit.warnings
            .iter()
            .any(|w| w.contains("residuals are structured")),
        "{:?}",
        fit.warnings
    );
    assert!(fit.residual_runs_z[0].min(fit.residual_runs_z[1]) < fit::STRUCTURED_RUNS_Z);
    assert!((q.static_stiffness - k0).abs() <= 3.0 * s[0]);
    assert!((q.fluid_stiffness - delta).abs() <= 3.0 * s[1]);
}

/// Each fitted value within four (finite, positive) standard uncertainties
/// of the truth.
fn within_four_sigma(seed: u64, names: &[&str], got: &[f64], sigma: &[f64], truth: &[f64]) {
    for (i, (&p, &s)) in got.iter().zip(sigma).enumerate() {
        assert!(
            s.is_finite() && s > 0.0,
            "seed {seed}, {}: sigma {s}",
            names[i]
        );
        assert!(
            (p - truth[i]).abs() <= 4.0 * s,
            "seed {seed}, {}: {p} vs {} (sigma {s})",
            names[i],
            truth[i]
        );
    }
}

/// The same data fitted with the loss-factor form (`--rubber loss-factor`):
/// unstructured residuals at the noise level, no warning, every identified
/// quantity and group within four standard uncertainties of the truth, and
/// a snippet whose model (`loss_factor` on w) has the fit's `K*`.
#[test]
fn the_loss_factor_form_fits_a_loss_factor_rubber() {
    let g = loss_factor_mount();
    let options = FitOptions {
        rubber: RubberDamping::LossFactor,
        ..FitOptions::default()
    };
    for seed in [7, 8] {
        let data = data_of(&g, &grid(), 0.01, seed);
        let fit = fit::fit_hydraulic_mount(&data, options).unwrap();
        assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
        assert!(fit
            .residual_runs_z
            .iter()
            .all(|z| *z > fit::STRUCTURED_RUNS_Z));
        assert_eq!(fit.identified_names()[2], "rubber_loss_stiffness");
        assert_eq!(fit.group_names()[1], "eta_w");
        within_four_sigma(
            seed,
            &fit.identified_names(),
            &fit.characteristic.to_array(),
            &fit.characteristic_uncertainty,
            &HemCharacteristic::of(&g).to_array(),
        );
        // At the truth's own chamber ratio the groups are the truth's.
        let rho = g.k2 / g.k1;
        let at_rho = fit::fit_hydraulic_mount(
            &data,
            FitOptions {
                chamber_ratio: rho,
                ..options
            },
        )
        .unwrap();
        within_four_sigma(
            seed,
            &at_rho.group_names(),
            &at_rho.groups.to_array(),
            &at_rho.uncertainty,
            &g.to_array(),
        );
        assert!(
            (0.5..0.9).contains(&fit.rms_storage_percent),
            "{}",
            fit.rms_storage_percent
        );
        let snippet = fit.to_yaml("loss-factor bench");
        assert!(snippet.contains("loss_factor: [0.0, 0.0, "), "{snippet}");
        let model = Model::from_yaml_str(&placed(&snippet)).unwrap();
        let (_, m, hm) = model.hydraulic_mounts().next().unwrap();
        for f in [1.0, 9.6, 25.0] {
            let a = axial_dynamic_stiffness(m, hm, TAU * f);
            let b = fit.dynamic_stiffness(&[f]).unwrap()[0];
            assert!((a - b).norm() <= 1e-12 * b.norm(), "{a} vs {b}");
        }
    }
}

/// The snippet states the data's frequency range (`data_range_hz`); a sweep
/// of the model beyond it is warned about, naming the mount and both
/// ranges, one inside it is not; a bad range is refused at its field.
#[test]
fn a_fitted_mount_used_beyond_its_data_is_warned_about() {
    let (mount, h) = sedan_mount();
    let f: Vec<f64> = (0..60).map(|i| 2.0 + 0.5 * i as f64).collect(); // 2 .. 31.5 Hz
    let data = data_of(&HemGroups::of(&mount, &h), &f, 0.0, 0);
    let fit = fit::fit_hydraulic_mount(&data, FitOptions::default()).unwrap();
    let snippet = fit.to_yaml("bench");
    assert!(
        snippet.contains("  data_range_hz: [2.0, 31.5]\n"),
        "{snippet}"
    );
    let text = placed(&snippet);
    let model = Model::from_yaml_str(&text).unwrap();
    let i = model.mounts().iter().position(|m| m.name == "hem").unwrap();
    assert_eq!(model.mounts()[i].data_range_hz, Some((2.0, 31.5)));
    let solver = model.solver();
    let w = solver.outside_data(&[0.5, 10.0, 40.0]);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains(&format!("mounts[{i}] (hem)"))
            && w[0].contains("0.5 to 40 Hz leaves 2 to 31.5 Hz"),
        "{}",
        w[0]
    );
    assert!(solver.outside_data(&[2.0, 10.0, 31.5]).is_empty());
    for bad in ["[31.5, 2.0]", "[-1.0, 5.0]", "[1.0, .inf]"] {
        let t = text.replace(
            "data_range_hz: [2.0, 31.5]",
            &format!("data_range_hz: {bad}"),
        );
        let e = Model::from_yaml_str(&t).unwrap_err();
        assert_eq!(e.path, format!("mounts[{i}].data_range_hz"), "{bad}: {e}");
        assert!(e.line.is_some(), "{bad}: {e}");
    }
}
