//! The names of the files shake writes: a fixed set plus plot files named
//! after seat tracks and mounts, through an injective escape.
//!
//! Invariant: two different seat (or mount) names never give the same file
//! name, and [`is_shake_file`] accepts exactly the names shake can produce,
//! so a manifest can never make shake touch a file it could not have written.
//!
//! A name made only of ASCII letters, digits, `-`, `_` and `.` (not leading)
//! is used as it is. Any other name is escaped: every byte outside that set
//! (and a leading `.`) becomes `+XX` (two upper-case hex digits), and the
//! empty name becomes `+`. Plain names contain no `+` and escaped names
//! always do, and `+XX` decodes uniquely, so the map is injective:
//! `b!` -> `b+21`, `b__2` -> `b__2`, `b?` -> `b+3F`.

/// Files with fixed names, over every command.
pub const FIXED: &[&str] = &[
    "frf.csv",
    "frf.uff",
    "frf.npz",
    "peaks.csv",
    "mount_stiffness.csv",
    "body_acceleration.svg",
    "run.txt",
    "report.html",
    "comparison.csv",
    "compare.txt",
    "modes.csv",
    "mode_shapes.csv",
    "powertrain_modes.csv",
    "modes.txt",
    "fit.csv",
    "fit_parameters.csv",
    "mount.yaml",
    "fit.svg",
    "fit-mount.txt",
    "ride.csv",
    "ride_psd.csv",
    "ride_psd.svg",
    "ride_speed.svg",
    "ride_time.csv",
    "ride_time.svg",
    "ride.txt",
    "compare_ride.csv",
    "compare_ride_speed.svg",
    "order.csv",
    "order.uff",
    "order.npz",
    "compare.uff",
    "idle_seat_acceleration.svg",
    "idle_mount_force.svg",
    "idle_resultant_force.svg",
    // written by earlier releases (before the per-mount forces); kept so a run may
    // replace such an output directory
    "idle_transmitted_force.svg",
    "idle.txt",
    "compare_idle.svg",
    "designs.csv",
    "best.yaml",
    "sensitivity.csv",
    "history.csv",
    "tornado.svg",
    "history.svg",
    "study.txt",
    "static.csv",
    "static.json",
    "static.txt",
    "bushings.csv",
    "export.txt",
    "paths.csv",
    "interface_forces.csv",
    "paths.svg",
    "paths.txt",
    "paths_what_if.csv",
];

/// Prefixes of the plot files named after a seat track, a mount or a study
/// parameter (followed
/// by [`file_stem`] of the name and `.svg`).
pub const PLOT_PREFIXES: &[&str] = &[
    "seat_",
    "mount_",
    "compare_seat_",
    "param_",
    "static_curve_",
];

/// Prefixes of the Adams bushing property files (followed by
/// [`file_stem`] of the element's name and `.bus`).
pub const BUSHING_PREFIXES: &[&str] = &["mount_", "link_"];

/// Files of a comparison with several variants: a [`FIXED`] name of
/// `compare` with the variant's letter (B to Z) before the extension
/// (`compare_idle_C.svg`).
pub const VARIANT_FILES: &[&str] = &[
    "compare_idle.svg",
    "compare_ride.csv",
    "compare_ride_speed.svg",
];

/// Whether `file` is one of [`VARIANT_FILES`] with a variant letter.
fn is_variant_file(file: &str) -> bool {
    VARIANT_FILES.iter().any(|f| {
        let (stem, ext) = f
            .rsplit_once('.')
            .expect("every variant file has an extension");
        file.strip_prefix(stem)
            .and_then(|r| r.strip_prefix('_'))
            .and_then(|r| r.strip_suffix(ext))
            .and_then(|r| r.strip_suffix('.'))
            .is_some_and(|l| l.len() == 1 && (b'B'..=b'Z').contains(&l.as_bytes()[0]))
    })
}

const ESCAPE: char = '+';

fn plain_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.')
}

fn is_plain(name: &str) -> bool {
    !name.is_empty() && !name.starts_with('.') && name.bytes().all(plain_byte)
}

/// A name made safe, and injectively so, as part of a file name.
pub fn file_stem(name: &str) -> String {
    if is_plain(name) {
        return name.to_string();
    }
    if name.is_empty() {
        return ESCAPE.to_string();
    }
    let mut s = String::with_capacity(name.len() + 8);
    for (i, b) in name.bytes().enumerate() {
        if plain_byte(b) && !(i == 0 && b == b'.') {
            s.push(b as char);
        } else {
            s.push_str(&format!("{ESCAPE}{b:02X}"));
        }
    }
    s
}

/// The name that `stem` is the [`file_stem`] of, if it is one.
fn decode(stem: &str) -> Option<String> {
    if stem == "+" {
        return Some(String::new());
    }
    let b = stem.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == ESCAPE as u8 {
            let hex = stem.get(i + 1..i + 3)?;
            if !hex
                .bytes()
                .all(|c| c.is_ascii_digit() || (b'A'..=b'F').contains(&c))
            {
                return None;
            }
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Whether `stem` is exactly what [`file_stem`] makes of some name.
pub fn is_stem(stem: &str) -> bool {
    decode(stem).is_some_and(|name| file_stem(&name) == stem)
}

/// The plot file of a seat track or mount: `prefix` + stem + `.svg`.
pub fn plot_file(prefix: &str, name: &str) -> String {
    debug_assert!(PLOT_PREFIXES.contains(&prefix));
    format!("{prefix}{}.svg", file_stem(name))
}

/// Whether shake can write a file of this name (see the module docs).
pub fn is_shake_file(file: &str) -> bool {
    if FIXED.contains(&file) || is_variant_file(file) {
        return true;
    }
    let (rest, prefixes) = if let Some(rest) = file.strip_suffix(".svg") {
        (rest, PLOT_PREFIXES)
    } else if let Some(rest) = file.strip_suffix(".bus") {
        (rest, BUSHING_PREFIXES)
    } else {
        return false;
    };
    // The longest matching prefix decides (`compare_seat_` over `seat_`).
    prefixes
        .iter()
        .filter_map(|p| rest.strip_prefix(p))
        .any(is_stem)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bushing_files_are_mount_or_link_with_an_escaped_name() {
        assert!(is_shake_file("mount_right.bus"));
        assert!(is_shake_file(&format!(
            "link_{}.bus",
            file_stem("torque strut")
        )));
        for bad in [
            "seat_right.bus",
            "mount_.x.bus",
            "mount_a b.bus",
            "right.bus",
        ] {
            assert!(!is_shake_file(bad), "{bad}");
        }
    }

    #[test]
    fn variant_files_take_a_letter_b_to_z() {
        assert!(is_shake_file("compare_idle_B.svg"));
        assert!(is_shake_file("compare_ride_Z.csv"));
        assert!(is_shake_file("compare_ride_speed_C.svg"));
        for bad in [
            "compare_idle_A.svg",
            "compare_idle_b.svg",
            "compare_idle_BB.svg",
            "compare_ride_B.svg",
        ] {
            assert!(!is_shake_file(bad), "{bad}");
        }
    }

    #[test]
    fn plain_names_are_kept() {
        assert_eq!(file_stem("driver"), "driver");
        assert_eq!(file_stem("rear_left-2.b"), "rear_left-2.b");
    }

    #[test]
    fn names_that_sanitise_alike_stay_apart() {
        let names = [
            "b!", "b__2", "b?", "b_21", "b+21", "", ".x", "+", "é", "b/", "b\\",
        ];
        let stems: Vec<String> = names.iter().map(|n| file_stem(n)).collect();
        for (i, a) in stems.iter().enumerate() {
            assert!(is_stem(a), "{a}");
            assert_eq!(decode(a).as_deref(), Some(names[i]), "{a}");
            assert!(a.bytes().all(|b| plain_byte(b) || b == b'+'), "{a}");
            assert!(!a.starts_with('.'), "{a}");
            for b in &stems[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!(file_stem("b!"), "b+21");
        assert_eq!(file_stem("b?"), "b+3F");
        assert_eq!(file_stem("rear/left, outer"), "rear+2Fleft+2C+20outer");
    }

    #[test]
    fn only_producible_names_are_ours() {
        for f in [
            "frf.csv",
            "seat_driver.svg",
            "seat_b+21.svg",
            "compare_seat_x.svg",
        ] {
            assert!(is_shake_file(f), "{f}");
        }
        for f in [
            "precious.dat",
            "seat_b+3f.svg",
            "seat_b+2.svg",
            "seat_b+41.svg",
            "seat_.x.svg",
            "seat_a/b.svg",
            "../frf.csv",
            ".shake-staging-x",
            "seat_.svg",
        ] {
            assert!(!is_shake_file(f), "{f}");
        }
    }
}
