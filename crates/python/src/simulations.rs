//! The simulations and the export: `climb`, `suspension` and `export_mjcf`, reading their
//! scenarios through `stewart-formats` as `stewart climb`, `stewart suspension` and
//! `stewart export mjcf` do, and returning the summary and every time series.

use crate::args;
use crate::error::{Fail, Res};
use crate::geometry::PyGeometry;
use numpy::{IntoPyArray, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use std::path::{Path, PathBuf};
use stewart_climb::protocol::correction_name;
use stewart_climb::ClimbError;
use stewart_kinematics::Isometry3;
use stewart_suspension::config::ControllerKind;
use stewart_suspension::SuspensionError;

/// Where a scenario comes from, as the Python layer hands it over.
enum Source {
    /// The family's default built-in scenario.
    Default,
    /// A `--scenario` argument: a built-in name or a file, by the binary's rule.
    Arg(PathBuf),
    /// TOML text (a dict written as TOML), with the name that stands for it in messages.
    Text(String, String),
}

fn source(kind: &str, value: Option<String>, origin: Option<String>) -> Res<Source> {
    match (kind, value) {
        ("default", _) => Ok(Source::Default),
        ("arg", Some(v)) => Ok(Source::Arg(PathBuf::from(v))),
        ("text", Some(t)) => Ok(Source::Text(
            t,
            origin.unwrap_or_else(|| "scenario dict".into()),
        )),
        _ => Err(Fail::input(format!(
            "scenario source {kind:?} is not known"
        ))),
    }
}

/// Columns of poses `[x, y, z, qw, qx, qy, qz]` (`qw ≥ 0`), the order of `poses.csv`.
fn pose_columns(name: &str, poses: &[Isometry3<f64>], cols: &mut Vec<(String, Vec<f64>)>) {
    for (c, label) in ["x", "y", "z", "qw", "qx", "qy", "qz"].iter().enumerate() {
        let v = poses
            .iter()
            .map(|p| {
                let mut r = [0.0; 7];
                crate::arrays::write_pose7(&mut r, p);
                r[c]
            })
            .collect();
        cols.push((format!("{name}_{label}"), v));
    }
}

fn columns_dict<'py>(
    py: Python<'py>,
    cols: Vec<(String, Vec<f64>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in cols {
        d.set_item(k, v.into_pyarray(py))?;
    }
    Ok(d)
}

fn int_column<'py>(py: Python<'py>, v: Vec<i64>) -> Bound<'py, PyAny> {
    v.into_pyarray(py).into_any()
}

/// `climb(kind, value, origin, structure_kind, structure_value, seed, fk, predictor)`.
#[pyfunction]
#[pyo3(signature = (kind, value = None, origin = None, structure_kind = None, structure_value = None, seed = None, fk = None, predictor = None))]
#[allow(clippy::too_many_arguments)]
pub fn climb<'py>(
    py: Python<'py>,
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
    structure_kind: Option<&str>,
    structure_value: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    fk: Option<&Bound<'py, PyAny>>,
    predictor: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let seed = args::opt_seed("seed", seed)?;
    let fk = args::opt_text("fk", fk)?;
    let predictor = args::opt_text("predictor", predictor)?;
    let (mut file, structure, structure_origin) =
        climb_inputs(kind, value, origin, structure_kind, structure_value)?;
    if let Some(s) = seed {
        file.config.seed = s;
    }
    if let Some(f) = fk.as_deref() {
        file.config.fk = stewart_formats::climb::parse_fk(f)
            .ok_or_else(|| Fail::input(format!("fk = {f} must be newton or constraints")))?;
    }
    if let Some(p) = predictor.as_deref() {
        file.config.predictor = stewart_formats::climb::parse_predictor(p)
            .ok_or_else(|| Fail::input(format!("predictor = {p} must be axis or paper")))?;
    }
    file.check_structure(&structure).map_err(Fail::from)?;
    let run = py.detach(|| {
        stewart_climb::climb(&structure, &file.robot, &file.config).map_err(|e| match e {
            ClimbError::Installation(_) => Fail::compute(format!("{structure_origin}: {e}")),
            _ => Fail::from(file.error(e)),
        })
    })?;

    let mut summary = run.summary.to_json();
    if let Some(m) = summary.as_object_mut() {
        m.insert("scenario".into(), file.name.clone().into());
        m.insert("seed".into(), file.config.seed.into());
        m.insert(
            "fk".into(),
            format!("{:?}", file.config.fk).to_lowercase().into(),
        );
        m.insert(
            "predictor".into(),
            format!("{:?}", file.config.predictor).to_lowercase().into(),
        );
    }

    let c = &run.commands;
    let mut commands: Vec<(String, Vec<f64>)> =
        vec![("time_s".into(), c.iter().map(|r| r.time).collect())];
    for i in 0..6 {
        commands.push((
            format!("l{}", i + 1),
            c.iter().map(|r| r.lengths[i]).collect(),
        ));
    }
    let commands_d = columns_dict(py, commands)?;
    commands_d.set_item(
        "phase",
        PyList::new(
            py,
            stewart_climb::command_phases(c, &run.poses)
                .into_iter()
                .map(|x| x.map_or("", |x| x.as_str())),
        )?,
    )?;
    for k in 0..2 {
        commands_d.set_item(
            format!("clamp{}", k + 1),
            int_column(py, c.iter().map(|r| i64::from(r.clamped[k])).collect()),
        )?;
    }

    let p = &run.poses;
    let mut poses: Vec<(String, Vec<f64>)> =
        vec![("time_s".into(), p.iter().map(|r| r.time).collect())];
    pose_columns(
        "ring1",
        &p.iter().map(|r| r.ring1).collect::<Vec<_>>(),
        &mut poses,
    );
    pose_columns(
        "ring2",
        &p.iter().map(|r| r.ring2).collect::<Vec<_>>(),
        &mut poses,
    );
    pose_columns(
        "estimate",
        &p.iter().map(|r| r.estimate).collect::<Vec<_>>(),
        &mut poses,
    );
    poses.push(("ring1_s_m".into(), p.iter().map(|r| r.ring1_s).collect()));
    poses.push(("ring2_s_m".into(), p.iter().map(|r| r.ring2_s).collect()));
    poses.push((
        "centering_error_m".into(),
        p.iter().map(|r| r.centering_error).collect(),
    ));
    poses.push((
        "clearance_m".into(),
        p.iter().map(|r| r.clearance).collect(),
    ));
    poses.push(("delta_m".into(), p.iter().map(|r| r.delta).collect()));
    for i in 0..6 {
        poses.push((
            format!("c{}", i + 1),
            p.iter().map(|r| r.commanded[i]).collect(),
        ));
    }
    // The rangers' readings (NaN: no echo) and the correction's deviation and radius.
    for i in 0..6 {
        poses.push((
            format!("d{}", i + 1),
            p.iter().map(|r| r.ranges[i].unwrap_or(f64::NAN)).collect(),
        ));
    }
    poses.push(("dx_m".into(), p.iter().map(|r| r.deviation[0]).collect()));
    poses.push(("dy_m".into(), p.iter().map(|r| r.deviation[1]).collect()));
    poses.push((
        "radius_m".into(),
        p.iter().map(|r| r.radius.unwrap_or(f64::NAN)).collect(),
    ));
    // For the replay: the turn, the encoder lengths each step was planned from, the
    // predicted pose (NaN: not reported); the estimate's and prediction's errors.
    poses.push((
        "turn_rad".into(),
        p.iter().map(|r| r.turn.unwrap_or(f64::NAN)).collect(),
    ));
    for i in 0..6 {
        poses.push((
            format!("e{}", i + 1),
            p.iter()
                .map(|r| r.encoders.map_or(f64::NAN, |e| e[i]))
                .collect(),
        ));
    }
    for (k, c) in ["x", "y", "z", "qw", "qx", "qy", "qz"].iter().enumerate() {
        poses.push((
            format!("pred_{c}"),
            p.iter()
                .map(|r| {
                    r.predicted.map_or(f64::NAN, |q| {
                        let t = q.translation.vector;
                        let o = q.rotation.quaternion();
                        [t.x, t.y, t.z, o.w, o.i, o.j, o.k][k]
                    })
                })
                .collect(),
        ));
    }
    poses.push((
        "estimate_error_m".into(),
        p.iter().map(|r| r.estimate_error().0).collect(),
    ));
    poses.push((
        "estimate_error_deg".into(),
        p.iter().map(|r| r.estimate_error().1).collect(),
    ));
    poses.push((
        "prediction_error_m".into(),
        p.iter()
            .map(|r| r.prediction_error().map_or(f64::NAN, |e| e.0))
            .collect(),
    ));
    poses.push((
        "prediction_error_deg".into(),
        p.iter()
            .map(|r| r.prediction_error().map_or(f64::NAN, |e| e.1))
            .collect(),
    ));
    // The sensed points of the six rangers in their ring's plane (NaN: no echo).
    let sensed: Vec<_> = p
        .iter()
        .map(|r| r.sensed_points(&file.robot.rangers))
        .collect();
    for i in 0..6 {
        for (c, axis) in ["x", "y"].iter().enumerate() {
            poses.push((
                format!("s{}_{axis}_m", i + 1),
                sensed
                    .iter()
                    .map(|s| s[i].map_or(f64::NAN, |v| v[c]))
                    .collect(),
            ));
        }
    }
    // Step 5's measures along the move (NaN: not computed).
    poses.push((
        "legs_condition".into(),
        p.iter().map(|r| r.legs_condition).collect(),
    ));
    poses.push((
        "phi_q_condition".into(),
        p.iter()
            .map(|r| r.phi_q_condition.unwrap_or(f64::NAN))
            .collect(),
    ));
    poses.push((
        "phi_q_det".into(),
        p.iter().map(|r| r.phi_q_det.unwrap_or(f64::NAN)).collect(),
    ));
    let poses_d = columns_dict(py, poses)?;
    poses_d.set_item(
        "recovery",
        PyList::new(py, p.iter().map(|r| r.recovery.unwrap_or("")))?,
    )?;
    poses_d.set_item(
        "semicycle",
        int_column(py, p.iter().map(|r| r.semicycle as i64).collect()),
    )?;
    poses_d.set_item(
        "step",
        int_column(py, p.iter().map(|r| r.step as i64).collect()),
    )?;
    poses_d.set_item(
        "moving_ring",
        int_column(py, p.iter().map(|r| i64::from(r.moving.number())).collect()),
    )?;
    poses_d.set_item(
        "correction",
        PyList::new(py, p.iter().map(|r| correction_name(r.correction)))?,
    )?;
    poses_d.set_item(
        "phase",
        PyList::new(py, p.iter().map(|r| r.phase.map_or("", |x| x.as_str())))?,
    )?;

    let f = &run.forces;
    let mut forces: Vec<(String, Vec<f64>)> =
        vec![("time_s".into(), f.iter().map(|r| r.time).collect())];
    for i in 0..6 {
        forces.push((
            format!("f{}_n", i + 1),
            f.iter().map(|r| r.legs[i]).collect(),
        ));
    }
    forces.push((
        "clamp_normal_n".into(),
        f.iter().map(|r| r.clamp_normal_n).collect(),
    ));
    let forces_d = columns_dict(py, forces)?;
    forces_d.set_item(
        "semicycle",
        int_column(py, f.iter().map(|r| r.semicycle as i64).collect()),
    )?;
    let phase = |r: &stewart_climb::ForceRow| match r.phase {
        stewart_climb::ForcePhase::Holding(m) => ("holding", m.number()),
        stewart_climb::ForcePhase::BothClamped(c) => ("both_clamped", c.number()),
    };
    forces_d.set_item("phase", PyList::new(py, f.iter().map(|r| phase(r).0))?)?;
    forces_d.set_item(
        "ring",
        int_column(py, f.iter().map(|r| i64::from(phase(r).1)).collect()),
    )?;

    let events = PyList::empty(py);
    for e in &run.events {
        events.append((e.time, e.semicycle, e.message.clone()))?;
    }

    let scene = scene_dict(py, &structure, &file)?;

    let out = PyDict::new(py);
    out.set_item(
        "summary_json",
        serde_json::to_string(&summary).map_err(|e| Fail::compute(e.to_string()))?,
    )?;
    out.set_item("commands", commands_d)?;
    out.set_item("poses", poses_d)?;
    out.set_item("forces", forces_d)?;
    out.set_item("events", events)?;
    out.set_item("scene", scene)?;
    Ok(out)
}

/// What a viewer needs to draw a climb: the structure's axis and radius, the robot.
fn scene_dict<'py>(
    py: Python<'py>,
    structure: &stewart_climb::structure::Structure,
    file: &stewart_formats::climb::ClimbScenario,
) -> PyResult<Bound<'py, PyDict>> {
    let samples = 400usize;
    let len = structure.length();
    let (mut axis, mut radius, mut arc) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..=samples {
        let s = len * k as f64 / samples as f64;
        let u = structure.param_at(s);
        let f = structure.frame_at(u);
        let t = f.translation.vector;
        axis.extend_from_slice(&[t.x, t.y, t.z]);
        radius.push(structure.radius_profile().at(u));
        arc.push(s);
    }
    let scene = PyDict::new(py);
    scene.set_item("axis", axis.into_pyarray(py).reshape([samples + 1, 3])?)?;
    scene.set_item("radius", radius.into_pyarray(py))?;
    scene.set_item("arc_length", arc.into_pyarray(py))?;
    let robot = &file.robot;
    scene.set_item(
        "geometry",
        Py::new(
            py,
            PyGeometry {
                g: robot.geometry.clone(),
                origin: format!("{} (robot)", file.lines.origin()),
            },
        )?,
    )?;
    scene.set_item("ring_inner_radius", robot.ring.inner_radius)?;
    scene.set_item("ring_thickness", robot.ring.thickness)?;
    scene.set_item("leg_radius", robot.leg_radius)?;
    scene.set_item("ranger_mount_radius", robot.rangers.mount_radius)?;
    scene.set_item("ranger_azimuths_deg", robot.rangers.azimuths_deg.to_vec())?;

    Ok(scene)
}

/// The scenario and structure of a climb, read as `climb` reads them.
fn climb_inputs(
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
    structure_kind: Option<&str>,
    structure_value: Option<&Bound<'_, PyAny>>,
) -> Res<(
    stewart_formats::climb::ClimbScenario,
    stewart_climb::structure::Structure,
    String,
)> {
    let file = match source(kind, value, origin)? {
        Source::Default => stewart_formats::climb::scenario(None)?,
        Source::Arg(p) => stewart_formats::climb::scenario(Some(&p))?,
        Source::Text(t, o) => stewart_formats::climb::parse(&t, &o, "dict")?,
    };
    let mut structure = file.structure.clone();
    let mut structure_origin = file.lines.origin().to_string();
    match (structure_kind, structure_value) {
        (Some("path"), Some(p)) => {
            let p = args::path("structure", p)?;
            structure = stewart_formats::structure::load(Path::new(&p))?;
            structure_origin = p;
        }
        (Some("text"), Some(t)) => {
            let t = args::text("structure", t)?;
            structure = stewart_formats::structure::parse(&t, "structure dict")?;
            structure_origin = "structure dict".into();
        }
        (None, _) => {}
        (Some(k), _) => return Err(Fail::input(format!("structure source {k:?} is not known"))),
    }
    Ok((file, structure, structure_origin))
}

/// `climb_scene(kind, value, origin, structure_kind, structure_value)`: the scene of a
/// climb without running it (for viewing the files of a `stewart climb --out` run).
#[pyfunction]
#[pyo3(signature = (kind, value = None, origin = None, structure_kind = None, structure_value = None))]
pub fn climb_scene<'py>(
    py: Python<'py>,
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
    structure_kind: Option<&str>,
    structure_value: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (file, structure, _) = climb_inputs(kind, value, origin, structure_kind, structure_value)?;
    scene_dict(py, &structure, &file)
}

fn suspension_error(origin: &str, e: SuspensionError) -> Fail {
    match e {
        SuspensionError::Invalid { .. } | SuspensionError::Layout { .. } => {
            Fail::input(format!("{origin}: {e}"))
        }
        _ => Fail::compute(format!("{origin}: {e}")),
    }
}

/// `suspension(kind, value, origin, controller, seed, duration)`.
#[pyfunction]
#[pyo3(signature = (kind, value = None, origin = None, controller = None, seed = None, duration = None))]
pub fn suspension<'py>(
    py: Python<'py>,
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
    controller: Option<&Bound<'py, PyAny>>,
    seed: Option<&Bound<'py, PyAny>>,
    duration: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let controller = args::opt_text("controller", controller)?;
    let seed = args::opt_seed("seed", seed)?;
    let duration = args::opt_number("duration", duration)?;
    let mut file = suspension_file(kind, value, origin)?;
    let origin = file.lines.origin().to_string();
    if let Some(d) = duration {
        stewart_suspension::params::DURATION
            .check_as("duration", d)
            .map_err(|e| Fail::input(e.to_string()))?;
        file.set_duration(d, "duration").map_err(Fail::from)?;
        file.scenario.simulation.duration_s = d;
    }
    let seed = seed.unwrap_or(file.scenario.simulation.seed);
    file.scenario.simulation.seed = seed;
    let kind = match controller.as_deref() {
        Some(n) => ControllerKind::from_name(n).ok_or_else(|| {
            let all: Vec<&str> = ControllerKind::ALL.iter().map(|c| c.name()).collect();
            Fail::input(format!("controller = {n} is not one of {}", all.join(", ")))
        })?,
        None => file.scenario.control.controller,
    };
    let name = file.name.clone();
    let (sys, run) = py.detach(|| -> Res<_> {
        let sys = stewart_suspension::build::build(&file.scenario)
            .map_err(|e| suspension_error(&origin, e))?;
        let opts = stewart_suspension::sim::RunOptions {
            controller: kind,
            duration: file.scenario.simulation.duration_s,
            seed,
            settle: 0.0,
        };
        let run = stewart_suspension::sim::simulate(&sys, &opts, &mut |_| {})
            .map_err(|e| suspension_error(&format!("controller {}", kind.name()), e))?;
        Ok((sys, run))
    })?;
    let summary = stewart_suspension::summary::document(&name, &sys, &run);
    let r = &run.records;
    let mut cols: Vec<(String, Vec<f64>)> =
        vec![("time_s".into(), r.iter().map(|x| x.time).collect())];
    let axes = ["x", "y", "z"];
    for (i, a) in axes.iter().enumerate() {
        cols.push((
            format!("base_d{a}_m"),
            r.iter().map(|x| x.base_offset[i]).collect(),
        ));
    }
    for (i, a) in axes.iter().enumerate() {
        cols.push((
            format!("base_r{a}_deg"),
            r.iter().map(|x| x.base_rotation_deg[i]).collect(),
        ));
    }
    for (i, a) in axes.iter().enumerate() {
        cols.push((
            format!("platform_e{a}_m"),
            r.iter().map(|x| x.platform_error[i]).collect(),
        ));
    }
    for (i, a) in axes.iter().enumerate() {
        cols.push((
            format!("platform_r{a}_deg"),
            r.iter().map(|x| x.platform_rotation_error_deg[i]).collect(),
        ));
    }
    for i in 0..6 {
        cols.push((
            format!("l{}_m", i + 1),
            r.iter().map(|x| x.lengths[i]).collect(),
        ));
    }
    for i in 0..6 {
        cols.push((
            // Tension positive, as in timeseries.csv and the climb's forces.
            format!("f{}_n", i + 1),
            r.iter().map(|x| 0.0 - x.forces[i]).collect(),
        ));
    }
    cols.push((
        "min_cable_tension_n".into(),
        r.iter().map(|x| x.min_tension).collect(),
    ));
    for (i, a) in axes.iter().enumerate() {
        cols.push((
            format!("wind_{a}_mps"),
            r.iter().map(|x| x.wind[i]).collect(),
        ));
    }
    let scene = PyDict::new(py);
    scene.set_item(
        "geometry",
        Py::new(
            py,
            PyGeometry {
                g: sys.scenario.geometry.clone(),
                origin: format!("{origin} (robot)"),
            },
        )?,
    )?;
    let out = PyDict::new(py);
    out.set_item(
        "summary_json",
        serde_json::to_string(&summary).map_err(|e| Fail::compute(e.to_string()))?,
    )?;
    out.set_item("timeseries", columns_dict(py, cols)?)?;
    out.set_item("scene", scene)?;
    Ok(out)
}

/// `export_mjcf(geometry, scenario, actuators, kp, kv, base, timestep)` → the MJCF text.
#[pyfunction]
///
/// `actuators`, `base` and `timestep` are required here (the Python wrapper gives its
/// defaults).
#[pyo3(signature = (geometry, scenario, actuators, kp, kv, base, timestep))]
#[allow(clippy::too_many_arguments)]
pub fn export_mjcf<'py>(
    py: Python<'py>,
    geometry: Option<&PyGeometry>,
    scenario: Option<&Bound<'py, PyAny>>,
    actuators: &Bound<'py, PyAny>,
    kp: Option<&Bound<'py, PyAny>>,
    kv: Option<&Bound<'py, PyAny>>,
    base: &Bound<'py, PyAny>,
    timestep: &Bound<'py, PyAny>,
) -> PyResult<String> {
    use stewart_mjcf::{to_mjcf, Actuators, MjcfOptions};
    let scenario = scenario
        .filter(|s| !s.is_none())
        .map(|s| args::path("scenario", s))
        .transpose()?;
    let actuators = args::text("actuators", actuators)?;
    let kp = args::opt_number("kp", kp)?;
    let kv = args::opt_number("kv", kv)?;
    let base = args::text("base", base)?;
    let timestep = args::number("timestep", timestep)?;
    let (model, origin) = match (geometry, scenario) {
        (Some(_), Some(_)) => {
            return Err(Fail::input("give a geometry or a scenario, not both").into())
        }
        (_, Some(s)) => stewart_formats::export::scenario(Path::new(&s)).map_err(Fail::from)?,
        (g, None) => {
            let (g, origin) = match g {
                Some(g) => (g.g.clone(), g.origin.clone()),
                None => (
                    stewart_kinematics::builtin_cpr(),
                    "built-in robot".to_string(),
                ),
            };
            (
                stewart_formats::export::from_geometry(g, &origin).map_err(Fail::from)?,
                origin,
            )
        }
    };
    let model = match base.as_str() {
        "fixed" => model,
        "springs" => model
            .on_default_springs()
            .map_err(|e| Fail::input(format!("{origin}: {e}")))?,
        other => {
            return Err(Fail::input(format!("base = {other:?} must be fixed or springs")).into())
        }
    };
    stewart_mjcf::TIMESTEP
        .check(timestep)
        .map_err(|e| Fail::input(e.to_string()))?;
    let actuators = match actuators.as_str() {
        "force" => {
            if kp.is_some() || kv.is_some() {
                return Err(Fail::input("kp and kv apply to actuators=\"position\" only").into());
            }
            Actuators::Force
        }
        "position" => {
            let Actuators::Position { kp: kp0, kv: kv0 } = Actuators::default_position(&model)
            else {
                return Err(
                    Fail::compute("default position servos are not position servos").into(),
                );
            };
            let (kp, kv) = (kp.unwrap_or(kp0), kv.unwrap_or(kv0));
            for (p, v) in [(stewart_mjcf::KP, kp), (stewart_mjcf::KV, kv)] {
                p.check(v).map_err(|e| Fail::input(e.to_string()))?;
            }
            Actuators::Position { kp, kv }
        }
        other => {
            return Err(
                Fail::input(format!("actuators = {other:?} must be position or force")).into(),
            )
        }
    };
    let options = MjcfOptions {
        name: "stewart".to_string(),
        actuators,
        timestep,
    };
    let xml = py.detach(|| to_mjcf(&model, &options).map_err(|e| Fail::input(e.to_string())))?;
    Ok(xml)
}

/// `suspension_geometry(kind, value, origin)`: the robot of a suspension scenario, read
/// as `suspension` reads it (for viewing the files of a `stewart suspension --out` run).
#[pyfunction]
#[pyo3(signature = (kind, value = None, origin = None))]
pub fn suspension_geometry(
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
) -> PyResult<PyGeometry> {
    let file = suspension_file(kind, value, origin)?;
    Ok(PyGeometry {
        g: file.scenario.geometry.clone(),
        origin: format!("{} (robot)", file.lines.origin()),
    })
}

/// The suspension scenario a source names, read as `stewart suspension` reads it.
fn suspension_file(
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
) -> Res<stewart_formats::suspension::SuspensionScenario> {
    Ok(match source(kind, value, origin)? {
        Source::Default => stewart_formats::suspension::scenario(None)?,
        Source::Arg(p) => stewart_formats::suspension::scenario(Some(&p))?,
        Source::Text(t, o) => stewart_formats::suspension::parse(&t, &o)?,
    })
}

/// `suspension_view(kind, value, origin, base_offset, base_rotation_deg, platform_error,
/// platform_rotation_error_deg, points, time)`: the 3D scene at every row of a suspension run's
/// time series (`(T, 3)` columns of `timeseries.csv`): the joints of both rings
/// `(T, 6, 3)`, every cable's shape `(T, C, points, 3)` (NaN where its catenary has no
/// solution), the anchors `(C, 3)`, the cables' kinds, and the car's design position
/// `origin` (3,), all global, m. `time` `(T,)`, the records' times, places a tracked
/// run's rows on its path (and is needed for one).
#[pyfunction]
#[pyo3(signature = (kind, value, origin, base_offset, base_rotation_deg, platform_error, platform_rotation_error_deg, points, time = None))]
#[allow(clippy::too_many_arguments)]
pub fn suspension_view<'py>(
    py: Python<'py>,
    kind: &str,
    value: Option<String>,
    origin: Option<String>,
    base_offset: PyReadonlyArrayDyn<'py, f64>,
    base_rotation_deg: PyReadonlyArrayDyn<'py, f64>,
    platform_error: PyReadonlyArrayDyn<'py, f64>,
    platform_rotation_error_deg: PyReadonlyArrayDyn<'py, f64>,
    points: &Bound<'py, PyAny>,
    time: Option<PyReadonlyArrayDyn<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    use stewart_suspension::view;
    let points = args::integer("points", points, 2, 1000)? as usize;
    let file = suspension_file(kind, value, origin)?;
    let origin = file.lines.origin().to_string();
    let columns = [
        ("base_offset", &base_offset),
        ("base_rotation_deg", &base_rotation_deg),
        ("platform_error", &platform_error),
        ("platform_rotation_error_deg", &platform_rotation_error_deg),
    ];
    let rows = base_offset.shape().first().copied().unwrap_or(0);
    let mut data = Vec::with_capacity(4);
    for (name, a) in columns {
        let shape = a.shape();
        if shape != [rows, 3] {
            return Err(Fail::input(format!(
                "{name}: shape {} must be ({rows}, 3)",
                crate::arrays::shape_text(shape)
            ))
            .into());
        }
        let v = a
            .as_slice()
            .map_err(|_| Fail::input(format!("{name}: the array must be C-contiguous")))?;
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(Fail::input(format!("{name}: {x} must be a finite number")).into());
        }
        data.push(v);
    }
    let times: Vec<f64> = match &time {
        None => Vec::new(),
        Some(a) => {
            if a.shape() != [rows] {
                return Err(Fail::input(format!(
                    "time: shape {} must be ({rows},)",
                    crate::arrays::shape_text(a.shape())
                ))
                .into());
            }
            let v = a
                .as_slice()
                .map_err(|_| Fail::input("time: the array must be C-contiguous".to_string()))?;
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return Err(Fail::input(format!("time: {x} must be a finite number")).into());
            }
            v.to_vec()
        }
    };
    if times.is_empty() && rows > 0 && file.scenario.tracking.is_some() {
        return Err(Fail::input(
            "time: a tracked scenario's view needs the records' times (its target and cables move)"
                .to_string(),
        )
        .into());
    }
    let row = |v: &[f64], k: usize| [v[3 * k], v[3 * k + 1], v[3 * k + 2]];
    let (sys, ring1, ring2, cables) = py.detach(|| -> Res<_> {
        let sys = stewart_suspension::build::build(&file.scenario)
            .map_err(|e| suspension_error(&origin, e))?;
        let duration = times.iter().copied().fold(0.0, f64::max);
        let frames = view::Frames::new(&sys, duration).map_err(|e| suspension_error(&origin, e))?;
        let nc = sys.model.cables.len();
        let mut ring1 = Vec::with_capacity(rows * 18);
        let mut ring2 = Vec::with_capacity(rows * 18);
        let mut cables = Vec::with_capacity(rows * nc * points * 3);
        for k in 0..rows {
            let t = times.get(k).copied().unwrap_or(0.0);
            let car = frames.car_pose(t, row(data[0], k), row(data[1], k));
            let r2 = frames.ring2_pose(t, row(data[2], k), row(data[3], k));
            let s = frames.scene(t, &car, &r2, points);
            ring1.extend(s.ring1_joints.iter().flat_map(|p| [p.x, p.y, p.z]));
            ring2.extend(s.ring2_joints.iter().flat_map(|p| [p.x, p.y, p.z]));
            for c in &s.cables {
                if c.is_empty() {
                    cables.extend(std::iter::repeat_n(f64::NAN, 3 * points));
                } else {
                    cables.extend(c.iter().flat_map(|p| [p.x, p.y, p.z]));
                }
            }
        }
        Ok((sys, ring1, ring2, cables))
    })?;
    let nc = sys.model.cables.len();
    let out = PyDict::new(py);
    let o = sys.design.car.translation.vector;
    out.set_item("origin", vec![o.x, o.y, o.z].into_pyarray(py))?;
    out.set_item(
        "ring1_joints",
        ring1.into_pyarray(py).reshape([rows, 6, 3])?,
    )?;
    out.set_item(
        "ring2_joints",
        ring2.into_pyarray(py).reshape([rows, 6, 3])?,
    )?;
    out.set_item(
        "cables",
        cables.into_pyarray(py).reshape([rows, nc, points, 3])?,
    )?;
    let anchors: Vec<f64> = sys
        .model
        .cables
        .iter()
        .flat_map(|c| [c.anchor.x, c.anchor.y, c.anchor.z])
        .collect();
    out.set_item("anchors", anchors.into_pyarray(py).reshape([nc, 3])?)?;
    let kinds: Vec<&str> = sys
        .model
        .cables
        .iter()
        .map(|c| match c.kind {
            stewart_suspension::cable::CableKind::Suspension => "suspension",
            stewart_suspension::cable::CableKind::Stabilizing => "stabilizing",
        })
        .collect();
    out.set_item("cable_kinds", kinds)?;
    Ok(out)
}
