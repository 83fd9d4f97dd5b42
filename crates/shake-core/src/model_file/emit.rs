//! Writing a model file as YAML text that YAML 1.1 parsers (PyYAML, older
//! tools) read with the same types as YAML 1.2 ones. YAML 1.1 takes a plain
//! scalar as a float only with a decimal point and, in an exponent, a sign:
//! `110.0e3` and `1e-10` are strings there. Numbers are therefore written
//! as `110000.0`, `0.0015` or `1.25e-10` / `1.0e+20`, always exact
//! (shortest round-trip digits); strings are plain only when they cannot be
//! read as anything else, otherwise double-quoted (JSON escapes, which are
//! YAML escapes too). Mappings are block style, sequences of scalars flow
//! style (`position: [-0.05, 0.45, 0.75]`).

use serde_yaml::Value;

/// `value` (a mapping, as a model file is) as YAML text.
pub(super) fn yaml(value: &Value) -> String {
    let mut out = String::new();
    match value {
        Value::Mapping(m) if !m.is_empty() => block(&mut out, value, 0),
        _ => {
            out.push_str(&flow(value));
            out.push('\n');
        }
    }
    out
}

/// A number as YAML 1.1 and 1.2 both read it back, exactly (a negative
/// zero, such as a product of inertia turned into another frame, as `0.0`:
/// it reads back equal).
pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0.0".into();
    }
    if v.is_nan() {
        return ".nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { ".inf" } else { "-.inf" }.into();
    }
    let a = v.abs();
    if v == v.trunc() && a < 1e16 {
        // `{}` prints integers without a point: YAML would read an int.
        return format!("{v:.1}");
    }
    if (1e-4..1e16).contains(&a) {
        return format!("{v}");
    }
    // `{:e}` is the shortest round-trip mantissa; YAML 1.1 wants `d.d e[+-]d`.
    let s = format!("{v:e}");
    let (mantissa, exponent) = s.split_once('e').expect("`{:e}` has an exponent");
    let mantissa = if mantissa.contains('.') {
        mantissa.to_string()
    } else {
        format!("{mantissa}.0")
    };
    let exponent = if exponent.starts_with('-') {
        exponent.to_string()
    } else {
        format!("+{exponent}")
    };
    format!("{mantissa}e{exponent}")
}

/// A string as a plain scalar when nothing could read it otherwise, else quoted.
pub fn string(s: &str) -> String {
    let plain = s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | ' '))
        && !s.ends_with(' ')
        && !["y", "n", "yes", "no", "on", "off", "true", "false", "null"]
            .contains(&s.to_ascii_lowercase().as_str());
    if plain {
        s.to_string()
    } else {
        serde_json::to_string(s).expect("a string always serialises")
    }
}

fn scalar(v: &Value) -> Option<String> {
    Some(match v {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), ..) if !n.is_f64() => i.to_string(),
            (_, Some(u), _) if !n.is_f64() => u.to_string(),
            (.., Some(f)) => number(f),
            _ => n.to_string(),
        },
        Value::String(s) => string(s),
        Value::Tagged(t) => scalar(&t.value)?,
        Value::Sequence(_) | Value::Mapping(_) => return None,
    })
}

/// Whether `v` is written inline: a scalar, or a sequence of such.
fn is_flow(v: &Value) -> bool {
    match v {
        Value::Sequence(s) => s.iter().all(is_flow),
        Value::Mapping(m) => m.is_empty(),
        _ => true,
    }
}

fn flow(v: &Value) -> String {
    match v {
        Value::Sequence(s) => {
            let items: Vec<String> = s.iter().map(flow).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Mapping(m) => {
            let items: Vec<String> = m
                .iter()
                .map(|(k, v)| format!("{}: {}", flow(k), flow(v)))
                .collect();
            format!("{{{}}}", items.join(", "))
        }
        _ => scalar(v).unwrap_or_default(),
    }
}

/// `v` (not flow) in block style, every line indented by `indent`.
fn block(out: &mut String, v: &Value, indent: usize) {
    let pad = " ".repeat(indent);
    match v {
        Value::Mapping(m) => {
            for (k, item) in m {
                let key = flow(k);
                if is_flow(item) {
                    out.push_str(&format!("{pad}{key}: {}\n", flow(item)));
                } else {
                    out.push_str(&format!("{pad}{key}:\n"));
                    block(out, item, indent + 2);
                }
            }
        }
        Value::Sequence(s) => {
            for item in s {
                if is_flow(item) {
                    out.push_str(&format!("{pad}- {}\n", flow(item)));
                } else {
                    let mut inner = String::new();
                    block(&mut inner, item, indent + 2);
                    // The item's first line starts on the dash.
                    out.push_str(&pad);
                    out.push_str("- ");
                    out.push_str(&inner[indent + 2..]);
                }
            }
        }
        _ => out.push_str(&format!("{pad}{}\n", flow(v))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_exact_and_yaml_1_1_floats() {
        for v in [
            110000.0,
            0.0015,
            1.25e-10,
            1e-10,
            1e20,
            1.5e300,
            5e-324,
            0.1,
            -42.0,
            1e16,
            123456789.125,
            2.5e-5,
        ] {
            let s = number(v);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{s}");
            assert!(s.contains('.'), "{s}");
            if let Some((_, e)) = s.split_once('e') {
                assert!(e.starts_with('+') || e.starts_with('-'), "{s}");
            }
        }
        assert_eq!(number(-0.0), "0.0");
        assert_eq!(number(0.0), "0.0");
        assert_eq!(number(110000.0), "110000.0");
        assert_eq!(number(1e-10), "1.0e-10");
        assert_eq!(number(1e20), "1.0e+20");
    }

    #[test]
    fn strings_that_could_read_as_other_types_are_quoted() {
        for s in ["yes", "No", "1150", "a: b", "", " x", "null", "x\ny", "#c"] {
            assert!(string(s).starts_with('"'), "{s}");
        }
        assert_eq!(string("sedan-hem"), "sedan-hem");
    }
}
