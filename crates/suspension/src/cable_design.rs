//! Cutting the cables so that the car hangs at its design position in still air, with the
//! cables' weight.
//!
//! Each cable is a one-parameter family at the design position: a heavy cable
//! ([`crate::catenary::hung`]) by its horizontal tension `H` (its end force `H ê + V(H) ẑ`
//! at the car, its unstretched length following), a weightless one by its tension `T`
//! along the chord (`L_u = L/(1 + T/EA)`). A stabilizing cable's pretension is its
//! tension at the car, `√(H² + V²)` (or `T`). The suspension cables' parameters `x` then
//! solve the six equations "cable forces and moments about the car's centre of mass
//! balance the weight of the rigid assembly" by Gauss–Newton with minimum-norm steps
//! `δx = −Aᵀ(AAᵀ)⁻¹R` from the weightless solution; for a symmetric layout the tensions
//! stay equal.

use crate::cable::{Cable, CableKind};
use crate::catenary::hung;
use crate::config::CableSpec;
use crate::error::SuspensionError;
use nalgebra::{DMatrix, DVector, Isometry3, Point3, Vector3};
use stewart_kinematics::fmt::number;

/// The cables cut for the design position, with their tensions at the car there.
#[derive(Clone, Debug)]
pub struct CutCables {
    /// The cables (no damping yet; warm starts at the design position).
    pub cables: Vec<Cable>,
    /// Tension of each cable at the car, N.
    pub tensions: Vec<f64>,
}

/// One cable at the design position.
struct Site {
    point: Vector3<f64>,
    chord: Vector3<f64>,
    horizontal: Vector3<f64>,
    l: f64,
    h: f64,
}

/// A cable of the family: force at the car, its derivative along the parameter, the
/// unstretched length.
struct Member {
    force: Vector3<f64>,
    slope: Vector3<f64>,
    unstretched: f64,
}

fn site(spec: &CableSpec, car: &Isometry3<f64>) -> Site {
    let point = (car * Point3::from(Vector3::from(spec.attachment))).coords;
    let d = Vector3::from(spec.anchor) - point;
    let l = d.x.hypot(d.y);
    Site {
        point,
        chord: d,
        horizontal: Vector3::new(d.x / l, d.y / l, 0.0),
        l,
        h: d.z,
    }
}

/// The cable of the family with parameter `x` (`H` if heavy, chord tension if weightless).
fn member(spec: &CableSpec, s: &Site, g: f64, x: f64) -> Option<Member> {
    let w = spec.mass_per_length * g;
    if w == 0.0 {
        let length = s.chord.norm();
        let u = s.chord / length;
        return (x > 0.0).then(|| Member {
            force: u * x,
            slope: u,
            unstretched: length / (1.0 + x / spec.ea),
        });
    }
    let (cat, f) = hung(spec.ea, w, s.l, s.h, x)?;
    // dV/dH at fixed span: [∂span/∂V  ∂span/∂L₀] (dV, dL₀) = −∂span/∂H.
    let tb = x.hypot(f.vertical + w * cat.unstretched);
    let vb = f.vertical + w * cat.unstretched;
    let jac = nalgebra::Matrix2::new(
        f.flexibility[(0, 1)],
        x / spec.ea + x / tb,
        f.flexibility[(1, 1)],
        vb / spec.ea + vb / tb,
    );
    let d = jac.try_inverse()? * (-f.flexibility.column(0));
    Some(Member {
        force: s.horizontal * x + Vector3::z() * f.vertical,
        slope: s.horizontal + Vector3::z() * d.x,
        unstretched: cat.unstretched,
    })
}

fn layout(field: String, why: String) -> SuspensionError {
    SuspensionError::Layout { field, why }
}

/// The parameter of a stabilizing cable whose tension at the car is `pretension`.
fn stabilizer(
    spec: &CableSpec,
    s: &Site,
    g: f64,
    pretension: f64,
    i: usize,
) -> Result<f64, SuspensionError> {
    if spec.mass_per_length == 0.0 {
        return Ok(pretension);
    }
    let fail = || {
        layout(
            format!("cables[{i}].pretension"),
            format!("no hanging cable has a tension of {pretension:.1} N at the car"),
        )
    };
    let mut x = pretension * s.l / s.chord.norm();
    for _ in 0..100 {
        let m = member(spec, s, g, x).ok_or_else(fail)?;
        let t = m.force.norm();
        let dt = m.force.dot(&m.slope) / t;
        let step = (pretension - t) / dt;
        let next = if x + step > 0.0 { x + step } else { 0.5 * x };
        if (next - x).abs() <= 1e-13 * x {
            return Ok(next);
        }
        x = next;
    }
    Err(fail())
}

/// The shortest cable a layout may have, anchor to attachment at the design position, m.
pub const MIN_CABLE_SPAN: f64 = 1e-3;

/// Each cable spans at least [`MIN_CABLE_SPAN`] and has a horizontal span (a catenary has
/// no vertical form), so that no direction below is undefined.
fn check_spans(sites: &[Site]) -> Result<(), SuspensionError> {
    for (i, s) in sites.iter().enumerate() {
        let span = s.chord.norm();
        if span.is_nan() || span < MIN_CABLE_SPAN {
            return Err(layout(
                format!("cables[{i}].anchor"),
                format!(
                    "is {} m from the cable's attachment at the design position: a cable must span at least {MIN_CABLE_SPAN} m",
                    number(span)
                ),
            ));
        }
        if s.l.is_nan() || s.l < 1e-9 * span {
            return Err(layout(
                format!("cables[{i}].anchor"),
                "is straight above or below the cable's attachment: the cable needs a horizontal span".into(),
            ));
        }
    }
    Ok(())
}

/// Cuts the cables of `specs` so that their forces balance the assembly's gravity force
/// `gravity_force` and moment `gravity_moment` (about the car's centre of mass) with the
/// car at `car`; `g` turns mass per length into weight.
pub fn cut(
    specs: &[CableSpec],
    car: &Isometry3<f64>,
    gravity_force: &Vector3<f64>,
    gravity_moment: &Vector3<f64>,
    g: f64,
) -> Result<CutCables, SuspensionError> {
    let rc = car.translation.vector;
    let sites: Vec<Site> = specs.iter().map(|c| site(c, car)).collect();
    check_spans(&sites)?;
    let susp: Vec<usize> = (0..specs.len())
        .filter(|&i| specs[i].kind == CableKind::Suspension)
        .collect();
    let mut x = vec![0.0; specs.len()];
    for (i, c) in specs.iter().enumerate() {
        if let Some(t) = c.pretension {
            x[i] = stabilizer(c, &sites[i], g, t, i)?;
        }
    }
    let wrench = |f: &Vector3<f64>, p: &Vector3<f64>| {
        let m = (p - rc).cross(f);
        [f.x, f.y, f.z, m.x, m.y, m.z]
    };
    let weight = gravity_force.norm().max(f64::MIN_POSITIVE);
    let mut start = true;
    let mut converged = false;
    for _ in 0..60 {
        let mut r = DVector::from_vec(vec![
            gravity_force.x,
            gravity_force.y,
            gravity_force.z,
            gravity_moment.x,
            gravity_moment.y,
            gravity_moment.z,
        ]);
        let mut a = DMatrix::zeros(6, susp.len());
        for (i, c) in specs.iter().enumerate() {
            let is_susp = c.kind == CableKind::Suspension;
            if is_susp && start {
                continue;
            }
            let m = member(c, &sites[i], g, x[i]).ok_or_else(|| {
                layout(
                    format!("cables[{i}]"),
                    format!(
                        "no hanging cable spans the design position with {:.1} N",
                        x[i]
                    ),
                )
            })?;
            let w = wrench(&m.force, &sites[i].point);
            for k in 0..6 {
                r[k] += w[k];
            }
            if let Some(j) = susp.iter().position(|&s| s == i) {
                let col = wrench(&m.slope, &sites[i].point);
                for k in 0..6 {
                    a[(k, j)] = col[k];
                }
            }
        }
        if start {
            // The weightless solution along the chords starts the iteration.
            for (j, &i) in susp.iter().enumerate() {
                let s = &sites[i];
                let u = s.chord / s.chord.norm();
                let col = wrench(&u, &s.point);
                for k in 0..6 {
                    a[(k, j)] = col[k];
                }
            }
        } else if r.amax() <= 1e-12 * weight {
            converged = true;
            break;
        }
        let aat = &a * a.transpose();
        let y = aat.lu().solve(&r).ok_or_else(|| {
            layout(
                "cables".into(),
                "the suspension cables cannot balance every force and moment (their directions are not independent)".into(),
            )
        })?;
        let dx = a.transpose() * y;
        for (j, &i) in susp.iter().enumerate() {
            let s = &sites[i];
            let next = if start {
                let t = -dx[j];
                if specs[i].mass_per_length == 0.0 {
                    t
                } else {
                    // H of the weightless tension, raised by the parabola's half weight.
                    let w = specs[i].mass_per_length * g * s.chord.norm();
                    (t * s.l / s.chord.norm()).max(0.0) + 0.5 * w * s.l / s.h.abs().max(1e-3 * s.l)
                }
            } else {
                x[i] - dx[j]
            };
            if next.is_nan() {
                return Err(layout(
                    format!("cables[{i}]"),
                    "has no tension that holds the car (the design equations have no solution)"
                        .into(),
                ));
            }
            if next <= 0.0 {
                return Err(layout(
                    format!("cables[{i}]"),
                    format!(
                        "would need a tension of {} N to hold the car; a cable can only pull",
                        number(next)
                    ),
                ));
            }
            x[i] = next;
        }
        start = false;
    }
    if !converged {
        return Err(layout(
            "cables".into(),
            "the design tensions did not converge (the layout cannot hold the car with its cables' weight)".into(),
        ));
    }
    let mut cables = Vec::with_capacity(specs.len());
    let mut tensions = Vec::with_capacity(specs.len());
    for (i, c) in specs.iter().enumerate() {
        let m = member(c, &sites[i], g, x[i]).ok_or_else(|| {
            layout(
                format!("cables[{i}]"),
                "no hanging cable spans the design position".into(),
            )
        })?;
        let mut cable = Cable {
            kind: c.kind,
            anchor: Vector3::from(c.anchor),
            attachment: Vector3::from(c.attachment),
            unstretched: m.unstretched,
            ea: c.ea,
            weight: c.mass_per_length * g,
            damping: 0.0,
            warm: None,
        };
        if cable.weight > 0.0 {
            let snap = crate::body::BodyState::at_rest(car).snapshot();
            cable.warm = cable.warm_start_at(&snap);
        }
        tensions.push(m.force.norm());
        cables.push(cable);
    }
    Ok(CutCables { cables, tensions })
}
