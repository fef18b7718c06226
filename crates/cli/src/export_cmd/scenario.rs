//! Masses and gravity of a scenario file for the export: the geometry under `[robot]`,
//! ring 2 from `[platform]`, the legs from `[legs]`, ring 1 (with what it is bolted to)
//! from `[car]` placed by `[mount]`, gravity from `[environment]`. Missing sections take
//! the documented defaults of `stewart_mjcf::MassModel::default_for`; other sections (for
//! other commands) are ignored.

use crate::builtin_scenarios;
use crate::error::{CliError, CliResult};
use crate::files;
use crate::geometry_file::parse_geometry;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::de::DeserializeOwned;
use std::path::Path;
use stewart_mjcf::{LegBody, MassModel, Model, RigidInertia, STANDARD_GRAVITY};
use stewart_suspension::config::{CarSpec, EnvironmentSpec, LegsSpec, MountSpec, PlatformSpec};

/// The model of the scenario at `name` (a file, or a built-in name), and its origin.
pub fn load(name: &str) -> CliResult<(Model, String)> {
    let path = Path::new(name);
    if !path.exists() {
        if let Some(text) = builtin_scenarios::find(&builtin_scenarios::SUSPENSION, name) {
            let origin = builtin_scenarios::origin(name);
            return Ok((parse(text, &origin)?, origin));
        }
    }
    let origin = path.display().to_string();
    Ok((parse(&files::read_text(path)?, &origin)?, origin))
}

fn section<T: DeserializeOwned>(
    table: &toml::Table,
    key: &str,
    origin: &str,
) -> CliResult<Option<T>> {
    match table.get(key) {
        None => Ok(None),
        Some(v) => v
            .clone()
            .try_into()
            .map(Some)
            .map_err(|e: toml::de::Error| {
                CliError::input(format!("{origin}: [{key}]: {}", e.message().trim()))
            }),
    }
}

/// Parses scenario text; `origin` names it in errors.
pub fn parse(text: &str, origin: &str) -> CliResult<Model> {
    let geometry = parse_geometry(text, origin)?;
    let table: toml::Table = files::parse_toml(text, origin)?;
    let defaults = MassModel::default_for(&geometry);
    let platform = section::<PlatformSpec>(&table, "platform", origin)?
        .map(|p| RigidInertia {
            mass: p.mass,
            com: Vector3::from(p.com),
            inertia: Matrix3::from_diagonal(&Vector3::from(p.inertia)),
        })
        .unwrap_or(defaults.platform);
    let (cylinder, rod) = match section::<LegsSpec>(&table, "legs", origin)? {
        None => (defaults.cylinder, defaults.rod),
        Some(l) if l.massless => {
            return Err(CliError::input(format!(
                "{origin}: legs.massless = true: a MuJoCo model needs the leg bodies' masses \
                 (set massless = false)"
            )))
        }
        Some(l) => (
            LegBody {
                mass: l.cylinder_mass,
                com_distance: l.cylinder_com,
                transverse: l.cylinder_inertia[0],
                axial: l.cylinder_inertia[1],
            },
            LegBody {
                mass: l.rod_mass,
                com_distance: l.rod_com,
                transverse: l.rod_inertia[0],
                axial: l.rod_inertia[1],
            },
        ),
    };
    // Ring 1's frame in the car frame; the car's axes are the world's at the design pose.
    let mount = section::<MountSpec>(&table, "mount", origin)?;
    let (mount_position, mount_rotation) = match &mount {
        None => (Vector3::zeros(), Rotation3::identity()),
        Some(m) => {
            check_finite(origin, "mount.position", &m.position)?;
            check_finite(origin, "mount.rpy_deg", &m.rpy_deg)?;
            let [r, p, y] = m.rpy_deg.map(f64::to_radians);
            (
                Vector3::from(m.position),
                Rotation3::from_euler_angles(r, p, y),
            )
        }
    };
    let base = match section::<CarSpec>(&table, "car", origin)? {
        None => defaults.base,
        Some(c) => {
            check_finite(origin, "car.inertia", &c.inertia)?;
            let to_ring1 = mount_rotation.inverse();
            let j = Matrix3::from_diagonal(&Vector3::from(c.inertia));
            RigidInertia {
                mass: c.mass,
                com: to_ring1 * (-mount_position),
                inertia: to_ring1.matrix() * j * mount_rotation.matrix(),
            }
        }
    };
    let g = section::<EnvironmentSpec>(&table, "environment", origin)?
        .map(|e| e.gravity)
        .unwrap_or(STANDARD_GRAVITY);
    if !g.is_finite() {
        return Err(CliError::input(format!(
            "{origin}: environment.gravity = {g} must be a finite number"
        )));
    }
    let gravity = mount_rotation.inverse() * Vector3::new(0.0, 0.0, -g);
    let masses = MassModel {
        platform,
        base,
        cylinder,
        rod,
    };
    Model::new(geometry, masses, gravity, stewart_mjcf::Base::Fixed)
        .map_err(|e| CliError::input(format!("{origin}: {e}")))
}

fn check_finite(origin: &str, field: &str, v: &[f64; 3]) -> CliResult {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(CliError::input(format!(
            "{origin}: {field}[{k}] = {} must be a finite number",
            v[k]
        ))),
    }
}
