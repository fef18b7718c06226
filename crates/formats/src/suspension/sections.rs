//! The sections of a suspension scenario as read: [`read_sections`] reads the file's tables
//! one stage each ([`super::tables`]), in the order of the format, each present one
//! finished and validated alone; [`Sections::complete`] then asks for a full scenario.

use super::tables;
use crate::error::Result;
use crate::names::opt_name;
use crate::reader::Doc;
use stewart_kinematics::Geometry;
use stewart_suspension::config::{
    ActuatorSpec, BaseMotionSpec, CableDynamicsSpec, CableSpec, CarSpec, ControlSpec,
    EnvironmentSpec, LegsSpec, MountSpec, PlatformSpec, Scenario, SensorSpec, SimulationSpec,
    WindSpec,
};
use stewart_suspension::tracking::TrackingSpec;

/// The sections of a scenario file as read, each present one validated.
#[derive(Clone)]
pub(crate) struct Sections {
    pub(crate) name: Option<String>,
    pub(crate) geometry: Geometry,
    pub(crate) environment: Option<EnvironmentSpec>,
    pub(crate) car: Option<CarSpec>,
    pub(crate) platform: Option<PlatformSpec>,
    pub(crate) mount: Option<MountSpec>,
    pub(crate) legs: Option<LegsSpec>,
    pub(crate) cables: Option<Vec<CableSpec>>,
    pub(crate) wind: Option<WindSpec>,
    pub(crate) sensor: Option<SensorSpec>,
    pub(crate) actuator: Option<ActuatorSpec>,
    pub(crate) control: Option<ControlSpec>,
    pub(crate) simulation: Option<SimulationSpec>,
    pub(crate) base_motion: Option<BaseMotionSpec>,
    pub(crate) tracking: Option<TrackingSpec>,
    /// `[cable_dynamics]`, or its defaults.
    pub(crate) cable_dynamics: CableDynamicsSpec,
    /// Line of `legs.massless` (or of `[legs]`).
    pub(crate) legs_massless_line: Option<usize>,
}

impl Sections {
    /// Every section of a full scenario, or an error naming the first missing one.
    pub(crate) fn complete(self, doc: &Doc) -> Result<Scenario> {
        fn need<T>(v: Option<T>, doc: &Doc, name: &str) -> Result<T> {
            v.ok_or_else(|| doc.error(None, format!("missing table [{name}]")))
        }
        Ok(Scenario {
            geometry: self.geometry,
            environment: need(self.environment, doc, "environment")?,
            car: need(self.car, doc, "car")?,
            platform: need(self.platform, doc, "platform")?,
            mount: need(self.mount, doc, "mount")?,
            legs: need(self.legs, doc, "legs")?,
            cables: need(self.cables, doc, "[cables]")?,
            cable_dynamics: self.cable_dynamics,
            wind: need(self.wind, doc, "wind")?,
            sensor: need(self.sensor, doc, "sensor")?,
            actuator: need(self.actuator, doc, "actuator")?,
            control: need(self.control, doc, "control")?,
            simulation: need(self.simulation, doc, "simulation")?,
            base_motion: self.base_motion,
            tracking: self.tracking,
        })
    }

    /// Whether every required section is there.
    pub(crate) fn is_complete(&self) -> bool {
        self.environment.is_some()
            && self.car.is_some()
            && self.platform.is_some()
            && self.mount.is_some()
            && self.legs.is_some()
            && self.cables.is_some()
            && self.wind.is_some()
            && self.sensor.is_some()
            && self.actuator.is_some()
            && self.control.is_some()
            && self.simulation.is_some()
    }
}

/// Reads every table of a scenario file, stage by stage: `name`, `[robot]`, the sections
/// of `stewart_suspension::config` in their order, then the top level is finished (an
/// unknown table is named after every known one was read).
pub(crate) fn read_sections(doc: &Doc) -> Result<Sections> {
    let mut root = doc.root();
    let name = opt_name(&mut root, "name")?;
    let geometry = tables::robot(&mut root)?;
    let environment = tables::environment(&mut root)?;
    let car = tables::car(&mut root)?;
    let platform = tables::platform(&mut root)?;
    let mount = tables::mount(&mut root)?;
    let (legs, legs_massless_line) = tables::legs(&mut root)?;
    let cables = tables::cables(&mut root)?;
    let wind = tables::wind(&mut root)?;
    let sensor = tables::sensor(&mut root)?;
    let actuator = tables::actuator(&mut root)?;
    let control = tables::control(&mut root)?;
    let simulation = tables::simulation(&mut root)?;
    let cable_dynamics = tables::cable_dynamics(&mut root)?;
    let base_motion = tables::base_motion(&mut root)?;
    let tracking = tables::tracking(&mut root)?;
    root.finish()?;
    Ok(Sections {
        name,
        geometry,
        environment,
        car,
        platform,
        mount,
        legs,
        cables,
        wind,
        sensor,
        actuator,
        control,
        simulation,
        base_motion,
        tracking,
        cable_dynamics,
        legs_massless_line,
    })
}
