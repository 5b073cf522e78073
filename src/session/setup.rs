//! One flight set-up for every front end: `run`, `fly`, `sitl`, `run --batch --only` and each
//! run of a batch call [`prepare`], the one place that lays the air over the aircraft's
//! environment, hands over the gusts, finds the start point and builds the script.
//!
//! What a front end may change comes in two parts, as ripgrep splits its flags:
//! - [`Overrides`]: the command line as data, in SI, checked by [`Overrides::validate`] with no
//!   I/O (the same rule for a flag in every command);
//! - [`FlightSpec`]: what is flown: a manoeuvre (or a pilot from a start kind), its duration,
//!   and for a batch's run the plan's layers of air and its own condition.
//!
//! The air is laid in one order everywhere: the manoeuvre's `[environment]`, then the plan's
//! and the run's (a batch), then the command line's, each over the one before.

use super::start::{Condition, StartError, StartPoint, start_point};
use super::{Scripted, Session};
use crate::flight::StartKind;
use crate::io::read::maneuver::ManeuverFile;
use crate::sim::engine::SimConfig;
use crate::sim::models::aircraft::Aircraft;
use crate::sim::models::environment::{Environment, Gravity};
use crate::sim::models::gear::Terrain;
use crate::sim::models::wind::{AirSettings, TimedGust};
use nalgebra::Vector3;

/// The name of the flight when no manoeuvre is given: the trim held.
pub const HOLD_TRIM: &str = "hold trim";

/// The duration of a scripted flight that neither the command line nor its manoeuvre gives \[s\].
pub const DEFAULT_DURATION_S: f64 = 30.0;

/// The longest flight a command may ask for \[s\]: ten hours (a record at 120 Hz is then 4.3
/// million rows; `--every` thins it).
pub const MAX_DURATION_S: f64 = crate::io::read::maneuver::MAX_DURATION_S;

/// The bounds of the integration step \[s\]: above 0.1 s the gear's and the actuators' dynamics
/// are not resolved; below 1e-5 s a flight takes hours.
pub const DT_RANGE_S: (f64, f64) = (1e-5, 0.1);

/// Gravity, as the command line chooses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum GravityChoice {
    /// Constant standard gravity (the thesis's).
    #[default]
    Constant,
    /// Inverse-square with altitude.
    InverseSquare,
}

/// The command line as data: every flight override a command can give, in SI. `None` leaves the
/// package's (or the manoeuvre's) value.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Overrides {
    /// The integration step \[s\] (default: [`SimConfig`]'s 1/120 s).
    pub dt_s: Option<f64>,
    /// The flight's duration \[s\], over the manoeuvre's.
    pub duration_s: Option<f64>,
    /// Temperature offset from the standard day \[K\].
    pub delta_t_k: f64,
    /// Gravity.
    pub gravity: GravityChoice,
    /// The field's elevation \[m\] (default: the package's).
    pub field_elevation_m: Option<f64>,
    /// The moving air (turbulence, shear, a constant wind), over the manoeuvre's and the plan's.
    pub air: AirSettings,
    /// Discrete gusts, given to every simulation the session starts (after a reset too).
    pub gusts: Vec<TimedGust>,
    /// Where to trim, when the flight starts from trim.
    pub condition: Condition,
}

/// An override that is not valid, or a flight that cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// A value out of its range: the flag as the user knows it, and why.
    #[error("{flag}: {why}")]
    Bad {
        /// The flag (`--dt`, `--duration`).
        flag: &'static str,
        /// What is wrong, with the value.
        why: String,
    },
    /// A trim condition was given for a flight that does not start from trim.
    #[error(
        "--tas-kts/--alt-ft set the trim a flight starts from, but {what} starts {how}: leave them out, or start from trim"
    )]
    ConditionUnused {
        /// The flight (its manoeuvre's name).
        what: String,
        /// How it starts, in words.
        how: &'static str,
    },
    /// The start point cannot be made.
    #[error("{0}")]
    Start(#[from] StartError),
    /// A value relative to the design cannot be resolved.
    #[error("{0}")]
    Relative(#[from] super::relative::RelativeError),
}

fn bad(flag: &'static str, why: String) -> SetupError {
    SetupError::Bad { flag, why }
}

impl Overrides {
    /// Checks every value against its one rule; no I/O.
    pub fn validate(&self) -> Result<(), SetupError> {
        if let Some(dt) = self.dt_s {
            check_dt(dt)?;
        }
        if let Some(d) = self.duration_s {
            check_duration("--duration", d)?;
        }
        if !(-100.0..=100.0).contains(&self.delta_t_k) {
            return Err(bad("--delta-t-k", format!("{} K is outside +-100 K", self.delta_t_k)));
        }
        if let Some(f) = self.field_elevation_m {
            if !(-500.0..=9000.0).contains(&f) {
                return Err(bad("--field-elevation", format!("{f} m is outside -500 m .. 9 km")));
            }
        }
        Ok(())
    }

    /// Whether the command line gave a trim condition.
    pub fn has_condition(&self) -> bool {
        self.condition.tas_mps.is_some() || self.condition.altitude_m.is_some()
    }
}

/// The integration step's rule.
pub fn check_dt(dt_s: f64) -> Result<(), SetupError> {
    let (lo, hi) = DT_RANGE_S;
    if !(dt_s >= lo && dt_s <= hi) {
        return Err(bad("--dt", format!("{dt_s} s is outside {lo} .. {hi} s")));
    }
    Ok(())
}

/// A duration's rule; `what` names where it was given (`--duration`, `PLAN:12: duration_s`).
pub fn check_duration(what: &'static str, d_s: f64) -> Result<(), SetupError> {
    if !(d_s > 0.0 && d_s <= MAX_DURATION_S) {
        return Err(bad(
            what,
            format!("{} s: a duration is > 0 and at most {MAX_DURATION_S} s (ten hours)", crate::given::compact(d_s)),
        ));
    }
    Ok(())
}

/// What is flown.
#[derive(Debug, Clone, Default)]
pub struct FlightSpec<'m> {
    /// The manoeuvre and its name, or `None`: a pilot or an autopilot flies from `start`.
    pub maneuver: Option<(&'m str, &'m ManeuverFile)>,
    /// How a flight with no manoeuvre starts.
    pub start: StartKind,
    /// A batch run's duration \[s\] (over the manoeuvre's, under the command line's).
    pub duration_s: Option<f64>,
    /// A batch's layers of air between the manoeuvre's and the command line's: the plan's, then
    /// the run's.
    pub air_layers: Vec<AirSettings>,
    /// A batch run's wind \[m/s\] NED, under every layer of air.
    pub wind_ned_mps: [f64; 3],
    /// A batch run's wind dispersion \[m/s\] NED, added after the layers.
    pub wind_dispersion_ned_mps: [f64; 3],
    /// A batch run's trim condition (its plan entry and dispersion), under the command line's.
    pub condition: Condition,
    /// The seed of the run's turbulence, over every layer (a batch run's, from its number).
    pub seed: Option<u64>,
}

/// A flight ready to fly: its configuration, start point, script and gusts.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The simulation's configuration: the step and the environment with its air.
    pub config: SimConfig,
    /// The air as laid (for messages).
    pub air: AirSettings,
    /// Where it starts.
    pub start: StartPoint,
    /// How it starts.
    pub start_kind: StartKind,
    /// The script, when a manoeuvre is flown (about the start's controls).
    pub script: Option<Scripted>,
    /// The command line's gusts, for [`Session::with_gusts`].
    pub gusts: Vec<TimedGust>,
    /// The duration \[s\]: the command line's, the run's or the manoeuvre's; for a script with
    /// none, [`DEFAULT_DURATION_S`]; `None` for a pilot with none (fly until stopped).
    pub duration_s: Option<f64>,
    /// The flight's name: the manoeuvre's, or [`HOLD_TRIM`].
    pub name: String,
    /// The manoeuvre's values relative to the design as resolved, a line each (to print).
    pub resolved: Vec<String>,
    /// Each input's line and condition as written (see [`ManeuverFile::input_sources`]).
    pub input_sources: Vec<(usize, Option<String>)>,
}

impl Prepared {
    /// Whether the air moves in this flight (a wind, shear, turbulence or a discrete gust).
    pub fn moving_air(&self) -> bool {
        self.config.env.has_wind()
            || !self.gusts.is_empty()
            || self.script.as_ref().is_some_and(|s| !s.maneuver.gusts.is_empty())
    }

    /// A line for each input of the flown `session` whose condition never held: the
    /// manoeuvre's name, the input's line and its condition as written.
    pub fn never_fired(&self, session: &Session<'_>) -> Vec<String> {
        session
            .unfired()
            .into_iter()
            .map(|k| {
                let (line, cond) = self.input_sources.get(k).cloned().unwrap_or((0, None));
                format!(
                    "{}, line {line}: the condition `{}` never held, so its input (input {}) never ran",
                    self.name,
                    cond.unwrap_or_default(),
                    k + 1
                )
            })
            .collect()
    }

    /// The number of discrete gusts (the command line's and the script's).
    pub fn gust_count(&self) -> usize {
        self.gusts.len() + self.script.as_ref().map_or(0, |s| s.maneuver.gusts.len())
    }

    /// A session flying the script (or `None` when a pilot flies: [`Session::new`] with it).
    pub fn scripted_session<'a>(&self, aircraft: &'a Aircraft) -> Option<Session<'a>> {
        let script = self.script.clone()?;
        Some(Session::new(aircraft, self.config, self.start.clone(), Box::new(script)).with_gusts(&self.gusts))
    }
}

/// The aircraft's environment under the overrides, with the command line's air (what `trim`,
/// `modes` and `perf` evaluate in; a flight lays its manoeuvre's air under it in [`prepare`]).
pub fn environment(ac: &Aircraft, o: &Overrides) -> Environment {
    let g0 = crate::units::G0_MPS2;
    let mut env = Environment {
        gravity: match o.gravity {
            GravityChoice::Constant => Gravity::Constant { g_mps2: g0 },
            GravityChoice::InverseSquare => Gravity::InverseSquare { g0_mps2: g0, radius_m: crate::atmos::R0_M },
        },
        delta_t_k: o.delta_t_k,
        terrain: Terrain::Flat { elevation_m: o.field_elevation_m.unwrap_or(ac.initial.field_elevation_m) },
        ..Environment::default()
    };
    env.set_air(&o.air);
    env
}

/// Sets up the flight `spec` of `ac` under the overrides `o`: the one place that lays the air,
/// hands over the gusts, finds the start and builds the script.
pub fn prepare(ac: &Aircraft, spec: &FlightSpec<'_>, o: &Overrides) -> Result<Prepared, SetupError> {
    o.validate()?;
    let m = spec.maneuver.map(|(_, m)| m);
    let name = spec.maneuver.map_or_else(|| HOLD_TRIM.to_string(), |(n, _)| n.to_string());
    let kind = m.map_or(spec.start, |m| m.start);
    if o.has_condition() && kind != StartKind::Trim {
        return Err(SetupError::ConditionUnused { what: name, how: StartKind::describe(kind) });
    }
    let mut config = SimConfig { env: environment(ac, o), ..SimConfig::default() };
    if let Some(dt) = o.dt_s {
        config.dt_s = dt;
    }
    config.env.wind_ned_mps = Vector3::from(spec.wind_ned_mps);
    let mut air = m.map(|m| m.air).unwrap_or_default();
    for layer in &spec.air_layers {
        air = air.over(layer);
    }
    air = air.over(&o.air);
    if spec.seed.is_some() {
        air.seed = spec.seed;
    }
    config.env.set_air(&air);
    config.env.wind_ned_mps += Vector3::from(spec.wind_dispersion_ned_mps);
    let condition = Condition {
        tas_mps: o.condition.tas_mps.or(spec.condition.tas_mps),
        altitude_m: o.condition.altitude_m.or(spec.condition.altitude_m),
    };
    // speeds over V_s before the start (an approach is flown at one), amplitudes after it
    // the stall is found only for a manoeuvre that states values relative to the design
    let stall = m.filter(|m| !m.relative.is_empty()).map(|_| super::relative::stall(ac, &config.env));
    let (mut m, mut resolved) = match (m, &stall) {
        (Some(m), Some(stall)) => {
            let (m, notes) = super::relative::resolve_speeds(m, stall)?;
            (Some(m), notes)
        }
        (m, _) => (m.cloned(), Vec::new()),
    };
    let start = start_point(
        ac,
        &config,
        kind,
        m.as_ref().and_then(|m| m.throttle),
        &condition,
        m.as_ref().and_then(|m| m.approach.as_ref()),
    )?;
    if let (Some(m), Some(stall)) = (m.as_mut(), &stall) {
        resolved.extend(super::relative::resolve_amplitudes(m, ac, &config, &start, stall)?);
    }
    let duration_s = o.duration_s.or(spec.duration_s).or(m.as_ref().and_then(|m| m.duration_s));
    let duration_s = match (duration_s, &m) {
        (Some(d), _) => Some(d),
        (None, Some(_)) => Some(DEFAULT_DURATION_S),
        (None, None) => None,
    };
    let input_sources = m.as_ref().map(|m| m.input_sources.clone()).unwrap_or_default();
    let script = m.map(|m| Scripted::new(m.maneuver, start.controls, name.clone()));
    Ok(Prepared {
        config,
        air,
        start,
        start_kind: kind,
        script,
        gusts: o.gusts.clone(),
        duration_s,
        name,
        resolved,
        input_sources,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x2c() -> Aircraft {
        crate::package::Package::embedded().unwrap().aircraft().unwrap()
    }

    #[test]
    fn the_command_lines_air_goes_over_the_plans_and_the_manoeuvres() {
        use crate::sim::models::wind::Severity;
        let ac = x2c();
        let mut m = ManeuverFile::hold_trim();
        m.air.severity = Some(Some(Severity::Light));
        m.air.seed = Some(1);
        let plan = AirSettings { severity: Some(Some(Severity::Moderate)), ..AirSettings::default() };
        let cli = AirSettings { seed: Some(9), ..AirSettings::default() };
        let spec = FlightSpec { maneuver: Some(("m", &m)), air_layers: vec![plan], ..FlightSpec::default() };
        let p = prepare(&ac, &spec, &Overrides { air: cli, ..Overrides::default() }).unwrap();
        assert_eq!(p.air.severity, Some(Some(Severity::Moderate)));
        assert_eq!(p.air.seed, Some(9));
        assert_eq!(p.duration_s, Some(DEFAULT_DURATION_S));
        assert!(p.moving_air());
    }

    #[test]
    fn a_trim_condition_for_a_flight_that_does_not_trim_is_refused() {
        let ac = x2c();
        let mut m = ManeuverFile::hold_trim();
        m.start = StartKind::Initial;
        let o = Overrides { condition: Condition { tas_mps: Some(20.0), altitude_m: None }, ..Overrides::default() };
        let spec = FlightSpec { maneuver: Some(("uncommanded", &m)), ..FlightSpec::default() };
        let e = prepare(&ac, &spec, &o).unwrap_err();
        assert!(matches!(e, SetupError::ConditionUnused { .. }), "{e}");
        assert!(e.to_string().contains("uncommanded") && e.to_string().contains("initial conditions"), "{e}");
    }

    #[test]
    fn every_override_has_one_rule() {
        for (o, flag) in [
            (Overrides { dt_s: Some(0.0), ..Overrides::default() }, "--dt"),
            (Overrides { dt_s: Some(0.2), ..Overrides::default() }, "--dt"),
            (Overrides { duration_s: Some(0.0), ..Overrides::default() }, "--duration"),
            (Overrides { duration_s: Some(1e9), ..Overrides::default() }, "--duration"),
            (Overrides { duration_s: Some(f64::NAN), ..Overrides::default() }, "--duration"),
            (Overrides { delta_t_k: 200.0, ..Overrides::default() }, "--delta-t-k"),
            (Overrides { field_elevation_m: Some(1e5), ..Overrides::default() }, "--field-elevation"),
        ] {
            let e = o.validate().unwrap_err();
            assert!(matches!(&e, SetupError::Bad { flag: f, .. } if *f == flag), "{e}");
        }
        assert!(Overrides::default().validate().is_ok());
    }
}
