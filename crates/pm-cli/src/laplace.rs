//! The scenario's `Droplet(laplace: true)`: the region pressures and Laplace tension of
//! `pm_analysis::laplace`, from the virial shares the scene's force terms report at every
//! observed step (a `pmcore::ParticleVirialTap` installed on the scene at build: a scene with
//! a term that does not report is refused there, naming the term).
//!
//! In a scene of SPH terms only, also the mean equation-of-state pressure of the core
//! particles (`crate::eos_pressure`), for a Laplace jump against a flat slab's core (`Slab`
//! analysis) that needs no region virial.

use crate::eos_pressure::{EosPressure, mean_over};
use crate::scenario::Scenario;
use pm_analysis::droplet::Droplet;
use pm_analysis::laplace::{LaplaceValues, measure};
use pmcore::{NeighbourList, ParticleVirialTap, Particles, SimBox, Vector};

/// The Laplace analysis of a scene: its virial tap and, for SPH scenes, the EOS pressure.
pub(crate) struct Laplace {
    tap: ParticleVirialTap,
    /// The equation-of-state pressure, in a scene of SPH terms only.
    eos: Option<EosPressure>,
}

impl Laplace {
    /// The Laplace analysis of a validated scenario, reading the shares from `tap`.
    pub(crate) fn of<V: Vector>(s: &Scenario, tap: ParticleVirialTap) -> Self {
        Self {
            tap,
            eos: EosPressure::of::<V>(s),
        }
    }

    /// Whether the core's equation-of-state pressure is measured (SPH terms only).
    pub(crate) fn has_eos(&self) -> bool {
        self.eos.is_some()
    }

    /// The pressures inside and outside `drop` (found with link distance `link`) and the
    /// Laplace tension (NaN outside when the outer region does not fit in the box); with the
    /// mean equation-of-state pressure of the core for SPH scenes (on a sorted copy of the
    /// particles with a neighbour list of its own).
    pub(crate) fn measure<V: Vector>(
        &self,
        p: &Particles<V>,
        bx: &SimBox<V>,
        drop: &Droplet,
        link: f64,
        include: impl Fn(usize) -> bool,
    ) -> (LaplaceValues, Option<f64>) {
        let values = measure(p, bx, &self.tap.shares(), drop, link, &include);
        let eos = self.eos.as_ref().map(|e| {
            let mut copy = p.clone();
            let mut list = NeighbourList::new(bx, e.range(), 1e-9 * e.range())
                .expect("validated: the SPH supports are below half the box");
            let perm = list.build(&mut copy, bx);
            let centre = V::from_fn(|a| drop.centre[a]);
            let core = 0.5 * drop.radius;
            let in_core = |slot: usize| {
                let old = perm[slot] as usize;
                include(old) && bx.min_image(p.pos[old] - centre).norm2() < core * core
            };
            mean_over(&e.at(&copy, &list, bx), in_core)
        });
        (values, eos)
    }
}
