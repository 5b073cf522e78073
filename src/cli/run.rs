//! `x2c run`: scripted, headless runs, as fast as the CPU allows.

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use x2c::batch::{self, RunResult};
use x2c::flight::{Sink, Sinks};
use x2c::io::read::maneuver::ManeuverFile;
use x2c::io::sink::events::EventLog;
use x2c::io::sink::record::Recorder;
use x2c::package::Package;
use x2c::session::RunSummary;
use x2c::session::setup::{DEFAULT_DURATION_S, FlightSpec, HOLD_TRIM, Overrides, prepare};
use x2c::sim::models::aero::Variable;
use x2c::sim::models::aircraft::Aircraft;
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
/// --shard I/N flies one shard of the plan (`x2c merge` joins the shards into the unsharded
/// summary, `x2c slurm` writes them as a Slurm job array); a killed batch started again resumes
/// from OUT.partial. A run that crashes is a result: the batch exits 0.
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
///
///   x2c run --batch aircraft/x2c/plans/monte-carlo.toml --shard 0/4 --out shard-0.csv
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    package: super::PackageArg,
    /// Manoeuvre file, or the name of one in PACKAGE/maneuvers (default: hold trim).
    #[arg(long)]
    maneuver: Option<String>,
    /// Duration (s) (default: the manoeuvre's, else 30).
    #[arg(long, value_parser = super::duration_s)]
    duration: Option<f64>,
    /// Output CSV (or the summary CSV with --batch).
    #[arg(long, default_value = "run.csv")]
    out: PathBuf,
    /// Overwrite the output.
    #[arg(long)]
    force: bool,
    /// Integration step (s).
    #[arg(long, default_value_t = 1.0 / 120.0, value_parser = super::step_s)]
    dt: f64,
    /// Record every N-th step.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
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
    #[arg(long, value_name = "PLAN", conflicts_with_all = ["tas_kts", "tas_mps", "alt_ft", "alt_m", "duration", "maneuver"])]
    batch: Option<PathBuf>,
    /// With --batch: fly only the run of this name (a dispersed run's copies are NAME#0,
    /// NAME#1 ...) with the same seed and draws, and write its time history to --out.
    #[arg(long, value_name = "NAME", requires = "batch")]
    only: Option<String>,
    /// With --batch: fly only shard I of N, the runs whose index k (from 0, in plan order) has
    /// k mod N = I, and write their summary (`x2c merge` joins the shards; `x2c slurm` writes a
    /// job array of them). A run's result depends only on the plan and k. A killed shard started
    /// again resumes from OUT.partial, skipping the runs it finished.
    #[arg(long, value_name = "I/N", requires = "batch", conflicts_with = "only")]
    shard: Option<String>,
    /// With --batch: also write every run's time history (the record's columns, after `run`,
    /// its index, and `name`) to this Parquet file, one per shard, for pandas, polars or DuckDB.
    /// Needs an x2c built with `--features parquet`.
    #[arg(long, value_name = "FILE", requires = "batch", conflicts_with = "only")]
    histories: Option<PathBuf>,
    /// Fly with the package's stability augmentation (its [sas] gains): pitch and yaw
    /// dampers and a roll-attitude hold to wings level, added to the commands each step.
    #[arg(long)]
    sas: bool,
    #[command(flatten)]
    env: super::EnvArgs,
}

fn print_summary(s: &RunSummary, stalls: bool) {
    let d = f64::to_degrees;
    say!(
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
            say!("  {} was outside its table for {t:.2} s ({past})", v.name());
        }
    }
}

/// Prints each event as it happens.
struct PrintEvents;

impl Sink for PrintEvents {
    fn sample(&mut self, _s: &x2c::sim::engine::Sample) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, e: &x2c::flight::Event) -> std::io::Result<()> {
        say!("  {e}");
        Ok(())
    }
}

fn bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    bar.set_style(ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()));
    bar
}

pub fn run(a: RunArgs) -> Result<u8> {
    let pkg = super::load_package(a.package.package.as_deref())?;
    let ac = super::load_aircraft(&pkg)?;
    super::guard_overwrite(&a.out, a.force)?;
    let o = a.env.flight(&a.condition, Some(a.dt), a.duration)?;
    match &a.batch {
        Some(_) if a.sas => bail!("--sas flies a single run; a batch plan's runs fly without it"),
        Some(plan) => run_batch(&pkg, &ac, o, plan, &a),
        None => run_one(&pkg, &ac, &o, &a),
    }
}

/// One scripted run (`--maneuver`, or holding trim), recorded to `--out`.
fn run_one(pkg: &Package, ac: &Aircraft, o: &Overrides, a: &RunArgs) -> Result<u8> {
    let (name, m) = match &a.maneuver {
        Some(n) => (n.as_str(), pkg.maneuver(n)?),
        None => (HOLD_TRIM, ManeuverFile::hold_trim()),
    };
    let p = prepare(ac, &FlightSpec { maneuver: Some((name, &m)), ..FlightSpec::default() }, o)?;
    let duration = p.duration_s.unwrap_or(DEFAULT_DURATION_S);
    say!("Running {} on {} for {duration} s (dt {:.5} s): {}", p.name, ac.name, p.config.dt_s, m.description);
    p.resolved.iter().for_each(|n| say!("  {n}"));
    let moving = p.moving_air();
    if moving {
        let n = p.gust_count();
        say!("  air: {}{}", p.air.describe(), if n > 0 { format!("; {n} discrete gust(s)") } else { String::new() });
    }
    let Some(mut session) = p.scripted_session(ac) else {
        bail!("internal: a scripted run without its script");
    };
    if let Some(sas) = super::sas(ac, a.sas)? {
        say!("  {}", x2c::sim::models::control::Controller::describe(&sas));
        session = session.with_controller(Box::new(sas));
    }
    let progress = bar((duration * 1000.0) as u64, "  {bar:30} {percent}% {eta}");
    if duration / a.dt < 200_000.0 {
        progress.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    // streamed into a temporary file beside the output, renamed into place at the end
    let mut rec = Recorder::with_wind(super::staged(&a.out, a.force)?, ac, moving)?;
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
    p.never_fired(&session).iter().for_each(|w| say!("  warning: {w}"));
    if let Some(p) = &a.events {
        super::write_output(p, log.finish()?, a.force)?;
    }
    let rows = rec.rows();
    rec.finish().with_context(|| format!("writing {}", a.out.display()))?.commit()?;
    Ok(report_run(&a.out, rows, &summary.map_err(batch::RunStop::Stopped), ac))
}

/// Prints how a recorded run ended: 0 when it finished, 1 when it stopped.
fn report_run(out: &Path, rows: u64, outcome: &Result<RunSummary, batch::RunStop>, ac: &Aircraft) -> u8 {
    match outcome {
        Ok(s) => {
            print_summary(s, ac.aero.stall.is_some());
            say!("Wrote {} ({rows} rows)", out.display());
            0
        }
        Err(e) => {
            say!("Wrote {} up to t = {:.2} s, where the run stopped", out.display(), e.t_s());
            eprintln!("x2c: {e}");
            1
        }
    }
}

fn run_batch(pkg: &Package, ac: &Aircraft, o: Overrides, plan_path: &Path, a: &RunArgs) -> Result<u8> {
    let text = std::fs::read_to_string(plan_path).with_context(|| format!("cannot read {}", plan_path.display()))?;
    let plan = batch::parse_plan(plan_path, &text)?;
    let runner = batch::Batch::new(pkg, ac, &plan, &o)?;
    if let Some(name) = &a.only {
        return run_alone(&runner, &plan, name, a);
    }
    let (out, force) = (a.out.as_path(), a.force);
    let shard = match &a.shard {
        Some(s) => batch::Shard::parse(s).map_err(|e| anyhow::anyhow!("--shard {e}"))?,
        None => batch::Shard::WHOLE,
    };
    // a shard writes no statistics: `x2c merge` does, from all the shards
    let stats_out = plan.dispersion.as_ref().filter(|_| shard.count == 1).map(|_| batch::stats::stats_path(out));
    if let Some(p) = &stats_out {
        super::guard_overwrite(p, force)?;
    }
    if let Some(h) = &a.histories {
        super::guard_overwrite(h, force)?;
        if cfg!(not(feature = "parquet")) {
            bail!(
                "--histories needs an x2c built with the parquet feature: cargo build --release --features parquet (it compiles Apache Arrow and Parquet: minutes on two cores)"
            );
        }
    }
    let done = resume(&runner, shard, a)?;
    // the journal: each finished run's row as it comes, so that a killed shard resumes
    let journal = batch::Journal::start(&runner, out, shard, &done.rows)?;
    let finished: std::collections::HashSet<usize> = done.rows.iter().map(|r| r.index).collect();
    let todo = plan.runs.iter().filter(|r| shard.holds(r.index) && !finished.contains(&r.index)).count();
    let progress = bar(todo as u64, "  runs {bar:30} {pos}/{len} {eta}");
    let append = |r: &RunResult| {
        journal.append(&runner.row(r));
        progress.inc(1);
    };
    let results: Vec<RunResult> = match &a.histories {
        None => runner.run(shard, &|k| finished.contains(&k), &append),
        #[cfg(feature = "parquet")]
        Some(path) => histories(&runner, shard, &finished, path, &append)?,
        // refused above, before anything was written
        #[cfg(not(feature = "parquet"))]
        Some(_) => bail!("--histories needs the parquet feature"),
    };
    progress.finish_and_clear();
    let mut rows = done.rows;
    rows.extend(results.iter().map(|r| runner.row(r)));
    super::write_output(out, batch::summary_text(&runner.tag(shard), &runner.header(), &mut rows), force)?;
    journal.finish()?;
    report_batch(&rows, &results, shard, out);
    if let (Some(d), Some(stats_path)) = (&plan.dispersion, &stats_out) {
        let stats = batch::statistics_of_rows(&runner.header(), &rows, &d.outputs, &d.percentiles);
        super::write_output(stats_path, batch::statistics_csv(&stats, &d.percentiles), force)?;
        let finished = rows.iter().filter(|r| r.ok).count();
        say!("Statistics over the {finished} runs that finished ({}):", stats_path.display());
        print_statistics(&stats, &d.percentiles);
    }
    Ok(0)
}

/// `--only NAME`: one run of the plan again, alone, with its time history in `--out`.
fn run_alone(runner: &batch::Batch<'_>, plan: &batch::Plan, name: &str, a: &RunArgs) -> Result<u8> {
    let Some(r) = plan.runs.iter().find(|r| r.name == name) else {
        bail!("{}: no run named `{name}` (a dispersed run's copies are NAME#0, NAME#1 ...)", plan.path.display());
    };
    let j = match runner.job(r) {
        Ok(j) => j,
        Err((why, d)) => {
            eprintln!("x2c: run `{name}` (seed {}) could not start: {why}", d.seed);
            return Ok(1);
        }
    };
    let run_ac = j.aircraft.as_deref().unwrap_or(runner.aircraft());
    say!("Flying run `{}` of {} alone: seed {}", j.name, plan.path.display(), j.draws.seed);
    let mut rec = Recorder::with_wind(Vec::new(), run_ac, j.moving_air)?;
    let result = batch::fly_into(runner.aircraft(), &j, &mut rec, 1);
    let rows = rec.rows();
    super::write_output(&a.out, rec.finish()?, a.force)?;
    Ok(report_run(&a.out, rows, &result.outcome, run_ac))
}

/// The rows of `OUT.partial` that check as this batch's (none with `--force`, or with
/// `--histories`, which flies every run again), each refused row named in a warning.
fn resume(runner: &batch::Batch<'_>, shard: batch::Shard, a: &RunArgs) -> Result<batch::Resumed> {
    let Some(mut resumed) = (if a.force { None } else { batch::Journal::read(runner, &a.out, shard)? }) else {
        return Ok(batch::Resumed::default());
    };
    let journal = batch::journal::journal_path(&a.out);
    for (line, why) in &resumed.refused {
        eprintln!("x2c: warning: {}:{line}: a damaged row ({why}): its run is flown again", journal.display());
    }
    say!("Resuming {}: {} of its runs are done", journal.display(), resumed.rows.len());
    if a.histories.is_some() && !resumed.rows.is_empty() {
        say!("  with --histories they are flown again for their time histories (a Parquet file cannot be appended to)");
        resumed.rows.clear();
    }
    Ok(resumed)
}

/// Prints a finished batch: the runs that could not start (the first five), and the count.
fn report_batch(rows: &[batch::Row], results: &[RunResult], shard: batch::Shard, out: &Path) {
    let stopped = rows.iter().filter(|r| !r.ok).count();
    let no_start: Vec<&RunResult> =
        results.iter().filter(|r| matches!(r.outcome, Err(batch::RunStop::NoStart(_)))).collect();
    for r in no_start.iter().take(5) {
        if let Err(e) = &r.outcome {
            say!("  run `{}` (seed {}) {e}", r.name, r.draws.seed);
        }
    }
    if no_start.len() > 5 {
        say!("  ... and {} more runs that could not start (stop = no-start in the summary)", no_start.len() - 5);
    }
    let of = if shard.count > 1 { format!(" of shard {shard}") } else { String::new() };
    say!(
        "{} run{}{of}, {stopped} stopped (diverged, crashed or could not start); summary in {}",
        rows.len(),
        if rows.len() == 1 { "" } else { "s" },
        out.display()
    );
}

/// The shard's runs not yet `finished` with their time histories, written in run order to the
/// Parquet file `path` (atomically); `append` gets each result.
#[cfg(feature = "parquet")]
fn histories(
    runner: &batch::Batch<'_>,
    shard: batch::Shard,
    finished: &std::collections::HashSet<usize>,
    path: &Path,
    append: &dyn Fn(&RunResult),
) -> Result<Vec<RunResult>> {
    use x2c::io::sink::parquet::HistoriesWriter;
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let tmp = tempfile::NamedTempFile::new_in(dir).with_context(|| format!("cannot write in {}", dir.display()))?;
    let mut writer = HistoriesWriter::new(std::io::BufWriter::new(tmp.reopen()?), &runner.history_columns())?;
    let results = runner.run_recorded(shard, &|k| finished.contains(&k), &mut |r, h| {
        append(r);
        writer.write(r.index, &r.name, h)
    })?;
    std::io::Write::flush(&mut writer.finish()?)?;
    tmp.persist(path).with_context(|| format!("cannot write {}", path.display()))?;
    say!("Wrote the time histories to {}", path.display());
    Ok(results)
}

/// The statistics as a table on the terminal.
pub(super) fn print_statistics(stats: &[batch::Statistic], percentiles: &[f64]) {
    let ps: Vec<String> = percentiles.iter().map(|p| format!("p{p}")).collect();
    say!(
        "  {:<20} {:>10} {:>10} {}",
        "output",
        "mean",
        "sd",
        ps.iter().map(|p| format!("{p:>10}")).collect::<String>()
    );
    for s in stats {
        let pv: String = s.percentiles.iter().map(|(_, v)| format!("{v:>10.3}")).collect();
        say!("  {:<20} {:>10.3} {:>10.3} {pv}", s.output, s.mean, s.sd);
    }
}
