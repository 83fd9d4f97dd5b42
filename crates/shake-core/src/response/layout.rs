//! Where the mounts', links' and resultant's outputs sit along axis 1 of a
//! response's `connection` array: per mount [`MOUNT_ROWS`] rows (force on
//! the body in mount axes u, v, w; moment on the body, VCS x, y, z;
//! deflection u, v, w; body-side displacement u, v, w), then per link
//! [`LINK_ROWS`] rows (force on the body, VCS x, y, z, and along the link;
//! deflection along the link), then the resultant force and moment on the
//! body (VCS, 6 rows) where there is a mount or link.

use super::{Labels, ResponseId};

/// Rows per mount.
pub const MOUNT_ROWS: usize = 12;
/// Offset of a mount's force in its axes u, v, w.
pub(crate) const FORCE: usize = 0;
/// Offset of a mount's moment, VCS x, y, z (in the output maps' own rows:
/// in the mount's axes, turned to VCS as the outputs are written).
pub(crate) const MOMENT: usize = 3;
/// Offset of a mount's deflection u, v, w.
pub(crate) const DEFLECTION: usize = 6;
/// Offset of the body-side displacement of a mount point, u, v, w.
pub(crate) const BODY_SIDE: usize = 9;
/// Rows per link.
pub const LINK_ROWS: usize = 5;
/// Offset of a link's force along the link (VCS x, y, z are 0, 1, 2).
pub(crate) const LINK_AXIAL: usize = 3;
/// Offset of a link's deflection along the link.
pub(crate) const LINK_DEFLECTION: usize = 4;
/// Rows of the resultant: force x, y, z, then moment x, y, z.
pub const RESULTANT_ROWS: usize = 6;

impl Labels {
    /// Whether mount `mount` has rotational rates (and so a moment).
    pub fn mount_has_moment(&self, mount: usize) -> bool {
        self.mount_moments.get(mount).copied().unwrap_or(false)
    }

    /// Whether there is any mount or link (and so a resultant on the body).
    pub fn has_connections(&self) -> bool {
        !(self.mounts.is_empty() && self.links.is_empty())
    }

    /// Length of axis 1 of a response's `connection` array.
    pub fn connection_rows(&self) -> usize {
        let resultant = if self.has_connections() {
            RESULTANT_ROWS
        } else {
            0
        };
        MOUNT_ROWS * self.mounts.len() + LINK_ROWS * self.links.len() + resultant
    }

    pub(crate) fn mount_row(&self, mount: usize, offset: usize) -> usize {
        MOUNT_ROWS * mount + offset
    }

    pub(crate) fn link_row(&self, link: usize, offset: usize) -> usize {
        MOUNT_ROWS * self.mounts.len() + LINK_ROWS * link + offset
    }

    pub(crate) fn resultant_row(&self, k: usize) -> usize {
        MOUNT_ROWS * self.mounts.len() + LINK_ROWS * self.links.len() + k
    }

    /// The row of the `connection` array that holds `response`, for those
    /// stored there (`None` for DOF, seat-track and VCS mount-force
    /// responses, held in their own arrays, and for isolations, formed
    /// from two rows).
    pub fn connection_row(&self, response: ResponseId) -> Option<usize> {
        use ResponseId::*;
        Some(match response {
            MountForceLocal { mount, axis } => self.mount_row(mount, FORCE + axis),
            MountMoment { mount, axis } => self.mount_row(mount, MOMENT + axis),
            MountDeflection { mount, axis } => self.mount_row(mount, DEFLECTION + axis),
            LinkForce { link, axis } => self.link_row(link, axis),
            LinkDeflection(link) => self.link_row(link, LINK_DEFLECTION),
            ResultantForce(k) => self.resultant_row(k),
            ResultantMoment(k) => self.resultant_row(3 + k),
            Displacement(_)
            | Acceleration(_)
            | SeatTrack(_)
            | SoundPressure(_)
            | MountForce { .. } => return None,
            MountIsolation { .. } => return None,
        })
    }
}

/// Active-side over passive-side motion, `(deflection + body side) / body
/// side`: the isolation ratio of one mount axis (`w^2` cancels between
/// the two accelerations). Where the body side is still (below the
/// smallest normal `|.|^2`), infinite, or 1 when the powertrain side is
/// still too: never a NaN.
pub(crate) fn isolation_ratio(
    deflection: num_complex::Complex64,
    body_side: num_complex::Complex64,
) -> num_complex::Complex64 {
    let active = deflection + body_side;
    if body_side.norm_sqr() > f64::MIN_POSITIVE {
        active / body_side
    } else if active.norm_sqr() > 0.0 {
        num_complex::Complex64::new(f64::INFINITY, 0.0)
    } else {
        num_complex::Complex64::new(1.0, 0.0)
    }
}
