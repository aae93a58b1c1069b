//! The name of a time-step limit, what [`crate::SphError::TimeStepTooLarge`] reports and
//! [`crate::TimeStepLimits`] computes (a module of its own, below both).

/// Which limit bounds the time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TimeStepLimit {
    /// `0.25 h / c`.
    SoundSpeed,
    /// `0.125 h^2 / nu`.
    Viscous,
    /// `0.25 sqrt(h / |g|)`.
    BodyForce,
}

impl TimeStepLimit {
    /// The formula of the limit.
    pub fn formula(self) -> &'static str {
        match self {
            TimeStepLimit::SoundSpeed => "0.25 h / c",
            TimeStepLimit::Viscous => "0.125 h^2 / nu",
            TimeStepLimit::BodyForce => "0.25 sqrt(h / |g|)",
        }
    }
}

impl std::fmt::Display for TimeStepLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            TimeStepLimit::SoundSpeed => "sound-speed (CFL)",
            TimeStepLimit::Viscous => "viscous",
            TimeStepLimit::BodyForce => "body-force",
        })
    }
}
