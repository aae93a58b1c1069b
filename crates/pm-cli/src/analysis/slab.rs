//! The `Slab` analysis: a planar liquid slab across axis `n` of a periodic box, its tension
//! `(L_n / 2) (P_nn - P_tt)` from the sample's pressure tensor and its equimolar thickness,
//! liquid and vapour densities (`pm_analysis::slab`).
//!
//! - In a scene of SPH terms only, the mean equation-of-state pressure of the core particles
//!   (`crate::eos_pressure`): the flat-interface reference of a drop's `pressure_inside_eos`.

use crate::build::species_index;
use crate::eos_pressure::{EosPressure, mean_over};
use crate::scenario::Scenario;
use pm_analysis::slab::{heights, profile, tension};
use pmcore::{NeighbourList, Observables, Particles, SimBox, Vector};

/// One `Slab` entry of a scenario.
pub(super) struct SlabAnalysis {
    normal: usize,
    margin: f64,
    /// `analysed[s]`: whether species `s` is analysed.
    analysed: Vec<bool>,
    eos: Option<EosPressure>,
}

impl SlabAnalysis {
    pub(super) fn new<V: Vector>(
        s: &Scenario,
        normal: usize,
        margin: f64,
        species: &[String],
    ) -> Self {
        let mut analysed = vec![species.is_empty(); s.species.len()];
        for name in species {
            analysed[species_index(s, name) as usize] = true;
        }
        Self {
            normal,
            margin,
            analysed,
            eos: EosPressure::of::<V>(s),
        }
    }

    /// `slab_tension` from the pressure tensor of the sample.
    pub(super) fn tension<V: Vector>(
        &self,
        obs: &Observables,
        bx: &SimBox<V>,
    ) -> (&'static str, f64) {
        ("slab_tension", tension(obs, bx, self.normal))
    }

    /// `slab_thickness`, `slab_liquid_density`, `slab_vapour_density` and, for SPH scenes,
    /// `slab_liquid_pressure_eos`.
    pub(super) fn measure<V: Vector>(
        &self,
        p: &Particles<V>,
        bx: &SimBox<V>,
    ) -> Vec<(&'static str, f64)> {
        let include = |i: usize| !p.frozen[i] && self.analysed[p.species[i] as usize];
        let z = heights(p, bx, self.normal, include);
        let lengths = bx.lengths();
        let area: f64 = (0..V::DIM)
            .filter(|&a| a != self.normal)
            .map(|a| lengths.get(a))
            .product();
        let heights: Vec<f64> = (0..p.len()).filter(|&i| include(i)).map(|i| z[i]).collect();
        let profile = profile(heights, area, lengths.get(self.normal), self.margin);
        let mut out = vec![
            ("slab_thickness", profile.thickness),
            ("slab_liquid_density", profile.liquid),
            ("slab_vapour_density", profile.vapour),
        ];
        if let Some(eos) = &self.eos {
            let mut copy = p.clone();
            let mut list = NeighbourList::new(bx, eos.range(), 1e-9 * eos.range())
                .expect("validated: the SPH supports are below half the box");
            let perm = list.build(&mut copy, bx);
            let core = 0.25 * profile.thickness;
            let in_core = |slot: usize| {
                let old = perm[slot] as usize;
                include(old) && z[old].abs() < core
            };
            out.push((
                "slab_liquid_pressure_eos",
                mean_over(&eos.at(&copy, &list, bx), in_core),
            ));
        }
        out
    }
}
