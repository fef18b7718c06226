//! Joints as sets of constraint equations built from the primitives.

use crate::body::{BodyRef, BodyState};
use crate::marker::Marker;
use crate::primitives::{coincidence, dot1, dot2, Attached, ScalarEquation};

/// Largest number of equations a joint contributes.
pub const MAX_JOINT_EQUATIONS: usize = 5;

/// A kinematic joint between the bodies of two markers, as constraint equations
/// (`P` a marker point, `h` its axis, `f` its reference direction, `g = h × f`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Joint {
    /// Spherical joint (3 equations): `P_j − P_i = 0`.
    Spherical {
        /// Marker on the first body.
        i: Marker,
        /// Marker on the second body.
        j: Marker,
    },
    /// Universal joint (4): `P_j − P_i = 0` and the cross axes perpendicular,
    /// `h_i · h_j = 0` (the first axis `h_i` fixed in body i, the second `h_j` in body j).
    Universal {
        /// Marker on the first body; its axis is the first cross axis.
        i: Marker,
        /// Marker on the second body; its axis is the second cross axis.
        j: Marker,
    },
    /// Translational (prismatic) joint (5): axes parallel (`f_i·h_j = 0`, `g_i·h_j = 0`),
    /// `P_j` on the line of `P_i, h_i` (`f_i·d = 0`, `g_i·d = 0`, `d = P_j − P_i`) and no
    /// relative rotation about the axis (`g_i·f_j = 0`, i.e. `f_j ∥ f_i` when assembled).
    Translational {
        /// Marker on the first body (the guide).
        i: Marker,
        /// Marker on the second body (the slider).
        j: Marker,
    },
    /// Point on a line (2): `P_j` lies on the line through `P_i` along `h_i`:
    /// `f_i·d = 0`, `g_i·d = 0`.
    PointOnLine {
        /// Marker defining the line (point and axis).
        line: Marker,
        /// Marker whose point must lie on the line.
        point: Marker,
    },
    /// Axial-distance driver (1): the position of `P_j` along the axis `h_i` from `P_i`
    /// equals `distance`: `h_i·d − distance = 0` (the actuator length `C_i` of seed
    /// eq. (4), `φ^D`).
    AxialDistance {
        /// Marker defining the axis.
        line: Marker,
        /// Marker whose axial position is driven.
        point: Marker,
        /// The prescribed axial distance (m).
        distance: f64,
    },
    /// Perpendicular axes (1): `h_i · h_j = 0`.
    Perpendicular {
        /// Marker on the first body.
        i: Marker,
        /// Marker on the second body.
        j: Marker,
    },
}

impl Joint {
    /// How many scalar equations the joint contributes.
    pub fn equation_count(&self) -> usize {
        match self {
            Joint::Spherical { .. } => 3,
            Joint::Universal { .. } => 4,
            Joint::Translational { .. } => 5,
            Joint::PointOnLine { .. } => 2,
            Joint::AxialDistance { .. } | Joint::Perpendicular { .. } => 1,
        }
    }

    /// The two markers (first body, second body).
    pub fn markers(&self) -> (&Marker, &Marker) {
        match self {
            Joint::Spherical { i, j }
            | Joint::Universal { i, j }
            | Joint::Translational { i, j }
            | Joint::Perpendicular { i, j } => (i, j),
            Joint::PointOnLine { line, point } | Joint::AxialDistance { line, point, .. } => {
                (line, point)
            }
        }
    }

    /// The joint's equations at the given states of its two bodies (`None` for the
    /// ground); the first [`Joint::equation_count`] entries are meaningful.
    pub(crate) fn equations(
        &self,
        si: Option<&BodyState>,
        sj: Option<&BodyState>,
    ) -> [ScalarEquation; MAX_JOINT_EQUATIONS] {
        let (mi, mj) = self.markers();
        let pi = || point(mi, si);
        let pj = || point(mj, sj);
        let hi = || direction(&mi.axis, si);
        let fi = || direction(&mi.reference, si);
        let gi = || direction(&mi.binormal(), si);
        let hj = || direction(&mj.axis, sj);
        let fj = || direction(&mj.reference, sj);
        let mut out = [EMPTY; MAX_JOINT_EQUATIONS];
        match self {
            Joint::Spherical { .. } => split(&mut out, &pi(), &pj()),
            Joint::Universal { .. } => {
                split(&mut out, &pi(), &pj());
                out[3] = dot1(&hi(), &hj(), 0.0);
            }
            Joint::Translational { .. } => {
                let (p_i, p_j, f_i, g_i, h_j) = (pi(), pj(), fi(), gi(), hj());
                out[0] = dot1(&f_i, &h_j, 0.0);
                out[1] = dot1(&g_i, &h_j, 0.0);
                out[2] = dot2(&f_i, &p_i, &p_j, 0.0);
                out[3] = dot2(&g_i, &p_i, &p_j, 0.0);
                out[4] = dot1(&g_i, &fj(), 0.0);
            }
            Joint::PointOnLine { .. } => {
                let (p_i, p_j) = (pi(), pj());
                out[0] = dot2(&fi(), &p_i, &p_j, 0.0);
                out[1] = dot2(&gi(), &p_i, &p_j, 0.0);
            }
            Joint::AxialDistance { distance, .. } => {
                out[0] = dot2(&hi(), &pi(), &pj(), *distance);
            }
            Joint::Perpendicular { .. } => out[0] = dot1(&hi(), &hj(), 0.0),
        }
        out
    }

    /// The bodies joined: (first, second).
    pub fn bodies(&self) -> (BodyRef, BodyRef) {
        let (a, b) = self.markers();
        (a.body, b.body)
    }
}

const EMPTY: ScalarEquation = ScalarEquation {
    phi: 0.0,
    jac_i: crate::primitives::Row7::from_array_storage(nalgebra::ArrayStorage([[0.0]; 7])),
    jac_j: crate::primitives::Row7::from_array_storage(nalgebra::ArrayStorage([[0.0]; 7])),
    gamma: 0.0,
};

fn point(m: &Marker, s: Option<&BodyState>) -> Attached {
    match s {
        None => Attached::ground(m.point),
        Some(state) => Attached::point(state, &m.point),
    }
}

fn direction(v: &nalgebra::Vector3<f64>, s: Option<&BodyState>) -> Attached {
    match s {
        None => Attached::ground(*v),
        Some(state) => Attached::direction(state, v),
    }
}

/// Writes the three rows of a point coincidence into `out[0..3]`.
fn split(out: &mut [ScalarEquation; MAX_JOINT_EQUATIONS], p_i: &Attached, p_j: &Attached) {
    let c = coincidence(p_i, p_j);
    for (k, eq) in out.iter_mut().take(3).enumerate() {
        *eq = ScalarEquation {
            phi: c.phi[k],
            jac_i: c.jac_i.row(k).into_owned(),
            jac_j: c.jac_j.row(k).into_owned(),
            gamma: c.gamma[k],
        };
    }
}
