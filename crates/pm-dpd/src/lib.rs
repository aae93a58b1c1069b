//! `pm-dpd`: dissipative particle dynamics on the shared particle core (physics.md
//! section 4).
//!
//! - [`Dpd`]: the standard pair forces, conservative `a (1 - r/rc)`, dissipative
//!   `-gamma w^2 (e . v_ij)` and random `sigma w theta / sqrt(dt)`, in one pass over the
//!   neighbour list, with `sigma^2 = 2 gamma kT` (fluctuation-dissipation).
//! - Its integrator is [`pmcore::GrootWarren`] (modified velocity Verlet, `lambda`).
//! - [`LoweAndersen`]: pairwise thermalisation after a conservative-force step (with
//!   [`Dpd`] at `gamma = 0`, which then draws no random numbers).
//!
//! - Attractions for liquid-vapour coexistence, as pair kernels run by `pmcore::PairTerm`:
//!   [`KernelAttraction`] (`S_r W(r, r0_r) - S_a W(r, r0_a)`) and [`LinearAttraction`]
//!   (review eq. 8). Combine one with [`Dpd`] at `a = 0` for the dissipative and random part.
//!
//! - [`ManyBodyDpd`] (Warren 2003): a local-density pass, then density-dependent repulsion
//!   plus attraction; the first use of the two-pass step (`ForceTerm::prepare`).
//!
//! - [`BondedDpd`]: the dissipative and random forces between bonded particles only, with
//!   a range of their own and no conservative part (the review's membrane, physics.md
//!   section 6), running over `pmcore`'s bond topology: no neighbour list.
//!
//! Still to come (issue 3): the droplet and equation-of-state observables and scenarios.
//!
//! Reduced units: mass, length (the cutoff `rc`), energy `kT` = 1 unless a scene says other.

mod attraction;
mod bonded;
mod error;
mod lowe_andersen;
mod many_body;
mod single_species;
mod standard;

pub use attraction::{KernelAttraction, KernelPair, LinearAttraction, LinearPair};
pub use bonded::BondedDpd;
pub use error::DpdError;
pub use lowe_andersen::LoweAndersen;
pub use many_body::ManyBodyDpd;
pub use standard::{Dpd, DpdPair};

/// The table of per-species-pair parameters from a list of every pair `(a, b)`, `a <= b`, in
/// upper-triangle order (see [`pmcore::PairTable::from_upper_triangle`]).
fn pair_table<P: Copy>(n_species: usize, pairs: &[P]) -> Result<pmcore::PairTable<P>, DpdError> {
    pmcore::PairTable::from_upper_triangle(n_species, pairs).map_err(|_| {
        DpdError::IncompletePairTable {
            n_species,
            expected: n_species * (n_species + 1) / 2,
            got: pairs.len(),
        }
    })
}

/// `value` if it is finite, else an [`DpdError::OutOfRange`] naming it.
fn finite(what: &'static str, value: f64) -> Result<f64, DpdError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DpdError::OutOfRange {
            what,
            value,
            expected: "a finite strength",
        })
    }
}

/// `value` if it is finite and `>= 0`, else an [`DpdError::OutOfRange`] naming it.
fn non_negative(what: &'static str, value: f64, expected: &'static str) -> Result<f64, DpdError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(DpdError::OutOfRange {
            what,
            value,
            expected,
        })
    }
}

/// `value` if it is positive and finite, else an [`DpdError::OutOfRange`] naming it.
fn positive(what: &'static str, value: f64) -> Result<f64, DpdError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DpdError::OutOfRange {
            what,
            value,
            expected: "a positive range",
        })
    }
}
