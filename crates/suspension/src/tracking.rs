//! Tracking a source: the receivers follow the focal point of a source that crosses the
//! sky at the sidereal rate, and the winches move the car along the focal surface with
//! it (`[tracking]`).
//!
//! **The path.** World axes east (`x`), north (`y`), up (`z`). The sky turns about the
//! celestial pole, the axis `p̂ = (0, cos φ, sin φ)` at latitude `φ`, at the sidereal rate
//! `ω` ([`SIDEREAL_RATE`]), westwards: a source's direction is `ŝ(t) = R(p̂, −θ(t)) ŝ(0)`.
//! The focal point of a spherical reflector centred at `c` lies on the focal surface, the
//! sphere about `c` through the design focus, opposite the source:
//! `f(t) = c − r ŝ(t)`. The receivers' target is therefore the design target turned
//! about the axis through `c` along `p̂` by `−θ(t)`: its position moves along the focal
//! surface and the feed's axis keeps pointing through `c` at the illuminated part of the
//! reflector. The run starts with the source where the design pose points (at the zenith
//! for `fast-feed`); `θ` ramps up smoothly, `θ̇ = ω (1 − cos(π t / T)) / 2` for `t < T`
//! (so the car starts from rest), then `θ̇ = ω`.
//!
//! **The car.** The car's planned pose is its design pose translated with the focus: it
//! stays level and the Stewart platform tilts the feed (by the `θ` of the run: 2.5° in
//! 600 s). At waypoints every `waypoint_s` seconds the cables are cut
//! ([`crate::cable_design::cut`]) for the car at its planned pose with the platform on its
//! target, in still air; the winches follow the unstretched lengths through the cubic
//! Hermite curve of those waypoints and of the lengths' rates there (a forward difference
//! of the cut along the path), and hold each period's length at its midpoint value. The wind's mean load then moves the car off the planned path as
//! it moves it off the design pose of a fixed pointing.
//!
//! **Energy.** A winch that pays out or hauls in a cable changes the cable's energy at the
//! car's configuration; the energy balance counts that jump, `Σ E_i(L_new) − E_i(L_old)`,
//! as the winches' work, exactly as the model applies it.

use crate::build::{gravity_wrench, System};
use crate::cable::Cable;
use crate::cable_design::cut;
pub use crate::config::TrackingSpec;
use crate::error::SuspensionError;
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::Serialize;

/// The sidereal rotation rate of the Earth, rad/s (IERS Conventions 2010, `ω_E =
/// 7.292115 × 10⁻⁵ rad/s`, the Earth's rotation relative to the stars).
pub const SIDEREAL_RATE: f64 = 7.292_115e-5;

/// The path of the receivers' target and of the car's planned pose (the sky's turn).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyPath {
    center: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    ramp: f64,
    target0: Isometry3<f64>,
    car0: Isometry3<f64>,
}

/// The track of a run: the path, and the winches' unstretched lengths along it.
#[derive(Clone, Debug)]
pub struct Track {
    /// The target's and the car's path.
    pub path: SkyPath,
    step: f64,
    /// Unstretched length of every cable at every waypoint, m (waypoint-major).
    lengths: Vec<Vec<f64>>,
    /// Their rates along the path, m/s.
    rates: Vec<Vec<f64>>,
}

/// Time step of the winches' rates at the waypoints (forward difference of the cut), s.
const RATE_STEP: f64 = 0.01;

impl SkyPath {
    /// The angle the sky has turned through at time `t`, rad.
    pub fn angle(&self, t: f64) -> f64 {
        let t = t.max(0.0);
        let w = SIDEREAL_RATE;
        if t < self.ramp {
            let tr = self.ramp;
            w * (0.5 * t
                - tr / (2.0 * std::f64::consts::PI) * (std::f64::consts::PI * t / tr).sin())
        } else {
            w * (t - 0.5 * self.ramp)
        }
    }

    /// The target's largest speed along its path, m/s: `ω` times its distance from the
    /// axis of the turn.
    pub fn peak_speed(&self) -> f64 {
        let r = self.target0.translation.vector - self.center;
        SIDEREAL_RATE * self.axis.cross(&r).norm()
    }

    /// The turn of the sky since the start, about the axis through the sphere's centre.
    fn turn(&self, t: f64) -> Isometry3<f64> {
        let r = UnitQuaternion::from_axis_angle(&self.axis, -self.angle(t));
        let c = Translation3::from(self.center);
        c * Isometry3::from_parts(Translation3::identity(), r) * c.inverse()
    }

    /// Ring 2's target (global) at time `t`.
    pub fn target(&self, t: f64) -> Isometry3<f64> {
        self.turn(t) * self.target0
    }

    /// The car's planned pose at time `t`: the design pose moved with the focus.
    pub fn car(&self, t: f64) -> Isometry3<f64> {
        let d = self.target(t).translation.vector - self.target0.translation.vector;
        Isometry3::from_parts(
            Translation3::from(self.car0.translation.vector + d),
            self.car0.rotation,
        )
    }
}

/// Refuses a sphere's centre within 1 m of the receivers' design position `target` (the
/// focal surface is the sphere about the centre through that position).
pub(crate) fn check_center(
    spec: &TrackingSpec,
    target: &Isometry3<f64>,
) -> Result<(), SuspensionError> {
    if (target.translation.vector - Vector3::from(spec.sphere_center)).norm() < 1.0 {
        return Err(SuspensionError::Layout {
            field: "tracking.sphere_center".into(),
            why: "must be at least 1 m from the receivers' design position (the focal surface is the sphere about it through that point)".into(),
        });
    }
    Ok(())
}

impl Track {
    /// The track of `spec` for a run of `duration` seconds of `sys` (cables cut at every
    /// waypoint); fails naming the time at which the cables cannot hold the car.
    pub fn new(sys: &System, spec: &TrackingSpec, duration: f64) -> Result<Self, SuspensionError> {
        let phi = spec.latitude_deg.to_radians();
        let center = Vector3::from(spec.sphere_center);
        let target0 = sys.target;
        check_center(spec, &target0)?;
        let path = SkyPath {
            center,
            axis: Unit::new_normalize(Vector3::new(0.0, phi.cos(), phi.sin())),
            ramp: spec.ramp_s.max(0.0),
            target0,
            car0: sys.design.car,
        };
        let mut track = Track {
            path,
            step: spec.waypoint_s,
            lengths: Vec::new(),
            rates: Vec::new(),
        };
        let count = (duration / spec.waypoint_s).ceil() as usize + 2;
        let scn = &sys.scenario;
        let g = scn.environment.gravity;
        let lengths_at = |t: f64| -> Result<Vec<f64>, SuspensionError> {
            let car = path.car(t);
            let plat = sys.model.platform_pose_for_ring2(&path.target(t));
            let fail = |e: SuspensionError| SuspensionError::Layout {
                field: "tracking".into(),
                why: format!(
                    "the cables cannot hold the car on the tracked path at t = {t:.1} s ({e})"
                ),
            };
            let (fg, mg) = gravity_wrench(&sys.model, &car, &plat).map_err(fail)?;
            let cut = cut(&scn.cables, &car, &fg, &mg, g).map_err(fail)?;
            Ok(cut.cables.iter().map(|c| c.unstretched).collect())
        };
        for k in 0..count {
            let t = k as f64 * spec.waypoint_s;
            let here = lengths_at(t)?;
            // The lengths' rate along the path (forward difference: the path starts at t = 0).
            let ahead = lengths_at(t + RATE_STEP)?;
            let rate = here
                .iter()
                .zip(&ahead)
                .map(|(a, b)| (b - a) / RATE_STEP)
                .collect();
            track.lengths.push(here);
            track.rates.push(rate);
        }
        Ok(track)
    }

    /// The interval of the waypoints, s.
    pub fn waypoint_interval(&self) -> f64 {
        self.step
    }

    /// `cables` as the winches held them over the control period of length `h` that
    /// ended at `time` (each at the length of the period's midpoint; no warm start).
    pub fn cables_at(&self, cables: &[Cable], time: f64, h: f64) -> Vec<Cable> {
        cables
            .iter()
            .enumerate()
            .map(|(i, c)| Cable {
                unstretched: self.winch(i, time - 0.5 * h).0,
                warm: None,
                ..*c
            })
            .collect()
    }

    /// Number of cables the winches drive.
    pub fn cables(&self) -> usize {
        self.lengths.first().map_or(0, Vec::len)
    }

    /// The winches' unstretched length of cable `i` at time `t`, m, and its rate, m/s.
    pub fn winch(&self, i: usize, t: f64) -> (f64, f64) {
        let n = self.lengths.len();
        let s = (t.max(0.0) / self.step).min((n - 1) as f64);
        let k = (s.floor() as usize).min(n.saturating_sub(2));
        let u = s - k as f64;
        let at = |j: usize| self.lengths[j][i];
        let tangent = |j: usize| self.rates[j][i] * self.step;
        let (p0, p1, m0, m1) = (at(k), at(k + 1), tangent(k), tangent(k + 1));
        let (u2, u3) = (u * u, u * u * u);
        let value = (2.0 * u3 - 3.0 * u2 + 1.0) * p0
            + (u3 - 2.0 * u2 + u) * m0
            + (-2.0 * u3 + 3.0 * u2) * p1
            + (u3 - u2) * m1;
        let slope = (6.0 * u2 - 6.0 * u) * p0
            + (3.0 * u2 - 4.0 * u + 1.0) * m0
            + (-6.0 * u2 + 6.0 * u) * p1
            + (3.0 * u2 - 2.0 * u) * m1;
        (value, slope / self.step)
    }
}

/// What a tracked run did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TrackingMetrics {
    /// The sidereal rate the sky turned at, rad/s.
    pub sidereal_rate_rad_s: f64,
    /// The angle the sky turned through over the run, degrees.
    pub angle_deg: f64,
    /// How far the receivers' target moved along the focal surface, m.
    pub target_distance_m: f64,
    /// The target's largest speed, m/s.
    pub target_speed_m_s: f64,
    /// The largest change of a cable's unstretched length from its start, m.
    pub max_winch_travel_m: f64,
    /// The largest winch speed, m/s.
    pub max_winch_speed_m_s: f64,
    /// The work the winches did on the cables (negative: they took energy out), J.
    pub winch_work_j: f64,
}
