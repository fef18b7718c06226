//! Stability of the sampled closed loop: its dominant eigenvalue and its delay margin.
//!
//! The closed loop (the mechanics, the sensors with their latencies, the estimators'
//! buffers and filters, the controller and the actuators) is a map from one control
//! period's state to the next. About the still-air equilibrium, with noise-free sensors,
//! a small perturbation evolves by that map's Jacobian, so its size grows as
//! `|λ_max|^k` after the other modes have died out: the growth rate of a perturbation of
//! 1 µm (and 1 µrad), measured through the full simulation, is `ln|λ_max| / h` — the
//! power iteration of the linearized loop, matrix-free, with every state of every
//! component in it (the sensors' queues, the fusion's slots, the servo's lag) without
//! writing them as one vector. The size is the car's deviation from its start plus the
//! receivers' error (m + rad); its growth rate is the slope of the logarithm of its
//! one-second maxima over the horizon (after the first two seconds), which averages out
//! the beating of the close suspension modes. A perturbation that grows a thousandfold
//! ([`GROWTH_CAP`]) stops the probe at `t`; its growth rate is then at least
//! `ln(1000) / t`.
//!
//! The operating state the loop is linearized about has the legs sliding (0.1 to 1 m/s
//! in the wind, against the friction's 0.01 m/s smoothing), so the probe drops the
//! friction's Coulomb part, whose magnitude is then constant: about rest its smoothing's
//! slope would act as a 150 kN·s/m damper in each leg that no moving leg has, and the
//! probe would report a delay margin that runs in the wind do not have.
//!
//! The resolution of the slope over a 40 s horizon is about ±0.01 s⁻¹ (a doubling or
//! halving time of 70 s); a loop counts as unstable when the growth rate exceeds
//! [`UNSTABLE_GROWTH_PER_S`]. The delay margin is the largest extra delay of the
//! actuation (whole control periods) that keeps it below, found by doubling and
//! bisection.

use crate::build::System;
use crate::config::ControllerKind;
use crate::error::SuspensionError;
use crate::sim::{simulate_probe, Probe, RunOptions};
use serde::Serialize;

/// Growth rate above which the loop counts as unstable, 1/s (the estimate's resolution).
pub const UNSTABLE_GROWTH_PER_S: f64 = 0.01;
/// Size of the initial perturbation, m and rad.
pub const PERTURBATION: f64 = 1e-6;
/// Horizon of one growth-rate measurement, s.
pub const HORIZON_S: f64 = 40.0;
/// Longest extra delay tried for the delay margin, s.
pub const MAX_DELAY_S: f64 = 2.0;

/// The stability of one controller's closed loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stability {
    /// Growth rate of a small perturbation, 1/s (`ln|λ_max| / h`).
    pub growth_rate_per_s: f64,
    /// Largest closed-loop eigenvalue modulus of the sampled loop, per control period.
    pub spectral_radius: f64,
    /// Whether the growth rate stays below [`UNSTABLE_GROWTH_PER_S`].
    pub stable: bool,
    /// Largest extra actuation delay that keeps the loop stable, s (`None` when it is
    /// unstable without one; [`MAX_DELAY_S`] when no delay up to it destabilizes it).
    pub delay_margin_s: Option<f64>,
    /// Smallest extra delay found unstable, s (`None`: none up to [`MAX_DELAY_S`]).
    pub unstable_delay_s: Option<f64>,
}

/// The growth of the perturbation at which a probe stops (its run then counts as growing
/// at least `ln(GROWTH_CAP) / t`).
pub const GROWTH_CAP: f64 = 1e3;

/// The growth rate of a small perturbation of `sys`'s loop under `controller` with the
/// actuation delayed by `delay` control periods, 1/s.
pub fn growth_rate(
    sys: &System,
    controller: ControllerKind,
    delay: usize,
    horizon: f64,
) -> Result<f64, SuspensionError> {
    let opts = RunOptions {
        controller,
        duration: horizon,
        seed: sys.scenario.simulation.seed,
        settle: 0.0,
    };
    let probe = Probe {
        quiet: true,
        perturbation: PERTURBATION,
        actuation_delay: delay,
    };
    let mut blocks: Vec<(f64, f64)> = Vec::with_capacity(horizon as usize + 2);
    let mut current = (0usize, 0.0f64);
    let mut stopped = None;
    let mut observe = |t: f64, d: f64| {
        let b = t.floor() as usize;
        if b != current.0 {
            if current.1 > 0.0 {
                blocks.push((current.0 as f64 + 0.5, current.1.ln()));
            }
            current = (b, 0.0);
        }
        current.1 = current.1.max(d);
        let within = d < GROWTH_CAP * PERTURBATION;
        if !within {
            stopped = Some(t);
        }
        within
    };
    match simulate_probe(sys, &opts, &probe, &mut |_| {}, &mut observe) {
        Ok(_) => {}
        // The perturbation ran away before the observer stopped it: unstable.
        Err(SuspensionError::Diverged { time, .. }) => return Ok(1.0 / time.max(1e-3)),
        Err(e) => return Err(e),
    }
    if let Some(t) = stopped {
        // The perturbation grew by the cap's factor within `t`: at least this fast.
        return Ok(GROWTH_CAP.ln() / t.max(1e-3));
    }
    if current.1 > 0.0 {
        blocks.push((current.0 as f64 + 0.5, current.1.ln()));
    }
    let fit: Vec<(f64, f64)> = blocks.iter().copied().filter(|(t, _)| *t > 2.0).collect();
    let fit = if fit.len() >= 3 { fit } else { blocks };
    Ok(slope(&fit))
}

/// Least-squares slope of `y` on `t`.
fn slope(p: &[(f64, f64)]) -> f64 {
    let n = p.len() as f64;
    if p.len() < 2 {
        return 0.0;
    }
    let tm = p.iter().map(|x| x.0).sum::<f64>() / n;
    let ym = p.iter().map(|x| x.1).sum::<f64>() / n;
    let stt: f64 = p.iter().map(|x| (x.0 - tm).powi(2)).sum();
    let sty: f64 = p.iter().map(|x| (x.0 - tm) * (x.1 - ym)).sum();
    if stt > 0.0 {
        sty / stt
    } else {
        0.0
    }
}

/// The dominant eigenvalue of `controller`'s loop and, with `margin`, its delay margin.
pub fn analyse(
    sys: &System,
    controller: ControllerKind,
    margin: bool,
) -> Result<Stability, SuspensionError> {
    let h = 1.0 / sys.scenario.control.rate_hz;
    let g0 = growth_rate(sys, controller, 0, HORIZON_S)?;
    let stable = g0 < UNSTABLE_GROWTH_PER_S;
    let (mut delay_margin_s, mut unstable_delay_s) = (None, None);
    if margin && stable && controller != ControllerKind::None {
        let max = (MAX_DELAY_S / h).round() as usize;
        let unstable = |n: usize| -> Result<bool, SuspensionError> {
            Ok(growth_rate(sys, controller, n, HORIZON_S)? >= UNSTABLE_GROWTH_PER_S)
        };
        let (mut lo, mut hi) = (0usize, 1usize);
        while hi <= max && !unstable(hi)? {
            lo = hi;
            hi *= 2;
        }
        if hi > max {
            delay_margin_s = Some(lo as f64 * h);
        } else {
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if unstable(mid)? {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            delay_margin_s = Some(lo as f64 * h);
            unstable_delay_s = Some(hi as f64 * h);
        }
    }
    Ok(Stability {
        growth_rate_per_s: g0,
        spectral_radius: (g0 * h).exp(),
        stable,
        delay_margin_s,
        unstable_delay_s,
    })
}
