//! Markers: a point and an orthonormal pair of directions fixed in a body, where joints
//! attach.

use nalgebra::Vector3;

use crate::body::BodyRef;
use crate::error::{check_all_finite, MultibodyError};

/// A joint attachment fixed in a body: a point `s'`, a unit `axis` and a unit `reference`
/// direction perpendicular to it, all in the body frame (the global frame for
/// [`BodyRef::Ground`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    /// The body the marker is fixed in.
    pub body: BodyRef,
    /// The point, body frame.
    pub point: Vector3<f64>,
    /// Unit axis, body frame.
    pub axis: Vector3<f64>,
    /// Unit reference direction perpendicular to `axis`, body frame.
    pub reference: Vector3<f64>,
}

impl Marker {
    /// A marker with the given `axis` and `reference` direction. The axis is normalized
    /// and the reference is made perpendicular to it (Gram–Schmidt) and normalized; fails
    /// on non-finite input, a zero axis or a reference parallel to the axis.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use stewart_multibody::{BodyRef, Marker};
    /// let m = Marker::new(BodyRef::Ground, Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0),
    ///     Vector3::new(1.0, 0.0, 1.0)).unwrap();
    /// assert_eq!(m.reference, Vector3::x());
    /// ```
    pub fn new(
        body: BodyRef,
        point: Vector3<f64>,
        axis: Vector3<f64>,
        reference: Vector3<f64>,
    ) -> Result<Self, MultibodyError> {
        check_all_finite("marker.point", point.as_slice())?;
        check_all_finite("marker.axis", axis.as_slice())?;
        check_all_finite("marker.reference", reference.as_slice())?;
        let n = axis.norm();
        if n < 1e-12 {
            return Err(MultibodyError::Degenerate {
                field: "marker.axis".to_string(),
                reason: "zero vector",
            });
        }
        let axis = axis / n;
        let perp = reference - axis * axis.dot(&reference);
        let m = perp.norm();
        if m < 1e-9 * reference.norm().max(1e-300) || m < 1e-12 {
            return Err(MultibodyError::Degenerate {
                field: "marker.reference".to_string(),
                reason: "zero or parallel to the axis",
            });
        }
        Ok(Self {
            body,
            point,
            axis,
            reference: perp / m,
        })
    }

    /// A marker at `point` with the body's own axes: `axis = z`, `reference = x`.
    pub fn at(body: BodyRef, point: Vector3<f64>) -> Self {
        Self {
            body,
            point,
            axis: Vector3::z(),
            reference: Vector3::x(),
        }
    }

    /// The third direction `axis × reference`, completing a right-handed triad.
    pub fn binormal(&self) -> Vector3<f64> {
        self.axis.cross(&self.reference)
    }
}
