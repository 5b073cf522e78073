//! The geometry file of `x2c cd0` (TOML). Every dimensional key carries its unit (ft or m);
//! every bad value is reported with its line. See `aircraft/x2c/geometry.toml` for an example.
//!
//! ```toml
//! reference_area_ft2 = 12.0
//!
//! [flight]                  # for the Reynolds numbers (US 1976, Sutherland viscosity)
//! altitude_ft = 500.0
//! tas_kts = 45.0
//!
//! [options]
//! skin_friction = "mixed"   # laminar (thesis eq. 15) | turbulent | mixed
//! transition_x = 0.3        # mixed: transition point, fraction of each reference length
//! allowance = 1.1           # the thesis's 10 % for what is not accounted for
//! wing_fuselage_interference = 1.0   # R_wf for the wing and fuselage
//!
//! [[component]]
//! name = "wing"
//! kind = "wing"             # wing | horizontal_tail | vertical_tail | fuselage | body
//! exposed_area_ft2 = 11.0   # or wetted_area_ft2 directly
//! mac_ft = 1.207            # or root_chord_ft + tip_chord_ft
//! thickness_ratio = 0.12
//! x_max_thickness = 0.30    # fraction of chord; sets L' (1.2 at >= 0.3, else 2.0)
//! sweep_max_thickness_deg = 0.0   # for R_LS
//!
//! [[component]]
//! name = "boom"
//! kind = "body"
//! count = 2
//! length_ft = 4.0
//! max_diameter_ft = 0.12    # wetted area from Torenbeek's formula unless wetted_area_ft2
//! nose_position_ft = [-0.4, 1.8, -0.16]   # optional, for the 3-D model (x2c export flightgear):
//!                           # the nose on the body's axis, body axes from the moment reference
//!                           # point (x forward, y right, z down); with count = 2 the right one,
//!                           # the left one its mirror image
//!
//! [landing_gear]
//! legs = 3                  # 0.004 each
//! ```

use super::{
    Component, Friction, Geometry, Kind, SectionLift, Shape, body_wetted_area, r_ls_low_speed, surface_wetted_area,
};
use crate::given::{Given, KeyError, Num, one_of, required};
use crate::units::{M_PER_FT, M2_PER_FT2, MPS_PER_KT};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileForm {
    reference_area_ft2: Num,
    reference_area_m2: Num,
    flight: Spanned<FlightForm>,
    #[serde(default)]
    options: OptionsForm,
    #[serde(default)]
    component: Vec<Spanned<ComponentForm>>,
    #[serde(default)]
    landing_gear: GearForm,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FlightForm {
    altitude_ft: Num,
    altitude_m: Num,
    tas_kts: Num,
    tas_mps: Num,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct OptionsForm {
    skin_friction: Option<Spanned<String>>,
    transition_x: Num,
    allowance: Num,
    wing_fuselage_interference: Num,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComponentForm {
    name: String,
    kind: Spanned<String>,
    count: Option<Spanned<u32>>,
    exposed_area_ft2: Num,
    exposed_area_m2: Num,
    wetted_area_ft2: Num,
    wetted_area_m2: Num,
    mac_ft: Num,
    mac_m: Num,
    root_chord_ft: Num,
    root_chord_m: Num,
    tip_chord_ft: Num,
    tip_chord_m: Num,
    thickness_ratio: Num,
    x_max_thickness: Num,
    sweep_max_thickness_deg: Num,
    length_ft: Num,
    length_m: Num,
    max_diameter_ft: Num,
    max_diameter_m: Num,
    r_ls: Num,
    skin_friction: Option<Spanned<String>>,
    transition_x: Num,
    section_cl_max: Num,
    section_cl_min: Num,
    sweep_quarter_chord_deg: Num,
    nose_position_ft: Option<Spanned<[f64; 3]>>,
    nose_position_m: Option<Spanned<[f64; 3]>>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct GearForm {
    #[serde(default)]
    legs: u32,
    cd0_per_leg: Num,
}

/// A geometry file that cannot be used: where, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for GeometryError {}

/// Reads a geometry file.
pub fn load(path: &Path) -> Result<Geometry, GeometryError> {
    let text = std::fs::read_to_string(path).map_err(|e| GeometryError {
        path: path.to_path_buf(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    parse(path, &text)
}

struct Ctx<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Ctx<'_> {
    fn line(&self, offset: usize) -> usize {
        crate::given::line_col(self.text, offset).0
    }
    fn err(&self, offset: Option<usize>, message: String) -> GeometryError {
        GeometryError { path: self.path.to_path_buf(), line: offset.map(|o| self.line(o)), message }
    }
    fn key(&self, e: KeyError) -> GeometryError {
        self.err(e.span.map(|s| s.start), e.message)
    }
    /// At most one of a unit family, with its key and place (see [`crate::given`]).
    fn one(&self, section: &str, keys: [(&str, &Num, f64); 2]) -> Result<Option<Given<f64>>, GeometryError> {
        one_of(section, &keys).map_err(|e| self.key(e))
    }
    /// Exactly one of a unit family; `at` locates a missing one (the section).
    fn required(&self, section: &str, keys: [(&str, &Num, f64); 2], at: usize) -> Result<Given<f64>, GeometryError> {
        required(section, &keys, Some(at..at)).map_err(|e| self.key(e))
    }
    /// The SI value of a given key, which must be > 0.
    fn positive(&self, g: Given<f64>) -> Result<f64, GeometryError> {
        g.positive().map_err(|e| self.key(e))
    }
}

/// A body's `nose_position_ft` / `_m` in SI: only on a body, finite, and off the centre line when
/// there are two (the second is its mirror image).
fn nose_position(
    ctx: &Ctx<'_>,
    c: &ComponentForm,
    kind: Kind,
    count: u32,
    ft: f64,
) -> Result<Option<[f64; 3]>, GeometryError> {
    let name = |w: &str| format!("component `{}`: {w}", c.name);
    let (given, scale, key) = match (&c.nose_position_ft, &c.nose_position_m) {
        (Some(a), Some(_)) => {
            return Err(ctx.err(Some(a.span().start), name("give nose_position_ft or nose_position_m, not both")));
        }
        (Some(a), None) => (a, ft, "nose_position_ft"),
        (None, Some(a)) => (a, 1.0, "nose_position_m"),
        (None, None) => return Ok(None),
    };
    let at = Some(given.span().start);
    if kind.is_surface() {
        return Err(ctx.err(
            at,
            name(&format!("{key}: only bodies have one (the lifting surfaces' places come from surfaces.toml)")),
        ));
    }
    let p = given.get_ref().map(|v| v * scale);
    if p.iter().any(|v| !v.is_finite()) {
        return Err(ctx.err(at, name(&format!("{key} must be finite"))));
    }
    match count {
        1 => {}
        2 if p[1].abs() > 1e-9 => {}
        2 => {
            return Err(ctx.err(
                at,
                name(&format!("{key}: with count = 2 give the right one (y > 0); the left one is its mirror image")),
            ));
        }
        _ => {
            return Err(
                ctx.err(at, name(&format!("{key}: the 3-D model places one body, or two mirrored; count is {count}")))
            );
        }
    }
    Ok(Some(p))
}

fn friction(
    ctx: &Ctx<'_>,
    name: Option<&Spanned<String>>,
    x: &Num,
    default: Friction,
) -> Result<Friction, GeometryError> {
    let x_tr = match x {
        Some(v) if !(0.0..=1.0).contains(v.get_ref()) => {
            return Err(ctx.err(Some(v.span().start), format!("transition_x is {}, must be in 0..1", v.get_ref())));
        }
        Some(v) => Some(*v.get_ref()),
        None => None,
    };
    let Some(name) = name else {
        return Ok(match (default, x_tr) {
            (Friction::Mixed { .. }, Some(x)) => Friction::Mixed { x_transition: x },
            (d, _) => d,
        });
    };
    match name.get_ref().as_str() {
        "laminar" => Ok(Friction::Laminar),
        "turbulent" => Ok(Friction::Turbulent),
        "mixed" => {
            let x = x_tr.or(match default {
                Friction::Mixed { x_transition } => Some(x_transition),
                _ => None,
            });
            x.map(|x_transition| Friction::Mixed { x_transition })
                .ok_or_else(|| ctx.err(Some(name.span().start), "skin_friction = \"mixed\" needs transition_x".into()))
        }
        other => {
            Err(ctx.err(Some(name.span().start), format!("skin_friction `{other}` is not laminar, turbulent or mixed")))
        }
    }
}

/// Parses geometry text; `path` names the file in errors.
pub fn parse(path: &Path, text: &str) -> Result<Geometry, GeometryError> {
    let ctx = Ctx { path, text };
    let f: FileForm = toml::from_str(text).map_err(|e| ctx.err(e.span().map(|s| s.start), e.message().to_string()))?;
    let (ft, ft2) = (M_PER_FT, M2_PER_FT2);
    let sref = ctx.required(
        "",
        [("reference_area_ft2", &f.reference_area_ft2, ft2), ("reference_area_m2", &f.reference_area_m2, 1.0)],
        0,
    )?;
    let sref = ctx.positive(sref)?;
    let fl_at = f.flight.span().start;
    let fl = f.flight.get_ref();
    let alt =
        ctx.required("flight", [("altitude_ft", &fl.altitude_ft, ft), ("altitude_m", &fl.altitude_m, 1.0)], fl_at)?;
    let alt = alt.check(|h| (-5_000.0..=80_000.0).contains(h), "outside -5..80 km").map_err(|e| ctx.key(e))?;
    let tas = ctx.required("flight", [("tas_kts", &fl.tas_kts, MPS_PER_KT), ("tas_mps", &fl.tas_mps, 1.0)], fl_at)?;
    let tas = ctx.positive(tas)?;
    let o = &f.options;
    let default_friction = friction(&ctx, o.skin_friction.as_ref(), &o.transition_x, Friction::Turbulent)?;
    let allowance = match &o.allowance {
        Some(v) if *v.get_ref() >= 1.0 && v.get_ref().is_finite() => *v.get_ref(),
        Some(v) => return Err(ctx.err(Some(v.span().start), format!("allowance is {}, must be >= 1", v.get_ref()))),
        None => 1.1,
    };
    let r_wf = match &o.wing_fuselage_interference {
        Some(v) => ctx.positive(Given::of("options", "wing_fuselage_interference", v, 1.0))?,
        None => 1.0,
    };
    if f.component.is_empty() {
        return Err(ctx.err(None, "no [[component]]: give at least the wing".into()));
    }
    let mut components = Vec::new();
    for sc in &f.component {
        let at = sc.span().start;
        let c = sc.get_ref();
        let kind = match c.kind.get_ref().as_str() {
            "wing" => Kind::Wing,
            "horizontal_tail" => Kind::HorizontalTail,
            "vertical_tail" => Kind::VerticalTail,
            "fuselage" => Kind::Fuselage,
            "body" => Kind::Body,
            other => {
                return Err(ctx.err(
                    Some(c.kind.span().start),
                    format!(
                        "component `{}`: kind `{other}` is not wing, horizontal_tail, vertical_tail, fuselage or body",
                        c.name
                    ),
                ));
            }
        };
        let name = |w: &str| format!("component `{}`: {w}", c.name);
        let sec = format!("component `{}`", c.name);
        let count = match &c.count {
            Some(n) if *n.get_ref() == 0 => return Err(ctx.err(Some(n.span().start), name("count must be at least 1"))),
            Some(n) => *n.get_ref(),
            None => 1,
        };
        let shape = if kind.is_surface() {
            let tc = c.thickness_ratio.as_ref().ok_or_else(|| ctx.err(Some(at), name("thickness_ratio is missing")))?;
            if !(*tc.get_ref() > 0.0 && *tc.get_ref() < 1.0) {
                return Err(ctx.err(
                    Some(tc.span().start),
                    name(&format!("thickness_ratio is {}, must be in (0, 1)", tc.get_ref())),
                ));
            }
            let tc_v = *tc.get_ref();
            let x_t = match &c.x_max_thickness {
                Some(v) if *v.get_ref() > 0.0 && *v.get_ref() < 1.0 => *v.get_ref(),
                Some(v) => return Err(ctx.err(Some(v.span().start), name("x_max_thickness must be in (0, 1)"))),
                None => return Err(ctx.err(Some(at), name("x_max_thickness is missing (fraction of chord)"))),
            };
            let sweep = match &c.sweep_max_thickness_deg {
                Some(v) if (0.0..90.0).contains(&v.get_ref().abs()) => v.get_ref().to_radians(),
                Some(v) => {
                    return Err(ctx.err(Some(v.span().start), name("sweep_max_thickness_deg must be within +-90")));
                }
                None => 0.0,
            };
            let wetted = ctx.one(
                &sec,
                [("wetted_area_ft2", &c.wetted_area_ft2, ft2), ("wetted_area_m2", &c.wetted_area_m2, 1.0)],
            )?;
            let wetted = match wetted {
                Some(w) => ctx.positive(w)?,
                None => {
                    let exp = ctx.required(
                        &sec,
                        [("exposed_area_ft2", &c.exposed_area_ft2, ft2), ("exposed_area_m2", &c.exposed_area_m2, 1.0)],
                        at,
                    )?;
                    surface_wetted_area(ctx.positive(exp)?, tc_v)
                }
            };
            let mac = match ctx.one(&sec, [("mac_ft", &c.mac_ft, ft), ("mac_m", &c.mac_m, 1.0)])? {
                Some(m) => ctx.positive(m)?,
                None => {
                    let cr = ctx.required(
                        &sec,
                        [("root_chord_ft", &c.root_chord_ft, ft), ("root_chord_m", &c.root_chord_m, 1.0)],
                        at,
                    )?;
                    let ct = ctx.required(
                        &sec,
                        [("tip_chord_ft", &c.tip_chord_ft, ft), ("tip_chord_m", &c.tip_chord_m, 1.0)],
                        at,
                    )?;
                    let (cr, ct) = (ctx.positive(cr)?, ctx.positive(ct)?);
                    let lambda = ct / cr;
                    2.0 / 3.0 * cr * (1.0 + lambda + lambda * lambda) / (1.0 + lambda)
                }
            };
            let r_ls = match &c.r_ls {
                Some(v) => ctx.positive(Given::of(&sec, "r_ls", v, 1.0))?,
                None => r_ls_low_speed(sweep),
            };
            Shape::Surface { wetted_area_m2: wetted, mac_m: mac, thickness_ratio: tc_v, x_max_thickness: x_t, r_ls }
        } else {
            let len = ctx.required(&sec, [("length_ft", &c.length_ft, ft), ("length_m", &c.length_m, 1.0)], at)?;
            let d = ctx.required(
                &sec,
                [("max_diameter_ft", &c.max_diameter_ft, ft), ("max_diameter_m", &c.max_diameter_m, 1.0)],
                at,
            )?;
            let d_at = d.span.start;
            let (l_v, d_v) = (ctx.positive(len)?, ctx.positive(d)?);
            if d_v >= l_v {
                return Err(ctx.err(
                    Some(d_at),
                    name(&format!("the max diameter ({d_v:.4} m) is not smaller than the length ({l_v:.4} m)")),
                ));
            }
            let wetted = match ctx
                .one(&sec, [("wetted_area_ft2", &c.wetted_area_ft2, ft2), ("wetted_area_m2", &c.wetted_area_m2, 1.0)])?
            {
                Some(w) => ctx.positive(w)?,
                None => {
                    if l_v / d_v <= 2.0 {
                        return Err(ctx.err(
                            Some(d_at),
                            name("l/d <= 2: give wetted_area_ft2, Torenbeek's formula needs a slender body"),
                        ));
                    }
                    body_wetted_area(l_v, d_v)
                }
            };
            Shape::Body { wetted_area_m2: wetted, length_m: l_v, max_diameter_m: d_v }
        };
        let section_lift = match (&c.section_cl_max, kind) {
            (Some(v), Kind::Wing | Kind::HorizontalTail | Kind::VerticalTail) => {
                let cl_max = *v.get_ref();
                if !(cl_max > 0.0 && cl_max < 4.0) {
                    return Err(
                        ctx.err(Some(v.span().start), name(&format!("section_cl_max is {cl_max}, must be in (0, 4)")))
                    );
                }
                let cl_min = match &c.section_cl_min {
                    Some(m) if *m.get_ref() < 0.0 && *m.get_ref() > -4.0 => Some(*m.get_ref()),
                    Some(m) => {
                        return Err(ctx.err(
                            Some(m.span().start),
                            name(&format!("section_cl_min is {}, must be in (-4, 0)", m.get_ref())),
                        ));
                    }
                    None => None,
                };
                let sweep = match &c.sweep_quarter_chord_deg {
                    Some(v) if v.get_ref().abs() < 90.0 => v.get_ref().to_radians(),
                    Some(v) => {
                        return Err(ctx.err(Some(v.span().start), name("sweep_quarter_chord_deg must be within +-90")));
                    }
                    None => 0.0,
                };
                Some(SectionLift { cl_max, cl_min, sweep_quarter_chord_rad: sweep })
            }
            (Some(v), _) => {
                return Err(ctx.err(Some(v.span().start), name("section_cl_max: only lifting surfaces have one")));
            }
            (None, _) => {
                if let Some(v) = c.section_cl_min.as_ref().or(c.sweep_quarter_chord_deg.as_ref()) {
                    return Err(ctx.err(Some(v.span().start), name("needs section_cl_max too")));
                }
                None
            }
        };
        let nose_position_m = nose_position(&ctx, c, kind, count, ft)?;
        components.push(Component {
            nose_position_m,
            section_lift,
            name: c.name.clone(),
            kind,
            count,
            shape,
            r_wf: if matches!(kind, Kind::Wing | Kind::Fuselage) { r_wf } else { 1.0 },
            friction: friction(&ctx, c.skin_friction.as_ref(), &c.transition_x, default_friction)?,
        });
    }
    let per_leg = match &f.landing_gear.cd0_per_leg {
        Some(v) if *v.get_ref() >= 0.0 => *v.get_ref(),
        Some(v) => return Err(ctx.err(Some(v.span().start), "cd0_per_leg must be >= 0".into())),
        None => 0.004,
    };
    Ok(Geometry {
        reference_area_m2: sref,
        altitude_m: alt,
        tas_mps: tas,
        components,
        gear_legs: f.landing_gear.legs,
        gear_cd0_per_leg: per_leg,
        allowance,
    })
}
