//! Shared helpers of the pm-sph integration tests: lattices, a built neighbour list, simple
//! fluids, scenes and an observer that records the particle state.
#![allow(dead_code)]

use pm_sph::{DensityForm, Smoothing, Sph, SphSpecies, Tait, WallPlane};
use pmcore::{
    Effects, ForceTerm, Kernel, KernelKind, NeighbourList, Observables, Observer, ObserverError,
    Particles, Scene, SceneSettings, SimBox, Species, Vector, VelocityVerlet,
};
use std::sync::{Arc, Mutex};

/// Particles at `pos` of the species `species`, with masses `masses[s]`, at rest.
pub fn particles<V: Vector>(pos: Vec<V>, species: Vec<u16>, masses: &[f64]) -> Particles<V> {
    let table = masses
        .iter()
        .enumerate()
        .map(|(s, &mass)| Species {
            name: format!("S{s}"),
            mass,
        })
        .collect();
    let n = pos.len();
    Particles::new(table, pos, vec![V::ZERO; n], species).expect("valid particles")
}

/// A square (cubic) lattice of `n` points per axis and spacing `dx`, points at `(k + 1/2) dx`.
pub fn lattice<V: Vector>(n: usize, dx: f64) -> Vec<V> {
    pmcore::lattice::simple_cubic::<V>([n; 3], dx)
}

/// A neighbour list for range `rc`, built for `p` (which it sorts).
pub fn built_list<V: Vector>(p: &mut Particles<V>, bx: &SimBox<V>, rc: f64) -> NeighbourList<V> {
    let mut list = NeighbourList::new(bx, rc, 0.1 * rc).expect("valid list");
    list.build(p, bx);
    list
}

/// The smoothing of `p` with `kernel` over `list`.
pub fn smoothing<'a, V: Vector>(
    list: &'a NeighbourList<V>,
    p: &'a Particles<V>,
    bx: &'a SimBox<V>,
    kernel: &'a Kernel,
) -> Smoothing<'a, V> {
    Smoothing {
        list,
        pos: &p.pos,
        bx,
        kernel,
    }
}

/// A kernel of `kind` with support `r0` in the dimension of `V`.
pub fn kernel<V: Vector>(kind: KernelKind, r0: f64) -> Kernel {
    Kernel::new(kind, r0, V::DIM).expect("valid kernel")
}

/// One Tait species (gamma = 7) with dynamic viscosity `mu`.
pub fn tait_species(rho0: f64, c0: f64, background: f64, mu: f64) -> SphSpecies {
    SphSpecies {
        eos: Box::new(Tait::new(rho0, c0, 7.0, background).unwrap()),
        viscosity: mu,
    }
}

/// The SPH term.
pub fn sph<V: Vector>(
    kernel: Kernel,
    form: DensityForm,
    species: Vec<SphSpecies>,
    walls: Vec<WallPlane<V>>,
) -> Sph<V> {
    Sph::new(kernel, form, species, walls).expect("valid SPH parameters")
}

/// A velocity-Verlet scene of the given terms.
pub fn scene<V: Vector>(
    p: Particles<V>,
    bx: SimBox<V>,
    terms: Vec<Box<dyn ForceTerm<V>>>,
    dt: f64,
    skin: f64,
) -> Scene<V> {
    Scene::new(
        p,
        bx,
        Effects {
            terms,
            modifiers: Vec::new(),
        },
        Box::new(VelocityVerlet),
        SceneSettings { dt, skin, seed: 1 },
    )
    .expect("valid scene")
}

/// A scene of the SPH term `term`, the terms `extra` and gravity `g` on the species with
/// `acts_on[s]`, at the tightest time-step limit of the SPH term under `g`; and that limit.
pub fn sph_under_gravity<V: Vector>(
    p: Particles<V>,
    bx: SimBox<V>,
    term: Sph<V>,
    extra: Vec<Box<dyn ForceTerm<V>>>,
    (g, acts_on): (V, Vec<bool>),
    skin: f64,
) -> (Scene<V>, pm_sph::TimeStepLimits) {
    let limits = term.time_step_limits(g.norm2().sqrt());
    let mut terms: Vec<Box<dyn ForceTerm<V>>> = vec![
        Box::new(term),
        Box::new(pmcore::fields::BodyForce::new(g, acts_on)),
    ];
    terms.extend(extra);
    (scene(p, bx, terms, limits.max_dt(), skin), limits)
}

/// What a [`Recorder`] keeps of one sample.
#[derive(Clone, Debug)]
pub struct Sample<V: Vector> {
    pub obs: Observables,
    /// Positions, velocities and frozen flags by particle id.
    pub pos: Vec<V>,
    pub vel: Vec<V>,
}

/// An observer that keeps every `every`-th sample.
pub struct Recorder<V: Vector> {
    every: u64,
    samples: Arc<Mutex<Vec<Sample<V>>>>,
}

impl<V: Vector> Recorder<V> {
    pub fn new(every: u64) -> (Self, Arc<Mutex<Vec<Sample<V>>>>) {
        let samples = Arc::new(Mutex::new(Vec::new()));
        (
            Self {
                every,
                samples: samples.clone(),
            },
            samples,
        )
    }
}

impl<V: Vector> Observer<V> for Recorder<V> {
    fn every(&self) -> u64 {
        self.every
    }
    fn observe(&mut self, obs: &Observables, p: &Particles<V>) -> Result<(), ObserverError> {
        let mut pos = vec![V::ZERO; p.len()];
        let mut vel = vec![V::ZERO; p.len()];
        for k in 0..p.len() {
            pos[p.id[k] as usize] = p.pos[k];
            vel[p.id[k] as usize] = p.vel[k];
        }
        self.samples.lock().unwrap().push(Sample {
            obs: obs.clone(),
            pos,
            vel,
        });
        Ok(())
    }
}

/// Runs `scene` for `steps` steps, recording every step from the initial state on (a step
/// that fails panics with its number and the error).
pub fn recorded_run<V: Vector>(scene: &mut Scene<V>, steps: u64) -> Vec<Sample<V>> {
    let (rec, samples) = Recorder::new(1);
    scene.add_observer(Box::new(rec));
    scene.observe_now().unwrap();
    for step in 1..=steps {
        scene
            .step()
            .unwrap_or_else(|e| panic!("the run failed at step {step}: {e}"));
    }
    let samples = samples.lock().unwrap();
    samples.clone()
}

/// Stream of the tests' own random numbers (perturbations, velocities of test set-ups).
pub const TEST_STREAM: pmcore::StreamId = pmcore::StreamId(1000);

/// A uniform number in `[-1, 1)` from the test stream for particle `id`, draw `k`.
pub fn jitter(seed: u64, id: u32, k: u64) -> f64 {
    let rs = pmcore::RandomSource::new(seed);
    let mut g = rs.particle(TEST_STREAM, k, id);
    2.0 * pmcore::random::uniform(&mut g) - 1.0
}

/// A periodic square (cubic) lattice of `n` points per axis and spacing `dx`, each point moved
/// by up to `amp dx` per axis, with velocities up to `vel` per axis, species alternating over
/// `masses`.
pub fn perturbed_fluid<V: Vector>(
    n: usize,
    dx: f64,
    amp: f64,
    vel: f64,
    masses: &[f64],
    seed: u64,
) -> (Particles<V>, SimBox<V>) {
    let pos: Vec<V> = lattice::<V>(n, dx)
        .into_iter()
        .enumerate()
        .map(|(i, x)| x + V::from_fn(|a| amp * dx * jitter(seed, i as u32, a as u64)))
        .collect();
    let len = pos.len();
    let species = (0..len).map(|i| (i % masses.len()) as u16).collect();
    let mut p = particles(pos, species, masses);
    for (i, v) in p.vel.iter_mut().enumerate() {
        *v = V::from_fn(|a| vel * jitter(seed, i as u32, 10 + a as u64));
    }
    (p, SimBox::periodic(V::splat(n as f64 * dx)).unwrap())
}

/// Forces (by particle id) and the energy of one evaluation of `term` on `p`.
pub fn evaluate<V: Vector>(
    term: &mut dyn ForceTerm<V>,
    p: &Particles<V>,
    bx: &SimBox<V>,
) -> (Vec<V>, f64) {
    let mut p = p.clone();
    let rc = term.range().expect("a pair term");
    let list = built_list(&mut p, bx, rc);
    let random = pmcore::RandomSource::new(1);
    let bonds = pmcore::Bonds::default();
    let ctx = pmcore::ForceContext {
        particles: &p,
        bx,
        neighbours: Some(&list),
        clock: pmcore::Clock {
            step: 1,
            time: 0.0,
            dt: 0.01,
        },
        random: &random,
        bonds: &bonds,
    };
    term.prepare(&ctx);
    let mut force = vec![V::ZERO; p.len()];
    let ev = term.add_forces(&ctx, &mut force, pmcore::Need::Observables);
    let mut by_id = vec![V::ZERO; p.len()];
    for k in 0..p.len() {
        by_id[p.id[k] as usize] = force[k];
    }
    (by_id, ev.energy)
}

/// Runs `scene` for `steps` steps on a pool of `threads` workers and returns every
/// particle's (position, velocity) by id: what the 1-vs-2-thread tests compare bit for bit.
pub fn state_after<V: Vector>(
    threads: usize,
    steps: usize,
    scene: impl FnOnce() -> Scene<V> + Send,
) -> Vec<(V, V)> {
    pm_testkit::on_threads(threads, || {
        let mut s = scene();
        for _ in 0..steps {
            s.step().unwrap();
        }
        let p = s.particles();
        let mut state = vec![(V::ZERO, V::ZERO); p.len()];
        for k in 0..p.len() {
            state[p.id[k] as usize] = (p.pos[k], p.vel[k]);
        }
        state
    })
}

/// Largest `|f + dE/dx| / max|f|` over the components of a few particles, with central
/// differences of step `1e-6`. Truncation `e^2 E''' / 6 ~ 1e-12 max|f| / dx^2`, round-off
/// `eps |E| / e ~ 1e-10 |E|`; `|E|` is below 100 max|f| here, so 1e-7 relative is a bound
/// with a factor of 100.
pub fn gradient_error<V: Vector>(
    term: &mut dyn ForceTerm<V>,
    p: &Particles<V>,
    bx: &SimBox<V>,
) -> f64 {
    let (f, _) = evaluate(term, p, bx);
    let fmax = f.iter().map(|x| x.norm2().sqrt()).fold(0.0, f64::max);
    let e = 1e-6;
    let mut worst = 0.0f64;
    for id in [0usize, 7, p.len() / 2, p.len() - 1] {
        for a in 0..V::DIM {
            let mut shifted = |s: f64| {
                let mut q = p.clone();
                q.pos[id] += V::from_fn(|b| if b == a { s } else { 0.0 });
                evaluate(term, &q, bx).1
            };
            let (up, down) = (shifted(e), shifted(-e));
            let de = (up - down) / (2.0 * e);
            worst = worst.max((f[id].get(a) + de).abs() / fmax);
        }
    }
    worst
}
