//! Reading numpy data: poses as `(N, 7)` position + quaternion `[w, x, y, z]` rows or
//! `(N, 4, 4)` homogeneous matrices, leg lengths as `(N, 6)` rows, each checked as the
//! binary checks its input (finite numbers, magnitudes of at most `MAX_SIZE`, lengths
//! `> 0`), with the array's name and the row (from 0) in the message.

use crate::error::{Fail, Res};
use stewart_kinematics::fmt::number;
use stewart_kinematics::rows;
use stewart_kinematics::Isometry3;

pub use stewart_kinematics::rows::PoseLayout as Layout;

/// An array of poses, read lazily row by row.
#[derive(Clone, Copy, Debug)]
pub struct Poses<'a> {
    name: &'a str,
    data: &'a [f64],
    layout: Layout,
    /// Number of poses.
    pub n: usize,
    /// Whether one unbatched pose (`(7,)` or `(4, 4)`) was given.
    pub single: bool,
}

/// A shape as numpy prints it: `(3,)`, `(2, 6)`.
pub fn shape_text(shape: &[usize]) -> String {
    let inner: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if inner.len() == 1 {
        format!("({},)", inner[0])
    } else {
        format!("({})", inner.join(", "))
    }
}

impl<'a> Poses<'a> {
    /// Poses of `shape` over `data` (C order); `allow_single` admits `(7,)` and `(4, 4)`.
    pub fn new(name: &'a str, shape: &[usize], data: &'a [f64], allow_single: bool) -> Res<Self> {
        let (layout, n, single) = match shape {
            [n, 7] => (Layout::Quaternion, *n, false),
            [n, 4, 4] => (Layout::Matrix, *n, false),
            [7] if allow_single => (Layout::Quaternion, 1, true),
            [4, 4] if allow_single => (Layout::Matrix, 1, true),
            _ => {
                return Err(Fail::input(format!(
                    "{name}: shape {} must be (N, 7) (x, y, z, qw, qx, qy, qz) or (N, 4, 4) (homogeneous matrices){}",
                    shape_text(shape),
                    if allow_single {
                        ", or one pose (7,) or (4, 4)"
                    } else {
                        "; one pose is (1, 7) or (1, 4, 4)"
                    }
                )))
            }
        };
        Ok(Poses {
            name,
            data,
            layout,
            n,
            single,
        })
    }

    /// The layout of the rows.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The flat data, `n` rows of the layout's width.
    pub fn data(&self) -> &'a [f64] {
        self.data
    }

    /// The pose of row `k`, checked.
    pub fn get(&self, k: usize) -> Res<Isometry3<f64>> {
        let w = self.layout.width();
        rows::pose_from_row(self.layout, &self.data[w * k..w * k + w])
            .map_err(|e| Fail::input(format!("{}: row {k}: {e}", self.name)))
    }

    /// The error of `ik_batch` as the binding's message.
    pub fn batch_error(&self, e: rows::BatchError) -> Fail {
        Fail::input(format!("{}: {e}", self.name))
    }
}

/// Leg lengths `(N, 6)`.
#[derive(Clone, Copy, Debug)]
pub struct Lengths<'a> {
    name: &'a str,
    data: &'a [f64],
    /// Number of rows.
    pub n: usize,
}

impl<'a> Lengths<'a> {
    /// Lengths of `shape` over `data`.
    pub fn new(name: &'a str, shape: &[usize], data: &'a [f64]) -> Res<Self> {
        match shape {
            [n, 6] => Ok(Lengths { name, data, n: *n }),
            _ => Err(Fail::input(format!(
                "{name}: shape {} must be (N, 6) (leg lengths l1..l6, m); one row is (1, 6)",
                shape_text(shape)
            ))),
        }
    }

    /// Row `k`, checked as a row of `stewart fk --batch` is (finite, > 0, at most
    /// `MAX_SIZE`) and against the geometry's actuator limits.
    pub fn get(&self, k: usize, g: &stewart_kinematics::Geometry) -> Res<[f64; 6]> {
        let v = &self.data[6 * k..6 * k + 6];
        let name = self.name;
        let row = stewart_formats::batch::row_from_values(v)
            .map_err(|e| Fail::input(format!("{name}: row {k}: {e}")))?;
        if let Some(lim) = g.limits() {
            if let Some((i, l)) = row
                .lengths
                .iter()
                .enumerate()
                .find(|(_, l)| !lim.contains(**l))
            {
                return Err(Fail::input(format!(
                    "{name}: row {k}: l{} = {} m is outside the actuator limits [{}, {}] m",
                    i + 1,
                    number(*l),
                    lim.min,
                    lim.max
                )));
            }
        }
        Ok(row.lengths)
    }
}

/// Writes `p` as `[x, y, z, qw, qx, qy, qz]` (`qw ≥ 0`).
pub fn write_pose7(out: &mut [f64], p: &Isometry3<f64>) {
    let t = p.translation.vector;
    let e = stewart_kinematics::pose::euler_parameters(&p.rotation);
    out[..3].copy_from_slice(&[t.x, t.y, t.z]);
    out[3..7].copy_from_slice(&e);
}

/// Writes `p` as a row-major homogeneous 4×4 matrix.
pub fn write_matrix(out: &mut [f64], p: &Isometry3<f64>) {
    let m = p.to_homogeneous();
    for i in 0..4 {
        for j in 0..4 {
            out[4 * i + j] = m[(i, j)];
        }
    }
}

/// The first error of `results`, chunk by chunk in row order.
pub fn first_error<T>(results: Vec<Res<T>>) -> Res<Vec<T>> {
    results.into_iter().collect()
}
