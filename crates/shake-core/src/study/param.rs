//! Parameter targets (placeholder with the contract's enums until the
//! study core lands; the core's file replaces this one).

/// Which number of the model a parameter sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Target {
    MountStiffness { mount: usize, axis: usize },
    MountDamping { mount: usize, axis: usize },
    MountPosition { mount: usize, axis: usize },
    Hydraulic { mount: usize, field: HydraulicField },
    PowertrainMass,
    PowertrainCog { axis: usize },
    PowertrainInertia { component: InertiaComponent },
    BodyMass,
    BodyCog { axis: usize },
    BodyRollInertia,
    BodyPitchInertia,
    UnsprungMass { wheel: usize },
    SuspensionStiffness { wheel: usize },
    SuspensionDamping { wheel: usize },
    TireStiffness { wheel: usize },
    TireDamping { wheel: usize },
}

/// A lumped hydraulic mount's fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum HydraulicField {
    PistonArea,
    TrackArea,
    TrackMass,
    TrackDamping,
    UpperCompliance,
    LowerCompliance,
}

/// A component of the powertrain inertia tensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum InertiaComponent {
    Ixx,
    Iyy,
    Izz,
    Ixy,
    Iyz,
    Izx,
}
