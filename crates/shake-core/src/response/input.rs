//! What an input is, and the unit of a response per unit of it. Inputs are
//! the wheels' road displacements (m) then the engine excitations (a force,
//! N, or a torque, N m); a response's unit per input is its own SI unit over
//! the input's, e.g. `(m/s^2)/m`, `(m/s^2)/N`, `N/(N m)`.

use super::{Labels, ResponseId};
use crate::model::{ExcitationKind, Model};

/// The kind of an input, which fixes its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// A road displacement under a wheel, m.
    Road,
    /// A force on the powertrain, N.
    Force,
    /// A torque on the powertrain, N m.
    Torque,
}

impl InputKind {
    /// The input's unit: `m`, `N` or `N m`.
    pub fn unit(&self) -> &'static str {
        match self {
            InputKind::Road => "m",
            InputKind::Force => "N",
            InputKind::Torque => "N m",
        }
    }

    /// The kinds of `model`'s inputs: its wheels, then its excitations.
    pub fn of(model: &Model) -> Vec<InputKind> {
        let road = model.wheels().iter().map(|_| InputKind::Road);
        road.chain(model.excitations().iter().map(|e| match e.kind {
            ExcitationKind::Torque { .. } => InputKind::Torque,
            ExcitationKind::Force { .. } => InputKind::Force,
        }))
        .collect()
    }
}

/// The physical quantity of a response, which fixes its SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// A displacement, m.
    Length,
    /// A rotation, rad.
    Angle,
    /// A translational acceleration (a DOF's or a seat track's), m/s^2.
    Acceleration,
    /// A rotational acceleration, rad/s^2.
    AngularAcceleration,
    /// A force, N.
    Force,
    /// A moment, N m.
    Moment,
    /// A ratio of two responses of one kind (an isolation), 1: the same
    /// for every input's unit.
    Ratio,
    /// A sound pressure (a microphone of a body given by FRFs), Pa.
    Pressure,
}

impl Quantity {
    /// The SI unit: `m`, `rad`, `m/s^2`, `rad/s^2`, `N`, `N m`, `1` or `Pa`.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Length => "m",
            Quantity::Angle => "rad",
            Quantity::Acceleration => "m/s^2",
            Quantity::AngularAcceleration => "rad/s^2",
            Quantity::Force => "N",
            Quantity::Moment => "N m",
            Quantity::Ratio => "1",
            Quantity::Pressure => "Pa",
        }
    }

    /// The unit of this quantity per unit of an input of `kind`: the
    /// quantity's unit over [`InputKind::unit`], a compound side in
    /// parentheses. The one table of these units (static, so results and
    /// tables can hold them).
    pub fn per_input(self, kind: InputKind) -> &'static str {
        use InputKind::{Force, Road, Torque};
        match (self, kind) {
            (Quantity::Length, Road) => "m/m",
            (Quantity::Length, Force) => "m/N",
            (Quantity::Length, Torque) => "m/(N m)",
            (Quantity::Angle, Road) => "rad/m",
            (Quantity::Angle, Force) => "rad/N",
            (Quantity::Angle, Torque) => "rad/(N m)",
            (Quantity::Acceleration, Road) => "(m/s^2)/m",
            (Quantity::Acceleration, Force) => "(m/s^2)/N",
            (Quantity::Acceleration, Torque) => "(m/s^2)/(N m)",
            (Quantity::AngularAcceleration, Road) => "(rad/s^2)/m",
            (Quantity::AngularAcceleration, Force) => "(rad/s^2)/N",
            (Quantity::AngularAcceleration, Torque) => "(rad/s^2)/(N m)",
            (Quantity::Force, Road) => "N/m",
            (Quantity::Force, Force) => "N/N",
            (Quantity::Force, Torque) => "N/(N m)",
            (Quantity::Moment, Road) => "(N m)/m",
            (Quantity::Moment, Force) => "(N m)/N",
            (Quantity::Moment, Torque) => "(N m)/(N m)",
            (Quantity::Ratio, _) => "1",
            (Quantity::Pressure, Road) => "Pa/m",
            (Quantity::Pressure, Force) => "Pa/N",
            (Quantity::Pressure, Torque) => "Pa/(N m)",
        }
    }
}

impl Labels {
    /// Unit of `response` per unit of input `input`: the response's SI unit
    /// ([`ResponseId::si_unit`]) over the input's ([`InputKind::unit`]),
    /// e.g. `(m/s^2)/m` for a wheel, `(m/s^2)/N`, `N/(N m)`
    /// ([`Quantity::per_input`]).
    ///
    /// # Panics
    /// If `input` is not below `self.inputs.len()`.
    pub fn response_unit(&self, response: ResponseId, input: usize) -> String {
        response
            .quantity(self)
            .per_input(self.input_kinds[input])
            .to_string()
    }
}
