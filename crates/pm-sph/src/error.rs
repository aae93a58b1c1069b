//! The error type of `pm-sph`.

use crate::limit::TimeStepLimit;
use thiserror::Error;

/// Invalid SPH parameters or a time step the stability limits refuse.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SphError {
    /// A parameter outside its admissible range.
    #[error("{what} = {value}; expected {expected}")]
    OutOfRange {
        what: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A per-species table of the wrong length.
    #[error("{what} must have one entry per species ({expected}), got {got}")]
    SpeciesCount {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// A wall declared for a species that does not exist.
    #[error("wall of species {species}: there are only {n_species} species")]
    UnknownWallSpecies { species: u16, n_species: usize },
    /// A wall plane whose normal is not a finite non-zero vector.
    #[error("wall of species {species}: normal {normal:?} is not a finite non-zero vector")]
    BadWallNormal { species: u16, normal: [f64; 3] },
    /// A time step above one of the stability limits of [`crate::TimeStepLimits`].
    #[error(
        "dt = {dt} exceeds the {limit} limit dt <= {max_dt:.6e} ({formula}); use dt <= {max_dt:.6e} or let the time step be chosen"
    )]
    TimeStepTooLarge {
        dt: f64,
        limit: TimeStepLimit,
        max_dt: f64,
        formula: &'static str,
    },
    /// Particles clumped (the tensile instability): a pair came closer than the fraction
    /// of the spacing that [`crate::ClumpingGuard`] allows.
    #[error(
        "step {step}: particles {} and {} are {distance:.3e} apart, below {limit:.3e} ({pairs} pair(s) closer than that fraction of the spacing {spacing}): the fluid clumps (tensile instability in a negative-pressure region); put the van der Waals attraction on a longer kernel (VdwAttraction), add a background pressure, or reduce dt",
        ids[0],
        ids[1]
    )]
    Clumping {
        step: u64,
        ids: [u32; 2],
        distance: f64,
        limit: f64,
        spacing: f64,
        pairs: usize,
    },
    /// The neighbour search refused its range (a kernel support reaching half a periodic
    /// box edge).
    #[error("neighbour search: {0}")]
    Neighbours(#[from] pmcore::CoreError),
}

/// `value` if it is finite and `> 0`, else [`SphError::OutOfRange`] naming it.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, SphError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SphError::OutOfRange {
            what,
            value,
            expected: "a positive finite number",
        })
    }
}

/// `value` if it is finite and `>= 0`, else [`SphError::OutOfRange`] naming it.
pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64, SphError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SphError::OutOfRange {
            what,
            value,
            expected: "a non-negative finite number",
        })
    }
}

/// `value` if it is finite, else [`SphError::OutOfRange`] naming it.
pub(crate) fn finite(what: &'static str, value: f64) -> Result<f64, SphError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SphError::OutOfRange {
            what,
            value,
            expected: "a finite number",
        })
    }
}
