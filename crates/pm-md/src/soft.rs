//! A soft repulsion for pushing overlapping particles apart and for large time steps.

use crate::{MdError, of_pair, positive, species_pair_table};
use pmcore::{PairKernel, PairTable};
use std::f64::consts::PI;

/// Parameters of one species pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftPair {
    /// Strength `A` (energy at contact is `2A`).
    pub a: f64,
    /// Cutoff.
    pub rc: f64,
}

/// Soft cosine repulsion (LAMMPS `pair soft`): `u(r) = A [1 + cos(pi r / rc)]` for
/// `r < rc`, with `-u'(r)/r = A pi sin(pi r / rc) / (rc r)`. Finite at `r = 0`, so it
/// separates particles that start on top of each other.
///
/// ```
/// use pm_md::{SoftCosine, SoftPair};
/// use pmcore::PairKernel;
/// let s = SoftCosine::new(1, &[SoftPair { a: 10.0, rc: 1.0 }]).unwrap();
/// assert!((s.energy(0, 0, 0.25) - 10.0).abs() < 1e-12); // r = rc/2: A (1 + cos(pi/2))
/// assert!((s.force_over_r(0, 0, 0.25) - 20.0 * std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(s.energy(0, 0, 1.0), 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SoftCosine {
    table: PairTable<SoftPair>,
    max_rc: f64,
}

impl SoftCosine {
    /// Parameters for every species pair `(a, b)`, `a <= b`, in upper-triangle order; an
    /// error names the pair by its index.
    pub fn new(n_species: usize, pairs: &[SoftPair]) -> Result<Self, MdError> {
        let expected = n_species * (n_species + 1) / 2;
        if pairs.len() != expected {
            return Err(MdError::IncompletePairTable {
                n_species,
                expected,
                got: pairs.len(),
            });
        }
        for (index, p) in pairs.iter().enumerate() {
            positive("soft strength A", p.a).map_err(of_pair(index))?;
            positive("cutoff", p.rc).map_err(of_pair(index))?;
        }
        let max_rc = pairs.iter().map(|p| p.rc).fold(0.0, f64::max);
        Ok(Self {
            table: species_pair_table(n_species, pairs)?,
            max_rc,
        })
    }
}

impl PairKernel for SoftCosine {
    fn max_cutoff(&self) -> f64 {
        self.max_rc
    }

    #[inline]
    fn force_over_r(&self, si: u16, sj: u16, r2: f64) -> f64 {
        let p = self.table.get(si, sj);
        if r2 >= p.rc * p.rc || r2 == 0.0 {
            return 0.0;
        }
        let r = r2.sqrt();
        p.a * PI * (PI * r / p.rc).sin() / (p.rc * r)
    }

    #[inline]
    fn energy(&self, si: u16, sj: u16, r2: f64) -> f64 {
        let p = self.table.get(si, sj);
        if r2 >= p.rc * p.rc {
            return 0.0;
        }
        p.a * (1.0 + (PI * r2.sqrt() / p.rc).cos())
    }
}
