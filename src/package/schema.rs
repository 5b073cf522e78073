//! The `aircraft.toml` schema (format version 1). Units are in the key names; where a
//! quantity may be given in SI or in the thesis's English units, exactly one key is allowed.
//! Unknown keys are errors, so a typo is caught on load with its line and column. Numbers and
//! sections keep their place in the file ([`toml::Spanned`]), so that a bad value is reported
//! under the key the user wrote, at its line ([`crate::given`]).
//!
//! The schema only reads: `x2c import` and `x2c cd0 --write` edit the file in place with
//! `toml_edit`, keeping the user's comments and layout.

use crate::given::Num;
use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

/// A spanned pair (limits).
pub type Pair = Option<Spanned<[f64; 2]>>;
/// A spanned triple (vectors).
pub type Triple = Option<Spanned<[f64; 3]>>;

/// The current format version.
pub const FORMAT_VERSION: u32 = 1;

/// The whole file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftFile {
    /// Schema version; this build reads 1.
    pub format_version: Spanned<u32>,
    /// Short name.
    pub name: String,
    /// One-paragraph description.
    #[serde(default)]
    pub description: String,
    /// Where the aerodynamic data came from.
    #[serde(default)]
    pub provenance: Option<Provenance>,
    /// Reference geometry.
    pub reference: Spanned<ReferenceSection>,
    /// Mass and inertia (required to fly).
    #[serde(default)]
    pub mass: Option<Spanned<MassSection>>,
    /// Propulsion (required to fly).
    #[serde(default)]
    pub propulsion: Option<Spanned<PropulsionSection>>,
    /// Control limits (required to fly).
    #[serde(default)]
    pub controls: Option<Spanned<ControlsSection>>,
    /// Zero-lift drag, kept apart from the inviscid tables.
    #[serde(default)]
    pub drag: DragSection,
    /// Initial conditions (the thesis's airframe mask).
    #[serde(default)]
    pub initial: Option<Spanned<InitialSection>>,
    /// Aerodynamic terms.
    pub aero: AeroSection,
    /// Tornado's own derivative columns, for `x2c check` to compare with the tables.
    #[serde(default)]
    pub tornado: Option<TornadoSection>,
    /// Limits of the ground contact (with `[[gear]]`).
    #[serde(default)]
    pub ground: Option<Spanned<GroundSection>>,
    /// Landing gear and structural contact points.
    #[serde(default)]
    pub gear: Vec<Spanned<GearEntry>>,
    /// Stability augmentation gains (`--sas`).
    #[serde(default)]
    pub sas: Option<Spanned<SasSection>>,
    /// An autopilot's servo outputs (`x2c sitl`; default ArduPlane's channels 1-4).
    #[serde(default)]
    pub servo: Vec<Spanned<ServoEntry>>,
}

/// `[[servo]]`: one autopilot output channel.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoEntry {
    /// The channel, 1..32 (SERVO1 is 1).
    pub channel: Spanned<i64>,
    /// aileron | elevator | throttle | rudder.
    pub function: Spanned<String>,
    /// Reversed (SERVOn_REVERSED).
    #[serde(default)]
    pub reversed: bool,
    /// SERVOn_MIN \[us\] (default 1100; throttle 1000).
    #[serde(default)]
    pub min_us: Num,
    /// SERVOn_TRIM \[us\] (default 1500; unused for the throttle).
    #[serde(default)]
    pub trim_us: Num,
    /// SERVOn_MAX \[us\] (default 1900; throttle 2000).
    #[serde(default)]
    pub max_us: Num,
}

/// `[sas]`: the stability augmentation's gains, each >= 0 (0 or absent: that loop is off). A
/// surface per rate is in deg/(deg/s) (seconds), per angle in deg/deg.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SasSection {
    /// Elevator per pitch rate.
    #[serde(default)]
    pub pitch_damper_deg_per_dps: Num,
    /// Rudder per yaw rate.
    #[serde(default)]
    pub yaw_damper_deg_per_dps: Num,
    /// Aileron per bank angle (to wings level).
    #[serde(default)]
    pub roll_hold_deg_per_deg: Num,
    /// Aileron per roll rate.
    #[serde(default)]
    pub roll_damper_deg_per_dps: Num,
}

/// What the gear survives, and how wheels slide.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct GroundSection {
    /// Largest sink rate at contact \[ft/s\].
    #[serde(default)]
    pub max_sink_rate_fps: Num,
    /// Largest sink rate at contact \[m/s\].
    #[serde(default)]
    pub max_sink_rate_mps: Num,
    /// Largest total normal force on the contacts over the weight.
    #[serde(default)]
    pub max_load_factor: Num,
    /// `skid` (a sliding wheel skids at dynamic friction) or `anti-skid` (JSBSim's).
    #[serde(default)]
    pub friction: Option<Spanned<String>>,
}

/// One contact point: a wheel or a point of the structure.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearEntry {
    /// Its name (letters, digits, `_`): names the CSV columns `wow_NAME` and `gear_force_NAME_n`.
    pub name: Spanned<String>,
    /// `wheel` or `structure`.
    pub kind: Spanned<String>,
    /// Position from the c.g., body axes (x forward, y right, z down) \[m\].
    #[serde(default)]
    pub position_m: Triple,
    /// The same \[ft\].
    #[serde(default)]
    pub position_ft: Triple,
    /// Spring rate \[N/m\].
    #[serde(default)]
    pub spring_n_per_m: Num,
    /// Spring rate \[lbf/ft\].
    #[serde(default)]
    pub spring_lbf_per_ft: Num,
    /// Damping in compression \[N s/m\].
    #[serde(default)]
    pub damping_n_s_per_m: Num,
    /// Damping in compression \[lbf s/ft\].
    #[serde(default)]
    pub damping_lbf_s_per_ft: Num,
    /// Damping in rebound \[N s/m\] (default: as in compression).
    #[serde(default)]
    pub damping_rebound_n_s_per_m: Num,
    /// Damping in rebound \[lbf s/ft\].
    #[serde(default)]
    pub damping_rebound_lbf_s_per_ft: Num,
    /// Static friction coefficient.
    #[serde(default)]
    pub static_friction: Num,
    /// Dynamic (sliding) friction coefficient.
    #[serde(default)]
    pub dynamic_friction: Num,
    /// Rolling friction coefficient (wheels).
    #[serde(default)]
    pub rolling_friction: Num,
    /// What steers a wheel: `fixed` (default), `rudder` or `channel` (the `steer` control).
    #[serde(default)]
    pub steer: Option<Spanned<String>>,
    /// Largest steering angle \[deg\].
    #[serde(default)]
    pub max_steer_deg: Num,
    /// Brake: `none` (default), `left`, `right` or `center`.
    #[serde(default)]
    pub brake: Option<Spanned<String>>,
    /// A wheel's tyre diameter \[m\], for the 3-D model only (the contact stays at `position`).
    #[serde(default)]
    pub wheel_diameter_m: Num,
    /// A wheel's tyre diameter \[in\].
    #[serde(default)]
    pub wheel_diameter_in: Num,
}

/// Provenance of an imported package.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// What produced the data.
    pub source: String,
    /// The tool that wrote the package.
    pub imported_with: String,
    /// Tornado job ID.
    #[serde(default)]
    pub jid: Option<String>,
    /// Tornado geometry name (`geo.name`).
    #[serde(default)]
    pub geometry: Option<String>,
    /// Source file names.
    #[serde(default)]
    pub files: Vec<String>,
    /// Flight condition of the sweeps: true airspeed \[m/s\].
    #[serde(default)]
    pub condition_tas_mps: Num,
    /// Flight condition: altitude \[m\].
    #[serde(default)]
    pub condition_altitude_m: Num,
    /// Flight condition: density \[kg/m^3\].
    #[serde(default)]
    pub condition_density_kg_m3: Num,
    /// Flight condition: base angle of attack \[deg\].
    #[serde(default)]
    pub condition_alpha_deg: Num,
    /// The point the data's moments are about (Tornado's `geo.ref_point`), in Tornado's
    /// geometry axes: x aft, y right, z up, from the geometry origin \[m\].
    #[serde(default)]
    pub moment_reference_m: Triple,
}

/// Reference geometry: one key of each pair.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    /// Wing area \[m^2\].
    #[serde(default)]
    pub area_m2: Num,
    /// Wing area \[ft^2\].
    #[serde(default)]
    pub area_ft2: Num,
    /// Span \[m\].
    #[serde(default)]
    pub span_m: Num,
    /// Span \[ft\].
    #[serde(default)]
    pub span_ft: Num,
    /// Mean aerodynamic chord \[m\].
    #[serde(default)]
    pub chord_m: Num,
    /// Mean aerodynamic chord \[ft\].
    #[serde(default)]
    pub chord_ft: Num,
}

/// Mass, and inertia either directly or by radii of gyration.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MassSection {
    /// How the numbers were obtained (measured, estimated ...).
    #[serde(default)]
    pub note: String,
    /// All-up weight \[lbf\].
    #[serde(default)]
    pub weight_lbf: Num,
    /// Mass \[kg\].
    #[serde(default)]
    pub mass_kg: Num,
    /// Inertia tensor about the CG, body axes.
    #[serde(default)]
    pub inertia: Option<Spanned<InertiaSection>>,
    /// Nondimensional radii of gyration (thesis appendix A; Raymer).
    #[serde(default)]
    pub gyration: Option<Spanned<GyrationSection>>,
    /// The c.g. relative to the aerodynamic data's moment reference point (Tornado's
    /// `ref_point`), body axes (x forward, y right, z down) \[m\]: the moments are transferred.
    #[serde(default)]
    pub cg_offset_m: Triple,
    /// The same \[ft\].
    #[serde(default)]
    pub cg_offset_ft: Triple,
}

/// Inertia about the CG in body axes, one unit family. Products of inertia are defined as
/// `ixz = integral of x z dm` (likewise ixy, iyz); the tensor holds them negated.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InertiaSection {
    /// Ixx \[slug ft^2\].
    #[serde(default)]
    pub ixx_slug_ft2: Num,
    /// Iyy \[slug ft^2\].
    #[serde(default)]
    pub iyy_slug_ft2: Num,
    /// Izz \[slug ft^2\].
    #[serde(default)]
    pub izz_slug_ft2: Num,
    /// Ixz \[slug ft^2\].
    #[serde(default)]
    pub ixz_slug_ft2: Num,
    /// Ixx \[kg m^2\].
    #[serde(default)]
    pub ixx_kg_m2: Num,
    /// Iyy \[kg m^2\].
    #[serde(default)]
    pub iyy_kg_m2: Num,
    /// Izz \[kg m^2\].
    #[serde(default)]
    pub izz_kg_m2: Num,
    /// Ixz \[kg m^2\].
    #[serde(default)]
    pub ixz_kg_m2: Num,
    /// Ixy \[slug ft^2\] (zero for a symmetric aircraft).
    #[serde(default)]
    pub ixy_slug_ft2: Num,
    /// Iyz \[slug ft^2\] (zero for a symmetric aircraft).
    #[serde(default)]
    pub iyz_slug_ft2: Num,
    /// Ixy \[kg m^2\].
    #[serde(default)]
    pub ixy_kg_m2: Num,
    /// Iyz \[kg m^2\].
    #[serde(default)]
    pub iyz_kg_m2: Num,
}

/// Radii of gyration: Ixx = m (rx b/2)^2, Iyy = m (ry L/2)^2, Izz = m (rz (b+L)/4)^2.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyrationSection {
    /// Roll radius of gyration, fraction of b/2.
    pub rx: Spanned<f64>,
    /// Pitch radius of gyration, fraction of L/2.
    pub ry: Spanned<f64>,
    /// Yaw radius of gyration, fraction of (b+L)/4.
    pub rz: Spanned<f64>,
    /// Overall length L \[ft\].
    #[serde(default)]
    pub length_ft: Num,
    /// Overall length L \[m\].
    #[serde(default)]
    pub length_m: Num,
}

/// Propulsion.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PropulsionSection {
    /// `thrust` (the thesis's thrust and lag, the default), `electric` or `piston`.
    #[serde(default)]
    pub model: Option<Spanned<String>>,
    /// Maximum thrust \[lbf\] (`thrust`).
    #[serde(default)]
    pub max_thrust_lbf: Num,
    /// Maximum thrust \[N\] (`thrust`).
    #[serde(default)]
    pub max_thrust_n: Num,
    /// First-order lag time constant \[s\] (`thrust`).
    #[serde(default)]
    pub lag_s: Num,
    /// Optional CSV of thrust fraction against airspeed (`tas_kts` or `tas_mps`, `fraction`).
    #[serde(default)]
    pub thrust_table: Option<String>,
    /// The propeller (`electric`, `piston`).
    #[serde(default)]
    pub propeller: Option<Spanned<PropellerSection>>,
    /// The slipstream over the tail.
    #[serde(default)]
    pub slipstream: Option<Spanned<SlipstreamSection>>,
    /// The brushless motor and ESC (`electric`).
    #[serde(default)]
    pub motor: Option<Spanned<MotorSection>>,
    /// The battery (`electric`; without one, `motor.supply_v` is an ideal supply).
    #[serde(default)]
    pub battery: Option<Spanned<BatterySection>>,
    /// The piston engine (`piston`).
    #[serde(default)]
    pub piston: Option<Spanned<PistonSection>>,
}

/// A fixed-pitch propeller and where it sits.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerSection {
    /// CSV of `J,CT,CP`, relative to the package.
    pub table: Spanned<String>,
    /// Diameter \[m\].
    #[serde(default)]
    pub diameter_m: Num,
    /// Diameter \[in\].
    #[serde(default)]
    pub diameter_in: Num,
    /// Number of blades.
    pub blades: Spanned<i64>,
    /// Polar inertia of the propeller \[kg m^2\].
    #[serde(default)]
    pub inertia_kg_m2: Num,
    /// Polar inertia of the propeller \[slug ft^2\].
    #[serde(default)]
    pub inertia_slug_ft2: Num,
    /// Extra polar inertia on the shaft (motor rotor, crankshaft) \[kg m^2\].
    #[serde(default)]
    pub rotor_inertia_kg_m2: Num,
    /// The disc's centre from the c.g., body axes \[m\].
    #[serde(default)]
    pub position_m: Option<Spanned<[f64; 3]>>,
    /// The disc's centre from the c.g., body axes \[ft\].
    #[serde(default)]
    pub position_ft: Option<Spanned<[f64; 3]>>,
    /// The thrust direction in body axes (normalized; default `[1, 0, 0]`).
    #[serde(default)]
    pub axis: Option<Spanned<[f64; 3]>>,
    /// `clockwise` or `counterclockwise`, seen from behind looking along the thrust.
    pub rotation: Spanned<String>,
    /// P-factor: the thrust centre's shift per radian of inflow angle \[m/rad\].
    #[serde(default)]
    pub p_factor_m_per_rad: Num,
    /// P-factor \[in/rad\] (JSBSim's `<p_factor>`).
    #[serde(default)]
    pub p_factor_in_per_rad: Num,
}

/// The slipstream over the tail.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlipstreamSection {
    /// Distance from the disc back to the tail \[m\].
    #[serde(default)]
    pub tail_distance_m: Num,
    /// Distance from the disc back to the tail \[ft\].
    #[serde(default)]
    pub tail_distance_ft: Num,
    /// Fraction of the elevator's power inside the slipstream.
    pub elevator_fraction: Spanned<f64>,
    /// Fraction of the rudder's power inside the slipstream.
    pub rudder_fraction: Spanned<f64>,
}

/// A brushless DC motor and its ESC.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// Velocity constant \[rpm/V\].
    pub kv_rpm_per_v: Spanned<f64>,
    /// Coil resistance \[ohm\].
    pub resistance_ohm: Spanned<f64>,
    /// No-load current \[A\].
    pub no_load_current_a: Spanned<f64>,
    /// The ESC regenerates (synchronous rectification; JSBSim's motor): current flows back and
    /// brakes when the propeller drives the motor (default: it freewheels).
    #[serde(default)]
    pub regenerative: Option<bool>,
    /// An ideal supply \[V\] in place of a battery.
    #[serde(default)]
    pub supply_v: Num,
}

/// A battery pack.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySection {
    /// Cells in series.
    pub cells: Spanned<i64>,
    /// Capacity \[mAh\].
    #[serde(default)]
    pub capacity_mah: Num,
    /// Capacity \[Ah\].
    #[serde(default)]
    pub capacity_ah: Num,
    /// Pack internal resistance \[ohm\].
    pub resistance_ohm: Spanned<f64>,
    /// State of charge at the start, 0..1 (default 1).
    #[serde(default)]
    pub initial_soc: Num,
    /// A cell's states of charge (0..1) for `cell_v`; default: a LiPo curve.
    #[serde(default)]
    pub cell_soc: Option<Spanned<Vec<f64>>>,
    /// A cell's resting voltage \[V\] at each of `cell_soc`.
    #[serde(default)]
    pub cell_v: Option<Spanned<Vec<f64>>>,
}

/// A piston engine: shaft power at sea level against rpm and throttle.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PistonSection {
    /// Shaft speeds \[rev/min\], increasing, the first above 0.
    pub rpm: Spanned<Vec<f64>>,
    /// Throttle settings 0..1, increasing.
    pub throttle: Spanned<Vec<f64>>,
    /// Power \[W\], one row per rpm, one value per throttle setting.
    #[serde(default)]
    pub power_w: Option<Spanned<Vec<Vec<f64>>>>,
    /// Power \[hp\], as `power_w`.
    #[serde(default)]
    pub power_hp: Option<Spanned<Vec<Vec<f64>>>>,
    /// Brake-specific fuel consumption \[g/kWh\].
    #[serde(default)]
    pub bsfc_g_per_kwh: Num,
    /// Brake-specific fuel consumption \[lb/(hp h)\].
    #[serde(default)]
    pub bsfc_lb_per_hp_h: Num,
    /// Usable fuel on board \[kg\] (for the endurance and range of `x2c perf`).
    #[serde(default)]
    pub fuel_capacity_kg: Num,
    /// Usable fuel on board \[lb\].
    #[serde(default)]
    pub fuel_capacity_lb: Num,
}

/// Control limits \[deg\] and optional rate limits \[deg/s\].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlsSection {
    /// Elevator \[min, max\] \[deg\] (positive TE down).
    pub elevator_limits_deg: Spanned<[f64; 2]>,
    /// Aileron \[min, max\] \[deg\] (positive right TE down).
    pub aileron_limits_deg: Spanned<[f64; 2]>,
    /// Rudder \[min, max\] \[deg\] (positive TE to port).
    pub rudder_limits_deg: Spanned<[f64; 2]>,
    /// Elevator rate limit \[deg/s\].
    #[serde(default)]
    pub elevator_rate_limit_dps: Num,
    /// Aileron rate limit \[deg/s\].
    #[serde(default)]
    pub aileron_rate_limit_dps: Num,
    /// Rudder rate limit \[deg/s\].
    #[serde(default)]
    pub rudder_rate_limit_dps: Num,
}

/// Zero-lift drag.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DragSection {
    /// CD0, added to every CD term; absent means 0 (with a warning).
    #[serde(default)]
    pub cd0: Num,
    /// Where CD0 came from.
    #[serde(default)]
    pub source: Option<String>,
    /// Contribution of each component (written by `x2c cd0 --write`).
    #[serde(default)]
    pub breakdown: BTreeMap<String, f64>,
}

/// Initial conditions, as in the thesis's airframe mask.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// Altitude \[ft\].
    #[serde(default)]
    pub h0_ft: Num,
    /// Altitude \[m\].
    #[serde(default)]
    pub h0_m: Num,
    /// True airspeed \[kt\].
    #[serde(default)]
    pub tas0_kts: Num,
    /// True airspeed \[m/s\].
    #[serde(default)]
    pub tas0_mps: Num,
    /// Angle of attack \[deg\].
    #[serde(default)]
    pub aoa0_deg: Num,
    /// Latitude and longitude of the flat-earth origin \[deg\].
    #[serde(default)]
    pub gps0_deg: Pair,
    /// Heading of the flat-earth x axis, clockwise from true north \[deg\] (for the geodetic
    /// position sent to FlightGear; 0: x north, y east).
    #[serde(default)]
    pub frame_heading_deg: Num,
    /// Euler angles phi, theta, psi \[deg\].
    #[serde(default)]
    pub euler0_deg: Triple,
    /// Body rates p, q, r \[deg/s\].
    #[serde(default)]
    pub rates0_dps: Triple,
    /// Throttle 0..1.
    #[serde(default)]
    pub throttle0: Num,
    /// Elevation of the field above sea level \[ft\] (default 0).
    #[serde(default)]
    pub field_elevation_ft: Num,
    /// Elevation of the field above sea level \[m\].
    #[serde(default)]
    pub field_elevation_m: Num,
    /// Heading of the runway, clockwise from true north \[deg\] (default: the initial heading).
    #[serde(default)]
    pub runway_heading_deg: Num,
}

/// Table extrapolation policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ExtrapolationPolicy {
    /// Continue the end slope (the thesis).
    #[default]
    Linear,
    /// Hold the end value.
    Clamp,
}

/// How a table enters its coefficient sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TableKindName {
    /// The full value (the alpha tables).
    Absolute,
    /// The change from the value at zero.
    Increment,
}

/// Aerodynamic terms.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AeroSection {
    /// Outside the tables: `linear` (default) or `clamp`.
    #[serde(default)]
    pub extrapolation: ExtrapolationPolicy,
    /// Highest angle of attack with valid data \[deg\]; defaults to the alpha table's end.
    #[serde(default)]
    pub alpha_max_deg: Num,
    /// Variables with no data: their terms are zero.
    #[serde(default)]
    pub absent: Vec<String>,
    /// Table terms.
    #[serde(default)]
    pub table: Vec<TableEntry>,
    /// Slope (derivative) terms.
    #[serde(default)]
    pub slope: Vec<Spanned<SlopeEntry>>,
    /// The post-stall model (none: the tables at any angle).
    #[serde(default)]
    pub stall: Option<Spanned<StallSection>>,
}

/// `[aero.stall]`: the post-stall model (docs/package.md, "Stall"). Angles in deg or rad.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct StallSection {
    /// The positive stall window's centre (the blend half-way) \[deg\].
    #[serde(default)]
    pub alpha_stall_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub alpha_stall_rad: Num,
    /// Or the maximum lift coefficient, from which the window's centre follows.
    #[serde(default)]
    pub cl_max: Num,
    /// Half the positive window's width \[deg\] (default 4).
    #[serde(default)]
    pub blend_width_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub blend_width_rad: Num,
    /// The negative stall window's centre \[deg\] (default: mirrored about the zero-lift angle).
    #[serde(default)]
    pub alpha_stall_negative_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub alpha_stall_negative_rad: Num,
    /// Or the minimum (most negative) lift coefficient.
    #[serde(default)]
    pub cl_min: Num,
    /// Half the negative window's width \[deg\] (default: the positive one's).
    #[serde(default)]
    pub blend_width_negative_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub blend_width_negative_rad: Num,
    /// The flat plate's normal-force coefficient at 90 deg (default 1.11 + 0.018 AR).
    #[serde(default)]
    pub cd_max: Num,
    /// How far the centre of pressure moves aft from 0 to 90 deg, in chords (default 0.25).
    #[serde(default)]
    pub cp_travel_chords: Num,
    /// The sideslip stall window's centre \[deg\] (default 25).
    #[serde(default)]
    pub beta_stall_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub beta_stall_rad: Num,
    /// Half the sideslip window's width \[deg\] (default 5).
    #[serde(default)]
    pub beta_blend_width_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub beta_blend_width_rad: Num,
    /// The side plate's side-force coefficient at 90 deg of sideslip (default -CY_beta of the
    /// tables, which must then be < 0).
    #[serde(default)]
    pub side_force_90: Num,
    /// The fraction of the control terms left past the stall, 0..1 (default 0.5).
    #[serde(default)]
    pub control_effectiveness: Num,
    /// Stall hysteresis \[deg\]: once stalled, the flow reattaches only this much lower
    /// (default 0, none).
    #[serde(default)]
    pub hysteresis_deg: Num,
    /// The same \[rad\].
    #[serde(default)]
    pub hysteresis_rad: Num,
    /// A table of separated-flow CL, CD and Cm against alpha over +-180 deg, replacing the flat
    /// plate (a path in the package).
    #[serde(default)]
    pub table: Option<Spanned<String>>,
    /// Where the numbers come from.
    #[serde(default)]
    pub source: Option<String>,
}

/// One table file: its first column is the variable (with `_deg`/`_rad`, or `_hat`), the other
/// columns are coefficients.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableEntry {
    /// Path relative to the package.
    pub file: String,
    /// `absolute` or `increment`.
    pub kind: TableKindName,
    /// Where it came from.
    #[serde(default)]
    pub source: Option<String>,
    /// Coefficient columns of this file to leave out (replaced by a slope, say).
    #[serde(default)]
    pub exclude: Vec<String>,
}

/// A term as a plain derivative: `offset + slope * variable`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlopeEntry {
    /// The coefficient (`CL`, `Cm`, ...).
    pub coefficient: String,
    /// The variable (`alpha`, `q_hat`, ...).
    pub variable: String,
    /// Slope per radian (angles).
    #[serde(default)]
    pub per_rad: Num,
    /// Slope per degree (angles).
    #[serde(default)]
    pub per_deg: Num,
    /// Slope per unit of nondimensional rate.
    #[serde(default)]
    pub per_unit: Num,
    /// Value at zero.
    #[serde(default)]
    pub offset: Num,
    /// Where it came from.
    #[serde(default)]
    pub source: Option<String>,
}

/// Tornado's derivative columns, body axes, at the sweep's zero point: `Cl_r_hat = 0.0745`.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct TornadoSection {
    /// `<coefficient>_<variable>` to value (per rad, or per unit rate).
    #[serde(default)]
    pub columns: BTreeMap<String, f64>,
}

/// A quantity's plausible magnitude: what a key's unit suffix says it is, and the largest
/// magnitude accepted (docs/package.md, "Plausible ranges"). Far beyond any aircraft x2c can
/// fly, these catch a typo or a unit slip (`1e300`, `weight_lbf = 4000000`) at its key and line,
/// before it reaches the physics and is blamed on something else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plausible {
    /// The key's unit suffix (`_lbf`).
    pub suffix: &'static str,
    /// The quantity, for messages (`force`).
    pub quantity: &'static str,
    /// The largest magnitude, in the key's own unit.
    pub max: f64,
}

const fn p(suffix: &'static str, quantity: &'static str, max: f64) -> Plausible {
    Plausible { suffix, quantity, max }
}

/// The plausible ranges by unit suffix, the longest suffix first where one ends another; a
/// number under a key with none of them is a plain number (a coefficient, a factor, a
/// fraction): [`PLAUSIBLE_PLAIN`].
pub const PLAUSIBLE: &[Plausible] = &[
    p("_n_s_per_m", "damping rate", 1e8),
    p("_lbf_s_per_ft", "damping rate", 6.85e6),
    p("_n_per_m", "spring rate", 1e9),
    p("_lbf_per_ft", "spring rate", 6.85e7),
    p("_kg_m2", "moment of inertia", 1e8),
    p("_slug_ft2", "moment of inertia", 7.37e7),
    p("_kg_m3", "density", 10.0),
    p("_m_per_rad", "length per radian", 1e3),
    p("_in_per_rad", "length per radian", 3.9e4),
    p("_deg_per_dps", "gain", 1e3),
    p("_deg_per_deg", "gain", 1e3),
    p("_rpm_per_v", "motor constant", 1e5),
    // a piston map's speeds (`rpm`): model engines run past 10,000 rpm
    p("rpm", "shaft speed", 1e5),
    p("_g_per_kwh", "fuel consumption", 1e4),
    p("_lb_per_hp_h", "fuel consumption", 16.0),
    p("_per_rad", "derivative", 1e4),
    p("_per_deg", "derivative", 175.0),
    p("_slug", "mass", 6.85e3),
    p("_kg", "mass", 1e5),
    p("_lb", "mass", 2.2e5),
    p("_lbf", "force", 2.25e5),
    p("_n", "force", 1e6),
    p("_m2", "area", 1e4),
    p("_ft2", "area", 1.076e5),
    p("_mps", "speed", 1e3),
    p("_fps", "speed", 3.28e3),
    p("_kts", "speed", 1.94e3),
    p("_dps", "angular rate", 1e4),
    p("_deg", "angle", 360.0),
    p("_rad", "angle", 6.3),
    p("_us", "pulse width", 1e5),
    p("_m", "length", 1e5),
    p("_ft", "length", 3.28e5),
    p("_in", "length", 3.94e6),
    p("_s", "time", 1e6),
    p("_mah", "charge", 1e7),
    p("_ah", "charge", 1e4),
    p("_ohm", "resistance", 1e3),
    p("_v", "voltage", 1e4),
    p("_a", "current", 1e4),
];

/// The plausible magnitude of a plain number (no unit in its key).
pub const PLAUSIBLE_PLAIN: f64 = 1e4;

/// The plausible magnitude of a table's coefficient (an aerodynamic coefficient or increment).
pub const PLAUSIBLE_COEFFICIENT: f64 = 100.0;

/// The plausible range of `key` (by its unit suffix): its quantity, largest magnitude and unit
/// (the suffix without its `_`; empty for a plain number).
pub fn plausible(key: &str) -> (&'static str, f64, &'static str) {
    PLAUSIBLE
        .iter()
        .find(|p| key.ends_with(p.suffix))
        .map_or(("number", PLAUSIBLE_PLAIN, ""), |p| (p.quantity, p.max, p.suffix.trim_start_matches('_')))
}
