//! `stewart._native`: the extension module of the `stewart` Python package.
//!
//! A thin layer over the library crates: conversions between numpy arrays and the
//! library's types, and the same validation and messages as the `stewart` binary. Every
//! batch runs with the interpreter's lock released. The Python package (`python/stewart`)
//! wraps these functions with its result types, docstrings and stubs.

#![warn(missing_docs)]

mod args;
mod arrays;
mod error;
mod geometry;
mod kinematics;
mod simulations;
mod toml_value;

use pyo3::prelude::*;

/// The module `stewart._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<geometry::PyGeometry>()?;
    m.add_function(wrap_pyfunction!(kinematics::ik, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::fk, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::fk_all, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::conditioning, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::joint_angles, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::phi_q, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::climb, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::climb_scene, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::suspension_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::suspension, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::suspension_view, m)?)?;
    m.add_function(wrap_pyfunction!(simulations::export_mjcf, m)?)?;
    m.add_function(wrap_pyfunction!(toml_value::to_toml, m)?)?;
    m.add(
        "DEFAULT_SINGULAR_CONDITION",
        stewart_kinematics::DEFAULT_SINGULAR_CONDITION,
    )?;
    m.add("MAX_SIZE", stewart_kinematics::MAX_SIZE)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
