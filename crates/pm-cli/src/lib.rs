//! `pm-cli`: the one front end. It alone knows the scenario schema (RON), clap and the
//! output formats' wiring: it reads a scenario, validates it with located messages, builds
//! the scene from the engines, runs it with progress and writes the MCAP trajectory and the
//! summary. `xtask` drives the same library for regression runs and benchmarks.

pub mod analysis;
pub mod bonded;
pub mod build;
mod check_error;
pub mod eos_pressure;
mod interactions;
pub mod laplace;
pub mod load;
pub mod probes;
pub mod ringing;
pub mod run;
pub mod scenario;
pub mod summary;

pub use check_error::CheckError;
pub use load::{Checked, Loaded, ScenarioError, check, load_file, load_str};
/// The analyses the summaries report (`pm-analysis`), under their former paths.
pub use pm_analysis::{mobility, stats};
pub use run::{RunFailure, RunOptions, run};
pub use summary::{Status, Summary};
/// The core and the SPH engine, for xtask's sweeps, which step scenes themselves and compare
/// particle states with analytic references (`pm_sph::channel_flow`).
pub use {pm_sph, pmcore};

/// The built-in demo run by `pm-cli run` without a scenario: a small 2D Lennard-Jones
/// liquid with a Nose-Hoover thermostat.
pub const DEMO_SCENARIO: &str = include_str!("demo.ron");
