//! Manoeuvre files (TOML): scripted inputs and CSV replays.
//!
//! ```toml
//! description = "elevator doublet, then a throttle step at 12.5 s"
//! start = "trim"            # "trim" | "initial" (the package's initial conditions) |
//!                           # "runway" (parked on the gear) | "approach" (trimmed on a glide path)
//! duration_s = 25.0
//! # approach = { agl_ft = 100.0, tas_kts = 38.0, gamma_deg = -4.0 }   # with start = "approach"
//! #   (or tas_over_vs = 1.3: a multiple of the package's 1-g stall speed at the field)
//!
//! [[input]]
//! channel = "elevator"      # elevator | aileron | rudder | throttle | brake | steer
//! shape = "doublet"         # step | pulse | doublet | ramp
//! start_s = 1.0             # or a condition: when_tas_kts (_mps, or _over_vs: a multiple of
//!                           # the stall speed), when_agl_ft (_m), or when = "touchdown" |
//!                           # "liftoff" | "stall" (alpha past CL_max's); then start_s is a
//!                           # delay after it
//! duration_s = 1.0          # each half of a doublet
//! amplitude_deg = -3.0      # surfaces; throttle, brake and steer use `amplitude` (fraction);
//!                           # or sized by the response, at the start (docs/package.md, "Relative to the design"):
//!                           # amplitude_g (elevator), amplitude_roll_dps (aileron),
//!                           # amplitude_beta_deg (rudder), or an elevator target:
//!                           # amplitude_cl_over_cl_max, amplitude_past_stall_deg, amplitude_to_trim;
//!                           # amplitude_against_torque (aileron), amplitude_climb_deg (throttle)
//!
//! [replay]                  # optional: a recorded input history
//! file = "inputs.csv"       # t_s plus any of elevator_deg, aileron_deg, rudder_deg, throttle
//! mode = "delta"            # "delta" adds to trim, "absolute" replaces it
//! ```

use super::csv::Csv;
use super::environment::{EnvironmentForm, GustForm};
use crate::flight::{Approach, StartKind};
use crate::given::{KeyError, Num, one_of};
use crate::sim::models::maneuver::{Channel, GustInput, Input, Maneuver, Replay, Shape, When};
use crate::sim::models::wind::AirSettings;
use crate::units;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileForm {
    #[serde(default)]
    description: String,
    #[serde(default)]
    start: Option<Spanned<String>>,
    #[serde(default)]
    duration_s: Num,
    #[serde(default)]
    throttle: Option<f64>,
    #[serde(default)]
    approach: Option<Spanned<ApproachForm>>,
    #[serde(default)]
    input: Vec<Spanned<InputForm>>,
    #[serde(default)]
    replay: Option<ReplayForm>,
    #[serde(default)]
    environment: Option<EnvironmentForm>,
    #[serde(default)]
    gust: Vec<Spanned<GustForm>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ApproachForm {
    #[serde(default)]
    agl_ft: Num,
    #[serde(default)]
    agl_m: Num,
    #[serde(default)]
    tas_kts: Num,
    #[serde(default)]
    tas_mps: Num,
    #[serde(default)]
    tas_over_vs: Num,
    #[serde(default)]
    gamma_deg: Num,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputForm {
    channel: Spanned<String>,
    shape: Spanned<String>,
    #[serde(default)]
    start_s: Num,
    #[serde(default)]
    when_tas_kts: Num,
    #[serde(default)]
    when_tas_mps: Num,
    #[serde(default)]
    when_tas_over_vs: Num,
    #[serde(default)]
    when_agl_ft: Num,
    #[serde(default)]
    when_agl_m: Num,
    #[serde(default)]
    when: Option<Spanned<String>>,
    #[serde(default)]
    duration_s: Num,
    #[serde(default)]
    amplitude_deg: Num,
    #[serde(default)]
    amplitude: Num,
    #[serde(default)]
    amplitude_g: Num,
    #[serde(default)]
    amplitude_roll_dps: Num,
    #[serde(default)]
    amplitude_beta_deg: Num,
    #[serde(default)]
    amplitude_cl_over_cl_max: Num,
    #[serde(default)]
    amplitude_past_stall_deg: Num,
    #[serde(default)]
    amplitude_to_trim: Option<Spanned<bool>>,
    #[serde(default)]
    amplitude_against_torque: Option<Spanned<bool>>,
    #[serde(default)]
    amplitude_climb_deg: Num,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReplayForm {
    file: String,
    #[serde(default = "delta")]
    mode: String,
}

fn delta() -> String {
    "delta".into()
}

/// The longest run or input a manoeuvre may ask for \[s\]: ten hours (a record at 120 Hz is then
/// 4.3 million rows), the bound of `--duration` too (`session::setup::MAX_DURATION_S`).
pub const MAX_DURATION_S: f64 = 36_000.0;

/// A loaded manoeuvre file.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverFile {
    /// Description.
    pub description: String,
    /// Where to start.
    pub start: StartKind,
    /// Suggested duration \[s\].
    pub duration_s: Option<f64>,
    /// Throttle override at the start (the uncommanded case flies at 0 throttle).
    pub throttle: Option<f64>,
    /// The glide path of an approach start.
    pub approach: Option<Approach>,
    /// The manoeuvre.
    pub maneuver: Maneuver,
    /// Its `[environment]`: the moving air it is flown in (the command line's flags go over it).
    pub air: AirSettings,
    /// What it states relative to the design, for the session to resolve at the start.
    pub relative: Relative,
    /// Each input's line in the file (its condition's, when it has one) and its condition as
    /// written (`when_tas_over_vs = 1.15`), for the report of a condition that never fired.
    pub input_sources: Vec<(usize, Option<String>)>,
}

/// What a manoeuvre states relative to the design (docs/package.md, "Relative to the design", "Relative to the
/// design"): the session resolves it at the start, from the package's stall speed and the
/// start's trim. Until then the speeds are infinite (a condition that cannot fire) and the
/// amplitudes zero.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Relative {
    /// The approach's speed over V_s.
    pub approach_tas_over_vs: Option<f64>,
    /// `when_tas_over_vs` of the inputs: (input, ratio).
    pub input_tas_over_vs: Vec<(usize, f64)>,
    /// The same of the gusts: (gust, ratio).
    pub gust_tas_over_vs: Vec<(usize, f64)>,
    /// The inputs waiting for `when = "stall"`.
    pub input_stall: Vec<usize>,
    /// The amplitudes sized by the response: (input, what it asks for).
    pub amplitudes: Vec<(usize, Response)>,
}

impl Relative {
    /// Whether anything needs resolving.
    pub fn is_empty(&self) -> bool {
        self.approach_tas_over_vs.is_none()
            && self.input_tas_over_vs.is_empty()
            && self.gust_tas_over_vs.is_empty()
            && self.input_stall.is_empty()
            && self.amplitudes.is_empty()
    }
}

/// An amplitude sized by the response it asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Response {
    /// Elevator: a steady load-factor increment \[g\], positive nose up.
    LoadFactor(f64),
    /// Aileron: a steady roll rate \[rad/s\], positive right wing down.
    RollRate(f64),
    /// Rudder: a steady sideslip \[rad\], positive wind from the right.
    Sideslip(f64),
    /// Elevator: move to the angle of attack where CL is this fraction of CL_max (from the
    /// base, or from the channel's previous target).
    ClOverClMax(f64),
    /// Elevator: move to CL_max's angle of attack plus this \[rad\].
    PastStall(f64),
    /// Elevator: back to the base (undo the channel's targets).
    ToTrim,
    /// Aileron: the deflection that holds the wings level against the propeller's torque at
    /// the throttle the inputs before it set, in a climb at 1.3 V_s (from the channel's
    /// previous such target, the first from the start's).
    AgainstTorque,
    /// Throttle: to the setting that trims a climb at this flight-path angle \[rad\] at 1.3 V_s
    /// (0: level flight), from the throttle the inputs before it set.
    ClimbThrottle(f64),
}

impl ManeuverFile {
    /// No inputs, from trim: the aircraft holds its trim.
    pub fn hold_trim() -> ManeuverFile {
        ManeuverFile {
            description: "hold trim".into(),
            start: StartKind::Trim,
            duration_s: None,
            throttle: None,
            approach: None,
            maneuver: Maneuver::default(),
            air: AirSettings::default(),
            relative: Relative::default(),
            input_sources: Vec::new(),
        }
    }
}

/// A manoeuvre file that could not be used.
#[derive(Debug, Clone, PartialEq)]
pub struct ManeuverError {
    /// The file.
    pub path: PathBuf,
    /// Where and what.
    pub message: String,
}

impl fmt::Display for ManeuverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for ManeuverError {}

fn line_of(text: &str, offset: usize) -> usize {
    crate::given::line_col(text, offset).0
}

/// An entry's start keys: a time, or a condition and a delay.
struct Conditions<'a> {
    start_s: &'a Num,
    when_tas_mps: &'a Num,
    when_tas_kts: &'a Num,
    when_tas_over_vs: &'a Num,
    when_agl_m: &'a Num,
    when_agl_ft: &'a Num,
    when: &'a Option<Spanned<String>>,
}

/// What starts an input or a gust, its start time (or delay after the condition), a speed
/// stated over V_s (the condition then waits for the session to resolve it), and the
/// condition as written.
fn when_of(
    section: &str,
    here: usize,
    c: Conditions<'_>,
    at: &dyn Fn(usize, String) -> ManeuverError,
) -> Result<Started, ManeuverError> {
    let key = |e: KeyError| match e.span {
        Some(s) => at(s.start, e.message),
        None => at(here, e.message),
    };
    let tas = one_of(
        section,
        &[
            ("when_tas_mps", c.when_tas_mps, 1.0),
            ("when_tas_kts", c.when_tas_kts, units::MPS_PER_KT),
            ("when_tas_over_vs", c.when_tas_over_vs, 1.0),
        ],
    )
    .map_err(key)?;
    let over_vs = c.when_tas_over_vs.as_ref().map(|v| *v.get_ref());
    if let (Some(r), Some(v)) = (over_vs, c.when_tas_over_vs) {
        if !(r.is_finite() && (0.5..=10.0).contains(&r)) {
            return Err(at(v.span().start, format!("when_tas_over_vs = {r}: give a multiple of V_s in 0.5..10")));
        }
    }
    let written = [
        ("when_tas_mps", c.when_tas_mps),
        ("when_tas_kts", c.when_tas_kts),
        ("when_tas_over_vs", c.when_tas_over_vs),
        ("when_agl_m", c.when_agl_m),
        ("when_agl_ft", c.when_agl_ft),
    ]
    .iter()
    .find_map(|(k, v)| v.as_ref().map(|v| (v.span().start, format!("{k} = {}", crate::given::compact(*v.get_ref())))))
    .or_else(|| c.when.as_ref().map(|w| (w.span().start, format!("when = \"{}\"", w.get_ref()))));
    let agl = one_of(section, &[("when_agl_m", c.when_agl_m, 1.0), ("when_agl_ft", c.when_agl_ft, units::M_PER_FT)])
        .map_err(key)?;
    let event = match c.when.as_ref().map(|w| (w.get_ref().as_str(), w.span().start)) {
        None => None,
        Some(("touchdown", _)) => Some(When::Touchdown),
        Some(("liftoff", _)) => Some(When::LiftOff),
        // CL_max's angle, resolved by the session from the package's lift curve
        Some(("stall", _)) => Some(When::AlphaAtLeast(f64::INFINITY)),
        Some((other, o)) => {
            return Err(at(o, format!("when = \"{other}\" is not \"touchdown\", \"liftoff\" or \"stall\"")));
        }
    };
    let conditions = usize::from(tas.is_some()) + usize::from(agl.is_some()) + usize::from(event.is_some());
    if conditions > 1 {
        return Err(at(here, "give one condition (when_tas_*, when_agl_* or when), not several".into()));
    }
    let when = match (tas, agl, event) {
        // a speed over V_s cannot fire until the session resolves it
        (Some(_), _, _) if over_vs.is_some() => When::TasAtLeast(f64::INFINITY),
        (Some(t), _, _) => When::TasAtLeast(t.positive().map_err(key)?),
        (_, Some(h), _) => When::AglAtMost(h.non_negative().map_err(key)?),
        (_, _, Some(e)) => e,
        _ => When::Time,
    };
    let start_s = match (c.start_s, when) {
        (Some(s), _) if s.get_ref().is_finite() && (when == When::Time || *s.get_ref() >= 0.0) => *s.get_ref(),
        (Some(s), _) => {
            return Err(at(
                s.span().start,
                format!("start_s = {} must be finite (and >= 0 as a delay after a condition)", s.get_ref()),
            ));
        }
        (None, When::Time) => {
            return Err(at(
                here,
                format!("{section} needs `start_s` or a condition (when_tas_kts, when_agl_ft, when)"),
            ));
        }
        (None, _) => 0.0,
    };
    Ok(Started { when, start_s, over_vs, written })
}

/// What starts an entry, as [`when_of`] read it.
struct Started {
    when: When,
    /// The start time, or the delay after the condition \[s\].
    start_s: f64,
    /// A speed stated over V_s.
    over_vs: Option<f64>,
    /// The condition as written, and where.
    written: Option<(usize, String)>,
}

/// A key that sizes an amplitude by its response: its name, value, channel and meaning.
type ResponseKey<'a> = (&'static str, &'a Num, Channel, fn(f64) -> Response);

/// Parses a manoeuvre file's text; `read` reads the replay file, named relative to `path`.
/// Errors name the line and the key.
pub fn parse(
    path: &Path,
    text: &str,
    read: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<ManeuverFile, ManeuverError> {
    let err = |message: String| ManeuverError { path: path.to_path_buf(), message };
    let at = |offset: usize, message: String| err(format!("line {}: {message}", line_of(text, offset)));
    let key = |e: KeyError| match e.span {
        Some(s) => at(s.start, e.message),
        None => err(e.message),
    };
    let f: FileForm = toml::from_str(text).map_err(|e| match e.span() {
        Some(s) => at(s.start, e.message().to_string()),
        None => err(e.message().to_string()),
    })?;
    let start = match f.start.as_ref().map(|s| (s.get_ref().as_str(), s.span().start)) {
        None | Some(("trim", _)) => StartKind::Trim,
        Some(("initial", _)) => StartKind::Initial,
        Some(("runway", _)) => StartKind::Runway,
        Some(("approach", _)) => StartKind::Approach,
        Some((other, o)) => {
            return Err(at(o, format!("start = \"{other}\" is not \"trim\", \"initial\", \"runway\" or \"approach\"")));
        }
    };
    let approach_tas_over_vs = f.approach.as_ref().and_then(|a| a.get_ref().tas_over_vs.as_ref().map(|r| *r.get_ref()));
    let approach = match (&f.approach, start) {
        (Some(a), StartKind::Approach) => {
            let sa = Some(a.span());
            let a = a.get_ref();
            let agl = crate::given::required(
                "approach",
                &[("agl_m", &a.agl_m, 1.0), ("agl_ft", &a.agl_ft, units::M_PER_FT)],
                sa.clone(),
            )
            .and_then(|g| g.positive())
            .map_err(key)?;
            let tas = match &a.tas_over_vs {
                Some(r) if a.tas_mps.is_some() || a.tas_kts.is_some() => {
                    return Err(at(r.span().start, "approach: give tas_over_vs or a speed, not both".into()));
                }
                Some(r) if !(r.get_ref().is_finite() && (1.0..=5.0).contains(r.get_ref())) => {
                    return Err(at(r.span().start, format!("approach: tas_over_vs = {}: give 1..5", r.get_ref())));
                }
                // resolved by the session from the stall speed
                Some(_) => 0.0,
                None => crate::given::required(
                    "approach",
                    &[("tas_mps", &a.tas_mps, 1.0), ("tas_kts", &a.tas_kts, units::MPS_PER_KT)],
                    sa.clone(),
                )
                .and_then(|g| g.positive())
                .map_err(key)?,
            };
            let gamma = crate::given::required("approach", &[("gamma_deg", &a.gamma_deg, 1.0)], sa)
                .and_then(|g| g.check(|x| (-30.0..0.0).contains(x), "must be in -30..0 (descending)"))
                .map_err(key)?;
            Some(Approach { agl_m: agl, tas_mps: tas, gamma_rad: gamma.to_radians() })
        }
        (None, StartKind::Approach) => {
            return Err(err(
                "start = \"approach\" needs approach = { agl_ft = ..., tas_kts = ..., gamma_deg = ... }".into()
            ));
        }
        (Some(a), _) => return Err(at(a.span().start, "an [approach] needs start = \"approach\"".into())),
        (None, _) => None,
    };
    let duration_s = match &f.duration_s {
        Some(d) if *d.get_ref() > 0.0 && *d.get_ref() <= MAX_DURATION_S => Some(*d.get_ref()),
        Some(d) => {
            return Err(at(
                d.span().start,
                format!(
                    "duration_s = {}: must be > 0 s and at most {MAX_DURATION_S} s (ten hours)",
                    crate::given::compact(*d.get_ref())
                ),
            ));
        }
        None => None,
    };
    let mut inputs = Vec::new();
    let mut relative = Relative { approach_tas_over_vs, ..Relative::default() };
    let mut input_sources = Vec::new();
    for spanned in &f.input {
        let i = spanned.get_ref();
        let here = spanned.span().start;
        let channel = Channel::ALL.into_iter().find(|c| c.name() == i.channel.get_ref()).ok_or_else(|| {
            at(
                i.channel.span().start,
                format!(
                    "channel = \"{}\" is not elevator, aileron, rudder, throttle, brake or steer",
                    i.channel.get_ref()
                ),
            )
        })?;
        let shape = match i.shape.get_ref().as_str() {
            "step" => Shape::Step,
            "pulse" => Shape::Pulse,
            "doublet" => Shape::Doublet,
            "ramp" => Shape::Ramp,
            s => {
                return Err(at(i.shape.span().start, format!("shape = \"{s}\" is not step, pulse, doublet or ramp")));
            }
        };
        let response = response_of(channel, i, &at)?;
        let amplitude = match (channel.is_surface(), &i.amplitude_deg, &i.amplitude) {
            _ if response.is_some() => 0.0,
            (false, None, Some(a)) => *a.get_ref(),
            (false, Some(a), _) => {
                return Err(at(
                    a.span().start,
                    format!("{} takes `amplitude` (a fraction), not amplitude_deg", channel.name()),
                ));
            }
            (true, Some(a), None) => a.get_ref().to_radians(),
            (true, _, Some(a)) => {
                return Err(at(a.span().start, format!("{} is a surface: it takes `amplitude_deg`", channel.name())));
            }
            (_, None, None) => {
                return Err(at(
                    here,
                    format!(
                        "input on {} needs `amplitude{}`{}",
                        channel.name(),
                        if channel.is_surface() { "_deg" } else { "" },
                        match channel {
                            Channel::Elevator =>
                                ", amplitude_g, amplitude_cl_over_cl_max, amplitude_past_stall_deg or amplitude_to_trim",
                            Channel::Aileron => ", amplitude_roll_dps or amplitude_against_torque",
                            Channel::Rudder => " or amplitude_beta_deg",
                            Channel::Throttle => " or amplitude_climb_deg",
                            _ => "",
                        }
                    ),
                ));
            }
        };
        if let Some(r) = response {
            relative.amplitudes.push((inputs.len(), r));
        }
        let Started { when, start_s, over_vs, written } = when_of(
            "input",
            here,
            Conditions {
                start_s: &i.start_s,
                when_tas_mps: &i.when_tas_mps,
                when_tas_kts: &i.when_tas_kts,
                when_tas_over_vs: &i.when_tas_over_vs,
                when_agl_m: &i.when_agl_m,
                when_agl_ft: &i.when_agl_ft,
                when: &i.when,
            },
            &at,
        )?;
        let duration_s = match &i.duration_s {
            Some(d) if *d.get_ref() >= 0.0 && *d.get_ref() <= MAX_DURATION_S => *d.get_ref(),
            Some(d) => {
                return Err(at(
                    d.span().start,
                    format!(
                        "[[input]] duration_s = {}: must be >= 0 s and at most {MAX_DURATION_S} s",
                        crate::given::compact(*d.get_ref())
                    ),
                ));
            }
            None => 0.0,
        };
        if !amplitude.is_finite() {
            return Err(at(here, "the amplitude must be finite".into()));
        }
        if matches!(shape, Shape::Pulse | Shape::Doublet) && duration_s <= 0.0 {
            return Err(at(here, format!("a {} needs duration_s > 0", i.shape.get_ref())));
        }
        if let Some(r) = over_vs {
            relative.input_tas_over_vs.push((inputs.len(), r));
        }
        if matches!(when, When::AlphaAtLeast(_)) {
            relative.input_stall.push(inputs.len());
        }
        // the condition's own line, or the entry's
        input_sources.push(match written {
            Some((o, w)) => (line_of(text, o), Some(w)),
            None => (line_of(text, here), None),
        });
        inputs.push(Input { channel, shape, when, start_s, duration_s, amplitude });
    }
    let replay = match &f.replay {
        None => None,
        Some(r) => {
            let p = path.parent().unwrap_or(Path::new(".")).join(&r.file);
            let text = read(&p).map_err(|e| err(format!("replay file {}: {e}", p.display())))?;
            let absolute = match r.mode.as_str() {
                "absolute" => true,
                "delta" => false,
                m => return Err(err(format!("replay mode `{m}` is not delta or absolute"))),
            };
            Some(parse_replay(&text, absolute).map_err(|m| err(format!("replay file {}: {m}", p.display())))?)
        }
    };
    let mut gusts = Vec::new();
    for spanned in &f.gust {
        let g = spanned.get_ref();
        let here = spanned.span().start;
        let gust = super::environment::gust(g, spanned.span()).map_err(key)?;
        let Started { when, start_s, over_vs, .. } = when_of(
            "gust",
            here,
            Conditions {
                start_s: &g.start_s,
                when_tas_mps: &g.when_tas_mps,
                when_tas_kts: &g.when_tas_kts,
                when_tas_over_vs: &g.when_tas_over_vs,
                when_agl_m: &g.when_agl_m,
                when_agl_ft: &g.when_agl_ft,
                when: &g.when,
            },
            &at,
        )?;
        if matches!(when, When::AlphaAtLeast(_)) {
            return Err(at(
                here,
                "a gust starts at a time, a speed, a height, touchdown or lift-off, not at the stall".into(),
            ));
        }
        if let Some(r) = over_vs {
            relative.gust_tas_over_vs.push((gusts.len(), r));
        }
        gusts.push(GustInput { gust, when, start_s });
    }
    let air = match &f.environment {
        Some(e) => super::environment::environment(e).map_err(key)?,
        None => AirSettings::default(),
    };
    Ok(ManeuverFile {
        description: f.description,
        start,
        duration_s,
        throttle: f.throttle,
        approach,
        maneuver: Maneuver { inputs, replay, gusts },
        air,
        relative,
        input_sources,
    })
}

/// The amplitude an input asks for by its response, if it does: one key at most, on the
/// channel it belongs to, and no `amplitude_deg` beside it.
fn response_of(
    channel: Channel,
    i: &InputForm,
    at: &dyn Fn(usize, String) -> ManeuverError,
) -> Result<Option<Response>, ManeuverError> {
    let keys: [ResponseKey<'_>; 6] = [
        ("amplitude_g", &i.amplitude_g, Channel::Elevator, Response::LoadFactor),
        ("amplitude_roll_dps", &i.amplitude_roll_dps, Channel::Aileron, |v| Response::RollRate(v.to_radians())),
        ("amplitude_beta_deg", &i.amplitude_beta_deg, Channel::Rudder, |v| Response::Sideslip(v.to_radians())),
        ("amplitude_cl_over_cl_max", &i.amplitude_cl_over_cl_max, Channel::Elevator, Response::ClOverClMax),
        ("amplitude_past_stall_deg", &i.amplitude_past_stall_deg, Channel::Elevator, |v| {
            Response::PastStall(v.to_radians())
        }),
        ("amplitude_climb_deg", &i.amplitude_climb_deg, Channel::Throttle, |v| Response::ClimbThrottle(v.to_radians())),
    ];
    let mut found: Vec<(&str, usize, Response)> = Vec::new();
    for (key, value, on, make) in keys {
        let Some(v) = value else { continue };
        let x = *v.get_ref();
        if channel != on {
            return Err(at(v.span().start, format!("{key} sizes the {}, not the {}", on.name(), channel.name())));
        }
        let ok = match key {
            "amplitude_cl_over_cl_max" => (0.0..=1.0).contains(&x),
            "amplitude_g" => x.abs() <= 5.0,
            "amplitude_roll_dps" => x.abs() <= 360.0,
            _ => x.abs() <= 30.0,
        };
        if !x.is_finite() || !ok {
            return Err(at(
                v.span().start,
                format!(
                    "{key} = {}: out of its range ({})",
                    crate::given::compact(x),
                    match key {
                        "amplitude_cl_over_cl_max" => "0..1",
                        "amplitude_g" => "+-5 g",
                        "amplitude_roll_dps" => "+-360 deg/s",
                        _ => "+-30 deg",
                    }
                ),
            ));
        }
        found.push((key, v.span().start, make(x)));
    }
    let flags = [
        ("amplitude_to_trim", &i.amplitude_to_trim, Channel::Elevator, Response::ToTrim),
        ("amplitude_against_torque", &i.amplitude_against_torque, Channel::Aileron, Response::AgainstTorque),
    ];
    for (key, flag, on, r) in flags {
        let Some(t) = flag else { continue };
        if channel != on {
            return Err(at(t.span().start, format!("{key} moves the {}, not the {}", on.name(), channel.name())));
        }
        if *t.get_ref() {
            found.push((key, t.span().start, r));
        }
    }
    match found.as_slice() {
        [] => Ok(None),
        [(key, o, r)] => match i.amplitude_deg.as_ref().or(i.amplitude.as_ref()) {
            Some(_) => Err(at(*o, format!("give {key} or an amplitude in degrees, not both"))),
            None => Ok(Some(*r)),
        },
        [(a, ..), (b, o, _), ..] => Err(at(*o, format!("give one of {a} and {b}, not both"))),
    }
}

/// Parses a replay CSV: `t_s` and any of `elevator_deg`, `aileron_deg`, `rudder_deg`, `throttle`.
pub fn parse_replay(text: &str, absolute: bool) -> Result<Replay, String> {
    let csv = Csv::parse(text).map_err(|e| e.to_string())?;
    let t_col = csv.require("t_s", "the replay's time").map_err(|e| e.to_string())?;
    let names = ["elevator_deg", "aileron_deg", "rudder_deg", "throttle"];
    let cols: Vec<Option<usize>> = names.iter().map(|n| csv.index(n)).collect();
    if cols.iter().all(Option::is_none) {
        return Err("no control column (elevator_deg, aileron_deg, rudder_deg, throttle)".into());
    }
    if csv.is_empty() {
        return Err("no rows".into());
    }
    let t = csv.increasing(t_col).map_err(|e| e.to_string())?;
    let mut values: [Option<Vec<f64>>; 4] = [None, None, None, None];
    for (k, (slot, c)) in values.iter_mut().zip(&cols).enumerate() {
        if let Some(c) = c {
            let v = csv.column(*c).map_err(|e| e.to_string())?;
            *slot = Some(if k < 3 { v.into_iter().map(f64::to_radians).collect() } else { v });
        }
    }
    Ok(Replay { t_s: t, values, absolute })
}
