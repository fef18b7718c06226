//! Helpers shared by the integration tests.

pub mod xml;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use xml::Element;

/// An element's `pos` attribute (MJCF's default: the origin).
pub fn pos(e: &Element) -> Vector3<f64> {
    e.attr("pos")
        .map(|_| {
            let v = e.numbers("pos");
            Vector3::new(v[0], v[1], v[2])
        })
        .unwrap_or_default()
}

/// An element's `quat` attribute, `w x y z` (MJCF's default: the identity).
pub fn quat(e: &Element) -> UnitQuaternion<f64> {
    match e.attr("quat") {
        None => UnitQuaternion::identity(),
        Some(_) => {
            let q = e.numbers("quat");
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
        }
    }
}
