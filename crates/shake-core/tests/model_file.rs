//! The model file round-trips (YAML and JSON text give back an equal
//! model), and the built-in models are what they claim: sedan-hem is the
//! reference vehicle of shared/data, sedan-rubber the same car without the
//! hydraulic mount's fluid.

mod common;

use shake_core::{Model, ModelFile};

#[test]
fn yaml_and_json_round_trips() {
    for model in [common::hem(), common::rubber(), common::general()] {
        let back = Model::from_yaml_str(&model.to_yaml_string()).unwrap();
        assert_eq!(back, model);
        let back = Model::from_yaml_str(&model.file().to_json_string()).unwrap();
        assert_eq!(back, model);
    }
}

#[test]
fn sedan_hem_is_the_shared_reference_vehicle() {
    let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/sedan-hem.yaml");
    match std::fs::read_to_string(&shared) {
        Ok(text) => assert_eq!(Model::from_yaml_str(&text).unwrap(), common::hem()),
        Err(_) => eprintln!(
            "note: {} not present; skipping the comparison",
            shared.display()
        ),
    }
}

#[test]
fn sedan_rubber_is_sedan_hem_without_fluid() {
    let mut file: ModelFile = common::hem().file().clone();
    for m in &mut file.mounts {
        m.hydraulic = None;
    }
    let rubber = common::rubber().file().clone();
    file.name = rubber.name.clone();
    file.description = rubber.description.clone();
    assert_eq!(file, rubber);
    assert_eq!(common::rubber().dofs().len(), 13);
    assert_eq!(common::hem().dofs().names()[13], "mount.right.fluid");
}
