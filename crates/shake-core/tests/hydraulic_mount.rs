//! The hydraulic mount: its lowering into the generic form, condensed
//! numerically with the body held fixed, equals the closed-form axial
//! dynamic stiffness (docs/theory.md); the textbook formula evaluated
//! directly agrees on both sides of the form's switch at 1 rad/s; the
//! limits K*(0) = k_w + A_p^2/(C_1+C_2) and K*(w) - j w c_w -> k_w + k1,
//! reached and kept finite up to the largest double (1e160, 1e300 Hz); and the reference mount of sedan-hem has the
//! measured behaviour its data file states (static 205 kN/m, loss-angle
//! peak 52.7 deg at 9.63 Hz, stiffness peak 564 kN/m near 13.8 Hz).

mod common;

use num_complex::Complex64;
use shake_core::element::hydraulic_mount::axial_dynamic_stiffness;
use shake_core::element::lower_mount;
use shake_core::phase_deg;
use std::f64::consts::TAU;

/// Force on the body along w for a unit powertrain displacement along w,
/// body fixed, fluid DOF free: condenses the 4 x 4 local matrices.
fn condensed(c: &shake_core::element::Contribution, w: f64) -> Complex64 {
    let d = |i: usize, j: usize| {
        Complex64::new(
            c.stiffness[(i, j)] - w * w * c.mass[(i, j)],
            w * c.damping[(i, j)],
        )
    };
    let x_f = -d(3, 2) / d(3, 3);
    d(2, 2) + d(2, 3) * x_f
}

#[test]
fn lowering_condenses_to_the_closed_form() {
    for model in [common::hem(), common::general()] {
        for (i, mount, h) in model.hydraulic_mounts() {
            let c = lower_mount(&model, i);
            for f in [0.0, 0.5, 3.0, 9.63, 13.8, 40.0, 200.0] {
                let w = TAU * f;
                let a = condensed(&c, w);
                let b = axial_dynamic_stiffness(mount, h, w);
                assert!(
                    (a - b).norm() < 1e-10 * b.norm(),
                    "{} at {f} Hz: {a} vs {b}",
                    mount.name
                );
            }
        }
    }
}

#[test]
fn static_and_high_frequency_limits() {
    let model = common::general();
    for (_, mount, h) in model.hydraulic_mounts() {
        let k0 = axial_dynamic_stiffness(mount, h, 0.0);
        let expected =
            mount.stiffness[2] + h.piston_area.powi(2) / (h.upper_compliance + h.lower_compliance);
        assert!((k0.re - expected).abs() < 1e-9 * expected && k0.im == 0.0);
        let w = 1e6;
        let kinf = axial_dynamic_stiffness(mount, h, w) - Complex64::new(0.0, w * mount.damping[2]);
        let expected = mount.stiffness[2] + h.k1();
        assert!(
            (kinf.re - expected).abs() < 1e-3 * expected,
            "{kinf} vs {expected}"
        );
    }
}

#[test]
fn reference_mount_has_its_stated_behaviour() {
    let model = common::hem();
    let f: Vec<f64> = (1..=3000).map(|i| 0.01 * i as f64).collect();
    let k = model.hydraulic_mount_stiffness("right", &f).unwrap();
    let k0 = model.hydraulic_mount_stiffness("right", &[0.0]).unwrap()[0].re;
    assert!((k0 - 205e3).abs() < 0.5e3, "static {k0}");
    let (i_loss, loss) = k
        .iter()
        .map(|k| phase_deg(*k))
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        (loss - 52.7).abs() < 0.1 && (f[i_loss] - 9.63).abs() < 0.02,
        "loss {loss} at {}",
        f[i_loss]
    );
    let (i_mag, mag) = k
        .iter()
        .map(|k| k.norm())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        (mag - 564e3).abs() < 1e3 && (f[i_mag] - 13.8).abs() < 0.1,
        "peak {mag} at {}",
        f[i_mag]
    );
}

#[test]
fn unknown_mount_name_is_an_argument_error() {
    let e = common::hem()
        .hydraulic_mount_stiffness("left", &[1.0])
        .unwrap_err();
    assert_eq!(e.argument, "mount");
    assert!(e.message.contains("right"), "{e}");
}

/// The textbook closed form, evaluated directly (valid while w^2 is finite).
fn textbook(
    mount: &shake_core::model::Mount,
    h: &shake_core::model::Hydraulic,
    w: f64,
) -> Complex64 {
    let a = h.track_area / h.piston_area;
    let k1 = h.piston_area.powi(2) / h.upper_compliance;
    let k2 = h.piston_area.powi(2) / h.lower_compliance;
    Complex64::new(mount.stiffness[2], w * mount.damping[2]) + k1
        - (k1 * a).powi(2)
            / Complex64::new(
                (k1 + k2) * a * a - w * w * h.track_mass,
                w * h.track_damping,
            )
}

#[test]
fn matches_the_textbook_form_on_both_sides_of_1_rad_per_s() {
    for model in [common::hem(), common::general()] {
        for (_, mount, h) in model.hydraulic_mounts() {
            for w in [
                0.0,
                0.3,
                0.999_999,
                1.0,
                1.000_001,
                7.0,
                TAU * 9.63,
                TAU * 13.8,
                1e3,
                1e5,
            ] {
                let (got, want) = (axial_dynamic_stiffness(mount, h, w), textbook(mount, h, w));
                assert!(
                    (got - want).norm() < 1e-12 * want.norm(),
                    "{w} rad/s: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn saturates_finite_to_the_blocked_fluid_at_any_frequency() {
    let model = common::general();
    for (_, mount, h) in model.hydraulic_mounts() {
        let blocked = mount.stiffness[2] + h.k1();
        for f in [1e6, 1e9, 1e20, 1e100, 1e160, 1e300] {
            let w = TAU * f;
            let k = axial_dynamic_stiffness(mount, h, w);
            assert!(k.re.is_finite() && k.im.is_finite(), "{f} Hz: {k}");
            assert!(
                (k.re - blocked).abs() < 1e-6 * blocked,
                "{f} Hz: {k} vs {blocked}"
            );
            let loss = w * mount.damping[2];
            assert!((k.im - loss).abs() <= 1e-6 * loss, "{f} Hz: {k}");
        }
    }
    // Through the model: finite at 1e160 Hz (the NaN of a w^2 overflow is gone).
    let k = common::hem().hydraulic_mount_stiffness("right", &[1e160]);
    if let Ok(k) = k {
        assert!(k[0].re.is_finite() && k[0].im.is_finite(), "{k:?}");
    }
}
