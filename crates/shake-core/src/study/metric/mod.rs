//! Metrics of a design: one number each, named with the response and input
//! names used everywhere (grammar and units in the repository's docs/study.md):
//!
//! ```text
//! peak:<response>:<input>[+<input>...]      largest refined peak |H| over the inputs, in the band
//! peak_hz:<response>:<input>[+<input>...]   its frequency, Hz
//! natural_hz:<k>                            k-th (1-based) undamped natural frequency, Hz
//! powertrain_hz:<x|y|z|rx|ry|rz|roll>[:consistent]  frequency of a powertrain mode (body fixed), Hz
//! decoupling:<x|y|z|rx|ry|rz|roll>[:consistent]     that mode's kinetic-energy share in its main DOF, %
//! loss_angle_peak_hz:<mount>                frequency of a lumped hydraulic mount's loss-angle peak, Hz
//! ride_aw:<seat>:<iso8608 class>:<speed km/h>   Wk-weighted RMS seat acceleration, m/s^2
//! idle:<response>:<rpm>[:<order>[:<excitation>]]  |response| at an engine speed per unit amplitude
//! deflection:<mount>:<u|v|w>:<case>         static deflection, body held, m
//! load:<mount>:<u|v|w>:<case>               static force on the body, N
//! ```
//!
//! Each kind has one home, a file of this module holding its grammar, name,
//! unit, checks, value (with its fast path) and gradient: [`peak`],
//! [`natural`], [`mode`], [`loss_angle`], [`ride`], [`idle`], [`statics`].
//! Each implements the one interface the study uses (`MetricKind`);
//! [`Metric`] names the kinds, and its one dispatch (`Metric::kind`) and
//! [`Metric::parse`] are the only places that list them. A new metric is a
//! new file, its variant and its prefix.
//!
//! Invariant: the canonical name ([`Metric::name`]) parses back to an equal
//! metric.

pub mod idle;
pub mod loss_angle;
pub mod mode;
pub mod natural;
pub mod peak;
pub mod ride;
pub mod statics;

pub use idle::{IdleMetric, DEFAULT_IDLE_ORDER};
pub use loss_angle::LossAngleMetric;
pub use mode::{ModeMetric, ModePick, ModeQuantity, MODE_DOFS};
pub use natural::NaturalMetric;
pub use peak::{PeakMetric, PeakQuantity};
pub use ride::{RideMetric, RIDE_GRID_HZ};
pub use statics::{StaticMetric, StaticQuantity};

pub(crate) use ride::ride_grid_hz;

use super::evaluate::DesignContext;
use super::sensitivity::GradientContext;
use crate::error::{ArgumentError, Error};
use crate::model::Model;
use crate::response::{Labels, ResponseId};
use crate::substructure::{response_labels, CoupledSolver};

/// One metric of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// `peak:` and `peak_hz:`, the largest refined peak over inputs in the
    /// study's band, its magnitude or its frequency.
    Peak(PeakMetric),
    /// `natural_hz:`, an undamped natural frequency of the whole model.
    NaturalHz(NaturalMetric),
    /// `powertrain_hz:` and `decoupling:`, a powertrain mode (body fixed),
    /// its frequency or its energy share in its main DOF.
    PowertrainMode(ModeMetric),
    /// `loss_angle_peak_hz:`, the frequency of a lumped hydraulic mount's
    /// loss-angle peak.
    LossAnglePeakHz(LossAngleMetric),
    /// `ride_aw:`, the Wk-weighted RMS seat acceleration on an ISO 8608 road.
    RideAw(RideMetric),
    /// `idle:`, |response| at an engine speed per unit excitation amplitude.
    Idle(IdleMetric),
    /// `deflection:` and `load:`, a mount axis's static deflection or load
    /// in a load case.
    Static(StaticMetric),
}

/// The frequencies a metric's value solves the model at (the work bound of
/// an evaluation; the grids a body given by FRFs must cover).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Solves {
    /// None (modes, statics, a mount's own stiffness).
    Nothing,
    /// The study's grid.
    StudyGrid,
    /// The ride grid, [`RIDE_GRID_HZ`].
    RideGrid,
    /// One frequency, Hz.
    At(f64),
}

/// What every metric kind gives the study (see the module docs).
pub(crate) trait MetricKind {
    /// The canonical name: parses back to an equal metric.
    fn name(&self, model: &Model) -> String;
    /// The unit of its value.
    fn unit(&self, model: &Model) -> String;
    /// Checks against the study's model beyond the grammar (`name` as the
    /// user wrote it).
    fn check(&self, _model: &Model, _name: &str) -> Result<(), ArgumentError> {
        Ok(())
    }
    /// Where its value solves the model.
    fn solves(&self) -> Solves;
    /// Whether it needs the study's grid and band.
    fn uses_band(&self) -> bool {
        false
    }
    /// Whether its value reads mount forces (the increments' outputs have none).
    fn reads_mount_forces(&self) -> bool {
        false
    }
    /// Whether its gradient needs the FRFs' frequency derivatives.
    fn needs_frequency_derivatives(&self) -> bool {
        false
    }
    /// Refuses a study whose body is given by FRFs where the metric needs
    /// what the FRFs do not give.
    fn check_coupled(&self, _coupled: &CoupledSolver, _name: &str) -> Result<(), Error> {
        Ok(())
    }
    /// Its value for one design.
    fn value(&self, cx: &mut DesignContext<'_>) -> Result<f64, Error>;
    /// `d value / d param` for each of the study's parameters, at the design
    /// of `cx`.
    fn gradient(&self, cx: &mut GradientContext<'_>) -> Result<Vec<f64>, Error>;
}

impl Metric {
    /// The metric's kind, the one dispatch.
    pub(crate) fn kind(&self) -> &dyn MetricKind {
        match self {
            Metric::Peak(m) => m,
            Metric::NaturalHz(m) => m,
            Metric::PowertrainMode(m) => m,
            Metric::LossAnglePeakHz(m) => m,
            Metric::RideAw(m) => m,
            Metric::Idle(m) => m,
            Metric::Static(m) => m,
        }
    }

    /// Parses a metric name against `model` (argument `metrics`).
    pub fn parse(name: &str, model: &Model) -> Result<Metric, ArgumentError> {
        let shown = crate::error::one_line(name).into_owned();
        let (kind, rest) = name
            .split_once(':')
            .ok_or_else(|| bad(format!("unknown metric `{shown}`; {}", grammar())))?;
        let cx = NameContext {
            model,
            labels: response_labels(model),
            shown: &shown,
        };
        match kind {
            "peak" => PeakMetric::parse(PeakQuantity::Magnitude, rest, &cx).map(Metric::Peak),
            "peak_hz" => PeakMetric::parse(PeakQuantity::Frequency, rest, &cx).map(Metric::Peak),
            "natural_hz" => NaturalMetric::parse(rest, &cx).map(Metric::NaturalHz),
            "powertrain_hz" => {
                ModeMetric::parse(ModeQuantity::Frequency, rest, &cx).map(Metric::PowertrainMode)
            }
            "decoupling" => {
                ModeMetric::parse(ModeQuantity::Share, rest, &cx).map(Metric::PowertrainMode)
            }
            "loss_angle_peak_hz" => LossAngleMetric::parse(rest, &cx).map(Metric::LossAnglePeakHz),
            "ride_aw" => RideMetric::parse(rest, &cx).map(Metric::RideAw),
            "idle" => IdleMetric::parse(rest, &cx).map(Metric::Idle),
            "deflection" => StaticMetric::parse(StaticQuantity::Deflection, rest, model, &shown)
                .map(Metric::Static),
            "load" => {
                StaticMetric::parse(StaticQuantity::Load, rest, model, &shown).map(Metric::Static)
            }
            _ => Err(bad(format!("unknown metric `{shown}`; {}", grammar()))),
        }
    }

    /// The canonical name: parses back to an equal metric.
    pub fn name(&self, model: &Model) -> String {
        self.kind().name(model)
    }

    /// The metric's unit (a peak's: the response per unit of its inputs;
    /// several inputs must share it).
    pub fn unit(&self, model: &Model) -> String {
        self.kind().unit(model)
    }

    /// Whether the metric needs the study's grid and band (the peaks).
    pub fn uses_band(&self) -> bool {
        self.kind().uses_band()
    }
}

/// Every kind's grammar, for an unknown name.
fn grammar() -> String {
    let kinds = [
        peak::GRAMMAR,
        natural::GRAMMAR,
        mode::GRAMMAR,
        loss_angle::GRAMMAR,
        ride::GRAMMAR,
        idle::GRAMMAR,
        statics::GRAMMAR,
    ];
    format!("expected {} (docs/study.md)", kinds.join(", "))
}

pub(crate) fn bad(m: String) -> ArgumentError {
    ArgumentError::new("metrics", m)
}

/// What a metric name is read against: the model, its response labels and
/// the name as shown in errors.
pub(crate) struct NameContext<'a> {
    pub model: &'a Model,
    pub labels: Labels,
    pub shown: &'a str,
}

impl NameContext<'_> {
    /// An argument error about this name.
    pub(crate) fn bad(&self, m: impl std::fmt::Display) -> ArgumentError {
        bad(format!("`{}`: {m}", self.shown))
    }

    /// A positive finite number in the name.
    pub(crate) fn number(&self, s: &str, what: &str) -> Result<f64, ArgumentError> {
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(self.bad(format!("{what} must be a finite number > 0, got `{s}`"))),
        }
    }

    /// A response name, then `:`, then the rest: response names contain one
    /// `:` (`accel:seat.driver`), so the split is after the second `:`.
    pub(crate) fn split_response<'r>(
        &self,
        rest: &'r str,
    ) -> Result<(ResponseId, &'r str), ArgumentError> {
        let cut = rest
            .match_indices(':')
            .nth(1)
            .map(|(i, _)| i)
            .ok_or_else(|| {
                self.bad(format!(
                    "missing the input after the response; {}",
                    grammar()
                ))
            })?;
        let response =
            ResponseId::parse(&rest[..cut], &self.labels).map_err(|e| self.bad(e.message))?;
        Ok((response, &rest[cut + 1..]))
    }

    /// The index of the input named `s` (wheels, then excitations).
    pub(crate) fn input_index(&self, s: &str) -> Result<usize, ArgumentError> {
        let names = self.model.input_names();
        names.iter().position(|n| n == s).ok_or_else(|| {
            self.bad(format!(
                "unknown input `{s}`; the model's inputs: {}",
                names.join(", ")
            ))
        })
    }
}

/// A number printed so that it parses back to the same value.
pub(crate) fn round_trip(v: f64) -> String {
    format!("{v}")
}

/// The names of `inputs` joined by `+` (`#<i>` for an index the model lacks).
pub(crate) fn input_names(model: &Model, inputs: &[usize]) -> String {
    let names = model.input_names();
    inputs
        .iter()
        .map(|&i| names.get(i).cloned().unwrap_or_else(|| format!("#{i}")))
        .collect::<Vec<_>>()
        .join("+")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_ride_grid_ends_at_its_stop() {
        let (a, b, step) = super::RIDE_GRID_HZ;
        let f = super::ride_grid_hz();
        assert_eq!(f.len(), 1993);
        assert_eq!((f[0], f[f.len() - 1]), (a, b));
        assert!(f.iter().all(|&x| x <= b));
        assert!(f.windows(2).all(|w| (w[1] - w[0] - step).abs() < 1e-9));
    }
}
