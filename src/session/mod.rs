//! One flight session: where it starts ([`start`]), what drives the controls ([`Driver`]), the
//! stepping loop, the events it raises, and the [`Sink`]s that take what it computes.
//!
//! `x2c run` flies a session as fast as the CPU allows ([`Session::run`]), `x2c fly` paces the
//! same steps to the wall clock ([`realtime::fly`]), `x2c compare` replays a flight log through
//! it, and `--batch` runs many in parallel ([`crate::batch`]). Like JSBSim's FGFDMExec it owns the
//! order of things and nothing else: the physics is the engine's ([`crate::sim`]), the formats
//! are the sinks'.
//!
//! One step at flight time t:
//! 1. the driver commands the controls for t (a script reads its inputs, a pilot its stick);
//! 2. the actuators move toward the command ([`Sim::command`]);
//! 3. the instant t is recorded: the state at t with the controls in force from t on;
//! 4. the engine advances to t + dt ([`Sim::advance`]).
//!
//! The last instant of a run is commanded and recorded without advancing ([`Session::finish`]).

pub mod realtime;
pub mod relative;
pub mod replay;
pub mod setup;
pub mod sitl;
pub mod start;

use crate::flight::{Crash, Event, ROLLING_MPS, STOPPED_MPS, Sink, Stop};
use crate::pilot::{Key, Notice, Pilot};
use crate::sim::engine::{Diverged, Sample, Sim, SimConfig};
use crate::sim::models::aero::Variable;
use crate::sim::models::aircraft::{Aircraft, Controls};
use crate::sim::models::gear::ContactKind;
use crate::sim::models::maneuver::{Fired, Maneuver, When};
use crate::sim::models::wind::TimedGust;
pub use start::{Condition, StartError, StartPoint, start_point, trim_target};

/// What drives the controls, step by step.
pub trait Driver {
    /// A short description for messages ("script `elevator-doublet`", "joystick `Taranis`").
    fn describe(&self) -> String;
    /// The controls commanded at the simulation's present instant, and a notice when the
    /// source was lost or came back.
    fn command(&mut self, sim: &Sim<'_>) -> (Controls, Option<Notice>);
    /// Starts over from `base` (after a reset to the start).
    fn reset(&mut self, base: Controls);
    /// A key pressed in the terminal.
    fn key(&mut self, _key: Key) {}
    /// How many times the source was lost after it had delivered.
    fn losses(&self) -> u32 {
        0
    }
    /// Moves the discrete gusts that started since the last call into `out` (a script's
    /// `[[gust]]` entries, on their time or condition).
    fn take_gusts(&mut self, _out: &mut Vec<TimedGust>) {}
    /// The inputs waiting for a condition that has not held yet (a script's), by index.
    fn unfired(&self) -> Vec<usize> {
        Vec::new()
    }
}

/// A scripted manoeuvre about base (trim) controls. Inputs that wait for a condition (an
/// airspeed, a height, touchdown) fire on the first instant it holds.
#[derive(Debug, Clone)]
pub struct Scripted {
    /// The manoeuvre.
    pub maneuver: Maneuver,
    /// The controls it adds to.
    pub base: Controls,
    /// Its name, for messages.
    pub name: String,
    /// When each conditional input fired (simulation time), by input.
    pub fired: Fired,
    /// Which gusts have been handed to the simulation, by gust.
    pub gusts_started: Vec<bool>,
    /// Gusts started and not yet taken.
    pending_gusts: Vec<TimedGust>,
}

impl Scripted {
    /// The manoeuvre `maneuver` about `base`, nothing fired yet.
    pub fn new(maneuver: Maneuver, base: Controls, name: impl Into<String>) -> Scripted {
        let fired = vec![None; maneuver.inputs.len()];
        let gusts_started = vec![false; maneuver.gusts.len()];
        Scripted { maneuver, base, name: name.into(), fired, gusts_started, pending_gusts: Vec::new() }
    }

    /// Fires the conditional inputs whose condition holds at the simulation's present instant.
    fn watch(&mut self, sim: &Sim<'_>) {
        if !self.maneuver.has_conditions() && self.maneuver.gusts.is_empty() {
            return;
        }
        let (before, now) = sim.touching();
        let wheels = wheel_mask(sim.aircraft());
        let touchdown = before & wheels == 0 && now & wheels != 0;
        let liftoff = before & wheels != 0 && now & wheels == 0;
        let air = sim.air_at_last_step();
        let (tas, alpha) = (air.tas_mps, air.alpha_rad);
        let agl = sim.config().env.terrain.height_above_m(&sim.state().pos_ned_m);
        let t = sim.t_s();
        // whether a condition holds now (a time is no condition: it starts at its start_s)
        let holds = |w: When| match w {
            When::Time => false,
            When::TasAtLeast(v) => tas >= v,
            When::AglAtMost(h) => agl <= h,
            When::Touchdown => touchdown,
            When::LiftOff => liftoff,
            When::AlphaAtLeast(a) => alpha >= a,
        };
        for (i, f) in self.maneuver.inputs.iter().zip(self.fired.iter_mut()) {
            if f.is_none() && holds(i.when) {
                *f = Some(t);
            }
        }
        for (g, started) in self.maneuver.gusts.iter().zip(self.gusts_started.iter_mut()) {
            let start = match g.when {
                _ if *started => None,
                When::Time => Some(g.start_s),
                w if holds(w) => Some(t + g.start_s),
                _ => None,
            };
            if let Some(start_s) = start {
                *started = true;
                self.pending_gusts.push(TimedGust { gust: g.gust, start_s });
            }
        }
    }
}

impl Driver for Scripted {
    fn describe(&self) -> String {
        format!("script `{}`", self.name)
    }
    fn command(&mut self, sim: &Sim<'_>) -> (Controls, Option<Notice>) {
        self.watch(sim);
        (self.maneuver.command_fired(sim.t_s(), &self.base, &self.fired), None)
    }
    fn reset(&mut self, base: Controls) {
        self.base = base;
        self.fired = vec![None; self.maneuver.inputs.len()];
        self.gusts_started = vec![false; self.maneuver.gusts.len()];
        self.pending_gusts.clear();
    }
    fn take_gusts(&mut self, out: &mut Vec<TimedGust>) {
        out.append(&mut self.pending_gusts);
    }
    fn unfired(&self) -> Vec<usize> {
        let waiting = self.maneuver.inputs.iter().zip(&self.fired).map(|(i, f)| i.when != When::Time && f.is_none());
        waiting.enumerate().filter_map(|(k, w)| w.then_some(k)).collect()
    }
}

/// The bits of the aircraft's wheels among its contacts.
fn wheel_mask(ac: &Aircraft) -> u32 {
    ac.ground.contacts.iter().enumerate().fold(0, |m, (k, c)| if c.is_wheel() { m | 1 << k } else { m })
}

impl Driver for Pilot {
    fn describe(&self) -> String {
        Pilot::describe(self)
    }
    fn command(&mut self, sim: &Sim<'_>) -> (Controls, Option<Notice>) {
        Pilot::command(self, sim.t_s())
    }
    fn reset(&mut self, base: Controls) {
        self.set_base(base);
    }
    fn key(&mut self, key: Key) {
        Pilot::key(self, key);
    }
    fn losses(&self) -> u32 {
        Pilot::losses(self)
    }
}

/// Extremes and end values of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: u64,
    /// End (flight) time \[s\].
    pub t_end_s: f64,
    /// Final altitude \[m\].
    pub final_altitude_m: f64,
    /// Final true airspeed \[m/s\].
    pub final_tas_mps: f64,
    /// Lowest altitude \[m\].
    pub min_altitude_m: f64,
    /// Largest |alpha| \[rad\].
    pub max_abs_alpha_rad: f64,
    /// Largest |beta| \[rad\].
    pub max_abs_beta_rad: f64,
    /// Largest |phi| \[rad\].
    pub max_abs_phi_rad: f64,
    /// Largest body rate magnitude component \[rad/s\].
    pub max_abs_rate_rps: f64,
    /// Time spent outside the tables, per variable \[s\] (indexed by [`Variable`]).
    pub out_of_range_s: [f64; Variable::COUNT],
}

impl RunSummary {
    fn start(s: &crate::sim::models::state::State) -> RunSummary {
        RunSummary {
            steps: 0,
            t_end_s: 0.0,
            final_altitude_m: s.altitude_m(),
            final_tas_mps: 0.0,
            min_altitude_m: s.altitude_m(),
            max_abs_alpha_rad: 0.0,
            max_abs_beta_rad: 0.0,
            max_abs_phi_rad: s.euler_rad().x.abs(),
            max_abs_rate_rps: s.omega_body_rps.amax(),
            out_of_range_s: [0.0; Variable::COUNT],
        }
    }

    /// The longest time any variable spent outside its table \[s\].
    pub fn max_out_of_range_s(&self) -> f64 {
        self.out_of_range_s.iter().fold(0.0f64, |m, x| m.max(*x))
    }
}

/// A flight in progress.
pub struct Session<'a> {
    aircraft: &'a Aircraft,
    config: SimConfig,
    start: StartPoint,
    sim: Sim<'a>,
    driver: Box<dyn Driver + 'a>,
    t_offset_s: f64,
    resets: u32,
    steps: u64,
    summary: RunSummary,
    out_of_range_s: [f64; Variable::COUNT],
    /// Rolling on the wheels since it last stopped (for the [`Event::Stopped`] event).
    rolling: bool,
    /// The session's own gusts (the command line's), given to every simulation it starts.
    gusts: Vec<TimedGust>,
    /// Gusts the driver started, on their way to the simulation.
    started_gusts: Vec<TimedGust>,
    /// The control law between the driver and the actuators (`--sas`).
    controller: Option<Box<dyn crate::sim::models::control::Controller + 'a>>,
}

impl<'a> Session<'a> {
    /// A session from `start`, its controls driven by `driver`.
    pub fn new(aircraft: &'a Aircraft, config: SimConfig, start: StartPoint, driver: Box<dyn Driver + 'a>) -> Self {
        let sim = Sim::new(aircraft, config, start.state, start.controls);
        let summary = RunSummary::start(&start.state);
        Session {
            aircraft,
            config,
            start,
            sim,
            driver,
            t_offset_s: 0.0,
            resets: 0,
            steps: 0,
            summary,
            out_of_range_s: [0.0; Variable::COUNT],
            rolling: false,
            gusts: Vec::new(),
            started_gusts: Vec::new(),
            controller: None,
        }
    }

    /// Puts a control law between the driver and the actuators: called each step with the
    /// state at the step's start (see [`crate::sim::models::control`]).
    pub fn with_controller(mut self, c: Box<dyn crate::sim::models::control::Controller + 'a>) -> Self {
        self.controller = Some(c);
        self
    }

    /// Adds discrete gusts that start at their times, in this flight and after every reset.
    pub fn with_gusts(mut self, gusts: &[TimedGust]) -> Self {
        for g in gusts {
            self.sim.add_gust(*g);
        }
        self.gusts.extend_from_slice(gusts);
        self
    }

    /// The aircraft.
    pub fn aircraft(&self) -> &'a Aircraft {
        self.aircraft
    }

    /// The engine settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Where the flight started (and goes back to on a reset).
    pub fn start(&self) -> &StartPoint {
        &self.start
    }

    /// The running simulation.
    pub fn sim(&self) -> &Sim<'a> {
        &self.sim
    }

    /// The driver's description.
    pub fn describe_driver(&self) -> String {
        self.driver.describe()
    }

    /// Passes a key to the driver.
    pub fn key(&mut self, key: Key) {
        self.driver.key(key);
    }

    /// How many times the input was lost.
    pub fn losses(&self) -> u32 {
        self.driver.losses()
    }

    /// How many resets.
    pub fn resets(&self) -> u32 {
        self.resets
    }

    /// Flight time: simulation time plus the time flown before resets \[s\].
    pub fn t_s(&self) -> f64 {
        self.t_offset_s + self.sim.t_s()
    }

    fn command(&mut self, sinks: &mut dyn Sink) {
        let (cmd, notice) = self.driver.command(&self.sim);
        if let Some(n) = notice {
            let e = match n {
                Notice::Lost { t_s, why, on_loss } => Event::InputLost { t_s: t_s + self.t_offset_s, why, on_loss },
                Notice::Back { t_s } => Event::InputBack { t_s: t_s + self.t_offset_s },
            };
            let _ = sinks.event(&e);
        }
        self.driver.take_gusts(&mut self.started_gusts);
        for g in self.started_gusts.drain(..) {
            self.sim.add_gust(g);
        }
        let cmd = match &mut self.controller {
            None => cmd,
            Some(c) => {
                let st = self.sim.state();
                let sensed = crate::sim::models::control::Sensed {
                    t_s: self.sim.t_s(),
                    omega_body_rps: st.omega_body_rps,
                    euler_rad: st.euler_rad(),
                    tas_mps: self.sim.air_at_last_step().tas_mps,
                };
                c.command(&sensed, &cmd)
            }
        };
        self.sim.command(&cmd);
    }

    /// Steps of `dt_s` from now on (see [`Sim::set_dt`]); a reset keeps it.
    pub fn set_dt(&mut self, dt_s: f64) {
        self.config.dt_s = dt_s;
        self.sim.set_dt(dt_s);
    }

    /// The present instant with flight time.
    pub fn sample(&self) -> Sample {
        let mut s = self.sim.sample();
        s.t_s += self.t_offset_s;
        s
    }

    /// One step: command, record (when `record`), advance, then the ground's events.
    pub fn step(&mut self, sinks: &mut dyn Sink, record: bool) -> Result<(), Stop> {
        self.command(sinks);
        if record {
            let s = self.sample();
            let _ = sinks.sample(&s);
        }
        if let Err(e) = self.sim.advance() {
            let t_s = e.t_s + self.t_offset_s;
            let _ = sinks.event(&Event::Diverged { t_s });
            return Err(Diverged { t_s }.into());
        }
        self.steps += 1;
        self.observe();
        if let Some(crash) = self.ground_events(sinks) {
            let _ = sinks.event(&Event::Crash(crash.clone()));
            return Err(crash.into());
        }
        Ok(())
    }

    /// Touchdown and lift-off, and the crash conditions, after a step.
    fn ground_events(&mut self, sinks: &mut dyn Sink) -> Option<Crash> {
        let ac = self.aircraft;
        if ac.ground.contacts.is_empty() {
            return None;
        }
        let (before, now) = self.sim.touching();
        let t_s = self.t_s();
        let wheels = wheel_mask(ac);
        let new = now & !before;
        let contacts = self.sim.contacts();
        let names = |mask: u32| -> String {
            ac.ground
                .contacts
                .iter()
                .enumerate()
                .filter(|(k, _)| mask & (1 << k) != 0)
                .map(|(_, c)| c.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        // a structural point touching is a crash
        let structure = ac
            .ground
            .contacts
            .iter()
            .enumerate()
            .find(|(k, c)| now & (1 << k) != 0 && c.kind == ContactKind::Structure);
        if let Some((_, c)) = structure {
            return Some(Crash { t_s, what: format!("the {} hit the ground", c.name) });
        }
        // a wheel touching too fast
        let sinks_at = self.sim.sink_at_contact_mps();
        let fastest = (0..ac.ground.contacts.len())
            .filter(|k| new & (1 << k) != 0)
            .map(|k| (k, sinks_at.get(k).copied().unwrap_or(0.0)))
            .fold(
                None,
                |best: Option<(usize, f64)>, (k, v)| if best.is_none_or(|b| v > b.1) { Some((k, v)) } else { best },
            );
        if let Some((k, v)) = fastest {
            if v > ac.ground.max_sink_rate_mps {
                let name = ac.ground.contacts.get(k).map_or("a wheel", |c| c.name.as_str());
                return Some(Crash {
                    t_s,
                    what: format!(
                        "hard landing: the {name} touched at {v:.2} m/s ({:.1} ft/s), above the limit of {:.2} m/s",
                        v / crate::units::M_PER_FT,
                        ac.ground.max_sink_rate_mps
                    ),
                });
            }
        }
        // the gear overloaded
        let weight = ac.mass.mass_kg() * self.config.env.gravity.at(self.sim.state().altitude_m());
        let load: f64 = contacts.states.iter().take(contacts.n).map(|c| c.normal_n).sum::<f64>() / weight;
        if load > ac.ground.max_load_factor {
            return Some(Crash {
                t_s,
                what: format!(
                    "gear overload: {load:.2} g on the gear ({}), above the limit of {:.1} g",
                    names(now),
                    ac.ground.max_load_factor
                ),
            });
        }
        if before & wheels == 0 && now & wheels != 0 {
            let v = fastest.map_or(0.0, |f| f.1);
            let _ = sinks.event(&Event::Touchdown { t_s, wheels: names(now & wheels), sink_rate_mps: v });
        } else if before & wheels != 0 && now & wheels == 0 {
            let _ = sinks.event(&Event::LiftOff { t_s, tas_mps: self.sim.air_at_last_step().tas_mps });
        }
        // rolling, and coming to rest
        if now & wheels == 0 {
            self.rolling = false;
        } else {
            let st = self.sim.state();
            let v = st.vel_ned_mps();
            let speed = (v.x * v.x + v.y * v.y).sqrt();
            if speed > ROLLING_MPS {
                self.rolling = true;
            } else if self.rolling && speed < STOPPED_MPS {
                self.rolling = false;
                let from_origin_m = (st.pos_ned_m.x * st.pos_ned_m.x + st.pos_ned_m.y * st.pos_ned_m.y).sqrt();
                let _ = sinks.event(&Event::Stopped { t_s, from_origin_m });
            }
        }
        None
    }

    /// Tracks the extremes from the data of the step just taken (no extra model evaluation).
    fn observe(&mut self) {
        let s = &mut self.summary;
        let air = self.sim.air_at_last_step();
        s.max_abs_alpha_rad = s.max_abs_alpha_rad.max(air.alpha_rad.abs());
        s.max_abs_beta_rad = s.max_abs_beta_rad.max(air.beta_rad.abs());
        // the state the step started from is gone; the one it reached is checked here, and the
        // start point was checked when the session began
        let st = self.sim.state();
        s.min_altitude_m = s.min_altitude_m.min(st.altitude_m());
        s.max_abs_phi_rad = s.max_abs_phi_rad.max(st.euler_rad().x.abs());
        s.max_abs_rate_rps = s.max_abs_rate_rps.max(st.omega_body_rps.amax());
    }

    /// The last instant: commands and records it without advancing, and closes the summary.
    pub fn finish(&mut self, sinks: &mut dyn Sink) -> RunSummary {
        self.command(sinks);
        let end = self.sample();
        let _ = sinks.last(&end);
        let s = &mut self.summary;
        s.max_abs_alpha_rad = s.max_abs_alpha_rad.max(end.air.alpha_rad.abs());
        s.max_abs_beta_rad = s.max_abs_beta_rad.max(end.air.beta_rad.abs());
        s.steps = self.steps;
        s.t_end_s = end.t_s;
        s.final_altitude_m = end.state.altitude_m();
        s.final_tas_mps = end.air.tas_mps;
        for (i, (_, t)) in self.sim.out_of_range_s().iter().enumerate() {
            s.out_of_range_s[i] = self.out_of_range_s[i] + t;
        }
        self.summary
    }

    /// The driver's inputs whose condition never held, by index (see [`Driver::unfired`]).
    pub fn unfired(&self) -> Vec<usize> {
        self.driver.unfired()
    }

    /// Goes back to the start point; flight time goes on increasing.
    pub fn reset(&mut self, sinks: &mut dyn Sink) {
        for (i, (_, t)) in self.sim.out_of_range_s().iter().enumerate() {
            self.out_of_range_s[i] += t;
        }
        self.t_offset_s += self.sim.t_s();
        self.sim = Sim::new(self.aircraft, self.config, self.start.state, self.start.controls);
        for g in &self.gusts {
            self.sim.add_gust(*g);
        }
        if let Some(c) = &mut self.controller {
            c.reset();
        }
        self.driver.reset(self.start.controls);
        self.resets += 1;
        self.rolling = false;
        let _ = sinks.event(&Event::Reset { t_s: self.t_offset_s });
    }

    /// Flies `duration_s` as fast as the CPU allows, recording every `every`-th step (the first
    /// and the last instants always); `progress` hears the flight time now and then.
    pub fn run(
        &mut self,
        duration_s: f64,
        every: u64,
        sinks: &mut dyn Sink,
        progress: &mut dyn FnMut(f64),
    ) -> Result<RunSummary, Stop> {
        let steps = (duration_s / self.config.dt_s).round().max(0.0) as u64;
        let every = every.max(1);
        for k in 0..steps {
            if let Err(stop) = self.step(sinks, k % every == 0) {
                // a crash ends the record at the instant it was found
                if matches!(stop, Stop::Crash(_)) {
                    self.finish(sinks);
                }
                return Err(stop);
            }
            if k % 1024 == 0 {
                progress(self.t_s());
            }
        }
        Ok(self.finish(sinks))
    }
}
