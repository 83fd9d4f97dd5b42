//! Nonlinear static curves and the operating point against closed forms:
//! a curve that is a straight line is that linear rate (whatever
//! `stiffness` says); a single mount, and a symmetric box of four, land
//! exactly on the data point that carries their share of the weight; the
//! tangent rate is the finite difference of the curve; a flat curve beyond
//! the load has no equilibrium (the error carries the residual); stops give
//! a clearance and a warning; the operating point moves the heave mode to
//! `sqrt(ratio F'(d) / m) / 2 pi`; bad curves are named by field and line.

use shake_core::modes::vehicle::natural_frequencies_hz;
use shake_core::statics::{
    at_operating_point, operating_case, static_response, LoadCase, Support, STANDARD_GRAVITY,
};
use shake_core::{Error, Model, SolveError};
use std::f64::consts::TAU;

const G: f64 = STANDARD_GRAVITY;
const MASS: f64 = 150.0;

/// One mount under the CoG of a 150 kg powertrain, held in rotation by its
/// rotational rates, its w axis following `curve` (YAML flow mapping).
fn one_mount(curve: &str) -> String {
    format!(
        "name: one\npowertrain:\n  mass: {MASS}\n  cog: [0, 0, 0.5]\n  inertia: {{ixx: 5, iyy: 5, izz: 5}}\n\
         load_cases:\n  - {{name: drive, torque: 10.0}}\n\
         mounts:\n  - name: m\n    position: [0, 0, 0.5]\n    stiffness: [1.0e+5, 2.0e+5, 3.0e+5]\n\
         \x20   rotational_stiffness: [1.0e+4, 1.0e+4, 1.0e+4]\n    static_curve:\n      w: {curve}\n"
    )
}

/// The weight `W = m g` and a progressive curve through `(-4 mm, -W)`.
fn progressive() -> String {
    let w = MASS * G;
    format!(
        "{{deflection: [-0.012, -0.008, -0.004, -0.002, 0.0, 0.004], \
         force: [{}, {}, {}, {}, 0.0, {}]}}",
        -6.0 * w,
        -2.5 * w,
        -w,
        -0.4 * w,
        0.8 * w
    )
}

fn gravity(model: &Model) -> shake_core::statics::StaticResponse {
    static_response(model, &[LoadCase::gravity()], Support::BodyHeld).unwrap()
}

#[test]
fn a_straight_curve_is_its_linear_rate() {
    // stiffness says 3e5 along w, the curve says 2e5: the curve rules statics.
    let model = Model::from_yaml_str(&one_mount(
        "{deflection: [-0.01, 0.0, 0.01], force: [-2000.0, 0.0, 2000.0]}",
    ))
    .unwrap();
    let r = gravity(&model);
    let z = r.powertrain_displacement[[0, 2]];
    assert!((z + MASS * G / 2.0e5).abs() < 1e-14, "{z}");
    assert!((r.mount_load[[0, 0, 2]] + MASS * G).abs() < 1e-9);
    assert!((r.mount_rate[[0, 0, 2]] - 2.0e5).abs() < 1e-6);
    // The linear axes keep their rates; no stops, infinite clearance.
    assert_eq!(r.mount_rate[[0, 0, 0]], 1.0e5);
    assert!(r.mount_clearance[[0, 0, 2]].is_infinite());
    assert!(r.residual < 1e-12, "{}", r.residual);
}

#[test]
fn one_mount_lands_on_the_data_point_that_carries_the_weight() {
    let model = Model::from_yaml_str(&one_mount(&progressive())).unwrap();
    let r = gravity(&model);
    assert!(
        (r.mount_deflection[[0, 0, 2]] + 0.004).abs() < 1e-12,
        "{}",
        r.mount_deflection
    );
    assert!((r.powertrain_displacement[[0, 2]] + 0.004).abs() < 1e-12);
    assert!((r.mount_load[[0, 0, 2]] + MASS * G).abs() < 1e-9);
    // The resultant on the held body is the weight, curve and all.
    assert!((r.resultant_force[[0, 2]] + MASS * G).abs() < 1e-9);
    // Newton's method took steps: the linear start (3e5) is far from it.
    assert!(r.iterations >= 2, "{}", r.iterations);
    assert!(r.residual < 1e-10);
}

#[test]
fn a_symmetric_box_shares_the_weight_on_its_curves() {
    let w4 = 200.0 * G / 4.0;
    let curve = format!(
        "{{deflection: [-0.01, -0.006, -0.003, 0.0, 0.003], force: [{}, {}, {}, 0.0, {}]}}",
        -5.0 * w4,
        -w4,
        -0.3 * w4,
        0.3 * w4
    );
    let mut text = String::from(
        "name: box\npowertrain:\n  mass: 200.0\n  cog: [0.0, 0.0, 0.6]\n  inertia: {ixx: 10.0, iyy: 8.0, izz: 12.0}\nmounts:\n",
    );
    for (name, x, y) in [
        ("fl", -0.3, -0.4),
        ("fr", -0.3, 0.4),
        ("rl", 0.3, -0.4),
        ("rr", 0.3, 0.4),
    ] {
        text += &format!(
            "  - {{name: {name}, position: [{x}, {y}, 0.6], stiffness: [20.0e+3, 30.0e+3, 150.0e+3], \
             static_curve: {{w: {curve}}}}}\n"
        );
    }
    let model = Model::from_yaml_str(&text).unwrap();
    let r = gravity(&model);
    for m in 0..4 {
        assert!((r.mount_deflection[[0, m, 2]] + 0.006).abs() < 1e-12);
        assert!((r.mount_load[[0, m, 2]] + w4).abs() < 1e-9);
    }
    for i in [0, 1, 3, 4, 5] {
        assert!(r.powertrain_displacement[[0, i]].abs() < 1e-12);
    }
}

#[test]
fn the_tangent_rate_is_the_curves_finite_difference() {
    let model = Model::from_yaml_str(&one_mount(&progressive())).unwrap();
    let cases = [
        LoadCase::gravity(),
        LoadCase {
            name: "1.3 g".into(),
            acceleration: [0.0, 0.0, -1.3 * G],
            crank_torque: 0.0,
            forces: Vec::new(),
        },
    ];
    let r = static_response(&model, &cases, Support::BodyHeld).unwrap();
    let curve = model.mounts()[0].static_curves[2].as_ref().unwrap();
    for k in 0..2 {
        let d = r.mount_deflection[[k, 0, 2]];
        let h = 1e-9;
        let fd = (curve.force(d + h) - curve.force(d - h)) / (2.0 * h);
        let rate = r.mount_rate[[k, 0, 2]];
        assert!((rate - fd).abs() < 1e-6 * fd, "case {k}: {rate} vs {fd}");
        // The equilibrium holds: the curve's force is the weight.
        assert!((curve.force(d) + MASS * G * (1.0 + 0.3 * k as f64)).abs() < 1e-8);
    }
    // Between the data points the curve is not linear: 1.3 g does not move 1.3 times as far.
    let ratio = r.mount_deflection[[1, 0, 2]] / r.mount_deflection[[0, 0, 2]];
    assert!((ratio - 1.3).abs() > 0.05, "{ratio}");
}

#[test]
fn a_curve_flat_beyond_the_load_has_no_equilibrium() {
    let model = Model::from_yaml_str(&one_mount(
        "{deflection: [-0.02, -0.01, 0.0, 0.01], force: [-1000.0, -1000.0, 0.0, 1000.0]}",
    ))
    .unwrap();
    let e = static_response(&model, &[LoadCase::gravity()], Support::BodyHeld).unwrap_err();
    let Error::Solve(SolveError::NoStaticEquilibrium { case, residual, .. }) = &e else {
        panic!("{e:?}");
    };
    assert_eq!(case, "gravity");
    assert!(*residual > 1e-3, "{residual}");
    let text = e.to_string();
    assert!(
        text.contains("no static equilibrium for load case `gravity`"),
        "{text}"
    );
    assert!(text.contains("residual"), "{text}");
}

#[test]
fn a_stop_gives_a_clearance_and_a_warning_past_it() {
    let curve = progressive().replace('}', ", stops: [-0.003, 0.002]}");
    let model = Model::from_yaml_str(&one_mount(&curve)).unwrap();
    let r = gravity(&model);
    assert!(
        (r.mount_clearance[[0, 0, 2]] + 0.001).abs() < 1e-12,
        "{}",
        r.mount_clearance
    );
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    assert!(
        r.warnings[0].contains("mount `m` w deflects -4.000 mm, past its stop at -3.000 mm"),
        "{:?}",
        r.warnings
    );
    // Far from its stops a mount has room: the nearer one's distance.
    let curve = progressive().replace('}', ", stops: [-0.010, 0.002]}");
    let r = gravity(&Model::from_yaml_str(&one_mount(&curve)).unwrap());
    assert!((r.mount_clearance[[0, 0, 2]] - 0.006).abs() < 1e-12);
    assert!(r.warnings.is_empty());
}

#[test]
fn the_operating_point_moves_the_heave_mode_by_the_slope() {
    for extra in ["", ", dynamic_ratio: 1.4"] {
        let curve = progressive().replace('}', &format!("{extra}}}"));
        let model = Model::from_yaml_str(&one_mount(&curve)).unwrap();
        let ratio = if extra.is_empty() { 1.0 } else { 1.4 };
        let (at, point) =
            at_operating_point(&model, &operating_case(&model, "gravity").unwrap()).unwrap();
        assert_eq!(point.rates.len(), 1);
        let rate = &point.rates[0];
        let curve = model.mounts()[0].static_curves[2].as_ref().unwrap();
        let h = 1e-9;
        let slope = (curve.force(-0.004 + h) - curve.force(-0.004 - h)) / (2.0 * h);
        assert!((rate.static_rate - slope).abs() < 1e-6 * slope);
        assert!((rate.dynamic_rate - ratio * slope).abs() < 1e-6 * slope);
        assert_eq!(rate.rate_before, 3.0e5);
        assert_eq!(at.mounts()[0].stiffness[2], rate.dynamic_rate);
        // The mount sits under the CoG: heave alone, sqrt(k / m).
        // (the rate is the finite-difference slope times the ratio, checked above)
        let expected = (rate.dynamic_rate / MASS).sqrt() / TAU;
        let before = (3.0e5 / MASS).sqrt() / TAU;
        let closest = |f: &[f64], x: f64| {
            f.iter().copied().fold(f64::NAN, |b, v| {
                if b.is_nan() || (v - x).abs() < (b - x).abs() {
                    v
                } else {
                    b
                }
            })
        };
        let now = natural_frequencies_hz(&at).unwrap();
        let was = natural_frequencies_hz(&model).unwrap();
        assert!(
            (closest(&now, expected) - expected).abs() < 1e-9 * expected,
            "{now:?} {expected}"
        );
        assert!((closest(&was, before) - before).abs() < 1e-9 * before);
        assert!(
            point.describe(&model).contains("m.w"),
            "{}",
            point.describe(&model)
        );
    }
}

#[test]
fn a_dynamic_rate_table_is_read_at_the_preload() {
    let w = MASS * G;
    let curve = progressive().replace(
        '}',
        &format!(
            ", dynamic_rate: {{preload: [{}, {}], rate: [8.0e+5, 4.0e+5]}}}}",
            -2.0 * w,
            0.0
        ),
    );
    let model = Model::from_yaml_str(&one_mount(&curve)).unwrap();
    let (at, point) = at_operating_point(&model, &LoadCase::gravity()).unwrap();
    // Preload -W is halfway: a straight table gives 6e5.
    assert!(
        (point.rates[0].dynamic_rate - 6.0e5).abs() < 1e-6,
        "{:?}",
        point.rates
    );
    assert!((at.mounts()[0].stiffness[2] - 6.0e5).abs() < 1e-6);
    assert!(point.warnings.is_empty());
}

#[test]
fn an_operating_point_needs_a_curve_and_a_known_case() {
    let linear = Model::from_yaml_str(
        &one_mount("{deflection: [-0.01, 0.0], force: [-1.0, 0.0]}").replace(
            "    static_curve:\n      w: {deflection: [-0.01, 0.0], force: [-1.0, 0.0]}\n",
            "",
        ),
    )
    .unwrap();
    let e = at_operating_point(&linear, &LoadCase::gravity()).unwrap_err();
    assert!(
        e.to_string()
            .contains("no mount of `one` has a `static_curve`"),
        "{e}"
    );
    let model = Model::from_yaml_str(&one_mount(&progressive())).unwrap();
    let e = operating_case(&model, "drive:nope").unwrap_err();
    assert_eq!(e.argument, "operating_point");
    assert!(
        e.message
            .contains("no load case named `nope`; the model's: drive"),
        "{}",
        e.message
    );
    assert_eq!(
        operating_case(&model, "drive:drive").unwrap().crank_torque,
        10.0
    );
    assert_eq!(operating_case(&model, "drive").unwrap().name, "drive");
}

#[test]
fn bad_curves_are_named_by_field_and_line() {
    let bad = |curve: &str| Model::from_yaml_str(&one_mount(curve)).unwrap_err();
    let e = bad("{deflection: [-0.01, 0.0, 0.01], force: [-10.0, 0.0, -5.0]}");
    assert_eq!(e.path, "mounts[0].static_curve.w.force[2]");
    assert!(e.message.contains("must not decrease"), "{e}");
    assert_eq!(e.line, Some(14), "{e}");
    let e = bad("{deflection: [-0.01, 0.01, 0.0], force: [-10.0, 0.0, 5.0]}");
    assert_eq!(e.path, "mounts[0].static_curve.w.deflection[2]");
    let e = bad("{deflection: [-0.01, 0.0, 0.01], force: [-10.0, 1.0, 5.0]}");
    assert_eq!(e.path, "mounts[0].static_curve.w.force");
    assert!(e.message.contains("must be 0 at zero deflection"), "{e}");
    let e = bad("{deflection: [0.001, 0.01], force: [0.0, 5.0]}");
    assert!(e.message.contains("must hold 0"), "{e}");
    let e = bad("{deflection: [-0.01, 0.01], force: [-10.0, 10.0], stops: [0.001, 0.002]}");
    assert_eq!(e.path, "mounts[0].static_curve.w.stops");
    let e = bad("{deflection: [-0.01, 0.01], force: [-10.0, 10.0], dynamic_ratio: 0}");
    assert_eq!(e.path, "mounts[0].static_curve.w.dynamic_ratio");
    let e = bad("{deflection: [-0.01, 0.01]}");
    assert_eq!(e.path, "mounts[0].static_curve.w.force");
    let e = bad("{deflection: [-0.01, 0.01], force: [-10.0, 10.0], dynamic_ratio: 1.2, dynamic_rate: {preload: [0, 1], rate: [1, 1]}}");
    assert_eq!(e.path, "mounts[0].static_curve.w.dynamic_rate");
    // A hydraulic mount's axial rate is its fluid model's.
    let hem = shake_core::example_yaml("sedan-hem").unwrap().replacen(
        "    hydraulic:",
        "    static_curve: {w: {deflection: [-0.01, 0.01], force: [-10.0, 10.0]}}\n    hydraulic:",
        1,
    );
    let e = Model::from_yaml_str(&hem).unwrap_err();
    assert!(e.path.ends_with("static_curve.w"), "{e}");
    assert!(e.message.contains("hydraulic"), "{e}");
}

#[test]
fn a_curve_csv_states_its_units_and_errors_name_its_line() {
    let dir = std::env::temp_dir().join(format!("shake-curve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model_at = |csv: &str| {
        std::fs::write(dir.join("w.csv"), csv).unwrap();
        std::fs::write(dir.join("m.yaml"), one_mount("{file: w.csv}")).unwrap();
        Model::from_path(dir.join("m.yaml"))
    };
    let w = MASS * G;
    let inline = Model::from_yaml_str(&one_mount(&progressive())).unwrap();
    let csv = format!(
        "# supplier sheet\ndeflection_mm,force_kn\n-12,{}\n-8,{}\n-4,{}\n-2,{}\n0,0\n4,{}\n",
        -6.0 * w / 1e3,
        -2.5 * w / 1e3,
        -w / 1e3,
        -0.4 * w / 1e3,
        0.8 * w / 1e3
    );
    let from_csv = model_at(&csv).unwrap();
    let (a, b) = (gravity(&inline), gravity(&from_csv));
    assert!((a.mount_deflection[[0, 0, 2]] - b.mount_deflection[[0, 0, 2]]).abs() < 1e-12);
    // The model's file names the CSV by its absolute path (reads back anywhere).
    let files: Vec<&str> = from_csv.file().table_files().collect();
    assert_eq!(files.len(), 1);
    assert!(std::path::Path::new(files[0]).is_absolute(), "{files:?}");
    let e = model_at("deflection_mm,force_n\n-1,-5\n0,0\n1,-1\n").unwrap_err();
    assert_eq!(e.path, "mounts[0].static_curve.w.file");
    assert!(e.message.contains("line 4: force must not decrease"), "{e}");
    let e = model_at("deflection,force\n-1,-5\n0,0\n").unwrap_err();
    assert!(
        e.message
            .contains("line 1: the header must be one of `deflection_m,force_n`"),
        "{e}"
    );
}

#[test]
fn a_free_play_is_crossed_to_the_point_that_carries_the_weight() {
    // +-1 mm of free play (no force), then the rubber: the weight lands on
    // the data point at -4 mm; Newton's method never stalls on the flat part.
    let w = MASS * G;
    let curve = format!(
        "{{deflection: [-0.008, -0.004, -0.001, 0.0, 0.001, 0.004], \
         force: [{}, {}, 0.0, 0.0, 0.0, {}]}}",
        -3.0 * w,
        -w,
        w
    );
    let model = Model::from_yaml_str(&one_mount(&curve)).unwrap();
    let r = gravity(&model);
    assert!((r.mount_deflection[[0, 0, 2]] + 0.004).abs() < 1e-12);
    // Unloaded, the mount sits in its free play with no rate.
    let curve = model.mounts()[0].static_curves[2].as_ref().unwrap();
    assert_eq!(curve.force_and_slope(0.0005), (0.0, 0.0));
}

#[test]
fn a_curve_holds_where_its_stiffness_is_zero() {
    // `stiffness` 0 along w: the linear start is singular, the unloaded
    // curve's tangent starts Newton's method instead.
    let text =
        one_mount(&progressive()).replace("[1.0e+5, 2.0e+5, 3.0e+5]", "[1.0e+5, 2.0e+5, 0.0]");
    let model = Model::from_yaml_str(&text).unwrap();
    let r = gravity(&model);
    assert!((r.mount_deflection[[0, 0, 2]] + 0.004).abs() < 1e-12);
}

#[test]
fn a_model_with_curves_reads_back_from_its_yaml_and_json() {
    let model = Model::example("sedan-hem-i4").unwrap();
    assert!(model.mounts()[1].static_curves[2].is_some());
    let back = Model::from_yaml_str(&model.to_yaml_string()).unwrap();
    assert_eq!(back, model);
    let back = Model::from_yaml_str(&model.file().to_json_string()).unwrap();
    assert_eq!(back, model);
    // In millimetres the inline curve and stops convert; the result is the same.
    let mm = Model::from_yaml_str(
        &one_mount(&progressive())
            .replacen("name: one\n", "name: one\nunits: {length: mm}\n", 1)
            .replace("cog: [0, 0, 0.5]", "cog: [0, 0, 500]")
            .replace("position: [0, 0, 0.5]", "position: [0, 0, 500]")
            .replace(
                "[-0.012, -0.008, -0.004, -0.002, 0.0, 0.004]",
                "[-12, -8, -4, -2, 0, 4]",
            )
            .replace(
                "stiffness: [1.0e+5, 2.0e+5, 3.0e+5]",
                "stiffness: [100, 200, 300]",
            )
            .replace(
                "rotational_stiffness: [1.0e+4, 1.0e+4, 1.0e+4]",
                "rotational_stiffness: [1.0e+7, 1.0e+7, 1.0e+7]",
            )
            .replace(
                "inertia: {ixx: 5, iyy: 5, izz: 5}",
                "inertia: {ixx: 5.0e+6, iyy: 5.0e+6, izz: 5.0e+6}",
            ),
    )
    .unwrap();
    let si = Model::from_yaml_str(&one_mount(&progressive())).unwrap();
    let (a, b) = (gravity(&mm), gravity(&si));
    assert!((a.mount_deflection[[0, 0, 2]] - b.mount_deflection[[0, 0, 2]]).abs() < 1e-12);
}

#[test]
fn a_curve_far_from_its_stiffness_is_noted() {
    // The data in mm under a header in m: 1000 times too soft.
    let text = one_mount(&progressive().replace(
        "[-0.012, -0.008, -0.004, -0.002, 0.0, 0.004]",
        "[-12.0, -8.0, -4.0, -2.0, 0.0, 4.0]",
    ));
    let notes = shake_core::plausibility::warnings(&Model::from_yaml_str(&text).unwrap());
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert_eq!(notes[0].path, "mounts[0].static_curve.w");
    assert!(
        notes[0].message.contains("check the curve's units"),
        "{}",
        notes[0].message
    );
    // The built-in curves sit near their rates.
    let i4 = Model::example("sedan-hem-i4").unwrap();
    assert!(shake_core::plausibility::warnings(&i4).is_empty());
}
