//! The virial per particle, from the force terms themselves
//! ([`ForceTerm::add_particle_virials`]): particle i's share `w_i = (1/2) sum_j r_ij . f_ij`
//! of the pair virial, whose sum over a region gives that region's virial pressure
//! (physics.md eq. 12 restricted to it; the Laplace tension of a drop).
//!
//! - [`Scene::particle_virials`]: the shares now, between steps.
//! - [`ParticleVirialTap`]: the shares at every observed step, for an [`crate::Observer`]
//!   (which sees the particles but not the terms): the scene's terms are wrapped so that a
//!   force evaluation that returns the virial (`Need::Observables`) also fills the tap. The
//!   wrapped terms compute the same forces in the same order; the shares are an extra pass
//!   that changes no state, so the trajectory is bitwise that of the bare scene.

pub use crate::effect::NoParticleVirial;
use crate::effect::{EnergyVirial, ForceContext, ForceTerm, Need};
use crate::scene::Scene;
use crate::vector::Vector;
use std::sync::{Arc, Mutex, PoisonError};

/// The sum over `terms` of their shares, by slot, for the system of `ctx`.
fn sum_over_terms<V: Vector>(
    terms: &[&dyn ForceTerm<V>],
    ctx: &ForceContext<'_, V>,
) -> Result<Vec<f64>, NoParticleVirial> {
    let mut out = vec![0.0; ctx.particles.len()];
    for t in terms {
        t.add_particle_virials(ctx, &mut out)?;
    }
    Ok(out)
}

impl<V: Vector> Scene<V> {
    /// Each particle's share of the virial of all force terms, by slot, at the current
    /// positions (the forces of the last evaluation are at these positions at every step
    /// boundary; the neighbour list is the scene's). Fails naming the first term that does
    /// not report.
    pub fn particle_virials(&self) -> Result<Vec<f64>, NoParticleVirial> {
        let sys = &self.system;
        let ctx = ForceContext {
            particles: &sys.particles,
            bx: &sys.bx,
            neighbours: sys.neighbours.as_ref(),
            bonds: &sys.bonds,
            clock: sys.clock,
            random: &sys.random,
        };
        let terms: Vec<&dyn ForceTerm<V>> = self.effects.terms.iter().map(|t| &**t).collect();
        sum_over_terms(&terms, &ctx)
    }
}

/// The virial shares of the last observed force evaluation, by slot, shared between the
/// wrapped terms (which fill it) and an observer (which reads it).
#[derive(Clone, Debug, Default)]
pub struct ParticleVirialTap {
    shares: Arc<Mutex<Vec<f64>>>,
}

impl ParticleVirialTap {
    /// Wraps the terms of `scene` so that every observed force evaluation records the virial
    /// shares, and records those of the current state (the step-0 sample). Refuses a scene
    /// with a term that does not report, naming it.
    pub fn install<V: Vector>(scene: &mut Scene<V>) -> Result<Self, NoParticleVirial> {
        let tap = Self {
            shares: Arc::new(Mutex::new(scene.particle_virials()?)),
        };
        let terms = std::mem::take(&mut scene.effects.terms);
        scene.effects.terms = terms
            .into_iter()
            .enumerate()
            .map(|(k, inner)| {
                Box::new(Tapped {
                    inner,
                    // The first term of an evaluation starts the sum.
                    first: k == 0,
                    tap: tap.clone(),
                }) as Box<dyn ForceTerm<V>>
            })
            .collect();
        Ok(tap)
    }

    /// Records the shares of `scene` now ([`Scene::particle_virials`]): for a caller that
    /// steps the scene itself and measures at steps no observer was due at (which the
    /// wrapped terms do not record).
    pub fn refresh<V: Vector>(&self, scene: &Scene<V>) -> Result<(), NoParticleVirial> {
        let shares = scene.particle_virials()?;
        *self.shares.lock().unwrap_or_else(PoisonError::into_inner) = shares;
        Ok(())
    }

    /// The shares of the last observed evaluation, by slot (the slots of the particles an
    /// observer is handed at that step).
    pub fn shares(&self) -> Vec<f64> {
        self.shares
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }
}

/// A scene's term with its virial shares recorded on observed evaluations.
struct Tapped<V: Vector> {
    inner: Box<dyn ForceTerm<V>>,
    first: bool,
    tap: ParticleVirialTap,
}

impl<V: Vector> ForceTerm<V> for Tapped<V> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn range(&self) -> Option<f64> {
        self.inner.range()
    }
    fn prepare(&mut self, ctx: &ForceContext<'_, V>) {
        self.inner.prepare(ctx);
    }
    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let ev = self.inner.add_forces(ctx, force, need);
        if need == Need::Observables {
            let mut shares = self
                .tap
                .shares
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            if self.first {
                shares.clear();
                shares.resize(ctx.particles.len(), 0.0);
            }
            self.inner
                .add_particle_virials(ctx, &mut shares)
                .expect("checked when the tap was installed");
        }
        ev
    }
    fn conserves_momentum(&self) -> bool {
        self.inner.conserves_momentum()
    }
    fn add_particle_virials(
        &self,
        ctx: &ForceContext<'_, V>,
        out: &mut [f64],
    ) -> Result<(), NoParticleVirial> {
        self.inner.add_particle_virials(ctx, out)
    }
}
