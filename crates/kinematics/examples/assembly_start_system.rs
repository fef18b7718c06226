//! Generates the start system of the all-modes forward kinematics by monodromy.
//!
//! ```text
//! cargo run --release -p stewart-kinematics --example assembly_start_system -- [SEED] \
//!     > crates/kinematics/src/assembly/start_data.rs
//! ```
//!
//! 1. Draw a random complex patch `c`, random complex joints `a_i`, `b_i` and one random
//!    complex point `(e, g)` on the Study quadric with `c·(e, g) = 1`; choose `λ_i = l_i²` so
//!    that this point solves the six leg equations. That is an instance `p₀` with one
//!    known solution.
//! 2. Monodromy: move the parameters around a loop `p₀ → p₁ → p₂ → p₀` through random
//!    complex instances, tracking every known solution. A loop permutes the solutions, so
//!    new ones appear; repeat until 40 distinct solutions are known.
//! 3. Refine all 40 by Newton, check them, and print the instance as Rust source.
//!
//! Progress goes to standard error; the source to standard output.

use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use stewart_kinematics::assembly::path::ParameterPath;
use stewart_kinematics::assembly::start::GENERIC_SOLUTION_COUNT;
use stewart_kinematics::assembly::study::{dot, residual, Params, Patch, Point};
use stewart_kinematics::assembly::tracker::{refine, track, PathEnd, TrackSettings};

fn c(rng: &mut ChaCha8Rng) -> Complex64 {
    Complex64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
}

fn random_joints(rng: &mut ChaCha8Rng) -> [[Complex64; 3]; 6] {
    std::array::from_fn(|_| [c(rng), c(rng), c(rng)])
}

fn near_real_joints(rng: &mut ChaCha8Rng, radius: f64) -> [[Complex64; 3]; 6] {
    std::array::from_fn(|_| {
        [0, 1, 2].map(|_| c(rng).re * radius + Complex64::new(0.0, 0.3 * c(rng).im))
    })
}

fn quat_mul(p: &[Complex64; 4], q: &[Complex64; 4]) -> [Complex64; 4] {
    [
        p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
        p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
        p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
        p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0],
    ]
}

fn random_params(rng: &mut ChaCha8Rng) -> Params {
    let a = random_joints(rng);
    let b = random_joints(rng);
    let lambda = std::array::from_fn(|_| c(rng) * 2.0);
    Params::from_joints(&a, &b, &lambda)
}

/// Tracks every point of `xs` from `from` to `to`; returns the finite endpoints.
fn transport(from: &Params, to: &Params, patch: &Patch, xs: &[Point]) -> Vec<Point> {
    let path = ParameterPath::new(from, to, Complex64::new(1.0, 0.0));
    let settings = TrackSettings {
        predictor_tolerance: 1e-8,
        ..TrackSettings::default()
    };
    xs.par_iter()
        .filter_map(|x| match track(&path, patch, x, &settings) {
            PathEnd::Finite { x, .. } => Some(x),
            _ => None,
        })
        .collect()
}

fn is_new(known: &[Point], x: &Point) -> bool {
    known
        .iter()
        .all(|k| (k - x).norm() > 1e-6 * (1.0 + x.norm()))
}

fn main() {
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_260_613);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);

    let mut pc: [Complex64; 8] = std::array::from_fn(|_| c(&mut rng));
    pc[3] += Complex64::new(1.0, 0.0);
    let patch = Patch { c: pc };
    // Joints and pose of the size of a scaled real instance (joints within the unit
    // ball, legs of length about one), each with a complex perturbation.
    let a = near_real_joints(&mut rng, 0.8);
    let b = near_real_joints(&mut rng, 0.6);
    let mut e = [0.0, 0.0, 0.0, 0.0].map(|_| c(&mut rng) * 0.3);
    e[0] += Complex64::new(1.0, 0.0);
    let t = [
        c(&mut rng) * 0.2,
        c(&mut rng) * 0.2,
        c(&mut rng) * 0.2 + 0.7,
    ];
    let tq = [Complex64::new(0.0, 0.0), t[0], t[1], t[2]];
    // g = ½ t e (quaternion product) lies on the Study quadric e·g = 0.
    let g = quat_mul(&tq, &e).map(|v| v * 0.5);
    // λ_i from the known point: F_i = u·u − λ e·e = 0 with u = 2g + e b − a e.
    let zero = [Complex64::new(0.0, 0.0); 6];
    let p_no_length = Params::from_joints(&a, &b, &zero);
    let x0 = patch
        .reduce(&e, &g)
        .expect("a random point is off the patch's hyperplane");
    let (e0, _) = patch.expand(&x0);
    let f0 = residual(&p_no_length, &patch, &x0);
    let ee = dot(&e0, &e0);
    let lambda: [Complex64; 6] = std::array::from_fn(|i| f0[1 + i] / ee);
    let p0 = Params::from_joints(&a, &b, &lambda);
    eprintln!(
        "known point residual {:.2e}",
        residual(&p0, &patch, &x0).norm()
    );
    eprintln!("lambda {lambda:?}");

    let mut known = vec![x0];
    let mut loops = 0;
    while known.len() < GENERIC_SOLUTION_COUNT && loops < 200 {
        loops += 1;
        let p1 = random_params(&mut rng);
        let p2 = random_params(&mut rng);
        let y1 = transport(&p0, &p1, &patch, &known);
        let y2 = transport(&p1, &p2, &patch, &y1);
        let y3 = transport(&p2, &p0, &patch, &y2);
        for y in y3 {
            if let Some(y) = refine(&p0, &patch, &y, 10) {
                if is_new(&known, &y) {
                    known.push(y);
                }
            }
        }
        eprintln!("loop {loops}: {} solutions", known.len());
    }
    assert_eq!(
        known.len(),
        GENERIC_SOLUTION_COUNT,
        "monodromy did not close"
    );
    let mut worst = 0.0f64;
    let mut closest = f64::INFINITY;
    for (i, x) in known.iter().enumerate() {
        worst = worst.max(residual(&p0, &patch, x).norm());
        for y in &known[..i] {
            closest = closest.min((x - y).norm());
        }
    }
    eprintln!("max residual {worst:.2e}, closest pair {closest:.3e}");

    print_source(seed, &patch, &a, &b, &lambda, &known);
}

fn cx(z: Complex64) -> String {
    format!("Complex64::new({:e}, {:e})", z.re, z.im)
}

/// Prints `zs` as the lines of an array literal, one number per line, indented by `pad`
/// (the layout rustfmt keeps).
fn print_list(zs: &[Complex64], pad: &str) {
    for z in zs {
        println!("{pad}{},", cx(*z));
    }
}

fn print_source(
    seed: u64,
    patch: &Patch,
    a: &[[Complex64; 3]; 6],
    b: &[[Complex64; 3]; 6],
    lambda: &[Complex64; 6],
    sols: &[Point],
) {
    println!("//! The start instance of the all-modes forward kinematics and its 40 solutions.");
    println!("//!");
    println!("//! Generated by the `assembly_start_system` example (seed {seed}); do not edit.");
    println!("//! Each solution is `(e₀, e₁, e₂, e₃, g₀, g₁, g₂, g₃)` with `c·(e, g) = 1`.");
    println!();
    println!("use num_complex::Complex64;");
    println!();
    println!("pub(super) const SEED: u64 = {seed};");
    println!("pub(super) const PATCH: [Complex64; 8] = [");
    print_list(&patch.c, "    ");
    println!("];");
    for (name, pts) in [("BASE", a), ("PLATFORM", b)] {
        println!("pub(super) const {name}: [[Complex64; 3]; 6] = [");
        for p in pts {
            println!("    [");
            print_list(p, "        ");
            println!("    ],");
        }
        println!("];");
    }
    println!("pub(super) const LAMBDA: [Complex64; 6] = [");
    print_list(lambda, "    ");
    println!("];");
    println!("pub(super) const SOLUTIONS: &[[Complex64; 8]] = &[");
    for x in sols {
        let (e, g) = patch.expand(x);
        println!("    [");
        print_list(&e, "        ");
        print_list(&g, "        ");
        println!("    ],");
    }
    println!("];");
}
