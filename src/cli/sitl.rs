//! `x2c sitl`: x2c as the physics of an autopilot in software-in-the-loop.

use anyhow::{Context, Result, bail};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use x2c::session::sitl::{ArduPilot, serve_udp};
use x2c::session::{StartKind, start_point};
use x2c::sim::engine::SimConfig;

/// Fly the aircraft under an autopilot's software-in-the-loop simulation.
///
/// `x2c sitl ardupilot` is ArduPilot SITL's JSON physics back-end: it listens on UDP (default
/// 127.0.0.1:9002), and for each servo packet SITL sends (16 or 32 channels) it steps the flight
/// 1/frame_rate and answers with one JSON line (time, IMU rates and specific force, position,
/// velocity, attitude quaternion, airspeed), in lockstep. A restarted SITL (its frame count back
/// to 0) restarts the flight. The servos are the package's [[servo]] channels, by default
/// ArduPlane's: SERVO1 aileron, SERVO2 elevator, SERVO3 throttle, SERVO4 rudder (1100..1900 us
/// about 1500, throttle 1000..2000).
///
/// Then, in ArduPilot's tree: sim_vehicle.py -v ArduPlane --model JSON:127.0.0.1
///
/// Example: x2c sitl ardupilot --start air
#[derive(Debug, clap::Args)]
pub struct SitlArgs {
    /// The autopilot.
    #[arg(value_enum)]
    autopilot: AutopilotArg,
    #[command(flatten)]
    package: super::PackageArg,
    /// Where to listen (loopback by default; a wider address must be given explicitly).
    #[arg(long, default_value = "127.0.0.1:9002")]
    listen: std::net::SocketAddr,
    /// Start parked on the runway (the default for an aircraft with landing gear) or trimmed
    /// in the air (at --tas-kts/--alt-ft, default the package's initial conditions).
    #[arg(long, value_enum)]
    start: Option<StartArg>,
    /// Stop after this much flight time (s) (default: until Ctrl-C).
    #[arg(long)]
    duration: Option<f64>,
    #[command(flatten)]
    condition: super::ConditionArgs,
    #[command(flatten)]
    env: super::EnvArgs,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum AutopilotArg {
    Ardupilot,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum StartArg {
    Air,
    Runway,
}

pub fn run(a: SitlArgs) -> Result<u8> {
    let AutopilotArg::Ardupilot = a.autopilot;
    if let Some(d) = a.duration {
        if !(d > 0.0 && d.is_finite()) {
            bail!("--duration must be > 0");
        }
    }
    let pkg = super::load_package(a.package.package.as_deref())?;
    let ac = super::load_aircraft(&pkg)?;
    let cfg = SimConfig { env: a.env.environment(&ac)?, ..SimConfig::default() };
    let kind = match a.start {
        Some(StartArg::Air) => StartKind::Trim,
        Some(StartArg::Runway) => StartKind::Runway,
        None if ac.ground.contacts.is_empty() => StartKind::Trim,
        None => StartKind::Runway,
    };
    let start = start_point(&ac, &cfg, kind, None, &a.condition.condition(), None)?;
    let socket = std::net::UdpSocket::bind(a.listen).with_context(|| format!("cannot listen on {}", a.listen))?;
    socket.set_read_timeout(Some(std::time::Duration::from_millis(100)))?;
    println!(
        "x2c is ArduPilot SITL's physics for {} on udp://{} (JSON back-end; ArduPlane's servo channels 1-4). Waiting for SITL ...",
        ac.name,
        socket.local_addr()?
    );
    let stop = Arc::new(AtomicBool::new(false));
    let q = stop.clone();
    let _ = ctrlc::set_handler(move || q.store(true, Ordering::SeqCst));
    let mut ap = ArduPilot::new(&ac, cfg, start, ac.servos.clone());
    let served =
        serve_udp(&socket, &mut ap, &mut x2c::session::NoSink, a.duration, &stop, &mut |w| eprintln!("x2c: {w}"))?;
    println!("Answered {} packets; flight time {:.3} s", served.replies, served.t_end_s);
    Ok(0)
}
