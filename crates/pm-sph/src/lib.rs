//! `pm-sph`: smoothed particle hydrodynamics on the shared particle core (physics.md
//! section 7).
//!
//! - [`Smoothing`]: density by summation in the two forms of the review, mass density (seed
//!   eq. 13) and number density (seed eq. 16) ([`DensityForm`]), and the interpolants at the
//!   particles, field and gradient (seed eqs. 14, 15, 17, 18).
//! - [`PointSums`]: the same sums at arbitrary points (probes, profiles), with the
//!   Shepard-normalised field and the linear moving-least-squares fit (exact for a linear
//!   field and its gradient at any point).
//! - [`EquationOfState`]: [`IdealGas`], [`Tait`] (weakly compressible; the sound speed can
//!   be chosen for Mach 0.1), [`VanDerWaals`].
//! - [`Sph`]: the force term. Its [`pmcore::ForceTerm::prepare`] pass sums the densities
//!   and evaluates the pressures; its pair pass adds the symmetric pressure term (seed eq.
//!   21) and the Morris viscosity with a viscosity per species (seed eq. 23, or 24 in number
//!   form). A body force (seed eq. 22) is `pmcore::fields::BodyForce`, a term of its
//!   own. Integrate with `pmcore::VelocityVerlet`.
//! - Boundaries: frozen wall particles with the no-slip treatment of Morris et al. (1997)
//!   ([`WallPlane`]); periodic boxes come from `pmcore::SimBox`.
//! - [`TimeStepLimits`]: the sound-speed, viscous and body-force limits on `dt`; a `dt`
//!   above them is refused with the limit named ([`SphError::TimeStepTooLarge`]).
//!
//! - [`VdwAttraction`]: the attractive van der Waals pressure on its own (longer) kernel as a
//!   pair potential (Nugent and Posch 2000, the first two-phase route), with [`Sph`] holding
//!   the repulsive part.
//! - [`PhaseField`]: phase-field SPH (the third route, seed eqs. 26-29), the forces derived
//!   exactly from the free energy `sum_i m_i [A(rho_i) + (k/2)|grad rho_i|^2 / rho_i]`, with
//!   the Morris viscosity as damping.
//!
//! - [`channel_flow`]: the analytic Poiseuille and Couette series the channel flows are
//!   checked against (tests, `cargo xtask accuracy sph`).
//!
//! - [`ClumpingGuard`]: the tensile instability (particles collapsing onto each other where
//!   the pressure is negative) found at step boundaries by [`close_pairs`] and reported as
//!   [`SphError::Clumping`] with the step and the pair.
//!
//! - [`PairwiseForce`]: short-range repulsive plus longer-range attractive pair forces
//!   `s_ij cos(3 pi r / (2 h))` added to [`Sph`] (Tartakovsky and Meakin 2005, the second
//!   two-phase route), a pair kernel for `pmcore::PairTerm`.
//!
//! Reduced units: mass, length, time of the scene (`k_B = 1`); viscosities are dynamic
//! (`mu = rho nu`).

mod attraction;
pub mod channel_flow;
mod clumping;
mod density;
mod eos;
mod error;
mod fluid;
mod interpolate;
mod limit;
mod pairwise;
mod phase_field;
mod points;
mod species;
mod time_step;
mod wall;

pub use attraction::VdwAttraction;
pub use clumping::{ClosePairs, ClumpingGuard, close_pairs};
pub use density::{DensityForm, Smoothing};
pub use eos::{EquationOfState, IdealGas, Tait, VanDerWaals, WEAKLY_COMPRESSIBLE_MACH};
pub use error::SphError;
pub use fluid::Sph;
pub use interpolate::volumes;
pub use limit::TimeStepLimit;
pub use pairwise::{PairwiseForce, PairwiseStrength};
pub use phase_field::PhaseField;
pub use points::PointSums;
pub use species::SphSpecies;
pub use time_step::{TimeStepLimits, limit_length};
pub use wall::{DEFAULT_BETA_MAX, WallPlane};
