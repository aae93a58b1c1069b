//! The MD pair potentials of a scenario (`LennardJones`, `SoftCosine`, `Morse`): the check
//! (the file's rules on the pair list, then the engine's constructor, its typed error mapped
//! to the field) and the build (the checked kernel to a `pmcore::PairTerm`).

use super::pairs::{PairEntry, PairList};
use crate::check_error::CheckError;
use crate::scenario::{
    InteractionSpec, LjPairSpec, MorsePairSpec, Scenario, SoftPairSpec, TruncationSpec,
};
use pm_md::{LennardJones, LjPair, MdError, Morse, MorsePair, SoftCosine, SoftPair, Truncation};
use pmcore::{CoreError, ForceTerm, PairTerm, Vector};

/// A checked MD pair potential: the engine's kernel, built from every species pair.
#[derive(Clone, Debug)]
pub(crate) enum MdKernel {
    /// `LennardJones`.
    LennardJones(LennardJones),
    /// `SoftCosine`.
    SoftCosine(SoftCosine),
    /// `Morse`.
    Morse(Morse),
}

fn truncation(t: TruncationSpec) -> Truncation {
    match t {
        TruncationSpec::Truncated => Truncation::Truncated,
        TruncationSpec::Shifted => Truncation::Shifted,
    }
}

/// Checks `interactions[at]` and returns its kernel; `None` if it is not an MD pair
/// potential.
pub(crate) fn check(
    s: &Scenario,
    at: usize,
    inter: &InteractionSpec,
    half_box: f64,
) -> Option<Result<MdKernel, CheckError>> {
    Some(match inter {
        InteractionSpec::LennardJones { truncation, pairs } => {
            lennard_jones(s, at, *truncation, pairs, half_box)
        }
        InteractionSpec::SoftCosine { pairs } => soft_cosine(s, at, pairs, half_box),
        InteractionSpec::Morse { truncation, pairs } => morse(s, at, *truncation, pairs, half_box),
        _ => return None,
    })
}

fn lennard_jones(
    s: &Scenario,
    at: usize,
    t: TruncationSpec,
    pairs: &[LjPairSpec],
    half_box: f64,
) -> Result<MdKernel, CheckError> {
    let entries = pairs
        .iter()
        .map(|p| PairEntry::new(&p.species, "cutoff", p.cutoff));
    let list = PairList::check(s, at, "LennardJones", entries, half_box)?;
    let table = list.in_table_order(pairs, |p| LjPair {
        epsilon: p.epsilon,
        sigma: p.sigma,
        rc: p.cutoff,
    });
    LennardJones::new(s.species.len(), &table, truncation(t))
        .map(MdKernel::LennardJones)
        .map_err(|e| refused(&list, e))
}

fn soft_cosine(
    s: &Scenario,
    at: usize,
    pairs: &[SoftPairSpec],
    half_box: f64,
) -> Result<MdKernel, CheckError> {
    let entries = pairs
        .iter()
        .map(|p| PairEntry::new(&p.species, "cutoff", p.cutoff));
    let list = PairList::check(s, at, "SoftCosine", entries, half_box)?;
    let table = list.in_table_order(pairs, |p| SoftPair {
        a: p.a,
        rc: p.cutoff,
    });
    SoftCosine::new(s.species.len(), &table)
        .map(MdKernel::SoftCosine)
        .map_err(|e| refused(&list, e))
}

fn morse(
    s: &Scenario,
    at: usize,
    t: TruncationSpec,
    pairs: &[MorsePairSpec],
    half_box: f64,
) -> Result<MdKernel, CheckError> {
    let entries = pairs
        .iter()
        .map(|p| PairEntry::new(&p.species, "cutoff", p.cutoff));
    let list = PairList::check(s, at, "Morse", entries, half_box)?;
    let table = list.in_table_order(pairs, |p| MorsePair {
        d0: p.d0,
        alpha: p.alpha,
        r0: p.r0,
        rc: p.cutoff,
    });
    Morse::new(s.species.len(), &table, truncation(t))
        .map(MdKernel::Morse)
        .map_err(|e| refused(&list, e))
}

/// The field of a refused value: the pair (by its index in the file) and the parameter.
fn refused(list: &PairList, e: MdError) -> CheckError {
    match e {
        MdError::Pair { index, source } => match *source {
            MdError::NotPositive { what, value } => list.field(
                index,
                field_name(what),
                format!("got {value}, expected a positive finite number"),
            ),
            other => list.whole(other.to_string()),
        },
        other => list.whole(other.to_string()),
    }
}

/// The scenario's name of a parameter the MD engine names.
fn field_name(what: &'static str) -> &'static str {
    match what {
        "D0" => "d0",
        "soft strength A" => "a",
        other => other,
    }
}

/// The force term of a checked kernel.
pub(crate) fn term<V: Vector>(k: &MdKernel) -> Result<Box<dyn ForceTerm<V>>, CoreError> {
    Ok(match k {
        MdKernel::LennardJones(k) => Box::new(PairTerm::new("Lennard-Jones", k.clone())?),
        MdKernel::SoftCosine(k) => Box::new(PairTerm::new("soft cosine", k.clone())?),
        MdKernel::Morse(k) => Box::new(PairTerm::new("Morse", k.clone())?),
    })
}
