//! The CPR as a general [`System`]: the same 49 equations from the joint library.

use nalgebra::Vector3;

use crate::body::{Body, BodyRef};
use crate::error::MultibodyError;
use crate::joint::Joint;
use crate::marker::Marker;
use crate::system::System;

use super::model::CprModel;

impl CprModel {
    /// The robot as a [`System`] of unit bodies 0–5 (legs) and 6 (ring 2) with, in this
    /// order, per leg a universal joint (ring 1 axis `h_i`, leg axis `x'`) and a
    /// point-on-line joint (`B_i` on the leg's `z'` axis), then the six axial-distance
    /// drivers `C_i` (joints 12–17). Its `φ` and `φ_q` equal [`CprModel::phi`] and
    /// [`CprModel::phi_q`] row for row; bodies can be given masses for dynamics by
    /// building a system the same way.
    pub fn system(&self, lengths: &[f64; 6]) -> Result<System, MultibodyError> {
        let mut sys = System::new(Vector3::zeros());
        let legs: Vec<BodyRef> = (0..6).map(|_| sys.add_body(Body::unit())).collect();
        let ring = sys.add_body(Body::unit());
        let leg_axis =
            |k: usize| Marker::new(legs[k], Vector3::zeros(), Vector3::z(), Vector3::x());
        for (k, &leg) in legs.iter().enumerate() {
            let h = self.axes[k];
            let ground = Marker::new(BodyRef::Ground, self.base[k], h, any_perpendicular(&h))?;
            let cross = Marker::new(leg, Vector3::zeros(), Vector3::x(), Vector3::y())?;
            sys.add_joint(Joint::Universal {
                i: ground,
                j: cross,
            })?;
            sys.add_joint(Joint::PointOnLine {
                line: leg_axis(k)?,
                point: Marker::at(ring, self.platform[k]),
            })?;
        }
        for (k, &length) in lengths.iter().enumerate() {
            sys.add_joint(Joint::AxialDistance {
                line: leg_axis(k)?,
                point: Marker::at(ring, self.platform[k]),
                distance: length,
            })?;
        }
        Ok(sys)
    }
}

fn any_perpendicular(h: &Vector3<f64>) -> Vector3<f64> {
    let trial = if h.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    h.cross(&trial)
}
