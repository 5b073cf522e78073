//! FlightGear, the display: the only place that knows its formats.
//!
//! - [`net`]: the FGNetFDM (version 24, 408 bytes) and FGNetCtrls (version 27, 744 bytes)
//!   packets, and a UDP sender that never blocks;
//! - [`display`]: the FGNetFDM packet of a sample, and the [`display::Display`] sink that sends
//!   them at the display's rate;
//! - [`ctrls`]: FlightGear's own controls as a pilot input source;
//! - [`script`]: the runfg.sh / runfg.bat launch scripts.

pub mod ac3d;
pub mod aircraft;
pub mod ctrls;
pub mod display;
pub mod net;
pub mod script;

pub use display::surfaces_to_fg;
