//! What [`crate::load::check`] reports: the field path and the problem, and the small rules
//! the checks share.

use thiserror::Error;

/// A problem found by [`crate::load::check`]: the field path and what is wrong.
#[derive(Debug, Error)]
#[error("`{}`: {problem}", path.join("."))]
pub struct CheckError {
    /// The field, outermost first; an entry of a list carries its index
    /// (`["interactions[2]", "Dpd", "pairs[0]", "gamma"]`).
    pub path: Vec<String>,
    /// What is wrong, with the value found and the value expected.
    pub problem: String,
}

/// A problem at `path`.
pub(crate) fn problem(path: &[&str], problem: impl Into<String>) -> CheckError {
    CheckError {
        path: path.iter().map(|s| s.to_string()).collect(),
        problem: problem.into(),
    }
}

/// `Ok` if `ok`, else the problem `what` at `path`.
pub(crate) fn require(ok: bool, path: &[&str], what: impl Into<String>) -> Result<(), CheckError> {
    if ok { Ok(()) } else { Err(problem(path, what)) }
}

/// A positive finite value at `path`.
pub(crate) fn positive(x: f64, path: &[&str]) -> Result<(), CheckError> {
    require(
        x.is_finite() && x > 0.0,
        path,
        format!("got {x}, expected a positive finite number"),
    )
}
