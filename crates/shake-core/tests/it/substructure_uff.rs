//! A body's FRFs read from universal files (dataset 58, ASCII and binary),
//! written here by a writer of the format's own (not shake's): shake's
//! rigid body, suspensions and tires as FRFs at the mount and link points
//! and the seat track, read back and coupled, is the assembled model; a
//! corrupt file names the file, the record and the point.

use super::substructure::{connector_names, relative, xorshift};
use num_complex::Complex64;
use shake_core::substructure::{couple, BodyFrf, FrfTable};
use shake_core::{Model, ResponseId};
use std::f64::consts::TAU;

fn model() -> Model {
    let text = shake_core::example_yaml("sedan-hem").unwrap();
    let extra = "links:\n  - {name: strut, powertrain_point: [0.25, 0.0, 0.45], \
                 body_point: [0.55, 0.1, 0.40], stiffness: 3.0e5, loss_factor: 0.2}\n\
                 excitations:\n  - name: engine_torque\n    torque: crank\n";
    Model::from_yaml_str(&format!("{text}{extra}")).unwrap()
}

/// One function: response (entity, node, direction), reference, the
/// numerator's and denominator's UFF data types, the values.
struct Function {
    response: (String, i64, i64),
    reference: (String, i64, i64),
    types: (i64, i64),
    values: Vec<Complex64>,
}

/// The rigid body's FRFs as dataset 58 functions: interface points are
/// nodes 101.. named `P0`.., as accelerance, the seat (node 3001, `seat`)
/// as mobility, road inputs (nodes 2001.., `road_LF`..) as displacement;
/// the left mount's y axis measured reversed (direction -2).
fn functions(m: &Model, f: &[f64]) -> Vec<Function> {
    let body = BodyFrf::of_model(m, f).unwrap();
    let np = body.interface.len();
    let point = |a: usize| {
        let k = a / 3;
        let reversed = body.interface[k] == "left" && a % 3 == 1;
        let direction = (a % 3 + 1) as i64;
        (
            format!("P{k}"),
            101 + k as i64,
            if reversed { -direction } else { direction },
        )
    };
    let sign = |p: &(String, i64, i64)| p.2.signum() as f64;
    let mut out = Vec::new();
    for a in 0..3 * np {
        for b in 0..3 * np {
            let (r, i) = (point(a), point(b));
            let s = sign(&r) * sign(&i);
            out.push(Function {
                values: (0..f.len())
                    .map(|n| body.interface_receptance[[n, a, b]] * (-(TAU * f[n]).powi(2)) * s)
                    .collect(),
                response: r,
                reference: i,
                types: (12, 13),
            });
        }
    }
    let seat = ("seat".to_string(), 3001, 3);
    for b in 0..3 * np {
        let i = point(b);
        let s = sign(&i);
        out.push(Function {
            values: (0..f.len())
                .map(|n| body.receiver_receptance[[n, 0, b]] * Complex64::new(0.0, TAU * f[n]) * s)
                .collect(),
            response: seat.clone(),
            reference: i,
            types: (11, 13),
        });
    }
    for (j, wheel) in ["LF", "RF", "LR", "RR"].iter().enumerate() {
        let road = (format!("road_{wheel}"), 2001 + j as i64, 3);
        for a in 0..3 * np {
            let r = point(a);
            let s = sign(&r);
            out.push(Function {
                values: (0..f.len())
                    .map(|n| body.interface_road[[n, a, j]] * s)
                    .collect(),
                response: r,
                reference: road.clone(),
                types: (8, 8),
            });
        }
        out.push(Function {
            values: (0..f.len())
                .map(|n| body.receiver_road[[n, 0, j]])
                .collect(),
            response: seat.clone(),
            reference: road,
            types: (8, 8),
        });
    }
    out
}

fn header(out: &mut Vec<u8>, number: usize, g: &Function, n: usize, even: Option<(f64, f64)>) {
    let line = |out: &mut Vec<u8>, s: String| {
        out.extend_from_slice(s.as_bytes());
        out.push(b'\n');
    };
    for id in ["an FRF", "NONE", "NONE", "NONE", "NONE"] {
        line(out, format!("{id:<80}"));
    }
    line(
        out,
        format!(
            "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}",
            4,
            number,
            0,
            0,
            g.response.0,
            g.response.1,
            g.response.2,
            g.reference.0,
            g.reference.1,
            g.reference.2
        ),
    );
    let (spacing, min, step) = even.map_or((0, 0.0, 0.0), |(a, b)| (1, a, b));
    line(
        out,
        format!(
            "{:>10}{:>10}{:>10}{:>13.5E}{:>13.5E}{:>13.5E}",
            6, n, spacing, min, step, 0.0
        ),
    );
    let unit = |t: i64| match t {
        8 => "m",
        11 => "m/s",
        12 => "m/s^2",
        _ => "N",
    };
    for (t, label) in [
        (18, "Hz"),
        (g.types.0, unit(g.types.0)),
        (g.types.1, unit(g.types.1)),
        (0, "NONE"),
    ] {
        line(
            out,
            format!(
                "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}",
                t, 0, 0, 0, "axis", label
            ),
        );
    }
}

/// ASCII dataset 58, complex double, even abscissa, values in E20.12
/// columns that run together where a value is negative with a 3-digit
/// exponent (here never: blanks separate them).
fn ascii(functions: &[Function], f: &[f64]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(b"    -1\n   151\nmodel from a test\n    -1\n");
    for (k, g) in functions.iter().enumerate() {
        out.extend_from_slice(b"    -1\n    58\n");
        header(&mut out, k + 1, g, f.len(), Some((f[0], f[1] - f[0])));
        for pair in g.values.chunks(2) {
            for v in pair {
                out.extend_from_slice(format!("{:>20.12E}{:>20.12E}", v.re, v.im).as_bytes());
            }
            out.push(b'\n');
        }
        out.extend_from_slice(b"    -1\n");
    }
    out
}

/// Binary dataset 58b, big endian, complex double, uneven abscissa stored
/// in double precision beside each value.
fn binary(functions: &[Function], f: &[f64]) -> Vec<u8> {
    let mut out = Vec::new();
    for (k, g) in functions.iter().enumerate() {
        let mut data = Vec::new();
        for (x, v) in f.iter().zip(&g.values) {
            for number in [*x, v.re, v.im] {
                data.extend_from_slice(&number.to_be_bytes());
            }
        }
        out.extend_from_slice(
            format!(
                "    -1\n    58b{:>6}{:>6}{:>12}{:>12}{:>6}{:>6}{:>12}{:>12}\n",
                2,
                2,
                11,
                data.len(),
                0,
                0,
                0,
                0
            )
            .as_bytes(),
        );
        header(&mut out, k + 1, g, f.len(), None);
        out.extend_from_slice(&data);
        out.extend_from_slice(b"\n    -1\n");
    }
    out
}

fn interface(m: &Model, by_name: bool) -> Vec<(String, String)> {
    connector_names(m)
        .into_iter()
        .enumerate()
        .map(|(k, n)| {
            let point = if by_name {
                format!("P{k}")
            } else {
                format!("{}", 101 + k)
            };
            (n, point)
        })
        .collect()
}

fn road(by_name: bool) -> Vec<(String, String)> {
    ["LF", "RF", "LR", "RR"]
        .iter()
        .enumerate()
        .map(|(j, w)| {
            let point = if by_name {
                format!("road_{w}")
            } else {
                format!("{}", 2001 + j)
            };
            (w.to_string(), point)
        })
        .collect()
}

#[test]
fn the_rigid_body_read_from_universal_files_couples_to_the_assembled_model() {
    let m = model();
    let f: Vec<f64> = (0..60).map(|i| 2.0 + 0.5 * i as f64).collect();
    let full = m.frequency_response(&f).unwrap();
    let mut g = functions(&m, &f);
    // A microphone (node 9001, `mic`, data type 15, Pa) whose FRFs are the
    // seat's displacement ones times 2e4 Pa/m, given with direction 3 (a
    // pressure is read as a scalar whatever its direction).
    let seat_fn: Vec<usize> = (0..g.len())
        .filter(|&k| g[k].response.0 == "seat")
        .collect();
    for k in seat_fn {
        let (input, types) = (g[k].reference.clone(), g[k].types);
        let values = (0..f.len())
            .map(|n| {
                let to_disp = if types.0 == 11 {
                    Complex64::new(0.0, TAU * f[n])
                } else {
                    Complex64::new(1.0, 0.0)
                };
                g[k].values[n] / to_disp * 2.0e4
            })
            .collect();
        g.push(Function {
            response: ("mic".into(), 9001, 3),
            reference: input,
            types: (15, types.1),
            values,
        });
    }
    let seat = ResponseId::parse("accel:seat.driver", &full.labels).unwrap();
    for (bytes, what, by_name) in [
        (ascii(&g, &f), "ASCII", false),
        (binary(&g, &f), "binary", true),
    ] {
        let table = FrfTable::from_uff58(&bytes, "body.uff").unwrap();
        let receivers = [(
            "driver".to_string(),
            if by_name { "seat" } else { "3001" }.to_string(),
        )];
        let microphones = [(
            "ear".to_string(),
            if by_name { "mic" } else { "9001" }.to_string(),
        )];
        let (interface, road) = (interface(&m, by_name), road(by_name));
        let points = shake_core::substructure::frf_table::BodyPoints {
            interface: &interface,
            receivers: &receivers,
            microphones: &microphones,
            road: &road,
            ..Default::default()
        };
        let body = table.body_at(&points, false, &f).unwrap();
        let c = couple(&m, &body).unwrap();
        assert_eq!(c.inputs, full.labels.inputs);
        assert_eq!(c.pressure, [false, true]);
        // the microphone: 2e4 Pa per metre of the seat's displacement
        for j in 0..c.inputs.len() {
            let e = relative(
                (0..f.len()).map(|i| c.receiver[[i, 1, j]]),
                (0..f.len()).map(|i| c.receiver[[i, 0, j]] * 2.0e4),
            );
            assert!(e < 1e-9, "{what} microphone, input {j}: {e:e}");
        }
        let a = c.receiver_acceleration(0);
        let mut worst = 0.0f64;
        for j in 0..c.inputs.len() {
            let e = relative(
                (0..f.len()).map(|i| a[[i, j]]),
                (0..f.len()).map(|i| full.value(seat, i, j)),
            );
            worst = worst.max(e);
        }
        // ASCII keeps 13 significant digits, binary every bit.
        assert!(worst < 1e-9, "{what}: {worst:e}");
        // every mount force, direction by direction
        for (k, mount) in m.mounts().iter().enumerate() {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let id =
                    ResponseId::parse(&format!("force:mount.{}.{name}", mount.name), &full.labels)
                        .unwrap();
                for j in 0..c.inputs.len() {
                    let e = relative(
                        (0..f.len()).map(|i| c.interface_force[[i, 3 * k + axis, j]]),
                        (0..f.len()).map(|i| full.value(id, i, j)),
                    );
                    assert!(e < 1e-9, "{what} {} {name} input {j}: {e:e}", mount.name);
                }
            }
        }
        eprintln!("{what}: seat {worst:e}");
    }
}

#[test]
fn a_corrupt_universal_file_names_the_file_the_record_and_the_point() {
    let m = model();
    let f: Vec<f64> = (0..4).map(|i| 10.0 + i as f64).collect();
    let g = functions(&m, &f);
    let text = String::from_utf8(ascii(&g, &f)).unwrap();
    let receivers = [("driver".to_string(), "3001".to_string())];
    let body = |bytes: &[u8]| {
        let read = FrfTable::from_uff58(bytes, "body.uff")
            .and_then(|t| t.body(&interface(&m, false), &receivers, &road(false), false, &f));
        match read {
            Ok(_) => panic!(
                "read:\n{}",
                String::from_utf8_lossy(&bytes[..bytes.len().min(3000)])
            ),
            Err(e) => e.to_string(),
        }
    };
    // a missing point: node 105 (the link) renumbered
    let e = body(text.replace("       105   ", "       905   ").as_bytes());
    assert!(
        e.contains("body.uff") && e.contains("105") && e.contains("`strut`"),
        "{e}"
    );
    // a value that is not a number, in record 2
    let second = text.match_indices("    58\n").nth(1).unwrap().0;
    let data = second + 7 + text[second + 7..].match_indices('\n').nth(10).unwrap().0 + 1;
    let mut bad = text.clone();
    bad.replace_range(data + 8..data + 11, "abc");
    let e = body(bad.as_bytes());
    assert!(e.contains("body.uff:") && e.contains("record 2"), "{e}");
    // a record cut short: no delimiter after its data
    let cut = &text[..text.len() - 8];
    let e = body(cut.as_bytes());
    assert!(e.contains("record") && e.contains("-1"), "{e}");
    // a function given twice
    let first = text.find("    -1\n    58\n").unwrap();
    let end = first + text[first + 14..].find("    -1\n").unwrap() + 14 + 7;
    let twice = format!("{}{}", &text[..end], &text[first..]);
    let e = body(twice.as_bytes());
    assert!(e.contains("given twice") && e.contains("record 2"), "{e}");
    // units not SI
    let e = body(text.replacen("m/s^2 ", "g     ", 1).as_bytes());
    assert!(e.contains("unit is g") && e.contains("record 1"), "{e}");
    // a byte count that disagrees with the values stated, the data whole
    // and closed by its delimiter: the values decide (pyuff writes half)
    let b = binary(&g, &f);
    let mut miscounted = b.clone();
    let at = String::from_utf8_lossy(&b[..200]).find("58b").unwrap();
    miscounted[at + 37..at + 39].copy_from_slice(b"48"); // 96 -> 48
    let frfs = |bytes: &[u8]| {
        FrfTable::from_uff58(bytes, "body.uff")
            .and_then(|t| t.body(&interface(&m, false), &receivers, &road(false), false, &f))
            .unwrap()
    };
    assert_eq!(frfs(&miscounted), frfs(&b));
    // binary data cut short (one double of record 1 missing): refused
    let header_end = at + b[at..].iter().position(|&c| c == b'\n').unwrap() + 1;
    let data = (0..11).fold(header_end, |p, _| {
        p + b[p..].iter().position(|&c| c == b'\n').unwrap() + 1
    });
    let mut short = b[..data].to_vec();
    short.extend_from_slice(&b[data + 8..]);
    let e = body(&short);
    assert!(e.contains("record 1") && e.contains("bytes"), "{e}");
    // not a universal file at all
    let e = FrfTable::from_uff58(b"frequency_hz,response_point\n", "body.uff")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("body.uff:1") && e.contains("not a universal file"),
        "{e}"
    );
}

#[test]
fn mangled_universal_files_are_errors_or_tables_never_panics() {
    // A valid file, ASCII and binary, cut at and corrupted in many places:
    // every result is a table or an error naming the file.
    let m = model();
    let f: Vec<f64> = (0..3).map(|i| 10.0 + i as f64).collect();
    let g: Vec<Function> = functions(&m, &f).into_iter().take(6).collect();
    let mut next = xorshift(0x2545_f491_4f6c_dd1d);
    let (mut read, mut refused) = (0, 0);
    for file in [ascii(&g, &f), binary(&g, &f)] {
        for _ in 0..600 {
            let mut bytes = file.clone();
            match next() % 3 {
                0 => bytes.truncate((next() as usize) % file.len()),
                1 => {
                    for _ in 0..1 + next() % 4 {
                        let at = (next() as usize) % bytes.len();
                        bytes[at] = (next() % 256) as u8;
                    }
                }
                _ => {
                    let at = (next() as usize) % bytes.len();
                    let chunk: Vec<u8> = bytes[at..].iter().take(40).copied().collect();
                    bytes.splice(at..at, chunk);
                }
            }
            match FrfTable::from_uff58(&bytes, "mangled.uff") {
                Ok(_) => read += 1,
                Err(e) => {
                    refused += 1;
                    assert!(e.to_string().contains("mangled.uff"), "{e}");
                }
            }
        }
    }
    // both happen: a flipped byte in a value's digits still reads
    assert!(read > 0 && refused > 0, "{read} read, {refused} refused");
}
