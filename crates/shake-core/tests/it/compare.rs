//! A comparison is only made between models with the same inputs: wheels
//! renamed, missing or reordered on one side are an error naming what is
//! missing on each side, never a silent comparison of the common inputs;
//! equal inputs give one row per common response and input, serially and
//! in parallel alike.

use crate::common;

use shake_core::{compare, Error, Model, SweepOptions};

#[test]
fn different_wheel_names_are_an_error_naming_both_sides() {
    let a = common::hem();
    let b = Model::from_yaml_str(&common::hem_text_with("{name: LF,", "{name: XF,")).unwrap();
    let f = common::grid(5.0, 0.5, 21);
    let Error::Argument(e) = compare(&a, &b, &f, None, SweepOptions::default()).unwrap_err() else {
        panic!()
    };
    assert_eq!(e.argument, "inputs");
    assert!(
        e.message.contains("missing in `sedan-hem`: LF"),
        "{}",
        e.message
    );
    assert!(e.message.contains(": XF"), "{}", e.message);

    let swapped = common::hem_text_with("{name: LF,", "{name: TMP,")
        .replacen("{name: RF,", "{name: LF,", 1)
        .replacen("{name: TMP,", "{name: RF,", 1);
    let c = Model::from_yaml_str(&swapped).unwrap();
    let Error::Argument(e) = compare(&a, &c, &f, None, SweepOptions::default()).unwrap_err() else {
        panic!()
    };
    assert!(e.message.contains("another order"), "{}", e.message);
}

#[test]
fn equal_inputs_give_a_row_per_common_response_and_input() {
    let (a, b) = (common::rubber(), common::hem());
    let f = common::grid(5.0, 0.5, 21);
    let c = compare(
        &a,
        &b,
        &f,
        Some((6.0, 14.0)),
        SweepOptions { parallel: false },
    )
    .unwrap();
    // Every response of the rubber model exists in the hydraulic one (it
    // only adds a fluid DOF): 2 per DOF, one per seat track, 9 per mount
    // (force x, y, z, u, v, w, deflection u, v, w; an isolation, a ratio,
    // has no peak), 6 of the resultant.
    let l = a.solver().outputs().labels().clone();
    let per_input = 2 * l.dofs.len() + l.seat_tracks.len() + 9 * l.mounts.len() + 6;
    assert_eq!(c.rows.len(), per_input * l.inputs.len());
    assert!(c.rows.iter().all(|r| !r.response.contains("fluid")));
    let parallel = compare(&a, &b, &f, Some((6.0, 14.0)), SweepOptions::default()).unwrap();
    assert_eq!(c, parallel);
}
