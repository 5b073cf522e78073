//! ArduPilot SITL's JSON physics back-end: the servo packets SITL sends (a raw little-endian C
//! struct, 16 or 32 channels), the lockstep rules on their frame counter, and the JSON line x2c
//! answers with. Pure: no sockets here (the session's `sitl` loop owns the socket).
//!
//! Packet (ArduPilot `libraries/SITL/SIM_JSON.h`): `u16 magic` (18458: 16 channels, 29569: 32),
//! `u16 frame_rate` \[Hz\], `u32 frame_count`, `u16 pwm[16 | 32]` \[us\]; 40 or 72 bytes, no padding.
//! A pwm of 0 is a channel SITL does not drive (disarmed, or not yet set up).

use std::fmt;

/// The magic of a 16-channel packet.
pub const MAGIC_16: u16 = 18458;
/// The magic of a 32-channel packet (SERVO_32_ENABLE = 1).
pub const MAGIC_32: u16 = 29569;

/// One servo packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ServoPacket {
    /// SITL's frame rate \[Hz\] (a hint: x2c steps 1/frame_rate per packet).
    pub frame_rate_hz: u16,
    /// The frame counter: it rises by one after each accepted reply; lower means SITL restarted.
    pub frame_count: u32,
    /// The channels' pulse widths \[us\] (0: not driven), `channels` of them.
    pub pwm_us: [u16; 32],
    /// 16 or 32.
    pub channels: usize,
}

/// A datagram that is not a servo packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PacketError {
    /// Shorter than a magic.
    Short {
        /// Its length.
        len: usize,
    },
    /// An unknown magic.
    Magic {
        /// The magic found.
        found: u16,
    },
    /// The length does not match the magic's.
    Length {
        /// The magic.
        magic: u16,
        /// The length found.
        len: usize,
    },
    /// A frame rate of 0.
    FrameRate,
}

impl fmt::Display for PacketError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PacketError::Short { len } => write!(f, "a {len}-byte datagram is not a servo packet (40 or 72 bytes)"),
            PacketError::Magic { found } => {
                write!(f, "magic {found} is not a servo packet's ({MAGIC_16}: 16 channels, {MAGIC_32}: 32)")
            }
            PacketError::Length { magic, len } => {
                write!(f, "magic {magic} needs {} bytes, the datagram has {len}", packet_len(*magic))
            }
            PacketError::FrameRate => write!(f, "frame_rate 0: no step to take"),
        }
    }
}

impl std::error::Error for PacketError {}

fn packet_len(magic: u16) -> usize {
    if magic == MAGIC_32 { 8 + 2 * 32 } else { 8 + 2 * 16 }
}

/// Reads a servo packet; never panics, whatever the bytes.
pub fn parse(bytes: &[u8]) -> Result<ServoPacket, PacketError> {
    let u16_at = |i: usize| bytes.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let Some(magic) = u16_at(0) else { return Err(PacketError::Short { len: bytes.len() }) };
    let channels = match magic {
        MAGIC_16 => 16,
        MAGIC_32 => 32,
        found => return Err(PacketError::Magic { found }),
    };
    if bytes.len() != packet_len(magic) {
        return Err(PacketError::Length { magic, len: bytes.len() });
    }
    let frame_rate_hz = u16_at(2).unwrap_or(0);
    if frame_rate_hz == 0 {
        return Err(PacketError::FrameRate);
    }
    let frame_count = bytes.get(4..8).map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let mut pwm_us = [0u16; 32];
    for (k, p) in pwm_us.iter_mut().enumerate().take(channels) {
        *p = u16_at(8 + 2 * k).unwrap_or(0);
    }
    Ok(ServoPacket { frame_rate_hz, frame_count, pwm_us, channels })
}

/// Writes a servo packet (what SITL sends; for tests and tools).
pub fn encode(p: &ServoPacket) -> Vec<u8> {
    let magic = if p.channels == 32 { MAGIC_32 } else { MAGIC_16 };
    let mut v = Vec::with_capacity(packet_len(magic));
    v.extend_from_slice(&magic.to_le_bytes());
    v.extend_from_slice(&p.frame_rate_hz.to_le_bytes());
    v.extend_from_slice(&p.frame_count.to_le_bytes());
    for w in p.pwm_us.iter().take(if magic == MAGIC_32 { 32 } else { 16 }) {
        v.extend_from_slice(&w.to_le_bytes());
    }
    v
}

/// What to do with a packet, from its frame counter against the last one accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lockstep {
    /// The next frame: step the physics, reply.
    Step,
    /// The frame already answered (a retransmission, or SITL rejected the reply): send the
    /// same reply again, do not step.
    Resend,
    /// A lower frame: SITL restarted. Reset the physics to the start, then step.
    Reset,
    /// Frames were skipped (SITL lost replies): step once, as for the next frame.
    Skipped,
}

/// The lockstep decision for `frame_count` after `last` (the last frame answered; `None` before
/// the first).
pub fn lockstep(last: Option<u32>, frame_count: u32) -> Lockstep {
    match last {
        None => Lockstep::Step,
        Some(l) if frame_count == l => Lockstep::Resend,
        // the counter wraps after 2^32 frames (four months at 400 Hz): the next frame
        Some(l) if frame_count == l.wrapping_add(1) => Lockstep::Step,
        Some(l) if frame_count < l => Lockstep::Reset,
        Some(_) => Lockstep::Skipped,
    }
}

/// The state x2c reports, in SITL's frames: body FRD, earth NED, SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Reply {
    /// Physics time \[s\] (absolute; SITL advances by its differences).
    pub timestamp: f64,
    /// The IMU.
    pub imu: Imu,
    /// Position from home, NED \[m\].
    pub position: [f64; 3],
    /// Velocity over the ground, NED \[m/s\].
    pub velocity: [f64; 3],
    /// Attitude, body to NED, \[w, x, y, z\].
    pub quaternion: [f64; 4],
    /// Equivalent airspeed \[m/s\] (what ArduPilot's SITL takes it as).
    pub airspeed: f64,
    /// Height of the c.g. above the ground \[m\] (with ground contact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rng_1: Option<f64>,
    /// The battery (with one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<Battery>,
}

/// `imu`: body rates and specific force.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Imu {
    /// p, q, r \[rad/s\].
    pub gyro: [f64; 3],
    /// Specific force (what an accelerometer reads: level and at rest, \[0, 0, -g\]), body
    /// axes \[m/s^2\].
    pub accel_body: [f64; 3],
}

/// `battery`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Battery {
    /// Terminal voltage \[V\].
    pub voltage: f64,
    /// Current drawn \[A\].
    pub current: f64,
}

/// A reply that cannot be sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NonFinite;

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a reply value is not finite (SITL would read it as 0 or reject the frame)")
    }
}

impl std::error::Error for NonFinite {}

impl Reply {
    /// The reply as SITL's parsers (the old substring parser and the strict one) both read it:
    /// compact JSON between newlines, `"\n{...}\n"`. Refuses non-finite values (serde_json would
    /// write `null`).
    pub fn to_line(&self) -> Result<String, NonFinite> {
        let mut all: Vec<f64> = vec![self.timestamp, self.airspeed];
        all.extend(self.imu.gyro);
        all.extend(self.imu.accel_body);
        all.extend(self.position);
        all.extend(self.velocity);
        all.extend(self.quaternion);
        all.extend(self.rng_1);
        if let Some(b) = self.battery {
            all.extend([b.voltage, b.current]);
        }
        if all.iter().any(|x| !x.is_finite()) {
            return Err(NonFinite);
        }
        let json = serde_json::to_string(self).map_err(|_| NonFinite)?;
        Ok(format!("\n{json}\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packet(channels: usize) -> ServoPacket {
        let mut pwm_us = [0u16; 32];
        for (k, p) in pwm_us.iter_mut().enumerate().take(channels) {
            *p = 1000 + k as u16;
        }
        ServoPacket { frame_rate_hz: 120, frame_count: 7, pwm_us, channels }
    }

    #[test]
    fn packets_round_trip_at_their_sizes() {
        for ch in [16, 32] {
            let p = packet(ch);
            let b = encode(&p);
            assert_eq!(b.len(), 8 + 2 * ch);
            assert_eq!(parse(&b), Ok(p));
        }
    }

    #[test]
    fn bad_datagrams_are_typed_errors() {
        assert_eq!(parse(&[1]), Err(PacketError::Short { len: 1 }));
        assert_eq!(parse(&[0, 0, 0, 0]), Err(PacketError::Magic { found: 0 }));
        let b = encode(&packet(16));
        assert_eq!(parse(&b[..39]), Err(PacketError::Length { magic: MAGIC_16, len: 39 }));
        let mut z = b.clone();
        z[2] = 0;
        z[3] = 0;
        assert_eq!(parse(&z), Err(PacketError::FrameRate));
        // whatever the bytes, no panic
        for n in 0..100 {
            let junk: Vec<u8> = (0..n).map(|i| (i * 37 + n) as u8).collect();
            let _ = parse(&junk);
        }
    }

    #[test]
    fn lockstep_follows_the_frame_counter() {
        assert_eq!(lockstep(None, 5), Lockstep::Step);
        assert_eq!(lockstep(Some(5), 6), Lockstep::Step);
        assert_eq!(lockstep(Some(5), 5), Lockstep::Resend);
        assert_eq!(lockstep(Some(5), 0), Lockstep::Reset);
        // the counter's wrap is the next frame, not a restart
        assert_eq!(lockstep(Some(u32::MAX), 0), Lockstep::Step);
        assert_eq!(lockstep(Some(5), 9), Lockstep::Skipped);
    }

    #[test]
    fn replies_are_compact_lines_and_refuse_nan() {
        let r = Reply {
            timestamp: 0.5,
            imu: Imu { gyro: [0.0; 3], accel_body: [0.0, 0.0, -9.80665] },
            position: [0.0, 0.0, -100.0],
            velocity: [20.0, 0.0, 0.0],
            quaternion: [1.0, 0.0, 0.0, 0.0],
            airspeed: 20.0,
            rng_1: None,
            battery: Some(Battery { voltage: 24.0, current: 3.0 }),
        };
        let line = r.to_line().unwrap();
        assert!(line.starts_with("\n{\"timestamp\":0.5,\"imu\":{\"gyro\":[0.0,0.0,0.0]"), "{line}");
        assert!(line.ends_with("}\n") && !line.contains(": ") && !line.contains("rng_1"));
        let v: serde_json::Value = serde_json::from_str(line.trim()).unwrap();
        assert_eq!(v["battery"]["voltage"], 24.0);
        let bad = Reply { airspeed: f64::NAN, ..r };
        assert_eq!(bad.to_line(), Err(NonFinite));
    }
}
