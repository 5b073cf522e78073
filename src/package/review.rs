//! The design review that `x2c check` adds to the file's checks: findings about the aircraft
//! as it would fly, each with the key and line it comes from, the number, and the fix.

use super::derive::rules;
use super::{AIRCRAFT_TOML, Diagnostic, Package};
use crate::fmath;
use crate::sim::analysis::stall::lift_peak;
use crate::sim::analysis::trim::{TrimTarget, trim};
use crate::sim::engine::SimConfig;
use crate::sim::models::aircraft::{Aircraft, Propulsion};
use crate::sim::models::gear::Contact;
use crate::sim::models::powerplant::{Engine, Supply};
use crate::sim::models::stall::stall_speed_mps;
use crate::sim::models::state::{dcm_ned_to_body, quat_from_euler};
use crate::units::{G0_MPS2, M_PER_FT, MPS_PER_KT};
use std::ops::Range;

/// Every finding of the review of `ac`, the aircraft `p` describes.
pub fn review(p: &Package, ac: &Aircraft) -> Vec<Diagnostic> {
    let mut out: Vec<Diagnostic> = start_above_the_field(p, ac).into_iter().collect();
    if let Some(g) = Gear::of(ac) {
        out.extend(gear_angles(p, ac, &g));
        out.extend(propeller_clearance(p, ac, &g));
        out.extend(static_thrust(p, ac));
    }
    out.extend(structure_on_the_geometry(p, ac));
    out.extend(wing_loading(p, ac));
    out.extend(trim_at_the_start(p, ac));
    out.extend(endurance(p, ac));
    out.extend(template_values(p, ac));
    out
}

/// `aircraft.toml:LINE:COL` of a span (the file alone without one).
fn at(p: &Package, span: Option<Range<usize>>) -> String {
    super::findings::Findings::new(p).location(span.as_ref())
}

/// The span of the `[[gear]]` entry named `name`: its position's.
fn gear_span(p: &Package, name: &str) -> Option<Range<usize>> {
    let e = p.file.gear.iter().find(|g| g.get_ref().name.get_ref() == name)?;
    let g = e.get_ref();
    Some(g.position_m.as_ref().or(g.position_ft.as_ref()).map_or_else(|| e.span(), |v| v.span()))
}

/// The wheels as a layout: the third wheel on the centreline and the two mains.
struct Gear<'a> {
    third: &'a Contact,
    main: [&'a Contact; 2],
    /// A tail wheel (behind the c.g.), not a nose wheel.
    taildragger: bool,
}

impl<'a> Gear<'a> {
    fn of(ac: &'a Aircraft) -> Option<Gear<'a>> {
        let mut w: Vec<&Contact> = ac.ground.contacts.iter().filter(|c| c.is_wheel()).collect();
        if w.len() != 3 {
            return None;
        }
        w.sort_by(|a, b| a.position_m.y.abs().total_cmp(&b.position_m.y.abs()));
        let (third, main) = (w[0], [w[1], w[2]]);
        let mx = 0.5 * (main[0].position_m.x + main[1].position_m.x);
        Some(Gear { third, main, taildragger: third.position_m.x < mx })
    }
    /// The third wheel's share of the weight at rest (moments about the c.g.'s x).
    fn third_share(&self) -> f64 {
        let xm = 0.5 * (self.main[0].position_m.x + self.main[1].position_m.x);
        let xt = self.third.position_m.x;
        (xm / (xm - xt)).abs().clamp(0.0, 1.0)
    }
    /// The mains' mean x, half track and height under the c.g. at rest (the strut's sag under
    /// its share of `weight_n` taken off) \[m\].
    fn mains(&self, weight_n: f64) -> (f64, f64, f64) {
        let [a, b] = self.main;
        let x = 0.5 * (a.position_m.x + b.position_m.x);
        let y = 0.5 * (a.position_m.y.abs() + b.position_m.y.abs());
        let load = 0.5 * (1.0 - self.third_share()) * weight_n;
        let sag = |c: &Contact| if c.spring_n_per_m > 0.0 { load / c.spring_n_per_m } else { 0.0 };
        (x, y, 0.5 * (a.position_m.z - sag(a) + b.position_m.z - sag(b)))
    }
    /// The third wheel's x and height at rest \[m\].
    fn third_at_rest(&self, weight_n: f64) -> (f64, f64) {
        let c = self.third;
        let load = self.third_share() * weight_n;
        let sag = if c.spring_n_per_m > 0.0 { load / c.spring_n_per_m } else { 0.0 };
        (c.position_m.x, c.position_m.z - sag)
    }
}

/// The gear must hold the c.g. up: the tip-back angle of a tricycle (Raymer 11.2: 15 deg or
/// more), the c.g. behind a taildragger's mains in its three-point attitude (16 deg or more, or
/// it noses over under braking), and the lateral turnover angle (Raymer: 63 deg at most; Roskam
/// 55).
fn gear_angles(p: &Package, ac: &Aircraft, g: &Gear<'_>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let w = ac.mass.mass_kg() * G0_MPS2;
    let (xm, y, h) = g.mains(w);
    let (xt, zt) = g.third_at_rest(w);
    let main_name = g.main[0].name.as_str();
    let loc = at(p, gear_span(p, main_name));
    if g.taildragger {
        let three_point = fmath::atan2(h - zt, xm - xt);
        let behind = fmath::atan2(xm, h) + three_point;
        let need = rules::CG_BEHIND_MAIN_DEG - 4.0;
        if tenths(behind.to_degrees()) < need {
            let x_need = h * fmath::tan(need.to_radians() - three_point);
            out.push(Diagnostic::error(
                "gear-nose-over",
                Some(loc.clone()),
                format!(
                    "[[gear]] `{main_name}`: in the three-point attitude ({:.1} deg) the c.g. is {:.1} deg behind the main wheels, below the {need:.0} deg a taildragger needs (Raymer 11.2: 16-25 deg): it noses over when it brakes",
                    three_point.to_degrees(),
                    behind.to_degrees()
                ),
                Some(format!("move the main wheels forward to x = {x_need:.3} m or more")),
            ));
        }
    } else {
        let tip_back = fmath::atan2(-xm, h).to_degrees();
        // to the tenth of a degree the finding states (a file's five digits move it by less)
        if tenths(tip_back) < rules::TIP_BACK_MIN_DEG {
            let x_need = -h * fmath::tan(rules::TIP_BACK_MIN_DEG.to_radians());
            out.push(Diagnostic::error(
                "gear-tip-back",
                Some(loc.clone()),
                format!(
                    "[[gear]] `{main_name}`: the tip-back angle (the c.g. ahead of the main wheels, seen from them) is {tip_back:.1} deg, below 15 deg (Raymer 11.2): the aircraft sits back on its tail when it rotates or stops"
                ),
                Some(format!("move the main wheels aft to x = {x_need:.3} m or less (the c.g. {h:.3} m above them)")),
            ));
        }
    }
    let d = (xt * y).abs() / ((xm - xt).powi(2) + y * y).sqrt();
    let turnover = fmath::atan2(h, d).to_degrees();
    let limit = rules::TURNOVER_MAX_DEG;
    if tenths(turnover) > limit {
        // the half track for the rules' 50 deg
        let dn = h / fmath::tan(rules::TURNOVER_DEG.to_radians());
        let lw = (xm - xt).abs();
        let fix = if xt.abs() > dn {
            format!("widen the track to {:.3} m or more", 2.0 * dn * lw / (xt * xt - dn * dn).sqrt())
        } else {
            "lower the c.g. or move the third wheel further out".to_string()
        };
        let message = format!(
            "[[gear]] `{main_name}`: the lateral turnover angle is {turnover:.1} deg (the c.g. {h:.3} m up, {d:.3} m from the line of the {} wheel and a main wheel): above {limit:.0} deg (Roskam; Raymer allows 63) the aircraft rolls over in a turn on the ground",
            if g.taildragger { "tail" } else { "nose" }
        );
        out.push(if turnover > 63.0 {
            Diagnostic::error("gear-turnover", Some(loc), message, Some(fix))
        } else {
            Diagnostic::warning("gear-turnover", Some(loc), message, Some(fix))
        });
    }
    out
}

/// An angle to the tenth of a degree.
fn tenths(deg: f64) -> f64 {
    (deg * 10.0).round() / 10.0
}

/// The propeller's disc must clear the ground by 9 % of its diameter standing on a tricycle
/// gear, 12 % in a taildragger's level-flight attitude (x2c's rule from 14 CFR 23.925(a)).
fn propeller_clearance(p: &Package, ac: &Aircraft, g: &Gear<'_>) -> Option<Diagnostic> {
    let pp = ac.propulsion.powerplant()?;
    let d = pp.propeller.diameter_m;
    let hub = pp.position_m;
    let w = ac.mass.mass_kg() * G0_MPS2;
    let (xm, _, zm) = g.mains(w);
    let (xt, zt) = g.third_at_rest(w);
    // the ground under the hub: the line through the wheels (level flight for a taildragger)
    let ground = if g.taildragger { zm } else { zt + (zm - zt) * (hub.x - xt) / (xm - xt) };
    let clearance = ground - (hub.z + 0.5 * d);
    let k = rules::PROP_CLEARANCE_OVER_D[usize::from(g.taildragger)];
    let need = (k * d).max(rules::PROP_CLEARANCE_MIN_M);
    if clearance >= need {
        return None;
    }
    let span = p.file.propulsion.as_ref().and_then(|s| s.get_ref().propeller.as_ref()).map(|pr| {
        let pr = pr.get_ref();
        pr.diameter_m.as_ref().or(pr.diameter_in.as_ref()).map_or_else(|| pr.table.span(), |v| v.span())
    });
    Some(Diagnostic::error(
        "propeller-clearance",
        Some(at(p, span)),
        format!(
            "[propulsion.propeller]: the disc ({:.3} m across, its hub {:.3} m below the c.g.) clears the ground by {clearance:.3} m {}, less than the {need:.3} m ({:.0} % of its diameter) it needs",
            d,
            hub.z,
            if g.taildragger { "in the level-flight attitude" } else { "standing on the gear" },
            100.0 * k
        ),
        Some(format!(
            "a smaller propeller (diameter {:.3} m or less), longer gear legs ({:.3} m more), or the hub higher",
            (2.0 * (ground - hub.z - need)).max(0.0),
            need - clearance
        )),
    ))
}

/// Every structural point must lie on the geometry (within the surfaces' reach, with a margin
/// of 5 % of the span), and each wing tip must have one near it.
fn structure_on_the_geometry(p: &Package, ac: &Aircraft) -> Vec<Diagnostic> {
    let Ok(Some(surfaces)) = p.surfaces() else { return Vec::new() };
    let Some(wing) = surfaces.first() else { return Vec::new() };
    let b = ac.reference.span_m;
    let margin = 0.05 * b;
    let mut out = Vec::new();
    // the planform quads of every partition (both halves of a mirrored surface), in x-y
    let mut quads: Vec<[[f64; 2]; 4]> = Vec::new();
    for sf in &surfaces {
        let st = sf.chord_stations_m();
        for k in 1..st.len() {
            let q = [st[k - 1][0], st[k][0], st[k][1], st[k - 1][1]].map(|v| [v[0], v[1]]);
            quads.push(q);
            if sf.symmetric {
                quads.push(q.map(|v| [v[0], -v[1]]));
            }
        }
    }
    for c in ac.ground.contacts.iter().filter(|c| !c.is_wheel()) {
        let pt = [c.position_m.x, c.position_m.y];
        // near the centreline a body carries it; else it must be on a surface
        let off = if pt[1].abs() <= margin {
            0.0
        } else {
            quads.iter().map(|q| quad_distance(q, pt)).fold(f64::MAX, f64::min)
        };
        if off > margin {
            out.push(Diagnostic::error(
                "structure-off-geometry",
                Some(at(p, gear_span(p, &c.name))),
                format!(
                    "[[gear]] `{}` at ({:.3}, {:.3}) m is {off:.3} m from the nearest lifting surface of the geometry (surfaces.toml) and off the centreline: the point is in the air beside the aircraft, so its touch would not be seen and the aircraft's own would be missed",
                    c.name, pt[0], pt[1]
                ),
                Some(format!("move it onto the aircraft (within {margin:.3} m of a surface or of the centreline), or remove it")),
            ));
        }
    }
    let stations = wing.chord_stations_m();
    let [le, te] = stations[stations.len() - 1];
    let tip = [0.5 * (le[0] + te[0]), 0.5 * (le[1] + te[1]), 0.5 * (le[2] + te[2])];
    for side in [1.0, -1.0] {
        let near = ac.ground.contacts.iter().filter(|c| !c.is_wheel()).any(|c| {
            let dy = c.position_m.y - side * tip[1];
            let dx = c.position_m.x - tip[0];
            (dx * dx + dy * dy).sqrt() < 0.1 * b
        });
        if !near && wing.symmetric {
            out.push(Diagnostic::error(
                "wing-tip-uncovered",
                Some(AIRCRAFT_TOML.into()),
                format!(
                    "no structural [[gear]] point lies within {:.2} m of the {} wing tip at ({:.3}, {:.3}, {:.3}) m: a wing tip touching the ground would not be seen",
                    0.1 * b,
                    if side > 0.0 { "right" } else { "left" },
                    tip[0],
                    side * tip[1],
                    tip[2]
                ),
                Some(format!(
                    "add a [[gear]] of kind = \"structure\" at position_m = [{:.3}, {:.3}, {:.3}]",
                    tip[0],
                    side * tip[1],
                    tip[2]
                )),
            ));
        }
    }
    out
}

/// The distance in x-y from `p` to the quadrilateral `q` (0 inside it).
fn quad_distance(q: &[[f64; 2]; 4], p: [f64; 2]) -> f64 {
    let cross = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let signs: Vec<f64> = (0..4).map(|k| cross(q[k], q[(k + 1) % 4], p)).collect();
    if signs.iter().all(|s| *s >= 0.0) || signs.iter().all(|s| *s <= 0.0) {
        return 0.0;
    }
    let seg = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
        ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
    };
    (0..4).map(|k| seg(q[k], q[(k + 1) % 4])).fold(f64::MAX, f64::min)
}

/// The X-2C template's mass and length (`x2c new NAME`), and the wing they belong to.
const TEMPLATE_WEIGHT_LBF: f64 = 40.0;
const TEMPLATE_LENGTH_FT: f64 = 6.5;
const TEMPLATE_AREA_M2: f64 = 12.0 * crate::units::M2_PER_FT2;

/// A value still the X-2C template's where the geometry says otherwise: its 40 lbf on a wing
/// that is not its 12 ft^2, its 6.5 ft length for the radii of gyration on a geometry that is
/// not that long.
fn template_values(p: &Package, ac: &Aircraft) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let Some(m) = p.file.mass.as_ref().map(|m| m.get_ref()) else { return out };
    let s = ac.reference.area_m2;
    if let Some(w) = m.weight_lbf.as_ref().filter(|w| *w.get_ref() == TEMPLATE_WEIGHT_LBF) {
        if (s / TEMPLATE_AREA_M2 - 1.0).abs() > 0.25 {
            out.push(Diagnostic::error(
                "template-value",
                Some(at(p, Some(w.span()))),
                format!(
                    "[mass] weight_lbf = 40.0 is the X-2C template's, for its 12 ft^2 wing; this wing is {:.2} ft^2",
                    s / crate::units::M2_PER_FT2
                ),
                Some("give the aircraft's own weight (or mass_kg)".into()),
            ));
        }
    }
    let geometry_length = p.surfaces().ok().flatten().map(|sf| {
        let xs: Vec<f64> = sf.iter().flat_map(|x| x.chord_stations_m().into_iter().flatten()).map(|v| v[0]).collect();
        xs.iter().fold(f64::MIN, |a, b| a.max(*b)) - xs.iter().fold(f64::MAX, |a, b| a.min(*b))
    });
    if let (Some(g), Some(l)) = (m.gyration.as_ref(), geometry_length) {
        let g = g.get_ref();
        if let Some(v) = g.length_ft.as_ref().filter(|v| *v.get_ref() == TEMPLATE_LENGTH_FT) {
            let template = TEMPLATE_LENGTH_FT * M_PER_FT;
            // the surfaces span the wing's leading edge to the tail's trailing edge: the
            // aircraft is longer by its nose, not shorter
            if l > 1.25 * template || l < 0.4 * template {
                out.push(Diagnostic::error(
                    "template-value",
                    Some(at(p, Some(v.span()))),
                    format!(
                        "[mass.gyration] length_ft = 6.5 is the X-2C template's; this geometry runs {:.2} ft from the wing's leading edge to the tail's trailing edge",
                        l / M_PER_FT
                    ),
                    Some("give the aircraft's overall length (nose to tail), or its inertias in [mass.inertia]".into()),
                ));
            }
        }
    }
    out
}

/// The mass's key and span.
fn mass_key(p: &Package) -> (&'static str, Option<Range<usize>>) {
    match p.file.mass.as_ref().map(|m| m.get_ref()) {
        Some(m) if m.mass_kg.is_some() => ("mass_kg", m.mass_kg.as_ref().map(|v| v.span())),
        Some(m) => ("weight_lbf", m.weight_lbf.as_ref().map(|v| v.span())),
        None => ("mass_kg", None),
    }
}

/// The wing loading must be one an aircraft can have: from a free-flight model to beyond a
/// light aircraft ([`super::derive::WING_LOADING_RANGE_N_M2`]).
fn wing_loading(p: &Package, ac: &Aircraft) -> Option<Diagnostic> {
    let w = ac.mass.mass_kg() * G0_MPS2;
    let s = ac.reference.area_m2;
    let loading = w / s;
    let [lo, hi] = super::derive::WING_LOADING_RANGE_N_M2;
    if (lo..=hi).contains(&loading) {
        return None;
    }
    let (key, span) = mass_key(p);
    Some(Diagnostic::error(
        "wing-loading",
        Some(at(p, span)),
        format!(
            "[mass] {key}: {:.3} kg on {s:.3} m^2 of wing ({:.2} m span) is a wing loading of {loading:.0} N/m^2, outside {lo}..{hi} N/m^2 (a free-flight model to beyond a light aircraft)",
            ac.mass.mass_kg(),
            ac.reference.span_m
        ),
        Some(format!(
            "check the mass and its unit: {:.3} to {:.1} kg fit this wing",
            lo * s / G0_MPS2,
            hi * s / G0_MPS2
        )),
    ))
}

/// The start must trim: level flight at the package's initial speed and altitude. When it does
/// not, the finding gives the speeds where it does.
fn trim_at_the_start(p: &Package, ac: &Aircraft) -> Option<Diagnostic> {
    let cfg = SimConfig::default();
    let i = &ac.initial;
    let at_speed = |v: f64| {
        let t = TrimTarget {
            tas_mps: v,
            altitude_m: i.altitude_m,
            gamma_rad: 0.0,
            turn_rate_rps: 0.0,
            heading_rad: i.euler_rad.z,
        };
        trim(ac, &cfg, &t).is_ok()
    };
    if at_speed(i.tas_mps) {
        return None;
    }
    // the speeds that trim, from the stall speed up
    let (_, cl_max) = lift_peak(&ac.aero, true);
    let rho = crate::atmos::us76(i.altitude_m, crate::atmos::AltitudeKind::Geometric, 0.0).density_kg_m3;
    let vs = stall_speed_mps(ac.mass.mass_kg() * G0_MPS2, rho, ac.reference.area_m2, cl_max);
    let ok: Vec<f64> = (0..=60).map(|k| vs * (1.0 + 0.05 * f64::from(k))).filter(|v| at_speed(*v)).collect();
    let (key, span) = match p.file.initial.as_ref().map(|s| s.get_ref()) {
        Some(s) if s.tas0_mps.is_some() => ("tas0_mps", s.tas0_mps.as_ref().map(|v| v.span())),
        Some(s) => ("tas0_kts", s.tas0_kts.as_ref().map(|v| v.span())),
        None => ("tas0_kts", None),
    };
    let kt = |v: f64| format!("{:.1} kt ({:.2} m/s)", v / MPS_PER_KT, v);
    let range = match (ok.first(), ok.last()) {
        (Some(a), Some(b)) => format!("it trims level from {} to {}", kt(*a), kt(*b)),
        _ => format!("it trims level at no speed from V_s ({}) to 4 V_s", kt(vs)),
    };
    Some(Diagnostic::error(
        "no-trim",
        Some(at(p, span)),
        format!(
            "[initial] {key}: there is no level trim at the start's {} and {:.0} ft: {range}",
            kt(i.tas_mps),
            i.altitude_m / M_PER_FT
        ),
        Some(match ok.first() {
            Some(a) => format!("set [initial] {key} within that range (1.3 V_s is {})", kt(1.3 * vs.max(*a / 1.05))),
            None => "check the thrust, the drag and the elevator's range".into(),
        }),
    ))
}

/// A take-off needs a static thrust of a quarter of the weight at least (R/C practice: W/4 the
/// least, W/3 to W/2 better).
fn static_thrust(p: &Package, ac: &Aircraft) -> Option<Diagnostic> {
    let field = ac.initial.field_elevation_m;
    let rho = crate::atmos::us76(field, crate::atmos::AltitudeKind::Geometric, 0.0).density_kg_m3;
    let thrust = match &ac.propulsion {
        Propulsion::Propeller(pp) => {
            let w = pp.steady_speed_rad_s(1.0, rho, 0.0, 0.0);
            pp.propeller.at(rho, 0.0, w / (2.0 * std::f64::consts::PI)).thrust_n
        }
        Propulsion::Thrust { .. } => ac.propulsion.thrust_command_n(1.0, 0.0),
    };
    let weight = ac.mass.mass_kg() * G0_MPS2;
    let tw = thrust / weight;
    if tw >= 0.25 {
        return None;
    }
    let span = p.file.propulsion.as_ref().map(|s| s.span());
    Some(Diagnostic::error(
        "static-thrust",
        Some(at(p, span)),
        format!(
            "[propulsion]: the static thrust at full throttle is {thrust:.1} N, {tw:.2} of the weight ({weight:.1} N): a take-off from the gear needs a quarter of it at least (R/C practice: W/4 the least, W/3 to W/2 better)"
        ),
        Some(format!(
            "a static thrust of {:.1} N or more: a larger propeller, a faster motor, or more cells",
            0.25 * weight
        )),
    ))
}

/// A battery must last 2 minutes of level flight at the start's speed at least.
fn endurance(p: &Package, ac: &Aircraft) -> Option<Diagnostic> {
    let Propulsion::Propeller(pp) = &ac.propulsion else { return None };
    let Engine::Electric(e) = &pp.engine else { return None };
    let Supply::Battery(b) = &e.supply else { return None };
    let i = &ac.initial;
    let t = TrimTarget {
        tas_mps: i.tas_mps,
        altitude_m: i.altitude_m,
        gamma_rad: 0.0,
        turn_rate_rps: 0.0,
        heading_rad: 0.0,
    };
    let tp = trim(ac, &SimConfig::default(), &t).ok()?;
    let current = tp.power.current_a;
    if current <= 0.0 {
        return None;
    }
    let minutes = b.capacity_c * b.initial_soc / current / 60.0;
    if minutes >= 2.0 {
        return None;
    }
    let span = p.file.propulsion.as_ref().and_then(|s| s.get_ref().battery.as_ref()).map(|bt| {
        bt.get_ref().capacity_mah.as_ref().or(bt.get_ref().capacity_ah.as_ref()).map_or_else(|| bt.span(), |v| v.span())
    });
    Some(Diagnostic::error(
        "battery-endurance",
        Some(at(p, span)),
        format!(
            "[propulsion.battery]: the pack lasts {minutes:.1} min in level flight at the start's {:.1} kt ({current:.1} A): under the 2 minutes a flight needs",
            i.tas_mps / MPS_PER_KT
        ),
        Some(format!("a pack of {:.0} mAh or more", 2.0 * 60.0 * current / 3.6 / b.initial_soc.max(0.01))),
    ))
}

/// The package's start (its `[initial]` altitude and attitude, where a start from trim or from
/// the initial conditions begins) must have every contact point above the field: a point under
/// it starts the flight inside the ground or the gear.
fn start_above_the_field(p: &Package, ac: &Aircraft) -> Option<Diagnostic> {
    let i = &ac.initial;
    let height_m = i.altitude_m - i.field_elevation_m;
    let e = i.euler_rad;
    let body_to_ned = dcm_ned_to_body(&quat_from_euler(e.x, e.y, e.z)).transpose();
    // the lowest point: its height above the field, and its name
    let (low_m, name) = ac
        .ground
        .contacts
        .iter()
        .map(|c| (height_m - (body_to_ned * c.position_m).z, c.name.as_str()))
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    if low_m >= 0.0 {
        return None;
    }
    let (key, span) = match p.file.initial.as_ref().map(|s| s.get_ref()) {
        Some(s) if s.h0_m.is_some() => ("h0_m", s.h0_m.as_ref().map(|v| v.span())),
        Some(s) => ("h0_ft", s.h0_ft.as_ref().map(|v| v.span())),
        None => ("h0_ft", None),
    };
    let location = at(p, span);
    // the altitude that puts the lowest point on the field, in the unit of the key written
    let need_m = i.altitude_m - low_m;
    let need = if key == "h0_m" {
        format!("{:.2} m", (need_m * 100.0).ceil() / 100.0)
    } else {
        format!("{:.1} ft", (need_m / M_PER_FT).ceil())
    };
    Some(Diagnostic::error(
        "start-in-ground",
        Some(location),
        format!(
            "[initial] {key}: the start is {:.2} ft above the field (elevation {:.1} ft), which puts contact `{name}` {:.2} ft ({:.3} m) under it: a flight from trim or from the initial conditions would begin inside the ground",
            height_m / M_PER_FT,
            i.field_elevation_m / M_PER_FT,
            -low_m / M_PER_FT,
            -low_m,
        ),
        Some(format!(
            "raise [initial] {key} to at least {need} (the field's elevation plus the lowest point's depth below the c.g.), or start on the runway (a manoeuvre's `start = \"runway\"`)"
        )),
    ))
}
