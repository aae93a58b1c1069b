//! The analyses' error type.

use thiserror::Error;

/// What can go wrong setting up or taking an analysis.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// The particle core refused (a link distance the box cannot hold, ...).
    #[error(transparent)]
    Core(#[from] pmcore::CoreError),
    /// A force term of the scene does not split its virial over the particles.
    #[error(transparent)]
    NoParticleVirial(#[from] pmcore::NoParticleVirial),
    /// A parameter outside its range.
    #[error("{what} = {value}: {expected}")]
    BadParameter {
        what: &'static str,
        value: f64,
        expected: &'static str,
    },
}
