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

use super::static_metric::{StaticMetric, StaticQuantity};
use crate::error::{ArgumentError, Hz};
use crate::model::Model;
use crate::response::{Labels, ResponseId};
use crate::substructure::response_labels;

/// The main DOFs a powertrain mode is picked by, in the order of the
/// powertrain's DOFs (x, y, z, rx, ry, rz).
pub const MODE_DOFS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Default engine order of `idle` (the second order of a four-cylinder
/// four-stroke engine).
pub const DEFAULT_IDLE_ORDER: f64 = 2.0;

/// The frequency grid of `ride_aw`, Hz: `(start, stop, step)` = 0.4:100:0.05,
/// the ride analysis' default grid (the band of the ISO 2631-1 weightings),
/// not the study's grid.
pub const RIDE_GRID_HZ: (f64, f64, f64) = (0.4, 100.0, 0.05);

/// The points of [`RIDE_GRID_HZ`], Hz: `a + i step`, never above `b` (so a
/// table measured to exactly 100 Hz covers it).
pub(crate) fn ride_grid_hz() -> Vec<f64> {
    let (a, b, step) = RIDE_GRID_HZ;
    let n = ((b - a) / step).round() as usize;
    (0..=n).map(|i| (a + step * i as f64).min(b)).collect()
}

/// Which powertrain mode a metric means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModePick {
    /// The mode with the largest kinetic-energy share in DOF `0..6`
    /// (x, y, z, rx, ry, rz).
    Dof(usize),
    /// The torque-roll mode ([`crate::modes::PowertrainModes::roll_mode`]).
    Roll,
}

impl ModePick {
    fn parse(s: &str) -> Option<ModePick> {
        if s == "roll" {
            return Some(ModePick::Roll);
        }
        MODE_DOFS.iter().position(|&d| d == s).map(ModePick::Dof)
    }
    fn name(self) -> &'static str {
        match self {
            ModePick::Dof(d) => MODE_DOFS[d],
            ModePick::Roll => "roll",
        }
    }
}

/// One metric of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// Largest refined peak magnitude over `inputs` in the study's band.
    Peak {
        /// The response.
        response: ResponseId,
        /// Input indices (wheels, then excitations).
        inputs: Vec<usize>,
    },
    /// The frequency of that peak, Hz.
    PeakHz {
        /// The response.
        response: ResponseId,
        /// Input indices.
        inputs: Vec<usize>,
    },
    /// k-th undamped natural frequency of the whole model (0-based here, 1-based in the name).
    NaturalHz {
        /// 0-based index among the ascending frequencies.
        index: usize,
    },
    /// Powertrain mode (body fixed) picked by `mode`, Hz: at the static
    /// mount stiffness, or `consistent`, each mode at the mount stiffness of
    /// its own frequency ([`crate::modes::ModeStiffness::Consistent`]).
    PowertrainHz {
        /// Which mode.
        mode: ModePick,
        /// Each mode at its own frequency instead of the static stiffness.
        consistent: bool,
    },
    /// Energy share, percent, of that mode in its main DOF.
    Decoupling {
        /// Which mode.
        mode: ModePick,
        /// As for [`Metric::PowertrainHz`].
        consistent: bool,
    },
    /// Frequency of the loss-angle peak of a lumped hydraulic mount, Hz.
    LossAnglePeakHz {
        /// Mount index.
        mount: usize,
    },
    /// ISO 2631-1 Wk-weighted RMS at a seat track on an ISO 8608 road at a
    /// speed (m/s^2), isotropic coherence, over [`RIDE_GRID_HZ`].
    RideAw {
        /// Seat-track index.
        seat: usize,
        /// ISO 8608 class, `A`..`H`.
        road: String,
        /// Speed as named, km/h.
        speed_kmh: f64,
        /// The same speed, m/s.
        speed_m_s: f64,
    },
    /// |response| at an engine speed, per unit excitation amplitude.
    Idle {
        /// The response.
        response: ResponseId,
        /// The excitation (index among the model's excitations); `None`:
        /// the model's only one, or the unit crank torque when it has none.
        excitation: Option<usize>,
        /// Engine speed, rpm.
        rpm: f64,
        /// Engine order.
        order: f64,
    },
    /// A mount axis's static deflection or load in a load case
    /// ([`super::static_metric`]).
    Static(super::static_metric::StaticMetric),
}

fn bad(m: String) -> ArgumentError {
    ArgumentError::new("metrics", m)
}

const GRAMMAR: &str = "expected peak:<response>:<input>[+<input>...], peak_hz:..., \
natural_hz:<k>, powertrain_hz:<x|y|z|rx|ry|rz|roll>[:consistent], decoupling:<...>[:consistent], \
loss_angle_peak_hz:<mount>, ride_aw:<seat>:<class>:<speed_kmh>, \
idle:<response>:<rpm>[:<order>[:<excitation>]], deflection:<mount>:<u|v|w>:<load case> or \
load:<mount>:<u|v|w>:<load case> (docs/study.md)";

/// A positive finite number in a metric name.
fn number(s: &str, what: &str, name: &str) -> Result<f64, ArgumentError> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(bad(format!(
            "`{name}`: {what} must be a finite number > 0, got `{s}`"
        ))),
    }
}

/// A response name, then `:`, then the rest: response names contain one
/// `:` (`accel:seat.driver`), so the split is after the second `:`.
fn split_response<'a>(
    rest: &'a str,
    labels: &Labels,
    name: &str,
) -> Result<(ResponseId, &'a str), ArgumentError> {
    let cut = rest
        .match_indices(':')
        .nth(1)
        .map(|(i, _)| i)
        .ok_or_else(|| {
            bad(format!(
                "`{name}`: missing the input after the response; {GRAMMAR}"
            ))
        })?;
    let response = ResponseId::parse(&rest[..cut], labels)
        .map_err(|e| bad(format!("`{name}`: {}", e.message)))?;
    Ok((response, &rest[cut + 1..]))
}

fn input_index(model: &Model, s: &str, name: &str) -> Result<usize, ArgumentError> {
    let names = model.input_names();
    names.iter().position(|n| n == s).ok_or_else(|| {
        bad(format!(
            "`{name}`: unknown input `{s}`; the model's inputs: {}",
            names.join(", ")
        ))
    })
}

/// `:consistent` for a consistent-mode metric.
fn consistent_suffix(consistent: bool) -> &'static str {
    if consistent {
        ":consistent"
    } else {
        ""
    }
}

/// A number printed so that it parses back to the same value.
fn round_trip(v: f64) -> String {
    format!("{v}")
}

impl Metric {
    /// Parses a metric name against `model` (argument `metrics`).
    pub fn parse(name: &str, model: &Model) -> Result<Metric, ArgumentError> {
        let shown = crate::error::one_line(name).into_owned();
        let labels = response_labels(model);
        let (kind, rest) = name
            .split_once(':')
            .ok_or_else(|| bad(format!("unknown metric `{shown}`; {GRAMMAR}")))?;
        match kind {
            "peak" | "peak_hz" => {
                let (response, inputs) = split_response(rest, &labels, &shown)?;
                let inputs = inputs
                    .split('+')
                    .map(|s| input_index(model, s, &shown))
                    .collect::<Result<Vec<_>, _>>()?;
                let mut seen = inputs.clone();
                seen.sort_unstable();
                seen.dedup();
                if seen.len() != inputs.len() {
                    return Err(bad(format!("`{shown}`: an input is named twice")));
                }
                Ok(if kind == "peak" {
                    Metric::Peak { response, inputs }
                } else {
                    Metric::PeakHz { response, inputs }
                })
            }
            "natural_hz" => {
                let n = model.dofs().len();
                match rest.parse::<usize>() {
                    Ok(k) if (1..=n).contains(&k) => Ok(Metric::NaturalHz { index: k - 1 }),
                    _ => Err(bad(format!(
                        "`{shown}`: the mode number must be 1..{n} (the model has {n} DOFs), got `{rest}`"
                    ))),
                }
            }
            "powertrain_hz" | "decoupling" => {
                let (pick, consistent) = match rest.strip_suffix(":consistent") {
                    Some(pick) => (pick, true),
                    None => (rest, false),
                };
                let mode = ModePick::parse(pick).ok_or_else(|| {
                    bad(format!(
                        "`{shown}`: unknown mode `{pick}`; expected x, y, z, rx, ry, rz or roll, \
                         then optionally `:consistent`"
                    ))
                })?;
                Ok(if kind == "powertrain_hz" {
                    Metric::PowertrainHz { mode, consistent }
                } else {
                    Metric::Decoupling { mode, consistent }
                })
            }
            "loss_angle_peak_hz" => {
                let lumped: Vec<&str> = model
                    .hydraulic_mounts()
                    .map(|(_, m, _)| m.name.as_str())
                    .collect();
                model
                    .hydraulic_mounts()
                    .find(|(_, m, _)| m.name == rest)
                    .map(|(mount, _, _)| Metric::LossAnglePeakHz { mount })
                    .ok_or_else(|| {
                        bad(format!(
                            "`{shown}`: no lumped hydraulic mount named `{rest}`; the model's: {}",
                            if lumped.is_empty() {
                                "none".to_string()
                            } else {
                                lumped.join(", ")
                            }
                        ))
                    })
            }
            "ride_aw" => {
                let parts: Vec<&str> = rest.split(':').collect();
                let [seat, class, speed] = parts[..] else {
                    return Err(bad(format!(
                        "`{shown}`: expected ride_aw:<seat>:<class>:<speed_kmh>"
                    )));
                };
                let seat = labels
                    .seat_tracks
                    .iter()
                    .position(|s| s == seat)
                    .ok_or_else(|| {
                        bad(format!(
                            "`{shown}`: unknown seat track `{seat}`; the model's: {}",
                            labels.seat_tracks.join(", ")
                        ))
                    })?;
                let road = crate::ride::Road::iso8608(class)
                    .map_err(|e| bad(format!("`{shown}`: {}", e.message)))?;
                let kmh = number(speed, "the speed (km/h)", &shown)?;
                let speed_m_s = crate::ride::speed_m_s_from_kmh(kmh);
                crate::ride::check_speed(speed_m_s)
                    .map_err(|e| bad(format!("`{shown}`: {}", e.message)))?;
                Ok(Metric::RideAw {
                    seat,
                    road: road.class().unwrap_or(class).to_string(),
                    speed_kmh: kmh,
                    speed_m_s,
                })
            }
            "idle" => {
                let (response, rest) = split_response(rest, &labels, &shown)?;
                let parts: Vec<&str> = rest.split(':').collect();
                if parts.len() > 3 {
                    return Err(bad(format!(
                        "`{shown}`: expected idle:<response>:<rpm>[:<order>[:<excitation>]]"
                    )));
                }
                let rpm = number(parts[0], "the engine speed (rpm)", &shown)?;
                let order = match parts.get(1) {
                    Some(o) => number(o, "the order", &shown)?,
                    None => DEFAULT_IDLE_ORDER,
                };
                let excitation = match parts.get(2) {
                    None => None,
                    Some(e) => {
                        let names = model.excitation_names();
                        Some(names.iter().position(|n| n == e).ok_or_else(|| {
                            bad(format!(
                                "`{shown}`: unknown excitation `{e}`; the model's: {}",
                                names.join(", ")
                            ))
                        })?)
                    }
                };
                if excitation.is_none() && model.excitations().len() > 1 {
                    return Err(bad(format!(
                        "`{shown}`: the model has several excitations, name one: \
                         idle:<response>:<rpm>:<order>:<excitation> ({})",
                        model.excitation_names().join(", ")
                    )));
                }
                Ok(Metric::Idle {
                    response,
                    excitation,
                    rpm,
                    order,
                })
            }
            "deflection" | "load" => {
                let quantity = if kind == "load" {
                    StaticQuantity::Load
                } else {
                    StaticQuantity::Deflection
                };
                StaticMetric::parse(quantity, rest, model, &shown).map(Metric::Static)
            }
            _ => Err(bad(format!("unknown metric `{shown}`; {GRAMMAR}"))),
        }
    }

    /// The canonical name: parses back to an equal metric.
    pub fn name(&self, model: &Model) -> String {
        let labels = response_labels(model);
        let inputs = |v: &[usize]| {
            let names = model.input_names();
            v.iter()
                .map(|&i| names.get(i).cloned().unwrap_or_else(|| format!("#{i}")))
                .collect::<Vec<_>>()
                .join("+")
        };
        match self {
            Metric::Peak {
                response,
                inputs: i,
            } => {
                format!("peak:{}:{}", response.name(&labels), inputs(i))
            }
            Metric::PeakHz {
                response,
                inputs: i,
            } => {
                format!("peak_hz:{}:{}", response.name(&labels), inputs(i))
            }
            Metric::NaturalHz { index } => format!("natural_hz:{}", index + 1),
            Metric::PowertrainHz { mode, consistent } => {
                format!(
                    "powertrain_hz:{}{}",
                    mode.name(),
                    consistent_suffix(*consistent)
                )
            }
            Metric::Decoupling { mode, consistent } => {
                format!(
                    "decoupling:{}{}",
                    mode.name(),
                    consistent_suffix(*consistent)
                )
            }
            Metric::LossAnglePeakHz { mount } => format!(
                "loss_angle_peak_hz:{}",
                model
                    .mounts()
                    .get(*mount)
                    .map_or_else(|| format!("#{mount}"), |m| m.name.clone())
            ),
            Metric::RideAw {
                seat,
                road,
                speed_kmh,
                ..
            } => format!(
                "ride_aw:{}:{road}:{}",
                labels
                    .seat_tracks
                    .get(*seat)
                    .cloned()
                    .unwrap_or_else(|| format!("#{seat}")),
                round_trip(*speed_kmh)
            ),
            Metric::Idle {
                response,
                excitation,
                rpm,
                order,
            } => {
                let mut s = format!(
                    "idle:{}:{}:{}",
                    response.name(&labels),
                    round_trip(*rpm),
                    round_trip(*order)
                );
                if let Some(e) = excitation {
                    s.push(':');
                    s.push_str(model.excitations().get(*e).map_or("#", |x| x.name.as_str()));
                }
                s
            }
            Metric::Static(m) => m.name(model),
        }
    }

    /// The metric's unit (a peak's: the response per unit of its inputs;
    /// several inputs must share it).
    pub fn unit(&self, model: &Model) -> String {
        let labels = response_labels(model);
        match self {
            Metric::Peak { response, inputs } => labels.response_unit(*response, inputs[0]),
            Metric::PeakHz { .. }
            | Metric::NaturalHz { .. }
            | Metric::PowertrainHz { .. }
            | Metric::LossAnglePeakHz { .. } => "Hz".into(),
            Metric::Decoupling { .. } => "%".into(),
            Metric::RideAw { .. } => "m/s^2".into(),
            Metric::Idle {
                response,
                excitation,
                ..
            } => {
                let per = match excitation {
                    Some(e) => crate::response::InputKind::of(model)[model.wheels().len() + e]
                        .unit()
                        .to_string(),
                    None if model.excitations().len() == 1 => crate::response::InputKind::of(model)
                        [model.wheels().len()]
                    .unit()
                    .to_string(),
                    None => "N m".into(),
                };
                format!("{}/({per})", response.si_unit(&labels))
            }
            Metric::Static(m) => m.unit().into(),
        }
    }

    /// Whether the metric needs the study's grid and band (the peaks).
    pub fn uses_band(&self) -> bool {
        matches!(
            self,
            Metric::Peak { .. } | Metric::PeakHz { .. } | Metric::LossAnglePeakHz { .. }
        )
    }
}

/// Checks that the inputs of a peak share one unit (a maximum of m/s^2/m
/// and m/s^2/N is meaningless).
pub(crate) fn check_units(metric: &Metric, model: &Model, name: &str) -> Result<(), ArgumentError> {
    if let Metric::Peak { response, inputs } | Metric::PeakHz { response, inputs } = metric {
        let labels = response_labels(model);
        let u0 = labels.response_unit(*response, inputs[0]);
        for &i in &inputs[1..] {
            let u = labels.response_unit(*response, i);
            if u != u0 {
                return Err(bad(format!(
                    "`{name}`: the inputs have different units ({u0} and {u}); a maximum over \
                     them is meaningless"
                )));
            }
        }
    }
    if let Metric::Idle { rpm, order, .. } = metric {
        let f = rpm * order / 60.0;
        crate::frequency::check_frequencies(&[f])
            .map_err(|e| bad(format!("`{name}`: {} Hz: {}", Hz(f), e.message)))?;
    }
    Ok(())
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
