//! The self-diffusion coefficient from the mean squared displacement (Einstein):
//! `D = <|r_i(t) - r_i(0)|^2> / (2 d t)` over the mobile particles (physics.md section 4),
//! with the standard error from the spread over the particles. Positions are never wrapped
//! by the core, so the displacement is the true one.

use crate::stats::Estimate;
use pmcore::{Particles, Vector};

/// Positions ordered by particle id (unwrapped: the core never wraps them): the reference
/// of [`diffusion`] and [`crate::mobility::msd`].
pub fn positions_by_id<V: Vector>(p: &Particles<V>) -> Vec<V> {
    p.slots_by_id().iter().map(|&s| p.pos[s as usize]).collect()
}

/// `D = MSD / (2 d t)` over the mobile particles since `start` (positions by particle id,
/// [`positions_by_id`]) a time `t` ago, with the error from the particles' spread (they are
/// independent samples, so the error counts as converged). `None` for `t <= 0` or fewer
/// than two mobile particles.
pub fn diffusion<V: Vector>(start: &[V], p: &Particles<V>, t: f64) -> Option<Estimate> {
    if t <= 0.0 {
        return None;
    }
    let (mut n, mut sum, mut sum2) = (0usize, 0.0, 0.0);
    for slot in (0..p.len()).filter(|&s| !p.frozen[s]) {
        let d = (p.pos[slot] - start[p.id[slot] as usize]).norm2() / (2.0 * V::DIM as f64 * t);
        n += 1;
        sum += d;
        sum2 += d * d;
    }
    if n < 2 {
        return None;
    }
    let mean = sum / n as f64;
    let var = (sum2 / n as f64 - mean * mean).max(0.0) * n as f64 / (n - 1) as f64;
    Some(Estimate {
        mean,
        stderr: (var / n as f64).sqrt(),
        samples: n,
        // Particles, not a time series: independent samples.
        error_converged: true,
    })
}
