//! The fluid of one species, what [`crate::Sph`], [`crate::PhaseField`] and
//! [`crate::TimeStepLimits::of_species`] read (a module of its own, below all three).

use crate::eos::EquationOfState;

/// The fluid of one species: its equation of state and dynamic viscosity `mu` (`nu = mu /
/// rho0`).
#[derive(Debug)]
pub struct SphSpecies {
    /// Equation of state.
    pub eos: Box<dyn EquationOfState>,
    /// Dynamic viscosity `mu >= 0` (particle by particle through the species).
    pub viscosity: f64,
}
