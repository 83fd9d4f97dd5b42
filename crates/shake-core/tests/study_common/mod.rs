//! Helpers of the study tests: a rich test model and the model with one
//! parameter moved through its file (validated like any file).
#![allow(dead_code)]

use shake_core::model_file::ModelFile;
use shake_core::study::param::{HydraulicField, InertiaComponent, Target};
use shake_core::Model;

/// The general test model with a loss-factor mount, a link with a loss
/// factor and a force excitation at a powertrain point.
pub fn rich() -> Model {
    let text = super::common::GENERAL.replace(
        "    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]\n    damping: [40.0, 30.0, 30.0]\n",
        "    stiffness: [60.0e+3, 30.0e+3, 40.0e+3]\n    loss_factor: [0.12, 0.08, 0.2]\n",
    );
    let text = format!(
        "{text}links:\n  - {{name: strut, powertrain_point: [0.25, 0.02, 0.45], body_point: [0.55, -0.03, 0.40], stiffness: 3.0e5, loss_factor: 0.15}}\n\
         excitations:\n  - name: push\n    force: [0.3, -0.2, 0.93]\n    at: [-0.05, 0.1, 0.70]\n"
    );
    let m = Model::from_yaml_str(&text).unwrap();
    assert!(m.is_frequency_dependent() && !m.links().is_empty());
    m
}

/// `model` with `target` moved by `delta` (SI), through the file and validation.
pub fn try_moved(
    model: &Model,
    target: Target,
    delta: f64,
) -> Result<Model, shake_core::ModelError> {
    let mut f: ModelFile = model.file().clone();
    match target {
        Target::MountStiffness { mount, axis } => f.mounts[mount].stiffness[axis] += delta,
        Target::MountDamping { mount, axis } => {
            f.mounts[mount].damping.get_or_insert([0.0; 3])[axis] += delta
        }
        Target::MountPosition { mount, axis } => f.mounts[mount].position[axis] += delta,
        Target::Hydraulic { mount, field } => {
            let h = f.mounts[mount].hydraulic.as_mut().unwrap();
            *match field {
                HydraulicField::PistonArea => &mut h.piston_area,
                HydraulicField::TrackArea => &mut h.track_area,
                HydraulicField::TrackMass => &mut h.track_mass,
                HydraulicField::TrackDamping => &mut h.track_damping,
                HydraulicField::UpperCompliance => &mut h.upper_compliance,
                HydraulicField::LowerCompliance => &mut h.lower_compliance,
            } += delta
        }
        Target::PowertrainMass => f.powertrain.mass += delta,
        Target::PowertrainCog { axis } => f.powertrain.cog[axis] += delta,
        Target::PowertrainInertia { component } => {
            let i = &mut f.powertrain.inertia;
            match component {
                InertiaComponent::Ixx => *i.ixx.as_mut().unwrap() += delta,
                InertiaComponent::Iyy => *i.iyy.as_mut().unwrap() += delta,
                InertiaComponent::Izz => *i.izz.as_mut().unwrap() += delta,
                InertiaComponent::Ixy => i.ixy += delta,
                InertiaComponent::Iyz => i.iyz += delta,
                InertiaComponent::Izx => i.izx += delta,
            }
        }
        Target::BodyMass => f.body.as_mut().unwrap().mass += delta,
        Target::BodyCog { axis } => f.body.as_mut().unwrap().cog[axis] += delta,
        Target::BodyRollInertia => f.body.as_mut().unwrap().roll_inertia += delta,
        Target::BodyPitchInertia => f.body.as_mut().unwrap().pitch_inertia += delta,
        Target::UnsprungMass { wheel } => f.wheels[wheel].unsprung_mass += delta,
        Target::SuspensionStiffness { wheel } => f.wheels[wheel].suspension.stiffness += delta,
        Target::SuspensionDamping { wheel } => f.wheels[wheel].suspension.damping += delta,
        Target::TireStiffness { wheel } => f.wheels[wheel].tire.stiffness += delta,
        Target::TireDamping { wheel } => f.wheels[wheel].tire.damping += delta,
        #[allow(unreachable_patterns)]
        _ => unreachable!("not a target of these tests"),
    }
    Model::from_file(f)
}

pub fn moved(model: &Model, target: Target, delta: f64) -> Model {
    try_moved(model, target, delta).unwrap()
}

/// `(model at +h, model at -h, 2 h)`; a parameter at zero that may not go
/// negative (a damping) is differenced forward, `(model at +2h, model, 2 h)`.
pub fn pair(model: &Model, target: Target, h: f64) -> (Model, Model, f64) {
    match try_moved(model, target, -h) {
        Ok(minus) => (moved(model, target, h), minus, 2.0 * h),
        Err(_) => (moved(model, target, 2.0 * h), model.clone(), 2.0 * h),
    }
}

/// The scale of `target` in `model` (SI): its value, 100 for a zero
/// damping, 1 m for lengths, 10 kg m^2 for inertias.
pub fn value(model: &Model, target: Target) -> f64 {
    let v = raw_value(model, target);
    if v == 0.0 {
        100.0
    } else {
        v
    }
}

pub fn raw_value(model: &Model, target: Target) -> f64 {
    let f = model.file();
    match target {
        Target::MountStiffness { mount, axis } => f.mounts[mount].stiffness[axis],
        Target::MountDamping { mount, axis } => f.mounts[mount].damping.unwrap_or([0.0; 3])[axis],
        Target::Hydraulic { mount, field } => {
            let h = f.mounts[mount].hydraulic.as_ref().unwrap();
            match field {
                HydraulicField::PistonArea => h.piston_area,
                HydraulicField::TrackArea => h.track_area,
                HydraulicField::TrackMass => h.track_mass,
                HydraulicField::TrackDamping => h.track_damping,
                HydraulicField::UpperCompliance => h.upper_compliance,
                HydraulicField::LowerCompliance => h.lower_compliance,
            }
        }
        // Lengths: a 1 m scale.
        Target::MountPosition { .. } | Target::PowertrainCog { .. } | Target::BodyCog { .. } => 1.0,
        Target::PowertrainMass => f.powertrain.mass,
        Target::PowertrainInertia { .. } => 10.0,
        Target::BodyMass => f.body.as_ref().unwrap().mass,
        Target::BodyRollInertia => f.body.as_ref().unwrap().roll_inertia,
        Target::BodyPitchInertia => f.body.as_ref().unwrap().pitch_inertia,
        Target::UnsprungMass { wheel } => f.wheels[wheel].unsprung_mass,
        Target::SuspensionStiffness { wheel } => f.wheels[wheel].suspension.stiffness,
        Target::SuspensionDamping { wheel } => f.wheels[wheel].suspension.damping,
        Target::TireStiffness { wheel } => f.wheels[wheel].tire.stiffness,
        Target::TireDamping { wheel } => f.wheels[wheel].tire.damping,
        #[allow(unreachable_patterns)]
        _ => unreachable!(),
    }
}

/// Every target of `model` (all kinds, all indices).
pub fn targets(model: &Model) -> Vec<Target> {
    let mut t = Vec::new();
    for mount in 0..model.mounts().len() {
        for axis in 0..3 {
            t.push(Target::MountStiffness { mount, axis });
            t.push(Target::MountDamping { mount, axis });
            t.push(Target::MountPosition { mount, axis });
        }
        if model.mounts()[mount].hydraulic.is_some() {
            use HydraulicField::*;
            for field in [
                PistonArea,
                TrackArea,
                TrackMass,
                TrackDamping,
                UpperCompliance,
                LowerCompliance,
            ] {
                t.push(Target::Hydraulic { mount, field });
            }
        }
    }
    t.push(Target::PowertrainMass);
    use InertiaComponent::*;
    for component in [Ixx, Iyy, Izz, Ixy, Iyz, Izx] {
        t.push(Target::PowertrainInertia { component });
    }
    for axis in 0..3 {
        t.push(Target::PowertrainCog { axis });
        t.push(Target::BodyCog { axis });
    }
    t.extend([
        Target::BodyMass,
        Target::BodyRollInertia,
        Target::BodyPitchInertia,
    ]);
    for wheel in 0..model.wheels().len() {
        t.extend([
            Target::UnsprungMass { wheel },
            Target::SuspensionStiffness { wheel },
            Target::SuspensionDamping { wheel },
            Target::TireStiffness { wheel },
            Target::TireDamping { wheel },
        ]);
    }
    t
}
