//! The MJCF text of a [`Model`].
//!
//! Tree: ring 1 (welded to the world, or on a free joint when held by springs) carries
//! per leg a cylinder body on two hinges (the universal joint at `a_i`: first axis fixed
//! in ring 1, second in the cylinder) with a rod child body on a slide joint along the leg;
//! ring 2 is a free body. The loops are closed by `equality connect` constraints from the
//! rod tip to ring 2's spherical-joint point `b_i`. The slide's `ref` is the home length,
//! so its position is the leg length `C_i` of seed eq. (3). Masses and inertias are given
//! explicitly (`inertiafromgeom="false"`); geoms are for display only (no contacts).

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use stewart_kinematics::param::Param;

use crate::error::MjcfError;
use crate::inertia::RigidInertia;
use crate::model::{Base, Model};
use crate::names;
use crate::xml::{nums, Xml};

/// The actuators on the slides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Actuators {
    /// Position servos: force `kp (ctrl − C) − kv Ċ`, `ctrl` the commanded length.
    Position {
        /// Stiffness, N/m.
        kp: f64,
        /// Damping, N·s/m.
        kv: f64,
    },
    /// Force actuators: `ctrl` is the leg force, N (positive extends the leg).
    Force,
}

/// Natural frequency of the default position servos, Hz.
pub const DEFAULT_SERVO_FREQUENCY_HZ: f64 = 20.0;

impl Actuators {
    /// Position servos tuned to the model: each leg carries a sixth of the moving mass
    /// `m = m_ring2 + 6 m_rod`, `kp = (2π f)² m / 6` with f = 20 Hz
    /// ([`DEFAULT_SERVO_FREQUENCY_HZ`]) and critical damping `kv = 2 √(kp m / 6)`.
    pub fn default_position(model: &Model) -> Actuators {
        let m = (model.masses().platform.mass + 6.0 * model.masses().rod.mass) / 6.0;
        let w = 2.0 * std::f64::consts::PI * DEFAULT_SERVO_FREQUENCY_HZ;
        Actuators::Position {
            kp: w * w * m,
            kv: 2.0 * w * m,
        }
    }
}

/// Options of [`to_mjcf`].
#[derive(Clone, Debug, PartialEq)]
pub struct MjcfOptions {
    /// The model's name.
    pub name: String,
    /// The slide actuators.
    pub actuators: Actuators,
    /// Integration time step, s.
    pub timestep: f64,
}

/// Default time step, s: stiff loop-closure constraints want a small one.
pub const DEFAULT_TIMESTEP: f64 = 5e-4;
/// Largest time step accepted, s (the loop closures' time constant is two steps; beyond
/// 0.01 s they no longer hold the legs to the platform).
pub const MAX_TIMESTEP: f64 = 0.01;
/// Smallest time step accepted, s (the suspension's fastest servo rate is 100 kHz).
pub const MIN_TIMESTEP: f64 = 1e-6;

/// The declared range of `timestep` (`--timestep`, Python's `timestep`).
pub const TIMESTEP: Param = Param::closed(
    "timestep",
    "s",
    MIN_TIMESTEP,
    MAX_TIMESTEP,
    "the loop closures hold the legs to the platform only with steps up to 0.01 s",
);
/// The declared range of a position servo's stiffness `kp` (`--kp`).
pub const KP: Param = Param::above(
    "kp",
    "N/m",
    0.0,
    1e12,
    "(2π f)² m / 6 stays below 1e12 N/m for a 1 kHz servo on 100 t",
);
/// The declared range of a position servo's damping `kv` (`--kv`).
pub const KV: Param = Param::closed(
    "kv",
    "N·s/m",
    0.0,
    1e10,
    "critical damping 2 √(kp m / 6) of the stiffest servo on 100 t is below 1e9 N·s/m",
);

/// Impedance of the loop-closure constraints: MuJoCo's stiffest, `d = 0.9999` everywhere
/// (`solimp = "0.9999 0.9999 0.001 0.5 2"`).
pub const EQUALITY_SOLIMP: [f64; 5] = [0.9999, 0.9999, 0.001, 0.5, 2.0];

impl MjcfOptions {
    /// Options with the default time step and the model name `stewart`.
    pub fn new(actuators: Actuators) -> MjcfOptions {
        MjcfOptions {
            name: "stewart".to_string(),
            actuators,
            timestep: DEFAULT_TIMESTEP,
        }
    }

    fn validate(&self) -> Result<(), MjcfError> {
        let declared = |p: Param, v: f64| {
            p.check(v).map(|_| ()).map_err(|e| MjcfError::Invalid {
                field: e.field,
                value: v,
                why: e.requirement,
            })
        };
        declared(TIMESTEP, self.timestep)?;
        if let Actuators::Position { kp, kv } = self.actuators {
            declared(KP, kp)?;
            declared(KV, kv)?;
        }
        Ok(())
    }
}

/// The MJCF text of `model`. The loop-closure constraints use `solref = "2Δt 1"` (the
/// shortest time constant MuJoCo accepts at time step Δt, critically damped) and
/// [`EQUALITY_SOLIMP`].
///
/// ```
/// use stewart_mjcf::{to_mjcf, Actuators, MjcfOptions, Model};
/// let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
/// let xml = to_mjcf(&model, &MjcfOptions::new(Actuators::Force)).unwrap();
/// assert!(xml.starts_with("<mujoco model=\"stewart\">"));
/// assert_eq!(xml.matches("<connect ").count(), 6);
/// ```
pub fn to_mjcf(model: &Model, options: &MjcfOptions) -> Result<String, MjcfError> {
    options.validate()?;
    let mut x = Xml::default();
    x.open("mujoco", &[("model", options.name.clone())]);
    header(&mut x, model);
    x.empty(
        "compiler",
        &[
            ("angle", "radian".into()),
            ("inertiafromgeom", "false".into()),
            ("autolimits", "true".into()),
        ],
    );
    x.open(
        "option",
        &[
            ("timestep", nums(&[options.timestep])),
            ("gravity", nums(model.gravity().as_slice())),
            ("integrator", "implicitfast".into()),
            ("solver", "Newton".into()),
            ("iterations", "100".into()),
            ("tolerance", "1e-12".into()),
        ],
    );
    x.empty("flag", &[("contact", "disable".into())]);
    x.close("option");
    x.open("default", &[]);
    x.empty(
        "geom",
        &[
            ("contype", "0".into()),
            ("conaffinity", "0".into()),
            ("group", "1".into()),
        ],
    );
    x.close("default");
    x.open("worldbody", &[]);
    if let Base::Springs(s) = model.base() {
        for (j, spring) in s.springs.iter().enumerate() {
            site(
                &mut x,
                &names::spring_anchor(j),
                &spring.anchor,
                size(model) * 0.01,
            );
        }
    }
    ring1(&mut x, model);
    ring2(&mut x, model);
    x.close("worldbody");
    equalities(&mut x, options);
    if let Base::Springs(s) = model.base() {
        x.comment("Linear springs holding ring 1: tension = stiffness (length - springlength).");
        x.open("tendon", &[]);
        for (j, spring) in s.springs.iter().enumerate() {
            x.open(
                "spatial",
                &[
                    ("name", names::spring(j)),
                    ("stiffness", nums(&[spring.stiffness])),
                    ("springlength", nums(&[spring.rest_length])),
                    ("width", nums(&[size(model) * 0.004])),
                ],
            );
            x.empty("site", &[("site", names::spring_anchor(j))]);
            x.empty("site", &[("site", names::spring_attachment(j))]);
            x.close("spatial");
        }
        x.close("tendon");
    }
    actuators(&mut x, model, options);
    x.close("mujoco");
    Ok(x.finish())
}

fn header(x: &mut Xml, model: &Model) {
    let m = model.masses();
    let base = match model.base() {
        Base::Fixed => "ring 1 fixed (welded to the world)",
        Base::Springs(_) => "ring 1 free, held by nine linear springs (tendons)",
    };
    x.comment(&format!(
        "A 6-UPS (Stewart-Gough) platform exported by stewart. SI units; the world frame is\n\
         ring 1's frame at its design position; {base}.\n\
         Masses: ring 2 {} kg, ring 1 {} kg, per leg a cylinder {} kg and a rod {} kg;\n\
         total {} kg. Slide positions are leg lengths (joint centre to joint centre).",
        m.platform.mass,
        m.base.mass,
        m.cylinder.mass,
        m.rod.mass,
        m.total_mass()
    ));
}

/// A length for the display geoms: the mean home leg length.
fn size(model: &Model) -> f64 {
    model.home_legs().iter().map(|l| l.length).sum::<f64>() / 6.0
}

fn inertial(x: &mut Xml, b: &RigidInertia) {
    let j: Matrix3<f64> = b.inertia;
    x.empty(
        "inertial",
        &[
            ("pos", nums(b.com.as_slice())),
            ("mass", nums(&[b.mass])),
            (
                "fullinertia",
                nums(&[
                    j[(0, 0)],
                    j[(1, 1)],
                    j[(2, 2)],
                    j[(0, 1)],
                    j[(0, 2)],
                    j[(1, 2)],
                ]),
            ),
        ],
    );
}

fn site(x: &mut Xml, name: &str, pos: &Vector3<f64>, radius: f64) {
    x.empty(
        "site",
        &[
            ("name", name.to_string()),
            ("pos", nums(pos.as_slice())),
            ("size", nums(&[radius])),
        ],
    );
}

/// Capsules around a ring's six joints, for display.
fn outline(x: &mut Xml, points: &[Vector3<f64>; 6], radius: f64, rgba: &str) {
    for k in 0..6 {
        let (p, q) = (points[k], points[(k + 1) % 6]);
        x.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                ("fromto", nums(&[p.x, p.y, p.z, q.x, q.y, q.z])),
                ("size", nums(&[radius])),
                ("rgba", rgba.into()),
            ],
        );
    }
}

fn quat(r: &nalgebra::Rotation3<f64>) -> String {
    let q = UnitQuaternion::from_rotation_matrix(r);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    nums(&[s * q.w, s * q.i, s * q.j, s * q.k])
}

fn ring1(x: &mut Xml, model: &Model) {
    let g = model.geometry();
    let m = model.masses();
    let l = size(model);
    x.open("body", &[("name", names::RING1.into())]);
    if let Base::Springs(_) = model.base() {
        x.empty("freejoint", &[("name", names::RING1_FREE.into())]);
    }
    inertial(x, &m.base);
    outline(x, g.base(), 0.03 * l, "0.5 0.5 0.55 1");
    for (i, a) in g.base().iter().enumerate() {
        site(x, &names::base_site(i), a, 0.02 * l);
    }
    if let Base::Springs(s) = model.base() {
        for (j, spring) in s.springs.iter().enumerate() {
            site(
                x,
                &names::spring_attachment(j),
                &spring.attachment,
                0.01 * l,
            );
        }
    }
    for (i, leg) in model.home_legs().iter().enumerate() {
        let c = m.cylinder;
        let r = m.rod;
        x.open(
            "body",
            &[
                ("name", names::cylinder(i)),
                ("pos", nums(g.base()[i].as_slice())),
                ("quat", quat(&leg.rotation)),
            ],
        );
        x.empty(
            "inertial",
            &[
                ("pos", nums(&[0.0, 0.0, c.com_distance])),
                ("mass", nums(&[c.mass])),
                ("diaginertia", nums(&[c.transverse, c.transverse, c.axial])),
            ],
        );
        for (k, axis) in [(1, "1 0 0"), (2, "0 1 0")] {
            x.empty(
                "joint",
                &[
                    ("name", names::hinge(i, k)),
                    ("type", "hinge".into()),
                    ("axis", axis.into()),
                ],
            );
        }
        x.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                ("fromto", nums(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.5 * leg.length])),
                ("size", nums(&[0.04 * l])),
                ("rgba", "0.2 0.4 0.8 1".into()),
            ],
        );
        x.open(
            "body",
            &[
                ("name", names::rod(i)),
                ("pos", nums(&[0.0, 0.0, leg.length])),
            ],
        );
        x.empty(
            "inertial",
            &[
                ("pos", nums(&[0.0, 0.0, -r.com_distance])),
                ("mass", nums(&[r.mass])),
                ("diaginertia", nums(&[r.transverse, r.transverse, r.axial])),
            ],
        );
        let mut slide = vec![
            ("name", names::slide(i)),
            ("type", "slide".into()),
            ("axis", "0 0 1".into()),
            ("ref", nums(&[leg.length])),
        ];
        if let Some(lim) = g.limits() {
            slide.push(("range", nums(&[lim.min, lim.max])));
        }
        x.empty("joint", &slide);
        x.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                (
                    "fromto",
                    nums(&[0.0, 0.0, -0.5 * leg.length, 0.0, 0.0, 0.0]),
                ),
                ("size", nums(&[0.02 * l])),
                ("rgba", "0.8 0.8 0.8 1".into()),
            ],
        );
        site(x, &names::tip_site(i), &Vector3::zeros(), 0.015 * l);
        x.close("body");
        x.close("body");
    }
    x.close("body");
}

fn ring2(x: &mut Xml, model: &Model) {
    let g = model.geometry();
    let home = model.home_pose();
    let l = size(model);
    x.open(
        "body",
        &[
            ("name", names::RING2.into()),
            ("pos", nums(home.translation.vector.as_slice())),
            ("quat", quat(&home.rotation.to_rotation_matrix())),
        ],
    );
    x.empty("freejoint", &[("name", names::RING2_FREE.into())]);
    inertial(x, &model.masses().platform);
    outline(x, g.platform(), 0.03 * l, "0.85 0.55 0.2 1");
    for (i, b) in g.platform().iter().enumerate() {
        site(x, &names::platform_site(i), b, 0.02 * l);
    }
    x.close("body");
}

fn equalities(x: &mut Xml, options: &MjcfOptions) {
    x.comment("Spherical joints: rod tip on ring 2's joint point.");
    x.open("equality", &[]);
    for i in 0..6 {
        x.empty(
            "connect",
            &[
                ("name", names::spherical(i)),
                ("site1", names::tip_site(i)),
                ("site2", names::platform_site(i)),
                ("solref", nums(&[2.0 * options.timestep, 1.0])),
                ("solimp", nums(&EQUALITY_SOLIMP)),
            ],
        );
    }
    x.close("equality");
}

fn actuators(x: &mut Xml, model: &Model, options: &MjcfOptions) {
    x.open("actuator", &[]);
    for i in 0..6 {
        match options.actuators {
            Actuators::Position { kp, kv } => {
                let mut a = vec![
                    ("name", names::actuator(i)),
                    ("joint", names::slide(i)),
                    ("kp", nums(&[kp])),
                    ("kv", nums(&[kv])),
                ];
                if let Some(lim) = model.geometry().limits() {
                    a.push(("ctrlrange", nums(&[lim.min, lim.max])));
                }
                x.empty("position", &a);
            }
            Actuators::Force => x.empty(
                "motor",
                &[
                    ("name", names::actuator(i)),
                    ("joint", names::slide(i)),
                    ("gear", "1".into()),
                ],
            ),
        }
    }
    x.close("actuator");
}
