//! Frequency-based substructuring against the assembled model: shake's own
//! rigid body, suspensions and tires written as FRFs (powertrain, mounts
//! and links taken out) and coupled back to the powertrain on its mounts
//! gives the full-vehicle model's seat-track accelerations, mount and link
//! forces and powertrain motion for road and engine inputs; the receiver
//! response is exactly the sum of its transfer paths.

use num_complex::Complex64;
use shake_core::substructure::{couple, BodyFrf};
use shake_core::{Model, ResponseId};
use std::f64::consts::TAU;

/// sedan-hem with every kind of connector direction the interface carries:
/// the lumped hydraulic mount (its fluid DOF), viscous and loss-factor
/// rubber, a link with a loss factor, and two excitations on the powertrain.
pub fn model() -> Model {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    let text = text.replace(
        "    stiffness: [100.0e+3, 80.0e+3, 180.0e+3]\n    damping: [60.0, 60.0, 100.0]",
        "    stiffness: [100.0e+3, 80.0e+3, 180.0e+3]\n    loss_factor: [0.12, 0.10, 0.15]",
    );
    assert!(text.contains("loss_factor: [0.12"), "the example changed");
    let extra = "links:\n  - {name: strut, powertrain_point: [0.25, 0.0, 0.45], \
                 body_point: [0.55, 0.1, 0.40], stiffness: 3.0e5, loss_factor: 0.2}\n\
                 excitations:\n  - name: engine_torque\n    torque: crank\n  \
                 - name: engine_vertical\n    force: [0, 0, 1]\n    at: [-0.05, 0.05, 0.70]\n";
    Model::from_yaml_str(&format!("{text}{extra}")).unwrap()
}

fn grid() -> Vec<f64> {
    (0..400).map(|i| 0.5 + 0.125 * i as f64).collect()
}

/// Largest `|a - b|` over the largest `|b|`.
pub fn relative(a: impl Iterator<Item = Complex64>, b: impl Iterator<Item = Complex64>) -> f64 {
    let (mut diff, mut size) = (0.0f64, 0.0f64);
    for (a, b) in a.zip(b) {
        diff = diff.max((a - b).norm());
        size = size.max(b.norm());
    }
    assert!(size > 0.0);
    diff / size
}

#[test]
fn the_rigid_body_as_frfs_coupled_back_is_the_assembled_model() {
    let m = model();
    let f = grid();
    let full = m.frequency_response(&f).unwrap();
    let body = BodyFrf::of_model(&m, &f).unwrap();
    assert_eq!(body.interface, ["right", "left", "front", "rear", "strut"]);
    assert_eq!(body.receivers, ["driver"]);
    let c = couple(&m, &body).unwrap();
    assert_eq!(c.inputs, full.labels.inputs);
    let n_in = c.inputs.len();
    assert_eq!(n_in, 6);
    let labels = &full.labels;
    let mut worst = 0.0f64;
    for j in 0..n_in {
        // the seat track
        let seat = ResponseId::parse("accel:seat.driver", labels).unwrap();
        let a = c.receiver_acceleration(0);
        let e = relative(
            (0..f.len()).map(|i| a[[i, j]]),
            (0..f.len()).map(|i| full.value(seat, i, j)),
        );
        assert!(e < 1e-9, "seat, input {}: {e:e}", c.inputs[j]);
        worst = worst.max(e);
        // every connector's force on the body, x y z
        for (k, name) in c.connectors.iter().enumerate() {
            for (axis, x) in ["x", "y", "z"].iter().enumerate() {
                let kind = if k < m.mounts().len() {
                    "mount"
                } else {
                    "link"
                };
                let id = ResponseId::parse(&format!("force:{kind}.{name}.{x}"), labels).unwrap();
                let e = relative(
                    (0..f.len()).map(|i| c.interface_force[[i, 3 * k + axis, j]]),
                    (0..f.len()).map(|i| full.value(id, i, j)),
                );
                assert!(e < 1e-9, "{name}.{x}, input {}: {e:e}", c.inputs[j]);
                worst = worst.max(e);
            }
        }
        // the powertrain's six DOFs
        for q in 0..6 {
            let id = ResponseId::Displacement(q);
            let e = relative(
                (0..f.len()).map(|i| c.powertrain[[i, q, j]]),
                (0..f.len()).map(|i| full.value(id, i, j)),
            );
            assert!(e < 1e-9, "powertrain {q}, input {}: {e:e}", c.inputs[j]);
        }
    }
    assert!(worst > 0.0);
    eprintln!("rigid body as FRFs: largest relative difference {worst:e}");
}

#[test]
fn the_paths_sum_to_the_coupled_response() {
    let m = model();
    let f = grid();
    let c = couple(&m, &BodyFrf::of_model(&m, &f).unwrap()).unwrap();
    let mut sum = c.direct_path(0);
    for k in 0..c.n_connectors() {
        for axis in 0..3 {
            sum += &c.path(0, k, axis);
        }
    }
    let y = c.receiver.slice(ndarray::s![.., 0, ..]);
    let e = relative(sum.iter().copied(), y.iter().copied());
    assert!(e < 1e-12, "{e:e}");
    // an engine input has no direct path; a road input has one
    let direct = c.direct_path(0);
    assert!(direct.column(4).iter().all(|v| v.norm() == 0.0));
    assert!(direct.column(0).iter().any(|v| v.norm() > 0.0));
    // the right (hydraulic) mount's vertical path carries part of the
    // engine torque's seat response, not all of it
    let right = c.path(0, 0, 2);
    let share = right.column(4).iter().map(|v| v.norm()).sum::<f64>()
        / y.column(4).iter().map(|v| v.norm()).sum::<f64>();
    assert!(share > 0.01 && share.is_finite(), "{share}");
}

#[test]
fn the_body_frfs_are_reciprocal_and_the_refusals_name_the_cause() {
    let m = model();
    let f = [2.0, 9.5, 30.0];
    let body = BodyFrf::of_model(&m, &f).unwrap();
    // Maxwell-Betti: the interface receptance is symmetric
    let y = &body.interface_receptance;
    let n = y.dim().1;
    for i in 0..f.len() {
        let largest = (0..n)
            .flat_map(|a| (0..n).map(move |b| (a, b)))
            .map(|(a, b)| y[[i, a, b]].norm())
            .fold(0.0, f64::max);
        for a in 0..n {
            for b in 0..n {
                let (u, v) = (y[[i, a, b]], y[[i, b, a]]);
                assert!((u - v).norm() <= 1e-13 * largest, "{a} {b}: {u} {v}");
            }
        }
    }
    // at low frequency the body moves with the road: a unit heave of all
    // four wheels lifts every interface point by one (m/m)
    let low = BodyFrf::of_model(&m, &[1e-3]).unwrap();
    for p in 0..body.interface.len() {
        let z: Complex64 = (0..4).map(|j| low.interface_road[[0, 3 * p + 2, j]]).sum();
        assert!((z - 1.0).norm() < 1e-5, "{z}");
    }
    // A body without the point of a connector is refused, naming it.
    let mut missing = body.clone();
    missing.interface[4] = "other".into();
    let e = couple(&m, &missing).unwrap_err().to_string();
    assert!(e.contains("`strut`"), "{e}");
    // The receptance is finite everywhere, and at 30 Hz, far above the
    // body's bounce, w^2 |Y| is below 1/kg (the body's mass dominates).
    assert!(y.iter().all(|v| v.is_finite()));
    let w = TAU * 30.0;
    assert!(y[[2, 2, 2]].norm() * w * w < 1.0);
}

/// A flexible body in modal form (eight modes, 6 to 70 Hz, 2 % damping,
/// smooth shapes at the five interface points and the seat), coupled to
/// sedan-rubber with a link, against the same structure assembled as one
/// system here: the powertrain's six DOFs and the eight modal coordinates,
/// the connectors' stiffness `R diag(k + j w c) R^T` from the model file's
/// numbers, solved directly.
#[test]
fn a_flexible_body_coupled_equals_the_structure_assembled_as_one() {
    use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
    let text = shake_core::example_yaml("sedan-rubber").unwrap();
    let extra = "links:\n  - {name: strut, powertrain_point: [0.25, 0.0, 0.45], \
                 body_point: [0.55, 0.1, 0.40], stiffness: 3.0e5, damping: 250.0}\n\
                 excitations:\n  - name: engine_vertical\n    force: [0, 0, 1]\n    at: [-0.05, 0.05, 0.70]\n";
    let m = Model::from_yaml_str(&format!("{text}{extra}")).unwrap();
    // Connectors: powertrain point, body point, stiffness directions.
    struct Conn {
        pt: Vector3<f64>,
        body: Vector3<f64>,
        dirs: Vec<(Vector3<f64>, f64, f64)>,
    }
    let mut conns: Vec<Conn> = m
        .mounts()
        .iter()
        .map(|mt| Conn {
            pt: mt.position,
            body: mt.position,
            dirs: (0..3)
                .map(|a| {
                    (
                        mt.axes.column(a).into_owned(),
                        mt.stiffness[a],
                        mt.damping[a],
                    )
                })
                .collect(),
        })
        .collect();
    let l = &m.links()[0];
    conns.push(Conn {
        pt: l.powertrain_point,
        body: l.body_point,
        dirs: vec![(
            (l.body_point - l.powertrain_point).normalize(),
            3.0e5,
            250.0,
        )],
    });
    // The modal body.
    let n_modes = 8;
    let omega: Vec<f64> = (0..n_modes).map(|k| TAU * (6.0 + 9.0 * k as f64)).collect();
    let zeta = 0.02;
    let shape = |k: usize, p: &Vector3<f64>| -> Vector3<f64> {
        let k = k as f64 + 1.0;
        Vector3::new(
            0.02 * (k * p.x + 0.3).sin(),
            0.015 * (k * p.y - 0.2).cos(),
            0.05 * (k * std::f64::consts::PI * (p.x + 0.5) / 2.0).sin() * (1.0 + 0.3 * p.y),
        )
    };
    let seat = Vector3::new(1.1, -0.35, 0.5);
    let seat_shape = |k: usize| shape(k, &seat).z;
    let f: Vec<f64> = (0..240).map(|i| 1.0 + 0.25 * i as f64).collect();
    let np = 3 * conns.len();
    let mut body = BodyFrf {
        frequency_hz: f.clone(),
        interface: m
            .mounts()
            .iter()
            .map(|mt| mt.name.clone())
            .chain(["strut".to_string()])
            .collect(),
        dims: vec![3; conns.len()],
        receivers: vec!["driver".into()],
        pressure: vec![false],
        interface_receptance: ndarray::Array3::zeros((f.len(), np, np)),
        receiver_receptance: ndarray::Array3::zeros((f.len(), 1, np)),
        interface_road: ndarray::Array3::zeros((f.len(), np, 0)),
        receiver_road: ndarray::Array3::zeros((f.len(), 1, 0)),
    };
    let phi = DMatrix::from_fn(np, n_modes, |row, k| {
        shape(k, &conns[row / 3].body)[row % 3]
    });
    for (i, &fi) in f.iter().enumerate() {
        let w = TAU * fi;
        let h: Vec<Complex64> = omega
            .iter()
            .map(|&wk| 1.0 / Complex64::new(wk * wk - w * w, 2.0 * zeta * wk * w))
            .collect();
        for a in 0..np {
            for b in 0..np {
                body.interface_receptance[[i, a, b]] =
                    (0..n_modes).map(|k| phi[(a, k)] * h[k] * phi[(b, k)]).sum();
            }
            body.receiver_receptance[[i, 0, a]] = (0..n_modes)
                .map(|k| seat_shape(k) * h[k] * phi[(a, k)])
                .sum();
        }
    }
    let c = couple(&m, &body).unwrap();
    assert_eq!(c.inputs, ["engine_vertical"]);

    // The direct assembly.
    let mp = shake_core::assemble(&m).m.view((0, 0), (6, 6)).into_owned();
    let pt = m.powertrain();
    let t_of = |p: &Vector3<f64>| {
        let r = p - pt.cog;
        let mut t = DMatrix::zeros(3, 6);
        t.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
        t.view_mut((0, 3), (3, 3)).copy_from(&(-r.cross_matrix()));
        t
    };
    let force_at = Vector3::new(-0.05, 0.05, 0.70);
    let e = Vector3::z();
    let mut load = DVector::<f64>::zeros(6 + n_modes);
    load.rows_mut(0, 3).copy_from(&e);
    load.rows_mut(3, 3)
        .copy_from(&(force_at - pt.cog).cross(&e));
    let (mut worst_y, mut worst_g) = (0.0f64, 0.0f64);
    let (mut size_y, mut size_g) = (0.0f64, 0.0f64);
    for (i, &fi) in f.iter().enumerate() {
        let w = TAU * fi;
        let n = 6 + n_modes;
        let mut z = DMatrix::<Complex64>::zeros(n, n);
        for a in 0..6 {
            for b in 0..6 {
                z[(a, b)] = Complex64::new(-w * w * mp[(a, b)], 0.0);
            }
        }
        for k in 0..n_modes {
            z[(6 + k, 6 + k)] +=
                Complex64::new(omega[k] * omega[k] - w * w, 2.0 * zeta * omega[k] * w);
        }
        let mut kc = Vec::new();
        for (ci, cn) in conns.iter().enumerate() {
            let mut k3 = Matrix3::<Complex64>::zeros();
            for (d, k, cdamp) in &cn.dirs {
                let d = d.map(|v| Complex64::new(v, 0.0));
                k3 += d * d.transpose() * Complex64::new(*k, w * cdamp);
            }
            // relative motion: T q - Phi_c eta
            let mut b = DMatrix::<Complex64>::zeros(3, n);
            let t = t_of(&cn.pt);
            for x in 0..3 {
                for q in 0..6 {
                    b[(x, q)] = Complex64::new(t[(x, q)], 0.0);
                }
                for k in 0..n_modes {
                    b[(x, 6 + k)] = Complex64::new(-phi[(3 * ci + x, k)], 0.0);
                }
            }
            let k_dyn = DMatrix::from_fn(3, 3, |a, c| k3[(a, c)]);
            z += b.transpose() * &k_dyn * &b;
            kc.push((k_dyn, b));
        }
        let x = z.lu().solve(&load.map(|v| Complex64::new(v, 0.0))).unwrap();
        let y: Complex64 = (0..n_modes).map(|k| seat_shape(k) * x[6 + k]).sum();
        worst_y = worst_y.max((c.receiver[[i, 0, 0]] - y).norm());
        size_y = size_y.max(y.norm());
        for (ci, (k_dyn, b)) in kc.iter().enumerate() {
            let g = k_dyn * (b * &x); // force on the body
            for axis in 0..3 {
                worst_g = worst_g.max((c.interface_force[[i, 3 * ci + axis, 0]] - g[axis]).norm());
                size_g = size_g.max(g[axis].norm());
            }
        }
    }
    assert!(worst_y < 1e-9 * size_y, "receiver: {:e}", worst_y / size_y);
    assert!(worst_g < 1e-9 * size_g, "forces: {:e}", worst_g / size_g);
    eprintln!(
        "flexible body: receiver {:e}, interface forces {:e}",
        worst_y / size_y,
        worst_g / size_g
    );
}

/// shake's rigid body as a long CSV table of FRFs: interface receptances
/// as accelerance, the seat as mobility, the road as m/m (each converted
/// back on reading); `upper` writes each interface pair one way only.
pub fn frf_csv(m: &Model, f: &[f64], upper: bool) -> String {
    let body = BodyFrf::of_model(m, f).unwrap();
    let point = |k: usize| format!("P{}", 100 + k);
    let names = ["x", "y", "z", "rx", "ry", "rz"];
    // Every interface row: its point, direction and whether a rotation.
    let rows: Vec<(String, &str, bool)> = (0..body.interface.len())
        .flat_map(|k| (0..body.dims[k]).map(move |a| (point(k), names[a], a >= 3)))
        .collect();
    let per = |rotation: bool| if rotation { "(N m)" } else { "N" };
    let of = |rotation: bool| if rotation { "rad" } else { "m" };
    let mut s = String::from(
        "# shake's rigid body as FRFs\n\
         frequency_hz,response_point,response_direction,input_point,input_direction,real,imag,unit\n",
    );
    for (a, (pa, da, ra)) in rows.iter().enumerate() {
        for (b, (pb, db, rb)) in rows.iter().enumerate() {
            if upper && b < a {
                continue;
            }
            for (i, &fi) in f.iter().enumerate() {
                let w = TAU * fi;
                let v = body.interface_receptance[[i, a, b]] * (-w * w);
                s += &format!(
                    "{fi},{pa},{da},{pb},{db},{},{},({}/s^2)/{}\n",
                    v.re,
                    v.im,
                    of(*ra),
                    per(*rb)
                );
            }
        }
    }
    for (b, (pb, db, rb)) in rows.iter().enumerate() {
        for (i, &fi) in f.iter().enumerate() {
            let w = TAU * fi;
            let v = body.receiver_receptance[[i, 0, b]] * Complex64::new(0.0, w);
            s += &format!(
                "{fi},seat,z,{pb},{db},{},{},(m/s)/{}\n",
                v.re,
                v.im,
                per(*rb)
            );
        }
    }
    for (j, wheel) in ["LF", "RF", "LR", "RR"].iter().enumerate() {
        for (i, &fi) in f.iter().enumerate() {
            for (a, (pa, da, ra)) in rows.iter().enumerate() {
                let v = body.interface_road[[i, a, j]];
                s += &format!(
                    "{fi},{pa},{da},road,{wheel},{},{},{}/m\n",
                    v.re,
                    v.im,
                    of(*ra)
                );
            }
            let v = body.receiver_road[[i, 0, j]];
            s += &format!("{fi},seat,z,road,{wheel},{},{},m/m\n", v.re, v.im);
        }
    }
    s
}

/// The connectors' names: mounts, then links.
pub fn connector_names(m: &Model) -> Vec<String> {
    m.mounts()
        .iter()
        .map(|x| x.name.clone())
        .chain(m.links().iter().map(|l| l.name.clone()))
        .collect()
}

/// A xorshift generator: reproducible bytes for the mangled-file tests.
pub fn xorshift(mut state: u64) -> impl FnMut() -> u64 {
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    }
}

pub fn interface_of(m: &Model) -> Vec<(String, String)> {
    connector_names(m)
        .into_iter()
        .enumerate()
        .map(|(k, n)| (n, format!("P{}", 100 + k)))
        .collect()
}

#[test]
fn a_body_read_from_a_csv_table_couples_to_the_assembled_model() {
    use shake_core::substructure::FrfTable;
    let m = model();
    let f: Vec<f64> = (0..80).map(|i| 1.0 + 0.5 * i as f64).collect();
    let full = m.frequency_response(&f).unwrap();
    let wheels: Vec<(String, String)> = ["LF", "RF", "LR", "RR"]
        .map(|w| (w.to_string(), "road".to_string()))
        .to_vec();
    let receivers = [("driver".to_string(), "seat".to_string())];
    for upper in [false, true] {
        let table = FrfTable::parse(&frf_csv(&m, &f, upper), "body.csv").unwrap();
        let body = table
            .body(&interface_of(&m), &receivers, &wheels, upper, &f)
            .unwrap();
        let c = couple(&m, &body).unwrap();
        let seat = ResponseId::parse("accel:seat.driver", &full.labels).unwrap();
        let a = c.receiver_acceleration(0);
        for j in 0..c.inputs.len() {
            let e = relative(
                (0..f.len()).map(|i| a[[i, j]]),
                (0..f.len()).map(|i| full.value(seat, i, j)),
            );
            assert!(e < 1e-9, "upper {upper}, input {j}: {e:e}");
        }
    }
    // On a finer grid inside the table: interpolated, close to the exact
    // response away from resonances' sharp peaks (0.5 Hz table spacing).
    let table = FrfTable::parse(&frf_csv(&m, &f, false), "body.csv").unwrap();
    let fine = [20.25, 30.25];
    let body = table
        .body(&interface_of(&m), &receivers, &wheels, false, &fine)
        .unwrap();
    let exact = BodyFrf::of_model(&m, &fine).unwrap();
    let e = relative(
        body.interface_receptance.iter().copied(),
        exact.interface_receptance.iter().copied(),
    );
    assert!(e < 0.05, "{e}");
}

#[test]
fn a_corrupt_or_inconsistent_frf_table_names_the_file_the_line_and_the_point() {
    use shake_core::substructure::FrfTable;
    let m = model();
    let f: Vec<f64> = (0..6).map(|i| 5.0 + i as f64).collect();
    let text = frf_csv(&m, &f, false);
    let wheels: Vec<(String, String)> = ["LF", "RF", "LR", "RR"]
        .map(|w| (w.to_string(), "road".to_string()))
        .to_vec();
    let receivers = [("driver".to_string(), "seat".to_string())];
    let body = |text: &str, reciprocal: bool, grid: &[f64]| {
        FrfTable::parse(text, "body.csv")
            .and_then(|t| t.body(&interface_of(&m), &receivers, &wheels, reciprocal, grid))
            .unwrap_err()
            .to_string()
    };
    // a missing point: every FRF of P104 (the link) renamed
    let e = body(&text.replace(",P104,", ",P999,"), false, &f);
    assert!(
        e.contains("body.csv") && e.contains("P104") && e.contains("`strut`"),
        "{e}"
    );
    // a grid with a gap: one line of one FRF dropped
    let lines: Vec<&str> = text.lines().collect();
    let gap: String = lines
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 5)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let e = body(&gap, false, &f);
    assert!(
        e.contains("body.csv:3:") && e.contains("gaps") && e.contains("lacks 8 Hz"),
        "{e}"
    );
    // not reciprocal where reciprocity is claimed: one FRF scaled
    let target = lines
        .iter()
        .position(|l| l.starts_with("5,P101,z,P100,x,"))
        .unwrap();
    let mut cells: Vec<String> = lines[target].split(',').map(String::from).collect();
    let re: f64 = cells[5].parse().unwrap();
    cells[5] = format!("{}", 1.5 * re);
    let mut bad = lines.clone();
    let replaced = cells.join(",");
    bad[target] = &replaced;
    let e = body(&(bad.join("\n") + "\n"), true, &f);
    assert!(
        e.contains("not reciprocal") && e.contains("P101 z") && e.contains("P100 x"),
        "{e}"
    );
    // a grid outside the table
    let e = body(&text, false, &[4.0, 6.0]);
    assert!(
        e.contains("4 Hz is outside") && e.contains("5 to 10 Hz"),
        "{e}"
    );
    // a bad unit and a bad number name their line
    let e = FrfTable::parse(&text.replacen("(m/s^2)/N", "g/N", 1), "body.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body.csv:3: unit") && e.contains("expected m/N"),
        "{e}"
    );
    let e = FrfTable::parse(&text.replacen(",(m/s^2)/N", "x,(m/s^2)/N", 1), "body.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("body.csv:3:") && e.contains("imag"), "{e}");
    let e = FrfTable::parse("frequency_hz,real\n", "body.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("body.csv:1:") && e.contains("header"), "{e}");
}

/// The test model's two excitations at once: 60 N m of crank torque and
/// 150 N of vertical force 90 degrees behind it.
pub fn two_loads() -> [shake_core::Load; 2] {
    use shake_core::{Amplitude, Load};
    [
        Load {
            excitation: "engine_torque".into(),
            amplitude: Amplitude::Constant(60.0),
            phase_deg: 0.0,
        },
        Load {
            excitation: "engine_vertical".into(),
            amplitude: Amplitude::Constant(150.0),
            phase_deg: 90.0,
        },
    ]
}

/// `m` with its body given by FRFs: the rigid body written as a CSV table
/// in a directory of its own, the model's `body.frf` pointing at it.
fn with_frf_body(m: &Model, f: &[f64], name: &str) -> (Model, std::path::PathBuf) {
    with_frf_body_and_road(m, f, name, false)
}

/// As `with_frf_body`, with the body's road FRFs (`body.road`) when `road`.
pub fn with_frf_body_and_road(
    m: &Model,
    f: &[f64],
    name: &str,
    road: bool,
) -> (Model, std::path::PathBuf) {
    use shake_core::model_file::PointName;
    let dir = std::env::temp_dir().join(format!("shake-paths-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("body.csv"), frf_csv(m, f, false)).unwrap();
    let mut file = m.file().clone();
    let body = file.body.as_mut().unwrap();
    body.frf = Some("body.csv".into());
    for (connector, point) in interface_of(m) {
        body.interface.insert(connector, PointName(point));
    }
    body.receivers
        .insert("driver".into(), PointName("seat".into()));
    if road {
        for w in m.wheels() {
            body.road.insert(w.name.clone(), PointName("road".into()));
        }
    }
    let model = Model::from_file_in(file, Some(&dir)).unwrap();
    (model, dir)
}

#[test]
fn order_paths_sum_to_the_coupled_response_which_is_the_assembled_one() {
    use shake_core::analysis::paths::order_paths;
    let m = model();
    let rpm: Vec<f64> = (0..50).map(|i| 600.0 + 60.0 * i as f64).collect();
    let loads = two_loads();
    let go_on = |_: usize| std::ops::ControlFlow::Continue(());
    let order = shake_core::order_response_of_loads(&m, &rpm, 2.0, &loads, &go_on).unwrap();
    let (coupled_model, dir) = with_frf_body(&m, &order.frequency_hz, "sum");
    let p = order_paths(&coupled_model, &order, "driver").unwrap();
    assert_eq!(p.paths.len(), 3 * 5);
    // the paths sum to the coupled response
    let mut worst_sum = 0.0f64;
    for i in 0..rpm.len() {
        let sum: Complex64 = p.contribution.row(i).iter().sum();
        worst_sum = worst_sum.max((sum - p.total[i]).norm() / p.total[i].norm());
    }
    assert!(worst_sum < 1e-12, "paths against total: {worst_sum:e}");
    // the coupled response is the assembled model's
    let seat = ResponseId::parse("accel:seat.driver", order.labels()).unwrap();
    let e = relative(p.total.iter().copied(), order.response(seat).into_iter());
    assert!(e < 1e-9, "coupled against assembled: {e:e}");
    // interface forces are the assembled model's mount and link forces (VCS)
    for (k, (connector, axis)) in p.paths.iter().enumerate() {
        let kind = if connector == "strut" {
            "link"
        } else {
            "mount"
        };
        let name = format!("force:{kind}.{connector}.{axis}");
        let Ok(id) = ResponseId::parse(&name, order.labels()) else {
            continue; // a link's VCS components are not responses of their own
        };
        let e = relative(
            p.interface_force.column(k).iter().copied(),
            order.response(id).into_iter(),
        );
        assert!(e < 1e-9, "{name}: {e:e}");
    }
    // the ranking is by peak contribution
    let ranked = p.ranked();
    let peak = |k: usize| {
        p.contribution
            .column(k)
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max)
    };
    assert!(ranked.windows(2).all(|w| peak(w[0]) >= peak(w[1])));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn blocked_forces_are_the_mount_forces_of_the_powertrain_on_rigid_ground() {
    let m = model();
    let f: Vec<f64> = (0..40).map(|i| 3.0 + 1.5 * i as f64).collect();
    let c = couple(&m, &BodyFrf::of_model(&m, &f).unwrap()).unwrap();
    // the same powertrain, mounts and link on the ground: no body, wheels
    // or seat tracks
    let mut file = m.file().clone();
    file.body = None;
    file.wheels.clear();
    file.seat_tracks.clear();
    let ground = Model::from_file(file).unwrap();
    let r = ground.frequency_response(&f).unwrap();
    let n_road = 4;
    for (ca, mount) in m.mounts().iter().enumerate() {
        for (axis, d) in ["x", "y", "z"].iter().enumerate() {
            let id =
                ResponseId::parse(&format!("force:mount.{}.{d}", mount.name), &r.labels).unwrap();
            for e in 0..2 {
                let j = r
                    .labels
                    .inputs
                    .iter()
                    .position(|n| *n == c.inputs[n_road + e])
                    .unwrap();
                let err = relative(
                    (0..f.len()).map(|i| c.blocked_force[[i, 3 * ca + axis, n_road + e]]),
                    (0..f.len()).map(|i| r.value(id, i, j)),
                );
                assert!(err < 1e-10, "{} {d} input {e}: {err:e}", mount.name);
            }
            // road inputs drive no blocked force
            assert!((0..f.len()).all(|i| c.blocked_force[[i, 3 * ca + axis, 0]].norm() == 0.0));
        }
    }
}

#[test]
fn a_model_file_body_given_by_frfs_is_checked_field_by_field() {
    let m = model();
    let base = shake_core::example_yaml("sedan-hem").unwrap();
    let text = |extra: &str| base.replacen("body:\n", &format!("body:\n{extra}"), 1);
    let err = |extra: &str| {
        Model::from_yaml_str_in(&text(extra), Some(std::path::Path::new("/tmp")))
            .unwrap_err()
            .to_string()
    };
    assert!(base.contains("body:\n"), "the example changed");
    let names: Vec<String> = m.mounts().iter().map(|x| x.name.clone()).collect();
    let all: String = names
        .iter()
        .enumerate()
        .map(|(k, n)| format!("    {n}: {}\n", 101 + k))
        .collect();
    let ok = format!("  frf: body.uff\n  interface:\n{all}  receivers:\n    driver: 3001\n");
    let model = Model::from_yaml_str_in(&text(&ok), Some(std::path::Path::new("/tmp"))).unwrap();
    let spec = model.frf_body().unwrap();
    assert_eq!(spec.file, std::path::Path::new("/tmp/body.uff"));
    assert_eq!(spec.interface[0], (names[0].clone(), "101".to_string()));
    assert_eq!(spec.receivers, [("driver".to_string(), "3001".to_string())]);
    // a mount without its point
    let missing = format!(
        "  frf: body.uff\n  interface:\n    {}: 101\n  receivers:\n    driver: 3001\n",
        names[0]
    );
    let e = err(&missing);
    assert!(
        e.contains("body.interface") && e.contains(&names[1]) && e.contains("missing"),
        "{e}"
    );
    // an unknown connector, with its line
    let unknown = ok.replace(&format!("    {}:", names[0]), "    nosuch:");
    let e = err(&unknown);
    assert!(
        e.contains("body.interface.nosuch") && e.contains("line"),
        "{e}"
    );
    // no receivers
    let e = err(&format!("  frf: body.uff\n  interface:\n{all}"));
    assert!(e.contains("body.receivers"), "{e}");
    // a road input for one wheel of four
    let e = err(&format!("{ok}  road:\n    LF: 2001\n"));
    assert!(e.contains("body.road") && e.contains("every wheel"), "{e}");
    // points without a file
    let e = err("  receivers:\n    driver: 3001\n");
    assert!(
        e.contains("body.receivers") && e.contains("body.frf"),
        "{e}"
    );
    // a relative file with no directory to resolve it in
    let e = Model::from_yaml_str(&text(&ok)).unwrap_err().to_string();
    assert!(e.contains("body.frf") && e.contains("relative"), "{e}");
}

#[test]
fn frequency_paths_with_the_road_sum_to_the_assembled_response() {
    use shake_core::analysis::paths::frequency_paths;
    let m = model();
    let f: Vec<f64> = (0..60).map(|i| 2.0 + 0.75 * i as f64).collect();
    let full = m.frequency_response(&f).unwrap();
    let c = couple(&m, &BodyFrf::of_model(&m, &f).unwrap()).unwrap();
    let seat = ResponseId::parse("accel:seat.driver", &full.labels).unwrap();
    for (j, input) in ["LF", "RR", "engine_torque", "engine_vertical"]
        .iter()
        .enumerate()
    {
        let p = frequency_paths(&m, &c, "driver", input).unwrap();
        let unit = ["(m/s^2)/m", "(m/s^2)/m", "(m/s^2)/(N m)", "(m/s^2)/N"][j];
        assert_eq!(p.unit, unit);
        let k = full.labels.inputs.iter().position(|n| n == input).unwrap();
        let e = relative(
            p.total.iter().copied(),
            (0..f.len()).map(|i| full.value(seat, i, k)),
        );
        assert!(e < 1e-9, "{input}: {e:e}");
        for i in 0..f.len() {
            let sum: Complex64 = p.contribution.row(i).iter().sum::<Complex64>() + p.direct[i];
            assert!(
                (sum - p.total[i]).norm() <= 1e-12 * p.total[i].norm(),
                "{input} {i}"
            );
        }
        let road = j < 2;
        assert_eq!(p.direct.iter().any(|v| v.norm() > 0.0), road, "{input}");
        assert_eq!(
            p.blocked_force.iter().any(|v| v.norm() > 0.0),
            !road,
            "{input}"
        );
    }
    let e = frequency_paths(&m, &c, "driver", "nosuch")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown input `nosuch`"), "{e}");
}

#[test]
fn mangled_frf_tables_are_errors_or_tables_never_panics() {
    use shake_core::substructure::FrfTable;
    let m = model();
    let text = frf_csv(&m, &[10.0, 11.0], false);
    let lines: Vec<&str> = text.lines().take(80).collect();
    let file = lines.join("\n");
    let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
    let (mut read, mut refused) = (0, 0);
    for _ in 0..1000 {
        let mut bytes = file.clone().into_bytes();
        for _ in 0..1 + next() % 3 {
            let at = (next() as usize) % bytes.len();
            bytes[at] = b"0123456789,.-e\nxz#"[(next() % 18) as usize];
        }
        match FrfTable::parse(&String::from_utf8_lossy(&bytes), "mangled.csv") {
            Ok(_) => read += 1,
            Err(e) => {
                refused += 1;
                assert!(e.to_string().contains("mangled.csv"), "{e}");
            }
        }
    }
    assert!(read > 0 && refused > 0, "{read} read, {refused} refused");
}
