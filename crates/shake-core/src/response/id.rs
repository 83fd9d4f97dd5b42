//! Names of responses, as used by the CLI's `frf.csv` and the Python package:
//! `disp:<dof>`, `accel:<dof>`, `accel:seat.<seat>`, `pressure:mic.<microphone>`
//! (a body given by FRFs), and per mount and link
//! (the repository's docs/theory.md, "Mount and link responses"):
//! `force:mount.<mount>.<x|y|z|u|v|w>`, `moment:mount.<mount>.<x|y|z>`,
//! `deflection:mount.<mount>.<u|v|w>`, `isolation:mount.<mount>.<u|v|w>`,
//! `force:link.<link>.<x|y|z|u>`, `deflection:link.<link>.u`, and the
//! resultant on the body `force:body.resultant.<x|y|z>`,
//! `moment:body.resultant.<x|y|z>`.

use super::{InputKind, Labels, Quantity};
use crate::error::ArgumentError;

/// One scalar response per input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResponseId {
    /// Displacement of DOF `i`.
    Displacement(usize),
    /// Acceleration of DOF `i`.
    Acceleration(usize),
    /// Vertical acceleration of seat track `i`.
    SeatTrack(usize),
    /// Sound pressure at microphone `i` (a receiver of a body given by its
    /// FRFs in Pa per N), Pa.
    SoundPressure(usize),
    /// Force of a mount on the body along VCS axis 0, 1, 2 (x, y, z).
    MountForce {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// Force of a mount on the body along its own axis 0, 1, 2 (u, v, w).
    MountForceLocal {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = u, v, w.
        axis: usize,
    },
    /// Moment of a mount's rotational rates on the body about VCS axis 0,
    /// 1, 2 (x, y, z); only mounts with rotational rates have it.
    MountMoment {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = x, y, z.
        axis: usize,
    },
    /// Powertrain-side minus body-side displacement of the mount point
    /// along the mount's axis 0, 1, 2 (u, v, w).
    MountDeflection {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = u, v, w.
        axis: usize,
    },
    /// Active-side over passive-side acceleration at the mount along its
    /// axis 0, 1, 2 (u, v, w), a complex ratio (`20 log10 |.|` is the
    /// isolation in dB); only where the model has a body.
    MountIsolation {
        /// Mount index.
        mount: usize,
        /// 0, 1, 2 = u, v, w.
        axis: usize,
    },
    /// Force of a link on the body: VCS 0, 1, 2 (x, y, z) or 3, along the
    /// link (u, from the powertrain point to the body point).
    LinkForce {
        /// Link index.
        link: usize,
        /// 0, 1, 2, 3 = x, y, z, u.
        axis: usize,
    },
    /// Powertrain-side minus body-side displacement along the link (u).
    LinkDeflection(usize),
    /// The resultant force of every mount and link on the body, VCS axis
    /// 0, 1, 2 (x, y, z).
    ResultantForce(usize),
    /// The resultant moment of every mount and link on the body about its
    /// centre of gravity (the powertrain's without a body), VCS axis 0, 1, 2.
    ResultantMoment(usize),
}

const AXES: [&str; 3] = ["x", "y", "z"];
const LOCAL_AXES: [&str; 3] = ["u", "v", "w"];
const LINK_AXES: [&str; 4] = ["x", "y", "z", "u"];

/// The name of the resultant's "connection", in `force:body.resultant.x`.
const RESULTANT: &str = "body.resultant";

impl ResponseId {
    /// Every response, in the order: displacements, accelerations, seat
    /// tracks, then per mount its forces (x, y, z, u, v, w), moments
    /// (x, y, z, where it has rotational rates), deflections and isolations
    /// (u, v, w; isolations where the model has a body), then per link its
    /// forces (x, y, z, u) and deflection, then the resultant force and
    /// moment on the body (where there is a mount or link).
    pub fn all(labels: &Labels) -> Vec<ResponseId> {
        use ResponseId::*;
        let nd = labels.dofs.len();
        let mut v: Vec<_> = (0..nd).map(Displacement).collect();
        v.extend((0..nd).map(Acceleration));
        v.extend((0..labels.seat_tracks.len()).map(SeatTrack));
        v.extend((0..labels.microphones.len()).map(SoundPressure));
        for mount in 0..labels.mounts.len() {
            v.extend((0..3).map(|axis| MountForce { mount, axis }));
            v.extend((0..3).map(|axis| MountForceLocal { mount, axis }));
            if labels.mount_has_moment(mount) {
                v.extend((0..3).map(|axis| MountMoment { mount, axis }));
            }
            v.extend((0..3).map(|axis| MountDeflection { mount, axis }));
            if labels.body {
                v.extend((0..3).map(|axis| MountIsolation { mount, axis }));
            }
        }
        for link in 0..labels.links.len() {
            v.extend((0..4).map(|axis| LinkForce { link, axis }));
            v.push(LinkDeflection(link));
        }
        if labels.has_connections() {
            v.extend((0..3).map(ResultantForce));
            v.extend((0..3).map(ResultantMoment));
        }
        v
    }

    /// Whether the response is linear in the input: every response but
    /// an isolation (a ratio of two responses, the same for any amplitude).
    /// Only linear responses scale with an input's amplitude or sum over
    /// inputs (order analyses, spectra).
    pub fn is_linear(&self) -> bool {
        !matches!(self, ResponseId::MountIsolation { .. })
    }

    /// This id if it is linear ([`ResponseId::is_linear`]), else an argument
    /// error saying that a ratio of two responses has no `what` (a PSD, a
    /// time history): one message for every analysis that sums or scales.
    pub fn linear(self, labels: &Labels, what: &str) -> Result<Self, ArgumentError> {
        if self.is_linear() {
            Ok(self)
        } else {
            Err(ArgumentError::new(
                "response",
                format!(
                    "`{}` is a ratio of two responses, so it has no {what}",
                    self.name(labels)
                ),
            ))
        }
    }

    /// This id if its indices lie inside `labels` (and its axis exists, and
    /// the response is one `labels` has: a moment of a mount with
    /// rotational rates, an isolation in a model with a body), else an
    /// error naming the index and the count. Analyses check ids with it
    /// before indexing a response.
    pub fn check(self, labels: &Labels) -> Result<Self, ArgumentError> {
        use ResponseId::*;
        let n_mounts = labels.mounts.len();
        let (what, index, count) = match self {
            Displacement(d) | Acceleration(d) => ("DOF", d, labels.dofs.len()),
            SeatTrack(s) => ("seat track", s, labels.seat_tracks.len()),
            SoundPressure(m) => ("microphone", m, labels.microphones.len()),
            MountForce { axis, .. }
            | MountForceLocal { axis, .. }
            | MountMoment { axis, .. }
            | MountDeflection { axis, .. }
            | MountIsolation { axis, .. }
                if axis >= 3 =>
            {
                ("mount axis", axis, 3)
            }
            MountMoment { mount, .. } if mount < n_mounts && !labels.mount_has_moment(mount) => {
                return Err(ArgumentError::new(
                    "response",
                    format!(
                        "mount `{}` has no rotational rates, so no moment",
                        labels.mounts[mount]
                    ),
                ))
            }
            MountIsolation { .. } if !labels.body => {
                return Err(ArgumentError::new(
                    "response",
                    "the model has no body, so no isolation (its mounts sit on ground)",
                ))
            }
            MountForce { mount, .. }
            | MountForceLocal { mount, .. }
            | MountMoment { mount, .. }
            | MountDeflection { mount, .. }
            | MountIsolation { mount, .. } => ("mount", mount, n_mounts),
            LinkForce { axis, .. } if axis >= LINK_AXES.len() => {
                ("link axis", axis, LINK_AXES.len())
            }
            LinkForce { link, .. } | LinkDeflection(link) => ("link", link, labels.links.len()),
            ResultantForce(_) | ResultantMoment(_) if !labels.has_connections() => {
                return Err(ArgumentError::new(
                    "response",
                    "the model has no mounts or links, so no resultant on the body",
                ))
            }
            ResultantForce(axis) | ResultantMoment(axis) => ("resultant axis", axis, 3),
        };
        if index < count {
            Ok(self)
        } else {
            Err(ArgumentError::new(
                "response",
                format!("{what} index {index} out of range: there are {count}"),
            ))
        }
    }

    /// The response's name (an index outside `labels` is named by its
    /// number, `disp:#14`, never a panic).
    pub fn name(&self, labels: &Labels) -> String {
        use ResponseId::*;
        let label =
            |list: &[String], i: usize| list.get(i).cloned().unwrap_or_else(|| format!("#{i}"));
        let axis = |names: &[&str], a: usize| names.get(a).copied().unwrap_or("#").to_string();
        let mount = |kind: &str, m: usize, names: &[&str], a: usize| {
            format!(
                "{kind}:mount.{}.{}",
                label(&labels.mounts, m),
                axis(names, a)
            )
        };
        match *self {
            Displacement(d) => format!("disp:{}", label(&labels.dofs, d)),
            Acceleration(d) => format!("accel:{}", label(&labels.dofs, d)),
            SeatTrack(s) => format!("accel:seat.{}", label(&labels.seat_tracks, s)),
            SoundPressure(m) => format!("pressure:mic.{}", label(&labels.microphones, m)),
            MountForce { mount: m, axis: a } => mount("force", m, &AXES, a),
            MountForceLocal { mount: m, axis: a } => mount("force", m, &LOCAL_AXES, a),
            MountMoment { mount: m, axis: a } => mount("moment", m, &AXES, a),
            MountDeflection { mount: m, axis: a } => mount("deflection", m, &LOCAL_AXES, a),
            MountIsolation { mount: m, axis: a } => mount("isolation", m, &LOCAL_AXES, a),
            LinkForce { link, axis: a } => {
                format!(
                    "force:link.{}.{}",
                    label(&labels.links, link),
                    axis(&LINK_AXES, a)
                )
            }
            LinkDeflection(link) => format!("deflection:link.{}.u", label(&labels.links, link)),
            ResultantForce(a) => format!("force:{RESULTANT}.{}", axis(&AXES, a)),
            ResultantMoment(a) => format!("moment:{RESULTANT}.{}", axis(&AXES, a)),
        }
    }

    /// Unit of the response per metre of road input (a wheel's input; for
    /// any input, [`Labels::response_unit`]).
    pub fn unit(&self, labels: &Labels) -> &'static str {
        self.quantity(labels).per_input(InputKind::Road)
    }

    /// The SI unit of the response itself: `m` or `rad` (displacement,
    /// deflection), `m/s^2` or `rad/s^2` (acceleration, seat tracks), `N`
    /// (force), `N m` (moment), `1` (isolation, a ratio).
    pub fn si_unit(&self, labels: &Labels) -> &'static str {
        self.quantity(labels).unit()
    }

    /// What the response measures (a DOF's kind decides translation or rotation).
    pub fn quantity(&self, labels: &Labels) -> Quantity {
        use ResponseId::*;
        let rotation = |d: usize| labels.dof_kinds.get(d).is_some_and(|k| k.is_rotation());
        match *self {
            Displacement(d) if rotation(d) => Quantity::Angle,
            Displacement(_) | MountDeflection { .. } | LinkDeflection(_) => Quantity::Length,
            Acceleration(d) if rotation(d) => Quantity::AngularAcceleration,
            Acceleration(_) | SeatTrack(_) => Quantity::Acceleration,
            MountForce { .. } | MountForceLocal { .. } | LinkForce { .. } | ResultantForce(_) => {
                Quantity::Force
            }
            MountMoment { .. } | ResultantMoment(_) => Quantity::Moment,
            MountIsolation { .. } => Quantity::Ratio,
            SoundPressure(_) => Quantity::Pressure,
        }
    }

    /// Parses a response name against `labels` (only responses that
    /// [`ResponseId::all`] lists parse).
    pub fn parse(name: &str, labels: &Labels) -> Result<Self, ArgumentError> {
        use ResponseId::*;
        let unknown = || {
            ArgumentError::new(
                "response",
                format!(
                    "unknown response `{name}`; expected disp:<dof>, accel:<dof>, accel:seat.<seat>, \
                     pressure:mic.<microphone>, \
                     force:mount.<mount>.<x|y|z|u|v|w>, moment:mount.<mount>.<x|y|z>, \
                     deflection:mount.<mount>.<u|v|w>, isolation:mount.<mount>.<u|v|w>, \
                     force:link.<link>.<x|y|z|u>, deflection:link.<link>.u, \
                     force:body.resultant.<x|y|z> or moment:body.resultant.<x|y|z>, e.g. `accel:body.z`"
                ),
            )
        };
        let find = |list: &[String], s: &str| list.iter().position(|n| n == s);
        let axis_of = |names: &[&str], s: &str| names.iter().position(|a| *a == s);
        if let Some(rest) = name.strip_prefix("accel:seat.") {
            if let Some(i) = find(&labels.seat_tracks, rest) {
                return Ok(SeatTrack(i));
            }
        }
        if let Some(rest) = name.strip_prefix("pressure:mic.") {
            return find(&labels.microphones, rest)
                .map(SoundPressure)
                .ok_or_else(unknown);
        }
        if let Some(rest) = name.strip_prefix("disp:") {
            return find(&labels.dofs, rest)
                .map(Displacement)
                .ok_or_else(unknown);
        }
        if let Some(rest) = name.strip_prefix("accel:") {
            return find(&labels.dofs, rest)
                .map(Acceleration)
                .ok_or_else(unknown);
        }
        let (kind, rest) = name.split_once(':').ok_or_else(unknown)?;
        let (owner, axis) = rest.rsplit_once('.').ok_or_else(unknown)?;
        let id = if owner == RESULTANT {
            let a = axis_of(&AXES, axis).ok_or_else(unknown)?;
            match kind {
                "force" => ResultantForce(a),
                "moment" => ResultantMoment(a),
                _ => return Err(unknown()),
            }
        } else if let Some(m) = owner.strip_prefix("mount.") {
            let mount = find(&labels.mounts, m).ok_or_else(unknown)?;
            let (global, local) = (axis_of(&AXES, axis), axis_of(&LOCAL_AXES, axis));
            match (kind, global, local) {
                ("force", Some(axis), _) => MountForce { mount, axis },
                ("force", _, Some(axis)) => MountForceLocal { mount, axis },
                ("moment", Some(axis), _) => MountMoment { mount, axis },
                ("deflection", _, Some(axis)) => MountDeflection { mount, axis },
                ("isolation", _, Some(axis)) => MountIsolation { mount, axis },
                _ => return Err(unknown()),
            }
        } else if let Some(l) = owner.strip_prefix("link.") {
            let link = find(&labels.links, l).ok_or_else(unknown)?;
            match (kind, axis_of(&LINK_AXES, axis)) {
                ("force", Some(axis)) => LinkForce { link, axis },
                ("deflection", Some(3)) => LinkDeflection(link),
                _ => return Err(unknown()),
            }
        } else {
            return Err(unknown());
        };
        id.check(labels)
            .map_err(|e| ArgumentError::new("response", format!("`{name}`: {}", e.message)))
    }
}
