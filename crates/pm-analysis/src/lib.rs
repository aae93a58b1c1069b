//! `pm-analysis`: what a run is measured by, for a library user who steps a `pmcore::Scene`
//! and wants numbers with error bars without a front end.
//!
//! - [`stats`]: the mean and its block-averaged standard error with the convergence flag
//!   ([`Estimate`]); [`observers::BlockAverage`], an observer that collects any observable.
//! - [`mobility`]: the Kirkwood-Alder check (has the MSD stopped growing?) and
//!   [`diffusion`]: `D` from the mean squared displacement; [`observers::Msd`].
//! - [`droplet`]: the largest droplet (radius, shape, coexisting densities) and
//!   [`drop_shape`]: deformation, the ringing period from zero crossings;
//!   [`observers::DropletTrace`].
//! - [`slab`]: a flat slab's tension from the pressure tensor, its equimolar profile.
//! - [`ringing`]: a damped cosine fitted over seeds, jackknife errors, the capillary period.
//! - [`laplace`]: region pressures from the force terms' virial per particle
//!   (`pmcore::ParticleVirialTap`) and the Laplace tension.
//!
//! Depends on `pmcore` only; `serde` (feature `serde`) derives `Serialize` on the results.

pub mod diffusion;
pub mod drop_shape;
pub mod droplet;
pub mod error;
pub mod laplace;
pub mod mobility;
pub mod observers;
pub mod ringing;
pub mod slab;
pub mod stats;

pub use error::AnalysisError;
pub use stats::{Estimate, estimate};
