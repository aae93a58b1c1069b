//! The Lowe-Andersen thermostat.

use crate::DpdError;
use pmcore::random::{normal, streams, uniform};
use pmcore::{Modifier, ModifierContext, Stage, Vector};

/// Lowe (1999): after each step of a conservative-force integration, every pair closer than
/// `rc` is, with probability `Gamma dt` (`dt` the scene's, `ctx.clock.dt`), given a new relative velocity along its axis `e`,
/// drawn from the Maxwell-Boltzmann distribution of the relative velocity (variance
/// `kT / mu`, `mu = m_i m_j / (m_i + m_j)`: `2 kT / m` for equal masses), keeping the pair's
/// centre-of-mass velocity:
///
/// `Delta = mu (xi sqrt(kT / mu) - e . v_ij) e;  v_i += Delta / m_i;  v_j -= Delta / m_j`.
///
/// Momentum is conserved pair by pair. Pairs are thermalised one after another (each sees
/// the pairs before it), in an order fixed by the geometry; the random numbers come from
/// the pair stream `(seed, LOWE_ANDERSEN, step, min id, max id)`, so any thread count gives
/// the same trajectory. Temperature control does not depend on dt (unlike DPD's
/// dissipative-random pair).
#[derive(Clone, Debug, PartialEq)]
pub struct LoweAndersen {
    kt: f64,
    rate: f64,
    rc: f64,
}

impl LoweAndersen {
    /// Temperature `kt`, pair collision rate `Gamma` (per unit time), range `rc`.
    pub fn new(kt: f64, rate: f64, rc: f64) -> Result<Self, DpdError> {
        let bad = |what, value, expected| DpdError::OutOfRange {
            what,
            value,
            expected,
        };
        if !(kt.is_finite() && kt > 0.0) {
            return Err(bad("kT", kt, "a positive temperature"));
        }
        if !(rc.is_finite() && rc > 0.0) {
            return Err(bad("cutoff", rc, "a positive cutoff"));
        }
        if !(rate.is_finite() && rate > 0.0) {
            return Err(bad("Gamma", rate, "a positive collision rate"));
        }
        Ok(Self { kt, rate, rc })
    }

    /// Refuses a time step whose collision probability per step `Gamma dt` exceeds 1.
    pub fn check_time_step(&self, dt: f64) -> Result<(), DpdError> {
        let probability = self.rate * dt;
        if probability > 1.0 {
            return Err(DpdError::OutOfRange {
                what: "Gamma dt",
                value: probability,
                expected: "a collision probability per step in (0, 1]",
            });
        }
        Ok(())
    }

    /// The collision rate `Gamma`.
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

impl<V: Vector> Modifier<V> for LoweAndersen {
    fn name(&self) -> &str {
        "Lowe-Andersen thermostat"
    }

    fn stages(&self) -> &'static [Stage] {
        &[Stage::EndStep]
    }

    fn range(&self) -> Option<f64> {
        Some(self.rc)
    }

    fn apply(&mut self, _stage: Stage, ctx: &mut ModifierContext<'_, V>) {
        let list = ctx
            .neighbours
            .expect("a modifier with a range always gets a neighbour list");
        let p = &mut *ctx.particles;
        let inv_mass = p.inv_mass_of_species().to_vec();
        let (pos, species, id, frozen) = (&p.pos, &p.species, &p.id, &p.frozen);
        let (random, step) = (ctx.random, ctx.clock.step);
        let (kt, prob) = (self.kt, self.rate * ctx.clock.dt);
        list.for_each_pair_mut(
            pos,
            ctx.bx,
            self.rc * self.rc,
            &mut p.vel,
            |i, j, d, r2, vi, vj| {
                if r2 == 0.0 || frozen[i] || frozen[j] {
                    return;
                }
                let mut g = random.pair(streams::LOWE_ANDERSEN, step, id[i], id[j]);
                if uniform(&mut g) >= prob {
                    return;
                }
                let (wi, wj) = (inv_mass[species[i] as usize], inv_mass[species[j] as usize]);
                let mu = 1.0 / (wi + wj);
                let e = d * (1.0 / r2.sqrt());
                let new_relative = normal(&mut g) * (kt / mu).sqrt();
                let delta = e * (mu * (new_relative - e.dot(*vi - *vj)));
                *vi += delta * wi;
                *vj -= delta * wj;
            },
        );
    }

    fn conserves_momentum(&self) -> bool {
        true
    }
}
