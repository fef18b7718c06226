//! `solve_all`: track the 40 paths, retry with a new `γ` if needed, classify, polish.

use super::bundle::track_all_then;
use super::classify::Study;
use super::error::AssemblyError;
use super::gamma::gamma;
use super::options::AllOptions;
use super::path::ParameterPath;
use super::polish::{condition_number, polish};
use super::scaling::Scaled;
use super::solution::{AllSolutions, AssemblyMode};
use super::start::{StartSystem, GENERIC_SOLUTION_COUNT};
use super::study::Point;
use super::tracker::PathEnd;
use nalgebra::{Isometry3, Vector3};

/// Two endpoints closer than this, relative to `1 + |x|` in patch coordinates, are one
/// solution.
const SAME_ENDPOINT: f64 = 1e-8;

/// Every assembly mode of a 6-6 platform with joints `base` (`a_i`, ring-1 frame),
/// `platform` (`b_i`, ring-2 frame) and leg lengths `lengths`.
///
/// See the [module documentation](super) for the method. Errors name the offending
/// input; a geometry whose modes form a continuum (collinear joints, duplicate legs) is
/// refused rather than answered wrongly.
///
/// By default the paths are tracked with fused multiply-add on processors that have it
/// ([`super::tracker::TrackSettings::fused_multiply_add`]): the modes are the same
/// everywhere, their last bits may differ from one processor to another.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use stewart_kinematics::assembly::{solve_all, AllOptions};
///
/// let base = [[0.9, 0.1, 0.0], [0.2, 0.8, 0.1], [-0.7, 0.5, 0.0],
///             [-0.6, -0.6, -0.1], [0.1, -0.9, 0.0], [0.8, -0.3, 0.1]]
///     .map(|p| Vector3::from(p));
/// let platform = [[0.5, 0.2, 0.0], [-0.1, 0.5, 0.1], [-0.4, 0.1, 0.0],
///                 [-0.3, -0.4, 0.0], [0.2, -0.5, -0.1], [0.4, -0.1, 0.0]]
///     .map(|p| Vector3::from(p));
/// let pose = Isometry3::new(Vector3::new(0.05, -0.02, 0.7), Vector3::new(0.1, -0.05, 0.2));
/// let lengths = std::array::from_fn(|i| (pose * nalgebra::Point3::from(platform[i])
///     - nalgebra::Point3::from(base[i])).norm());
///
/// let all = solve_all(&base, &platform, &lengths, &AllOptions::default()).unwrap();
/// assert_eq!(all.finite_solutions, 40);
/// assert!(all.real.iter().all(|m| m.residual <= 1e-12));
/// let found = all.real.iter().any(|m| {
///     (m.pose.translation.vector - pose.translation.vector).norm() < 1e-9
///         && m.pose.rotation.angle_to(&pose.rotation) < 1e-9
/// });
/// assert!(found);
/// ```
pub fn solve_all(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    opts: &AllOptions,
) -> Result<AllSolutions, AssemblyError> {
    opts.validate()?;
    let scaled = Scaled::new(base, platform, lengths)?;
    let target = scaled.params();
    let start = StartSystem::builtin();
    let settings = opts.tracking;

    // Each endpoint is classified and, when real, polished (a Newton polish and an SVD) by
    // the thread that tracked its path, as soon as the path ends.
    let classify = |x: &Point| -> Option<Endpoint> {
        let study = Study::from_point(&start.patch, x)?;
        if study.relative_imaginary() <= opts.imaginary_tolerance {
            let (q, t) = study.real_pose();
            let guess = scaled.unscale(&q, &t);
            let (pose, residual, iterations) = polish(base, platform, lengths, &guess);
            if residual <= opts.residual_tolerance {
                let condition_number = condition_number(base, platform, lengths, &pose);
                return Some(Endpoint::Real(AssemblyMode {
                    pose,
                    residual,
                    iterations,
                    condition_number,
                }));
            }
        }
        Some(Endpoint::Complex(Box::new(study)))
    };

    let mut found: Vec<(Point, Option<Endpoint>)> = Vec::with_capacity(GENERIC_SOLUTION_COUNT);
    let mut paths_failed = 0;
    let mut paths_diverged = 0;
    let mut attempts = 0;
    while attempts < opts.max_attempts && found.len() < GENERIC_SOLUTION_COUNT {
        let path = ParameterPath::new(&start.params, &target, gamma(opts.gamma_seed, attempts));
        attempts += 1;
        // Endpoints an earlier run already found are not classified again.
        let classify_new = |end: &PathEnd| match end {
            PathEnd::Finite { x, .. } if is_new(&found, x) => classify(x),
            _ => None,
        };
        let ends = track_all_then(
            &path,
            &start.patch,
            &start.solutions,
            &settings,
            opts.parallel,
            classify_new,
        );
        let mut clean = true;
        let mut this_run: Vec<(Point, Option<Endpoint>)> =
            Vec::with_capacity(GENERIC_SOLUTION_COUNT);
        paths_diverged = 0;
        for (end, endpoint) in ends {
            match end {
                PathEnd::Finite { x, .. } => {
                    if is_new(&this_run, &x) {
                        this_run.push((x, endpoint));
                    } else {
                        clean = false;
                    }
                }
                PathEnd::Diverged { .. } => paths_diverged += 1,
                PathEnd::Failed { .. } => {
                    paths_failed += 1;
                    clean = false;
                }
            }
        }
        // At most 40 isolated solutions exist, counted with multiplicity: once 40 are
        // known, a later run's point is one of them, approximated differently (a double
        // root is only fixed to about 1e-7 and moves with `γ`).
        for (x, endpoint) in this_run {
            if found.len() < GENERIC_SOLUTION_COUNT && is_new(&found, &x) {
                found.push((x, endpoint));
            }
        }
        if clean {
            break;
        }
    }

    // Real modes in order, without duplicate poses.
    let mut real: Vec<AssemblyMode> = Vec::new();
    let mut complex = Vec::new();
    let finite_solutions = found.len();
    for e in found.into_iter().filter_map(|(_, e)| e) {
        match e {
            Endpoint::Real(mode) => {
                if !real
                    .iter()
                    .any(|m| same_pose(&m.pose, &mode.pose, scaled.scale, opts.duplicate_tolerance))
                {
                    real.push(mode);
                }
            }
            Endpoint::Complex(study) if opts.include_complex => {
                complex.push(study.in_original_frame(&scaled, base, platform, lengths));
            }
            Endpoint::Complex(_) => {}
        }
    }
    Ok(AllSolutions {
        real,
        complex,
        finite_solutions,
        paths_failed,
        paths_diverged,
        attempts,
    })
}

/// A tracked endpoint, classified.
enum Endpoint {
    /// A real assembly mode, polished.
    Real(AssemblyMode),
    /// A complex solution (or a real-looking one whose polish did not reach the tolerance).
    Complex(Box<Study>),
}

fn is_new<E>(known: &[(Point, E)], x: &Point) -> bool {
    let tol = SAME_ENDPOINT * (1.0 + x.norm());
    known.iter().all(|(k, _)| (k - x).norm() > tol)
}

fn same_pose(a: &Isometry3<f64>, b: &Isometry3<f64>, scale: f64, tol: f64) -> bool {
    (a.translation.vector - b.translation.vector).norm() <= tol * scale
        && a.rotation.angle_to(&b.rotation) <= tol
}
