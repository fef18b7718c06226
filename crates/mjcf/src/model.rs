//! The mechanism to export: joints, masses, gravity and how ring 1 is held.

use nalgebra::{Isometry3, Matrix3, Rotation3, Vector3};
use stewart_kinematics::{leg_vectors, Geometry};

use crate::error::{finite, MjcfError};
use crate::inertia::MassModel;
use crate::springs::BaseSprings;

/// How ring 1 is held.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// Ring 1 is the fixed ground.
    Fixed,
    /// Ring 1 is a free body hung from springs.
    Springs(Box<BaseSprings>),
}

/// A 6-UPS platform as a multibody mechanism: ring 1, ring 2 (free), and per leg a
/// cylinder on a universal joint at `a_i` and a rod sliding in it, ending in a spherical
/// joint at `b_i`. Everything is expressed in the model frame: ring 1's frame at its
/// design position.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    geometry: Geometry,
    masses: MassModel,
    gravity: Vector3<f64>,
    base: Base,
}

/// Standard gravity along −z of the model frame, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

impl Model {
    /// A validated model; errors name the offending field.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use stewart_mjcf::{Base, MassModel, Model};
    /// let g = stewart_kinematics::builtin_cpr();
    /// let m = Model::new(g.clone(), MassModel::default_for(&g), Vector3::new(0.0, 0.0, -9.81),
    ///     Base::Fixed).unwrap();
    /// assert_eq!(m.home_legs().len(), 6);
    /// ```
    pub fn new(
        geometry: Geometry,
        masses: MassModel,
        gravity: Vector3<f64>,
        base: Base,
    ) -> Result<Model, MjcfError> {
        masses.validate()?;
        finite("gravity", gravity.as_slice())?;
        if let Base::Springs(s) = &base {
            s.validate()?;
        }
        Ok(Model {
            geometry,
            masses,
            gravity,
            base,
        })
    }

    /// A geometry with the default masses ([`MassModel::default_for`]), standard gravity
    /// along −z and a fixed base.
    pub fn with_defaults(geometry: Geometry) -> Model {
        let masses = MassModel::default_for(&geometry);
        Model {
            geometry,
            masses,
            gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
            base: Base::Fixed,
        }
    }

    /// The same model with ring 1 held differently.
    pub fn with_base(&self, base: Base) -> Result<Model, MjcfError> {
        Model::new(
            self.geometry.clone(),
            self.masses.clone(),
            self.gravity,
            base,
        )
    }

    /// The same model on the default springs ([`BaseSprings::default_for`]).
    pub fn on_default_springs(&self) -> Result<Model, MjcfError> {
        let springs =
            BaseSprings::default_for(&self.geometry, self.masses.total_mass(), &self.gravity)?;
        self.with_base(Base::Springs(Box::new(springs)))
    }

    /// The joint layout.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The mass properties.
    pub fn masses(&self) -> &MassModel {
        &self.masses
    }

    /// Gravity in the model frame, m/s².
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// How ring 1 is held.
    pub fn base(&self) -> &Base {
        &self.base
    }

    /// Ring 2's design pose: the geometry's home pose (legs mid-stroke).
    pub fn home_pose(&self) -> Isometry3<f64> {
        self.geometry.home_pose()
    }

    /// Each leg's frame at the home pose, in the ring-1 frame.
    pub fn home_legs(&self) -> [LegFrame; 6] {
        let r = leg_vectors(&self.geometry, &self.home_pose());
        std::array::from_fn(|i| LegFrame::along(&r[i]))
    }
}

/// A leg's cylinder frame at the home pose: origin at the universal joint `a_i`, z along
/// the leg, x the universal joint's first axis (fixed in ring 1), y its second axis
/// (fixed in the cylinder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegFrame {
    /// Orientation of the frame in ring 1's frame (columns x, y, z).
    pub rotation: Rotation3<f64>,
    /// Leg length at the home pose, m.
    pub length: f64,
}

impl LegFrame {
    /// The frame of a leg vector `r_AB`: z along it, x horizontal in ring 1
    /// (`ẑ × z`, or ring 1's x when the leg is vertical), y completing the triad.
    pub fn along(r_ab: &Vector3<f64>) -> LegFrame {
        let length = r_ab.norm();
        let z = r_ab / length;
        let across = Vector3::z().cross(&z);
        let x = if across.norm() > 1e-9 {
            across.normalize()
        } else {
            (Vector3::x() - z * z.x).normalize()
        };
        let y = z.cross(&x);
        LegFrame {
            rotation: Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
            length,
        }
    }

    /// The universal joint's angles `(θ₁, θ₂)` that turn the home frame to point along the
    /// unit direction `w` given in the home frame: `Rx(θ₁) Ry(θ₂) ẑ = w`, with
    /// `|θ₂| ≤ 90°` (the branch reached continuously from the home pose).
    pub fn angles_towards(w: &Vector3<f64>) -> (f64, f64) {
        let theta2 = w.x.clamp(-1.0, 1.0).asin();
        let theta1 = (-w.y).atan2(w.z);
        (theta1, theta2)
    }
}
