//! The `[environment]` section (manoeuvre files, batch plans, a batch run) and discrete gusts
//! (`[[gust]]` in manoeuvre files, `--gust` on the command line).
//!
//! ```toml
//! [environment]
//! turbulence = "moderate"   # light | moderate | severe | none
//! w20_kts = 30              # or w20_mps, w20_fps: the wind at 20 ft (sets the low-altitude
//!                           # intensity, sigma_w = 0.1 W20, and the shear's speed)
//! # sigma_mps = 1.5         # or sigma_fps: one sigma instead
//! model = "dryden"          # dryden | von-karman
//! form = "mil-f-8785c"      # mil-f-8785c | mil-hdbk-1797
//! seed = 7                  # the noise's seed (an integer >= 0)
//! shear = true              # the logarithmic mean wind below 1,000 ft, from W20
//! wind_from_deg = 270       # where the shear's wind blows from
//! z0_ft = 0.15              # or z0_m: terrain roughness (0.15 ft phase C, 2.0 ft otherwise)
//! wind_ned_mps = [0, 3, 0]  # a constant wind as well
//!
//! [[gust]]                  # manoeuvre files: a 1-cosine gust
//! axis = "w"                # u, v, w (body) | north, east, down
//! amplitude_fps = -10       # or amplitude_mps, amplitude_kts (w < 0: an up-gust)
//! length_ft = 120           # or length_m: the build-up length
//! hold_ft = 200             # optional: hold, then die away over the length
//! start_s = 2.0             # or a condition, as an input's (when_tas_kts ..., when)
//! ```

use crate::given::{KeyError, Num, one_of, single};
use crate::sim::models::wind::{AirSettings, Form, Gust, GustAxis, MAX_SIGMA_MPS, MAX_W20_MPS, Model, Severity};
use crate::units::{M_PER_FT, MPS_PER_KT};
use serde::Deserialize;
use toml::Spanned;

/// The `[environment]` section as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentForm {
    #[serde(default)]
    turbulence: Option<Spanned<String>>,
    #[serde(default)]
    w20_kts: Num,
    #[serde(default)]
    w20_mps: Num,
    #[serde(default)]
    w20_fps: Num,
    #[serde(default)]
    sigma_mps: Num,
    #[serde(default)]
    sigma_fps: Num,
    #[serde(default)]
    model: Option<Spanned<String>>,
    #[serde(default)]
    form: Option<Spanned<String>>,
    #[serde(default)]
    seed: Option<Spanned<i64>>,
    #[serde(default)]
    shear: Option<bool>,
    #[serde(default)]
    wind_from_deg: Num,
    #[serde(default)]
    z0_ft: Num,
    #[serde(default)]
    z0_m: Num,
    #[serde(default)]
    wind_ned_mps: Option<Spanned<[f64; 3]>>,
}

/// Reads an `[environment]` section; errors point at the value.
pub fn environment(f: &EnvironmentForm) -> Result<AirSettings, KeyError> {
    const S: &str = "environment";
    let severity = match &f.turbulence {
        None => None,
        Some(t) => match t.get_ref().as_str() {
            "none" => Some(None),
            name => Some(Some(Severity::parse(name).ok_or_else(|| {
                KeyError::at(
                    Some(t.span()),
                    format!("[{S}] turbulence = \"{name}\" is not light, moderate, severe or none"),
                )
            })?)),
        },
    };
    let w20 = one_of(
        S,
        &[("w20_kts", &f.w20_kts, MPS_PER_KT), ("w20_mps", &f.w20_mps, 1.0), ("w20_fps", &f.w20_fps, M_PER_FT)],
    )?
    .map(|g| g.check(|w| (0.0..=MAX_W20_MPS).contains(w), "must be >= 0 and at most 100 m/s (194 kt)"))
    .transpose()?;
    let sigma = one_of(S, &[("sigma_mps", &f.sigma_mps, 1.0), ("sigma_fps", &f.sigma_fps, M_PER_FT)])?
        .map(|g| g.check(|s| (0.0..=MAX_SIGMA_MPS).contains(s), "must be >= 0 and at most 50 m/s"))
        .transpose()?;
    let model = match &f.model {
        None => None,
        Some(m) => Some(parse_model(m.get_ref()).ok_or_else(|| {
            KeyError::at(Some(m.span()), format!("[{S}] model = \"{}\" is not dryden or von-karman", m.get_ref()))
        })?),
    };
    let form = match &f.form {
        None => None,
        Some(m) => Some(parse_form(m.get_ref()).ok_or_else(|| {
            KeyError::at(
                Some(m.span()),
                format!("[{S}] form = \"{}\" is not mil-f-8785c or mil-hdbk-1797", m.get_ref()),
            )
        })?),
    };
    let seed = match &f.seed {
        None => None,
        Some(s) => Some(u64::try_from(*s.get_ref()).map_err(|_| {
            KeyError::at(Some(s.span()), format!("[{S}] seed = {} must be an integer >= 0", s.get_ref()))
        })?),
    };
    let from = single(S, "wind_from_deg", &f.wind_from_deg)?.map(|g| g.si.to_radians());
    let z0 = one_of(S, &[("z0_ft", &f.z0_ft, M_PER_FT), ("z0_m", &f.z0_m, 1.0)])?
        .map(|g| g.check(|z| *z > 0.0 && *z < 3.0 * M_PER_FT, "must be > 0 and below 3 ft (the profile's foot)"))
        .transpose()?;
    let wind = match &f.wind_ned_mps {
        Some(w) if w.get_ref().iter().all(|x| x.is_finite()) => Some(*w.get_ref()),
        Some(w) => return Err(KeyError::at(Some(w.span()), format!("[{S}] wind_ned_mps must be finite"))),
        None => None,
    };
    let settings = AirSettings {
        severity,
        w20_mps: w20,
        sigma_mps: sigma,
        model,
        form,
        seed,
        shear: f.shear,
        wind_from_rad: from,
        z0_m: z0,
        wind_ned_mps: wind,
    };
    Ok(settings)
}

/// `dryden` or `von-karman`.
pub fn parse_model(s: &str) -> Option<Model> {
    match s {
        "dryden" => Some(Model::Dryden),
        "von-karman" | "vonkarman" | "von_karman" => Some(Model::VonKarman),
        _ => None,
    }
}

/// `mil-f-8785c` or `mil-hdbk-1797` (also `8785c`, `1797`).
pub fn parse_form(s: &str) -> Option<Form> {
    match s {
        "mil-f-8785c" | "8785c" => Some(Form::MilF8785C),
        "mil-hdbk-1797" | "1797" => Some(Form::MilHdbk1797),
        _ => None,
    }
}

/// A `[[gust]]` entry as written: the gust's keys and its start (which the caller reads).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustForm {
    /// u, v, w, north, east, down.
    pub axis: Option<Spanned<String>>,
    #[serde(default)]
    amplitude_mps: Num,
    #[serde(default)]
    amplitude_fps: Num,
    #[serde(default)]
    amplitude_kts: Num,
    #[serde(default)]
    length_m: Num,
    #[serde(default)]
    length_ft: Num,
    #[serde(default)]
    hold_m: Num,
    #[serde(default)]
    hold_ft: Num,
    /// Start time \[s\], or the delay after a condition.
    #[serde(default)]
    pub start_s: Num,
    /// Condition: the true airspeed reaching this \[kt\].
    #[serde(default)]
    pub when_tas_kts: Num,
    /// Condition: \[m/s\].
    #[serde(default)]
    pub when_tas_mps: Num,
    /// Condition: a multiple of the stall speed.
    #[serde(default)]
    pub when_tas_over_vs: Num,
    /// Condition: the c.g. coming down to this height \[ft\].
    #[serde(default)]
    pub when_agl_ft: Num,
    /// Condition: \[m\].
    #[serde(default)]
    pub when_agl_m: Num,
    /// Condition: touchdown | liftoff.
    #[serde(default)]
    pub when: Option<Spanned<String>>,
}

/// Reads a gust; `span` is the entry's (for a missing key).
pub fn gust(f: &GustForm, span: std::ops::Range<usize>) -> Result<Gust, KeyError> {
    const S: &str = "gust";
    let axis = match &f.axis {
        None => {
            return Err(KeyError::at(
                Some(span),
                "[[gust]] needs axis = \"u\" | \"v\" | \"w\" | \"north\" | \"east\" | \"down\"".into(),
            ));
        }
        Some(a) => GustAxis::parse(a.get_ref()).ok_or_else(|| {
            KeyError::at(
                Some(a.span()),
                format!("[{S}] axis = \"{}\" is not u, v, w, north, east or down", a.get_ref()),
            )
        })?,
    };
    let amplitude = crate::given::required(
        S,
        &[
            ("amplitude_mps", &f.amplitude_mps, 1.0),
            ("amplitude_fps", &f.amplitude_fps, M_PER_FT),
            ("amplitude_kts", &f.amplitude_kts, MPS_PER_KT),
        ],
        Some(span.clone()),
    )?
    .si;
    let length = crate::given::required(
        S,
        &[("length_m", &f.length_m, 1.0), ("length_ft", &f.length_ft, M_PER_FT)],
        Some(span),
    )?
    .positive()?;
    let hold = one_of(S, &[("hold_m", &f.hold_m, 1.0), ("hold_ft", &f.hold_ft, M_PER_FT)])?
        .map(|g| g.non_negative())
        .transpose()?;
    Ok(Gust { axis, length_m: length, amplitude_mps: amplitude, hold_m: hold })
}

/// Parses a command-line gust, `key=value` pairs separated by commas with the file's keys:
/// `axis=w,amplitude_fps=-10,length_ft=120,start_s=2` (and optionally `hold_ft`). Returns the
/// gust and its start time \[s\].
pub fn gust_flag(text: &str) -> Result<(Gust, f64), String> {
    let mut toml_text = String::new();
    for part in text.split(',') {
        let Some((k, v)) = part.split_once('=') else {
            return Err(format!(
                "--gust `{part}`: expected key=value (e.g. axis=w,amplitude_fps=-10,length_ft=120,start_s=2)"
            ));
        };
        let (k, v) = (k.trim(), v.trim());
        if k == "axis" {
            toml_text.push_str(&format!("axis = \"{v}\"\n"));
        } else {
            let x: f64 = v.parse().map_err(|_| format!("--gust {k}={v}: not a number"))?;
            toml_text.push_str(&format!("{k} = {x:?}\n"));
        }
    }
    let form: GustForm = toml::from_str(&toml_text).map_err(|e| format!("--gust {text}: {}", e.message()))?;
    if form.when_tas_kts.is_some()
        || form.when_tas_mps.is_some()
        || form.when_tas_over_vs.is_some()
        || form.when_agl_ft.is_some()
        || form.when_agl_m.is_some()
    {
        return Err(format!("--gust {text}: a command-line gust starts at start_s; conditions go in a manoeuvre file"));
    }
    let g = gust(&form, 0..0).map_err(|e| format!("--gust {text}: {}", e.message))?;
    let start = match form.start_s.map(|s| *s.get_ref()) {
        None => 0.0,
        Some(s) if s.is_finite() && s >= 0.0 => s,
        Some(s) => return Err(format!("--gust start_s={s}: must be >= 0")),
    };
    Ok((g, start))
}
