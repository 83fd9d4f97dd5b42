//! Validation: [`ModelFile`] -> [`Model`]. Each rule of the repository's `docs/model-file.md`
//! gives an error naming the field path; the caller adds the line.

use super::{
    Body, DofMap, Hydraulic, Model, Mount, Note, Powertrain, SeatTrack, SpringDamper, Wheel,
};
use crate::error::ModelError;
use crate::model_file::{ModelFile, SpringDamperFile};
use crate::rules::{
    finite, finite_all, non_negative, non_negative_all, positive, unit, AXES_NOTE_TOL,
    AXES_ORTHOGONALITY_TOL,
};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashSet;

/// `[lo, hi]`, Hz: finite, `0 <= lo < hi`.
fn data_range(path: &str, v: Option<[f64; 2]>) -> Result<Option<(f64, f64)>, ModelError> {
    let Some([lo, hi]) = v else { return Ok(None) };
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
        return Err(ModelError::new(
            path,
            format!(
                "must be [lo, hi] in Hz with 0 <= lo < hi, both finite, got [{}, {}]",
                crate::error::Hz(lo),
                crate::error::Hz(hi)
            ),
        ));
    }
    Ok(Some((lo, hi)))
}

/// A name: not empty or blank, and free of line breaks and other control
/// characters (names end up in file names, CSV headers and one-line messages).
pub(super) fn name(path: &str, name: &str) -> Result<(), ModelError> {
    if name.trim().is_empty() {
        return Err(ModelError::new(path, "must not be empty"));
    }
    if let Some(c) = name.chars().find(|&c| crate::error::breaks_line(c)) {
        return Err(ModelError::new(
            path,
            format!(
                "must not contain line breaks or control characters, found {:?}",
                c
            ),
        ));
    }
    Ok(())
}

fn unique<'a>(list: &str, names: impl Iterator<Item = &'a str>) -> Result<(), ModelError> {
    let mut seen = HashSet::new();
    for (i, n) in names.enumerate() {
        let path = format!("{list}[{i}].name");
        name(&path, n)?;
        if !seen.insert(n) {
            return Err(ModelError::new(path, format!("duplicate name `{n}`")));
        }
    }
    Ok(())
}

/// The powertrain's inertia tensor about its CoG from the converted file's
/// moments and products `[ixy, iyz, izx]` (conversion has checked that the
/// moments are given): each moment > 0, each product finite, the tensor
/// `[[Ixx, -Ixy, -Izx], [-Ixy, Iyy, -Iyz], [-Izx, -Iyz, Izz]]` positive definite.
/// Relative slack of the triangle inequality of principal moments (a flat
/// plate meets it with equality; rounding must not refuse one).
const TRIANGLE_TOL: f64 = 1e-9;

pub(crate) fn inertia_tensor(
    ixx: f64,
    iyy: f64,
    izz: f64,
    [ixy, iyz, izx]: [f64; 3],
) -> Result<Matrix3<f64>, ModelError> {
    let ixx = positive("powertrain.inertia.ixx", ixx)?;
    let iyy = positive("powertrain.inertia.iyy", iyy)?;
    let izz = positive("powertrain.inertia.izz", izz)?;
    let ixy = finite("powertrain.inertia.ixy", ixy)?;
    let iyz = finite("powertrain.inertia.iyz", iyz)?;
    let izx = finite("powertrain.inertia.izx", izx)?;
    #[rustfmt::skip]
    let inertia = Matrix3::new(
        ixx, -ixy, -izx,
        -ixy, iyy, -iyz,
        -izx, -iyz, izz,
    );
    if inertia.cholesky().is_none() {
        return Err(ModelError::new(
            "powertrain.inertia",
            "inertia tensor is not positive definite (products of inertia too large for the moments)",
        ));
    }
    // A body's principal moments are integrals of squared distances, so
    // each is at most the sum of the other two (equal for a flat plate).
    let mut p: Vec<f64> = inertia.symmetric_eigenvalues().iter().copied().collect();
    p.sort_by(f64::total_cmp);
    if p[2] > (p[0] + p[1]) * (1.0 + TRIANGLE_TOL) {
        return Err(ModelError::new(
            "powertrain.inertia",
            format!(
                "principal moments {:.6e}, {:.6e}, {:.6e} kg m^2 are not those of a rigid body: \
                 the largest must be at most the sum of the other two (triangle inequality); \
                 check the moments and their units",
                p[0], p[1], p[2]
            ),
        ));
    }
    Ok(inertia)
}

fn spring_damper(
    path: &str,
    sd: &SpringDamperFile,
    stiff_positive: bool,
) -> Result<SpringDamper, ModelError> {
    let k_path = format!("{path}.stiffness");
    let stiffness = if stiff_positive {
        positive(&k_path, sd.stiffness)?
    } else {
        non_negative(&k_path, sd.stiffness)?
    };
    Ok(SpringDamper {
        stiffness,
        damping: non_negative(&format!("{path}.damping"), sd.damping)?,
    })
}

pub(super) fn validate(
    file: ModelFile,
    mut notes: Vec<Note>,
    csv: crate::model_file::CsvContext<'_>,
) -> Result<Model, ModelError> {
    let mut file = file;
    super::measured::resolve_table_paths(&mut file, csv.base_dir);
    name("name", &file.name)?;
    let body = match &file.body {
        Some(b) => Some(Body {
            mass: positive("body.mass", b.mass)?,
            cog: Vector3::from(finite_all("body.cog", b.cog)?),
            roll_inertia: positive("body.roll_inertia", b.roll_inertia)?,
            pitch_inertia: positive("body.pitch_inertia", b.pitch_inertia)?,
        }),
        None => None,
    };

    let p = &file.powertrain;
    let i = &p.inertia;
    // Conversion has checked that the moments are given.
    let inertia = inertia_tensor(
        i.ixx.unwrap_or(f64::NAN),
        i.iyy.unwrap_or(f64::NAN),
        i.izz.unwrap_or(f64::NAN),
        [i.ixy, i.iyz, i.izx],
    )?;
    let powertrain = Powertrain {
        mass: positive("powertrain.mass", p.mass)?,
        cog: Vector3::from(finite_all("powertrain.cog", p.cog)?),
        inertia,
        crank_axis: unit(
            "powertrain.crank_axis",
            p.crank_axis.unwrap_or([0.0, 1.0, 0.0]),
        )?,
    };

    if file.mounts.is_empty() {
        return Err(ModelError::new("mounts", "at least one mount is required"));
    }
    unique("mounts", file.mounts.iter().map(|m| m.name.as_str()))?;
    let mut mounts = Vec::with_capacity(file.mounts.len());
    for (k, m) in file.mounts.iter().enumerate() {
        let at = |field: &str| format!("mounts[{k}].{field}");
        // Conversion has made every form of axes a pair u, w.
        let (u, w) = match m.axes.as_ref().and_then(|a| a.u.zip(a.w)) {
            Some((u, w)) => (unit(&at("axes.u"), u)?, unit(&at("axes.w"), w)?),
            None => (Vector3::x(), Vector3::z()),
        };
        let dot = u.dot(&w).abs();
        if dot > AXES_ORTHOGONALITY_TOL {
            return Err(ModelError::new(
                at("axes"),
                format!(
                    "u and w must be orthogonal, |u . w| = {dot:.3e} after normalising \
                     (at most {AXES_ORTHOGONALITY_TOL:e})"
                ),
            ));
        }
        // Remove the residual so the frame is exactly orthonormal (w kept).
        let (u, turned_deg) = crate::model_file::orientation::orthogonalise(u, w);
        if dot > AXES_NOTE_TOL {
            notes.push(Note::new(
                at("axes"),
                format!(
                    "u re-orthogonalised to w: |u . w| was {dot:.2e} after normalising \
                     (within {AXES_ORTHOGONALITY_TOL:e}); u turned by {turned_deg:.2e} deg \
                     in the u-w plane"
                ),
            ));
        }
        let v = w.cross(&u);
        let hydraulic = match &m.hydraulic {
            None => None,
            Some(h) => {
                let hp = |f: &str| at(&format!("hydraulic.{f}"));
                Some(Hydraulic {
                    piston_area: positive(&hp("piston_area"), h.piston_area)?,
                    track_area: positive(&hp("track_area"), h.track_area)?,
                    track_mass: positive(&hp("track_mass"), h.track_mass)?,
                    track_damping: non_negative(&hp("track_damping"), h.track_damping)?,
                    upper_compliance: positive(&hp("upper_compliance"), h.upper_compliance)?,
                    lower_compliance: positive(&hp("lower_compliance"), h.lower_compliance)?,
                })
            }
        };
        let mut stiffness = non_negative_all(&at("stiffness"), m.stiffness)?;
        let damping = non_negative_all(&at("damping"), m.damping.unwrap_or([0.0; 3]))?;
        let (complex_stiffness, measured_hydraulic, rotational) =
            super::measured::mount(m, k, csv, &mut stiffness, &damping)?;
        let static_curves = super::measured::static_curves(
            m,
            k,
            csv.base_dir,
            &complex_stiffness,
            hydraulic.is_some() || measured_hydraulic,
        )?;
        mounts.push(Mount {
            name: m.name.clone(),
            position: Vector3::from(finite_all(&at("position"), m.position)?),
            axes: Matrix3::from_columns(&[u, v, w]),
            stiffness,
            damping,
            hydraulic,
            complex_stiffness,
            measured_hydraulic,
            rotational,
            static_curves,
            data_range_hz: data_range(&at("data_range_hz"), m.data_range_hz)?,
        });
    }

    if body.is_none() {
        // A powertrain on its mounts to rigid ground: nothing to carry wheels
        // or seat tracks.
        for (list, n) in [
            ("wheels", file.wheels.len()),
            ("seat_tracks", file.seat_tracks.len()),
        ] {
            if n > 0 {
                return Err(ModelError::new(
                    list,
                    "needs a `body`: without one the model is powertrain-only, its mounts \
                     attached to rigid ground",
                ));
            }
        }
    } else if file.wheels.len() < 3 {
        return Err(ModelError::new(
            "wheels",
            format!(
                "at least three wheels are required, got {}",
                file.wheels.len()
            ),
        ));
    }
    unique("wheels", file.wheels.iter().map(|w| w.name.as_str()))?;
    let mut wheels = Vec::with_capacity(file.wheels.len());
    for (k, w) in file.wheels.iter().enumerate() {
        let at = |field: &str| format!("wheels[{k}].{field}");
        wheels.push(Wheel {
            name: w.name.clone(),
            position: finite_all(&at("position"), w.position)?,
            unsprung_mass: positive(&at("unsprung_mass"), w.unsprung_mass)?,
            suspension: spring_damper(&at("suspension"), &w.suspension, false)?,
            tire: spring_damper(&at("tire"), &w.tire, true)?,
        });
    }

    unique(
        "seat_tracks",
        file.seat_tracks.iter().map(|s| s.name.as_str()),
    )?;
    let mut seat_tracks = Vec::with_capacity(file.seat_tracks.len());
    for (k, s) in file.seat_tracks.iter().enumerate() {
        seat_tracks.push(SeatTrack {
            name: s.name.clone(),
            position: finite_all(&format!("seat_tracks[{k}].position"), s.position)?,
        });
    }

    let wheel_names: Vec<&str> = wheels.iter().map(|w| w.name.as_str()).collect();
    let (excitations, engines) = super::excitation::validate(
        &file.excitations,
        &wheel_names,
        powertrain.crank_axis,
        powertrain.cog,
    )?;
    unique("links", file.links.iter().map(|l| l.name.as_str()))?;
    let links = file
        .links
        .iter()
        .enumerate()
        .map(|(k, l)| super::measured::link(l, k, csv))
        .collect::<Result<Vec<_>, _>>()?;

    let load_cases = super::load_case::validate(&file.load_cases, powertrain.cog)?;

    let dofs = DofMap::new(
        body.is_some(),
        wheels.iter().map(|w| w.name.as_str()),
        mounts
            .iter()
            .map(|m| (m.name.as_str(), m.hydraulic.is_some())),
    );
    let frf_body = match &file.body {
        Some(b) => {
            let connectors: Vec<&str> = mounts
                .iter()
                .map(|m| m.name.as_str())
                .chain(links.iter().map(|l| l.name.as_str()))
                .collect();
            let wheel_names: Vec<&str> = wheels.iter().map(|w| w.name.as_str()).collect();
            super::frf_body::validate(b, &connectors, &wheel_names, csv.base_dir.is_some())?
        }
        None => None,
    };
    let model = Model {
        file,
        body,
        frf_body,
        powertrain,
        mounts,
        wheels,
        seat_tracks,
        excitations,
        engines,
        links,
        load_cases,
        dofs,
        notes,
    };
    super::solvable::check(&model)?;
    Ok(model)
}
