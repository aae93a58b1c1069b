//! Running a scene: the thread pool, the observers (statistics, MCAP trajectory), the
//! progress bar, Ctrl-C, and the summary.

use crate::analysis::Analyses;
use crate::build::{BuildError, build_scene_with_probes};
use crate::load::Loaded;
use crate::probes::Probes;
use crate::summary::{Status, Summary};
use indicatif::{ProgressBar, ProgressStyle};
use pm_analysis::diffusion::{diffusion, positions_by_id as by_id};
use pm_analysis::mobility;
use pm_analysis::{Estimate, estimate};
use pm_io::{TrajectoryMeta, TrajectoryWriter};
use pmcore::{
    BondBreak, DVec2, DVec3, Observables, Observer, ObserverError, Particles, Scene, SimBox,
    Vector, work,
};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;
use thiserror::Error;

/// Set by the Ctrl-C handler; the run loop stops at the next step boundary.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Worker threads (0: rayon's default, one per core).
    pub threads: usize,
    /// Trajectory path (`None`: no trajectory).
    pub out: Option<PathBuf>,
    /// Override of the number of steps.
    pub steps: Option<u64>,
    /// Override of the equilibration steps.
    pub equilibration: Option<u64>,
    /// Show a progress bar.
    pub progress: bool,
}

/// A run that could not start.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RunFailure {
    /// The scene could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The thread pool could not be made.
    #[error("cannot start {threads} worker threads: {source}")]
    Threads {
        threads: usize,
        source: rayon::ThreadPoolBuildError,
    },
    /// An analysis cannot be taken on this scene (a Laplace analysis with a force term that
    /// does not report its virial per particle).
    #[error(transparent)]
    Analysis(#[from] pmcore::NoParticleVirial),
    /// The trajectory file could not be created or finished.
    #[error(transparent)]
    Output(#[from] pm_io::IoError),
}

/// Samples collected by the statistics observer.
type Samples = Arc<Mutex<BTreeMap<String, Vec<f64>>>>;

type SharedWriter = Arc<Mutex<Option<TrajectoryWriter>>>;

fn with_writer(
    w: &SharedWriter,
    f: impl FnOnce(&mut TrajectoryWriter) -> Result<(), pm_io::IoError>,
) -> Result<(), ObserverError> {
    match w.lock().expect("writer lock").as_mut() {
        Some(writer) => f(writer).map_err(Into::into),
        None => Ok(()),
    }
}

/// Every sample: the standard observables and the scenario's analyses, written to the
/// trajectory's `/observables` channel and, from the end of equilibration on, collected for
/// the summary statistics.
struct SampleObserver<V: Vector> {
    every: u64,
    from_step: u64,
    n: f64,
    samples: Samples,
    analyses: Analyses,
    bx: SimBox<V>,
    writer: SharedWriter,
    /// Positions by id at the first production sample, the origin of `msd`.
    reference: Option<Vec<V>>,
    /// Mean squared displacement from `reference` at every production sample.
    msd: Arc<Mutex<Vec<f64>>>,
    /// The walls' measurements (drop motion, wall forces), empty without walls.
    probes: Probes,
}

impl<V: Vector> Observer<V> for SampleObserver<V> {
    fn every(&self) -> u64 {
        self.every
    }

    fn observe(&mut self, obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        let mut named = obs.named();
        named.extend(self.probes.sample(p));
        let standard = named.len();
        named.extend(self.analyses.measure(p, &self.bx, obs.time));
        named.extend(self.analyses.from_pressure(obs, &self.bx));
        with_writer(&self.writer, |w| {
            w.write_observables(obs.step, obs.time, &named)
        })?;
        if obs.step < self.from_step {
            return Ok(());
        }
        let reference = self.reference.get_or_insert_with(|| by_id(p));
        self.msd
            .lock()
            .expect("msd lock")
            .push(mobility::msd(reference, p));
        let mut s = self.samples.lock().expect("statistics lock");
        let per_particle = [
            ("kinetic_energy_per_particle", obs.kinetic / self.n),
            ("potential_energy_per_particle", obs.potential / self.n),
            ("total_energy_per_particle", obs.total() / self.n),
        ];
        // An analysis value that is undefined (NaN: nothing found) is not a sample.
        let analysed = named.split_off(standard);
        let defined = analysed.into_iter().filter(|(_, v)| v.is_finite());
        for (name, v) in named.into_iter().chain(per_particle).chain(defined) {
            s.entry(name.to_owned()).or_default().push(v);
        }
        Ok(())
    }

    fn bonds_broke(&mut self, breaks: &[BondBreak]) -> Result<(), ObserverError> {
        with_writer(&self.writer, |w| {
            breaks.iter().try_for_each(|b| {
                w.write_event(
                    crate::bonded::BOND_BREAKS_TOPIC,
                    b.step,
                    b.time,
                    &crate::bonded::break_event(b),
                )
            })
        })
    }
}

struct FramesToMcap<V: Vector> {
    every: u64,
    bx: SimBox<V>,
    writer: SharedWriter,
}

/// Positions wrapped into the box, species and speeds, ordered by particle id.
fn frame_data<V: Vector>(p: &Particles<V>, bx: &SimBox<V>) -> (Vec<[f64; 3]>, Vec<u16>, Vec<f64>) {
    let slots = p.slots_by_id();
    let pos = slots
        .iter()
        .map(|&s| bx.wrap(p.pos[s as usize]).to_array3())
        .collect();
    let species = slots.iter().map(|&s| p.species[s as usize]).collect();
    let speed = slots
        .iter()
        .map(|&s| p.vel[s as usize].norm2().sqrt())
        .collect();
    (pos, species, speed)
}

impl<V: Vector> Observer<V> for FramesToMcap<V> {
    fn every(&self) -> u64 {
        self.every
    }

    fn observe(&mut self, obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        let (pos, species, speed) = frame_data(p, &self.bx);
        with_writer(&self.writer, |w| {
            w.write_frame(obs.step, obs.time, &pos, &species, &speed)
        })
    }
}

/// Runs a validated scenario and returns its summary (also when the run stopped early:
/// then its status says why, and the trajectory holds everything up to the stop).
pub fn run(loaded: &Loaded, opts: &RunOptions) -> Result<Summary, RunFailure> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|source| RunFailure::Threads {
            threads: opts.threads,
            source,
        })?;
    pool.install(|| match loaded.scenario().dimension {
        2 => run_in::<DVec2>(loaded, opts, pool.current_num_threads()),
        _ => run_in::<DVec3>(loaded, opts, pool.current_num_threads()),
    })
}

fn run_in<V: Vector>(
    loaded: &Loaded,
    opts: &RunOptions,
    threads: usize,
) -> Result<Summary, RunFailure> {
    let s = loaded.scenario();
    let steps = opts.steps.unwrap_or(s.run.steps);
    let equilibration = opts
        .equilibration
        .unwrap_or(s.run.equilibration)
        .min(steps.saturating_sub(1));
    let dt = loaded.checked().dt();
    work::reset();
    let (mut scene, probes): (Scene<V>, Probes) = build_scene_with_probes(loaded.checked())?;
    let n = scene.particles().len();
    let samples: Samples = Arc::default();
    let msd: Arc<Mutex<Vec<f64>>> = Arc::default();
    let writer: SharedWriter = Arc::new(Mutex::new(None));
    if let Some(path) = &opts.out {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| pm_io::IoError::Create {
                path: dir.to_owned(),
                source,
            })?;
        }
        let mut meta = BTreeMap::new();
        meta.insert("scenario".to_owned(), loaded.text.clone());
        meta.insert("scenario_origin".to_owned(), loaded.origin.clone());
        meta.insert(
            "program".to_owned(),
            format!("pm-cli {}", env!("CARGO_PKG_VERSION")),
        );
        let scene_meta = TrajectoryMeta::of(scene.particles(), &crate::load::box_lengths(s));
        *writer.lock().expect("writer lock") = Some(TrajectoryWriter::create_with_meta(
            path,
            &meta,
            &scene_meta,
        )?);
        scene.add_observer(Box::new(FramesToMcap {
            every: s.run.frame_every,
            bx: scene.system.bx,
            writer: writer.clone(),
        }));
    }

    let analyses = Analyses::of::<V>(s, &mut scene)?;
    scene.add_observer(Box::new(SampleObserver {
        every: s.run.sample_every,
        from_step: equilibration,
        // Per mobile particle: frozen wall particles carry no kinetic energy.
        n: scene.particles().mobile_count() as f64,
        samples: samples.clone(),
        analyses,
        bx: scene.system.bx,
        writer: writer.clone(),
        reference: None,
        msd: msd.clone(),
        probes,
    }));
    let start_positions = by_id(scene.particles());
    let bar = if opts.progress {
        ProgressBar::new(steps)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} steps  {msg}  eta {eta}",
        )
        .expect("static template"),
    );
    let start = Instant::now();
    // With `frame_every: 0` only the first and the last frame are written.
    if s.run.frame_every == 0
        && let Some(w) = writer.lock().expect("writer lock").as_mut()
    {
        let (pos, species, speed) = frame_data(scene.particles(), &scene.system.bx);
        w.write_frame(0, 0.0, &pos, &species, &speed)?;
    }
    let mut status = match scene.observe_now() {
        Ok(()) => Status::Completed,
        Err(e) => Status::Failed(e.to_string()),
    };
    let tick = (steps / 500).max(1);
    while status == Status::Completed && scene.step_count() < steps {
        if INTERRUPTED.load(Ordering::Relaxed) {
            status = Status::Interrupted;
            break;
        }
        if let Err(e) = scene.step() {
            status = Status::Failed(e.to_string());
            break;
        }
        let k = scene.step_count();
        if k % tick == 0 {
            bar.set_position(k);
            let rate = (k as f64 * n as f64) / start.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("{:.3e} particle-steps/s", rate));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    // The last state is always in the trajectory, also after a stop.
    let done = scene.step_count();
    if let Some(w) = writer.lock().expect("writer lock").as_mut()
        && (s.run.frame_every == 0 || done % s.run.frame_every != 0)
    {
        let (pos, species, speed) = frame_data(scene.particles(), &scene.system.bx);
        w.write_frame(done, scene.time(), &pos, &species, &speed)?;
    }
    if let Some(w) = writer.lock().expect("writer lock").take() {
        w.finish()?;
    }
    let samples = samples.lock().expect("statistics lock");
    let mut observables: BTreeMap<String, Estimate> = samples
        .iter()
        .map(|(k, v)| (k.clone(), estimate(v)))
        .collect();
    observables.extend(crate::analysis::ringing_period(
        &samples,
        s.run.sample_every as f64 * dt,
    ));
    Ok(Summary {
        scenario: s.name.clone(),
        dimension: s.dimension,
        particles: n,
        integrator: scene.integrator_name().to_owned(),
        dt,
        steps: done,
        equilibration,
        time: scene.time(),
        threads,
        wall_seconds: wall,
        particle_steps_per_second: done as f64 * n as f64 / wall.max(1e-9),
        neighbour_builds: work::totals().neighbour_builds,
        peak_memory_bytes: crate::summary::peak_memory_bytes(),
        diffusion: diffusion(&start_positions, scene.particles(), scene.time()),
        mobility: {
            let spacing = (scene.system.bx.volume() / n as f64).powf(1.0 / V::DIM as f64);
            mobility::judge(&msd.lock().expect("msd lock"), spacing)
        },
        bonds: (scene.system.bonds.initial_count() > 0)
            .then(|| crate::bonded::BondSummary::of(&scene.system.bonds)),
        observables,
        output: opts.out.as_ref().map(|p| p.display().to_string()),
        status,
    })
}
