//! The validated aircraft the engine flies: SI units, radians, checked invariants.
//!
//! Built by the package loader; the engine never sees a file. Every constructor checks what
//! the physics needs (positive mass, a positive-definite inertia tensor, ordered limits), so
//! the engine can rely on it.

use super::aero::AeroModel;
use super::powerplant::Powerplant;
use super::state::State;
use nalgebra::{Matrix3, Vector3};
use std::fmt;

pub use vocab::Reference;

/// Mass and inertia about the CG in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    mass_kg: f64,
    inertia_kg_m2: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
}

/// Why an aircraft could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum AircraftError {
    /// A quantity that must be positive and finite is not.
    NotPositive(&'static str, f64),
    /// The inertia tensor is not symmetric positive definite (or breaks the triangle inequality).
    InertiaNotPhysical(String),
    /// A limit pair is not ordered min < max.
    BadLimits(&'static str),
}

impl fmt::Display for AircraftError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AircraftError::NotPositive(what, v) => write!(f, "{what} is {v}, must be > 0"),
            AircraftError::InertiaNotPhysical(why) => write!(f, "inertia tensor: {why}"),
            AircraftError::BadLimits(what) => write!(f, "{what}: min must be below max"),
        }
    }
}

impl MassProperties {
    /// Builds mass properties from the mass and the principal-plane moments with the product
    /// of inertia `ixz = integral of x z dm` (tensor element (1,3) is `-ixz`).
    pub fn new(mass_kg: f64, ixx: f64, iyy: f64, izz: f64, ixz: f64) -> Result<Self, AircraftError> {
        if !(mass_kg > 0.0 && mass_kg.is_finite()) {
            return Err(AircraftError::NotPositive("mass", mass_kg));
        }
        let inertia = Matrix3::new(ixx, 0.0, -ixz, 0.0, iyy, 0.0, -ixz, 0.0, izz);
        Self::from_tensor(mass_kg, inertia)
    }

    /// Builds mass properties from a full symmetric tensor \[kg m^2\].
    pub fn from_tensor(mass_kg: f64, inertia: Matrix3<f64>) -> Result<Self, AircraftError> {
        if !(mass_kg > 0.0 && mass_kg.is_finite()) {
            return Err(AircraftError::NotPositive("mass", mass_kg));
        }
        if inertia.iter().any(|x| !x.is_finite()) || (inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm() {
            return Err(AircraftError::InertiaNotPhysical("not symmetric and finite".into()));
        }
        if inertia.cholesky().is_none() {
            return Err(AircraftError::InertiaNotPhysical("not positive definite".into()));
        }
        let (a, b, c) = (inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)]);
        if a + b < c || b + c < a || a + c < b {
            return Err(AircraftError::InertiaNotPhysical(format!(
                "principal moments {a}, {b}, {c} break the triangle inequality"
            )));
        }
        let inertia_inv = inertia.try_inverse().ok_or_else(|| AircraftError::InertiaNotPhysical("singular".into()))?;
        Ok(MassProperties { mass_kg, inertia_kg_m2: inertia, inertia_inv })
    }

    /// Mass \[kg\].
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Inertia tensor about the CG, body axes \[kg m^2\].
    pub fn inertia_kg_m2(&self) -> &Matrix3<f64> {
        &self.inertia_kg_m2
    }

    /// Inverse of the inertia tensor.
    pub fn inertia_inv(&self) -> &Matrix3<f64> {
        &self.inertia_inv
    }
}

/// How thrust depends on throttle and airspeed in the `thrust` model. Thrust acts along body x
/// through the CG.
#[derive(Debug, Clone, PartialEq)]
pub enum ThrustModel {
    /// Thrust = throttle x maximum thrust (the thesis's model).
    Constant {
        /// Maximum thrust \[N\].
        max_thrust_n: f64,
    },
    /// Thrust = throttle x maximum thrust x fraction(TAS), linear interpolation, clamped.
    Table {
        /// Maximum (static) thrust \[N\].
        max_thrust_n: f64,
        /// True airspeed breakpoints \[m/s\], strictly increasing.
        tas_mps: Vec<f64>,
        /// Fraction of the maximum at each breakpoint.
        fraction: Vec<f64>,
    },
}

/// The propulsion system.
#[derive(Debug, Clone, PartialEq)]
pub enum Propulsion {
    /// The thesis's block: a thrust from the throttle through a first-order lag.
    Thrust {
        /// Thrust model.
        model: ThrustModel,
        /// First-order lag time constant \[s\]; 0 means no lag.
        lag_s: f64,
    },
    /// A propeller turned by an engine, its shaft speed a state
    /// ([`super::powerplant`]).
    Propeller(Box<Powerplant>),
}

impl Propulsion {
    /// The steady thrust \[N\] of the `thrust` model for `throttle` (0..1) at true airspeed
    /// `tas_mps` (0 for a propeller: its thrust follows its shaft speed).
    pub fn thrust_command_n(&self, throttle: f64, tas_mps: f64) -> f64 {
        let throttle = throttle.clamp(0.0, 1.0);
        match self {
            Propulsion::Thrust { model: ThrustModel::Constant { max_thrust_n }, .. } => throttle * max_thrust_n,
            Propulsion::Thrust { model: ThrustModel::Table { max_thrust_n, tas_mps: xs, fraction }, .. } => {
                throttle * max_thrust_n * interp_clamped(xs, fraction, tas_mps)
            }
            Propulsion::Propeller(_) => 0.0,
        }
    }

    /// The thrust lag \[s\] of the `thrust` model (0 for a propeller).
    pub fn lag_s(&self) -> f64 {
        match self {
            Propulsion::Thrust { lag_s, .. } => *lag_s,
            Propulsion::Propeller(_) => 0.0,
        }
    }

    /// The propeller, if the aircraft has one.
    pub fn powerplant(&self) -> Option<&Powerplant> {
        match self {
            Propulsion::Propeller(p) => Some(p),
            Propulsion::Thrust { .. } => None,
        }
    }

    /// Sets the engine's states in `s` to their steady values at `throttle`: the thrust lag's
    /// output, or the propeller's shaft speed for the air-relative velocity `v_air_body` at
    /// density `rho_kg_m3` (battery charge and fuel left as they are).
    pub fn settle(&self, s: &mut State, throttle: f64, v_air_body: &Vector3<f64>, rho_kg_m3: f64) {
        match self {
            Propulsion::Thrust { .. } => s.thrust_n = self.thrust_command_n(throttle, v_air_body.norm()),
            Propulsion::Propeller(p) => {
                s.thrust_n = 0.0;
                let v_axial = (v_air_body + s.omega_body_rps.cross(&p.position_m)).dot(&p.axis);
                s.power.shaft_rad_s = p.steady_speed_rad_s(throttle, rho_kg_m3, v_axial, s.power.charge_c);
            }
        }
    }
}

/// Linear interpolation, clamped at the ends; `xs` strictly increasing and as long as `ys`.
pub fn interp_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return 0.0;
    }
    if x <= xs[0] || n == 1 {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs[..n].partition_point(|&b| b <= x).clamp(1, n - 1) - 1;
    ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
}

/// Control positions: surfaces in radians, throttle, brake and steering normalized.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Elevator \[rad\], positive trailing edge down (nose down).
    pub elevator_rad: f64,
    /// Aileron \[rad\], positive right trailing edge down (roll left).
    pub aileron_rad: f64,
    /// Rudder \[rad\], positive trailing edge to port (nose left).
    pub rudder_rad: f64,
    /// Throttle, 0..1.
    pub throttle: f64,
    /// Wheel brakes, 0..1.
    pub brake: f64,
    /// Nose-wheel steering for wheels on their own channel, -1..1, positive right.
    pub steer: f64,
}

/// Control limits and optional actuator rate limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlLimits {
    /// Elevator \[min, max\] \[rad\].
    pub elevator_rad: [f64; 2],
    /// Aileron \[min, max\] \[rad\].
    pub aileron_rad: [f64; 2],
    /// Rudder \[min, max\] \[rad\].
    pub rudder_rad: [f64; 2],
    /// Surface rate limits \[rad/s\] (elevator, aileron, rudder); `None` for instantaneous.
    pub rate_limit_rps: [Option<f64>; 3],
}

impl ControlLimits {
    /// Validates that each pair is ordered and each rate limit positive.
    pub fn new(
        elevator_rad: [f64; 2],
        aileron_rad: [f64; 2],
        rudder_rad: [f64; 2],
        rate_limit_rps: [Option<f64>; 3],
    ) -> Result<Self, AircraftError> {
        for (name, l) in
            [("elevator limits", elevator_rad), ("aileron limits", aileron_rad), ("rudder limits", rudder_rad)]
        {
            let ordered = l[0].is_finite() && l[1].is_finite() && l[0] < l[1];
            if !ordered {
                return Err(AircraftError::BadLimits(name));
            }
        }
        for r in rate_limit_rps.iter().flatten() {
            if r.is_nan() || *r <= 0.0 {
                return Err(AircraftError::NotPositive("surface rate limit", *r));
            }
        }
        Ok(ControlLimits { elevator_rad, aileron_rad, rudder_rad, rate_limit_rps })
    }

    /// Clamps a command to the position limits (throttle and brake to 0..1, steering to
    /// -1..1).
    pub fn clamp(&self, c: &Controls) -> Controls {
        Controls {
            elevator_rad: c.elevator_rad.clamp(self.elevator_rad[0], self.elevator_rad[1]),
            aileron_rad: c.aileron_rad.clamp(self.aileron_rad[0], self.aileron_rad[1]),
            rudder_rad: c.rudder_rad.clamp(self.rudder_rad[0], self.rudder_rad[1]),
            throttle: c.throttle.clamp(0.0, 1.0),
            brake: c.brake.clamp(0.0, 1.0),
            steer: c.steer.clamp(-1.0, 1.0),
        }
    }

    /// The rudder position normalized to -1..1 by its limits (each side by its own).
    pub fn rudder_norm(&self, rudder_rad: f64) -> f64 {
        let l = self.rudder_rad;
        if rudder_rad >= 0.0 {
            if l[1] > 0.0 { rudder_rad / l[1] } else { 0.0 }
        } else if l[0] < 0.0 {
            -rudder_rad / l[0]
        } else {
            0.0
        }
    }

    /// Moves actuator positions `prev` toward the clamped command over `dt_s`, rate-limited.
    pub fn actuate(&self, prev: &Controls, cmd: &Controls, dt_s: f64) -> Controls {
        let target = self.clamp(cmd);
        let step = |p: f64, t: f64, limit: Option<f64>| match limit {
            Some(r) => p + (t - p).clamp(-r * dt_s, r * dt_s),
            None => t,
        };
        Controls {
            elevator_rad: step(prev.elevator_rad, target.elevator_rad, self.rate_limit_rps[0]),
            aileron_rad: step(prev.aileron_rad, target.aileron_rad, self.rate_limit_rps[1]),
            rudder_rad: step(prev.rudder_rad, target.rudder_rad, self.rate_limit_rps[2]),
            throttle: target.throttle,
            brake: target.brake,
            steer: target.steer,
        }
    }
}

/// Initial conditions, as in the thesis's airframe mask (appendix A), in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialConditions {
    /// Altitude above the flat-earth origin \[m\].
    pub altitude_m: f64,
    /// True airspeed \[m/s\].
    pub tas_mps: f64,
    /// Angle of attack \[rad\].
    pub alpha_rad: f64,
    /// Reference latitude and longitude of the flat-earth origin \[rad\].
    pub lat_lon_rad: [f64; 2],
    /// Heading of the flat-earth x axis, clockwise from true north \[rad\].
    pub frame_heading_rad: f64,
    /// Euler angles phi, theta, psi \[rad\].
    pub euler_rad: Vector3<f64>,
    /// Body rates p, q, r \[rad/s\].
    pub rates_rps: Vector3<f64>,
    /// Throttle 0..1.
    pub throttle: f64,
    /// Elevation of the field (the terrain) above sea level \[m\].
    pub field_elevation_m: f64,
    /// Heading of the runway, clockwise from true north \[rad\].
    pub runway_heading_rad: f64,
}

impl InitialConditions {
    /// The flat-earth frame's origin: its geodetic point (GPS0) at sea level and its heading.
    pub fn origin(&self) -> crate::geodetic::FlatEarthOrigin {
        crate::geodetic::FlatEarthOrigin {
            lat_rad: self.lat_lon_rad[0],
            lon_rad: self.lat_lon_rad[1],
            alt_m: 0.0,
            heading_rad: self.frame_heading_rad,
        }
    }
}

/// A validated aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// Name.
    pub name: String,
    /// Reference geometry.
    pub reference: Reference,
    /// Mass properties.
    pub mass: MassProperties,
    /// Where the c.g. is relative to the aerodynamic data's moment reference point (Tornado's
    /// `ref_point`), body axes \[m\]: the aerodynamic moments are transferred to the c.g.
    pub cg_from_aero_ref_m: Vector3<f64>,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// Control limits.
    pub controls: ControlLimits,
    /// Aerodynamics.
    pub aero: AeroModel,
    /// Initial conditions.
    pub initial: InitialConditions,
    /// Highest angle of attack trim may use \[rad\]: the angle of CL_max with a stall model, else
    /// the alpha table's end (or `[aero] alpha_max_deg`).
    pub alpha_max_rad: f64,
    /// Landing gear and structural contact points (none: the aircraft flies through the ground).
    pub ground: super::gear::Ground,
    /// The stability augmentation's gains (a package's `[sas]`), used with `--sas`.
    pub sas: Option<super::control::SasGains>,
    /// An autopilot's servo outputs (a package's `[[servo]]`, default ArduPlane's).
    pub servos: super::servos::ServoMap,
}

impl Aircraft {
    /// This aircraft with its c.g. moved by `d_m` (body axes): the aerodynamic data's reference
    /// point is `d` further behind it, and every point given from the c.g. (the contact points,
    /// the propeller's disc) moves by `-d`.
    pub fn with_cg_moved(&self, d_m: &Vector3<f64>) -> Aircraft {
        let mut ac = self.clone();
        ac.cg_from_aero_ref_m += d_m;
        let mut contacts = ac.ground.contacts.clone();
        for c in &mut contacts {
            c.position_m -= d_m;
        }
        ac.ground = super::gear::Ground::new(
            contacts,
            ac.ground.max_sink_rate_mps,
            ac.ground.max_load_factor,
            ac.ground.friction,
        );
        if let Propulsion::Propeller(p) = &mut ac.propulsion {
            p.position_m -= d_m;
        }
        ac
    }
}
