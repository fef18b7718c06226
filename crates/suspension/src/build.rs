//! From a scenario to a model: the legs from the Stewart geometry, the cables cut so that
//! the car hangs at its design position in still air, the damping set from the modes.
//!
//! Cable design. At the design position the whole assembly (car, locked legs at their
//! nominal lengths, platform) must be in equilibrium under gravity and the cables. With
//! the stabilizing cables' pretensions given, the suspension tensions `T` solve the six
//! equations `A T = b` (force and moment about the car's centre of mass); the minimum-norm
//! solution `T = Aᵀ(AAᵀ)⁻¹b` is taken, which for a symmetric layout gives equal tensions.
//! Each cable's stiffness is Ernst's equivalent `EA_eff` at its tension
//! ([`crate::cable::ernst_stiffness`]) and its unstretched length `L_u = L / (1 + T/EA_eff)`.

use crate::body::{BodyState, Inertia};
use crate::cable::{ernst_stiffness, Cable, CableKind};
use crate::config::Scenario;
use crate::error::SuspensionError;
use crate::leg::{Leg, LegBodies};
use crate::modal::{modes, Modes};
use crate::model::{EndStops, Model};
use crate::statics::{equilibrium, Equilibrium, Hold};
use crate::wind::Drag;
use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use stewart_kinematics::leg_lengths;

/// A built scenario: the model and its reference configuration.
#[derive(Clone, Debug)]
pub struct System {
    /// The mechanics.
    pub model: Model,
    /// The scenario it was built from.
    pub scenario: Scenario,
    /// Still-air equilibrium with the legs locked at their nominal lengths (the design
    /// position of the car).
    pub design: Equilibrium,
    /// Nominal actuator lengths (the Stewart platform's home pose), m.
    pub nominal_lengths: [f64; 6],
    /// Where the receivers must stay: ring 2's global pose at the design equilibrium.
    pub target: Isometry3<f64>,
    /// Modes of the locked system at the design equilibrium.
    pub modes: Modes,
    /// Cable tensions at the design position, N.
    pub design_tensions: Vec<f64>,
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)` from degrees.
pub fn rotation_rpy_deg(rpy: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(
        rpy[0].to_radians(),
        rpy[1].to_radians(),
        rpy[2].to_radians(),
    )
}

/// Builds the model of a scenario.
pub fn build(scn: &Scenario) -> Result<System, SuspensionError> {
    scn.validate()?;
    let g = scn.environment.gravity;
    let mount = Isometry3::from_parts(
        Translation3::from(Vector3::from(scn.mount.position)),
        rotation_rpy_deg(scn.mount.rpy_deg),
    );
    let ring2 = Isometry3::translation(
        -scn.platform.com[0],
        -scn.platform.com[1],
        -scn.platform.com[2],
    );
    let geometry = scn.geometry.clone();
    let home = geometry.home_pose();
    let nominal_lengths = leg_lengths(&geometry, &home);
    let legs = Model::legs_from_geometry(&geometry, &mount, &ring2, &home);
    let l = &scn.legs;
    let leg_bodies = (!l.massless).then(|| LegBodies {
        cylinder: Inertia::new(
            l.cylinder_mass,
            [
                l.cylinder_inertia[0],
                l.cylinder_inertia[0],
                l.cylinder_inertia[1],
            ],
        ),
        cylinder_com: l.cylinder_com,
        rod: Inertia::new(
            l.rod_mass,
            [l.rod_inertia[0], l.rod_inertia[0], l.rod_inertia[1]],
        ),
        rod_com: l.rod_com,
    });
    let rho = scn.environment.air_density;
    let end_stops = geometry.limits().map(|lim| EndStops {
        min: lim.min,
        max: lim.max,
        stiffness: scn.actuator.end_stop_stiffness,
    });
    let mut model = Model {
        gravity: Vector3::new(0.0, 0.0, -g),
        car: Inertia::new(scn.car.mass, scn.car.inertia),
        platform: Inertia::new(scn.platform.mass, scn.platform.inertia),
        legs,
        leg_bodies,
        cables: Vec::new(),
        car_drag: Drag {
            area: Vector3::from(scn.car.drag_area),
            center: Vector3::from(scn.car.center_of_pressure),
            density: rho,
        },
        platform_drag: Drag {
            area: Vector3::from(scn.platform.drag_area),
            center: Vector3::from(scn.platform.center_of_pressure),
            density: rho,
        },
        geometry,
        mount,
        ring2,
        end_stops,
    };
    let car_pose = Isometry3::translation(
        scn.car.position[0],
        scn.car.position[1],
        scn.car.position[2],
    );
    let plat_pose = model.platform_pose_from_relative(&car_pose, &home);
    let tensions = design_tensions(&model, scn, &car_pose, &plat_pose)?;
    model.cables = cut_cables(scn, &car_pose, &tensions, g);
    let hold = Hold::Locked(nominal_lengths);
    let design = equilibrium(&model, &car_pose, &plat_pose, &hold, &Vector3::zeros())?;
    let undamped = modes(&model, &design.car, &design.platform, &Vector3::zeros())?;
    let beta = 2.0 * scn.environment.cable_damping_ratio
        / (2.0 * std::f64::consts::PI * undamped.frequencies[0]);
    for c in &mut model.cables {
        c.damping = beta * c.stiffness;
    }
    let modes = modes(&model, &design.car, &design.platform, &Vector3::zeros())?;
    let target = model.ring2_pose(&design.platform);
    Ok(System {
        model,
        scenario: scn.clone(),
        design,
        nominal_lengths,
        target,
        modes,
        design_tensions: tensions,
    })
}

/// Gravity force and moment (about the car's centre of mass) of the rigid assembly.
fn gravity_wrench(
    model: &Model,
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>), SuspensionError> {
    let g = model.gravity;
    let rc = car.translation.vector;
    let force = g * model.total_mass();
    let mut moment = Vector3::zeros();
    let mut add = |m: f64, r: Vector3<f64>| moment += (r - rc).cross(&(g * m));
    add(model.car.mass, rc);
    add(model.platform.mass, plat.translation.vector);
    if let Some(b) = &model.leg_bodies {
        let (cs, ps) = (
            BodyState::at_rest(car).snapshot(),
            BodyState::at_rest(plat).snapshot(),
        );
        for leg in &model.legs {
            let pl = leg.place(&cs, &ps).ok_or_else(|| SuspensionError::Layout {
                field: "robot".into(),
                why: "a leg is degenerate at the home pose".into(),
            })?;
            let (cyl, rod) = Leg::body_positions(&pl, b);
            add(b.cylinder.mass, cyl.r);
            add(b.rod.mass, rod.r);
        }
    }
    Ok((force, moment))
}

/// Tensions of all cables at the design position (see the module docs).
fn design_tensions(
    model: &Model,
    scn: &Scenario,
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
) -> Result<Vec<f64>, SuspensionError> {
    let (fg, mg) = gravity_wrench(model, car, plat)?;
    let rc = car.translation.vector;
    let column = |i: usize| -> [f64; 6] {
        let c = &scn.cables[i];
        let p = car * nalgebra::Point3::from(Vector3::from(c.attachment));
        let e = (Vector3::from(c.anchor) - p.coords).normalize();
        let m = (p.coords - rc).cross(&e);
        [e.x, e.y, e.z, m.x, m.y, m.z]
    };
    let mut b = DVector::from_vec(vec![-fg.x, -fg.y, -fg.z, -mg.x, -mg.y, -mg.z]);
    let susp: Vec<usize> = (0..scn.cables.len())
        .filter(|&i| scn.cables[i].kind == CableKind::Suspension)
        .collect();
    let mut tensions = vec![0.0; scn.cables.len()];
    for (i, c) in scn.cables.iter().enumerate() {
        if let Some(t) = c.pretension {
            let col = column(i);
            for k in 0..6 {
                b[k] -= t * col[k];
            }
            tensions[i] = t;
        }
    }
    let a = DMatrix::from_fn(6, susp.len(), |k, j| column(susp[j])[k]);
    let aat = &a * a.transpose();
    let y = aat.lu().solve(&b).ok_or_else(|| SuspensionError::Layout {
        field: "cables".into(),
        why: "the suspension cables cannot balance every force and moment (their directions are not independent)".into(),
    })?;
    let t = a.transpose() * y;
    for (j, &i) in susp.iter().enumerate() {
        if t[j].is_nan() || t[j] <= 0.0 {
            return Err(SuspensionError::Layout {
                field: format!("cables[{i}]"),
                why: format!(
                    "would need a tension of {:.1} N to hold the car; a cable can only pull",
                    t[j]
                ),
            });
        }
        tensions[i] = t[j];
    }
    Ok(tensions)
}

/// The cables cut to carry `tensions` at the design position.
fn cut_cables(scn: &Scenario, car: &Isometry3<f64>, tensions: &[f64], g: f64) -> Vec<Cable> {
    scn.cables
        .iter()
        .zip(tensions)
        .map(|(c, &t)| {
            let attachment = Vector3::from(c.attachment);
            let anchor = Vector3::from(c.anchor);
            let chord = anchor - (car * nalgebra::Point3::from(attachment)).coords;
            let length = chord.norm();
            let span = (chord.x * chord.x + chord.y * chord.y).sqrt();
            let ea = ernst_stiffness(c.ea, c.mass_per_length, g, span, t);
            let unstretched = length / (1.0 + t / ea);
            Cable {
                kind: c.kind,
                anchor,
                attachment,
                unstretched,
                stiffness: ea / unstretched,
                damping: 0.0,
            }
        })
        .collect()
}
