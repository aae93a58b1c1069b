//! Analyses as `pmcore::Observer`s on a running scene: the samples they collect are shared
//! (`Arc<Mutex<..>>` handles), so the caller keeps a handle and gives the observer to
//! `Scene::add_observer`.

use crate::diffusion::positions_by_id;
use crate::droplet::{Droplet, largest_droplet};
use crate::mobility::msd;
use crate::stats::{Estimate, estimate};
use pmcore::{Observables, Observer, ObserverError, Particles, SimBox, Vector};
use std::sync::{Arc, Mutex, PoisonError};

/// A series shared between an observer (which appends) and its caller (which reads).
pub type Series = Arc<Mutex<Vec<f64>>>;

fn push(series: &Series, x: f64) {
    series
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push(x);
}

/// The [`estimate`] of a shared series.
pub fn estimate_of(series: &Series) -> Estimate {
    estimate(&series.lock().unwrap_or_else(PoisonError::into_inner))
}

/// Any observable `value(observables, particles)`, sampled every `every` steps from step
/// `from_step` on; its block average is [`estimate_of`] the [`BlockAverage::series`].
pub struct BlockAverage<F> {
    every: u64,
    from_step: u64,
    value: F,
    series: Series,
}

impl<F> BlockAverage<F> {
    /// Samples `value` every `every` steps from `from_step` on.
    pub fn new(every: u64, from_step: u64, value: F) -> Self {
        Self {
            every,
            from_step,
            value,
            series: Series::default(),
        }
    }

    /// The handle of the samples.
    pub fn series(&self) -> Series {
        self.series.clone()
    }
}

impl<V: Vector, F> Observer<V> for BlockAverage<F>
where
    F: FnMut(&Observables, &Particles<V>) -> f64 + Send,
{
    fn every(&self) -> u64 {
        self.every
    }

    fn observe(&mut self, obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        if obs.step >= self.from_step {
            push(&self.series, (self.value)(obs, p));
        }
        Ok(())
    }
}

/// The mean squared displacement of the mobile particles from their positions at the first
/// sample, at every sample: the record of [`crate::mobility::judge`].
pub struct Msd<V: Vector> {
    every: u64,
    reference: Option<Vec<V>>,
    series: Series,
}

impl<V: Vector> Msd<V> {
    /// Samples every `every` steps; the first sample is the origin (MSD 0).
    pub fn new(every: u64) -> Self {
        Self {
            every,
            reference: None,
            series: Series::default(),
        }
    }

    /// The handle of the samples.
    pub fn series(&self) -> Series {
        self.series.clone()
    }
}

impl<V: Vector> Observer<V> for Msd<V> {
    fn every(&self) -> u64 {
        self.every
    }

    fn observe(&mut self, _obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        let reference = self.reference.get_or_insert_with(|| positions_by_id(p));
        push(&self.series, msd(reference, p));
        Ok(())
    }
}

/// The largest droplet ([`largest_droplet`] of all mobile particles with link distance
/// `link`) at every sample; `None` where there was none.
pub struct DropletTrace<V: Vector> {
    every: u64,
    bx: SimBox<V>,
    link: f64,
    drops: Arc<Mutex<Vec<Option<Droplet>>>>,
}

impl<V: Vector> DropletTrace<V> {
    /// Samples every `every` steps in box `bx`.
    pub fn new(every: u64, bx: SimBox<V>, link: f64) -> Self {
        Self {
            every,
            bx,
            link,
            drops: Arc::default(),
        }
    }

    /// The handle of the droplets found.
    pub fn drops(&self) -> Arc<Mutex<Vec<Option<Droplet>>>> {
        self.drops.clone()
    }
}

impl<V: Vector> Observer<V> for DropletTrace<V> {
    fn every(&self) -> u64 {
        self.every
    }

    fn observe(&mut self, _obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        let drop = largest_droplet(p, &self.bx, self.link, None, |i| !p.frozen[i])?;
        self.drops
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(drop);
        Ok(())
    }
}
