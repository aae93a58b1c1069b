//! Each interaction of the scenario known in one place: one adapter per engine family holds
//! the check of its variants (the file's rules, then the engine's constructor, its typed error
//! mapped to the field path) and their build (checked engine object to force term).
//! `load::check` and `build::build_scene` dispatch to them.
//!
//! Moved so far: the MD pair potentials ([`md`]) and the SPH family's builders ([`sph`], used
//! by both `load` (the time-step limits, the equation of state) and `build`). The other
//! families are still checked in `load` and built in `build` from the scenario entry
//! ([`CheckedTerm::FromSpec`]).

use crate::scenario::{InteractionSpec, KernelKindSpec};
use pmcore::KernelKind;

pub(crate) mod md;
mod pairs;
pub(crate) mod sph;

/// The pmcore kernel kind of a scenario kernel.
pub(crate) fn kernel_kind(k: KernelKindSpec) -> KernelKind {
    match k {
        KernelKindSpec::CubicBSpline => KernelKind::CubicBSpline,
        KernelKindSpec::Lucy => KernelKind::Lucy,
        KernelKindSpec::WendlandC2 => KernelKind::WendlandC2,
        KernelKindSpec::Quintic => KernelKind::Quintic,
    }
}

/// What the check of one interaction produced.
#[derive(Clone, Debug)]
pub(crate) enum CheckedTerm {
    /// An MD pair potential.
    Md(md::MdKernel),
    /// An interaction built from its scenario entry by `build` (not moved to an adapter yet).
    FromSpec,
}

/// The force term an interaction builds, named, when that term cannot split its virial over
/// the particles (its `ForceTerm::add_particle_virials` is the default refusal): a region
/// pressure (the Laplace analysis) is refused for the scenario at check, where the run would
/// refuse it when it installs `pmcore::ParticleVirialTap`. Every pair term reports (the
/// `PairTerm` kernels, DPD's conservative force, many-body DPD, the SPH pressure term), and
/// so does the strain field (no pair virial).
pub(crate) fn without_particle_virial(spec: &InteractionSpec) -> Option<&'static str> {
    match spec {
        InteractionSpec::HookeanBonds { .. } => Some("HookeanBonds"),
        InteractionSpec::BondedDpd { .. } => Some("BondedDpd"),
        InteractionSpec::Gravity { .. } => Some("Gravity"),
        InteractionSpec::SphPhaseField { .. } => Some("SphPhaseField"),
        _ => None,
    }
}
