//! `stewart.Geometry`: the joint layout and actuator limits of a robot.

use crate::error::{Fail, Res};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods, ToPyArray,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use stewart_kinematics::{builtin_cpr, Geometry, LegLimits, Vector3};

/// A robot's joints and actuator limits (the library's `Geometry`).
#[pyclass(name = "Geometry", module = "stewart._native", frozen)]
#[derive(Clone, Debug)]
pub struct PyGeometry {
    /// The validated geometry.
    pub g: Geometry,
    /// Where it came from, for messages and `repr`.
    pub origin: String,
}

fn joints(name: &str, a: &PyReadonlyArray2<'_, f64>) -> Res<[Vector3<f64>; 6]> {
    let shape = a.shape();
    if shape != [6, 3] {
        return Err(Fail::input(format!(
            "{name}: shape {:?} must be (6, 3): six joints x, y, z in metres",
            shape
        )));
    }
    let v = a.as_array().iter().copied().collect::<Vec<f64>>();
    Ok(std::array::from_fn(|i| {
        Vector3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2])
    }))
}

#[pymethods]
impl PyGeometry {
    /// The built-in climbing robot.
    #[staticmethod]
    fn builtin() -> Self {
        PyGeometry {
            g: builtin_cpr(),
            origin: "built-in robot".into(),
        }
    }

    /// A geometry file (TOML), read as `stewart --geometry` reads it.
    #[staticmethod]
    fn from_toml(path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path = PathBuf::from(crate::args::path("path", path)?);
        let g = stewart_formats::geometry::load(&path).map_err(Fail::from)?;
        Ok(PyGeometry {
            g,
            origin: path.display().to_string(),
        })
    }

    /// Geometry text in the TOML form of a geometry file; `origin` names it in messages.
    #[staticmethod]
    fn from_toml_str(text: &Bound<'_, PyAny>, origin: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = crate::args::text("text", text)?;
        let origin = crate::args::text("origin", origin)?;
        Self::parse(&text, &origin)
    }

    /// The keys of a geometry file as a dict (written as TOML and read as the file is).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>, origin: &Bound<'_, PyAny>) -> PyResult<Self> {
        let origin = crate::args::text("origin", origin)?;
        if !d.is_instance_of::<PyDict>() {
            return Err(Fail::input(format!(
                "d = {} must be a dict, not {}",
                crate::args::shown(d),
                crate::args::type_name(d)
            ))
            .into());
        }
        let text = crate::toml_value::dict_to_toml(d)?;
        Self::parse(&text, &origin)
    }

    /// Six universal joints `base` (ring 1) and six spherical joints `platform` (ring 2)
    /// as `(6, 3)` arrays, m, and optional actuator limits (both or neither), m.
    #[staticmethod]
    #[pyo3(signature = (base, platform, min_length = None, max_length = None))]
    fn from_joints(
        base: PyReadonlyArray2<'_, f64>,
        platform: PyReadonlyArray2<'_, f64>,
        min_length: Option<&Bound<'_, PyAny>>,
        max_length: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let a = joints("base", &base)?;
        let b = joints("platform", &platform)?;
        let min_length = crate::args::opt_number("min_length", min_length)?;
        let max_length = crate::args::opt_number("max_length", max_length)?;
        let limits = match (min_length, max_length) {
            (None, None) => None,
            (Some(min), Some(max)) => {
                if !(min.is_finite() && min > 0.0) {
                    return Err(Fail::input(format!(
                        "min_length = {min} must be a finite number > 0 (m)"
                    ))
                    .into());
                }
                if !(max.is_finite() && max > min) {
                    return Err(Fail::input(format!(
                        "max_length = {max} must be a finite number > min_length = {min} (m)"
                    ))
                    .into());
                }
                Some(LegLimits::new(min, max).map_err(|e| Fail::input(format!("actuators: {e}")))?)
            }
            _ => {
                return Err(Fail::input(
                    "actuators: give both min_length and max_length, or neither",
                )
                .into())
            }
        };
        let g = Geometry::new(a, b, limits).map_err(|e| Fail::input(format!("joints: {e}")))?;
        Ok(PyGeometry {
            g,
            origin: "joints".into(),
        })
    }

    /// Ring 1's universal joints `a_i`, `(6, 3)`, m.
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        joints_array(py, self.g.base())
    }

    /// Ring 2's spherical joints `b_i`, `(6, 3)`, m.
    #[getter]
    fn platform<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        joints_array(py, self.g.platform())
    }

    /// `(min_length, max_length)`, m, or `None` when the geometry has no limits.
    #[getter]
    fn limits(&self) -> Option<(f64, f64)> {
        self.g.limits().map(|l| (l.min, l.max))
    }

    /// The home pose as a `(7,)` array `[x, y, z, qw, qx, qy, qz]`.
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut v = [0.0; 7];
        crate::arrays::write_pose7(&mut v, &self.g.home_pose());
        v.to_pyarray(py)
    }

    /// The characteristic length that makes the Jacobian dimensionless, m.
    #[getter]
    fn characteristic_length(&self) -> f64 {
        self.g.characteristic_length()
    }

    /// Where the geometry came from.
    #[getter]
    fn origin(&self) -> &str {
        &self.origin
    }

    /// The geometry as the text of a geometry file (`[joints]`, `[actuators]`), exact:
    /// every number in its shortest form that reads back as the same float64.
    fn to_toml(&self) -> String {
        geometry_toml(&self.g)
    }

    fn __repr__(&self) -> String {
        match self.g.limits() {
            Some(l) => format!(
                "Geometry(origin={:?}, limits=({}, {}))",
                self.origin, l.min, l.max
            ),
            None => format!("Geometry(origin={:?}, limits=None)", self.origin),
        }
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.g.base() == other.g.base()
            && self.g.platform() == other.g.platform()
            && self.g.limits() == other.g.limits()
    }

    /// Pickling (for process pools and distributed executors): the exact TOML text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let f = py.get_type::<PyGeometry>().getattr("from_toml_str")?;
        Ok((f, (geometry_toml(&self.g), self.origin.clone())))
    }
}

impl PyGeometry {
    /// Geometry text read as a geometry file is.
    fn parse(text: &str, origin: &str) -> PyResult<Self> {
        let g = stewart_formats::geometry::parse(text, origin).map_err(Fail::from)?;
        Ok(PyGeometry {
            g,
            origin: origin.to_string(),
        })
    }
}

fn joints_array<'py>(py: Python<'py>, j: &[Vector3<f64>; 6]) -> Bound<'py, PyArray2<f64>> {
    let v: Vec<f64> = j.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    numpy::PyArray1::from_vec(py, v)
        .reshape([6, 3])
        .expect("18 values make a (6, 3) array")
}

/// The TOML text of a geometry file for `g`.
pub fn geometry_toml(g: &Geometry) -> String {
    let row = |p: &Vector3<f64>| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z);
    let list = |j: &[Vector3<f64>; 6]| {
        let rows: Vec<String> = j.iter().map(row).collect();
        rows.join(", ")
    };
    let mut s = format!(
        "[joints]\nbase = [{}]\nplatform = [{}]\n",
        list(g.base()),
        list(g.platform())
    );
    if let Some(l) = g.limits() {
        s.push_str(&format!(
            "[actuators]\nmin_length = {:?}\nmax_length = {:?}\n",
            l.min, l.max
        ));
    }
    s
}
