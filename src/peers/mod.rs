//! The outside programs x2c talks to, one room each, each the only place that knows its format:
//! FlightGear (the display) and JSBSim (the export).

pub mod ardupilot;
pub mod flightgear;
pub mod jsbsim;
pub mod px4;
