//! A planar liquid slab across axis `n` of a periodic box, with two flat interfaces: the
//! surface tension without a curved interface or a region virial (review fig. 9: the
//! reference for the Laplace and Lamb tensions of a drop).
//!
//! - Tension, the mechanical route (Kirkwood and Buff 1949; the slab form of e.g. Alejandre,
//!   Tildesley and Chapela 1995): `gamma = int (P_N - P_T(z)) dz` across one interface, so
//!   with the pressure tensor averaged over the box (`pmcore::observables::pressure_tensor`,
//!   kinetic plus pair virial) and two interfaces `gamma = (L_n / 2) (P_nn - P_tt)`, `P_tt`
//!   the mean of the tangential diagonal entries ([`tension`]). It holds for any pairwise
//!   central force; the SPH pressure term and the van der Waals attraction on its own kernel
//!   are such forces (pm-sph `Sph`, `VdwAttraction`), so their virial is the mechanical one.
//! - Profile: the slab's centre `c` is the circular mean of the positions along `n`; with
//!   `z_i` the minimum-image distance from it ([`heights`]), the equimolar thickness `h`
//!   solves `N = A (rho_l h + rho_v (L_n - h))` (`A` the tangential area), the liquid density
//!   `rho_l` counted in the core `|z| < h / 4` and the vapour density `rho_v` beyond
//!   `h / 2 + margin` (a fixed-point iteration from `h = 4 median |z|`, exact for a uniform
//!   slab without vapour; [`profile`]).

use pmcore::{Observables, Particles, SimBox, Vector};
use std::f64::consts::TAU;

/// `gamma = (L_n / 2) (P_nn - P_tt)` from the pressure tensor of a sample, normal `normal`.
pub fn tension<V: Vector>(obs: &Observables, bx: &SimBox<V>, normal: usize) -> f64 {
    let t = &obs.pressure_tensor;
    let tangential = (0..V::DIM).filter(|&a| a != normal);
    let p_tt = tangential.clone().map(|a| t[a]).sum::<f64>() / tangential.count() as f64;
    0.5 * bx.lengths().get(normal) * (t[normal] - p_tt)
}

/// The distance `z_i` of each particle (by slot) from the slab's centre along `normal`,
/// minimum image; the centre is the circular mean of the particles where `include(slot)`.
pub fn heights<V: Vector>(
    p: &Particles<V>,
    bx: &SimBox<V>,
    normal: usize,
    include: impl Fn(usize) -> bool,
) -> Vec<f64> {
    let l = bx.lengths().get(normal);
    let (mut s, mut c) = (0.0, 0.0);
    for i in (0..p.len()).filter(|&i| include(i)) {
        let phase = TAU * p.pos[i].get(normal) / l;
        s += phase.sin();
        c += phase.cos();
    }
    let centre = l * s.atan2(c) / TAU;
    p.pos
        .iter()
        .map(|r| {
            let d = r.get(normal) - centre;
            d - l * (d / l).round()
        })
        .collect()
}

/// The slab's shape and densities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    /// Equimolar thickness `h`.
    pub thickness: f64,
    /// Density of the core `|z| < h / 4`.
    pub liquid: f64,
    /// Density beyond `h / 2 + margin` (NaN when that region is empty of space).
    pub vapour: f64,
}

/// Fixed-point passes of the equimolar thickness (the counts are step functions of `h`,
/// so it settles within a few, or alternates between two neighbouring values).
const PASSES: usize = 30;

/// The equimolar thickness and the two densities from the heights `z` of the analysed
/// particles, the tangential `area`, the box `length` along the normal and the vapour
/// region's `margin` beyond the interface (all NaN without particles).
pub fn profile(mut z: Vec<f64>, area: f64, length: f64, margin: f64) -> Profile {
    for h in &mut z {
        *h = h.abs();
    }
    z.sort_by(f64::total_cmp);
    if z.is_empty() {
        return Profile {
            thickness: f64::NAN,
            liquid: f64::NAN,
            vapour: f64::NAN,
        };
    }
    // Particles with |z| below `x` (z sorted).
    let below = |x: f64| z.partition_point(|&h| h < x) as f64;
    let total = z.len() as f64;
    let mut h = (4.0 * z[z.len() / 2]).min(length);
    let mut profile = Profile {
        thickness: h,
        liquid: f64::NAN,
        vapour: f64::NAN,
    };
    for _ in 0..PASSES {
        let liquid = below(0.25 * h) / (0.5 * area * h);
        let edge = 0.5 * h + margin;
        let vapour_volume = area * (length - 2.0 * edge);
        let vapour = if vapour_volume > 0.0 {
            (total - below(edge)) / vapour_volume
        } else {
            f64::NAN
        };
        profile = Profile {
            thickness: h,
            liquid,
            vapour,
        };
        let rho_v = if vapour.is_nan() { 0.0 } else { vapour };
        let next = ((total / area - rho_v * length) / (liquid - rho_v)).clamp(0.0, length);
        if !next.is_finite() || next == h {
            break;
        }
        h = next;
    }
    profile
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slab of 1000 particles evenly spread over |z| < 5 (density 100 on a unit area) with
    /// 30 vapour particles evenly over 5 < |z| < 20 (density 1) in a box 40 long: the
    /// equimolar thickness is 10 exactly, `N = 100 h + 1 (40 - h)`. Tolerances: the counts
    /// are of whole particles, one in the core's 500 (0.2 %) and one in the vapour's 26 (4 %).
    #[test]
    fn equimolar_profile_of_a_uniform_slab() {
        let liquid = (0..1000).map(|k| -5.0 + (k as f64 + 0.5) * 0.01);
        let vapour = (0..15).flat_map(|k| {
            let z = 5.0 + k as f64 + 0.5;
            [z, -z]
        });
        let p = profile(liquid.chain(vapour).collect(), 1.0, 40.0, 2.0);
        assert!(
            (p.thickness - 10.0).abs() < 0.05,
            "thickness {}",
            p.thickness
        );
        assert!((p.liquid - 100.0).abs() < 0.2, "liquid {}", p.liquid);
        assert!((p.vapour - 1.0).abs() < 0.04, "vapour {}", p.vapour);
    }
}
