//! Kinematics over arrays: IK with limits and margins, both FKs warm-started as
//! `stewart fk --batch` is, every assembly mode, the leg Jacobian and the singularity
//! measures. The work runs with the interpreter's lock released, in parallel blocks.

use crate::args;
use crate::arrays::{first_error, shape_text, write_matrix, write_pose7, Lengths, Poses};
use crate::error::{Fail, Res};
use crate::geometry::PyGeometry;
use numpy::{
    IntoPyArray, PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use stewart_kinematics::param::geometry::{self as declared, LEG_RADIUS, MAX_JOINT_ANGLE_DEG};
use stewart_kinematics::param::OutOfRange;
use stewart_kinematics::rows;
use stewart_kinematics::workspace::{margins, Limit, Limits};
use stewart_kinematics::{assembly, fk as kfk, Geometry, Isometry3};

/// Rows per parallel block of FK solves (four warm-started sequences, `fk::solve_block`):
/// the block of `stewart fk --batch`, so that the same rows give the same poses.
pub const BLOCK: usize = 1024;

fn slice<'a>(name: &str, a: &'a PyReadonlyArrayDyn<'_, f64>) -> Res<&'a [f64]> {
    a.as_slice().map_err(|_| {
        Fail::input(format!(
            "{name}: the array must be C-contiguous (numpy.ascontiguousarray)"
        ))
    })
}

fn array<'py, const D: usize>(
    py: Python<'py>,
    v: Vec<f64>,
    shape: [usize; D],
) -> PyResult<Bound<'py, PyAny>> {
    Ok(v.into_pyarray(py).reshape(shape.to_vec())?.into_any())
}

/// The limits of `stewart ik`'s options, checked with its messages.
/// `None` stands for the geometry's design limit, else `stewart ik`'s default (90°, 0.025 m).
fn ik_limits(
    g: &Geometry,
    max_joint_angle_deg: Option<f64>,
    leg_radius: Option<f64>,
    max_condition: f64,
) -> Res<Limits> {
    let input = |e: OutOfRange| Fail::input(e.to_string());
    let design = g.design_limits();
    let a = match max_joint_angle_deg {
        Some(a) => MAX_JOINT_ANGLE_DEG
            .named("max_joint_angle_deg")
            .check(a)
            .map_err(input)?
            .to_radians(),
        None => design
            .max_joint_angle
            .unwrap_or(stewart_kinematics::workspace::DEFAULT_MAX_JOINT_ANGLE),
    };
    let leg_radius = match leg_radius {
        Some(r) => LEG_RADIUS.named("leg_radius").check(r).map_err(input)?,
        None => design.leg_radius.unwrap_or(0.025),
    };
    let max_condition = declared::max_condition("max_condition", max_condition).map_err(input)?;
    Ok(Limits {
        stroke: g.limits(),
        max_joint_angle: Some(a),
        leg_radius: (leg_radius > 0.0).then_some(leg_radius),
        max_condition,
    })
}

/// Runs `f(row, out_row)` over every pose, in parallel blocks; the first bad row's error.
fn per_pose<const W: usize>(
    poses: &Poses<'_>,
    f: impl Fn(&Isometry3<f64>, &mut [f64]) + Sync,
) -> Res<Vec<f64>> {
    let mut out = vec![0.0; poses.n * W];
    let results: Vec<Res<()>> = out
        .par_chunks_mut(BLOCK * W)
        .enumerate()
        .map(|(b, chunk)| {
            for (i, row) in chunk.chunks_exact_mut(W).enumerate() {
                let p = poses.get(b * BLOCK + i)?;
                f(&p, row);
            }
            Ok(())
        })
        .collect();
    first_error(results)?;
    Ok(out)
}

#[derive(Clone, Copy, Default)]
struct IkDetail {
    feasible: bool,
    binding: i8,
    margin: [f64; 4],
    relative: [f64; 4],
    condition: f64,
    universal: [f64; 6],
    spherical: [f64; 6],
}

/// `ik(geometry, poses, details, max_joint_angle_deg, leg_radius, max_condition)` → dict
/// of arrays.
#[pyfunction]
///
/// `out`, when given, is a C-contiguous, writable float64 `(N, 6)` array that receives
/// the lengths and is returned as `lengths` (no new array is allocated for them).
///
/// The options are required here (the Python wrapper gives its defaults) and extracted by
/// `crate::args`, so that a wrong type is an `InputError` naming the keyword.
#[pyo3(signature = (geometry, poses, details, max_joint_angle_deg, leg_radius, max_condition, out = None))]
#[allow(clippy::too_many_arguments)]
pub fn ik<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    poses: PyReadonlyArrayDyn<'py, f64>,
    details: &Bound<'py, PyAny>,
    max_joint_angle_deg: &Bound<'py, PyAny>,
    leg_radius: &Bound<'py, PyAny>,
    max_condition: &Bound<'py, PyAny>,
    out: Option<Bound<'py, PyArrayDyn<f64>>>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let details = args::flag("details", details)?;
    let max_joint_angle_deg = args::opt_number("max_joint_angle_deg", Some(max_joint_angle_deg))?;
    let leg_radius = args::opt_number("leg_radius", Some(leg_radius))?;
    let max_condition = args::number("max_condition", max_condition)?;
    let limits = ik_limits(g, max_joint_angle_deg, leg_radius, max_condition)?;
    let shape = poses.shape().to_vec();
    let data = slice("poses", &poses)?;
    let p = Poses::new("poses", &shape, data, false)?;
    let n = p.n;
    let lengths_array: Bound<'py, PyArrayDyn<f64>> = match out {
        Some(a) => {
            if a.shape() != [n, 6] {
                return Err(Fail::input(format!(
                    "out: shape {} must be ({n}, 6), one row of leg lengths per pose",
                    shape_text(a.shape())
                ))
                .into());
            }
            if !a.is_c_contiguous() {
                return Err(Fail::input(
                    "out: the array must be C-contiguous float64 (numpy.empty((N, 6)))",
                )
                .into());
            }
            a
        }
        None => PyArrayDyn::<f64>::zeros(py, vec![n, 6], false),
    };
    let mut lengths_rw = lengths_array
        .try_readwrite()
        .map_err(|_| Fail::input("out: the array is not writable, or is in use"))?;
    let lengths = lengths_rw
        .as_slice_mut()
        .map_err(|_| Fail::input("out: the array must be C-contiguous"))?;
    let mut within = vec![false; n];
    let detail = py.detach(|| -> Res<_> {
        rows::ik_batch(g, p.layout(), p.data(), lengths, &mut within)
            .map_err(|e| p.batch_error(e))?;
        let detail: Vec<IkDetail> = if details {
            (0..n)
                .into_par_iter()
                .with_min_len(64)
                .map(|k| {
                    let pose = p.get(k).expect("checked above");
                    let m = margins(g, &limits, &pose);
                    let mut d = IkDetail {
                        feasible: m.feasible(),
                        binding: m.binding().map_or(-1, |l| l.index() as i8),
                        margin: [f64::NAN; 4],
                        relative: [f64::NAN; 4],
                        condition: stewart_kinematics::conditioning(g, &pose).condition_number,
                        ..Default::default()
                    };
                    for e in &m.entries {
                        let i = e.limit.index();
                        d.margin[i] = if e.limit == Limit::JointAngle {
                            e.margin.to_degrees()
                        } else {
                            e.margin
                        };
                        d.relative[i] = e.relative;
                    }
                    let a = stewart_kinematics::joint_angles(g, &pose);
                    d.universal = a.universal.map(f64::to_degrees);
                    d.spherical = a.spherical.map(f64::to_degrees);
                    d
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(detail)
    })?;
    drop(lengths_rw);
    let out = PyDict::new(py);
    out.set_item("lengths", lengths_array)?;
    out.set_item("within_limits", within.into_pyarray(py))?;
    if details {
        out.set_item(
            "feasible",
            detail
                .iter()
                .map(|d| d.feasible)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        out.set_item(
            "binding",
            detail
                .iter()
                .map(|d| d.binding)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        let margins_d = PyDict::new(py);
        let relative_d = PyDict::new(py);
        for l in Limit::ALL {
            if !limits.checks(l) {
                continue;
            }
            let i = l.index();
            margins_d.set_item(
                l.name(),
                detail
                    .iter()
                    .map(|d| d.margin[i])
                    .collect::<Vec<_>>()
                    .into_pyarray(py),
            )?;
            relative_d.set_item(
                l.name(),
                detail
                    .iter()
                    .map(|d| d.relative[i])
                    .collect::<Vec<_>>()
                    .into_pyarray(py),
            )?;
        }
        out.set_item("margins", margins_d)?;
        out.set_item("relative_margins", relative_d)?;
        out.set_item(
            "condition_number",
            detail
                .iter()
                .map(|d| d.condition)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        out.set_item(
            "universal_joint_angles_deg",
            array(
                py,
                detail.iter().flat_map(|d| d.universal).collect(),
                [n, 6],
            )?,
        )?;
        out.set_item(
            "spherical_joint_angles_deg",
            array(
                py,
                detail.iter().flat_map(|d| d.spherical).collect(),
                [n, 6],
            )?,
        )?;
    }
    Ok(out)
}

/// The method of `fk`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Method {
    Newton,
    Constraints,
}

/// `fk(geometry, lengths, guess, method)` → dict of arrays and the failures.
#[pyfunction]
///
/// The options are required here (the Python wrapper gives its defaults).
#[pyo3(signature = (geometry, lengths, guess, method, max_iterations, tolerance))]
pub fn fk<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    lengths: PyReadonlyArrayDyn<'py, f64>,
    guess: Option<PyReadonlyArrayDyn<'py, f64>>,
    method: &Bound<'py, PyAny>,
    max_iterations: &Bound<'py, PyAny>,
    tolerance: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let method = args::text("method", method)?;
    let max_iterations = args::integer("max_iterations", max_iterations, 1, 10_000)? as usize;
    let tolerance = args::number("tolerance", tolerance)?;
    let method = match method.as_str() {
        "newton" => Method::Newton,
        "constraints" => Method::Constraints,
        other => {
            return Err(Fail::input(format!(
                "method = {other:?} must be newton or constraints (every assembly mode: fk_all)"
            ))
            .into())
        }
    };
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(Fail::input(format!(
            "tolerance = {tolerance} must be a finite number > 0"
        ))
        .into());
    }
    let opts = kfk::NewtonOptions {
        tolerance,
        max_iterations,
    };
    let shape = lengths.shape().to_vec();
    let rows = Lengths::new("lengths", &shape, slice("lengths", &lengths)?)?;
    let n = rows.n;
    let guess_shape = guess.as_ref().map(|a| a.shape().to_vec());
    let guess_data = match &guess {
        Some(a) => Some(slice("guess", a)?),
        None => None,
    };
    let guesses = match (&guess_shape, guess_data) {
        (Some(s), Some(d)) => Some(Poses::new("guess", s, d, true)?),
        _ => None,
    };
    if let Some(gs) = &guesses {
        if !gs.single && gs.n != n {
            return Err(Fail::input(format!(
                "guess: {} poses for {n} rows of lengths (give one pose, or one per row)",
                gs.n
            ))
            .into());
        }
    }
    let first_guess = match &guesses {
        Some(gs) if gs.single => gs.get(0)?,
        _ => g.home_pose(),
    };
    let per_row = guesses.filter(|gs| !gs.single);
    let model = match method {
        Method::Constraints => {
            Some(kfk::ConstraintFk::new(g).map_err(|e| Fail::input(format!("geometry: {e}")))?)
        }
        Method::Newton => None,
    };
    let each = model
        .as_ref()
        .map(|m| move |l: &[f64; 6], guess: &Isometry3<f64>| m.solve(l, guess, &opts));
    let solver = match &each {
        Some(solve) => kfk::BlockSolver::Each(solve),
        None => kfk::BlockSolver::Newton(opts),
    };
    let blocks: Vec<Res<Vec<Result<kfk::FkSolution, String>>>> = py.detach(|| {
        (0..n.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let range = b * BLOCK..((b + 1) * BLOCK).min(n);
                let mut parsed = Vec::with_capacity(range.len());
                for k in range.clone() {
                    let lengths = rows.get(k, g)?;
                    let guess = match &per_row {
                        Some(gs) => Some(gs.get(k)?),
                        None => None,
                    };
                    parsed.push(kfk::BatchRow { lengths, guess });
                }
                // The binary's batch: the same blocks, bit for bit.
                let mut out = Vec::with_capacity(parsed.len());
                kfk::solve_block(g, &first_guess, &parsed, solver, &mut out);
                Ok(out
                    .into_iter()
                    .map(|r| r.map_err(|e| e.to_string()))
                    .collect())
            })
            .collect()
    });
    let blocks = first_error(blocks)?;
    let mut pose7 = vec![f64::NAN; n * 7];
    let mut matrix = vec![f64::NAN; n * 16];
    let mut residual = vec![f64::NAN; n];
    let mut iterations = vec![-1i64; n];
    let mut success = vec![false; n];
    let failures = pyo3::types::PyList::empty(py);
    for (k, r) in blocks.into_iter().flatten().enumerate() {
        match r {
            Ok(s) => {
                write_pose7(&mut pose7[7 * k..7 * k + 7], &s.pose);
                write_matrix(&mut matrix[16 * k..16 * k + 16], &s.pose);
                residual[k] = s.residual;
                iterations[k] = s.iterations as i64;
                success[k] = true;
            }
            Err(e) => failures.append((k, e))?,
        }
    }
    let out = PyDict::new(py);
    out.set_item("pose", array(py, pose7, [n, 7])?)?;
    out.set_item("matrix", array(py, matrix, [n, 4, 4])?)?;
    out.set_item("residual", residual.into_pyarray(py))?;
    out.set_item("iterations", iterations.into_pyarray(py))?;
    out.set_item("success", success.into_pyarray(py))?;
    out.set_item("failures", failures)?;
    Ok(out)
}

/// `fk_all(geometry, lengths)` → every real assembly mode of every row, flattened.
#[pyfunction]
pub fn fk_all<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    lengths: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let shape = lengths.shape().to_vec();
    let rows = Lengths::new("lengths", &shape, slice("lengths", &lengths)?)?;
    let n = rows.n;
    let parsed: Vec<[f64; 6]> = (0..n).map(|k| rows.get(k, g)).collect::<Res<_>>()?;
    let o = assembly::AllOptions {
        parallel: false,
        ..Default::default()
    };
    let solved: Vec<Result<assembly::AllSolutions, String>> = py.detach(|| {
        parsed
            .par_iter()
            .map(|l| {
                assembly::solve_all(g.base(), g.platform(), l, &o)
                    .map_err(|e| e.to_string())
                    .and_then(|all| all.require_real().map_err(|e| e.to_string()))
            })
            .collect()
    });
    let (mut row, mut mode, mut pose7, mut matrix, mut residual, mut iterations) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut count = vec![0i64; n];
    let mut finite = vec![0i64; n];
    let failures = pyo3::types::PyList::empty(py);
    for (k, r) in solved.into_iter().enumerate() {
        match r {
            Ok(all) => {
                count[k] = all.real.len() as i64;
                finite[k] = all.finite_solutions as i64;
                for (m, s) in all.real.iter().enumerate() {
                    row.push(k as i64);
                    mode.push(m as i64);
                    let mut p = [0.0; 7];
                    write_pose7(&mut p, &s.pose);
                    pose7.extend_from_slice(&p);
                    let mut h = [0.0; 16];
                    write_matrix(&mut h, &s.pose);
                    matrix.extend_from_slice(&h);
                    residual.push(s.residual);
                    iterations.push(s.iterations as i64);
                }
            }
            Err(e) => failures.append((k, e))?,
        }
    }
    let m = row.len();
    let out = PyDict::new(py);
    out.set_item("row", row.into_pyarray(py))?;
    out.set_item("mode", mode.into_pyarray(py))?;
    out.set_item("pose", array(py, pose7, [m, 7])?)?;
    out.set_item("matrix", array(py, matrix, [m, 4, 4])?)?;
    out.set_item("residual", residual.into_pyarray(py))?;
    out.set_item("iterations", iterations.into_pyarray(py))?;
    out.set_item("modes", count.into_pyarray(py))?;
    out.set_item("finite_solutions", finite.into_pyarray(py))?;
    out.set_item("failures", failures)?;
    Ok(out)
}

fn read_poses<'a>(poses: &'a PyReadonlyArrayDyn<'_, f64>, shape: &'a [usize]) -> Res<Poses<'a>> {
    Poses::new("poses", shape, slice("poses", poses)?, false)
}

/// `jacobian(geometry, poses)` → `(N, 6, 6)` leg Jacobians (rows `[u_iᵀ, (R b_i × u_i)ᵀ]`).
#[pyfunction]
pub fn jacobian<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    poses: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let g = &geometry.g;
    let shape = poses.shape().to_vec();
    let p = read_poses(&poses, &shape)?;
    let v = py.detach(|| {
        per_pose::<36>(&p, |pose, out| {
            let j = stewart_kinematics::jacobian(g, pose);
            for r in 0..6 {
                for c in 0..6 {
                    out[6 * r + c] = j[(r, c)];
                }
            }
        })
    })?;
    array(py, v, [p.n, 6, 6])
}

/// `conditioning(geometry, poses)` → determinant and dimensionless condition number.
#[pyfunction]
pub fn conditioning<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    poses: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let shape = poses.shape().to_vec();
    let p = read_poses(&poses, &shape)?;
    let v = py.detach(|| {
        per_pose::<2>(&p, |pose, out| {
            let c = stewart_kinematics::conditioning(g, pose);
            out[0] = c.determinant;
            out[1] = c.condition_number;
        })
    })?;
    let out = PyDict::new(py);
    out.set_item("determinant", column(py, &v, 2, 0))?;
    out.set_item("condition_number", column(py, &v, 2, 1))?;
    Ok(out)
}

fn column<'py>(py: Python<'py>, v: &[f64], width: usize, c: usize) -> Bound<'py, PyArray1<f64>> {
    v.chunks_exact(width)
        .map(|r| r[c])
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

/// `joint_angles(geometry, poses)` → the angles at both joints of every leg, degrees.
#[pyfunction]
pub fn joint_angles<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    poses: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let shape = poses.shape().to_vec();
    let p = read_poses(&poses, &shape)?;
    let v = py.detach(|| {
        per_pose::<12>(&p, |pose, out| {
            let a = stewart_kinematics::joint_angles(g, pose);
            for i in 0..6 {
                out[i] = a.universal[i].to_degrees();
                out[6 + i] = a.spherical[i].to_degrees();
            }
        })
    })?;
    let n = p.n;
    let (mut u, mut s) = (Vec::with_capacity(6 * n), Vec::with_capacity(6 * n));
    for r in v.chunks_exact(12) {
        u.extend_from_slice(&r[..6]);
        s.extend_from_slice(&r[6..]);
    }
    let out = PyDict::new(py);
    out.set_item("universal_deg", array(py, u, [n, 6])?)?;
    out.set_item("spherical_deg", array(py, s, [n, 6])?)?;
    Ok(out)
}

/// `phi_q(geometry, poses)` → the singularity measures of the 49×49 constraint Jacobian
/// φ_q of the seed's 7-body model at each pose.
#[pyfunction]
pub fn phi_q<'py>(
    py: Python<'py>,
    geometry: &PyGeometry,
    poses: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = &geometry.g;
    let shape = poses.shape().to_vec();
    let p = read_poses(&poses, &shape)?;
    let model = kfk::ConstraintFk::new(g).map_err(|e| Fail::input(format!("geometry: {e}")))?;
    let v = py.detach(|| -> Res<Vec<f64>> {
        let results: Vec<Res<[f64; 5]>> = (0..p.n)
            .into_par_iter()
            .with_min_len(16)
            .map(|k| {
                let pose = p.get(k)?;
                let q = model
                    .model()
                    .initial_q(&pose)
                    .map_err(|e| Fail::compute(format!("poses: row {k}: {e}")))?;
                let s = model.singularity(&q);
                Ok([
                    s.determinant,
                    s.log10_abs_det,
                    s.condition_number,
                    s.scaled_condition_number,
                    s.min_singular_value,
                ])
            })
            .collect();
        Ok(first_error(results)?.into_iter().flatten().collect())
    })?;
    let out = PyDict::new(py);
    for (c, name) in [
        "determinant",
        "log10_abs_det",
        "condition_number",
        "scaled_condition_number",
        "min_singular_value",
    ]
    .iter()
    .enumerate()
    {
        out.set_item(*name, column(py, &v, 5, c))?;
    }
    Ok(out)
}
