//! Is the system still a fluid? The Kirkwood-Alder check of physics.md section 4: a purely
//! repulsive DPD fluid that is too cold for its density freezes, and a run must say so
//! instead of reporting a solid's numbers as a fluid's.
//!
//! The mean squared displacement of the mobile particles is measured from the start of the
//! production part. In a fluid it grows (diffusively, `MSD ~ 2 D d t`, so doubling the time
//! doubles it); in a solid it stops at the vibrational plateau, a small fraction of the
//! particle spacing squared (Lindemann). The run is flagged as solid when the MSD grew by
//! less than [`PLATEAU_GROWTH`] between the middle and the end of production *and* the
//! root-mean-squared displacement at the end is below [`PLATEAU_RMS`] spacings
//! (`spacing = (V / N)^(1/D)`).

use pmcore::{Particles, Vector};

/// `MSD(end) / MSD(middle)` below this is "not growing": halfway between a plateau (1) and
/// diffusion (2); ballistic motion gives 4.
pub const PLATEAU_GROWTH: f64 = 1.5;
/// Root-mean-squared displacement, in particle spacings, below which a plateau is a solid's.
pub const PLATEAU_RMS: f64 = 0.5;

/// What the displacement record says.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Mobility {
    /// MSD from the start of production to its middle sample.
    pub msd_middle: f64,
    /// MSD from the start of production to its last sample.
    pub msd_end: f64,
    /// `msd_end / msd_middle`.
    pub growth: f64,
    /// `sqrt(msd_end) / spacing`.
    pub rms_over_spacing: f64,
    /// True when the MSD has stopped growing at a solid's plateau.
    pub solid: bool,
}

/// Mean squared displacement of the mobile particles from `reference` (positions by id).
pub fn msd<V: Vector>(reference: &[V], p: &Particles<V>) -> f64 {
    let (mut n, mut sum) = (0usize, 0.0);
    for slot in (0..p.len()).filter(|&s| !p.frozen[s]) {
        sum += (p.pos[slot] - reference[p.id[slot] as usize]).norm2();
        n += 1;
    }
    if n == 0 { 0.0 } else { sum / n as f64 }
}

/// The verdict from the MSD samples of the production part (in time order, the first at the
/// reference time, so 0) and the particle spacing. `None` with fewer than three samples.
pub fn judge(samples: &[f64], spacing: f64) -> Option<Mobility> {
    if samples.len() < 3 {
        return None;
    }
    let msd_middle = samples[(samples.len() - 1) / 2];
    let msd_end = *samples.last().expect("three samples");
    let growth = if msd_middle > 0.0 {
        msd_end / msd_middle
    } else {
        f64::INFINITY
    };
    let rms_over_spacing = msd_end.sqrt() / spacing;
    Some(Mobility {
        msd_middle,
        msd_end,
        growth,
        rms_over_spacing,
        solid: growth < PLATEAU_GROWTH && rms_over_spacing < PLATEAU_RMS,
    })
}

#[cfg(test)]
mod tests {
    use super::judge;

    #[test]
    fn a_plateau_is_solid_and_linear_growth_is_fluid() {
        let plateau: Vec<f64> = (0..20)
            .map(|k| 0.01 * (1.0 - (-(k as f64)).exp()))
            .collect();
        assert!(judge(&plateau, 0.7).unwrap().solid);
        let diffusing: Vec<f64> = (0..20).map(|k| 0.001 * k as f64).collect();
        let m = judge(&diffusing, 0.7).unwrap();
        assert!(!m.solid && (m.growth - 2.0).abs() < 0.2, "{m:?}");
        // A plateau far beyond the spacing (a drop drifting as a whole, a confined gas) is
        // not called a solid.
        let far: Vec<f64> = (0..20).map(|k| 4.0 * (1.0 - (-(k as f64)).exp())).collect();
        assert!(!judge(&far, 0.7).unwrap().solid);
        assert!(judge(&[0.0, 0.1], 0.7).is_none());
    }
}
