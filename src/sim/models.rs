//! The physical models that turn a state into a state derivative: environment (atmosphere,
//! gravity, wind), air data, aerodynamics, propulsion, then the equations of motion.
//!
//! Evaluation order inside [`evaluate`] (each needs the ones before it):
//! 1. attitude matrix from the quaternion;
//! 2. atmosphere at the current altitude (US 1976 + temperature offset);
//! 3. air data: air-relative velocity (body velocity minus the wind rotated into body axes),
//!    then V, alpha, beta (eqs. 56-58), dynamic pressure (eq. 59), Mach, nondimensional rates;
//! 4. aerodynamic coefficients (table sums), forces rotated from stability to body axes (eq. 1)
//!    and moments, with alpha-dot solved together with the forces when the model has
//!    alpha-dot terms;
//! 5. propulsion: the lagged thrust along body x, or the propeller's forces and moments and its
//!    slipstream's dynamic pressure over the tail (which then scales the elevator and rudder
//!    terms);
//! 6. gravity at the current altitude;
//! 7. the rigid-body equations of motion, and the thrust-lag or shaft, charge and fuel
//!    derivatives.

use super::aero::{AeroCoefficients, AeroInputs, Coefficient, Variable};
use super::aircraft::{Aircraft, Controls};
use super::eom::{Wrench, body_acceleration, rigid_body};
use super::gear::{Contacts, GearControls, MAX_CONTACTS, Terrain, normal_wrench};
use super::powerplant::PowerReadout;
use super::state::{State, dcm_ned_to_body};
use super::wind::{Gusts, Shear, TurbulenceSpec};
use crate::atmos::{Air, AltitudeKind, us76};
use crate::fmath;
use nalgebra::Vector3;

/// The gravity model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gravity {
    /// Constant g (the thesis: 32.174 ft/s^2).
    Constant {
        /// g \[m/s^2\].
        g_mps2: f64,
    },
    /// g0 (R / (R + h))^2.
    InverseSquare {
        /// Gravity at h = 0 \[m/s^2\].
        g0_mps2: f64,
        /// Radius at h = 0 \[m\].
        radius_m: f64,
    },
}

impl Gravity {
    /// Gravity \[m/s^2\] at altitude \[m\].
    pub fn at(&self, altitude_m: f64) -> f64 {
        match *self {
            Gravity::Constant { g_mps2 } => g_mps2,
            Gravity::InverseSquare { g0_mps2, radius_m } => {
                let r = radius_m / (radius_m + altitude_m);
                g0_mps2 * r * r
            }
        }
    }
}

/// The environment the aircraft flies in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Gravity model.
    pub gravity: Gravity,
    /// Constant wind, the velocity of the air relative to the earth, NED \[m/s\].
    pub wind_ned_mps: Vector3<f64>,
    /// Temperature offset from the standard day \[K\].
    pub delta_t_k: f64,
    /// The ground.
    pub terrain: Terrain,
    /// Continuous turbulence (stepped by the engine; trim and linearization leave it out).
    pub turbulence: Option<TurbulenceSpec>,
    /// The logarithmic mean wind near the ground, added to `wind_ned_mps`.
    pub shear: Option<Shear>,
    /// The turbulence and discrete gusts held over the present step (set by the engine each
    /// step; zero outside a running simulation).
    pub gusts: Gusts,
}

impl Environment {
    /// The mean wind (constant plus shear) at `agl_m` above the ground, NED \[m/s\].
    pub fn mean_wind_ned_mps(&self, agl_m: f64) -> Vector3<f64> {
        match &self.shear {
            Some(s) => self.wind_ned_mps + s.wind_ned_mps(agl_m),
            None => self.wind_ned_mps,
        }
    }

    /// The air's velocity at state `s` with the attitude matrix `c` (NED to body), body axes:
    /// the mean wind, the NED gusts and the body-axis turbulence and gusts \[m/s\].
    pub fn air_velocity_body_mps(&self, s: &State, c: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
        let agl = self.terrain.height_above_m(&s.pos_ned_m);
        c * (self.mean_wind_ned_mps(agl) + self.gusts.vel_ned_mps) + self.gusts.vel_body_mps
    }

    /// The total wind at state `s`, NED \[m/s\] (what the record calls `wind_*_mps`). Summed
    /// directly, not as `C^T (v - v_air)`: `C^T C` is the identity only to the quaternion's norm
    /// error (1e-10 here), which that form would put into the record.
    pub fn total_wind_ned_mps(&self, s: &State) -> Vector3<f64> {
        let agl = self.terrain.height_above_m(&s.pos_ned_m);
        let c = dcm_ned_to_body(&s.quat);
        self.mean_wind_ned_mps(agl) + self.gusts.vel_ned_mps + c.transpose() * self.gusts.vel_body_mps
    }

    /// Lays the user's moving-air settings over this environment: the turbulence and shear
    /// they ask for, and their constant wind when they give one.
    pub fn set_air(&mut self, a: &super::wind::AirSettings) {
        self.turbulence = a.turbulence();
        self.shear = a.shear();
        if let Some(w) = a.wind_ned_mps {
            self.wind_ned_mps = Vector3::from(w);
        }
    }

    /// Whether the air moves (a wind, shear or turbulence; gusts are the session's).
    pub fn has_wind(&self) -> bool {
        self.wind_ned_mps != Vector3::zeros() || self.shear.is_some() || self.turbulence.is_some()
    }
}

impl Default for Environment {
    /// Constant standard gravity, still air, standard day, flat ground at sea level.
    fn default() -> Self {
        Environment {
            gravity: Gravity::Constant { g_mps2: crate::units::G0_MPS2 },
            wind_ned_mps: Vector3::zeros(),
            delta_t_k: 0.0,
            terrain: Terrain::default(),
            turbulence: None,
            shear: None,
            gusts: Gusts::default(),
        }
    }
}

/// Below this airspeed the angles of the flow and the nondimensional rates are faded out:
/// `alpha` and `beta` are multiplied by a C1 smoothstep of `V / LOW_SPEED_MPS` (exactly 1 above
/// it, 0 at rest), and the rates are made nondimensional with `max(V, LOW_SPEED_MPS)`. Both stay
/// defined and continuous down to rest, and nothing changes above this speed, where every
/// flight is. The forces they multiply scale with `V^2` and are nil there anyway (0.6 Pa of
/// dynamic pressure at 1 m/s). JSBSim likewise zeroes alpha and beta below a threshold speed.
pub const LOW_SPEED_MPS: f64 = 1.0;

/// The C1 smoothstep `3 x^2 - 2 x^3` of `x` clamped to 0..1.
fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Air data at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// True airspeed \[m/s\].
    pub tas_mps: f64,
    /// Angle of attack \[rad\].
    pub alpha_rad: f64,
    /// Sideslip \[rad\].
    pub beta_rad: f64,
    /// Dynamic pressure \[Pa\].
    pub qbar_pa: f64,
    /// Mach number.
    pub mach: f64,
    /// The atmosphere.
    pub air: Air,
    /// Nondimensional rates p b/2V, q c/2V, r b/2V.
    pub rates_hat: Vector3<f64>,
    /// Velocity relative to the air, body axes \[m/s\].
    pub v_air_body_mps: Vector3<f64>,
}

/// What the ground contact needs beyond the state: the friction held over the step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GroundInput {
    /// Friction forces and moments, body axes, held over the step.
    pub friction: Wrench,
}

/// Everything computed in one evaluation of the models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The state derivative.
    pub derivative: State,
    /// Air data.
    pub air: AirData,
    /// Aerodynamic coefficients (body axes, CD including CD0).
    pub coefficients: AeroCoefficients,
    /// Aerodynamic plus thrust wrench.
    pub wrench: Wrench,
    /// Gravity used \[m/s^2\].
    pub gravity_mps2: f64,
    /// Thrust acting \[N\].
    pub thrust_n: f64,
    /// Rate of change of the angle of attack \[rad/s\] (solved with the forces).
    pub alpha_dot_rps: f64,
    /// The propeller's readings (zero without one).
    pub power: PowerReadout,
}

/// Air data from the state (eqs. 56-59).
pub fn air_data(ac: &Aircraft, env: &Environment, s: &State) -> AirData {
    air_data_with(ac, env, s, &dcm_ned_to_body(&s.quat))
}

/// Air data with the attitude matrix `c` (NED to body) already computed.
fn air_data_with(ac: &Aircraft, env: &Environment, s: &State, c: &nalgebra::Matrix3<f64>) -> AirData {
    let v_air = s.vel_body_mps - env.air_velocity_body_mps(s, c);
    let tas = v_air.norm();
    let mut alpha = fmath::atan2(v_air.z, v_air.x);
    let mut beta = if tas > 1e-9 { fmath::asin((v_air.y / tas).clamp(-1.0, 1.0)) } else { 0.0 };
    if tas < LOW_SPEED_MPS {
        let fade = smoothstep(tas / LOW_SPEED_MPS);
        alpha *= fade;
        beta *= fade;
    }
    let air = us76(s.altitude_m(), AltitudeKind::Geometric, env.delta_t_k);
    let v_hat = tas.max(LOW_SPEED_MPS);
    let r = &ac.reference;
    // the aerodynamic rates are relative to the air, which turbulence rotates (as JSBSim's)
    let w = s.omega_body_rps - env.gusts.rates_body_rps;
    AirData {
        tas_mps: tas,
        alpha_rad: alpha,
        beta_rad: beta,
        qbar_pa: 0.5 * air.density_kg_m3 * tas * tas,
        mach: tas / air.speed_of_sound_mps,
        air,
        rates_hat: Vector3::new(
            w.x * r.span_m / (2.0 * v_hat),
            w.y * r.chord_m / (2.0 * v_hat),
            w.z * r.span_m / (2.0 * v_hat),
        ),
        v_air_body_mps: v_air,
    }
}

/// Sets the engine's states in `s` to their steady values at `throttle` in the air at `s`
/// ([`super::aircraft::Propulsion::settle`]).
pub fn settle_engine(ac: &Aircraft, env: &Environment, s: &mut State, throttle: f64) {
    let air = air_data(ac, env, s);
    ac.propulsion.settle(s, throttle, &air.v_air_body_mps, air.air.density_kg_m3);
}

/// The aerodynamic model's inputs from the air data and controls, indexed by [`Variable`];
/// alpha-dot is left at 0 (only [`evaluate`] knows it).
pub fn aero_inputs(air: &AirData, u: &Controls) -> AeroInputs {
    let mut x = [0.0; Variable::COUNT];
    x[Variable::Alpha as usize] = air.alpha_rad;
    x[Variable::Beta as usize] = air.beta_rad;
    x[Variable::DeltaA as usize] = u.aileron_rad;
    x[Variable::DeltaE as usize] = u.elevator_rad;
    x[Variable::DeltaR as usize] = u.rudder_rad;
    x[Variable::PHat as usize] = air.rates_hat.x;
    x[Variable::QHat as usize] = air.rates_hat.y;
    x[Variable::RHat as usize] = air.rates_hat.z;
    x
}

/// The aerodynamic force \[N\] in body axes for coefficients `c`: stability axes
/// \[-D, Y, -L\] rotated to body axes by alpha (thesis eq. 1). Linear in `c`.
fn aero_force(qs: f64, c: &[f64; 6], sin_alpha: f64, cos_alpha: f64) -> Vector3<f64> {
    let (cl, cd) = (c[Coefficient::CL as usize], c[Coefficient::CD as usize]);
    Vector3::new(
        qs * (-cd * cos_alpha + cl * sin_alpha),
        qs * c[Coefficient::CY as usize],
        qs * (-cd * sin_alpha - cl * cos_alpha),
    )
}

/// Evaluates every model at state `s` with control positions `u` (order in the module docs);
/// `k_lambda_per_s` is the quaternion norm-correction term, frozen over a step by the caller.
///
/// Alpha-dot terms (CL, Cm ... against `alpha_dot_hat`) make the equations implicit: the
/// force depends on alpha-dot, which depends on the acceleration the force causes. Both
/// dependences are linear (alpha-dot enters through slopes only, and
/// `alpha' = (u w' - w u') / (u^2 + w^2)` of the air-relative velocity is linear in the
/// acceleration), so alpha-dot is solved exactly: `a = a0 + k a`, `a = a0 / (1 - k)`.
pub fn evaluate(ac: &Aircraft, env: &Environment, s: &State, u: &Controls, k_lambda_per_s: f64) -> Evaluation {
    evaluate_with(ac, env, s, u, k_lambda_per_s, &GroundInput::default())
}

/// [`evaluate`] with the ground contact's friction (what the integrator's stages call).
pub fn evaluate_with(
    ac: &Aircraft,
    env: &Environment,
    s: &State,
    u: &Controls,
    k_lambda_per_s: f64,
    ground: &GroundInput,
) -> Evaluation {
    evaluate_inner(ac, env, s, u, k_lambda_per_s, ground, None)
}

/// [`evaluate_with`], and each contact's state (compression, normal force, steering).
pub fn evaluate_contacts(
    ac: &Aircraft,
    env: &Environment,
    s: &State,
    u: &Controls,
    k_lambda_per_s: f64,
    ground: &GroundInput,
) -> (Evaluation, Contacts) {
    let mut contacts = Contacts { n: ac.ground.contacts.len().min(MAX_CONTACTS), ..Contacts::default() };
    let e = evaluate_inner(ac, env, s, u, k_lambda_per_s, ground, Some(&mut contacts));
    (e, contacts)
}

fn evaluate_inner(
    ac: &Aircraft,
    env: &Environment,
    s: &State,
    u: &Controls,
    k_lambda_per_s: f64,
    ground: &GroundInput,
    contacts: Option<&mut Contacts>,
) -> Evaluation {
    let c_nb = dcm_ned_to_body(&s.quat);
    let air = air_data_with(ac, env, s, &c_nb);
    // sin and cos of alpha from the air-relative velocity (u, w) without trigonometry
    let v_air = air.v_air_body_mps;
    let vxz2 = v_air.x * v_air.x + v_air.z * v_air.z;
    let (sa, ca) = if vxz2 > 1e-24 {
        let vxz = vxz2.sqrt();
        (v_air.z / vxz, v_air.x / vxz)
    } else {
        (0.0, 1.0)
    };
    let qs = air.qbar_pa * ac.reference.area_m2;
    let thrust_cmd = ac.propulsion.thrust_command_n(u.throttle, air.tas_mps);
    let lag = ac.propulsion.lag_s();
    let power = ac.propulsion.powerplant().map(|p| {
        let floor = 0.5 * air.air.density_kg_m3 * LOW_SPEED_MPS * LOW_SPEED_MPS;
        p.evaluate(&s.power, u.throttle, air.air.density_kg_m3, &v_air, &s.omega_body_rps, floor)
    });
    let (thrust, f_prop, m_prop) = match &power {
        None => (if lag > 0.0 { s.thrust_n } else { thrust_cmd }, Vector3::zeros(), Vector3::zeros()),
        Some(p) => (p.thrust_n, p.force_body_n, p.moment_body_nm),
    };
    let mut coefficients = match power.as_ref().map(|p| p.tail_q_ratio).filter(|r| *r != [1.0, 1.0]) {
        None => ac.aero.eval_in(&aero_inputs(&air, u), s.stalled),
        Some(ratio) => ac.aero.eval_weighted(&aero_inputs(&air, u), s.stalled, &tail_weights(ratio)),
    };
    let g = env.gravity.at(s.altitude_m());
    let sensitivity = ac.aero.alpha_dot_sensitivity();
    let solve = vxz2 > 1e-24 && sensitivity.iter().any(|d| *d != 0.0);
    let om = s.omega_body_rps;
    // alpha' from a body acceleration v': the air-relative acceleration is
    // v' + omega x (C W) - C dW/dt, since (C W)' = -omega x (C W) + C W' for the NED wind W
    // (the mean wind, whose shear changes it with height, and the NED gusts, held over the
    // step); the body-axis turbulence and gusts are held over the step in body axes
    let wind_body = s.vel_body_mps - v_air - env.gusts.vel_body_mps;
    let shear_rate = match &env.shear {
        Some(sh) => {
            let climb = -(c_nb.transpose() * s.vel_body_mps).z;
            c_nb * sh.gradient_ned_per_s(env.terrain.height_above_m(&s.pos_ned_m)) * climb
        }
        None => Vector3::zeros(),
    };
    let alpha_rate = |vel_dot: &Vector3<f64>| {
        let a = vel_dot + om.cross(&wind_body) - shear_rate;
        (v_air.x * a.z - v_air.z * a.x) / vxz2
    };
    let gear_u = || GearControls { brake: u.brake, steer: u.steer, rudder_norm: ac.controls.rudder_norm(u.rudder_rad) };
    let near = !ac.ground.contacts.is_empty() && env.terrain.height_above_m(&s.pos_ned_m) <= ac.ground.reach_m + 1e-3;
    let (f_gear, m_gear) = match contacts {
        _ if !near => (Vector3::zeros(), Vector3::zeros()),
        Some(out) => {
            let (f, m) = normal_wrench(&ac.ground, &env.terrain, s, &c_nb, &gear_u(), Some(&mut out.states));
            out.force_body_n = f;
            out.moment_body_nm = m;
            (f, m)
        }
        None => normal_wrench(&ac.ground, &env.terrain, s, &c_nb, &gear_u(), None),
    };
    // every force but the aerodynamic one (which alpha-dot changes)
    let f_thrust = if power.is_some() { f_prop } else { Vector3::new(thrust, 0.0, 0.0) };
    let f_other = f_thrust + f_gear + ground.friction.force_body_n;
    let mut f_aero = aero_force(qs, &coefficients.c, sa, ca);
    let mut solved_alpha_dot = None;
    if solve {
        let m = ac.mass.mass_kg();
        let alpha_dot0 = alpha_rate(&body_acceleration(s, &c_nb, &(f_aero + f_other), g, m));
        // per unit alpha_dot_hat: the force change and the alpha' its acceleration adds
        let df = aero_force(qs, &sensitivity, sa, ca) / m;
        let per_hat = (v_air.x * df.z - v_air.z * df.x) / vxz2;
        let hat_per_rate = ac.reference.chord_m / (2.0 * air.tas_mps.max(LOW_SPEED_MPS));
        let den = 1.0 - hat_per_rate * per_hat;
        // faded out below LOW_SPEED_MPS with alpha itself (exactly 1 above it)
        let fade = smoothstep(air.tas_mps / LOW_SPEED_MPS);
        let hat = fade * hat_per_rate * alpha_dot0 / if den.abs() > 1e-9 { den } else { 1.0 };
        solved_alpha_dot = Some(hat / hat_per_rate);
        for (c, d) in coefficients.c.iter_mut().zip(sensitivity) {
            *c += hat * d;
        }
        f_aero = aero_force(qs, &coefficients.c, sa, ca);
    }
    let c = &coefficients.c;
    // about the moment reference point of the data, then transferred to the c.g.:
    // M_cg = M_ref + (r_ref - r_cg) x F = M_ref - d x F with d = r_cg - r_ref
    let m_aero = Vector3::new(
        qs * ac.reference.span_m * c[Coefficient::Cl as usize],
        qs * ac.reference.chord_m * c[Coefficient::Cm as usize],
        qs * ac.reference.span_m * c[Coefficient::Cn as usize],
    ) - ac.cg_from_aero_ref_m.cross(&f_aero);
    let wrench = Wrench {
        force_body_n: f_aero + f_other,
        moment_body_nm: m_aero + m_gear + m_prop + ground.friction.moment_body_nm,
    };
    let mut derivative = rigid_body(s, &c_nb, &wrench, g, &ac.mass, k_lambda_per_s);
    derivative.thrust_n = if lag > 0.0 { (thrust_cmd - s.thrust_n) / lag } else { 0.0 };
    if let Some(p) = &power {
        derivative.power = p.derivative;
    }
    let alpha_dot_rps = match solved_alpha_dot {
        Some(a) => a,
        None if vxz2 > 1e-24 => alpha_rate(&derivative.vel_body_mps),
        None => 0.0,
    };
    Evaluation {
        derivative,
        air,
        coefficients,
        wrench,
        gravity_mps2: g,
        thrust_n: thrust,
        alpha_dot_rps,
        power: power.map(|p| p.readout()).unwrap_or_default(),
    }
}

/// The aerodynamic weights of the slipstream's dynamic-pressure ratios over the elevator and
/// the rudder: their control terms scale with them, every other term stays.
fn tail_weights(ratio: [f64; 2]) -> [f64; Variable::COUNT] {
    let mut w = [1.0; Variable::COUNT];
    w[Variable::DeltaE as usize] = ratio[0];
    w[Variable::DeltaR as usize] = ratio[1];
    w
}
