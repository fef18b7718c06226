//! From a scenario to a model: the legs from the Stewart geometry, the cables cut so that
//! the car hangs at its design position in still air, the damping set from the modes.
//!
//! Cable design ([`crate::cable_design`]): at the design position the whole assembly (car,
//! locked legs at their nominal lengths, platform) must be in equilibrium under gravity and
//! the cables, each cable an elastic catenary carrying its own weight. With the
//! stabilizing cables' pretensions given, the suspension cables' horizontal tensions are
//! the minimum-norm Gauss–Newton solution of the six equilibrium equations (equal
//! tensions for a symmetric layout) and their unstretched lengths follow.
//!
//! Damping: every cable gets the stiffness-proportional damping `β K` of its tangent
//! stiffness. The modal damping ratio of the lowest mode is linear in `β`, so after a
//! modal analysis with the trial `β₀ = 2ζ/ω₁` the factor is rescaled by `ζ/ζ₁(β₀)`: the
//! lowest mode then has exactly the scenario's `cable_damping_ratio`.

use crate::body::{BodyState, Inertia};
use crate::cable_design::cut;
use crate::chain_coupling::{build_chains, ChainSystem};
use crate::config::{CableModel, Scenario};
use crate::error::SuspensionError;
use crate::leg::{Leg, LegBodies};
use crate::modal::{modes, Modes};
use crate::model::{EndStops, Model};
use crate::statics::{equilibrium, Equilibrium, Hold};
use crate::wind::Drag;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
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
    /// The moving cables, with `[cable_dynamics] model = "chain"`.
    pub chains: Option<ChainSystem>,
}

impl System {
    /// The lowest natural frequency of the cable model the runs use (the coupled modes'
    /// with moving cables), Hz.
    pub fn lowest_frequency(&self) -> f64 {
        self.chains
            .as_ref()
            .and_then(|c| c.modes.frequencies.first().copied())
            .unwrap_or(self.modes.frequencies[0])
    }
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
        friction: (scn.actuator.coulomb_friction_n > 0.0 || scn.actuator.viscous_friction > 0.0)
            .then_some(crate::model::Friction {
                coulomb: scn.actuator.coulomb_friction_n,
                viscous: scn.actuator.viscous_friction,
            }),
        point_loads: Vec::new(),
    };
    let car_pose = Isometry3::translation(
        scn.car.position[0],
        scn.car.position[1],
        scn.car.position[2],
    );
    let plat_pose = model.platform_pose_from_relative(&car_pose, &home);
    let (fg, mg) = gravity_wrench(&model, &car_pose, &plat_pose)?;
    let cut_cables = cut(&scn.cables, &car_pose, &fg, &mg, g)?;
    let tensions = cut_cables.tensions;
    model.cables = cut_cables.cables;
    let hold = Hold::Locked(nominal_lengths);
    let design = equilibrium(&model, &car_pose, &plat_pose, &hold, &Vector3::zeros())?;
    let zeta = scn.environment.cable_damping_ratio;
    if zeta > 0.0 {
        let undamped = modes(&model, &design.car, &design.platform, &Vector3::zeros())?;
        let beta0 = 2.0 * zeta / (2.0 * std::f64::consts::PI * undamped.frequencies[0]);
        set_damping(&mut model, beta0);
        let trial = modes(&model, &design.car, &design.platform, &Vector3::zeros())?;
        if trial.damping[0].is_nan() || trial.damping[0] <= 0.0 {
            return Err(SuspensionError::Linearization(
                "the cables do not damp the lowest mode".into(),
            ));
        }
        set_damping(&mut model, beta0 * zeta / trial.damping[0]);
    }
    let modes = modes(&model, &design.car, &design.platform, &Vector3::zeros())?;
    let target = model.ring2_pose(&design.platform);
    if let Some(spec) = &scn.tracking {
        crate::tracking::check_center(spec, &target)?;
    }
    let chains = match scn.cable_dynamics.model {
        CableModel::QuasiStatic => None,
        CableModel::Chain => Some(build_chains(scn, &model, &design, &nominal_lengths)?),
    };
    Ok(System {
        chains,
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
pub(crate) fn gravity_wrench(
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

/// Sets every cable's stiffness-proportional damping factor `β`, s.
fn set_damping(model: &mut Model, beta: f64) {
    for c in &mut model.cables {
        c.damping = beta;
    }
}
