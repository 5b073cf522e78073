//! x2c's integration tests, as one binary (ripgrep's layout): each module is one area, and
//! `common` holds the helpers every area shares (reaching `../shared`, the skip rule, the x2c
//! binary, a MAT writer for fixtures). One binary links x2c once, not once per area.

mod common;

mod cd0;
mod cli;
mod compare;
mod derivative_package;
mod engine_inputs;
mod engine_props;
mod fg_model;
mod flightgear;
mod fly;
mod geometry;
mod golden;
mod ground;
mod import;
mod jsbsim;
mod mat5_read;
mod modes;
mod new_design;
mod newcomer;
mod newuser;
#[cfg(feature = "parquet")]
mod parquet;
mod perf;
mod plot;
mod propeller;
mod propulsion;
mod ref_nesc;
mod ref_us76;
mod regression;
mod review;
mod sas;
mod sensors;
mod session;
mod shape;
mod shards;
mod sitl;
mod slurm;
mod stall;
mod tidy;
mod turbulence;
mod unit_keys;
mod x2c_behaviour;
