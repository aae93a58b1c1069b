//! Standard DPD pair forces (Hoogerbrugge and Koelman 1992; Groot and Warren 1997).

use crate::DpdError;
use pmcore::random::{normal, streams};
use pmcore::{EnergyVirial, ForceContext, ForceTerm, Need, PairTable, Vector};

/// Parameters of one species pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DpdPair {
    /// Conservative repulsion strength `a` (physics.md's `S_ij`).
    pub a: f64,
    /// Friction `gamma`.
    pub gamma: f64,
    /// Cutoff `rc` (physics.md's `r0`).
    pub rc: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Prepared {
    a: f64,
    gamma: f64,
    sigma: f64,
    rc2: f64,
    inv_rc: f64,
    half_a_rc: f64,
}

/// The standard DPD force on i from j (physics.md eqs. 5-7), with `w = 1 - r/rc` for
/// `r < rc`, `e = r_ij / r`, `v_ij = v_i - v_j`:
///
/// `f_ij = [a w - gamma w^2 (e . v_ij) + sigma w theta_ij / sqrt(dt)] e`,
///
/// `sigma^2 = 2 gamma kT` (Espanol and Warren 1995), `theta_ij = theta_ji` a standard normal
/// drawn from the counter-based pair stream `(seed, DPD_PAIR, step, min id, max id)`, so
/// both partners see the same number on any thread count. The conservative energy is
/// `a rc w^2 / 2`; the pressure uses the conservative virial (physics.md eq. 12).
///
/// ```
/// use pm_dpd::{Dpd, DpdPair};
/// let d = Dpd::new(1, &[DpdPair { a: 25.0, gamma: 4.5, rc: 1.0 }], 1.0, None).unwrap();
/// assert_eq!(d.sigma(0, 0), 3.0); // sqrt(2 * 4.5 * 1)
/// assert_eq!(d.conservative_energy(0, 0, 0.25), 25.0 * 0.5 * 0.25); // r = 0.5: a rc w^2 / 2
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Dpd {
    table: PairTable<Prepared>,
    max_rc: f64,
    kt: f64,
}

impl Dpd {
    /// Parameters for every species pair `(a, b)`, `a <= b`, in the order
    /// `(0,0), (0,1), .., (1,1), ..`, at temperature `kt`. A `sigma` may be given only if it
    /// agrees with `sigma^2 = 2 gamma kT` (to 1e-12 relative) for every pair.
    pub fn new(
        n_species: usize,
        pairs: &[DpdPair],
        kt: f64,
        sigma: Option<f64>,
    ) -> Result<Self, DpdError> {
        let check = |what, value: f64, ok: bool, expected| {
            if ok {
                Ok(())
            } else {
                Err(DpdError::OutOfRange {
                    what,
                    value,
                    expected,
                })
            }
        };
        check("kT", kt, kt.is_finite() && kt >= 0.0, "a temperature >= 0")?;
        let mut prepared = Vec::with_capacity(pairs.len());
        for p in pairs {
            check("a", p.a, p.a.is_finite(), "a finite strength")?;
            check(
                "gamma",
                p.gamma,
                p.gamma.is_finite() && p.gamma >= 0.0,
                "a friction >= 0",
            )?;
            check(
                "cutoff",
                p.rc,
                p.rc.is_finite() && p.rc > 0.0,
                "a positive cutoff",
            )?;
            let s2 = 2.0 * p.gamma * kt;
            if let Some(sigma) = sigma
                && (sigma.is_nan()
                    || (sigma * sigma - s2).abs() > 1e-12 * s2.max(f64::MIN_POSITIVE))
            {
                return Err(DpdError::SigmaContradictsFdt {
                    sigma,
                    gamma: p.gamma,
                    kt,
                    expected_sq: s2,
                });
            }
            prepared.push(Prepared {
                a: p.a,
                gamma: p.gamma,
                sigma: s2.sqrt(),
                rc2: p.rc * p.rc,
                inv_rc: 1.0 / p.rc,
                half_a_rc: 0.5 * p.a * p.rc,
            });
        }
        let table = crate::pair_table(n_species, &prepared)?;
        let max_rc = pairs.iter().map(|p| p.rc).fold(0.0, f64::max);
        Ok(Self { table, max_rc, kt })
    }

    /// The noise amplitude `sigma = sqrt(2 gamma kT)` of a species pair.
    pub fn sigma(&self, si: u16, sj: u16) -> f64 {
        self.table.get(si, sj).sigma
    }

    /// The temperature the noise is set for.
    pub fn kt(&self) -> f64 {
        self.kt
    }

    /// Conservative energy `a rc w^2 / 2` at squared distance `r2`.
    pub fn conservative_energy(&self, si: u16, sj: u16, r2: f64) -> f64 {
        let p = self.table.get(si, sj);
        if r2 >= p.rc2 {
            return 0.0;
        }
        let w = 1.0 - r2.sqrt() * p.inv_rc;
        p.half_a_rc * w * w
    }
}

impl<V: Vector> ForceTerm<V> for Dpd {
    fn name(&self) -> &str {
        "DPD"
    }

    fn range(&self) -> Option<f64> {
        Some(self.max_rc)
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let p = ctx.particles;
        let (vel, sp, id) = (&p.vel, &p.species, &p.id);
        let step = ctx.clock.step;
        let inv_sqrt_dt = 1.0 / ctx.clock.dt.sqrt();
        let random = ctx.random;
        let (table, rc) = (&self.table, self.max_rc);
        // Forces (and, when asked, the conservative energy and virial) of one pair.
        let pair = |i: usize, j: usize, d: V, r2: f64| -> (V, f64, V) {
            // The random number is the expensive part: the range is tested first.
            let Some(c) = conservative(table, sp[i], sp[j], d, r2) else {
                return (V::ZERO, 0.0, V::ZERO);
            };
            let q = c.params;
            // A pair without friction (a conservative-only scene, e.g. under Lowe-Andersen)
            // draws no random number.
            let f = if q.gamma == 0.0 {
                c.fc
            } else {
                let theta = normal(&mut random.pair(streams::DPD_PAIR, step, id[i], id[j]));
                let fd = -q.gamma * c.w * c.w * c.e.dot(vel[i] - vel[j]);
                c.fc + fd + q.sigma * c.w * theta * inv_sqrt_dt
            };
            (c.e * f, q.half_a_rc * c.w * c.w, c.e * c.fc)
        };
        pmcore::pair::force_pass(ctx, rc, force, need, pair)
    }

    /// The conservative force's share, `w_i = (1/2) sum_j a (1 - r/rc) r`: the part of the
    /// virial [`ForceTerm::add_forces`] returns (the dissipative and random forces average to
    /// no pressure at equilibrium and are left out of it; no random number is drawn).
    fn add_particle_virials(
        &self,
        ctx: &ForceContext<'_, V>,
        out: &mut [f64],
    ) -> Result<(), pmcore::NoParticleVirial> {
        let (table, sp) = (&self.table, &ctx.particles.species);
        pmcore::pair::virial_pass(ctx, self.max_rc, out, |i, j, d, r2| {
            let fw = conservative(table, sp[i], sp[j], d, r2).map_or(V::ZERO, |c| c.e * c.fc);
            (V::ZERO, 0.0, fw)
        });
        Ok(())
    }
}

/// The conservative part of a DPD pair inside its cutoff: the unit vector `e = d / r`, the
/// weight `w = 1 - r / rc`, `F^C = a w`, and the pair's parameters.
struct Conservative<'a, V> {
    params: &'a Prepared,
    e: V,
    w: f64,
    fc: f64,
}

/// [`Conservative`] of species `si`, `sj` at separation `d` (`r2 = |d|^2`); `None` at and
/// beyond the cutoff and for coincident particles (no direction).
#[inline(always)]
fn conservative<V: Vector>(
    table: &PairTable<Prepared>,
    si: u16,
    sj: u16,
    d: V,
    r2: f64,
) -> Option<Conservative<'_, V>> {
    let q = table.get(si, sj);
    if r2 >= q.rc2 || r2 == 0.0 {
        return None;
    }
    let r = r2.sqrt();
    let w = 1.0 - r * q.inv_rc;
    Some(Conservative {
        params: q,
        e: d * (1.0 / r),
        w,
        fc: q.a * w,
    })
}
