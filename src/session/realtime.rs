//! Real-time flight: the session's steps paced to the wall clock (the thesis's
//! simulation-pace block), the pilot's keys, and the statistics that show how well it kept up.
//!
//! [`fly`] is the loop of `x2c fly`. It only decides *when* the session steps; the steps are
//! [`Session::step`]'s, so a flight records exactly what `x2c run` records for the same inputs.
//!
//! Frame k is due at `t0 + k dt` on the wall clock: the loop sleeps until then, so the sim
//! clock never runs ahead, and a late frame does not push later ones back (no accumulated
//! drift). A frame is an *overrun* when its work ends after the next frame was due; the loop
//! then catches up by running the late frames back to back. When it falls behind by more than
//! `max_lag` (the machine stalled, the process was stopped), it gives up catching up, counts a
//! *slip* and re-bases the schedule on the present. Pauses re-base the schedule too, so paused
//! time is not counted as lag.

use super::{Event, Session, Sink, Stop};
pub use crate::pilot::keyboard::Action;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Where the time comes from: the wall clock in flight, a fake one in tests.
pub trait Clock {
    /// Time since an arbitrary fixed start.
    fn now(&self) -> Duration;
    /// Returns at `t` or soon after.
    fn sleep_until(&self, t: Duration);
}

impl<C: Clock + ?Sized> Clock for &C {
    fn now(&self) -> Duration {
        (**self).now()
    }
    fn sleep_until(&self, t: Duration) {
        (**self).sleep_until(t)
    }
}

/// The monotonic wall clock. Sleeps with the OS until 0.25 ms before the deadline (a Linux
/// sleep typically overshoots by under 0.1 ms), then spins until it passes. Spinning, not
/// yielding: a yield hands the core to any other runnable process (FlightGear) for a whole
/// time slice, several milliseconds.
#[derive(Debug)]
pub struct WallClock {
    start: std::time::Instant,
}

impl Default for WallClock {
    fn default() -> Self {
        WallClock { start: std::time::Instant::now() }
    }
}

impl Clock for WallClock {
    fn now(&self) -> Duration {
        self.start.elapsed()
    }
    fn sleep_until(&self, t: Duration) {
        let spin = Duration::from_micros(250);
        loop {
            let now = self.now();
            if now >= t {
                return;
            }
            let left = t - now;
            if left > spin {
                std::thread::sleep(left - spin);
            } else {
                std::hint::spin_loop();
            }
        }
    }
}

/// How the real-time loop's thread is scheduled.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LoopPriority {
    /// Ahead of ordinary threads: SCHED_FIFO at [`LOOP_RT_PRIORITY`] on Linux and the other
    /// Unixes, "time critical" on Windows. Its wake-ups then preempt a busy FlightGear.
    RealTime,
    /// As the OS gave it (the caller asked for nothing else, or the OS refused).
    Normal {
        /// Why it is not real time.
        why: String,
    },
}

/// The loop's SCHED_FIFO priority (1..99 on Linux): above ordinary threads and below the
/// kernel's own interrupt threads (50).
pub const LOOP_RT_PRIORITY: u8 = 40;

impl LoopPriority {
    /// One line for the flight's report.
    pub fn describe(&self) -> String {
        match self {
            LoopPriority::RealTime => {
                if cfg!(windows) {
                    "loop thread at time-critical priority".into()
                } else {
                    format!("loop thread real-time (SCHED_FIFO {LOOP_RT_PRIORITY})")
                }
            }
            LoopPriority::Normal { why } => format!("loop thread at normal priority ({why})"),
        }
    }
}

/// Asks the OS to run the calling thread ahead of ordinary ones, so that a display rendering
/// on the same cores cannot delay its frames. Unix needs the permission for it (root,
/// CAP_SYS_NICE, or an rtprio limit such as `@audio - rtprio 95` in
/// /etc/security/limits.conf); without it the thread stays as it was and the reason is returned.
pub fn raise_loop_priority() -> LoopPriority {
    use thread_priority::{ThreadPriority, ThreadPriorityValue};
    #[cfg(unix)]
    let r = {
        use thread_priority::unix::{
            RealtimeThreadSchedulePolicy, ThreadSchedulePolicy, set_thread_priority_and_policy, thread_native_id,
        };
        match ThreadPriorityValue::try_from(LOOP_RT_PRIORITY) {
            Ok(v) => set_thread_priority_and_policy(
                thread_native_id(),
                ThreadPriority::Crossplatform(v),
                ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo),
            ),
            Err(_) => Err(thread_priority::Error::Priority("out of range")),
        }
    };
    #[cfg(not(unix))]
    let r = thread_priority::set_current_thread_priority(ThreadPriority::Max);
    match r {
        Ok(()) => LoopPriority::RealTime,
        // EPERM
        Err(thread_priority::Error::OS(1)) => LoopPriority::Normal {
            why: "real-time scheduling not permitted: run as root, grant CAP_SYS_NICE, or set an rtprio limit".into(),
        },
        Err(e) => LoopPriority::Normal { why: format!("real-time scheduling refused: {e}") },
    }
}

/// A clock that moves only when told: [`Clock::sleep_until`] jumps to the deadline plus a set
/// lateness, and work is simulated with [`ManualClock::advance`]. For tests of the real-time
/// loop that must not depend on the machine's load, and to step it as fast as possible.
#[derive(Debug, Default)]
pub struct ManualClock {
    now: std::cell::Cell<Duration>,
    late: std::cell::Cell<Duration>,
}

impl ManualClock {
    /// A clock at zero that wakes `late` after each deadline.
    pub fn new(late: Duration) -> ManualClock {
        ManualClock { now: std::cell::Cell::new(Duration::ZERO), late: std::cell::Cell::new(late) }
    }

    /// Moves the clock on by `d` (work being done).
    pub fn advance(&self, d: Duration) {
        self.now.set(self.now.get() + d);
    }

    /// Sets the lateness of every later wake-up.
    pub fn set_late(&self, late: Duration) {
        self.late.set(late);
    }
}

impl Clock for ManualClock {
    fn now(&self) -> Duration {
        self.now.get()
    }
    fn sleep_until(&self, t: Duration) {
        if t > self.now.get() {
            self.now.set(t + self.late.get());
        }
    }
}

/// A histogram of durations in 10 us bins up to 1 s (larger values go in the last bin, the
/// maximum is kept exactly): fixed memory however long the flight.
#[derive(Clone)]
pub struct Histogram {
    bins: Vec<u64>,
    count: u64,
    max: Duration,
}

const BIN_US: u64 = 10;
const BINS: usize = 100_000;

impl std::fmt::Debug for Histogram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Histogram")
            .field("count", &self.count)
            .field("p50", &self.quantile(0.5))
            .field("p99", &self.quantile(0.99))
            .field("max", &self.max)
            .finish()
    }
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram { bins: vec![0; BINS], count: 0, max: Duration::ZERO }
    }
}

impl Histogram {
    /// Adds a value.
    pub fn add(&mut self, d: Duration) {
        let i = ((d.as_micros() as u64) / BIN_US).min(BINS as u64 - 1) as usize;
        if let Some(b) = self.bins.get_mut(i) {
            *b += 1;
        }
        self.count += 1;
        self.max = self.max.max(d);
    }
    /// Number of values.
    pub fn count(&self) -> u64 {
        self.count
    }
    /// The largest value.
    pub fn max(&self) -> Duration {
        self.max
    }
    /// The `q`-quantile (0..1), to the bin's upper edge (10 us), never above the maximum.
    pub fn quantile(&self, q: f64) -> Duration {
        if self.count == 0 {
            return Duration::ZERO;
        }
        let want = ((q.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, b) in self.bins.iter().enumerate() {
            seen += b;
            if seen >= want {
                return Duration::from_micros((i as u64 + 1) * BIN_US).min(self.max);
            }
        }
        self.max
    }
}

/// What the pacer measured.
#[derive(Debug, Clone, Default)]
pub struct PaceStats {
    /// Frames run.
    pub frames: u64,
    /// Frames whose work ended after the next frame was due.
    pub overruns: u64,
    /// Times the schedule was abandoned and re-based (lag beyond `max_lag`).
    pub slips: u64,
    /// Wake-up lateness: how long after its due time each frame started.
    pub jitter: Histogram,
    /// The largest |wall clock - sim clock| seen at a frame start, with paused time and slips
    /// taken out \[s\].
    pub max_clock_error_s: f64,
}

/// The schedule.
#[derive(Debug)]
pub struct Pacer<C: Clock> {
    clock: C,
    dt: Duration,
    max_lag: Duration,
    base: Duration,
    frame: u64,
    stats: PaceStats,
    paused_at: Option<Duration>,
}

impl<C: Clock> Pacer<C> {
    /// A schedule of frames every `dt` from now; gives up catching up beyond `max_lag`.
    pub fn new(clock: C, dt: Duration, max_lag: Duration) -> Pacer<C> {
        let base = clock.now();
        Pacer { clock, dt, max_lag, base, frame: 0, stats: PaceStats::default(), paused_at: None }
    }

    /// The clock.
    pub fn clock(&self) -> &C {
        &self.clock
    }

    /// Waits until the next frame is due and returns; records its lateness. The caller runs
    /// one simulation step per call.
    pub fn wait(&mut self) {
        let due = self.base + self.offset(self.frame);
        self.clock.sleep_until(due);
        let now = self.clock.now();
        let late = now.saturating_sub(due);
        if late > self.max_lag {
            self.stats.slips += 1;
            // re-base so that this frame is due now
            self.base = now.saturating_sub(self.offset(self.frame));
        } else {
            self.stats.jitter.add(late);
            self.stats.max_clock_error_s = self.stats.max_clock_error_s.max(late.as_secs_f64());
        }
        self.stats.frames += 1;
    }

    /// Called when the frame's work is done: counts an overrun if the next frame is already due.
    pub fn done(&mut self) {
        self.frame += 1;
        let next_due = self.base + self.offset(self.frame);
        if self.clock.now() > next_due {
            self.stats.overruns += 1;
        }
    }

    fn offset(&self, frame: u64) -> Duration {
        Duration::from_secs_f64(self.dt.as_secs_f64() * frame as f64)
    }

    /// Stops the schedule (pause).
    pub fn pause(&mut self) {
        if self.paused_at.is_none() {
            self.paused_at = Some(self.clock.now());
        }
    }

    /// Whether paused.
    pub fn is_paused(&self) -> bool {
        self.paused_at.is_some()
    }

    /// Resumes: the schedule moves on by the paused time.
    pub fn resume(&mut self) {
        if let Some(p) = self.paused_at.take() {
            self.base += self.clock.now().saturating_sub(p);
        }
    }

    /// The statistics so far.
    pub fn stats(&self) -> &PaceStats {
        &self.stats
    }
}

/// The pilot's terminal: keys in, messages out.
pub trait Console {
    /// The actions typed since the last call (never blocks).
    fn actions(&mut self) -> Vec<Action>;
    /// Shows an event to the pilot.
    fn event(&mut self, e: &Event);
    /// Whether a pilot is there to press keys: after a crash the flight then waits for a reset
    /// (`r`) or quit (`q`) instead of ending.
    fn interactive(&self) -> bool {
        false
    }
}

/// A console with no keyboard that shows nothing (scripts, tests).
#[derive(Debug, Default)]
pub struct Quiet {
    /// The events it was shown.
    pub events: Vec<Event>,
}

impl Console for Quiet {
    fn actions(&mut self) -> Vec<Action> {
        Vec::new()
    }
    fn event(&mut self, e: &Event) {
        self.events.push(e.clone());
    }
}

/// How to fly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlyOptions {
    /// Stop after this much flight time \[s\] (None: until quit).
    pub duration_s: Option<f64>,
    /// Flush the sinks this often on the clock (a kill loses at most this much).
    pub flush_every: Duration,
    /// While paused, look for keys this often.
    pub pause_poll: Duration,
}

impl Default for FlyOptions {
    fn default() -> Self {
        FlyOptions { duration_s: None, flush_every: Duration::from_millis(500), pause_poll: Duration::from_millis(20) }
    }
}

/// How a flight went.
#[derive(Debug, Clone)]
pub struct FlyReport {
    /// What the pacer measured.
    pub pace: PaceStats,
    /// Flight time flown \[s\].
    pub flight_time_s: f64,
    /// Resets to the start.
    pub resets: u32,
    /// Input losses.
    pub losses: u32,
    /// What ended the flight, if it did not end by time or by the pilot: a divergence, or a
    /// crash that no reset followed.
    pub stopped: Option<Stop>,
    /// Crashes during the flight (a pilot may reset after one and fly on).
    pub crashes: u32,
}

/// An event goes to the sinks and to the pilot.
struct Both<'x> {
    sinks: &'x mut dyn Sink,
    console: &'x mut dyn Console,
}

impl Sink for Both<'_> {
    fn sample(&mut self, s: &crate::sim::engine::Sample) -> std::io::Result<()> {
        self.sinks.sample(s)
    }
    fn last(&mut self, s: &crate::sim::engine::Sample) -> std::io::Result<()> {
        self.sinks.last(s)
    }
    fn event(&mut self, e: &Event) -> std::io::Result<()> {
        self.console.event(e);
        self.sinks.event(e)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.sinks.flush()
    }
}

/// Flies `session` in real time on `pacer`'s clock until the duration is flown, the pilot
/// quits, `quit` is set (a signal) or the state diverges. Every frame: the pilot's keys, then
/// one [`Session::step`] when it is due; the sinks are flushed every `flush_every`.
pub fn fly<C: Clock>(
    session: &mut Session<'_>,
    pacer: &mut Pacer<C>,
    console: &mut dyn Console,
    sinks: &mut dyn Sink,
    quit: &AtomicBool,
    opts: &FlyOptions,
) -> FlyReport {
    let mut out = Both { sinks, console };
    let mut last_flush = pacer.clock().now();
    let mut stopped: Option<Stop> = None;
    let mut crashes = 0;
    loop {
        if quit.load(Ordering::SeqCst) {
            break;
        }
        if opts.duration_s.is_some_and(|d| session.t_s() >= d - 1e-9) {
            break;
        }
        for act in out.console.actions() {
            match act {
                Action::Quit => quit.store(true, Ordering::SeqCst),
                Action::Pause if stopped.is_some() => {}
                Action::Pause if pacer.is_paused() => {
                    pacer.resume();
                    let _ = out.event(&Event::Resumed { t_s: session.t_s() });
                }
                Action::Pause => {
                    pacer.pause();
                    let _ = out.event(&Event::Paused { t_s: session.t_s() });
                }
                Action::Reset => {
                    session.reset(&mut out);
                    if stopped.take().is_some() {
                        pacer.resume();
                    }
                }
                Action::Key(k) => session.key(k),
            }
        }
        if quit.load(Ordering::SeqCst) {
            break;
        }
        if pacer.is_paused() {
            let now = pacer.clock().now();
            pacer.clock().sleep_until(now + opts.pause_poll);
            continue;
        }
        pacer.wait();
        let stepped = session.step(&mut out, true);
        let now = pacer.clock().now();
        if now.saturating_sub(last_flush) >= opts.flush_every {
            last_flush = now;
            let _ = out.flush();
        }
        pacer.done();
        match stepped {
            Ok(()) => {}
            Err(stop @ Stop::Crash(_)) => {
                crashes += 1;
                session.finish(&mut out);
                let _ = out.flush();
                let waits = out.console.interactive();
                stopped = Some(stop);
                if !waits {
                    break;
                }
                // frozen where it crashed until the pilot resets or quits
                pacer.pause();
            }
            Err(stop) => {
                stopped = Some(stop);
                break;
            }
        }
    }
    if stopped.is_none() {
        session.finish(&mut out);
    }
    let _ = out.flush();
    FlyReport {
        pace: pacer.stats().clone(),
        flight_time_s: session.t_s(),
        resets: session.resets(),
        losses: session.losses(),
        stopped,
        crashes,
    }
}
