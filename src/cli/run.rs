//! `x2c run`: scripted, headless runs, as fast as the CPU allows.

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use x2c::io::read::maneuver::ManeuverFile;
use x2c::io::sink::events::EventLog;
use x2c::io::sink::record::Recorder;
use x2c::package::Package;
use x2c::package::write::write_file_atomic;
use x2c::session::batch::{self, RunResult};
use x2c::session::{RunSummary, Scripted, Session, Sink, Sinks, start_point};
use x2c::sim::aero::Variable;
use x2c::sim::aircraft::Aircraft;
use x2c::sim::engine::SimConfig;
use x2c::units;

/// Run a scripted manoeuvre and record the time history as CSV.
///
/// The manoeuvre file (TOML) gives steps, doublets, pulses and ramps on any control (the
/// surfaces, throttle, brake, steer), at a time or when a condition first holds (an airspeed,
/// a height above the ground, touchdown, lift-off), or replays a CSV of inputs. It starts from
/// trim (at --tas-kts/--alt-ft, default the package's initial conditions), from the package's
/// initial conditions (`start = "initial"`, the thesis's uncommanded case), parked on the
/// runway (`start = "runway"`) or trimmed on an approach (`start = "approach"`). --maneuver
/// also takes the name of a manoeuvre shipped in the package's maneuvers/ folder. The CSV
/// header names every column with its unit; the same inputs give a byte-identical file.
///
/// Touchdown, lift-off, stopping and crashes are printed (and with --events written to a
/// CSV). A crash (a wheel touching faster than [ground] max_sink_rate, a structural point
/// touching, the gear overloaded) ends the run: the record stops there and x2c exits 1.
///
/// Moving air: a manoeuvre's [environment] and [[gust]] sections, or --turbulence, --w20-kts,
/// --seed, --shear and --gust over them: MIL-F-8785C's Dryden turbulence (or von Karman), its
/// 1-cosine gusts and its wind shear. The record then has the gust and total wind columns.
///
/// --batch PLAN runs many cases in parallel and writes one summary row per run; a plan's
/// [dispersion] makes it a Monte-Carlo study (each run's seed and draws in its row, their
/// statistics in OUT-stats.csv; --only NAME flies one run again with its time history).
///
/// Examples:
///
///   x2c run --maneuver elevator-doublet --out run.csv
///
///   x2c run --maneuver uncommanded --duration 30 --out glide.csv
///
///   x2c run --maneuver stall --out stall.csv
///
///   x2c run --maneuver takeoff --out takeoff.csv --events takeoff-events.csv
///
///   x2c run --maneuver gust --out gust.csv
///
///   x2c run --maneuver elevator-doublet --turbulence moderate --seed 3 --out rough.csv
///
///   x2c run --batch aircraft/x2c/plans/monte-carlo.toml --out mc.csv
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    package: super::PackageArg,
    /// Manoeuvre file, or the name of one in PACKAGE/maneuvers (default: hold trim).
    #[arg(long)]
    maneuver: Option<String>,
    /// Duration (s) (default: the manoeuvre's, else 30).
    #[arg(long)]
    duration: Option<f64>,
    /// Output CSV (or the summary CSV with --batch).
    #[arg(long, default_value = "run.csv")]
    out: PathBuf,
    /// Overwrite the output.
    #[arg(long)]
    force: bool,
    /// Integration step (s).
    #[arg(long, default_value_t = 1.0 / 120.0)]
    dt: f64,
    /// Record every N-th step.
    #[arg(long, default_value_t = 1)]
    every: u64,
    /// Also write the events (touchdown, lift-off, crash ...) to this CSV (they are printed
    /// anyway, and their codes are in the record's `event_code` column).
    #[arg(long, value_name = "FILE")]
    events: Option<PathBuf>,
    /// Where to trim when the manoeuvre starts from trim.
    #[command(flatten)]
    condition: super::ConditionArgs,
    /// TOML plan of runs: `[[run]]` tables with name, maneuver, duration_s, tas_kts (or tas_mps),
    /// alt_ft (or alt_m), wind_ned_mps and environment; an `[environment]` for all runs; a
    /// `[dispersion]` (Monte-Carlo: count, seed, distributions on mass, c.g., CD0, inertia,
    /// wind and the start, the outputs' statistics, written to OUT-stats.csv).
    #[arg(long, value_name = "PLAN")]
    batch: Option<PathBuf>,
    /// With --batch: fly only the run of this name (a dispersed run's copies are NAME#0,
    /// NAME#1 ...) with the same seed and draws, and write its time history to --out.
    #[arg(long, value_name = "NAME", requires = "batch")]
    only: Option<String>,
    /// Fly with the package's stability augmentation (its [sas] gains): pitch and yaw
    /// dampers and a roll-attitude hold to wings level, added to the commands each step.
    #[arg(long)]
    sas: bool,
    #[command(flatten)]
    env: super::EnvArgs,
}

fn print_summary(s: &RunSummary, stalls: bool) {
    let d = f64::to_degrees;
    println!(
        "  {:.2} s in {} steps: final altitude {:.1} ft, TAS {:.2} kt; max |alpha| {:.2} deg, |beta| {:.2} deg, |phi| {:.2} deg",
        s.t_end_s,
        s.steps,
        s.final_altitude_m / units::M_PER_FT,
        s.final_tas_mps / units::MPS_PER_KT,
        d(s.max_abs_alpha_rad),
        d(s.max_abs_beta_rad),
        d(s.max_abs_phi_rad)
    );
    for (v, t) in Variable::ALL.iter().zip(s.out_of_range_s) {
        if t > 0.0 {
            let past = match v {
                Variable::Alpha | Variable::Beta if stalls => "the stall model past it",
                _ => "extrapolated",
            };
            println!("  {} was outside its table for {t:.2} s ({past})", v.name());
        }
    }
}

/// Prints each event as it happens.
struct PrintEvents;

impl Sink for PrintEvents {
    fn sample(&mut self, _s: &x2c::sim::engine::Sample) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, e: &x2c::session::Event) -> std::io::Result<()> {
        println!("  {e}");
        Ok(())
    }
}

fn bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()));
    bar
}

pub fn run(a: RunArgs) -> Result<u8> {
    if !(a.dt > 0.0 && a.dt <= 0.1) {
        bail!("--dt {}: must be in (0, 0.1] s", a.dt);
    }
    let pkg = super::load_package(a.package.package.as_deref())?;
    let ac = super::load_aircraft(&pkg)?;
    super::guard_overwrite(&a.out, a.force)?;
    let mut cfg = SimConfig { dt_s: a.dt, env: a.env.environment(&ac)?, ..SimConfig::default() };
    let cli_air = a.env.air()?;
    let gusts = a.env.gusts()?;
    if let Some(plan) = &a.batch {
        if a.sas {
            bail!("--sas flies a single run; a batch plan's runs fly without it");
        }
        return run_batch(&pkg, &ac, cfg, (&cli_air, &gusts), plan, &a);
    }
    let m = match &a.maneuver {
        Some(n) => pkg.maneuver(n)?,
        None => ManeuverFile::hold_trim(),
    };
    let duration = a.duration.or(m.duration_s).unwrap_or(30.0);
    if !(duration > 0.0 && duration.is_finite()) {
        bail!("--duration must be > 0");
    }
    // the manoeuvre's [environment], the flags over it
    let air = m.air.over(&cli_air);
    cfg.env.set_air(&air);
    let start = start_point(&ac, &cfg, m.start, m.throttle, &a.condition.condition(), m.approach.as_ref())?;
    let name = a.maneuver.clone().unwrap_or_else(|| "trim hold".into());
    println!("Running {name} on {} for {duration} s (dt {:.5} s): {}", ac.name, a.dt, m.description);
    let moving = cfg.env.has_wind() || !gusts.is_empty() || !m.maneuver.gusts.is_empty();
    if moving {
        let n = gusts.len() + m.maneuver.gusts.len();
        println!("  air: {}{}", air.describe(), if n > 0 { format!("; {n} discrete gust(s)") } else { String::new() });
    }
    let driver = Scripted::new(m.maneuver, start.controls, name);
    let mut session = Session::new(&ac, cfg, start, Box::new(driver)).with_gusts(&gusts);
    if let Some(sas) = super::sas(&ac, a.sas)? {
        println!("  {}", x2c::sim::control::Controller::describe(&sas));
        session = session.with_controller(Box::new(sas));
    }
    let progress = bar((duration * 1000.0) as u64, "  {bar:30} {percent}% {eta}");
    if duration / a.dt < 200_000.0 {
        progress.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    // streamed into a temporary file beside the output, renamed into place at the end
    let mut rec = Recorder::with_wind(super::staged(&a.out)?, &ac, moving)?;
    if let Some(p) = &a.events {
        super::guard_overwrite(p, a.force)?;
    }
    let mut log = EventLog::new(Vec::new())?;
    let mut print = PrintEvents;
    let summary = {
        let mut sinks = Sinks::new().with(&mut rec).with(&mut log).with(&mut print);
        let s = session.run(duration, a.every, &mut sinks, &mut |t| progress.set_position((t * 1000.0) as u64));
        if let Some(e) = sinks.take_error() {
            return Err(anyhow::Error::new(e).context(format!("writing {}", a.out.display())));
        }
        s
    };
    progress.finish_and_clear();
    if let Some(p) = &a.events {
        write_file_atomic(p, &String::from_utf8_lossy(&log.finish()?))?;
    }
    let rows = rec.rows();
    super::persist(rec.finish().with_context(|| format!("writing {}", a.out.display()))?, &a.out)?;
    match summary {
        Ok(s) => {
            print_summary(&s, ac.aero.stall.is_some());
            println!("Wrote {} ({rows} rows)", a.out.display());
            Ok(0)
        }
        Err(e) => {
            println!("Wrote {} up to t = {:.2} s, where the run stopped", a.out.display(), e.t_s());
            eprintln!("x2c: {e}");
            Ok(1)
        }
    }
}

fn run_batch(
    pkg: &Package,
    ac: &Aircraft,
    cfg: SimConfig,
    cli: (&x2c::sim::wind::AirSettings, &[x2c::sim::wind::TimedGust]),
    plan_path: &Path,
    a: &RunArgs,
) -> Result<u8> {
    let (out, force, only) = (a.out.as_path(), a.force, a.only.as_ref());
    let text = std::fs::read_to_string(plan_path).with_context(|| format!("cannot read {}", plan_path.display()))?;
    let plan = batch::parse_plan(plan_path, &text)?;
    let runner = batch::Batch::new(pkg, ac, cfg, &plan, cli.0, cli.1)?;
    if let Some(name) = only {
        // one run again, alone, with its time history
        let Some(r) = plan.runs.iter().find(|r| &r.name == name) else {
            bail!("{}: no run named `{name}` (a dispersed run's copies are NAME#0, NAME#1 ...)", plan_path.display());
        };
        let j = match runner.job(r) {
            Ok(j) => j,
            Err((why, d)) => {
                eprintln!("x2c: run `{name}` (seed {}) could not start: {why}", d.seed);
                return Ok(1);
            }
        };
        let run_ac = j.aircraft.as_deref().unwrap_or(ac);
        println!("Flying run `{}` of {} alone: seed {}", j.name, plan_path.display(), j.draws.seed);
        let moving = j.config.env.has_wind() || !j.gusts.is_empty() || !j.driver.maneuver.gusts.is_empty();
        let mut session =
            Session::new(run_ac, j.config, j.start.clone(), Box::new(j.driver.clone())).with_gusts(&j.gusts);
        let mut rec = Recorder::with_wind(Vec::new(), run_ac, moving)?;
        let outcome = session.run(j.duration_s, 1, &mut rec, &mut |_| {});
        let rows = rec.rows();
        write_file_atomic(out, &String::from_utf8_lossy(&rec.finish()?))?;
        println!("Wrote {} ({rows} rows)", out.display());
        return Ok(match outcome {
            Ok(s) => {
                print_summary(&s, run_ac.aero.stall.is_some());
                0
            }
            Err(e) => {
                eprintln!("x2c: {e}");
                1
            }
        });
    }
    let stats_out = plan.dispersion.as_ref().map(|_| stats_path(out));
    if let Some(p) = &stats_out {
        super::guard_overwrite(p, force)?;
    }
    let progress = bar(plan.runs.len() as u64, "  runs {bar:30} {pos}/{len} {eta}");
    let results: Vec<RunResult> = runner.run(&|| progress.inc(1));
    progress.finish_and_clear();
    write_file_atomic(out, &batch::summary_csv(&plan, &results))?;
    let failed = results.iter().filter(|r| r.outcome.is_err()).count();
    let no_start: Vec<&RunResult> =
        results.iter().filter(|r| matches!(r.outcome, Err(batch::RunStop::NoStart(_)))).collect();
    for r in no_start.iter().take(5) {
        if let Err(e) = &r.outcome {
            println!("  run `{}` (seed {}) {e}", r.name, r.draws.seed);
        }
    }
    if no_start.len() > 5 {
        println!("  ... and {} more runs that could not start (stop = no-start in the summary)", no_start.len() - 5);
    }
    println!(
        "{} runs, {failed} stopped (diverged, crashed or could not start); summary in {}",
        results.len(),
        out.display()
    );
    if let (Some(d), Some(stats_path)) = (&plan.dispersion, &stats_out) {
        let stats = batch::statistics(&results, &d.outputs, &d.percentiles);
        write_file_atomic(stats_path, &batch::statistics_csv(&stats, &d.percentiles))?;
        println!("Statistics over the {} runs that finished ({}):", results.len() - failed, stats_path.display());
        let ps: Vec<String> = d.percentiles.iter().map(|p| format!("p{p}")).collect();
        println!(
            "  {:<20} {:>10} {:>10} {}",
            "output",
            "mean",
            "sd",
            ps.iter().map(|p| format!("{p:>10}")).collect::<String>()
        );
        for s in &stats {
            let pv: String = s.percentiles.iter().map(|(_, v)| format!("{v:>10.3}")).collect();
            println!("  {:<20} {:>10.3} {:>10.3} {pv}", s.output, s.mean, s.sd);
        }
    }
    Ok(if failed > 0 { 1 } else { 0 })
}

/// The statistics file beside a summary: `summary.csv` -> `summary-stats.csv`.
fn stats_path(out: &Path) -> PathBuf {
    let stem = out.file_stem().map_or_else(|| "summary".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}-stats.csv"))
}
