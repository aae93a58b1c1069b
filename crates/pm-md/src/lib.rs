//! `pm-md`: molecular and Brownian dynamics on the shared particle core.
//!
//! - Pair potentials ([`pmcore::PairKernel`]s): [`LennardJones`] and [`Morse`] (truncated, or
//!   truncated and shifted) and the soft cosine repulsion [`SoftCosine`].
//! - Thermostats ([`pmcore::Modifier`]s): [`Andersen`], [`Berendsen`], [`NoseHooverChain`].
//! - Brownian dynamics: [`Langevin`], the exact Ornstein-Uhlenbeck velocity update of the
//!   BAOAB splitting (physics.md section 3), with drag toward a fluid velocity.
//!
//! Reduced units: mass, length, energy 1, `k_B = 1`.

mod andersen;
mod berendsen;
mod error;
mod langevin;
mod lennard_jones;
mod morse;
mod nose_hoover;
mod soft;

pub use andersen::Andersen;
pub use berendsen::Berendsen;
pub use error::MdError;
pub use langevin::{FluidVelocity, Langevin};
pub use lennard_jones::{LennardJones, LjPair, Truncation};
pub use morse::{Morse, MorsePair};
pub use nose_hoover::NoseHooverChain;
pub use soft::{SoftCosine, SoftPair};

/// Checks a parameter that must be positive and finite.
fn positive(what: &'static str, value: f64) -> Result<f64, MdError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MdError::NotPositive { what, value })
    }
}

/// The error `e` about the pair at `index` of a constructor's list ([`MdError::Pair`]).
fn of_pair(index: usize) -> impl Fn(MdError) -> MdError {
    move |e| MdError::Pair {
        index,
        source: Box::new(e),
    }
}

/// The table of per-species-pair parameters from a list of every pair (see
/// [`pmcore::PairTable::from_upper_triangle`]).
fn species_pair_table<P: Copy>(
    n_species: usize,
    pairs: &[P],
) -> Result<pmcore::PairTable<P>, MdError> {
    pmcore::PairTable::from_upper_triangle(n_species, pairs).map_err(|_| {
        MdError::IncompletePairTable {
            n_species,
            expected: n_species * (n_species + 1) / 2,
            got: pairs.len(),
        }
    })
}
