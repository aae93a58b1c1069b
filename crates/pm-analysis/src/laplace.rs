//! The surface tension of a drop from the Laplace law, `P_in - P_out = gamma (D - 1) / R`
//! (physics.md section 7, "Oscillating droplet"): `gamma = R (P_in - P_out)` in 2D and
//! `R (P_in - P_out) / 2` in 3D ([`laplace_tension`]), with the pressures of two regions from
//! the virial per particle ([`region_pressure`], physics.md eq. 12 restricted to a region):
//!
//! - inside: the ball of radius `R / 2` about the drop's centre (where
//!   [`Droplet::liquid_density`] is measured); outside: beyond `R + 2 link` (where
//!   [`Droplet::vapour_density`] is).
//! - The virial share `w_i = (1/2) sum_j r_ij . f_ij` of particle i comes from the force
//!   terms themselves (`pmcore::ForceTerm::add_particle_virials`, recorded at every observed
//!   step by a `pmcore::ParticleVirialTap`): every term that reports enters, and a scene
//!   with a term that does not is refused when the tap is installed, naming the term.

use crate::droplet::{Droplet, ball_volume};
use pmcore::{Particles, SimBox, Vector};

/// `gamma` from the Laplace law `P_in - P_out = gamma (D - 1) / R` (2D: `R dP`; 3D: `R dP / 2`).
pub fn laplace_tension(dim: usize, radius: f64, p_in: f64, p_out: f64) -> f64 {
    radius * (p_in - p_out) / (dim as f64 - 1.0)
}

/// The virial pressure of the particles in a region (physics.md eq. 12 restricted to it):
/// `P = sum_{i in region} (m_i v_i^2 + w_i) / (D V)`, with `w_i` the particle's share of the
/// virial (`pmcore::ParticleVirialTap::shares`, by slot) and `V` the region's volume.
/// `inside(slot)` says which particles are in it.
pub fn region_pressure<V: Vector>(
    particles: &Particles<V>,
    virial: &[f64],
    volume: f64,
    inside: impl Fn(usize) -> bool,
) -> f64 {
    let sum: f64 = (0..particles.len())
        .filter(|&i| inside(i))
        .map(|i| particles.mass(i) * particles.vel[i].norm2() + virial[i])
        // From +0: an empty region (a drop in vacuum) has pressure 0, not `-0` (`sum`'s start).
        .fold(0.0, |a, b| a + b);
    sum / (V::DIM as f64 * volume)
}

/// The region pressures of a drop and the tension they give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaplaceValues {
    /// Pressure of the ball of radius `R / 2` about the centre.
    pub inside: f64,
    /// Pressure beyond `R + 2 link` (NaN when that region does not fit in the box).
    pub outside: f64,
    /// [`laplace_tension`] of the two (NaN with `outside`).
    pub tension: f64,
}

/// The pressures inside and outside `drop` (found with link distance `link`) from the
/// virial shares `virial` (by slot of `p`), and the Laplace tension.
pub fn measure<V: Vector>(
    p: &Particles<V>,
    bx: &SimBox<V>,
    virial: &[f64],
    drop: &Droplet,
    link: f64,
    include: impl Fn(usize) -> bool,
) -> LaplaceValues {
    let centre = V::from_fn(|a| drop.centre[a]);
    let (core, outer) = (0.5 * drop.radius, drop.radius + 2.0 * link);
    let r2 = |i: usize| bx.min_image(p.pos[i] - centre).norm2();
    let inside = region_pressure(p, virial, ball_volume(V::DIM, core), |i| {
        include(i) && r2(i) < core * core
    });
    let outside = if outer < bx.half_min_periodic_length() {
        region_pressure(p, virial, bx.volume() - ball_volume(V::DIM, outer), |i| {
            include(i) && r2(i) > outer * outer
        })
    } else {
        f64::NAN
    };
    LaplaceValues {
        inside,
        outside,
        tension: laplace_tension(V::DIM, drop.radius, inside, outside),
    }
}
