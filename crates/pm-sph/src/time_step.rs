//! Time-step limits of explicit SPH (Morris, Fox and Zhu 1997, eqs. 9-11; Monaghan 1992):
//!
//! - sound speed (CFL): `dt <= 0.25 h / c`,
//! - viscous diffusion: `dt <= 0.125 h^2 / nu`,
//! - body force: `dt <= 0.25 sqrt(h / |g|)`,
//!
//! with `c` the largest sound speed, `nu` the largest kinematic viscosity and `g` the body
//! acceleration. `h` is the smoothing length of Morris et al.'s kernels: the support over 3
//! for the quintic spline (their kernel) and the support over 2 for the cubic B-spline, Lucy
//! and Wendland C2 (the cubic's own `h`; Lucy and Wendland C2 have about the width of a
//! cubic of the same support, so they get the same `h` rather than their support).

use crate::error::SphError;
use crate::limit::TimeStepLimit;
use crate::species::SphSpecies;
use pmcore::{Kernel, KernelKind};

/// The three limits of a fluid; a limit that does not apply (no viscosity, no body force) is
/// infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepLimits {
    /// Smoothing length `h` of the limits.
    pub h: f64,
    /// `0.25 h / c`.
    pub sound_speed: f64,
    /// `0.125 h^2 / nu`.
    pub viscous: f64,
    /// `0.25 sqrt(h / |g|)`.
    pub body_force: f64,
}

/// The smoothing length the limits use for `kernel` (see the [module](self)).
pub fn limit_length(kernel: &Kernel) -> f64 {
    match kernel.kind() {
        KernelKind::Quintic => kernel.support() / 3.0,
        KernelKind::CubicBSpline | KernelKind::Lucy | KernelKind::WendlandC2 => {
            kernel.support() / 2.0
        }
    }
}

impl TimeStepLimits {
    /// The limits for `kernel`, sound speed `c`, kinematic viscosity `nu` and body
    /// acceleration `g` (magnitudes; 0 means the limit does not apply).
    pub fn new(kernel: &Kernel, c: f64, nu: f64, g: f64) -> Self {
        let h = limit_length(kernel);
        let bound = |x: f64| if x > 0.0 { x } else { f64::INFINITY };
        Self {
            h,
            sound_speed: bound(0.25 * h / c),
            viscous: bound(0.125 * h * h / nu),
            body_force: bound(0.25 * (h / g).sqrt()),
        }
    }

    /// The limits of a fluid of `species` under a body acceleration of magnitude `g` (0
    /// without one): the largest sound speed and kinematic viscosity `mu / rho0` over the
    /// species, at their reference densities.
    pub fn of_species(kernel: &Kernel, species: &[SphSpecies], g: f64) -> Self {
        let (c, nu) = species.iter().fold((0.0f64, 0.0f64), |(c, nu), s| {
            let rho0 = s.eos.reference_density();
            (c.max(s.eos.sound_speed(rho0)), nu.max(s.viscosity / rho0))
        });
        Self::new(kernel, c, nu, g)
    }

    /// The tightest limit and its value.
    pub fn tightest(&self) -> (TimeStepLimit, f64) {
        [
            (TimeStepLimit::SoundSpeed, self.sound_speed),
            (TimeStepLimit::Viscous, self.viscous),
            (TimeStepLimit::BodyForce, self.body_force),
        ]
        .into_iter()
        .fold((TimeStepLimit::SoundSpeed, f64::INFINITY), |best, l| {
            if l.1 < best.1 { l } else { best }
        })
    }

    /// The largest admissible time step (the tightest limit).
    pub fn max_dt(&self) -> f64 {
        self.tightest().1
    }

    /// `dt` if no limit refuses it, else [`SphError::TimeStepTooLarge`] naming the first
    /// limit it breaks (the tightest).
    pub fn check(&self, dt: f64) -> Result<f64, SphError> {
        let (limit, max_dt) = self.tightest();
        if dt <= max_dt {
            Ok(dt)
        } else {
            Err(SphError::TimeStepTooLarge {
                dt,
                limit,
                max_dt,
                formula: limit.formula(),
            })
        }
    }
}
