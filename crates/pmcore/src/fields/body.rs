//! A uniform body force: gravity, or the pressure gradient that drives a channel flow
//! (physics.md eq. 22 for SPH; the gravity of the review's drop and porous-flow figures).

use crate::effect::{EnergyVirial, ForceContext, ForceTerm, Need};
use crate::vector::Vector;

/// `f_i = m_i g` on every mobile particle of the chosen species; frozen particles feel none.
///
/// The potential energy reported on observed steps is `-sum_i m_i g . x_i` over unwrapped
/// positions, so `E_kin + E` is conserved without a thermostat. A body force does not conserve
/// momentum: it adds `M g dt` per step.
#[derive(Clone, Debug)]
pub struct BodyForce<V: Vector> {
    acceleration: V,
    /// `acts_on[s]` is whether species `s` feels the force.
    acts_on: Vec<bool>,
}

impl<V: Vector> BodyForce<V> {
    /// A body force of acceleration `g` on the species with `acts_on[s] == true`.
    pub fn new(acceleration: V, acts_on: Vec<bool>) -> Self {
        Self {
            acceleration,
            acts_on,
        }
    }

    /// The acceleration `g`.
    pub fn acceleration(&self) -> V {
        self.acceleration
    }
}

impl<V: Vector> ForceTerm<V> for BodyForce<V> {
    fn name(&self) -> &str {
        "body force"
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let p = ctx.particles;
        let mut energy = 0.0;
        for (i, f) in force.iter_mut().enumerate() {
            let s = p.species[i] as usize;
            if p.frozen[i] || !self.acts_on.get(s).copied().unwrap_or(false) {
                continue;
            }
            let m = p.mass(i);
            *f += self.acceleration * m;
            if need == Need::Observables {
                energy -= m * self.acceleration.dot(p.pos[i]);
            }
        }
        EnergyVirial {
            energy,
            ..EnergyVirial::default()
        }
    }

    fn conserves_momentum(&self) -> bool {
        false
    }
}
