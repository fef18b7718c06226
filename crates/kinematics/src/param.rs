//! Declared parameters: one entry per numeric input, with its unit, its physical range and
//! the reason for that range.
//!
//! Every front that takes a number (a file's key, a command-line option, a protocol field,
//! a Python argument) checks it through the same [`Param`], so that the fronts cannot
//! disagree about what they accept. The tables of the crates (`stewart_kinematics::param::
//! GEOMETRY`, `stewart_climb::params`, `stewart_suspension::params`) are the declarations;
//! docs/files.md's parameter table is generated from them and tested against them.
//!
//! ```
//! use stewart_kinematics::param::Param;
//! const NOISE: Param = Param::closed("sensors.noise_sigma", "m", 0.0, 0.1, "ultrasonic rangers");
//! assert_eq!(NOISE.check(0.002), Ok(0.002));
//! let e = NOISE.check(1e300).unwrap_err();
//! assert_eq!(e.to_string(), "sensors.noise_sigma = 1e300 must be a finite number in [0, 0.1] m");
//! assert!(NOISE.check(f64::NAN).is_err());
//! ```

use crate::fmt::number;
use std::fmt;

/// One numeric parameter: its name as the files spell it, its unit and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// Dotted name as written in a file (`sensors.noise_sigma`); command-line options and
    /// protocol fields name the same parameter by this name in the table.
    pub field: &'static str,
    /// SI unit (`m`, `N/m`, `Hz`, `deg`; empty for a pure number).
    pub unit: &'static str,
    /// Smallest value.
    pub min: f64,
    /// Whether the smallest value itself is excluded (`(0, 1]`).
    pub min_open: bool,
    /// Largest value (always included).
    pub max: f64,
    /// Why the range is what it is (its source or the model's validity).
    pub why: &'static str,
}

/// A value outside its declared range.
#[derive(Debug, Clone, PartialEq)]
pub struct OutOfRange {
    /// The parameter's name.
    pub field: String,
    /// The value given.
    pub value: f64,
    /// What it must satisfy (`must be a finite number in [0, 0.1] m`).
    pub requirement: String,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} = {} {}",
            self.field,
            number(self.value),
            self.requirement
        )
    }
}

impl std::error::Error for OutOfRange {}

impl Param {
    /// A parameter in `[min, max]`.
    pub const fn closed(
        field: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
        why: &'static str,
    ) -> Param {
        Param {
            field,
            unit,
            min,
            min_open: false,
            max,
            why,
        }
    }

    /// A parameter in `(min, max]` (a length that must be positive, say).
    pub const fn above(
        field: &'static str,
        unit: &'static str,
        min: f64,
        max: f64,
        why: &'static str,
    ) -> Param {
        Param {
            field,
            unit,
            min,
            min_open: true,
            max,
            why,
        }
    }

    /// The same range under another name (an option that stands for this key).
    pub const fn named(self, field: &'static str) -> Param {
        Param { field, ..self }
    }

    /// Whether `v` is a finite number within the range.
    pub fn contains(&self, v: f64) -> bool {
        let low = if self.min_open {
            v > self.min
        } else {
            v >= self.min
        };
        v.is_finite() && low && v <= self.max
    }

    /// The range as text: `[0, 0.1] m`, `(0, 5] m`.
    pub fn range_text(&self) -> String {
        let open = if self.min_open { "(" } else { "[" };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{open}{}, {}]{unit}", number(self.min), number(self.max))
    }

    /// What a value must satisfy, as messages say it.
    pub fn requirement(&self) -> String {
        format!("must be a finite number in {}", self.range_text())
    }

    /// `v` if it is within the range, else the error naming this parameter.
    pub fn check(&self, v: f64) -> Result<f64, OutOfRange> {
        self.check_as(self.field, v)
    }

    /// As [`Param::check`], naming the value `field` (an entry of an array, `x[2]`).
    pub fn check_as(&self, field: &str, v: f64) -> Result<f64, OutOfRange> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(OutOfRange {
                field: field.to_string(),
                value: v,
                requirement: self.requirement(),
            })
        }
    }
}

/// Declares parameters: one `pub const` [`Param`] per entry and `ALL`, the list of them
/// in order (documented by the first literal), as the crates' tables do.
///
/// ```
/// mod table {
///     stewart_kinematics::declare_params! {
///         "Every parameter of this table.";
///         /// A noise level.
///         NOISE = closed("sensors.noise_sigma", "m", 0.0, 0.1, "ultrasonic rangers");
///     }
/// }
/// assert_eq!(table::ALL, &[table::NOISE]);
/// assert!(table::NOISE.check(0.2).is_err());
/// ```
#[macro_export]
macro_rules! declare_params {
    ($all:literal; $( $(#[$doc:meta])* $name:ident = $kind:ident($field:literal, $unit:literal, $lo:expr, $hi:expr, $why:literal); )*) => {
        $( $(#[$doc])* pub const $name: $crate::param::Param = $crate::param::Param::$kind($field, $unit, $lo, $hi, $why); )*
        #[doc = $all]
        pub const ALL: &[$crate::param::Param] = &[$($name),*];
    };
}

/// The declared parameters of a geometry file's `[actuators]` and of the options that
/// stand for them (`--leg-radius`, `--max-joint-angle`).
pub mod geometry {
    use super::Param;
    use crate::geometry::MAX_SIZE;

    /// `actuators.leg_radius`: the legs' radius for the leg–leg interference check.
    pub const LEG_RADIUS: Param = Param::closed(
        "actuators.leg_radius",
        "m",
        0.0,
        1.0,
        "a leg thicker than 2 m is no hexapod leg; 0 turns the interference check off",
    );
    /// `actuators.max_joint_angle_deg`: the joints' largest angle from their axis.
    pub const MAX_JOINT_ANGLE_DEG: Param = Param::closed(
        "actuators.max_joint_angle_deg",
        "deg",
        0.1,
        180.0,
        "an angle from the joint's axis",
    );
    /// `actuators.min_length`, `actuators.max_length`, and every leg length given.
    pub const LENGTH: Param = Param::above(
        "actuators.length",
        "m",
        0.0,
        MAX_SIZE,
        "the geometry's own size bound",
    );
    /// A coordinate of a pose's position, m (`--pose`, `--guess`, a batch row's guess).
    pub const POSITION: Param = Param::closed(
        "pose.position",
        "m",
        -MAX_SIZE,
        MAX_SIZE,
        "the geometry's own size bound",
    );
    /// An Euler angle of a pose, degrees.
    pub const ANGLE_DEG: Param = Param::closed(
        "pose.angle_deg",
        "deg",
        -360.0,
        360.0,
        "one turn either way",
    );

    /// The largest condition number of the leg Jacobian a pose may have (`--max-condition`,
    /// Python's `max_condition`); infinity, outside the range, turns the check off (see
    /// [`max_condition`]).
    pub const MAX_CONDITION: Param = Param::closed(
        "max_condition",
        "",
        1.0,
        1e15,
        "a condition number is at least 1; past 1e15 the Jacobian is singular in double precision",
    );

    /// Every declared parameter of this module.
    pub const ALL: &[Param] = &[
        LEG_RADIUS,
        MAX_JOINT_ANGLE_DEG,
        LENGTH,
        POSITION,
        ANGLE_DEG,
        MAX_CONDITION,
    ];

    /// A condition-number limit named `field`: within [`MAX_CONDITION`], or `+inf` for no
    /// limit.
    ///
    /// ```
    /// use stewart_kinematics::param::geometry::max_condition;
    /// assert_eq!(max_condition("--max-condition", f64::INFINITY), Ok(f64::INFINITY));
    /// assert!(max_condition("--max-condition", 0.5).is_err());
    /// assert!(max_condition("--max-condition", f64::NAN).is_err());
    /// ```
    pub fn max_condition(field: &str, v: f64) -> Result<f64, super::OutOfRange> {
        if v == f64::INFINITY {
            return Ok(v);
        }
        MAX_CONDITION.check_as(field, v).map_err(|mut e| {
            e.requirement = format!("{}, or inf for no limit", e.requirement);
            e
        })
    }
}

/// The declared parameters of a statics query (`ik --wrench`, `--mass`, `--com`,
/// `--gravity`): the load a platform carries.
pub mod statics {
    use super::Param;
    use crate::geometry::MAX_SIZE;

    /// A component of an applied wrench `fx, fy, fz` (N) or `mx, my, mz` (N·m).
    pub const WRENCH: Param = Param::closed(
        "wrench",
        "N or N·m",
        -MAX_SIZE,
        MAX_SIZE,
        "a meganewton or a meganewton-metre: beyond any hexapod's legs",
    );
    /// A payload's mass (`--mass`).
    pub const MASS: Param = Param::closed(
        "mass",
        "kg",
        0.0,
        1e6,
        "a thousand tonnes: beyond any hexapod's payload",
    );
    /// A coordinate of the payload's centre of mass in ring 2's frame (`--com`).
    pub const COM: Param = Param::closed(
        "com",
        "m",
        -MAX_SIZE,
        MAX_SIZE,
        "the geometry's own size bound",
    );
    /// A component of the gravity vector (`--gravity`).
    pub const GRAVITY: Param = Param::closed(
        "gravity",
        "m/s²",
        -100.0,
        100.0,
        "ten times the Earth's: a test rig's centrifuge at most",
    );

    /// Every declared parameter of this module.
    pub const ALL: &[Param] = &[WRENCH, MASS, COM, GRAVITY];
}

/// Conditions that a set of inertia values must meet together to be a rigid body's,
/// checked by every reader of a body (the suspension's scenario, the MJCF export).
pub mod body {
    /// Relative slack of the triangle inequality: a thin plate (`A + B = C`) passes
    /// although its moments were rounded when written.
    pub const TRIANGLE_SLACK: f64 = 1e-9;

    /// The index of a principal moment larger than the sum of the other two (`A + B ≥ C`
    /// fails for no real body: each moment is an integral of squared distances to two axes),
    /// `None` if the three form a body's.
    ///
    /// ```
    /// use stewart_kinematics::param::body::moment_over_triangle;
    /// assert_eq!(moment_over_triangle([1.0, 1.0, 2.0]), None); // a thin plate
    /// assert_eq!(moment_over_triangle([1.0, 1.0, 1e12]), Some(2));
    /// ```
    pub fn moment_over_triangle(m: [f64; 3]) -> Option<usize> {
        let sum: f64 = m.iter().sum();
        (0..3).find(|&k| sum - m[k] < m[k] * (1.0 - TRIANGLE_SLACK))
    }

    /// Whether an axially symmetric body's axial moment exceeds twice its transverse one,
    /// which no such body has (`I_t = I_a / 2 + ∫ z² dm`).
    ///
    /// ```
    /// use stewart_kinematics::param::body::axial_over_transverse;
    /// assert!(!axial_over_transverse(1.0, 2.0)); // a thin disc
    /// assert!(axial_over_transverse(1.0, 2.5));
    /// ```
    pub fn axial_over_transverse(transverse: f64, axial: f64) -> bool {
        axial > 2.0 * transverse * (1.0 + TRIANGLE_SLACK)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: Param = Param::above("a.b", "m", 0.0, 2.0, "test");

    #[test]
    fn the_edges_are_where_they_are_declared() {
        assert!(!P.contains(0.0));
        assert!(P.contains(f64::MIN_POSITIVE));
        assert!(P.contains(5e-324));
        assert!(P.contains(2.0));
        assert!(!P.contains(2.0f64.next_up()));
        assert!(!P.contains(f64::NAN));
        assert!(!P.contains(f64::INFINITY));
        assert!(!P.contains(-0.0));
        let c = Param::closed("c", "", -1.0, 1.0, "test");
        assert!(c.contains(-1.0) && c.contains(1.0) && c.contains(-0.0));
        assert!(!c.contains((-1.0f64).next_down()));
    }

    #[test]
    fn messages_print_numbers_short_and_name_the_field() {
        assert_eq!(
            P.check(1e300).unwrap_err().to_string(),
            "a.b = 1e300 must be a finite number in (0, 2] m"
        );
        assert_eq!(
            P.check_as("a.b[3]", -1.0).unwrap_err().to_string(),
            "a.b[3] = -1 must be a finite number in (0, 2] m"
        );
        assert_eq!(P.named("--x").check(3.0).unwrap_err().field, "--x");
        assert_eq!(
            Param::closed("n", "", 1.0, 1e12, "t").range_text(),
            "[1, 1e12]"
        );
    }

    #[test]
    fn every_geometry_parameter_has_a_sound_range() {
        for p in geometry::ALL {
            assert!(
                p.min.is_finite() && p.max.is_finite() && p.min < p.max,
                "{p:?}"
            );
            assert!(!p.why.is_empty());
        }
    }
}
