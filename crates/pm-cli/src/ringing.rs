//! The ringing of a thermal drop (review fig. 9) over several seeds: the driver that runs a
//! drop scenario once per seed and follows its `droplet_deformation_x`, radius, size and core
//! density ([`drop_runs`]); the fit over the seeds and the capillary period are
//! `pm_analysis::ringing`'s (re-exported here).

use crate::analysis::Analyses;
use crate::build::{BuildError, build_scene};
use crate::load::Loaded;
use pmcore::{DVec2, DVec3, RunError, Scene, Vector};
use rayon::prelude::*;

pub use pm_analysis::ringing::{
    DampedCosine, DropRun, Ringing, capillary_period, fit_damped_cosine, seed_averaged,
};
use thiserror::Error;

/// Why a seed run of a drop could not be used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RingingError {
    /// The scenario has no `Droplet` analysis, so there is no deformation to follow.
    #[error("scenario `{scenario}` has no Droplet analysis: there is no drop deformation to fit")]
    NoDroplet { scenario: String },
    /// The scene could not be built.
    #[error("seed {seed}: {source}")]
    Build {
        seed: u64,
        #[source]
        source: BuildError,
    },
    /// A Laplace analysis on a scene with a term that does not report its virial shares.
    #[error("seed {seed}: {source}")]
    Virial {
        seed: u64,
        #[source]
        source: pmcore::NoParticleVirial,
    },
    /// A run stopped early.
    #[error("seed {seed}: {source}")]
    Step {
        seed: u64,
        #[source]
        source: RunError,
    },
    /// No drop was found at a sample (it evaporated or broke up).
    #[error("seed {seed}: no drop at t = {time}")]
    Lost { seed: u64, time: f64 },
}

/// Runs the loaded drop scenario once with `seed` (its steps, equilibration and sampling) and
/// follows the drop of its `Droplet` analysis.
pub fn drop_run(loaded: &Loaded, seed: u64) -> Result<DropRun, RingingError> {
    if loaded.scenario().dimension == 2 {
        drop_run_in::<DVec2>(loaded, seed)
    } else {
        drop_run_in::<DVec3>(loaded, seed)
    }
}

fn drop_run_in<V: Vector>(loaded: &Loaded, seed: u64) -> Result<DropRun, RingingError> {
    let checked = loaded.checked().with_seed(seed);
    let s = checked.scenario();
    let mut scene: Scene<V> =
        build_scene(&checked).map_err(|source| RingingError::Build { seed, source })?;
    let analyses =
        Analyses::of::<V>(s, &mut scene).map_err(|source| RingingError::Virial { seed, source })?;
    let mut out = DropRun::default();
    let step_err = |source| RingingError::Step { seed, source };
    scene.observe_now().map_err(step_err)?;
    while scene.step_count() < s.run.steps {
        scene.step().map_err(step_err)?;
        let k = scene.step_count();
        if k < s.run.equilibration || !k.is_multiple_of(s.run.sample_every) {
            continue;
        }
        let t = scene.time();
        analyses.refresh(&scene);
        let values = analyses.measure(scene.particles(), &scene.system.bx, t);
        let get = |name: &str| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| v)
                .filter(|v| v.is_finite())
        };
        let (Some(d), Some(r), Some(n), Some(rho)) = (
            get("droplet_deformation_x"),
            get("droplet_radius"),
            get("droplet_size"),
            get("liquid_density"),
        ) else {
            return Err(RingingError::Lost { seed, time: t });
        };
        out.time.push(t);
        out.deformation.push(d);
        out.radius.push(r);
        out.size.push(n);
        out.liquid_density.push(rho);
    }
    Ok(out)
}

/// The drop runs of `seeds` (in parallel on the current pool; each run is the same on any
/// thread count, so the set is too).
pub fn drop_runs(loaded: &Loaded, seeds: &[u64]) -> Result<Vec<DropRun>, RingingError> {
    if !loaded
        .scenario()
        .analysis
        .iter()
        .any(|a| a.kind() == "Droplet")
    {
        return Err(RingingError::NoDroplet {
            scenario: loaded.scenario().name.clone(),
        });
    }
    seeds.par_iter().map(|&s| drop_run(loaded, s)).collect()
}
