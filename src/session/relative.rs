//! A manoeuvre's values relative to the design (docs/package.md, "Relative to the design"),
//! resolved at the start: speeds as multiples of the package's 1-g stall speed at the field,
//! and amplitudes sized by the response they ask for, from the start's trim. Each resolved
//! value is described in a line for the run to print.

use crate::fmath;
use crate::io::read::maneuver::{ManeuverFile, Relative, Response};
use crate::sim::analysis::linear::linearize;
use crate::sim::analysis::stall::lift_peak;
use crate::sim::analysis::trim::{TrimTarget, trim};
use crate::sim::engine::SimConfig;
use crate::sim::engine::evaluate::evaluate;
use crate::sim::models::aircraft::{Aircraft, Controls};
use crate::sim::models::environment::Environment;
use crate::sim::models::gear::Terrain;
use crate::sim::models::maneuver::{Channel, Shape, When};
use crate::sim::models::stall::stall_speed_mps;
use crate::sim::models::state::{State, quat_from_euler};
use crate::units::{G0_MPS2, MPS_PER_KT};
use nalgebra::Vector3;

use super::StartPoint;

/// Why a relative value cannot be resolved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct RelativeError(pub String);

/// The design's stall: what speeds over V_s are multiples of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stall {
    /// The lift curve's peak.
    pub cl_max: f64,
    /// Its angle of attack \[rad\].
    pub alpha_cl_max_rad: f64,
    /// The 1-g stall speed at the field \[m/s\] (true airspeed).
    pub vs_mps: f64,
}

/// The design's stall in `env`: CL_max from the static lift curve (its stall model, or the
/// tables' peak), at the field's density.
pub fn stall(ac: &Aircraft, env: &Environment) -> Stall {
    let (alpha, cl_max) = lift_peak(&ac.aero, true);
    let Terrain::Flat { elevation_m } = env.terrain;
    let rho = crate::atmos::us76(elevation_m, crate::atmos::AltitudeKind::Geometric, env.delta_t_k).density_kg_m3;
    let vs = stall_speed_mps(ac.mass.mass_kg() * G0_MPS2, rho, ac.reference.area_m2, cl_max);
    Stall { cl_max, alpha_cl_max_rad: alpha, vs_mps: vs }
}

fn kt(v: f64) -> String {
    format!("{:.1} kt ({:.2} m/s)", v / MPS_PER_KT, v)
}

/// `m` with its speeds over V_s made speeds, and a line for each.
pub fn resolve_speeds(m: &ManeuverFile, s: &Stall) -> Result<(ManeuverFile, Vec<String>), RelativeError> {
    let mut out = m.clone();
    let mut notes = Vec::new();
    let rel: &Relative = &m.relative;
    if rel.is_empty() {
        return Ok((out, notes));
    }
    if !(s.vs_mps.is_finite() && s.vs_mps > 0.0 && s.cl_max > 0.0) {
        return Err(RelativeError(format!(
            "the manoeuvre states speeds over V_s, but the package's lift curve peaks at CL {:.3}: give it a stall model ([aero.stall] cl_max)",
            s.cl_max
        )));
    }
    let basis = format!("V_s {} at CL_max {:.3}", kt(s.vs_mps), s.cl_max);
    if let (Some(r), Some(a)) = (rel.approach_tas_over_vs, out.approach.as_mut()) {
        a.tas_mps = r * s.vs_mps;
        notes.push(format!("approach tas_over_vs = {r}: {} ({basis})", kt(a.tas_mps)));
    }
    for &(k, r) in &rel.input_tas_over_vs {
        if let Some(i) = out.maneuver.inputs.get_mut(k) {
            i.when = When::TasAtLeast(r * s.vs_mps);
            let line = m.input_sources.get(k).map_or(0, |x| x.0);
            notes.push(format!("line {line}: when_tas_over_vs = {r}: {} ({basis})", kt(r * s.vs_mps)));
        }
    }
    for &k in &rel.input_stall {
        if let Some(i) = out.maneuver.inputs.get_mut(k) {
            i.when = When::AlphaAtLeast(s.alpha_cl_max_rad);
            let line = m.input_sources.get(k).map_or(0, |x| x.0);
            notes.push(format!(
                "line {line}: when = \"stall\": alpha {:.2} deg (CL_max's)",
                s.alpha_cl_max_rad.to_degrees()
            ));
        }
    }
    for &(k, r) in &rel.gust_tas_over_vs {
        if let Some(g) = out.maneuver.gusts.get_mut(k) {
            g.when = When::TasAtLeast(r * s.vs_mps);
            notes.push(format!("gust {}: when_tas_over_vs = {r}: {} ({basis})", k + 1, kt(r * s.vs_mps)));
        }
    }
    Ok((out, notes))
}

/// The static lift curve's angle of attack for a lift coefficient, on its rising part below
/// CL_max (bisection).
fn alpha_for_cl(ac: &Aircraft, s: &Stall, cl: f64) -> f64 {
    let (mut lo, mut hi) = (-20f64.to_radians(), s.alpha_cl_max_rad);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if ac.aero.cl_static(mid) < cl {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A flying state like `base` (its place, 50 m higher when on the ground, and heading), wings
/// level at `tas` and angle of attack `alpha`, no rates, the engine steady at `throttle`.
fn flying(ac: &Aircraft, env: &Environment, base: &State, tas: f64, alpha: f64, throttle: f64) -> State {
    let mut s = *base;
    let Terrain::Flat { elevation_m } = env.terrain;
    if -s.pos_ned_m.z - elevation_m < 50.0 {
        s.pos_ned_m.z = -(elevation_m + 50.0);
    }
    let psi = base.euler_rad().z;
    s.vel_body_mps = Vector3::new(tas * fmath::cos(alpha), 0.0, tas * fmath::sin(alpha));
    s.quat = quat_from_euler(0.0, alpha, psi);
    s.omega_body_rps = Vector3::zeros();
    s.stalled = false;
    let rho = crate::atmos::us76(-s.pos_ned_m.z, crate::atmos::AltitudeKind::Geometric, env.delta_t_k).density_kg_m3;
    match ac.propulsion.powerplant() {
        Some(p) => s.power.shaft_rad_s = p.steady_speed_rad_s(throttle, rho, tas * fmath::cos(alpha), s.power.charge_c),
        None => s.thrust_n = ac.propulsion.thrust_command_n(throttle, tas),
    }
    s
}

/// The pitch acceleration \[rad/s^2\] of the engine's own model at `s` with controls `u`.
fn q_dot(ac: &Aircraft, env: &Environment, s: &State, u: &Controls) -> f64 {
    evaluate(ac, env, s, u, 0.0).derivative.omega_body_rps.y
}

/// The elevator that balances the pitching moment at `s` (the engine's model: the tables, the
/// stall, the thrust and the slipstream), by bisection within the limits; `None` when no
/// deflection within them does.
fn elevator_balancing(ac: &Aircraft, env: &Environment, s: &State, u: &Controls) -> Option<f64> {
    let [lo, hi] = ac.controls.elevator_rad;
    bisect(lo, hi, |d| q_dot(ac, env, s, &Controls { elevator_rad: d, ..*u }))
}

/// The aileron that balances the rolling moment at `s`, as [`elevator_balancing`].
fn aileron_balancing(ac: &Aircraft, env: &Environment, s: &State, u: &Controls) -> Option<f64> {
    let [lo, hi] = ac.controls.aileron_rad;
    let f = |d: f64| evaluate(ac, env, s, &Controls { aileron_rad: d, ..*u }, 0.0).derivative.omega_body_rps.x;
    bisect(lo, hi, f)
}

/// The root of `f` between `lo` and `hi` by bisection, if it changes sign there.
fn bisect(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Option<f64> {
    let (mut a, mut b) = (lo, hi);
    let fa = f(a);
    let fb = f(b);
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return None;
    }
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if f(m).signum() == fa.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

/// Sizes the amplitudes of `m` that ask for a response, on the engine's own model (the
/// tables, the stall, the thrust and the slipstream), and describes each:
///
/// - an elevator target (a CL, past the stall, back to trim) is the elevator that balances
///   the pitching moment at the target's angle of attack, wings level with no rates, less the
///   elevator of the previous target on the channel (the first: the start's). A CL is balanced
///   at the speed where it holds 1 g (V_s / sqrt(CL / CL_max)), with the throttle the inputs
///   before it set. Past the stall the separated flow has no useful balance: the target is the
///   balance at CL_max's angle (at V_s) continued by the attached branch's slope over the 2 deg
///   below it, within the limits;
/// - a load factor, a roll rate or a sideslip are steady responses of the linear model about
///   the start (the trim): a pull-up's pitch rate from the w and q equations, a roll from the
///   p equation, a sideslip from the r equation.
pub fn resolve_amplitudes(
    m: &mut ManeuverFile,
    ac: &Aircraft,
    cfg: &SimConfig,
    start: &StartPoint,
    s: &Stall,
) -> Result<Vec<String>, RelativeError> {
    let mut notes = Vec::new();
    if m.relative.amplitudes.is_empty() {
        return Ok(notes);
    }
    let env = &cfg.env;
    let tas0 = start.state.vel_body_mps.norm();
    let in_flight = tas0 > 0.5 * s.vs_mps;
    let deg = |x: f64| x.to_degrees();
    let alpha0 = fmath::atan2(start.state.vel_body_mps.z, start.state.vel_body_mps.x);
    let linear = in_flight.then(|| linearize(ac, cfg, &start.state, &start.controls));
    // the previous elevator target, and the speed and throttle it was balanced at
    let mut elevator_prev = start.controls.elevator_rad;
    let mut aileron_prev = start.controls.aileron_rad;
    let mut tas_eval;
    let rel = m.relative.amplitudes.clone();
    for (k, r) in rel {
        let line = m.input_sources.get(k).map_or(0, |x| x.0);
        let throttle = (start.controls.throttle
            + m.maneuver.inputs[..k]
                .iter()
                .filter(|i| i.channel == Channel::Throttle && i.shape == Shape::Step)
                .map(|i| i.amplitude)
                .sum::<f64>())
        .clamp(0.0, 1.0);
        let lin = |what: &str| {
            linear.as_ref().ok_or_else(|| {
                RelativeError(format!(
                    "line {line}: {what} is sized at the start's trim, but this manoeuvre starts on the ground: start it in flight"
                ))
            })
        };
        let (amplitude, note) = match r {
            Response::LoadFactor(n) => {
                let l = lin("amplitude_g")?;
                // steady pull-up: w' = 0 and q' = 0 with the pitch rate q = n g / V
                let (aww, awq, aqw, aqq) = (l.a[(2, 2)], l.a[(2, 4)], l.a[(4, 2)], l.a[(4, 4)]);
                let (bw, bq) = (l.b[(2, 0)], l.b[(4, 0)]);
                let det = aww * aqq - awq * aqw;
                // dq/d(elevator) from [aww awq; aqw aqq] [dw; dq] = -[bw; bq]
                let dq = -(aww * bq - aqw * bw) / det;
                let per_rad = dq * tas0 / G0_MPS2;
                if !(per_rad.is_finite() && per_rad != 0.0) {
                    return Err(RelativeError(format!(
                        "line {line}: amplitude_g: the elevator moves no load factor here"
                    )));
                }
                let a = n / per_rad;
                (
                    a,
                    format!(
                        "amplitude_g = {n}: elevator {:+.2} deg ({:.3} g per deg up, a steady pull-up at {})",
                        deg(a),
                        -per_rad.to_radians(),
                        kt(tas0)
                    ),
                )
            }
            Response::RollRate(p) => {
                let l = lin("amplitude_roll_dps")?;
                let (lp, lda) = (l.a[(3, 3)], l.b[(3, 1)]);
                if !(lp < 0.0 && lda != 0.0) {
                    return Err(RelativeError(format!(
                        "line {line}: amplitude_roll_dps needs roll damping and aileron power (L_p {lp:.3}, L_da {lda:.3})"
                    )));
                }
                let a = -lp * p / lda;
                (
                    a,
                    format!(
                        "amplitude_roll_dps = {:.1}: aileron {:+.2} deg (the steady roll rate: L_p {lp:.3} /s, L_da {lda:.2} /s^2)",
                        deg(p),
                        deg(a)
                    ),
                )
            }
            Response::Sideslip(b) => {
                let l = lin("amplitude_beta_deg")?;
                let (nv, ndr) = (l.a[(5, 1)], l.b[(5, 2)]);
                if !(nv > 0.0 && ndr != 0.0) {
                    return Err(RelativeError(format!(
                        "line {line}: amplitude_beta_deg needs weathercock stability and rudder power (N_v {nv:.4}, N_dr {ndr:.3})"
                    )));
                }
                let a = -nv * b * tas0 / ndr;
                (
                    a,
                    format!(
                        "amplitude_beta_deg = {:.1}: rudder {:+.2} deg (the steady sideslip: N_v {nv:.4}, N_dr {ndr:.2})",
                        deg(b),
                        deg(a)
                    ),
                )
            }
            Response::ClimbThrottle(gamma) => {
                let v = 1.3 * s.vs_mps;
                let Terrain::Flat { elevation_m } = env.terrain;
                let altitude = (-start.state.pos_ned_m.z).max(elevation_m + 50.0);
                let heading_rad = start.state.euler_rad().z;
                let target =
                    TrimTarget { tas_mps: v, altitude_m: altitude, gamma_rad: gamma, turn_rate_rps: 0.0, heading_rad };
                let t = trim(ac, cfg, &target).map_err(|e| {
                    RelativeError(format!(
                        "line {line}: amplitude_climb_deg = {:.1}: no trim at 1.3 V_s: {e}",
                        deg(gamma)
                    ))
                })?;
                let a = t.controls.throttle - throttle;
                (
                    a,
                    format!(
                        "amplitude_climb_deg = {:.1}: throttle {a:+.3} to {:.3} (the trim's at {})",
                        deg(gamma),
                        t.controls.throttle,
                        kt(v)
                    ),
                )
            }
            Response::AgainstTorque => {
                // wings level in a climb at 1.3 V_s (CL_max / 1.69) at this throttle
                let v = 1.3 * s.vs_mps;
                let st = flying(ac, env, &start.state, v, alpha_for_cl(ac, s, s.cl_max / 1.69), throttle);
                let u = Controls { throttle, ..start.controls };
                let target = aileron_balancing(ac, env, &st, &u).ok_or_else(|| {
                    RelativeError(format!(
                        "line {line}: amplitude_against_torque: no aileron within its limits holds the wings level"
                    ))
                })?;
                // from the previous torque target (the first from the start's aileron)
                let a = target - aileron_prev;
                aileron_prev = target;
                (
                    a,
                    format!(
                        "amplitude_against_torque: aileron {:+.2} deg (the rolling moment balanced at {}, throttle {throttle:.2})",
                        deg(a),
                        kt(v)
                    ),
                )
            }
            Response::ClOverClMax(_) | Response::PastStall(_) | Response::ToTrim => {
                let (alpha_t, what) = match r {
                    Response::ClOverClMax(f) => (
                        alpha_for_cl(ac, s, f * s.cl_max),
                        format!("amplitude_cl_over_cl_max = {f} (CL {:.3})", f * s.cl_max),
                    ),
                    Response::PastStall(x) => {
                        (s.alpha_cl_max_rad + x, format!("amplitude_past_stall_deg = {:.1}", deg(x)))
                    }
                    _ => (alpha0, "amplitude_to_trim".to_string()),
                };
                // a lift coefficient is held at 1 g at V_s / sqrt(CL / CL_max); past the stall, at V_s
                tas_eval = match r {
                    Response::ClOverClMax(f) => s.vs_mps / f.max(0.05).sqrt(),
                    _ => s.vs_mps,
                };
                let u = Controls { throttle, ..start.controls };
                let balance = |alpha: f64| {
                    let st = flying(ac, env, &start.state, tas_eval, alpha, throttle);
                    elevator_balancing(ac, env, &st, &u).ok_or_else(|| {
                        RelativeError(format!(
                            "line {line}: {what}: no elevator within its limits holds alpha {:.1} deg at {}",
                            deg(alpha),
                            kt(tas_eval)
                        ))
                    })
                };
                let target = match r {
                    Response::ToTrim => start.controls.elevator_rad,
                    // past the stall the balance is the separated flow's: take the attached
                    // branch's slope over the last 2 deg below CL_max's angle onward
                    Response::PastStall(x) => {
                        let step = 2f64.to_radians();
                        let (d1, d0) = (balance(s.alpha_cl_max_rad)?, balance(s.alpha_cl_max_rad - step)?);
                        let [lo, hi] = ac.controls.elevator_rad;
                        (d1 + (d1 - d0) / step * x).clamp(lo, hi)
                    }
                    _ => balance(alpha_t)?,
                };
                let a = target - elevator_prev;
                elevator_prev = target;
                (
                    a,
                    format!(
                        "{what}: alpha {:.2} deg, elevator {:+.2} deg to {:+.2} deg (pitch balanced at {}, throttle {throttle:.2})",
                        deg(alpha_t),
                        deg(a),
                        deg(target),
                        kt(tas_eval)
                    ),
                )
            }
        };
        if !amplitude.is_finite() {
            return Err(RelativeError(format!("line {line}: the amplitude sized is not finite")));
        }
        if let Some(i) = m.maneuver.inputs.get_mut(k) {
            i.amplitude = amplitude;
        }
        notes.push(format!("line {line}: {note}"));
    }
    Ok(notes)
}
