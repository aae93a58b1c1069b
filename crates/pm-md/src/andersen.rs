//! The Andersen thermostat.

use crate::{MdError, positive};
use pmcore::random::{normal, streams, uniform};
use pmcore::{Modifier, ModifierContext, Stage, Vector};
use rayon::prelude::*;

/// Andersen (1980): at the end of every step each mobile particle, with probability
/// `nu dt` (`dt` the scene's, `ctx.clock.dt`), gets a fresh velocity from the Maxwell-Boltzmann distribution at `kT`
/// (each component normal with variance `kT / m`). Samples the canonical ensemble; does not
/// conserve momentum. Random numbers per (seed, step, particle id), so any thread count
/// gives the same trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Andersen {
    kt: f64,
    nu: f64,
}

impl Andersen {
    /// Collision frequency `nu` per particle, temperature `kt`.
    pub fn new(kt: f64, nu: f64) -> Result<Self, MdError> {
        positive("temperature", kt)?;
        positive("collision frequency", nu)?;
        Ok(Self { kt, nu })
    }

    /// Refuses a time step whose collision probability `nu dt` exceeds 1.
    pub fn check_time_step(&self, dt: f64) -> Result<(), MdError> {
        let p = self.nu * dt;
        if p > 1.0 {
            return Err(MdError::RateTooHigh {
                what: "collision frequency",
                rate: self.nu,
                dt,
                p,
            });
        }
        Ok(())
    }
}

impl<V: Vector> Modifier<V> for Andersen {
    fn name(&self) -> &str {
        "Andersen thermostat"
    }

    fn stages(&self) -> &'static [Stage] {
        &[Stage::EndStep]
    }

    fn apply(&mut self, _stage: Stage, ctx: &mut ModifierContext<'_, V>) {
        let p = &mut *ctx.particles;
        let inv_mass = p.inv_mass_of_species().to_vec();
        let (random, step) = (ctx.random, ctx.clock.step);
        let (kt, prob) = (self.kt, self.nu * ctx.clock.dt);
        p.vel
            .par_iter_mut()
            .zip(p.id.par_iter())
            .zip(p.species.par_iter().zip(p.frozen.par_iter()))
            .for_each(|((v, &id), (&s, &frozen))| {
                if frozen {
                    return;
                }
                let mut g = random.particle(streams::ANDERSEN, step, id);
                if uniform(&mut g) < prob {
                    let sd = (kt * inv_mass[s as usize]).sqrt();
                    *v = V::from_fn(|_| sd * normal(&mut g));
                }
            });
    }

    fn conserves_momentum(&self) -> bool {
        false
    }
}
