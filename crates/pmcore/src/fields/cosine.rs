//! The periodic-Poiseuille (sinusoidal transverse force) viscosity method: a body force
//! `f_x = m A cos(k z)`, `k = 2 pi / L_z`, on every mobile particle of a periodic box drives
//! the steady shear flow `u_x(z) = U cos(k z)` of the Navier-Stokes equation
//! `rho du/dt = eta d2u/dz2 + rho A cos(k z)`, with
//!
//! `U = rho A / (eta k^2) = A rho L_z^2 / (4 pi^2 eta)`, so `eta = rho A / (k^2 U)`
//!
//! (`rho` the mass density; Gosling, McDonald and Singer 1973; Hess 2002, J. Chem. Phys. 116,
//! 209). The flow relaxes to it with the time `rho / (eta k^2)`. The amplitude is read as the
//! mode's projection `U = 2 sum_i m_i v_x,i cos(k z_i) / sum_i m_i`, exact for the steady
//! profile in a fluid of uniform density, so no binning is needed. The flow axis is the
//! first, the gradient axis the last (z in 3D, y in 2D).

use crate::effect::{EnergyVirial, ForceContext, ForceTerm, Need};
use crate::error::CoreError;
use crate::particles::Particles;
use crate::simbox::SimBox;
use crate::vector::Vector;
use std::f64::consts::PI;

/// `f_i = m_i A cos(2 pi z_i / L_z) e_x` on every mobile particle. Not a potential force (its
/// curl is not zero), so it reports no energy; it does not conserve momentum exactly (the
/// sum of `cos(k z_i)` fluctuates around 0).
#[derive(Clone, Debug)]
pub struct CosineForce {
    amplitude: f64,
    /// `k = 2 pi / L` along the gradient axis.
    wavenumber: f64,
}

impl CosineForce {
    /// A force of acceleration amplitude `amplitude` in the periodic box `bx`, whose last axis
    /// must be periodic.
    pub fn new<V: Vector>(amplitude: f64, bx: &SimBox<V>) -> Result<Self, CoreError> {
        if !amplitude.is_finite() {
            return Err(CoreError::BadParameter {
                what: "cosine force amplitude",
                value: amplitude,
                expected: "a finite acceleration",
            });
        }
        let axis = V::DIM - 1;
        if !bx.is_periodic(axis) {
            return Err(CoreError::BadParameter {
                what: "cosine force: box length along the gradient axis",
                value: bx.lengths().get(axis),
                expected: "a periodic gradient axis (the last one)",
            });
        }
        Ok(Self {
            amplitude,
            wavenumber: 2.0 * PI / bx.lengths().get(axis),
        })
    }

    /// The acceleration amplitude `A`.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// `k = 2 pi / L_z`.
    pub fn wavenumber(&self) -> f64 {
        self.wavenumber
    }

    /// The flow's amplitude `U = 2 sum m v_x cos(k z) / sum m` over the mobile particles.
    pub fn velocity_amplitude<V: Vector>(&self, p: &Particles<V>) -> f64 {
        let axis = V::DIM - 1;
        let (mut projection, mut mass) = (0.0, 0.0);
        for i in (0..p.len()).filter(|&i| !p.frozen[i]) {
            let m = p.mass(i);
            projection += m * p.vel[i].get(0) * (self.wavenumber * p.pos[i].get(axis)).cos();
            mass += m;
        }
        2.0 * projection / mass
    }

    /// The shear viscosity `eta = rho A / (k^2 U)` from a mean amplitude `U` at mass density
    /// `rho`.
    pub fn viscosity(&self, mass_density: f64, velocity_amplitude: f64) -> f64 {
        mass_density * self.amplitude / (self.wavenumber.powi(2) * velocity_amplitude)
    }
}

impl<V: Vector> ForceTerm<V> for CosineForce {
    fn name(&self) -> &str {
        "cosine force"
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        _need: Need,
    ) -> EnergyVirial {
        let p = ctx.particles;
        let axis = V::DIM - 1;
        for (i, f) in force.iter_mut().enumerate() {
            if p.frozen[i] {
                continue;
            }
            let a = p.mass(i) * self.amplitude * (self.wavenumber * p.pos[i].get(axis)).cos();
            *f += V::from_fn(|d| if d == 0 { a } else { 0.0 });
        }
        EnergyVirial::default()
    }

    fn conserves_momentum(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn amplitude_of_an_imposed_profile() {
        // u_x = 0.3 cos(k z) on a regular grid along z: the projection returns 0.3.
        let bx = SimBox::periodic(DVec3::new(4.0, 4.0, 8.0)).unwrap();
        let force = CosineForce::new(0.01, &bx).unwrap();
        let n = 64;
        let pos: Vec<DVec3> = (0..n)
            .map(|i| DVec3::new(0.0, 0.0, 8.0 * i as f64 / n as f64))
            .collect();
        let vel = pos
            .iter()
            .map(|x| DVec3::new(0.3 * (force.wavenumber() * x.z).cos(), 0.0, 0.0))
            .collect();
        let species = vec![crate::Species {
            name: "A".into(),
            mass: 2.0,
        }];
        let p = Particles::new(species, pos, vel, vec![0; n]).unwrap();
        assert!((force.velocity_amplitude(&p) - 0.3).abs() < 1e-12);
        // eta = rho A L^2 / (4 pi^2 U).
        let eta = force.viscosity(3.0, 0.3);
        assert!((eta - 3.0 * 0.01 * 64.0 / (4.0 * PI * PI * 0.3)).abs() < 1e-12);
    }
}
