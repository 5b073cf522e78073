//! The airframe of a new design, derived from its Tornado geometry and its mass by stated rules
//! (docs/derived-airframe.md): what `x2c new NAME --tornado DIR --mass-kg M` writes around the
//! aerodynamic tables. Pure: no I/O; the caller reads the Tornado set and writes the package.
//!
//! Every length is in body axes from the c.g. (Tornado's moment reference point): x forward,
//! y right, z down \[m\].

use crate::atmos::{AltitudeKind, us76};
use crate::drag::{build_up, geometry};
use crate::fmath;
use crate::sim::models::powerplant::CellCurve;
use crate::sim::models::stall::{stall_speed_mps, wing_cl_max};
use crate::units::{G0_MPS2, M_PER_FT, M2_PER_FT2, MPS_PER_KT, N_PER_LBF};
use std::fmt::Write;
use std::path::Path;
use tornado::Surface;
use vocab::{Coefficient, Variable};

/// How the gear is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GearLayout {
    /// A steerable nose wheel ahead of the c.g. and two mains behind it.
    #[default]
    Tricycle,
    /// Two mains ahead of the c.g. and a steerable tail wheel.
    Taildragger,
}

/// Where the propeller is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PropellerSide {
    /// At the nose, pulling.
    #[default]
    Tractor,
    /// Behind the wing, on a pod, the tail carried on twin booms (the X-2C's layout).
    Pusher,
}

/// What drives the aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Drive {
    /// A propeller on a brushless motor and a LiPo battery.
    #[default]
    Electric,
    /// A propeller on a piston engine's power map.
    Piston,
    /// The thesis's thrust block (thrust = throttle x maximum, with a lag).
    Thrust,
}

/// What the user gives.
#[derive(Debug, Clone, PartialEq)]
pub struct DeriveOptions {
    /// The all-up mass \[kg\].
    pub mass_kg: f64,
    /// The gear's layout.
    pub gear: GearLayout,
    /// The propeller's side.
    pub propeller: PropellerSide,
    /// The propulsion.
    pub drive: Drive,
    /// Static thrust over weight at full throttle.
    pub thrust_to_weight: f64,
    /// The wing section's maximum lift coefficient at the flight Reynolds number.
    pub section_cl_max: f64,
}

impl Default for DeriveOptions {
    fn default() -> Self {
        DeriveOptions {
            mass_kg: 0.0,
            gear: GearLayout::default(),
            propeller: PropellerSide::default(),
            drive: Drive::default(),
            thrust_to_weight: DEFAULT_THRUST_TO_WEIGHT,
            section_cl_max: DEFAULT_SECTION_CL_MAX,
        }
    }
}

/// The default static thrust-to-weight ratio.
pub const DEFAULT_THRUST_TO_WEIGHT: f64 = 0.7;
/// The default section maximum lift coefficient (a cambered section near Re 2e5).
pub const DEFAULT_SECTION_CL_MAX: f64 = 1.5;
/// The wing loadings a design may have \[N/m^2\]: below, lighter than any free-flight model;
/// above, heavier than any light aircraft (a Cessna 172 is near 680).
pub const WING_LOADING_RANGE_N_M2: [f64; 2] = [2.0, 2000.0];
/// The X-2C's static disc loading \[N/m^2\] (48 N from its 18 in propeller), used to size the
/// propeller's diameter.
pub const DISC_LOADING_N_M2: f64 = 290.0;
/// The largest propeller diameter over the span (the X-2C's 18 in on its 10 ft).
pub const MAX_DIAMETER_OVER_SPAN: f64 = 0.15;
/// The height of the start above the field \[m\].
pub const START_AGL_M: f64 = 100.0;
/// The start's speed over the 1-g stall speed.
pub const START_OVER_VS: f64 = 1.3;
/// The field (Honolulu's runway 08R, whose scenery ships with FlightGear).
const FIELD_ELEVATION_FT: f64 = 13.0;
const GPS0_DEG: [f64; 2] = [21.306803, -157.94585];
const RUNWAY_HEADING_DEG: f64 = 89.9988;

/// The stated rules of the gear (docs/derived-airframe.md, with their sources).
pub mod rules {
    /// Tricycle: the least tip-back angle, the c.g. ahead of the main wheels seen from them
    /// (Raymer, Aircraft Design, 6th ed., section 11.2: at least 15 deg, and more than the
    /// tail-down angle).
    pub const TIP_BACK_MIN_DEG: f64 = 15.0;
    /// The tail-down angle the gear allows before the tail strikes: at least this (Raymer
    /// 11.2: typically 10 to 15 deg), and 2 deg above the attitude at a 1.1 V_s lift-off.
    pub const TAIL_DOWN_MIN_DEG: f64 = 10.0;
    /// The margin over the lift-off attitude \[deg\].
    pub const TAIL_DOWN_MARGIN_DEG: f64 = 2.0;
    /// Tricycle: the nose wheel's share of the weight (Raymer 11.2: 8 to 15 %).
    pub const NOSE_LOAD_SHARE: f64 = 0.10;
    /// The lateral turnover angle the track is laid out for; the limit is 55 deg (Roskam,
    /// Airplane Design part IV; Raymer allows 63).
    pub const TURNOVER_DEG: f64 = 50.0;
    /// The turnover angle `x2c check` allows.
    pub const TURNOVER_MAX_DEG: f64 = 55.0;
    /// Taildragger: the tail-down (three-point) attitude (Raymer 11.2: 10 to 15 deg).
    pub const THREE_POINT_DEG: f64 = 12.0;
    /// Taildragger: the c.g. behind the main wheels in the three-point attitude, seen from
    /// them (Raymer 11.2: 16 to 25 deg).
    pub const CG_BEHIND_MAIN_DEG: f64 = 20.0;
    /// Propeller ground clearance over its diameter, tricycle and taildragger (level-flight
    /// attitude): x2c's own rule, the ratios of the 7 and 9 in of 14 CFR 23.925(a) (before
    /// amendment 23-64) to a 76 in propeller.
    pub const PROP_CLEARANCE_OVER_D: [f64; 2] = [0.09, 0.12];
    /// The least propeller clearance \[m\].
    pub const PROP_CLEARANCE_MIN_M: f64 = 0.01;
    /// The least clearance of the fuselage's underside \[m\].
    pub const BODY_CLEARANCE_M: f64 = 0.02;
    /// The design sink rate: V = 4.4 (W/S)^(1/4) ft/s with W/S in lbf/ft^2 (14 CFR 23.473(d)),
    /// without the full-size bounds of 7 to 10 ft/s.
    pub const SINK_COEFFICIENT: f64 = 4.4;
    /// The gear load factor at the design sink rate (Raymer 11.4: about 3 for light aircraft).
    pub const GEAR_LOAD_FACTOR: f64 = 3.0;
    /// The shock absorber's efficiency (Raymer table 11.5: 0.5 for a solid spring leg).
    pub const SPRING_EFFICIENCY: f64 = 0.5;
    /// The damping ratio of each wheel on its spring: x2c's choice, as the template's (no
    /// aircraft source gives one).
    pub const DAMPING_RATIO: f64 = 0.3;
    /// A touchdown faster than this multiple of the design sink rate is a crash.
    pub const CRASH_SINK_OVER_DESIGN: f64 = 1.5;
    /// The wheel's diameter over the c.g.'s height above the ground, within 3 to 20 cm.
    pub const WHEEL_OVER_HEIGHT: f64 = 0.25;
}

/// Why a design cannot be derived.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeriveError {
    /// The mass is not a positive finite number.
    #[error("the mass {0} kg is not positive: give the all-up mass (--mass-kg or --weight-lbf)")]
    Mass(f64),
    /// The mass does not fit the wing.
    #[error(
        "a mass of {mass_kg} kg on {area_m2:.3} m^2 of wing ({span_m:.2} m span) is a wing loading of {loading:.0} N/m^2, outside {lo}..{hi} N/m^2 (a free-flight model to a light aircraft): check the mass and its unit"
    )]
    Implausible {
        /// The mass \[kg\].
        mass_kg: f64,
        /// The wing area \[m^2\].
        area_m2: f64,
        /// The span \[m\].
        span_m: f64,
        /// W/S \[N/m^2\].
        loading: f64,
        /// The range's ends.
        lo: f64,
        /// See `lo`.
        hi: f64,
    },
    /// The Tornado set has no geometry.
    #[error(
        "the Tornado set has no usable geometry (`geo` in its alpha file): x2c new --tornado derives the airframe from it; import the tables with x2c import instead and write the airframe by hand"
    )]
    NoGeometry,
    /// The geometry has no lifting surface aft of the wing.
    #[error(
        "the Tornado geometry has no tail (no surface aft of the wing): the gear and the fuselage are laid out to reach one"
    )]
    NoTail,
    /// The alpha sweep gives no lift curve.
    #[error("the alpha sweep has no CL column")]
    NoLift,
    /// The trim lift coefficient is beyond the alpha sweep.
    #[error("CL {cl:.3} at {v_mps:.2} m/s is beyond the alpha sweep's CL (up to {top:.3}): extend the sweep")]
    Beyond {
        /// The CL looked for.
        cl: f64,
        /// At this speed.
        v_mps: f64,
        /// The sweep's largest CL.
        top: f64,
    },
    /// A user value out of its range.
    #[error("{0}")]
    Option(String),
}

/// One wheel of the derived gear.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Its name (`nose`, `tail`, `left_main`, `right_main`).
    pub name: &'static str,
    /// Its contact point, the strut extended.
    pub position_m: [f64; 3],
    /// Its share of the weight at rest \[N\].
    pub load_n: f64,
    /// Its spring \[N/m\].
    pub spring_n_per_m: f64,
    /// Its damper \[N s/m\].
    pub damping_n_s_per_m: f64,
    /// Steered by the rudder.
    pub steers: bool,
    /// Its brake (`left`, `right`), if any.
    pub brake: Option<&'static str>,
}

/// The derived gear and the angles it makes.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// The layout.
    pub layout: GearLayout,
    /// The wheels: nose (or tail) first, then left and right mains.
    pub wheels: Vec<Wheel>,
    /// The c.g.'s height above the ground at rest, in the level attitude for a tricycle \[m\].
    pub cg_height_m: f64,
    /// The main wheels' distance from the c.g. along x (aft positive for a tricycle, forward
    /// for a taildragger) \[m\].
    pub main_x_m: f64,
    /// Half the main wheels' track \[m\].
    pub half_track_m: f64,
    /// Tricycle: the tip-back angle; taildragger: the c.g.'s angle behind the mains in the
    /// three-point attitude \[deg\].
    pub cg_angle_deg: f64,
    /// The tail-down angle (tricycle) or three-point attitude (taildragger) \[deg\].
    pub tail_down_deg: f64,
    /// The nose (or tail) wheel's share of the weight.
    pub third_wheel_share: f64,
    /// The lateral turnover angle \[deg\].
    pub turnover_deg: f64,
    /// Each wheel's static deflection \[m\].
    pub static_deflection_m: f64,
    /// The design sink rate \[m/s\].
    pub sink_mps: f64,
    /// The wheels' diameter \[m\].
    pub wheel_diameter_m: f64,
}

/// The derived propulsion.
#[derive(Debug, Clone, PartialEq)]
pub enum Propulsion {
    /// A propeller on a motor and battery.
    Electric {
        /// The propeller.
        prop: Prop,
        /// Motor constant \[rpm/V\].
        kv_rpm_per_v: f64,
        /// Motor resistance \[ohm\].
        motor_ohm: f64,
        /// No-load current \[A\].
        no_load_a: f64,
        /// LiPo cells in series.
        cells: u32,
        /// Capacity \[mAh\].
        capacity_mah: f64,
        /// Pack resistance \[ohm\].
        battery_ohm: f64,
        /// The current at full throttle, static \[A\].
        static_current_a: f64,
        /// The cruise speed the pack is sized for \[m/s\].
        cruise_mps: f64,
        /// The electrical power in cruise \[W\].
        cruise_power_w: f64,
    },
    /// A propeller on a piston engine: the template's power map scaled.
    Piston {
        /// The propeller.
        prop: Prop,
        /// The map's speeds \[rpm\].
        rpm: Vec<f64>,
        /// Its power, a row per speed, a column per throttle 0, 0.25 .. 1 \[W\].
        power_w: Vec<Vec<f64>>,
    },
    /// The thesis's thrust block.
    Thrust {
        /// Full-throttle thrust \[N\].
        max_thrust_n: f64,
    },
}

/// The derived propeller.
#[derive(Debug, Clone, PartialEq)]
pub struct Prop {
    /// Its diameter \[m\].
    pub diameter_m: f64,
    /// Its hub.
    pub hub_m: [f64; 3],
    /// The static shaft speed at full throttle \[rpm\].
    pub static_rpm: f64,
    /// The static thrust at full throttle \[N\].
    pub static_thrust_n: f64,
    /// The shaft power there \[W\].
    pub static_power_w: f64,
    /// Its polar inertia \[kg m^2\].
    pub inertia_kg_m2: f64,
    /// The disc to the tail surfaces \[m\].
    pub tail_distance_m: f64,
    /// The elevator's share inside the slipstream.
    pub elevator_fraction: f64,
    /// The rudder's share inside the slipstream.
    pub rudder_fraction: f64,
}

/// A body of revolution along x.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Its nose, on its axis.
    pub nose_m: [f64; 3],
    /// Its length \[m\].
    pub length_m: f64,
    /// Its largest diameter \[m\].
    pub diameter_m: f64,
}

/// Everything derived.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The package's name.
    pub name: String,
    /// The options it was derived with.
    pub options: DeriveOptions,
    /// Tornado's reference values (area \[m^2\], span \[m\], chord \[m\]).
    pub reference: [f64; 3],
    /// The weight \[N\].
    pub weight_n: f64,
    /// W/S \[N/m^2\].
    pub wing_loading_n_m2: f64,
    /// The wing's quarter-chord sweep, span-weighted \[rad\].
    pub wing_sweep_rad: f64,
    /// The wing's CL_max (0.9 section cl_max cos sweep).
    pub cl_max: f64,
    /// The air density at the field \[kg/m^3\].
    pub field_density_kg_m3: f64,
    /// The 1-g stall speed at the field \[m/s\].
    pub stall_speed_mps: f64,
    /// The start's speed \[m/s\].
    pub start_tas_mps: f64,
    /// The start's angle of attack (on the alpha sweep's CL) \[rad\].
    pub start_alpha_rad: f64,
    /// The attitude at a 1.1 V_s lift-off \[rad\].
    pub liftoff_alpha_rad: f64,
    /// The fuselage (a pod ending at the propeller for a pusher).
    pub fuselage: Body,
    /// Twin booms carrying the tail (a pusher), at +-y of `boom_y_m`.
    pub booms: Option<(Body, f64)>,
    /// The structural contact points, by name.
    pub structure: Vec<(String, [f64; 3])>,
    /// The gear.
    pub gear: Gear,
    /// Roskam's radii of gyration (roll, pitch, yaw) and the overall length \[m\] they use.
    pub gyration: ([f64; 3], f64),
    /// Which class of Roskam's radii were taken.
    pub gyration_class: &'static str,
    /// Ixx, Iyy, Izz from them \[kg m^2\].
    pub inertia_kg_m2: [f64; 3],
    /// The propulsion.
    pub propulsion: Propulsion,
    /// The text of geometry.toml (for `x2c cd0` and the 3-D model).
    pub geometry_toml: String,
    /// CD0 by the DATCOM build-up of that geometry.
    pub cd0: f64,
    /// Its breakdown (component, CD0).
    pub cd0_breakdown: Vec<(String, f64)>,
}

/// The propeller table the propulsion is scaled from: APC's 18x8E, the X-2C's (J, CT, CP).
pub const PROPELLER_TABLE: &str = "tables/propeller.csv";

/// What the lift curve of the alpha sweep says.
struct LiftCurve {
    alpha: Vec<f64>,
    cl: Vec<f64>,
}

impl LiftCurve {
    fn of(groups: &[tornado::TableGroup]) -> Result<LiftCurve, DeriveError> {
        let g = groups.iter().find(|g| g.variable == Variable::Alpha).ok_or(DeriveError::NoLift)?;
        let (_, cl) = g.columns.iter().find(|(c, _)| *c == Coefficient::CL).ok_or(DeriveError::NoLift)?;
        Ok(LiftCurve { alpha: g.breakpoints.clone(), cl: cl.clone() })
    }

    /// The angle of attack where CL reaches `target`, on the rising part of the sweep
    /// (linear between its points; past its top the end slope is continued, as the tables are).
    fn alpha_at(&self, target: f64) -> Option<f64> {
        for k in 1..self.alpha.len() {
            let (c0, c1) = (self.cl[k - 1], self.cl[k]);
            if c1 > c0 && target >= c0 && target <= c1 {
                return Some(self.alpha[k - 1] + (target - c0) / (c1 - c0) * (self.alpha[k] - self.alpha[k - 1]));
            }
        }
        let n = self.alpha.len();
        if n >= 2 && target > self.cl[n - 1] && self.cl[n - 1] > self.cl[n - 2] {
            let slope = (self.cl[n - 1] - self.cl[n - 2]) / (self.alpha[n - 1] - self.alpha[n - 2]);
            return Some(self.alpha[n - 1] + (target - self.cl[n - 1]) / slope);
        }
        None
    }
}

/// A surface's planform: its chord stations and what it is.
struct Planform {
    stations: Vec<[[f64; 3]; 2]>,
    symmetric: bool,
    vertical: bool,
    area_m2: f64,
    span_m: f64,
    mac_m: f64,
    sweep_rad: f64,
    thickness: f64,
}

fn thickness_of(airfoil: &str) -> f64 {
    // NACA four digits (the last two), the NASA NLF(1)-0416 (`nlf416`), else a plate
    let digits: String = airfoil.chars().filter(char::is_ascii_digit).collect();
    if digits.len() >= 3 {
        if let Ok(t) = digits[digits.len() - 2..].parse::<f64>() {
            if (4.0..=25.0).contains(&t) {
                return t / 100.0;
            }
        }
    }
    0.08
}

impl Planform {
    fn of(s: &Surface) -> Planform {
        let stations = s.chord_stations_m();
        let (mut area, mut span, mut mac_num, mut sweep_num) = (0.0, 0.0, 0.0, 0.0);
        let mut c = s.root_chord_m;
        for p in &s.partitions {
            let ct = c * p.taper;
            let a = 0.5 * (c + ct) * p.span_m;
            area += a;
            span += p.span_m;
            // the mean aerodynamic chord of a trapezoid, area-weighted
            let lam = p.taper;
            mac_num += a * (2.0 / 3.0) * c * (1.0 + lam + lam * lam) / (1.0 + lam);
            sweep_num += p.span_m * p.sweep_rad;
            c = ct;
        }
        let vertical = s.partitions.iter().any(|p| p.dihedral_rad.abs() > 45f64.to_radians());
        let mirror = if s.symmetric { 2.0 } else { 1.0 };
        let airfoil = s.partitions.first().map_or("0", |p| p.airfoil[0].as_str());
        Planform {
            stations,
            symmetric: s.symmetric,
            vertical,
            area_m2: mirror * area,
            span_m: mirror * span,
            mac_m: if area > 0.0 { mac_num / area } else { s.root_chord_m },
            sweep_rad: if span > 0.0 { sweep_num / span } else { 0.0 },
            thickness: thickness_of(airfoil),
        }
    }
    fn root(&self) -> [[f64; 3]; 2] {
        self.stations[0]
    }
    fn tip(&self) -> [[f64; 3]; 2] {
        self.stations[self.stations.len() - 1]
    }
    /// The tip chord's middle.
    fn tip_mid(&self) -> [f64; 3] {
        let [le, te] = self.tip();
        [0.5 * (le[0] + te[0]), 0.5 * (le[1] + te[1]), 0.5 * (le[2] + te[2])]
    }
}

fn mirror(p: [f64; 3]) -> [f64; 3] {
    [p[0], -p[1], p[2]]
}

/// The standard air at `elevation_m`.
fn density_at(elevation_m: f64) -> f64 {
    us76(elevation_m, AltitudeKind::Geometric, 0.0).density_kg_m3
}

/// The propeller table's static point (CT, CP at J = 0).
fn static_coefficients(table: &str) -> (f64, f64) {
    let row = table.lines().nth(1).unwrap_or("0,0.0836,0.025");
    let v: Vec<f64> = row.split(',').filter_map(|x| x.trim().parse().ok()).collect();
    (v.get(1).copied().unwrap_or(0.0836), v.get(2).copied().unwrap_or(0.025))
}

/// Derives the design `name` from the Tornado `draft` and `opts`; `propeller_table` is the
/// text of the J,CT,CP table the propeller is scaled from.
pub fn derive(
    name: &str,
    draft: &tornado::Draft,
    opts: &DeriveOptions,
    propeller_table: &str,
) -> Result<Design, DeriveError> {
    let m = opts.mass_kg;
    if !(m.is_finite() && m > 0.0) {
        return Err(DeriveError::Mass(m));
    }
    if !(opts.thrust_to_weight.is_finite() && (0.05..=5.0).contains(&opts.thrust_to_weight)) {
        return Err(DeriveError::Option(format!(
            "--thrust-to-weight {}: give a static thrust over weight in 0.05..5",
            opts.thrust_to_weight
        )));
    }
    if !(opts.section_cl_max.is_finite() && (0.3..=3.0).contains(&opts.section_cl_max)) {
        return Err(DeriveError::Option(format!(
            "--section-cl-max {}: give the airfoil's maximum lift coefficient, in 0.3..3",
            opts.section_cl_max
        )));
    }
    let r = &draft.reference;
    let (s_ref, b_ref, c_ref) = (r.area_m2, r.span_m, r.chord_m);
    let weight = m * G0_MPS2;
    let loading = weight / s_ref;
    let [lo, hi] = WING_LOADING_RANGE_N_M2;
    if !(lo..=hi).contains(&loading) {
        return Err(DeriveError::Implausible { mass_kg: m, area_m2: s_ref, span_m: b_ref, loading, lo, hi });
    }
    if draft.surfaces.is_empty() {
        return Err(DeriveError::NoGeometry);
    }
    let wing = Planform::of(&draft.surfaces[0]);
    let tails: Vec<Planform> = draft.surfaces[1..].iter().map(Planform::of).collect();
    let wing_root = wing.root();
    let wing_te_x = wing_root[1][0];
    let aft: Vec<&Planform> = tails.iter().filter(|t| t.root()[0][0] < wing_te_x).collect();
    if aft.is_empty() {
        return Err(DeriveError::NoTail);
    }
    let lift = LiftCurve::of(&draft.groups)?;

    // the wing's lift, the stall and the start
    let cl_max = wing_cl_max(opts.section_cl_max, wing.sweep_rad);
    let field_m = FIELD_ELEVATION_FT * M_PER_FT;
    let rho = density_at(field_m);
    let vs = stall_speed_mps(weight, rho, s_ref, cl_max);
    let v0 = START_OVER_VS * vs;
    let cl0 = cl_max / (START_OVER_VS * START_OVER_VS);
    let top = lift.cl.iter().copied().fold(f64::MIN, f64::max);
    let start_alpha = lift.alpha_at(cl0).ok_or(DeriveError::Beyond { cl: cl0, v_mps: v0, top })?;
    let liftoff_alpha = lift.alpha_at(cl_max / 1.21).unwrap_or(start_alpha);

    // the tail's aft end: the aft-most root trailing edge of the tail surfaces
    let tail_end = aft.iter().map(|t| t.root()[1]).fold([f64::MAX, 0.0, 0.0], |a, p| if p[0] < a[0] { p } else { a });

    // the propeller's size: the X-2C's static disc loading
    let static_thrust = opts.thrust_to_weight * weight;
    let has_prop = opts.drive != Drive::Thrust;
    let diameter =
        (4.0 * static_thrust / (DISC_LOADING_N_M2 * std::f64::consts::PI)).sqrt().min(MAX_DIAMETER_OVER_SPAN * b_ref);

    // the fuselage: from the nose to the tail (tractor), or a pod to the propeller and booms
    let root_chord = wing_root[0][0] - wing_root[1][0];
    let fus_d = (0.08 * (wing_root[0][0] - tail_end[0] + root_chord)).max(0.04);
    // the fuselage's axis, and the thrust line, at the c.g.'s height: the thrust then makes no
    // pitching moment (the wing stays where Tornado put it)
    let axis_z = 0.0;
    // the nose: a root chord ahead of the wing's leading edge, or further to carry the nose
    // wheel (found with the gear below)
    let hub_gap = 0.05 * diameter;

    // the gear: solve the c.g. height from each rule, then place the wheels
    let rotate_deg = (liftoff_alpha.to_degrees() + rules::TAIL_DOWN_MARGIN_DEG).max(rules::TAIL_DOWN_MIN_DEG);
    let tan_td = fmath::tan(rotate_deg.to_radians());
    let mut tail_pts: Vec<[f64; 3]> =
        aft.iter().map(|t| t.root()[1]).chain(std::iter::once([tail_end[0], 0.0, axis_z])).collect();
    // the structural tail point: the aft-most station at the lowest of them
    let tail_low = [tail_end[0], 0.0, tail_pts.iter().map(|p| p[2]).fold(f64::MIN, f64::max)];
    tail_pts.push(tail_low);
    let clearance = |layout: GearLayout| {
        let k = match layout {
            GearLayout::Tricycle => rules::PROP_CLEARANCE_OVER_D[0],
            GearLayout::Taildragger => rules::PROP_CLEARANCE_OVER_D[1],
        };
        (k * diameter).max(rules::PROP_CLEARANCE_MIN_M)
    };
    let body_bottom = axis_z + 0.5 * fus_d + rules::BODY_CLEARANCE_M;
    let prop_hub_z = axis_z;
    let prop_need = if has_prop { prop_hub_z + 0.5 * diameter + clearance(opts.gear) } else { f64::MIN };
    let sink = {
        let ws_lbf_ft2 = loading / N_PER_LBF * M2_PER_FT2;
        (rules::SINK_COEFFICIENT * fmath::powf(ws_lbf_ft2, 0.25) * M_PER_FT).max(0.5)
    };
    let n = rules::GEAR_LOAD_FACTOR;
    let deflection = sink * sink / (2.0 * G0_MPS2 * rules::SPRING_EFFICIENCY * n * n);
    let (h, main_x, third_x, cg_angle, tail_down) = match opts.gear {
        GearLayout::Tricycle => {
            let tb = fmath::tan(rules::TIP_BACK_MIN_DEG.max(rotate_deg + 1.0).to_radians());
            // tail strike: (h - z) / (x_m - x) >= tan_td with x_m = -h tb, for each point
            // a pusher's disc behind the mains comes down as the nose rotates up: it clears too
            let disc = (has_prop && opts.propeller == PropellerSide::Pusher)
                .then(|| [wing_te_x - 0.02 - hub_gap, 0.0, axis_z + 0.5 * diameter + clearance(opts.gear)]);
            let strike = tail_pts
                .iter()
                .chain(disc.iter())
                .map(|p| (p[2] + tan_td * p[0].abs()) / (1.0 + tan_td * tb))
                .fold(f64::MIN, f64::max);
            let h = strike.max(prop_need).max(body_bottom);
            let main_x = -h * tb;
            let a_m = -main_x;
            let a_n = a_m * (1.0 - rules::NOSE_LOAD_SHARE) / rules::NOSE_LOAD_SHARE;
            (h, main_x, a_n, fmath::atan(tb).to_degrees(), rotate_deg)
        }
        GearLayout::Taildragger => {
            let td = rules::THREE_POINT_DEG.max(rotate_deg).to_radians();
            let lean = fmath::tan((rules::CG_BEHIND_MAIN_DEG - td.to_degrees()).max(2.0).to_radians());
            // the tail wheel under the tail's end: (h - z_t) / (x_m - x_t) = tan(td), x_m = h lean
            let z_t = tail_pts.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
            let three_point = (z_t + fmath::tan(td) * tail_end[0].abs()) / (1.0 - fmath::tan(td) * lean);
            let h = three_point.max(prop_need).max(body_bottom);
            (h, h * lean, tail_end[0], rules::CG_BEHIND_MAIN_DEG, td.to_degrees())
        }
    };
    let nose_x = (wing_root[0][0] + root_chord).max(if opts.gear == GearLayout::Tricycle {
        third_x + 0.5 * fus_d
    } else {
        f64::MIN
    });
    // the third wheel where the rule puts it (the tail wheel at the tail's end)
    let (third_x, third_z) = match opts.gear {
        GearLayout::Tricycle => (third_x, h),
        GearLayout::Taildragger => (third_x, h - fmath::tan(tail_down.to_radians()) * (main_x - third_x)),
    };
    let a_main = main_x.abs();
    let a_third = third_x.abs();
    let share = a_main / (a_main + a_third);
    // the track for the turnover angle: the c.g.'s distance d to the line third wheel - main
    let d = h / fmath::tan(rules::TURNOVER_DEG.to_radians());
    let lw = a_main + a_third;
    let half_track = if a_third > d { d * lw / (a_third * a_third - d * d).sqrt() } else { 0.5 * b_ref };
    let half_track = half_track.min(0.45 * b_ref);
    let dist = a_third * half_track / (lw * lw + half_track * half_track).sqrt();
    let turnover = fmath::atan(h / dist).to_degrees();

    let wheel = |name: &'static str, x: f64, y: f64, z: f64, load: f64, steers: bool, brake: Option<&'static str>| {
        let k = load / deflection;
        let mass = load / G0_MPS2;
        Wheel {
            name,
            position_m: [x, y, z + deflection],
            load_n: load,
            spring_n_per_m: k,
            damping_n_s_per_m: 2.0 * rules::DAMPING_RATIO * (k * mass).sqrt(),
            steers,
            brake,
        }
    };
    let main_load = 0.5 * (1.0 - share) * weight;
    let third_name = if opts.gear == GearLayout::Tricycle { "nose" } else { "tail" };
    let wheels = vec![
        wheel(third_name, third_x, 0.0, third_z, share * weight, true, None),
        wheel("left_main", main_x, -half_track, h, main_load, false, Some("left")),
        wheel("right_main", main_x, half_track, h, main_load, false, Some("right")),
    ];
    let gear = Gear {
        layout: opts.gear,
        wheels,
        cg_height_m: h,
        main_x_m: main_x,
        half_track_m: half_track,
        cg_angle_deg: cg_angle,
        tail_down_deg: tail_down,
        third_wheel_share: share,
        turnover_deg: turnover,
        static_deflection_m: deflection,
        sink_mps: sink,
        wheel_diameter_m: (rules::WHEEL_OVER_HEIGHT * h).clamp(0.03, 0.2),
    };

    // the bodies and the propeller's place
    let (fuselage, booms, hub) = match opts.propeller {
        PropellerSide::Tractor => {
            let length = nose_x - tail_end[0];
            (
                Body { nose_m: [nose_x, 0.0, axis_z], length_m: length, diameter_m: fus_d },
                None,
                [nose_x + hub_gap, 0.0, axis_z],
            )
        }
        PropellerSide::Pusher => {
            let pod_end = wing_te_x - 0.02;
            let hub = [pod_end - hub_gap, 0.0, axis_z];
            let boom_d = (0.25 * fus_d).max(0.015);
            // under twin fins when there are two, else clear of the disc
            let fins: Vec<f64> =
                aft.iter().filter(|t| t.vertical && !t.symmetric).map(|t| t.root()[0][1].abs()).collect();
            let boom_y = match fins.as_slice() {
                [a, b] if (a - b).abs() < 1e-6 && *a > 0.5 * diameter => *a,
                _ => 0.5 * diameter + 1.5 * boom_d,
            };
            let boom_nose = wing_root[0][0] - 0.25 * (wing_root[1][0] - wing_root[0][0]).abs();
            let boom_z = wing_root[0][2] + 0.5 * boom_d;
            (
                Body { nose_m: [nose_x, 0.0, axis_z], length_m: nose_x - pod_end, diameter_m: fus_d },
                Some((
                    Body { nose_m: [boom_nose, boom_y, boom_z], length_m: boom_nose - tail_end[0], diameter_m: boom_d },
                    boom_y,
                )),
                hub,
            )
        }
    };

    // structural points: the wing tips, the tail tips, the tail's end, the nose, the disc
    let mut points: Vec<(&'static str, [f64; 3])> = Vec::new();
    let wt = wing.tip_mid();
    points.push(("left_wing_tip", mirror(wt)));
    points.push(("right_wing_tip", wt));
    for t in &aft {
        let tip = t.tip_mid();
        let (left, right, single) = if t.vertical {
            ("left_fin_tip", "right_fin_tip", "fin_tip")
        } else {
            ("left_tail_tip", "right_tail_tip", "tail_tip")
        };
        if t.symmetric {
            points.push((left, mirror(tip)));
            points.push((right, tip));
        } else if tip[1] > 1e-6 {
            points.push((right, tip));
        } else if tip[1] < -1e-6 {
            points.push((left, tip));
        } else {
            points.push((single, tip));
        }
    }
    points.push(("tail_end", tail_low));
    points.push(("fuselage_nose", [fuselage.nose_m[0], 0.0, axis_z + 0.25 * fus_d]));
    points.push(("fuselage_bottom", [0.0, 0.0, axis_z + 0.5 * fus_d]));
    if has_prop {
        points.push(("propeller", [hub[0], 0.0, hub[2] + 0.5 * diameter]));
    }
    // a name used before gets a number
    let mut structure: Vec<(String, [f64; 3])> = Vec::new();
    for (name, p) in points {
        let seen = structure.iter().filter(|(n, _)| n == name || n.starts_with(&format!("{name}_"))).count();
        let name = if seen == 0 { name.to_string() } else { format!("{name}_{}", seen + 1) };
        structure.push((name, p));
    }

    // inertias: Roskam's nondimensional radii (via JSBSim's Aeromatic: its glider class and
    // its single-engine light aircraft), by aspect ratio
    let aspect = b_ref * b_ref / s_ref;
    let (radii, class) = if aspect >= 10.0 {
        ([0.34, 0.33, 0.47], "a sailplane (aspect ratio 10 or more)")
    } else {
        ([0.27, 0.36, 0.42], "a single-engine light aircraft")
    };
    let x_front = if has_prop && opts.propeller == PropellerSide::Tractor { hub[0] } else { fuselage.nose_m[0] };
    let length = x_front - tail_end[0].min(tail_pts.iter().map(|p| p[0]).fold(f64::MAX, f64::min));
    let inertia = [
        m * (radii[0] * b_ref / 2.0).powi(2),
        m * (radii[1] * length / 2.0).powi(2),
        m * (radii[2] * (b_ref + length) / 4.0).powi(2),
    ];

    // geometry.toml and CD0
    let geometry_toml = geometry_text(name, s_ref, &wing, &aft, &fuselage, booms.as_ref(), opts.section_cl_max, v0);
    let g = geometry::parse(Path::new("geometry.toml"), &geometry_toml)
        .map_err(|e| DeriveError::Option(format!("the derived geometry.toml does not read back: {e}")))?;
    let breakdown = build_up(&g);

    // the propulsion
    let (ct0, cp0) = static_coefficients(propeller_table);
    let htail = aft.iter().find(|t| !t.vertical);
    let fin = aft.iter().find(|t| t.vertical);
    let prop = |hub: [f64; 3]| {
        let n_rps = (static_thrust / (ct0 * rho * diameter.powi(4))).sqrt();
        let power = cp0 * rho * n_rps.powi(3) * diameter.powi(5);
        let tail_le = htail.map_or(tail_end[0], |t| t.root()[0][0]);
        // the slipstream far behind the disc has contracted to D / sqrt(2) (momentum theory)
        let stream = diameter / std::f64::consts::SQRT_2;
        let elevator_fraction = htail.map_or(0.0, |t| (stream / t.span_m).min(1.0));
        let rudder_fraction = match (opts.propeller, fin) {
            (PropellerSide::Tractor, Some(f)) => (0.5 * stream / f.span_m).min(1.0),
            _ => 0.0,
        };
        Prop {
            diameter_m: diameter,
            hub_m: hub,
            static_rpm: n_rps * 60.0,
            static_thrust_n: static_thrust,
            static_power_w: power,
            inertia_kg_m2: 0.001269 * (diameter / 0.4572).powi(5),
            tail_distance_m: (hub[0] - tail_le).abs(),
            elevator_fraction,
            rudder_fraction,
        }
    };
    let propulsion = match opts.drive {
        Drive::Thrust => Propulsion::Thrust { max_thrust_n: static_thrust },
        Drive::Electric => {
            let p = prop(hub);
            let w = p.static_rpm * std::f64::consts::PI / 30.0;
            let q = p.static_power_w / w;
            let cell_full = CellCurve::lipo().volts(1.0);
            // cells for a static current near 25 A, 2 to 12
            let cells = ((p.static_power_w / (0.85 * cell_full * 25.0)).ceil() as u32).clamp(2, 12);
            let v = f64::from(cells) * cell_full;
            // 85 % of the voltage is back-EMF at the static point; the rest is lost in the
            // resistances (70 % in the motor, 30 % in the pack)
            let kv = p.static_rpm / (0.85 * v);
            let kt = 60.0 / (2.0 * std::f64::consts::PI * kv);
            let load_a = q / kt;
            let i0 = 0.04 * load_a;
            let current = load_a + i0;
            let r_total = 0.15 * v / current;
            // the pack for 10 minutes of cruise at 1.6 V_s and a minute of full power, 80 % usable
            let vc = 1.6 * vs;
            let cl = weight / (0.5 * rho * vc * vc * s_ref);
            let cd = breakdown.total + cl * cl / (std::f64::consts::PI * 0.8 * aspect);
            let cruise_w = 0.5 * rho * vc.powi(3) * s_ref * cd / (0.6 * 0.8);
            let energy_wh = cruise_w * 10.0 / 60.0 + v * current / 60.0;
            let nominal_v = f64::from(cells) * 3.7;
            let capacity_mah = (energy_wh / nominal_v / 0.8 * 1000.0 / 50.0).ceil() * 50.0;
            Propulsion::Electric {
                prop: p,
                kv_rpm_per_v: kv,
                motor_ohm: 0.7 * r_total,
                no_load_a: i0,
                cells,
                capacity_mah,
                battery_ohm: 0.3 * r_total,
                static_current_a: current,
                cruise_mps: vc,
                cruise_power_w: cruise_w,
            }
        }
        Drive::Piston => {
            let p = prop(hub);
            // the template's two-stroke map (peak 848 W at 8000 rpm) with its speeds scaled so
            // the static point falls at 7000 of them, and its power so that it gives the
            // propeller's static power there
            let k_rpm = p.static_rpm / 7000.0;
            let k_w = p.static_power_w / TEMPLATE_PISTON_W[6][4];
            Propulsion::Piston {
                prop: p,
                rpm: (1..=10).map(|k| f64::from(k) * 1000.0 * k_rpm).collect(),
                power_w: TEMPLATE_PISTON_W.iter().map(|row| row.iter().map(|w| w * k_w).collect()).collect(),
            }
        }
    };

    Ok(Design {
        name: name.to_string(),
        options: opts.clone(),
        reference: [s_ref, b_ref, c_ref],
        weight_n: weight,
        wing_loading_n_m2: loading,
        wing_sweep_rad: wing.sweep_rad,
        cl_max,
        field_density_kg_m3: rho,
        stall_speed_mps: vs,
        start_tas_mps: v0,
        start_alpha_rad: start_alpha,
        liftoff_alpha_rad: liftoff_alpha,
        fuselage,
        booms,
        structure,
        gear,
        gyration: (radii, length),
        gyration_class: class,
        inertia_kg_m2: inertia,
        propulsion,
        geometry_toml,
        cd0: breakdown.total,
        cd0_breakdown: breakdown.lines.iter().map(|l| (l.name.clone(), l.cd0)).collect(),
    })
}

/// The piston template's sea-level shaft power \[W\]: a row per 1000 rpm from 1000 to 10000, a
/// column per throttle 0, 0.25, 0.5, 0.75, 1 (aircraft/x2c/SOURCE.md).
const TEMPLATE_PISTON_W: [[f64; 5]; 10] = [
    [7.1, 34.7, 62.3, 90.0, 117.6],
    [15.1, 74.3, 133.4, 192.6, 251.8],
    [23.6, 115.8, 208.0, 300.3, 392.5],
    [31.8, 156.3, 280.9, 405.4, 530.0],
    [39.3, 193.0, 346.7, 500.5, 654.2],
    [45.3, 222.8, 400.3, 577.8, 755.2],
    [49.4, 242.8, 436.3, 629.7, 823.2],
    [50.9, 250.2, 449.4, 648.7, 848.0],
    [49.2, 241.9, 434.5, 627.2, 819.8],
    [43.7, 215.0, 386.2, 557.5, 728.8],
];

/// `x` to 5 significant digits, for the files.
fn sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    let e = (fmath::ln(x.abs()) / std::f64::consts::LN_10).floor() as i32;
    let k = 10f64.powi(4 - e);
    (x * k).round() / k
}

fn triple(p: [f64; 3]) -> String {
    let z = |x: f64| if x.abs() < 1e-9 { 0.0 } else { sig(x) + 0.0 };
    format!("[{:?}, {:?}, {:?}]", z(p[0]), z(p[1]), z(p[2]))
}

#[allow(clippy::too_many_arguments)]
fn geometry_text(
    name: &str,
    s_ref: f64,
    wing: &Planform,
    tails: &[&Planform],
    fuselage: &Body,
    booms: Option<&(Body, f64)>,
    section_cl_max: f64,
    v0: f64,
) -> String {
    let mut s = String::new();
    let ft = |x: f64| sig(x / M_PER_FT);
    let ft2 = |x: f64| sig(x / M2_PER_FT2);
    let _ = writeln!(s, "# Geometry of {name} for `x2c cd0` (DATCOM zero-lift drag build-up) and the 3-D model,");
    let _ = writeln!(s, "# written by `x2c new {name} --tornado`. The wing and tails are Tornado's (exposed areas");
    let _ = writeln!(s, "# less the part inside the fuselage); the bodies are x2c's first guess, marked `# refine`:");
    let _ = writeln!(s, "# give your fuselage's length, diameter and nose, add any other bodies (a canopy, pods),");
    let _ = writeln!(s, "# then, from the package's directory, `x2c cd0 --geometry geometry.toml --write .`");
    let _ = writeln!(s, "# (docs/derived-airframe.md).");
    let _ = writeln!(s, "reference_area_ft2 = {}  # derived: Tornado's S_ref", ft2(s_ref));
    let _ = writeln!(s, "\n[flight]                       # derived: the start, 1.3 V_s at 100 m");
    let _ = writeln!(s, "altitude_ft = {}", sig(FIELD_ELEVATION_FT + START_AGL_M / M_PER_FT));
    let _ = writeln!(s, "tas_kts = {}", sig(v0 / MPS_PER_KT));
    let _ = writeln!(s, "\n[options]");
    let _ = writeln!(s, "skin_friction = \"mixed\"");
    let _ = writeln!(s, "transition_x = 0.3");
    let _ = writeln!(s, "allowance = 1.1                # the thesis's +10 % for everything not modelled");
    let _ = writeln!(s, "wing_fuselage_interference = 1.0");
    let inside = fuselage.diameter_m * (wing.root()[1][0] - wing.root()[0][0]).abs();
    let _ = writeln!(s, "\n[[component]]");
    let _ = writeln!(s, "name = \"wing\"");
    let _ = writeln!(s, "kind = \"wing\"");
    let _ = writeln!(
        s,
        "exposed_area_ft2 = {}  # derived: Tornado's planform less the fuselage's width",
        ft2(wing.area_m2 - inside)
    );
    let _ = writeln!(s, "mac_ft = {}", ft(wing.mac_m));
    let _ = writeln!(s, "thickness_ratio = {}  # derived: from the airfoil's name (0.08 for a plate)", wing.thickness);
    let _ = writeln!(s, "x_max_thickness = 0.30          # refine: the airfoil's");
    let _ = writeln!(s, "sweep_max_thickness_deg = {}", sig(wing.sweep_rad.to_degrees()) + 0.0);
    let _ = writeln!(
        s,
        "section_cl_max = {section_cl_max}           # refine: the airfoil's maximum lift at your Reynolds number"
    );
    let _ = writeln!(s, "sweep_quarter_chord_deg = {}", sig(wing.sweep_rad.to_degrees()) + 0.0);
    for (k, t) in tails.iter().enumerate() {
        let (kind, label) = if t.vertical { ("vertical_tail", "fin") } else { ("horizontal_tail", "horizontal_tail") };
        let _ = writeln!(s, "\n[[component]]");
        let _ = writeln!(s, "name = \"{label}{}\"", if k > 1 { format!("_{k}") } else { String::new() });
        let _ = writeln!(s, "kind = \"{kind}\"");
        let _ = writeln!(s, "exposed_area_ft2 = {}  # derived: Tornado's planform", ft2(t.area_m2));
        let _ = writeln!(s, "mac_ft = {}", ft(t.mac_m));
        let _ = writeln!(s, "thickness_ratio = {}", t.thickness);
        let _ = writeln!(s, "x_max_thickness = 0.30");
        let _ = writeln!(s, "sweep_max_thickness_deg = {}", sig(t.sweep_rad.to_degrees()) + 0.0);
    }
    let _ = writeln!(s, "\n[[component]]");
    let _ = writeln!(s, "name = \"fuselage\"");
    let _ = writeln!(s, "kind = \"fuselage\"");
    let _ = writeln!(
        s,
        "length_ft = {}             # refine: derived to carry the wing and reach the tail",
        ft(fuselage.length_m)
    );
    let _ = writeln!(
        s,
        "max_diameter_ft = {}       # refine: derived as 8 % of the wing-to-tail length",
        ft(fuselage.diameter_m)
    );
    let _ = writeln!(s, "skin_friction = \"turbulent\"");
    let _ = writeln!(s, "nose_position_m = {}  # the nose on the body's axis, from the c.g.", triple(fuselage.nose_m));
    if let Some((b, _)) = booms {
        let _ = writeln!(s, "\n[[component]]");
        let _ = writeln!(s, "name = \"booms\"");
        let _ = writeln!(s, "kind = \"body\"");
        let _ = writeln!(s, "count = 2");
        let _ = writeln!(s, "length_ft = {}             # refine: derived from the wing to the tail", ft(b.length_m));
        let _ = writeln!(s, "max_diameter_ft = {}", ft(b.diameter_m));
        let _ = writeln!(s, "skin_friction = \"turbulent\"");
        let _ = writeln!(s, "nose_position_m = {}  # the right boom; the left mirrors it", triple(b.nose_m));
    }
    let _ = writeln!(s, "\n[landing_gear]");
    let _ = writeln!(s, "legs = 3                       # fixed gear legs (0 for none)");
    s
}

impl Design {
    /// The airframe sections of `aircraft.toml`, each derived value with a `# derived:`
    /// comment; `x2c import` adds the aerodynamic sections around them.
    pub fn aircraft_toml(&self) -> String {
        let mut s = String::new();
        let o = &self.options;
        let _ = writeln!(
            s,
            "# x2c airframe for {}, derived by `x2c new {} --tornado` from its Tornado geometry and",
            self.name, self.name
        );
        let _ =
            writeln!(s, "# its mass (docs/derived-airframe.md). Every `# derived:` value follows from a stated rule;");
        let _ = writeln!(s, "# edit any of them and it is yours. Units are in the key names (docs/package.md).");
        let _ = writeln!(s, "\nformat_version = 1");
        let _ = writeln!(s, "name = \"{}\"", self.name);
        let _ =
            writeln!(s, "description = \"{}: derived from its Tornado set; describe the aircraft here\"", self.name);
        let _ = writeln!(s, "\n[mass]");
        let _ = writeln!(s, "note = \"the mass given to x2c new; inertias by Roskam's radii of gyration\"");
        let _ = writeln!(s, "mass_kg = {}", sig(o.mass_kg));
        let (radii, length) = self.gyration;
        let _ = writeln!(
            s,
            "\n# derived: Roskam's nondimensional radii for {} (Airplane Design part V",
            self.gyration_class
        );
        let _ = writeln!(
            s,
            "# as JSBSim's Aeromatic carries them): Ixx = m (rx b/2)^2, Iyy = m (ry L/2)^2, Izz = m (rz (b+L)/4)^2, with"
        );
        let [ixx, iyy, izz] = self.inertia_kg_m2;
        let _ = writeln!(s, "# L the overall length: {:.4}, {:.4}, {:.4} kg m^2.", ixx, iyy, izz);
        let _ = writeln!(s, "[mass.gyration]");
        let _ = writeln!(s, "rx = {}", radii[0]);
        let _ = writeln!(s, "ry = {}", radii[1]);
        let _ = writeln!(s, "rz = {}", radii[2]);
        let _ = writeln!(s, "length_m = {}  # derived: the nose (or spinner) to the tail's end", sig(length));
        s.push('\n');
        s.push_str(&self.propulsion_toml());
        let _ = writeln!(s, "\n[controls]");
        let _ = writeln!(s, "elevator_limits_deg = [-20.0, 20.0]");
        let _ = writeln!(s, "aileron_limits_deg = [-20.0, 20.0]");
        let _ = writeln!(s, "rudder_limits_deg = [-20.0, 20.0]");
        let _ = writeln!(
            s,
            "\n# Stability augmentation (x2c run --sas): each surface's share of a rate or an angle, added"
        );
        let _ = writeln!(
            s,
            "# to the pilot's command against the motion. The X-2C's gains: tune them with x2c modes --sas."
        );
        let _ = writeln!(s, "[sas]");
        let _ = writeln!(s, "pitch_damper_deg_per_dps = 0.05");
        let _ = writeln!(s, "yaw_damper_deg_per_dps = 0.2");
        let _ = writeln!(s, "roll_hold_deg_per_deg = 0.5");
        let _ = writeln!(s, "roll_damper_deg_per_dps = 0.1");
        let _ = writeln!(s, "\n[drag]");
        let _ = writeln!(
            s,
            "cd0 = {}  # derived: x2c cd0 on geometry.toml (refine the bodies there, then rerun it)",
            sig(self.cd0)
        );
        let _ = writeln!(s, "source = \"x2c new --tornado: DATCOM build-up of the derived geometry.toml\"");
        let _ = writeln!(s, "[drag.breakdown]");
        for (k, v) in &self.cd0_breakdown {
            let _ = writeln!(s, "{k} = {}", sig(*v));
        }
        let _ = writeln!(s, "\n[initial]");
        let _ = writeln!(
            s,
            "h0_m = {}  # derived: 100 m above the field",
            sig(FIELD_ELEVATION_FT * M_PER_FT + START_AGL_M)
        );
        let _ = writeln!(
            s,
            "tas0_mps = {}  # derived: 1.3 V_s, V_s = {:.2} m/s at CL_max {:.3} and W/S {:.1} N/m^2",
            sig(self.start_tas_mps),
            self.stall_speed_mps,
            self.cl_max,
            self.wing_loading_n_m2
        );
        let a = sig(self.start_alpha_rad.to_degrees()) + 0.0;
        let _ = writeln!(s, "aoa0_deg = {a}  # derived: the alpha sweep's angle for CL_max / 1.3^2");
        let _ = writeln!(
            s,
            "gps0_deg = [{:?}, {:?}]  # the flat-earth origin: runway 08R at Honolulu (PHNL)",
            GPS0_DEG[0], GPS0_DEG[1]
        );
        let _ = writeln!(s, "field_elevation_ft = {FIELD_ELEVATION_FT:?}");
        let _ = writeln!(s, "runway_heading_deg = {RUNWAY_HEADING_DEG:?}");
        let _ = writeln!(s, "frame_heading_deg = 0.0");
        let _ = writeln!(s, "euler0_deg = [0.0, {a}, 0.0]  # derived: level, the nose at the angle of attack");
        let _ = writeln!(s, "rates0_dps = [0.0, 0.0, 0.0]");
        let _ = writeln!(s, "throttle0 = 0.5");
        let _ = writeln!(s, "\n[aero]");
        let _ = writeln!(s, "extrapolation = \"linear\"");
        let _ = writeln!(
            s,
            "\n# Post-stall model (docs/package.md, \"Stall\"): the tables blend into a flat plate past the stall."
        );
        let _ = writeln!(s, "[aero.stall]");
        let _ = writeln!(s, "blend_width_deg = 4.0");
        let _ = writeln!(
            s,
            "cl_max = {}  # derived: 0.9 x section cl_max {} x cos(sweep) (Raymer eq. 12.15); refine with x2c stall",
            sig(self.cl_max),
            o.section_cl_max
        );
        let _ = writeln!(s, "source = \"x2c new --tornado (0.9 cl_max cos sweep, Raymer eq. 12.15)\"");
        s.push('\n');
        s.push_str(&self.gear_toml());
        s
    }

    fn propulsion_toml(&self) -> String {
        let mut s = String::new();
        let side = match self.options.propeller {
            PropellerSide::Tractor => "tractor",
            PropellerSide::Pusher => "pusher",
        };
        let prop_block = |s: &mut String, p: &Prop| {
            let _ = writeln!(s, "\n[propulsion.propeller]");
            let _ = writeln!(s, "table = \"propeller.csv\"        # J,CT,CP: APC's 18x8E (the X-2C's), scaled");
            let _ = writeln!(
                s,
                "diameter_m = {}  # derived: static thrust {:.1} N over the X-2C's disc loading of {DISC_LOADING_N_M2} N/m^2",
                sig(p.diameter_m),
                p.static_thrust_n
            );
            let _ = writeln!(s, "blades = 2");
            let _ = writeln!(
                s,
                "inertia_kg_m2 = {}  # derived: the 18x8E's 0.001269 x (D / 18 in)^5",
                sig(p.inertia_kg_m2)
            );
            let _ = writeln!(
                s,
                "rotor_inertia_kg_m2 = {}  # derived: 0.16 of the propeller's, as the X-2C's",
                sig(0.16 * p.inertia_kg_m2)
            );
            let _ = writeln!(s, "position_m = {}  # derived: the hub, {side}", triple(p.hub_m));
            let rot = if self.options.propeller == PropellerSide::Tractor { "clockwise" } else { "counterclockwise" };
            let _ = writeln!(s, "rotation = \"{rot}\"  # seen from behind, looking along the thrust");
            let _ = writeln!(s, "\n[propulsion.slipstream]");
            let _ = writeln!(
                s,
                "tail_distance_m = {}  # derived: the disc to the tail's leading edge",
                sig(p.tail_distance_m)
            );
            let _ = writeln!(
                s,
                "elevator_fraction = {}  # derived: the contracted slipstream's diameter, D / sqrt(2), over the tail's span",
                sig(p.elevator_fraction)
            );
            let _ = writeln!(
                s,
                "rudder_fraction = {}  # derived: the contracted slipstream's radius over the fin's height (0 behind a pusher)",
                sig(p.rudder_fraction)
            );
        };
        match &self.propulsion {
            Propulsion::Thrust { max_thrust_n } => {
                let _ = writeln!(s, "[propulsion]");
                let _ = writeln!(s, "model = \"thrust\"");
                let _ = writeln!(
                    s,
                    "max_thrust_n = {}  # derived: thrust-to-weight {}",
                    sig(*max_thrust_n),
                    self.options.thrust_to_weight
                );
                let _ = writeln!(s, "lag_s = 0.5");
            }
            Propulsion::Electric {
                prop,
                kv_rpm_per_v,
                motor_ohm,
                no_load_a,
                cells,
                capacity_mah,
                battery_ohm,
                static_current_a,
                cruise_mps,
                cruise_power_w,
            } => {
                let _ = writeln!(
                    s,
                    "# derived: a propeller on a brushless motor and a LiPo pack, sized for a static thrust of"
                );
                let _ = writeln!(
                    s,
                    "# {:.1} N (thrust-to-weight {}) at {:.0} rpm and {:.0} W, {:.1} A (docs/derived-airframe.md).",
                    prop.static_thrust_n,
                    self.options.thrust_to_weight,
                    prop.static_rpm,
                    prop.static_power_w,
                    static_current_a
                );
                let _ = writeln!(s, "[propulsion]");
                let _ = writeln!(s, "model = \"electric\"");
                prop_block(&mut s, prop);
                let _ = writeln!(s, "\n[propulsion.motor]");
                let _ = writeln!(
                    s,
                    "kv_rpm_per_v = {}  # derived: 85 % of the pack's voltage as back-EMF at the static rpm",
                    sig(*kv_rpm_per_v)
                );
                let _ = writeln!(
                    s,
                    "resistance_ohm = {}  # derived: 70 % of the 15 % lost at the static current",
                    sig(*motor_ohm)
                );
                let _ =
                    writeln!(s, "no_load_current_a = {}  # derived: 4 % of the static load current", sig(*no_load_a));
                let _ = writeln!(s, "\n[propulsion.battery]");
                let _ = writeln!(s, "cells = {cells}  # derived: a static current near 25 A");
                let _ = writeln!(
                    s,
                    "capacity_mah = {capacity_mah:?}  # derived: 10 min of cruise at 1.6 V_s ({:.1} m/s, {:.0} W) and 1 min at full power, 80 % usable",
                    cruise_mps, cruise_power_w
                );
                let _ = writeln!(s, "resistance_ohm = {}  # derived: 30 % of the 15 % lost", sig(*battery_ohm));
            }
            Propulsion::Piston { prop, rpm, power_w } => {
                let _ = writeln!(
                    s,
                    "# derived: a propeller on a piston engine, the template's two-stroke map scaled to a static"
                );
                let _ = writeln!(
                    s,
                    "# thrust of {:.1} N (thrust-to-weight {}) at {:.0} rpm and {:.0} W.",
                    prop.static_thrust_n, self.options.thrust_to_weight, prop.static_rpm, prop.static_power_w
                );
                let _ = writeln!(s, "[propulsion]");
                let _ = writeln!(s, "model = \"piston\"");
                prop_block(&mut s, prop);
                let _ = writeln!(s, "\n[propulsion.piston]");
                let rs: Vec<String> = rpm.iter().map(|r| format!("{:?}", sig(*r))).collect();
                let _ = writeln!(s, "rpm = [{}]", rs.join(", "));
                let _ = writeln!(s, "throttle = [0.0, 0.25, 0.5, 0.75, 1.0]");
                let _ = writeln!(s, "power_w = [");
                for row in power_w {
                    let r: Vec<String> = row.iter().map(|w| format!("{:?}", sig(*w))).collect();
                    let _ = writeln!(s, "  [{}],", r.join(", "));
                }
                let _ = writeln!(s, "]");
            }
        }
        s
    }

    fn gear_toml(&self) -> String {
        let g = &self.gear;
        let mut s = String::new();
        let layout = match g.layout {
            GearLayout::Tricycle => "tricycle",
            GearLayout::Taildragger => "taildragger",
        };
        let _ = writeln!(
            s,
            "# derived: a fixed {layout} gear (docs/derived-airframe.md). At rest the c.g. is {:.3} m above",
            g.cg_height_m
        );
        match g.layout {
            GearLayout::Tricycle => {
                let _ = writeln!(
                    s,
                    "# the ground; tip-back {:.1} deg (Raymer: 15 deg or more, above the tail-down angle), the tail",
                    g.cg_angle_deg
                );
                let _ = writeln!(
                    s,
                    "# strikes at {:.1} deg, the nose wheel carries {:.1} % (Raymer: 8-15 %), turnover {:.1} deg",
                    g.tail_down_deg,
                    100.0 * g.third_wheel_share,
                    g.turnover_deg
                );
                let _ = writeln!(s, "# (Roskam: 55 deg at most).");
            }
            GearLayout::Taildragger => {
                let _ = writeln!(
                    s,
                    "# the ground; three-point attitude {:.1} deg, the c.g. {:.1} deg behind the mains there",
                    g.tail_down_deg, g.cg_angle_deg
                );
                let _ = writeln!(
                    s,
                    "# (Raymer: 16-25), the tail wheel carries {:.1} %, turnover {:.1} deg (Roskam: 55 at most).",
                    100.0 * g.third_wheel_share,
                    g.turnover_deg
                );
            }
        }
        let _ = writeln!(
            s,
            "# Each wheel sags {:.1} mm under its load: the design sink rate {:.2} m/s (14 CFR 23.473(d)) taken at",
            1000.0 * g.static_deflection_m,
            g.sink_mps
        );
        let _ = writeln!(
            s,
            "# {} g by a spring leg of efficiency 0.5 (Raymer 11.4), damped at 0.3 of critical.",
            rules::GEAR_LOAD_FACTOR
        );
        let _ = writeln!(s, "[ground]");
        let _ = writeln!(
            s,
            "max_sink_rate_mps = {}  # derived: 1.5 x the design sink rate",
            sig(rules::CRASH_SINK_OVER_DESIGN * g.sink_mps)
        );
        let _ = writeln!(s, "max_load_factor = 6.0");
        let _ = writeln!(s, "friction = \"skid\"");
        for w in &g.wheels {
            let _ = writeln!(s, "\n[[gear]]");
            let _ = writeln!(s, "name = \"{}\"", w.name);
            let _ = writeln!(s, "kind = \"wheel\"");
            let _ = writeln!(s, "position_m = {}  # derived: carries {:.2} N at rest", triple(w.position_m), w.load_n);
            let _ = writeln!(s, "spring_n_per_m = {}", sig(w.spring_n_per_m));
            let _ = writeln!(s, "damping_n_s_per_m = {}", sig(w.damping_n_s_per_m));
            let _ = writeln!(s, "static_friction = 0.8");
            let _ = writeln!(s, "dynamic_friction = 0.5");
            let _ = writeln!(s, "rolling_friction = 0.03");
            let _ = writeln!(s, "wheel_diameter_m = {}", sig(g.wheel_diameter_m));
            if w.steers {
                let _ = writeln!(s, "steer = \"rudder\"");
                let _ = writeln!(s, "max_steer_deg = 20.0");
            }
            if let Some(b) = w.brake {
                let _ = writeln!(s, "brake = \"{b}\"");
            }
        }
        for (name, p) in &self.structure {
            let _ = writeln!(s, "\n[[gear]]");
            let _ = writeln!(s, "name = \"{name}\"");
            let _ = writeln!(s, "kind = \"structure\"");
            let _ = writeln!(s, "position_m = {}  # derived: from the geometry", triple(*p));
        }
        s
    }
}
