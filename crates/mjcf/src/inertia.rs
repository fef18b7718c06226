//! Mass properties of the bodies: the rings, and the cylinder and rod of each leg.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use stewart_kinematics::{leg_lengths, Geometry};

use crate::error::{finite, positive, MjcfError};

/// Mass, centre of mass and inertia tensor of a rigid body, in the body's own frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigidInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes, kg·m² (symmetric, positive
    /// definite, its principal moments obeying the triangle inequality `A + B ≥ C`).
    pub inertia: Matrix3<f64>,
}

impl RigidInertia {
    /// Checks the properties; `field` prefixes the names in the error (`platform` gives
    /// `platform.mass`, `platform.inertia`, `platform.com`).
    pub fn validate(&self, field: &str) -> Result<(), MjcfError> {
        mass(&format!("{field}.mass"), self.mass)?;
        finite(&format!("{field}.com"), self.com.as_slice())?;
        finite(&format!("{field}.inertia"), self.inertia.as_slice())?;
        let scale = self.inertia.abs().max();
        if (self.inertia - self.inertia.transpose()).abs().max() > 1e-12 * scale {
            return Err(MjcfError::Invalid {
                field: format!("{field}.inertia"),
                value: self.inertia[(0, 1)],
                why: "must be a symmetric tensor".to_string(),
            });
        }
        let moments = self.inertia.symmetric_eigenvalues();
        principal_moments(
            &format!("{field}.inertia"),
            [moments[0], moments[1], moments[2]],
        )
    }

    /// A uniform thick-walled tube of mean radius `radius`, radial wall `width` and
    /// height `height`, centred at `center` with its axis along the body's z axis:
    /// `I_z = m (r_i² + r_o²) / 2`, `I_x = I_y = m (3 (r_i² + r_o²) + h²) / 12`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use stewart_mjcf::RigidInertia;
    /// let ring = RigidInertia::tube(10.0, 0.5, 0.04, 0.04, Vector3::zeros());
    /// let (ri, ro) = (0.48_f64, 0.52_f64);
    /// assert!((ring.inertia[(2, 2)] - 5.0 * (ri * ri + ro * ro)).abs() < 1e-14);
    /// assert!(ring.validate("ring").is_ok());
    /// ```
    pub fn tube(
        mass: f64,
        radius: f64,
        width: f64,
        height: f64,
        center: Vector3<f64>,
    ) -> RigidInertia {
        let (ri, ro) = (radius - 0.5 * width, radius + 0.5 * width);
        let s = ri * ri + ro * ro;
        let axial = mass * s / 2.0;
        let transverse = mass * (3.0 * s + height * height) / 12.0;
        RigidInertia {
            mass,
            com: center,
            inertia: Matrix3::from_diagonal(&Vector3::new(transverse, transverse, axial)),
        }
    }
}

/// Smallest mass of a body MuJoCo is given, kg. MuJoCo's compiler takes masses and
/// principal moments below `mjMINVAL` (1e-15) as zero and refuses the body ("inertia
/// must have positive eigenvalues"); these floors keep every exported body well clear.
pub const MIN_MASS: f64 = 1e-9;
/// Smallest principal moment of inertia of a body MuJoCo is given, kg·m² (see
/// [`MIN_MASS`]).
pub const MIN_MOMENT: f64 = 1e-12;

/// `mass >= MIN_MASS` (and finite), naming `field`.
fn mass(field: &str, m: f64) -> Result<(), MjcfError> {
    positive(field, m)?;
    if m < MIN_MASS {
        return Err(MjcfError::Invalid {
            field: field.to_string(),
            value: m,
            why: format!("is below {MIN_MASS:e} kg, less than MuJoCo can take"),
        });
    }
    Ok(())
}

/// Checks three principal moments: at least [`MIN_MOMENT`] and `A + B ≥ C` for every
/// ordering (what a physical body has, and what MuJoCo's compiler demands).
fn principal_moments(field: &str, m: [f64; 3]) -> Result<(), MjcfError> {
    for (k, &v) in m.iter().enumerate() {
        if !(v.is_finite() && v > 0.0) {
            return Err(MjcfError::Invalid {
                field: field.to_string(),
                value: v,
                why: format!(
                    "has principal moment {k} = {}: must be > 0",
                    stewart_kinematics::fmt::number(v)
                ),
            });
        }
        if v < MIN_MOMENT {
            return Err(MjcfError::Invalid {
                field: field.to_string(),
                value: v,
                why: format!(
                    "has principal moment {k} below {MIN_MOMENT:e} kg·m², less than MuJoCo can take"
                ),
            });
        }
    }
    match stewart_kinematics::param::body::moment_over_triangle(m) {
        Some(k) => Err(MjcfError::Invalid {
            field: field.to_string(),
            value: m[k],
            why: "is a principal moment larger than the sum of the other two".to_string(),
        }),
        None => Ok(()),
    }
}

/// One of the two bodies of a leg (the cylinder at the universal joint, or the rod at the
/// spherical joint): axially symmetric about the leg's axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LegBody {
    /// Mass, kg.
    pub mass: f64,
    /// Distance of the centre of mass from the body's joint along the leg, m (the
    /// cylinder's from the universal joint towards the platform, the rod's from the
    /// spherical joint towards the base).
    pub com_distance: f64,
    /// Moment of inertia about any axis through the centre of mass across the leg, kg·m².
    pub transverse: f64,
    /// Moment of inertia about the leg axis, kg·m².
    pub axial: f64,
}

impl LegBody {
    /// A uniform solid cylinder of `radius` and `length` starting at the body's joint:
    /// `I_transverse = m (3 r² + ℓ²) / 12`, `I_axial = m r² / 2`, centre of mass at `ℓ / 2`.
    ///
    /// ```
    /// let rod = stewart_mjcf::LegBody::solid_cylinder(2.0, 0.01, 0.3);
    /// assert!((rod.transverse - 2.0 * (3e-4 + 0.09) / 12.0).abs() < 1e-15);
    /// assert_eq!(rod.com_distance, 0.15);
    /// ```
    pub fn solid_cylinder(mass: f64, radius: f64, length: f64) -> LegBody {
        LegBody {
            mass,
            com_distance: 0.5 * length,
            transverse: mass * (3.0 * radius * radius + length * length) / 12.0,
            axial: mass * radius * radius / 2.0,
        }
    }

    /// The inertia tensor in the leg's frame (z along the leg).
    pub fn inertia(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(self.transverse, self.transverse, self.axial))
    }

    /// Checks the properties; `field` names them (`legs.cylinder` gives
    /// `legs.cylinder_mass`, ...).
    pub fn validate(&self, field: &str) -> Result<(), MjcfError> {
        mass(&format!("{field}_mass"), self.mass)?;
        finite(&format!("{field}_com"), &[self.com_distance])?;
        principal_moments(
            &format!("{field}_inertia"),
            [self.transverse, self.transverse, self.axial],
        )
    }
}

/// Mass properties of the whole mechanism.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MassModel {
    /// Ring 2 with whatever it carries, in the ring-2 frame.
    pub platform: RigidInertia,
    /// Ring 1 with whatever it is bolted to, in the ring-1 frame (it moves only when the
    /// base is held by springs).
    pub base: RigidInertia,
    /// Each leg's cylinder (at the universal joint).
    pub cylinder: LegBody,
    /// Each leg's rod (at the spherical joint).
    pub rod: LegBody,
}

/// Density of the default rings and cylinders (aluminium), kg/m³.
pub const ALUMINIUM_DENSITY: f64 = 2700.0;
/// Density of the default rods (steel), kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;
/// Default ring cross-section (radial width and height) as a fraction of the ring radius.
pub const RING_SECTION: f64 = 0.08;
/// Default cylinder and rod lengths as a fraction of the closed actuator length.
pub const LEG_PART_LENGTH: f64 = 0.6;
/// Default cylinder radius as a fraction of the closed actuator length.
pub const CYLINDER_RADIUS: f64 = 0.06;
/// Default rod radius as a fraction of the closed actuator length.
pub const ROD_RADIUS: f64 = 0.03;
/// Closed actuator length of a geometry without limits, as a fraction of the mean leg
/// length at the home pose.
pub const CLOSED_LENGTH_WITHOUT_LIMITS: f64 = 0.75;

impl MassModel {
    /// The documented default set for a bare geometry, scaled to it:
    ///
    /// * each ring: a uniform aluminium tube through its joints (radius the mean distance
    ///   of the joints from their centroid `r`, wall and height `0.08 r` each), centred on
    ///   the centroid, axis along the ring's z;
    /// * each leg, with `L_c` the closed actuator length (the minimum length, or 0.75 of
    ///   the mean home length without limits): an aluminium cylinder of length `0.6 L_c`
    ///   and radius `0.06 L_c` from the universal joint, and a steel rod of length
    ///   `0.6 L_c` and radius `0.03 L_c` ending at the spherical joint, both uniform solid
    ///   cylinders.
    ///
    /// For the built-in robot (`r = 0.5 m`, `L_c = 0.45 m`) that is 13.6 kg per ring,
    /// 1.67 kg per cylinder and 1.21 kg per rod.
    ///
    /// ```
    /// let m = stewart_mjcf::MassModel::default_for(&stewart_kinematics::builtin_cpr());
    /// assert!((m.platform.mass - 13.57).abs() < 0.01);
    /// assert!(m.validate().is_ok());
    /// ```
    pub fn default_for(g: &Geometry) -> MassModel {
        let ring = |points: &[Vector3<f64>; 6]| {
            let centroid = points.iter().sum::<Vector3<f64>>() / 6.0;
            let r = points.iter().map(|p| (p - centroid).norm()).sum::<f64>() / 6.0;
            let section = RING_SECTION * r;
            let mass = ALUMINIUM_DENSITY * 2.0 * std::f64::consts::PI * r * section * section;
            RigidInertia::tube(mass, r, section, section, centroid)
        };
        let closed = match g.limits() {
            Some(l) => l.min,
            None => {
                let l = leg_lengths(g, &g.home_pose());
                CLOSED_LENGTH_WITHOUT_LIMITS * l.iter().sum::<f64>() / 6.0
            }
        };
        let solid = |density: f64, radius: f64| {
            let (r, len) = (radius * closed, LEG_PART_LENGTH * closed);
            LegBody::solid_cylinder(density * std::f64::consts::PI * r * r * len, r, len)
        };
        MassModel {
            platform: ring(g.platform()),
            base: ring(g.base()),
            cylinder: solid(ALUMINIUM_DENSITY, CYLINDER_RADIUS),
            rod: solid(STEEL_DENSITY, ROD_RADIUS),
        }
    }

    /// Checks every body, naming the offending field.
    pub fn validate(&self) -> Result<(), MjcfError> {
        self.platform.validate("platform")?;
        self.base.validate("base")?;
        self.cylinder.validate("legs.cylinder")?;
        self.rod.validate("legs.rod")
    }

    /// Mass of the parts that move on a fixed base: ring 2 and the six legs, kg.
    pub fn moving_mass(&self) -> f64 {
        self.platform.mass + 6.0 * (self.cylinder.mass + self.rod.mass)
    }

    /// Mass of the whole mechanism, ring 1 included, kg.
    pub fn total_mass(&self) -> f64 {
        self.moving_mass() + self.base.mass
    }
}
