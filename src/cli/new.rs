//! `x2c new`: scaffolds a new aircraft package directory.

use anyhow::{Result, bail};
use std::path::PathBuf;
use x2c::package::derive::{
    DEFAULT_SECTION_CL_MAX, DEFAULT_THRUST_TO_WEIGHT, DeriveOptions, Drive, GearLayout, PropellerSide,
};
use x2c::package::import::{Created, ImportOptions, create};
use x2c::units::{KG_PER_LB, MPS_PER_KT};

/// Start a new aircraft package, derived from a Tornado set or from templates.
///
/// With --tornado DIR and the mass (--mass-kg or --weight-lbf), writes aircraft/NAME in one
/// step: Tornado's tables (as x2c import), and an airframe derived from Tornado's geometry and
/// the mass by stated rules (docs/derived-airframe.md): the structural points at the wing tips,
/// the tail tips and the nose; a tricycle (or --gear taildragger) gear laid out for the
/// tip-back, tail-down, nose-load and turnover angles of the design literature, its springs
/// and dampers sized from the weight; the inertias from Roskam's radii of gyration; a
/// propeller, motor and battery sized for --thrust-to-weight (or --propulsion piston|thrust);
/// a fuselage to carry the wing and reach the tail, the propeller at its nose (or
/// --propeller pusher); CD0 by the build-up of the geometry.toml it writes; and the start at
/// 1.3 V_s, 100 m above the field. Each derived value carries a `# derived:` comment saying
/// how it was found; edit any of them and it is yours. Then `x2c check aircraft/NAME` and fly.
///
/// Without --tornado it writes the commented templates (the X-2C-like example's numbers), for
/// `x2c import TORNADO_DIR --out aircraft/NAME` to fill in.
///
/// Refuses to replace existing files without --force.
///
/// Examples:
///
///   x2c new glider --tornado tornado-output/glider --mass-kg 2.5
///
///   x2c new trainer --tornado sweeps/ --weight-lbf 4.4 --gear taildragger
///
///   x2c new myplane --propulsion piston
#[derive(Debug, clap::Args)]
pub struct NewArgs {
    /// The aircraft's name (letters, digits, - and _).
    name: String,
    /// Parent directory.
    #[arg(long, default_value = "aircraft")]
    dir: PathBuf,
    /// The directory of the design's Tornado sweep files: derive the airframe from them.
    #[arg(long, value_name = "DIR", requires = "mass")]
    tornado: Option<PathBuf>,
    /// Tornado's job identity (when the directory holds more than one job).
    #[arg(long, requires = "tornado")]
    jid: Option<String>,
    /// The all-up mass [kg].
    #[arg(long, group = "mass", requires = "tornado", allow_negative_numbers = true)]
    mass_kg: Option<f64>,
    /// The all-up weight [lbf], instead of --mass-kg.
    #[arg(long, group = "mass", requires = "tornado", allow_negative_numbers = true)]
    weight_lbf: Option<f64>,
    /// The gear's layout.
    #[arg(long, value_enum, default_value_t = GearKind::Tricycle, requires = "tornado")]
    gear: GearKind,
    /// Where the propeller is: at the nose (tractor) or behind the wing on a pod, the tail on
    /// twin booms (pusher).
    #[arg(long, value_enum, default_value_t = Side::Tractor, requires = "tornado")]
    propeller: Side,
    /// Static thrust over weight at full throttle, for sizing the propulsion.
    #[arg(long, default_value_t = DEFAULT_THRUST_TO_WEIGHT, requires = "tornado")]
    thrust_to_weight: f64,
    /// The wing section's maximum lift coefficient at the flight Reynolds number (its polar),
    /// for CL_max = 0.9 cl_max cos(sweep) and the stall speed.
    #[arg(long, default_value_t = DEFAULT_SECTION_CL_MAX, requires = "tornado")]
    section_cl_max: f64,
    /// What drives it: a propeller on a brushless motor and battery, a propeller on a piston
    /// engine, or the thesis's thrust block (thrust = throttle x maximum, with a lag).
    #[arg(long, value_enum, default_value_t = PropulsionKind::Electric)]
    propulsion: PropulsionKind,
    /// Replace existing files.
    #[arg(long)]
    force: bool,
}

/// The gear layouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum GearKind {
    Tricycle,
    Taildragger,
}

/// The propeller's side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Side {
    Tractor,
    Pusher,
}

/// The propulsion templates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PropulsionKind {
    Electric,
    Piston,
    Thrust,
}

const AIRCRAFT: &str = include_str!("templates/aircraft.toml");
const ELECTRIC: &str = include_str!("templates/propulsion-electric.toml");
const PISTON: &str = include_str!("templates/propulsion-piston.toml");
const THRUST: &str = include_str!("templates/propulsion-thrust.toml");
const GEOMETRY: &str = include_str!("templates/geometry.toml");
const MANEUVERS: [&str; 7] =
    ["elevator-doublet", "lateral-doublets", "uncommanded", "stall", "takeoff", "landing", "gust"];

pub fn run(a: NewArgs) -> Result<u8> {
    let ok = !a.name.is_empty() && a.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if !ok {
        bail!("NAME `{}`: use letters, digits, - and _ (it names the directory and the package)", a.name);
    }
    match &a.tornado {
        Some(dir) => from_tornado(&a, dir),
        None => from_templates(&a),
    }
}

fn from_tornado(a: &NewArgs, dir: &std::path::Path) -> Result<u8> {
    // lbf is a weight: the mass under standard gravity
    let mass_kg = a.mass_kg.or(a.weight_lbf.map(|w| w * KG_PER_LB)).unwrap_or(f64::NAN);
    let derive_opts = DeriveOptions {
        mass_kg,
        gear: match a.gear {
            GearKind::Tricycle => GearLayout::Tricycle,
            GearKind::Taildragger => GearLayout::Taildragger,
        },
        propeller: match a.propeller {
            Side::Tractor => PropellerSide::Tractor,
            Side::Pusher => PropellerSide::Pusher,
        },
        drive: match a.propulsion {
            PropulsionKind::Electric => Drive::Electric,
            PropulsionKind::Piston => Drive::Piston,
            PropulsionKind::Thrust => Drive::Thrust,
        },
        thrust_to_weight: a.thrust_to_weight,
        section_cl_max: a.section_cl_max,
    };
    let discovery = tornado::discover(dir, a.jid.as_deref())?;
    let opts = ImportOptions { out: Some(a.dir.join(&a.name)), force: a.force, ..ImportOptions::default() };
    say!("Tornado job `{}` in {}", discovery.jid, dir.display());
    let created = create(&discovery, &a.name, &opts, &derive_opts, |_| {})?;
    super::import::report(&discovery, &created.imported);
    for line in derived_summary(&created) {
        say!("{line}");
    }
    say!("Next: x2c check {}", created.imported.out.display());
    Ok(0)
}

/// The derived figures, a line each.
fn derived_summary(c: &Created) -> Vec<String> {
    let d = &c.design;
    let g = &d.gear;
    vec![
        "derived (docs/derived-airframe.md; each value is marked `# derived:` in aircraft.toml):".to_string(),
        format!(
            "  mass {:.3} kg, wing loading {:.1} N/m^2; CL_max {:.3}, V_s {:.2} m/s ({:.1} kt); start 1.3 V_s = {:.2} m/s, 100 m above the field",
            d.options.mass_kg,
            d.wing_loading_n_m2,
            d.cl_max,
            d.stall_speed_mps,
            d.stall_speed_mps / MPS_PER_KT,
            d.start_tas_mps
        ),
        format!(
            "  gear: c.g. {:.3} m up, {} {:.1} deg, tail-down {:.1} deg, {} wheel {:.1} %, turnover {:.1} deg, sag {:.1} mm",
            g.cg_height_m,
            if g.layout == GearLayout::Tricycle { "tip-back" } else { "c.g. behind the mains" },
            g.cg_angle_deg,
            g.tail_down_deg,
            if g.layout == GearLayout::Tricycle { "nose" } else { "tail" },
            100.0 * g.third_wheel_share,
            g.turnover_deg,
            1000.0 * g.static_deflection_m
        ),
        format!(
            "  inertia Ixx {:.4}, Iyy {:.4}, Izz {:.4} kg m^2 (Roskam's radii for {}); CD0 {:.4}",
            d.inertia_kg_m2[0], d.inertia_kg_m2[1], d.inertia_kg_m2[2], d.gyration_class, d.cd0
        ),
        format!("  propulsion: {}", propulsion_line(&d.propulsion)),
    ]
}

fn propulsion_line(p: &x2c::package::derive::Propulsion) -> String {
    use x2c::package::derive::Propulsion as P;
    match p {
        P::Thrust { max_thrust_n } => format!("thrust block, {max_thrust_n:.1} N"),
        P::Electric { prop, kv_rpm_per_v, cells, capacity_mah, .. } => format!(
            "{:.0} mm propeller, {:.1} N static at {:.0} rpm; {kv_rpm_per_v:.0} rpm/V motor, {cells}S {capacity_mah:.0} mAh",
            1000.0 * prop.diameter_m,
            prop.static_thrust_n,
            prop.static_rpm
        ),
        P::Piston { prop, .. } => format!(
            "{:.0} mm propeller, {:.1} N static at {:.0} rpm on a piston engine of {:.0} W there",
            1000.0 * prop.diameter_m,
            prop.static_thrust_n,
            prop.static_rpm,
            prop.static_power_w
        ),
    }
}

fn from_templates(a: &NewArgs) -> Result<u8> {
    let root = a.dir.join(&a.name);
    // the templates name the package's directory as `aircraft/NAME`: the one made here
    let fill = |t: &str| t.replace("aircraft/NAME", &root.display().to_string()).replace("NAME", &a.name);
    let propulsion = match a.propulsion {
        PropulsionKind::Electric => ELECTRIC,
        PropulsionKind::Piston => PISTON,
        PropulsionKind::Thrust => THRUST,
    };
    let mut files: Vec<(PathBuf, String)> = vec![
        (root.join("aircraft.toml"), fill(&AIRCRAFT.replace("PROPULSION", propulsion))),
        (root.join("geometry.toml"), fill(GEOMETRY)),
    ];
    if a.propulsion != PropulsionKind::Thrust {
        // the example's propeller: the embedded X-2C's table
        if let Some(table) = x2c::package::embedded_file("tables/propeller.csv") {
            files.push((root.join("propeller.csv"), table.to_string()));
        }
    }
    for m in MANEUVERS {
        let rel = format!("maneuvers/{m}.toml");
        if let Some(text) = x2c::package::embedded_file(&rel) {
            files.push((root.join(rel), text.to_string()));
        }
    }
    if let Some(text) = x2c::package::embedded_file("plans/monte-carlo.toml") {
        files.push((root.join("plans/monte-carlo.toml"), text.to_string()));
    }
    let existing: Vec<String> =
        files.iter().filter(|(p, _)| p.exists()).map(|(p, _)| p.display().to_string()).collect();
    if !existing.is_empty() && !a.force {
        bail!("{} already exist(s); pass --force to replace the templates", existing.join(", "));
    }
    for (p, text) in &files {
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d)?;
        }
        super::write_output(p, text, a.force)?;
    }
    say!("Created {}:", root.display());
    for (p, _) in &files {
        say!("  {}", p.strip_prefix(&root).unwrap_or(p).display());
    }
    say!("Next: edit aircraft.toml and geometry.toml, then `x2c import TORNADO_DIR --out {}`", root.display());
    Ok(0)
}
