//! Arguments of the engine-order analysis, shared by `idle` and the idle
//! block of `compare`: the engine-speed grid, the order, the idle speed,
//! the excitation and its amplitude. Parsed strictly here (a NaN, a speed
//! or order <= 0 is a usage error, exit 2, before any model is read).

use crate::grid::Grid;
use clap::Args;
use std::path::PathBuf;

/// Default engine-speed grid, rpm.
pub const DEFAULT_RPM: &str = "600:3000:10";
/// Default engine order: the second order of a four-cylinder engine.
pub const DEFAULT_ORDER: f64 = 2.0;
/// Default idle speed, rpm.
pub const DEFAULT_IDLE_RPM: f64 = 750.0;
/// Default torque amplitude, N m, when no amplitude is given for a torque
/// excitation (the second-order torque of a four-cylinder engine at idle is
/// tens of N m).
pub const DEFAULT_TORQUE_N_M: f64 = 60.0;

/// The engine-order options.
#[derive(Debug, Args)]
pub struct OrderArgs {
    /// Engine-speed grid in rpm: START + i STEP up to STOP; START > 0.
    #[arg(
        long,
        value_name = "START:STOP:STEP",
        default_value = DEFAULT_RPM,
        allow_hyphen_values = true,
        value_parser = Grid::parse_rpm
    )]
    pub rpm: Grid,
    /// Engine order: the excitation frequency is ORDER x rpm / 60 Hz (2: the
    /// second order of a four-cylinder engine).
    #[arg(
        long,
        value_name = "ORDER",
        default_value_t = DEFAULT_ORDER,
        allow_hyphen_values = true,
        value_parser = positive("ORDER", "")
    )]
    pub order: f64,
    /// Idle speed in rpm, at which the idle values are reported.
    #[arg(
        long = "idle-rpm",
        value_name = "RPM",
        default_value_t = DEFAULT_IDLE_RPM,
        allow_hyphen_values = true,
        value_parser = positive("RPM", " rpm")
    )]
    pub idle_rpm: f64,
    /// The excitation (a name from the model's `excitations:`), with its
    /// phase at the order in degrees after `@` (default 0); give it more
    /// than once for several excitations at once, summed with their phases
    /// (each torque excitation takes the torque amplitude, each force
    /// excitation the force amplitude; an engine given by its crank train
    /// acts with its own forces, moments and gas torque). Default: the
    /// model's only excitation or engine, or a unit torque about the crank
    /// axis named `crank_torque` when the model has none.
    #[arg(long, value_name = "NAME[@PHASE]", value_parser = excitation_with_phase)]
    pub excitation: Vec<(String, f64)>,
    #[command(flatten)]
    pub amplitude: AmplitudeArgs,
}

impl OrderArgs {
    /// The files these options read (amplitude tables).
    pub fn input_files(&self) -> Vec<PathBuf> {
        let a = &self.amplitude;
        [&a.torque_table, &a.force_table]
            .into_iter()
            .flatten()
            .cloned()
            .collect()
    }
}

/// The excitations' amplitudes: at most one for the torques and one for the
/// forces; a torque excitation without one gets [`DEFAULT_TORQUE_N_M`].
#[derive(Debug, Args)]
pub struct AmplitudeArgs {
    /// Torque amplitude in N m, the same at every speed (for a torque
    /// excitation).
    #[arg(
        long,
        value_name = "N_M",
        help = torque_help(),
        allow_hyphen_values = true,
        value_parser = positive("N_M", " N m"),
        conflicts_with = "torque_table"
    )]
    pub torque: Option<f64>,
    /// Torque amplitude against engine speed: a CSV file `rpm,amplitude`
    /// (N m), interpolated linearly; it must cover the rpm range and the idle speed.
    #[arg(long = "torque-table", value_name = "FILE")]
    pub torque_table: Option<PathBuf>,
    /// Force amplitude in N, the same at every speed (for a force excitation).
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        value_parser = positive("N", " N"),
        conflicts_with = "force_table"
    )]
    pub force: Option<f64>,
    /// Force amplitude against engine speed: a CSV file `rpm,amplitude` (N).
    #[arg(long = "force-table", value_name = "FILE")]
    pub force_table: Option<PathBuf>,
}

fn torque_help() -> String {
    format!(
        "Torque amplitude in N m, the same at every speed (for a torque excitation) \
         [default: {DEFAULT_TORQUE_N_M} when no amplitude is given]"
    )
}

/// What the amplitude options ask for.
#[derive(Debug, Clone, PartialEq)]
pub enum AmplitudeSpec {
    /// A constant amplitude (N m or N).
    Constant(f64),
    /// A table file `rpm,amplitude`.
    Table(PathBuf),
}

/// Which kind of excitation the amplitude options are for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AmplitudeKind {
    /// `--torque` or `--torque-table`, N m.
    Torque,
    /// `--force` or `--force-table`, N.
    Force,
}

impl AmplitudeKind {
    /// `torque` or `force`.
    pub fn name(self) -> &'static str {
        match self {
            AmplitudeKind::Torque => "torque",
            AmplitudeKind::Force => "force",
        }
    }
}

impl AmplitudeArgs {
    /// The amplitude given for excitations of `kind`, with its option name;
    /// `None` when none is.
    pub fn of(&self, kind: AmplitudeKind) -> Option<(AmplitudeSpec, &'static str)> {
        use AmplitudeSpec::{Constant, Table};
        let (constant, table, flags) = match kind {
            AmplitudeKind::Torque => (
                self.torque,
                &self.torque_table,
                ["--torque", "--torque-table"],
            ),
            AmplitudeKind::Force => (self.force, &self.force_table, ["--force", "--force-table"]),
        };
        match (constant, table) {
            (Some(v), _) => Some((Constant(v), flags[0])),
            (None, Some(p)) => Some((Table(p.clone()), flags[1])),
            (None, None) => None,
        }
    }
}

/// `NAME[@PHASE]`: an excitation's name and its phase in degrees (finite;
/// 0 without `@`). The phase follows the last `@`.
fn excitation_with_phase(s: &str) -> Result<(String, f64), String> {
    let Some((name, phase)) = s.rsplit_once('@') else {
        return Ok((s.to_string(), 0.0));
    };
    match phase.trim().parse::<f64>() {
        Ok(p) if p.is_finite() => Ok((name.to_string(), p)),
        _ => Err(format!(
            "the phase in `NAME@PHASE` must be a finite number of degrees, got `{phase}`"
        )),
    }
}

/// A parser of a finite number > 0; `unit` (with its leading space) is for
/// the message.
pub(crate) fn positive(
    what: &'static str,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f64, String> + Clone {
    move |s: &str| {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| format!("{what} `{}` is not a number", s.trim()))?;
        if !v.is_finite() || v <= 0.0 {
            return Err(format!(
                "{what} must be finite and > 0{unit}, got {}",
                s.trim()
            ));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_excitation_with_its_phase() {
        let p = excitation_with_phase;
        assert_eq!(p("crank").unwrap(), ("crank".to_string(), 0.0));
        assert_eq!(p("shaking@90").unwrap(), ("shaking".to_string(), 90.0));
        assert_eq!(p("a@b@-45.5").unwrap(), ("a@b".to_string(), -45.5));
        for bad in ["x@", "x@nan", "x@inf", "x@ninety"] {
            assert!(
                p(bad).unwrap_err().contains("finite number of degrees"),
                "{bad}"
            );
        }
    }

    #[test]
    fn positive_numbers_only() {
        let p = positive("ORDER", "");
        assert_eq!(p("2").unwrap(), 2.0);
        assert_eq!(p("0.5").unwrap(), 0.5);
        assert_eq!(p("0").unwrap_err(), "ORDER must be finite and > 0, got 0");
        assert_eq!(p("-2").unwrap_err(), "ORDER must be finite and > 0, got -2");
        assert_eq!(
            p("NaN").unwrap_err(),
            "ORDER must be finite and > 0, got NaN"
        );
        assert_eq!(
            p("inf").unwrap_err(),
            "ORDER must be finite and > 0, got inf"
        );
        assert_eq!(p("two").unwrap_err(), "ORDER `two` is not a number");
        let p = positive("RPM", " rpm");
        assert_eq!(p("0").unwrap_err(), "RPM must be finite and > 0 rpm, got 0");
    }
}
