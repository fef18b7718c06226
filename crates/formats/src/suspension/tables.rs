//! One reader per table of a suspension scenario, each returning the table's value (or
//! `None` when it is left out) read, finished and validated alone; `read_sections` calls
//! them in the order of the file format.

use super::errors::located;
use crate::error::Result;
use crate::reader::Section;
use stewart_kinematics::Geometry;
use stewart_suspension::cable::CableKind;
use stewart_suspension::config::{
    limits, ActuatorSpec, BaseMotionSpec, CableDynamicsSpec, CableModel, CableSpec, CarSpec,
    ControlSpec, ControllerKind, EnvironmentSpec, ImuSpec, LegsSpec, MountSpec, PlatformSpec,
    SensorSpec, SimulationSpec, TrackerSpec, WindSpec,
};
use stewart_suspension::tracking::TrackingSpec;
use stewart_suspension::wind::Spectrum;
use stewart_suspension::SuspensionError;

/// Reads one optional section with `f`, finishes it and validates it with `check`.
fn section<'d, T>(
    root: &mut Section<'d>,
    key: &'static str,
    f: impl FnOnce(&mut Section<'d>) -> Result<T>,
    check: impl FnOnce(&T) -> Result<(), SuspensionError>,
) -> Result<Option<T>> {
    let doc = root.doc();
    let Some(mut t) = root.opt_table(key)? else {
        return Ok(None);
    };
    let v = f(&mut t)?;
    t.finish()?;
    check(&v).map_err(|e| located(doc, e))?;
    Ok(Some(v))
}

/// `[robot]`: the geometry keys (required).
pub(super) fn robot(root: &mut Section<'_>) -> Result<Geometry> {
    let mut r = root.table("robot")?;
    let g = crate::geometry_keys::read(&mut r)?;
    r.finish()?;
    Ok(g)
}

/// `[environment]`.
pub(super) fn environment(root: &mut Section<'_>) -> Result<Option<EnvironmentSpec>> {
    section(
        root,
        "environment",
        |t| {
            Ok(EnvironmentSpec {
                gravity: t.f64_or("gravity", 9.81)?,
                air_density: t.f64_or("air_density", 1.2)?,
                cable_damping_ratio: t.f64("cable_damping_ratio")?,
            })
        },
        EnvironmentSpec::validate,
    )
}

/// `[car]`.
pub(super) fn car(root: &mut Section<'_>) -> Result<Option<CarSpec>> {
    section(
        root,
        "car",
        |t| {
            Ok(CarSpec {
                mass: t.f64("mass")?,
                inertia: t.array("inertia")?,
                position: t.array("position")?,
                drag_area: t.array("drag_area")?,
                center_of_pressure: t.array_or("center_of_pressure", [0.0; 3])?,
            })
        },
        CarSpec::validate,
    )
}

/// `[platform]`.
pub(super) fn platform(root: &mut Section<'_>) -> Result<Option<PlatformSpec>> {
    section(
        root,
        "platform",
        |t| {
            Ok(PlatformSpec {
                mass: t.f64("mass")?,
                inertia: t.array("inertia")?,
                com: t.array_or("com", [0.0; 3])?,
                drag_area: t.array("drag_area")?,
                center_of_pressure: t.array_or("center_of_pressure", [0.0; 3])?,
            })
        },
        PlatformSpec::validate,
    )
}

/// `[mount]`.
pub(super) fn mount(root: &mut Section<'_>) -> Result<Option<MountSpec>> {
    section(
        root,
        "mount",
        |t| {
            Ok(MountSpec {
                position: t.array("position")?,
                rpy_deg: t.array("rpy_deg")?,
            })
        },
        MountSpec::validate,
    )
}

/// `[legs]`, with the line of `legs.massless` (or of `[legs]`).
pub(super) fn legs(root: &mut Section<'_>) -> Result<(Option<LegsSpec>, Option<usize>)> {
    let mut massless_line = None;
    let legs = section(
        root,
        "legs",
        |t| {
            let massless = t.opt_bool("massless")?.unwrap_or(false);
            massless_line = t.doc().line_of_field("legs.massless").or(t.line());
            Ok(LegsSpec {
                massless,
                cylinder_mass: t.f64("cylinder_mass")?,
                cylinder_inertia: t.array("cylinder_inertia")?,
                cylinder_com: t.f64("cylinder_com")?,
                rod_mass: t.f64("rod_mass")?,
                rod_inertia: t.array("rod_inertia")?,
                rod_com: t.f64("rod_com")?,
            })
        },
        LegsSpec::validate,
    )?;
    Ok((legs, massless_line))
}

/// `[[cables]]`, each cable read, finished and validated before the next.
pub(super) fn cables(root: &mut Section<'_>) -> Result<Option<Vec<CableSpec>>> {
    let doc = root.doc();
    let Some(list) = root.opt_tables("cables", limits::CABLES)? else {
        return Ok(None);
    };
    let mut out = Vec::with_capacity(list.len());
    for (i, mut t) in list.into_iter().enumerate() {
        let kind = match t.opt_choice("kind", &["suspension", "stabilizing"])? {
            Some("suspension") => CableKind::Suspension,
            Some(_) => CableKind::Stabilizing,
            None => return Err(t.missing("kind")),
        };
        let c = CableSpec {
            kind,
            anchor: t.array("anchor")?,
            attachment: t.array("attachment")?,
            ea: t.f64("ea")?,
            mass_per_length: t.f64_or("mass_per_length", 0.0)?,
            pretension: t.opt_f64("pretension")?,
            diameter: t.f64_or("diameter", 0.0)?,
        };
        t.finish()?;
        c.validate(i).map_err(|e| located(doc, e))?;
        out.push(c);
    }
    Ok(Some(out))
}

/// `[wind]`.
pub(super) fn wind(root: &mut Section<'_>) -> Result<Option<WindSpec>> {
    section(
        root,
        "wind",
        |t| {
            let mean_speed = t.f64("mean_speed")?;
            let direction_deg = t.f64_or("direction_deg", 0.0)?;
            let spectrum = match t.opt_choice("spectrum", &["kaimal", "davenport"])? {
                Some("kaimal") => Spectrum::Kaimal,
                Some(_) => Spectrum::Davenport,
                None => return Err(t.missing("spectrum")),
            };
            Ok(WindSpec {
                mean_speed,
                direction_deg,
                spectrum,
                turbulence_intensity: t.f64("turbulence_intensity")?,
                length_scale: t.f64_or("length_scale", 340.2)?,
                lateral_ratio: t.f64_or("lateral_ratio", 0.8)?,
                vertical_ratio: t.f64_or("vertical_ratio", 0.5)?,
                harmonics: t
                    .opt_int("harmonics", 1, 100_000)?
                    .map_or(2048, |n| n as usize),
                max_frequency_hz: t.f64_or("max_frequency_hz", 2.0)?,
            })
        },
        WindSpec::validate,
    )
}

/// `[sensor]`, with its optional `[sensor.imu]` and `[sensor.tracker]`.
pub(super) fn sensor(root: &mut Section<'_>) -> Result<Option<SensorSpec>> {
    section(
        root,
        "sensor",
        |t| {
            Ok(SensorSpec {
                rate_hz: t.f64("rate_hz")?,
                latency_s: t.f64("latency_s")?,
                position_noise_m: t.f64("position_noise_m")?,
                orientation_noise_deg: t.f64("orientation_noise_deg")?,
                encoder_resolution_m: t.f64("encoder_resolution_m")?,
                imu: imu(t)?,
                tracker: tracker(t)?,
            })
        },
        SensorSpec::validate,
    )
}

/// `[sensor.imu]`, checked with the rest of `[sensor]`.
fn imu(t: &mut Section<'_>) -> Result<Option<ImuSpec>> {
    let Some(mut i) = t.opt_table("imu")? else {
        return Ok(None);
    };
    let v = ImuSpec {
        rate_hz: i.f64("rate_hz")?,
        latency_s: i.f64("latency_s")?,
        gyro_arw_deg_per_sqrt_h: i.f64("gyro_arw_deg_per_sqrt_h")?,
        gyro_bias_deg_per_h: i.f64("gyro_bias_deg_per_h")?,
        accel_vrw_m_per_s_per_sqrt_h: i.f64("accel_vrw_m_per_s_per_sqrt_h")?,
        accel_bias_mg: i.f64("accel_bias_mg")?,
    };
    i.finish()?;
    Ok(Some(v))
}

/// `[sensor.tracker]`, checked with the rest of `[sensor]`.
fn tracker(t: &mut Section<'_>) -> Result<Option<TrackerSpec>> {
    let Some(mut i) = t.opt_table("tracker")? else {
        return Ok(None);
    };
    let v = TrackerSpec {
        rate_hz: i.f64("rate_hz")?,
        latency_s: i.f64("latency_s")?,
        position_noise_m: i.f64("position_noise_m")?,
        orientation_noise_deg: i.f64("orientation_noise_deg")?,
    };
    i.finish()?;
    Ok(Some(v))
}

/// `[actuator]`.
pub(super) fn actuator(root: &mut Section<'_>) -> Result<Option<ActuatorSpec>> {
    section(
        root,
        "actuator",
        |t| {
            Ok(ActuatorSpec {
                max_force: t.f64("max_force")?,
                kp: t.f64("kp")?,
                kd: t.f64("kd")?,
                end_stop_stiffness: t.f64_or("end_stop_stiffness", 2e7)?,
                max_speed: t.opt_f64("max_speed")?,
                bandwidth_hz: t.opt_f64("bandwidth_hz")?,
                coulomb_friction_n: t.f64_or("coulomb_friction_n", 0.0)?,
                viscous_friction: t.f64_or("viscous_friction", 0.0)?,
            })
        },
        ActuatorSpec::validate,
    )
}

/// `[control]`.
pub(super) fn control(root: &mut Section<'_>) -> Result<Option<ControlSpec>> {
    section(
        root,
        "control",
        |t| {
            let names: Vec<&'static str> = ControllerKind::ALL.iter().map(|c| c.name()).collect();
            let controller = match t.opt_choice("controller", &names)? {
                Some(n) => ControllerKind::from_name(n).unwrap_or(ControllerKind::None),
                None => return Err(t.missing("controller")),
            };
            Ok(ControlSpec {
                controller,
                rate_hz: t.f64("rate_hz")?,
                prediction_window: t
                    .opt_int("prediction_window", 2, 64)?
                    .map_or(2, |n| n as usize),
                prediction_lead_s: t.f64_or("prediction_lead_s", 0.0)?,
                kalman_jerk_psd: t.f64_or("kalman_jerk_psd", 1e-3)?,
            })
        },
        ControlSpec::validate,
    )
}

/// `[simulation]`.
pub(super) fn simulation(root: &mut Section<'_>) -> Result<Option<SimulationSpec>> {
    section(
        root,
        "simulation",
        |t| {
            Ok(SimulationSpec {
                duration_s: t.f64("duration_s")?,
                seed: t.opt_seed("seed")?.unwrap_or(0),
                output_rate_hz: t.f64_or("output_rate_hz", 20.0)?,
                energy_every: t
                    .opt_int("energy_every", 1, limits::ENERGY_EVERY as i64)?
                    .map_or(10, |n| n as usize),
            })
        },
        SimulationSpec::validate,
    )
}

/// `[cable_dynamics]`, or its defaults.
pub(super) fn cable_dynamics(root: &mut Section<'_>) -> Result<CableDynamicsSpec> {
    let spec = section(
        root,
        "cable_dynamics",
        |t| {
            let model = match t.opt_choice("model", &["quasi-static", "chain"])? {
                Some("chain") => CableModel::Chain,
                _ => CableModel::QuasiStatic,
            };
            Ok(CableDynamicsSpec {
                model,
                nodes: t
                    .opt_int("nodes", 2, limits::CHAIN_NODES as i64)?
                    .map_or(20, |n| n as usize),
                drag_coefficient: t.f64_or("drag_coefficient", 1.2)?,
            })
        },
        CableDynamicsSpec::validate,
    )?;
    Ok(spec.unwrap_or_default())
}

/// `[base_motion]`.
pub(super) fn base_motion(root: &mut Section<'_>) -> Result<Option<BaseMotionSpec>> {
    section(
        root,
        "base_motion",
        |t| {
            Ok(BaseMotionSpec {
                amplitude_m: t.array("amplitude_m")?,
                rotation_amplitude_deg: t.array_or("rotation_amplitude_deg", [0.0; 3])?,
                frequency_hz: t.f64("frequency_hz")?,
            })
        },
        BaseMotionSpec::validate,
    )
}

/// `[tracking]`.
pub(super) fn tracking(root: &mut Section<'_>) -> Result<Option<TrackingSpec>> {
    section(
        root,
        "tracking",
        |t| {
            Ok(TrackingSpec {
                sphere_center: t.array("sphere_center")?,
                latitude_deg: t.f64("latitude_deg")?,
                ramp_s: t.f64_or("ramp_s", 30.0)?,
                waypoint_s: t.f64_or("waypoint_s", 5.0)?,
            })
        },
        TrackingSpec::validate,
    )
}
