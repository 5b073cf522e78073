//! Scripted pilot inputs: steps, doublets, pulses and ramps on any control, and replays of
//! recorded input histories. Pure data and evaluation; files are read in `io`.

use crate::sim::models::aircraft::Controls;

/// A control channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Elevator \[rad\].
    Elevator,
    /// Aileron \[rad\].
    Aileron,
    /// Rudder \[rad\].
    Rudder,
    /// Throttle \[0..1\].
    Throttle,
    /// Wheel brakes \[0..1\].
    Brake,
    /// Nose-wheel steering on its own channel \[-1..1\], positive right.
    Steer,
}

impl Channel {
    /// All channels, in [`Controls`] field order.
    pub const ALL: [Channel; 6] =
        [Channel::Elevator, Channel::Aileron, Channel::Rudder, Channel::Throttle, Channel::Brake, Channel::Steer];

    /// Whether it is a surface (angles in radians) rather than a fraction.
    pub fn is_surface(self) -> bool {
        matches!(self, Channel::Elevator | Channel::Aileron | Channel::Rudder)
    }

    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Elevator => "elevator",
            Channel::Aileron => "aileron",
            Channel::Rudder => "rudder",
            Channel::Throttle => "throttle",
            Channel::Brake => "brake",
            Channel::Steer => "steer",
        }
    }

    fn get(self, c: &Controls) -> f64 {
        match self {
            Channel::Elevator => c.elevator_rad,
            Channel::Aileron => c.aileron_rad,
            Channel::Rudder => c.rudder_rad,
            Channel::Throttle => c.throttle,
            Channel::Brake => c.brake,
            Channel::Steer => c.steer,
        }
    }

    fn set(self, c: &mut Controls, v: f64) {
        match self {
            Channel::Elevator => c.elevator_rad = v,
            Channel::Aileron => c.aileron_rad = v,
            Channel::Rudder => c.rudder_rad = v,
            Channel::Throttle => c.throttle = v,
            Channel::Brake => c.brake = v,
            Channel::Steer => c.steer = v,
        }
    }
}

/// The shape of an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// `amplitude` from `start` on.
    Step,
    /// `amplitude` during `[start, start + duration)`.
    Pulse,
    /// `+amplitude` during `[start, start + duration)`, then `-amplitude` for as long.
    Doublet,
    /// From 0 at `start` to `amplitude` at `start + duration`, then held.
    Ramp,
}

/// What starts an input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum When {
    /// A time: the input's `start_s`.
    Time,
    /// The true airspeed reaching this \[m/s\] (rotate at Vr).
    TasAtLeast(f64),
    /// The c.g. coming down to this height above the ground \[m\] (flare).
    AglAtMost(f64),
    /// The wheels touching after flight (brakes on touchdown).
    Touchdown,
    /// The last wheel leaving the ground.
    LiftOff,
    /// The angle of attack reaching this \[rad\] (`when = "stall"`: CL_max's angle).
    AlphaAtLeast(f64),
}

/// One input added to the base (trim) control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// The channel.
    pub channel: Channel,
    /// The shape.
    pub shape: Shape,
    /// What starts it.
    pub when: When,
    /// Start time \[s\]; for a condition, the delay after it is met.
    pub start_s: f64,
    /// Duration \[s\] (each half for a doublet; ignored for a step).
    pub duration_s: f64,
    /// Amplitude \[rad\] for surfaces, fraction for throttle.
    pub amplitude: f64,
}

impl Input {
    /// The increment at time `t_s`.
    pub fn value(&self, t_s: f64) -> f64 {
        let dt = t_s - self.start_s;
        let d = self.duration_s;
        match self.shape {
            Shape::Step if dt >= 0.0 => self.amplitude,
            Shape::Pulse if dt >= 0.0 && dt < d => self.amplitude,
            Shape::Doublet if dt >= 0.0 && dt < d => self.amplitude,
            Shape::Doublet if dt >= d && dt < 2.0 * d => -self.amplitude,
            Shape::Ramp if dt >= d => self.amplitude,
            Shape::Ramp if dt >= 0.0 && d > 0.0 => self.amplitude * dt / d,
            _ => 0.0,
        }
    }
}

/// A recorded input history, linearly interpolated (held beyond its ends).
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Times \[s\], strictly increasing.
    pub t_s: Vec<f64>,
    /// Per channel in [`Channel::ALL`] order (elevator, aileron, rudder, throttle), the values
    /// (SI) if recorded.
    pub values: [Option<Vec<f64>>; 4],
    /// Whether the values replace the base controls (true) or add to them (false).
    pub absolute: bool,
}

/// A discrete gust of a manoeuvre, and what starts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustInput {
    /// The gust.
    pub gust: crate::sim::models::wind::Gust,
    /// What starts it.
    pub when: When,
    /// Its start time \[s\]; for a condition, the delay after it is met.
    pub start_s: f64,
}

/// A manoeuvre: inputs summed on top of the base controls, an optional replay, and discrete
/// gusts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Maneuver {
    /// Scripted inputs.
    pub inputs: Vec<Input>,
    /// A replayed history.
    pub replay: Option<Replay>,
    /// Discrete gusts.
    pub gusts: Vec<GustInput>,
}

/// When each conditional input of a manoeuvre fired (flight time \[s\]), by input.
pub type Fired = Vec<Option<f64>>;

impl Maneuver {
    /// The commanded controls at `t_s`, given the base (trim) controls; conditional inputs
    /// that have not fired (all of them, here) add nothing.
    pub fn command(&self, t_s: f64, base: &Controls) -> Controls {
        self.command_fired(t_s, base, &[])
    }

    /// The commanded controls at `t_s` with the conditional inputs that fired at `fired[i]`
    /// (indexed like `inputs`): such an input runs as if it started at `fired + start_s`.
    pub fn command_fired(&self, t_s: f64, base: &Controls, fired: &[Option<f64>]) -> Controls {
        let mut c = *base;
        if let Some(r) = &self.replay {
            for (ch, vals) in Channel::ALL.iter().zip(&r.values) {
                if let Some(v) = vals {
                    let x = crate::sim::numeric::interp_clamped(&r.t_s, v, t_s);
                    let now = if r.absolute { x } else { ch.get(&c) + x };
                    ch.set(&mut c, now);
                }
            }
        }
        for (k, i) in self.inputs.iter().enumerate() {
            let start = match i.when {
                When::Time => Some(i.start_s),
                _ => fired.get(k).copied().flatten().map(|t| t + i.start_s),
            };
            let Some(start) = start else { continue };
            let shifted = Input { start_s: start, ..*i };
            let now = i.channel.get(&c) + shifted.value(t_s);
            i.channel.set(&mut c, now);
        }
        c
    }

    /// Whether any input waits for a condition.
    pub fn has_conditions(&self) -> bool {
        self.inputs.iter().any(|i| i.when != When::Time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doublet_is_plus_then_minus() {
        let i = Input {
            channel: Channel::Elevator,
            shape: Shape::Doublet,
            when: When::Time,
            start_s: 1.0,
            duration_s: 0.5,
            amplitude: 2.0,
        };
        assert_eq!(i.value(0.99), 0.0);
        assert_eq!(i.value(1.0), 2.0);
        assert_eq!(i.value(1.49), 2.0);
        assert_eq!(i.value(1.5), -2.0);
        assert_eq!(i.value(2.0), 0.0);
    }

    #[test]
    fn ramp_rises_then_holds() {
        let i = Input {
            channel: Channel::Throttle,
            shape: Shape::Ramp,
            when: When::Time,
            start_s: 0.0,
            duration_s: 2.0,
            amplitude: 0.5,
        };
        assert_eq!(i.value(1.0), 0.25);
        assert_eq!(i.value(5.0), 0.5);
    }
}
