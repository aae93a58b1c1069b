//! The Lennard-Jones potential.

use crate::{MdError, of_pair, positive, species_pair_table};
use pmcore::{F64x4, LANES, PairKernel, PairTable, Real};

/// Whether the potential is only cut at `rc` or also shifted so that `u(rc) = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truncation {
    /// `u(r)` for `r < rc`, 0 beyond (energy jumps at `rc`; compare with truncated-potential
    /// reference data).
    Truncated,
    /// `u(r) - u(rc)` for `r < rc`: continuous energy, same forces.
    Shifted,
}

/// Parameters of one species pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LjPair {
    /// Well depth.
    pub epsilon: f64,
    /// Length scale.
    pub sigma: f64,
    /// Cutoff.
    pub rc: f64,
}

/// The constants of one species pair (`f64`), or of the pairs of a batch by lane
/// ([`F64x4`]): the formulas are written once, over [`Real`], so the lanes give bitwise
/// the scalar values.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Prepared<R = f64> {
    eps4: R,
    eps24: R,
    sigma2: R,
    rc2: R,
    shift: R,
}

impl<R: Real> Prepared<R> {
    /// `-u'(r)/r = 24 eps (sigma^2/r^2)^3 [2 (sigma^2/r^2)^3 - 1] / r^2` below `rc`, else 0.
    #[inline(always)]
    fn force_over_r(&self, r2: R) -> R {
        let inv_r2 = R::splat(1.0) / r2;
        let sr6 = cube(self.sigma2 * inv_r2);
        let f = self.eps24 * sr6 * (R::splat(2.0) * sr6 - R::splat(1.0)) * inv_r2;
        f.if_lt(r2, self.rc2)
    }

    /// `u(r) = 4 eps [(sigma^2/r^2)^6 - (sigma^2/r^2)^3] - shift` below `rc`, else 0.
    #[inline(always)]
    fn energy(&self, r2: R) -> R {
        let sr6 = cube(self.sigma2 / r2);
        let u = self.eps4 * (sr6 * sr6 - sr6) - self.shift;
        u.if_lt(r2, self.rc2)
    }
}

impl Prepared {
    /// The pairs `p[l]` by lane.
    #[inline(always)]
    fn lanes(p: [&Prepared; LANES]) -> Prepared<F64x4> {
        let by_lane = |field: fn(&Prepared) -> f64| F64x4::from(p.map(field));
        Prepared {
            eps4: by_lane(|q| q.eps4),
            eps24: by_lane(|q| q.eps24),
            sigma2: by_lane(|q| q.sigma2),
            rc2: by_lane(|q| q.rc2),
            shift: by_lane(|q| q.shift),
        }
    }
}

/// `x^3` as `x (x x)`: the multiplications, in this order, that `f64::powi(x, 3)` compiles
/// to (LLVM expands a constant `powi` by binary powering), so the trajectories of the scalar
/// kernel this replaced are kept bit for bit.
#[inline(always)]
fn cube<R: Real>(x: R) -> R {
    x * (x * x)
}

/// Lennard-Jones: `u(r) = 4 eps [ (sigma/r)^12 - (sigma/r)^6 ]` for `r < rc` (physics.md
/// section 2), with `-u'(r)/r = 24 eps [ 2 (sigma/r)^12 - (sigma/r)^6 ] / r^2`.
///
/// ```
/// use pm_md::{LennardJones, LjPair, Truncation};
/// use pmcore::PairKernel;
/// let lj = LennardJones::single(LjPair { epsilon: 1.0, sigma: 1.0, rc: 2.5 }, Truncation::Truncated).unwrap();
/// // At the minimum r = 2^(1/6) sigma: u = -eps and no force.
/// let r2 = 2f64.powf(1.0 / 3.0);
/// assert!((lj.energy(0, 0, r2) + 1.0).abs() < 1e-12);
/// assert!(lj.force_over_r(0, 0, r2).abs() < 1e-12);
/// // Shifted: u(r) - u(rc), with u(2.5) = -0.016316891.
/// let s = LennardJones::single(LjPair { epsilon: 1.0, sigma: 1.0, rc: 2.5 }, Truncation::Shifted).unwrap();
/// assert!((s.energy(0, 0, 1.0) - 0.016316891).abs() < 1e-8);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LennardJones {
    table: PairTable<Prepared>,
    max_rc: f64,
}

impl LennardJones {
    /// One species.
    pub fn single(p: LjPair, truncation: Truncation) -> Result<Self, MdError> {
        Self::new(1, &[p], truncation)
    }

    /// Parameters for every species pair `(a, b)`, `a <= b`, in the order
    /// `(0,0), (0,1), .., (0,n-1), (1,1), ..`; an error names the pair by its index.
    pub fn new(
        n_species: usize,
        pairs: &[LjPair],
        truncation: Truncation,
    ) -> Result<Self, MdError> {
        let expected = n_species * (n_species + 1) / 2;
        if pairs.len() != expected {
            return Err(MdError::IncompletePairTable {
                n_species,
                expected,
                got: pairs.len(),
            });
        }
        let mut prepared = Vec::with_capacity(expected);
        for (index, p) in pairs.iter().enumerate() {
            positive("epsilon", p.epsilon).map_err(of_pair(index))?;
            positive("sigma", p.sigma).map_err(of_pair(index))?;
            positive("cutoff", p.rc).map_err(of_pair(index))?;
            let sr6 = (p.sigma / p.rc).powi(6);
            let shift = match truncation {
                Truncation::Truncated => 0.0,
                Truncation::Shifted => 4.0 * p.epsilon * (sr6 * sr6 - sr6),
            };
            prepared.push(Prepared {
                eps4: 4.0 * p.epsilon,
                eps24: 24.0 * p.epsilon,
                sigma2: p.sigma * p.sigma,
                rc2: p.rc * p.rc,
                shift,
            });
        }
        let max_rc = pairs.iter().map(|p| p.rc).fold(0.0, f64::max);
        Ok(Self {
            table: species_pair_table(n_species, &prepared)?,
            max_rc,
        })
    }
}

impl PairKernel for LennardJones {
    fn max_cutoff(&self) -> f64 {
        self.max_rc
    }

    #[inline]
    fn force_over_r(&self, si: u16, sj: u16, r2: f64) -> f64 {
        self.table.get(si, sj).force_over_r(r2)
    }

    #[inline]
    fn energy(&self, si: u16, sj: u16, r2: f64) -> f64 {
        self.table.get(si, sj).energy(r2)
    }

    #[inline(always)]
    fn force_over_r_lanes(&self, si: u16, sj: [u16; LANES], r2: F64x4) -> F64x4 {
        self.lane_params(si, sj).force_over_r(r2)
    }

    #[inline(always)]
    fn energy_lanes(&self, si: u16, sj: [u16; LANES], r2: F64x4) -> F64x4 {
        self.lane_params(si, sj).energy(r2)
    }
}

impl LennardJones {
    /// The constants of the pairs `(si, sj[l])` by lane: broadcast from the one entry when
    /// there is one species (no lookup per pair), gathered from the table otherwise.
    #[inline(always)]
    fn lane_params(&self, si: u16, sj: [u16; LANES]) -> Prepared<F64x4> {
        if self.table.n_species() == 1 {
            Prepared::lanes([self.table.get(0, 0); LANES])
        } else {
            Prepared::lanes(self.table.get_lanes(si, sj))
        }
    }
}
