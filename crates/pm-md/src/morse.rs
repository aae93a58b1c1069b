//! The Morse potential.

use crate::{MdError, Truncation, of_pair, positive, species_pair_table};
use pmcore::{PairKernel, PairTable};

/// Parameters of one species pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorsePair {
    /// Well depth `D0`.
    pub d0: f64,
    /// Stiffness `alpha` (inverse length).
    pub alpha: f64,
    /// Position of the minimum `r0`.
    pub r0: f64,
    /// Cutoff.
    pub rc: f64,
}

/// The constants of one species pair.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Prepared {
    d0: f64,
    alpha: f64,
    r0: f64,
    two_alpha_d0: f64,
    rc2: f64,
    shift: f64,
}

impl Prepared {
    /// `u(r) + shift` from `e = exp(-alpha (r - r0))`.
    #[inline(always)]
    fn unshifted(&self, e: f64) -> f64 {
        self.d0 * (e * e - 2.0 * e)
    }
}

/// Morse (1929; LAMMPS `pair_style morse`): `u(r) = D0 [e^{-2 alpha (r - r0)} - 2 e^{-alpha
/// (r - r0)}]` for `r < rc` (minimum `-D0` at `r0`), so that with `e = e^{-alpha (r - r0)}`,
/// `u = D0 (e^2 - 2 e)` and `-u'(r)/r = 2 alpha D0 (e^2 - e) / r`. `Shifted` subtracts
/// `u(rc)` (LAMMPS `pair_modify shift yes`). Scalar only: its exponential is libm's, which
/// lanes would not reproduce bit for bit (the pair loop runs it lane by lane).
///
/// ```
/// use pm_md::{Morse, MorsePair, Truncation};
/// use pmcore::PairKernel;
/// let p = MorsePair { d0: 1.0, alpha: 2.0, r0: 1.1, rc: 3.0 };
/// let m = Morse::new(1, &[p], Truncation::Truncated).unwrap();
/// // At the minimum: u = -D0 and no force.
/// assert!((m.energy(0, 0, 1.21) + 1.0).abs() < 1e-14);
/// assert!(m.force_over_r(0, 0, 1.21).abs() < 1e-14);
/// // At r = r0 - ln(2) / alpha, e = 2: u = D0 (4 - 4) = 0, -u' = 2 alpha D0 (4 - 2).
/// let r = 1.1 - 2f64.ln() / 2.0;
/// assert!(m.energy(0, 0, r * r).abs() < 1e-14);
/// assert!((m.force_over_r(0, 0, r * r) * r - 8.0).abs() < 1e-13);
/// assert_eq!(m.energy(0, 0, 9.0), 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Morse {
    table: PairTable<Prepared>,
    max_rc: f64,
}

impl Morse {
    /// Parameters for every species pair `(a, b)`, `a <= b`, in upper-triangle order; an
    /// error names the pair by its index in `pairs`.
    pub fn new(
        n_species: usize,
        pairs: &[MorsePair],
        truncation: Truncation,
    ) -> Result<Self, MdError> {
        let mut prepared = Vec::with_capacity(pairs.len());
        for (index, p) in pairs.iter().enumerate() {
            positive("D0", p.d0).map_err(of_pair(index))?;
            positive("alpha", p.alpha).map_err(of_pair(index))?;
            positive("r0", p.r0).map_err(of_pair(index))?;
            positive("cutoff", p.rc).map_err(of_pair(index))?;
            let mut q = Prepared {
                d0: p.d0,
                alpha: p.alpha,
                r0: p.r0,
                two_alpha_d0: 2.0 * p.alpha * p.d0,
                rc2: p.rc * p.rc,
                shift: 0.0,
            };
            if truncation == Truncation::Shifted {
                q.shift = q.unshifted((-p.alpha * (p.rc - p.r0)).exp());
            }
            prepared.push(q);
        }
        let max_rc = pairs.iter().map(|p| p.rc).fold(0.0, f64::max);
        Ok(Self {
            table: species_pair_table(n_species, &prepared)?,
            max_rc,
        })
    }
}

impl PairKernel for Morse {
    fn max_cutoff(&self) -> f64 {
        self.max_rc
    }

    #[inline]
    fn force_over_r(&self, si: u16, sj: u16, r2: f64) -> f64 {
        let p = self.table.get(si, sj);
        if r2 >= p.rc2 || r2 == 0.0 {
            return 0.0;
        }
        let r = r2.sqrt();
        let e = (-p.alpha * (r - p.r0)).exp();
        p.two_alpha_d0 * (e * e - e) / r
    }

    #[inline]
    fn energy(&self, si: u16, sj: u16, r2: f64) -> f64 {
        let p = self.table.get(si, sj);
        if r2 >= p.rc2 {
            return 0.0;
        }
        p.unshifted((-p.alpha * (r2.sqrt() - p.r0)).exp()) - p.shift
    }
}
