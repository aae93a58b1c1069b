//! The error type of `pm-md`.

use thiserror::Error;

/// Invalid parameters of an MD potential or thermostat.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MdError {
    /// A parameter that must be positive and finite.
    #[error("{what} = {value}; expected a positive finite number")]
    NotPositive { what: &'static str, value: f64 },
    /// A probability-like rate whose per-step probability exceeds 1.
    #[error("{what} = {rate} with dt = {dt} gives a per-step probability {p} above 1")]
    RateTooHigh {
        what: &'static str,
        rate: f64,
        dt: f64,
        p: f64,
    },
    /// A parameter of one species pair refused: the pair's index in the list the
    /// constructor was given, and why.
    #[error("pair {index}: {source}")]
    Pair { index: usize, source: Box<MdError> },
    /// A Nose-Hoover chain needs at least one thermostat.
    #[error("Nose-Hoover chain length {length}; expected at least 1")]
    EmptyChain { length: usize },
    /// A pair table that does not cover every species pair.
    #[error(
        "pair parameters for {n_species} species must cover {expected} species pairs, got {got}"
    )]
    IncompletePairTable {
        n_species: usize,
        expected: usize,
        got: usize,
    },
}
