//! Central pair potentials: the [`PairKernel`] evaluator and the one force term that runs any
//! of them through the neighbour loop (HOOMD-blue's evaluator + `PotentialPair` split).

use crate::accum::Accum;
use crate::effect::{EnergyVirial, ForceContext, ForceTerm, Need, Virial};
use crate::error::CoreError;
use crate::lanes::{F64x4, LANES, lanes, vector_of};
use crate::neighbours::{BatchFn, Lanes, PairBatch};
use crate::particle_virial::NoParticleVirial;
use crate::vector::Vector;

/// A central pair potential `u(r)` between species, evaluated from `r^2`.
///
/// Implementors give `u` and `-u'(r)/r`; the pair loop turns the latter into the force
/// `f_ij = (-u'(r)/r) r_ij` on i (and `-f_ij` on j). Both must be zero at and beyond the
/// pair's own cutoff.
///
/// [`PairTerm`] evaluates a kernel [`LANES`] partners of one particle at a time through the
/// lane forms [`PairKernel::force_over_r_lanes`] and [`PairKernel::energy_lanes`]. Their
/// defaults call the scalar forms lane by lane; a kernel that overrides them (its formula
/// written once over [`crate::Real`], as `pm_md::LennardJones` does) must return in every
/// lane bitwise what the scalar form returns for that lane, so that trajectories do not
/// depend on which form ran.
pub trait PairKernel: Send + Sync {
    /// Largest cutoff over all species pairs.
    fn max_cutoff(&self) -> f64;
    /// `-u'(r) / r` for species `si`, `sj` at squared distance `r2` (0 beyond the cutoff).
    fn force_over_r(&self, si: u16, sj: u16, r2: f64) -> f64;
    /// `u(r)` for species `si`, `sj` at squared distance `r2` (0 beyond the cutoff).
    fn energy(&self, si: u16, sj: u16, r2: f64) -> f64;

    /// [`PairKernel::force_over_r`] of species `si` with `sj[l]` at `r2` lane `l`, for every
    /// lane. Every lane holds a listed pair (finite `r2 > 0` unless particles overlap).
    #[inline(always)]
    fn force_over_r_lanes(&self, si: u16, sj: [u16; LANES], r2: F64x4) -> F64x4 {
        let r2 = lanes(r2);
        F64x4::from(std::array::from_fn::<f64, LANES, _>(|l| {
            self.force_over_r(si, sj[l], r2[l])
        }))
    }

    /// [`PairKernel::energy`] by lane, as [`PairKernel::force_over_r_lanes`].
    #[inline(always)]
    fn energy_lanes(&self, si: u16, sj: [u16; LANES], r2: F64x4) -> F64x4 {
        let r2 = lanes(r2);
        F64x4::from(std::array::from_fn::<f64, LANES, _>(|l| {
            self.energy(si, sj[l], r2[l])
        }))
    }
}

/// Parameters per unordered species pair, looked up in O(1).
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable<P> {
    n_species: usize,
    entries: Vec<P>,
}

impl<P: Copy> PairTable<P> {
    /// A table for `n_species` species built from `param(si, sj)` for `si <= sj`.
    pub fn from_fn(n_species: usize, mut param: impl FnMut(usize, usize) -> P) -> Self {
        let mut entries = Vec::with_capacity(n_species * n_species);
        for a in 0..n_species {
            for b in 0..n_species {
                entries.push(param(a.min(b), a.max(b)));
            }
        }
        Self { n_species, entries }
    }

    /// A table from a list of every pair `(a, b)`, `a <= b`, in the order
    /// `(0,0), (0,1), .., (0,n-1), (1,1), ..`; refuses a list of the wrong length.
    pub fn from_upper_triangle(n_species: usize, pairs: &[P]) -> Result<Self, CoreError> {
        let expected = n_species * (n_species + 1) / 2;
        if pairs.len() != expected {
            return Err(CoreError::LengthMismatch {
                field: "species pairs",
                expected,
                got: pairs.len(),
            });
        }
        let index = |a: usize, b: usize| a * n_species - a * (a + 1) / 2 + b;
        Ok(Self::from_fn(n_species, |a, b| pairs[index(a, b)]))
    }

    /// The parameters of species pair `(si, sj)`.
    #[inline]
    pub fn get(&self, si: u16, sj: u16) -> &P {
        &self.entries[si as usize * self.n_species + sj as usize]
    }

    /// The parameters of `(si, sj[l])` for each lane `l` of a pair batch: one row of the
    /// table, indexed by lane.
    #[inline(always)]
    pub fn get_lanes(&self, si: u16, sj: [u16; LANES]) -> [&P; LANES] {
        let row = &self.entries[si as usize * self.n_species..][..self.n_species];
        sj.map(|s| &row[s as usize])
    }

    /// All entries (each unordered pair appears twice).
    pub fn iter(&self) -> impl Iterator<Item = &P> {
        self.entries.iter()
    }

    /// Number of species.
    pub fn n_species(&self) -> usize {
        self.n_species
    }
}

/// The force term of a pair kernel: one pass over the neighbour list, 4 partners at a time
/// through the kernel's lane forms ([`force_pass_batched`]).
pub struct PairTerm<K: PairKernel> {
    name: String,
    kernel: K,
}

impl<K: PairKernel> PairTerm<K> {
    /// Wraps `kernel` as a force term called `name`.
    pub fn new(name: impl Into<String>, kernel: K) -> Result<Self, CoreError> {
        let rc = kernel.max_cutoff();
        if !(rc.is_finite() && rc > 0.0) {
            return Err(CoreError::BadCutoff { rc });
        }
        Ok(Self {
            name: name.into(),
            kernel,
        })
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }
}

impl<V: Vector, K: PairKernel> ForceTerm<V> for PairTerm<K> {
    fn name(&self) -> &str {
        &self.name
    }

    fn range(&self) -> Option<f64> {
        Some(self.kernel.max_cutoff())
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let (species, kernel) = (&ctx.particles.species[..], &self.kernel);
        // What lets `KernelLanes` read the partners' species unchecked.
        assert_eq!(
            species.len(),
            ctx.particles.pos.len(),
            "one species per particle"
        );
        let rc = kernel.max_cutoff();
        // The energy only where it is asked for: a kernel's energy can cost as much as its
        // force (a division for LJ), and the force-only pass is the hot one.
        match need {
            Need::Forces => {
                let lanes = KernelLanes::<K, false> { kernel, species };
                force_pass_batched(ctx, rc, force, need, lanes)
            }
            Need::Observables => {
                let lanes = KernelLanes::<K, true> { kernel, species };
                force_pass_batched(ctx, rc, force, need, lanes)
            }
        }
    }

    /// `w_i = (1/2) sum_j (-u'(r)/r) r^2` through the same lane forms as the forces.
    fn add_particle_virials(
        &self,
        ctx: &ForceContext<'_, V>,
        out: &mut [f64],
    ) -> Result<(), NoParticleVirial> {
        let (species, kernel) = (&ctx.particles.species[..], &self.kernel);
        assert_eq!(
            species.len(),
            ctx.particles.pos.len(),
            "one species per particle"
        );
        let lanes = KernelLanes::<K, false> { kernel, species };
        virial_pass_batched(ctx, kernel.max_cutoff(), out, lanes);
        Ok(())
    }
}

/// A [`PairKernel`] over the lanes of a batch: `f = (-u'(r)/r) d` on i, the whole force in
/// the virial, and the energy when `ENERGY` (else zero, never evaluated).
struct KernelLanes<'a, K, const ENERGY: bool> {
    kernel: &'a K,
    species: &'a [u16],
}

impl<K: PairKernel, const ENERGY: bool> BatchForce for KernelLanes<'_, K, ENERGY> {
    #[inline(always)]
    fn forces(&self, i: usize, b: &PairBatch) -> BatchForces {
        // SAFETY: the pair loop hands out slots below the particle count (`pos.len()`),
        // which is the length of `species` (asserted in `add_forces`). Unchecked, the loads
        // sink into the kernel's multi-species path: a one-species kernel does not do them.
        let sj = b.j.map(|j| unsafe { *self.species.get_unchecked(j) });
        let si = self.species[i];
        let fr = self.kernel.force_over_r_lanes(si, sj, b.r2);
        let f = b.d.map(|d| d * fr);
        let u = if ENERGY {
            self.kernel.energy_lanes(si, sj, b.r2)
        } else {
            F64x4::ZERO
        };
        BatchForces { f, u, fw: f }
    }
}

/// One pass of a pair force over the neighbour list: `pair(i, j, d, r^2)` returns the force
/// on i (j gets its opposite), the pair's energy and the part of the force that enters the
/// virial (the whole force, or for DPD its conservative part); energy and virial tensor
/// (`d ⊗ f_virial`, [`Virial::of_pair`]) are summed only when `need` asks. On force-only
/// steps they are not used, and the optimiser drops their computation from the inlined
/// closure. [`force_pass_batched`] with `pair` called lane by lane.
pub fn force_pass<V, F>(
    ctx: &ForceContext<'_, V>,
    range: f64,
    force: &mut [V],
    need: Need,
    pair: F,
) -> EnergyVirial
where
    V: Vector,
    F: Fn(usize, usize, V, f64) -> (V, f64, V) + Sync,
{
    let lane_by_lane = ScalarForce {
        pair,
        _v: std::marker::PhantomData,
    };
    force_pass_batched(ctx, range, force, need, lane_by_lane)
}

/// Each particle's share of a pair force's virial, added to `out` by slot:
/// `w_i += (1/2) r_ij . f_ij` and the same to `w_j` for every pair inside `range`, with
/// `f_ij` the virial part of what `pair` returns (the third value, as in [`force_pass`]).
/// Summed over the particles it is the trace of the virial [`force_pass`] returns, to
/// round-off. The per-particle virial of [`ForceTerm::add_particle_virials`].
pub fn virial_pass<V, F>(ctx: &ForceContext<'_, V>, range: f64, out: &mut [f64], pair: F)
where
    V: Vector,
    F: Fn(usize, usize, V, f64) -> (V, f64, V) + Sync,
{
    let lane_by_lane = ScalarForce {
        pair,
        _v: std::marker::PhantomData,
    };
    virial_pass_batched(ctx, range, out, lane_by_lane);
}

/// [`virial_pass`] for a pair force over lanes ([`force_pass_batched`]'s `BatchForce`).
pub fn virial_pass_batched<V, F>(ctx: &ForceContext<'_, V>, range: f64, out: &mut [f64], pair: F)
where
    V: Vector,
    F: BatchForce,
{
    let list = ctx
        .neighbours
        .expect("a pair term always gets a neighbour list");
    let split = VirialSplit { pair: &pair };
    list.for_each_batch(&ctx.particles.pos, ctx.bx, range * range, out, split);
}

/// The batch function of [`virial_pass_batched`]: half of `d . f_virial` to i and to j.
struct VirialSplit<'a, F> {
    pair: &'a F,
}

impl<F: BatchForce> BatchFn<f64, ()> for VirialSplit<'_, F> {
    #[inline(always)]
    fn eval(&self, i: usize, b: &PairBatch) -> Lanes<f64, ()> {
        let fw = self.pair.forces(i, b).fw;
        let dot = b.d[0] * fw[0] + b.d[1] * fw[1] + b.d[2] * fw[2];
        let half = lanes(dot * b.inside * F64x4::splat(0.5));
        (half, half, [(); LANES])
    }
}

/// A scalar pair force as a [`BatchForce`]: called for each real pair of a batch.
struct ScalarForce<F, V> {
    pair: F,
    _v: std::marker::PhantomData<V>,
}

impl<V, F> BatchForce for ScalarForce<F, V>
where
    V: Vector,
    F: Fn(usize, usize, V, f64) -> (V, f64, V) + Sync,
{
    #[inline(always)]
    fn forces(&self, i: usize, b: &PairBatch) -> BatchForces {
        let d: [[f64; LANES]; 3] = std::array::from_fn(|a| lanes(b.d[a]));
        let r2 = lanes(b.r2);
        let (mut f, mut u, mut fw) = ([[0.0; LANES]; 3], [0.0; LANES], [[0.0; LANES]; 3]);
        for l in 0..b.len {
            let (fl, ul, fwl) = (self.pair)(i, b.j[l], vector_of(&d, l), r2[l]);
            let (fl, fwl) = (fl.to_array3(), fwl.to_array3());
            for a in 0..3 {
                f[a][l] = fl[a];
                fw[a][l] = fwl[a];
            }
            u[l] = ul;
        }
        BatchForces {
            f: f.map(F64x4::from),
            u: F64x4::from(u),
            fw: fw.map(F64x4::from),
        }
    }
}

/// What a batched pair force returns for a [`PairBatch`], by lane: the force on i by axis
/// (j gets its opposite), the pair energy, and the part of the force that enters the virial
/// by axis. Lanes beyond the cutoff must be finite: [`force_pass_batched`] masks them.
#[derive(Clone, Copy, Debug)]
pub struct BatchForces {
    /// Force on i, by axis.
    pub f: [F64x4; 3],
    /// Pair energy.
    pub u: F64x4,
    /// The virial part of the force, by axis.
    pub fw: [F64x4; 3],
}

/// A pair force over the lanes of a [`PairBatch`] ([`force_pass_batched`]). Closures
/// `Fn(usize, &PairBatch) -> BatchForces` are one; a hot term implements it on a struct with
/// an `#[inline(always)]` method so that its body is compiled into the pair loop.
pub trait BatchForce: Sync {
    /// The forces of batch `b` of particle `i`.
    fn forces(&self, i: usize, b: &PairBatch) -> BatchForces;
}

impl<F: Fn(usize, &PairBatch) -> BatchForces + Sync> BatchForce for F {
    #[inline(always)]
    fn forces(&self, i: usize, b: &PairBatch) -> BatchForces {
        self(i, b)
    }
}

/// The batch function of [`force_pass_batched`]: the masked forces of a batch by lane, on
/// i and (opposite) on the j, plus energy and virial when `OBSERVE`.
struct ForceSplit<'a, F, V, const OBSERVE: bool> {
    pair: &'a F,
    _v: std::marker::PhantomData<V>,
}

impl<F: BatchForce, V: Vector, const OBSERVE: bool> BatchFn<V, (f64, Virial)>
    for ForceSplit<'_, F, V, OBSERVE>
{
    #[inline(always)]
    fn eval(&self, i: usize, b: &PairBatch) -> Lanes<V, (f64, Virial)> {
        let out = self.pair.forces(i, b);
        let f: [[f64; LANES]; 3] = std::array::from_fn(|a| lanes(out.f[a] * b.inside));
        let fi: [V; LANES] = std::array::from_fn(|l| vector_of(&f, l));
        let fj: [V; LANES] = std::array::from_fn(|l| -fi[l]);
        let mut extra = [(0.0, Virial::ZERO); LANES];
        if OBSERVE {
            let d: [[f64; LANES]; 3] = std::array::from_fn(|a| lanes(b.d[a]));
            let fw: [[f64; LANES]; 3] = std::array::from_fn(|a| lanes(out.fw[a] * b.inside));
            let u = lanes(out.u * b.inside);
            for (l, e) in extra.iter_mut().enumerate().take(b.len) {
                *e = (
                    u[l],
                    Virial::of_pair::<V>(vector_of(&d, l), vector_of(&fw, l)),
                );
            }
        }
        (fi, fj, extra)
    }
}

/// [`force_pass`] for a pair force written over lanes (four pairs per call,
/// [`crate::lanes`]): the same pass through [`crate::NeighbourList::for_each_batch`], and
/// bitwise the same sums as [`force_pass`] with the scalar form of the same formula. Energy
/// and virial are summed only when `need` asks.
pub fn force_pass_batched<V, F>(
    ctx: &ForceContext<'_, V>,
    range: f64,
    force: &mut [V],
    need: Need,
    pair: F,
) -> EnergyVirial
where
    V: Vector,
    F: BatchForce,
{
    let list = ctx
        .neighbours
        .expect("a pair term always gets a neighbour list");
    let (pos, rc2) = (&ctx.particles.pos, range * range);
    match need {
        Need::Forces => {
            let split = ForceSplit::<F, V, false> {
                pair: &pair,
                _v: std::marker::PhantomData,
            };
            list.for_each_batch(pos, ctx.bx, rc2, force, split);
            EnergyVirial::default()
        }
        Need::Observables => {
            let split = ForceSplit::<F, V, true> {
                pair: &pair,
                _v: std::marker::PhantomData,
            };
            let (energy, virial) = list.for_each_batch(pos, ctx.bx, rc2, force, split);
            EnergyVirial { energy, virial }
        }
    }
}
