//! The 6-DOF engine: pure models, equations of motion, RK4, the fixed-step loop, trim and
//! scripted manoeuvres. No I/O; it sees only a validated [`aircraft::Aircraft`].

pub mod aero;
pub mod aircraft;
pub mod control;
pub mod engine;
pub mod eom;
pub mod gear;
pub mod integrate;
pub mod linear;
pub mod maneuver;
pub mod models;
pub mod modes;
pub mod perf;
pub mod powerplant;
pub mod propeller;
pub mod sensors;
pub mod servos;
pub mod stall;
pub mod state;
pub mod trim;
pub mod wind;
