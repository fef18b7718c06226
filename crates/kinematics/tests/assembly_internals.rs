//! The building blocks of the homotopy, each against a second computation.

use nalgebra::SMatrix;
use num_complex::Complex64;
use stewart_kinematics::assembly::gamma;
use stewart_kinematics::assembly::linalg::Lu;
use stewart_kinematics::assembly::path::ParameterPath;
use stewart_kinematics::assembly::start::{StartSystem, GENERIC_SOLUTION_COUNT};
use stewart_kinematics::assembly::study::{evaluate, residual, Params, Point};
use stewart_kinematics::assembly::taylor::{coefficients, TERMS};
use stewart_kinematics::assembly::tracker::refine;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// A complex instance between the start system and an arbitrary other one.
fn some_params() -> Params {
    let s = StartSystem::builtin();
    let mut other = s.params;
    for i in 0..6 {
        other.lambda[i] = c(0.5 + 0.1 * i as f64, 0.0);
        other.d[i][0] += 0.3;
        other.s[i][2] -= 0.2;
    }
    s.params.lerp(&other, c(0.3, 0.2))
}

#[test]
fn start_solutions_are_forty_distinct_regular_roots() {
    let s = StartSystem::builtin();
    assert_eq!(s.solutions.len(), GENERIC_SOLUTION_COUNT);
    for (i, x) in s.solutions.iter().enumerate() {
        let f = residual(&s.params, &s.patch, x);
        assert!(f.norm() < 1e-12, "residual {:e}", f.norm());
        assert!(Lu::factor(&evaluate(&s.params, &s.patch, x).1).is_some());
        for y in &s.solutions[..i] {
            assert!((x - y).norm() > 1e-3);
        }
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    let s = StartSystem::builtin();
    let p = some_params();
    let x = s.solutions[7] + Point::from_element(c(0.01, -0.02));
    let (_, jac) = evaluate(&p, &s.patch, &x);
    let h = 1e-6;
    for k in 0..7 {
        let mut xp = x;
        xp[k] += h;
        let mut xm = x;
        xm[k] -= h;
        let fd = (residual(&p, &s.patch, &xp) - residual(&p, &s.patch, &xm)) / c(2.0 * h, 0.0);
        for r in 0..7 {
            // Central differences of a quadric are exact up to round-off.
            assert!((fd[r] - jac[r][k]).norm() < 1e-8, "row {r}, column {k}");
        }
    }
}

#[test]
fn lu_agrees_with_nalgebra() {
    let s = StartSystem::builtin();
    let (f, jac) = evaluate(&s.params, &s.patch, &(s.solutions[3] * c(1.1, 0.1)));
    let x = Lu::factor(&jac).unwrap().solve(&f);
    let m = SMatrix::<Complex64, 7, 7>::from_fn(|r, k| jac[r][k]);
    let y = m.lu().solve(&f).unwrap();
    assert!((x - y).norm() < 1e-12 * y.norm());
    assert!(Lu::factor(&[[c(0.0, 0.0); 7]; 7]).is_none());
}

#[test]
fn taylor_coefficients_match_the_tracked_path() {
    // Along p(τ) = p₀ + τ δ, the path through a solution of p₀ is x(τ) = Σ x_k τ^k. Solve
    // at τ = ±h, ±2h by Newton and compare the finite-difference derivatives.
    let s = StartSystem::builtin();
    let p0 = s.params;
    let p1 = some_params();
    let delta = p1.minus(&p0);
    let x0 = s.solutions[11];
    let lu = Lu::factor(&evaluate(&p0, &s.patch, &x0).1).unwrap();
    let xs = coefficients(&p0, &delta, &s.patch, &x0, &lu);
    assert_eq!(xs.len(), TERMS);
    let at = |tau: f64| {
        let p = p0.lerp(&p1, c(tau, 0.0));
        // Start from the Taylor polynomial itself, then Newton to full precision.
        let guess = xs
            .iter()
            .rev()
            .fold(Point::zeros(), |acc, k| acc * c(tau, 0.0) + k);
        refine(&p, &s.patch, &guess, 10).unwrap()
    };
    let h = 1e-3;
    let (xp, xm, xp2, xm2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
    let d1 = (xp - xm) / c(2.0 * h, 0.0);
    let d2 = (xp - x0 * c(2.0, 0.0) + xm) / c(h * h, 0.0);
    let d3 = (xp2 - xp * c(2.0, 0.0) + xm * c(2.0, 0.0) - xm2) / c(2.0 * h * h * h, 0.0);
    let scale = xs.iter().map(|x| x.norm()).fold(1.0, f64::max);
    assert!((d1 - xs[1]).norm() < 1e-5 * scale);
    assert!((d2 / c(2.0, 0.0) - xs[2]).norm() < 1e-4 * scale);
    assert!((d3 / c(6.0, 0.0) - xs[3]).norm() < 1e-2 * scale);
    // And the polynomial predicts the path to the size of its first omitted term.
    let tau = 0.05;
    let pred = xs
        .iter()
        .rev()
        .fold(Point::zeros(), |acc, k| acc * c(tau, 0.0) + k);
    let exact = at(tau);
    assert!((pred - exact).norm() < 10.0 * xs[TERMS - 1].norm() * tau.powi(TERMS as i32 - 1));
}

#[test]
fn patch_round_trip() {
    let s = StartSystem::builtin();
    for x in &s.solutions {
        let (e, g) = s.patch.expand(x);
        let k = c(0.3, -1.7);
        let y = s
            .patch
            .reduce(&e.map(|z| z * k), &g.map(|z| z * k))
            .unwrap();
        assert!((x - y).norm() < 1e-14 * x.norm());
    }
}

#[test]
fn path_ends_at_start_and_target() {
    let s = StartSystem::builtin();
    let target = some_params();
    let path = ParameterPath::new(&s.params, &target, gamma(3, 0));
    let (tau1, _) = path.tau(1.0);
    let (tau0, dtau0) = path.tau(0.0);
    assert!((tau1 - 1.0).norm() < 1e-15 && tau0.norm() == 0.0);
    // dτ/dt at 0 is γ; check against a difference quotient elsewhere too.
    assert!((dtau0 - gamma(3, 0)).norm() < 1e-15);
    let (a, _) = path.tau(0.4 + 1e-6);
    let (b, _) = path.tau(0.4 - 1e-6);
    assert!(((a - b) / 2e-6 - path.tau(0.4).1).norm() < 1e-8);
    assert_eq!(path.params_at(0.0), target);
}
