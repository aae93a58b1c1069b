//! A pulling field that holds a drop deformed, switched off at a chosen time: the start of a
//! shape-relaxation run (review fig. 9) from a drop *equilibrated in its deformed shape*, so
//! that what follows the release is the drop's own n = 2 relaxation, free of the heat and
//! expansion an affine stretch of a dense liquid sets off ([`super::deform`]).
//!
//! On every mobile particle, until time `until`, the force per unit mass along axis `a` is
//!
//! `f_a / m = k_a (L_a / 2 pi) sin(2 pi (x_a - c_a) / L_a)`, `k_x = k`, `k_others = -k / (D - 1)`,
//!
//! about the box centre `c`: near the centre the traceless straining field
//! `k (x, -y/(D-1), ...)`, smooth and periodic across the box (a far vapour particle is not
//! flung away). It is the gradient of `U = sum_a m k_a (L_a / 2 pi)^2 cos(2 pi (x_a - c_a) / L_a)`,
//! reported as the energy. The field's net force is taken off every particle in proportion
//! to its mass, so the total momentum is kept (a drop off the centre, or the vapour, would
//! otherwise be set drifting); the energy then misses the work of that uniform part. In the linear (small-drop) limit a drop of tension `gamma`,
//! density `rho` and radius `R` settles at the P2 amplitude `eps = k rho R^3 / (8 gamma)`
//! (3D; the field's work `(2 pi / 5) k rho R^5 eps` against the surface energy
//! `1.6 pi gamma R^2 eps^2`), i.e. `eps = k / omega^2` with Rayleigh's `omega`.

use crate::effect::{EnergyVirial, ForceContext, ForceTerm, Need};
use crate::error::CoreError;
use crate::vector::Vector;
use std::f64::consts::PI;

/// The periodic straining field, on until a time (see the module).
#[derive(Clone, Debug)]
pub struct StrainField {
    strength: f64,
    until: f64,
}

impl StrainField {
    /// A field of strength `strength` (finite; positive stretches along x) acting while the
    /// time is below `until` (>= 0).
    pub fn new(strength: f64, until: f64) -> Result<Self, CoreError> {
        if !strength.is_finite() {
            return Err(CoreError::BadParameter {
                what: "strain field strength",
                value: strength,
                expected: "a finite rate squared",
            });
        }
        if !(until.is_finite() && until >= 0.0) {
            return Err(CoreError::BadParameter {
                what: "strain field until",
                value: until,
                expected: "a time >= 0",
            });
        }
        Ok(Self { strength, until })
    }
}

impl<V: Vector> ForceTerm<V> for StrainField {
    fn name(&self) -> &str {
        "strain field"
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        // Off from the first step that starts at or after `until`.
        if ctx.clock.time >= self.until {
            return EnergyVirial::default();
        }
        let p = ctx.particles;
        let lengths = ctx.bx.lengths();
        let across = -self.strength / (V::DIM as f64 - 1.0);
        let k = V::from_fn(|a| if a == 0 { self.strength } else { across });
        let wave = V::from_fn(|a| 2.0 * PI / lengths.get(a));
        let mut energy = 0.0;
        let field: Vec<V> = (0..p.len())
            .map(|i| {
                if p.frozen[i] {
                    return V::ZERO;
                }
                let m = p.mass(i);
                let phase = V::from_fn(|a| wave.get(a) * (p.pos[i].get(a) - 0.5 * lengths.get(a)));
                if need == Need::Observables {
                    for a in 0..V::DIM {
                        energy += m * k.get(a) * phase.get(a).cos() / wave.get(a).powi(2);
                    }
                }
                V::from_fn(|a| m * k.get(a) * phase.get(a).sin() / wave.get(a))
            })
            .collect();
        // The net force, taken off in proportion to mass (a serial sum in slot order, which
        // the neighbour sort fixes independently of the thread count).
        let (mut net, mut mass) = (V::ZERO, 0.0);
        for i in (0..p.len()).filter(|&i| !p.frozen[i]) {
            net += field[i];
            mass += p.mass(i);
        }
        let mean = net * (1.0 / mass.max(f64::MIN_POSITIVE));
        for (i, f) in force.iter_mut().enumerate() {
            if !p.frozen[i] {
                *f += field[i] - mean * p.mass(i);
            }
        }
        EnergyVirial {
            energy,
            ..EnergyVirial::default()
        }
    }

    /// None: a one-body field has no pair virial (its [`EnergyVirial`] virial is 0), so the
    /// region pressures while it acts are those of the pair forces alone.
    fn add_particle_virials(
        &self,
        _ctx: &ForceContext<'_, V>,
        _out: &mut [f64],
    ) -> Result<(), crate::NoParticleVirial> {
        Ok(())
    }

    fn conserves_momentum(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bonds::Bonds;
    use crate::effect::Clock;
    use crate::particles::{Particles, Species};
    use crate::random::RandomSource;
    use crate::simbox::SimBox;
    use glam::DVec3;

    /// The field on a particle of mass 2 at `x` (twice its force: a second particle of mass 2
    /// sits at the centre, where the field vanishes, and takes half the net force back) and
    /// the energy, at time `time`; asserts that the two forces cancel.
    fn evaluate(field: &mut StrainField, x: DVec3, time: f64) -> (DVec3, f64) {
        let bx = SimBox::periodic(DVec3::new(20.0, 16.0, 12.0)).unwrap();
        let species = vec![Species {
            name: "A".into(),
            mass: 2.0,
        }];
        let centre = DVec3::new(10.0, 8.0, 6.0);
        let p = Particles::new(species, vec![x, centre], vec![DVec3::ZERO; 2], vec![0; 2]).unwrap();
        let bonds = Bonds::default();
        let random = RandomSource::new(1);
        let ctx = ForceContext {
            particles: &p,
            bx: &bx,
            neighbours: None,
            bonds: &bonds,
            clock: Clock {
                step: 1,
                time,
                dt: 0.01,
            },
            random: &random,
        };
        let mut f = vec![DVec3::ZERO; 2];
        let e = field.add_forces(&ctx, &mut f, Need::Observables).energy;
        assert_eq!(f[0] + f[1], DVec3::ZERO, "momentum kept");
        // The centre particle's own energy is the constant m sum_a k_a / q_a^2.
        let q = DVec3::new(20.0, 16.0, 12.0).recip() * (2.0 * PI);
        let k = DVec3::new(field.strength, -field.strength / 2.0, -field.strength / 2.0);
        let e_centre = 2.0 * (k / (q * q)).element_sum();
        (f[0] * 2.0, e - e_centre)
    }

    #[test]
    fn force_is_minus_the_energy_gradient_and_switches_off() {
        // Central differences of step h: truncation h^2 |U'''| / 6 with |U'''| <= m k 2 pi / L
        // ~ 0.05 here, round-off eps |U| / h ~ 1e-16 * 10 / 1e-5: both below 1e-9.
        let mut field = StrainField::new(0.05, 10.0).unwrap();
        let x = DVec3::new(13.1, 5.2, 8.9);
        let (f, _) = evaluate(&mut field, x, 0.0);
        let h = 1e-5;
        for a in 0..3 {
            let dx = DVec3::from_fn(|b| if a == b { h } else { 0.0 });
            let up = evaluate(&mut field, x + dx, 0.0).1;
            let down = evaluate(&mut field, x - dx, 0.0).1;
            let minus_grad = -(up - down) / (2.0 * h);
            assert!(
                (f.get(a) - minus_grad).abs() < 1e-9,
                "axis {a}: {} vs {minus_grad}",
                f.get(a)
            );
        }
        // Near the centre: the straining field m k (x, -y/2, -z/2), to the relative
        // (q d)^2 / 6 <= 1e-5 of the sine's curvature at the offset d.
        let (f, _) = evaluate(&mut field, DVec3::new(10.01, 8.0, 6.0), 0.0);
        assert!((f.x - 2.0 * 0.05 * 0.01).abs() < 1e-5 * 1e-3, "{f:?}");
        let (f, _) = evaluate(&mut field, DVec3::new(10.0, 8.02, 6.0), 0.0);
        assert!(
            (f.y + 2.0 * 0.025 * 0.02).abs() < 1e-5 * 1e-3 * 1.1,
            "{f:?}"
        );
        let (f, _) = evaluate(&mut field, x, 10.0);
        assert_eq!(f, DVec3::ZERO, "off at t = until");
    }
}
