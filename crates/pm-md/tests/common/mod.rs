//! Shared helpers of the pm-md integration tests: scene builders for Lennard-Jones liquids,
//! a run-and-record helper (`pmcore::Recorder`), and the block-averaging statistics every physics test
//! derives its tolerance from.
#![allow(dead_code)]

use pm_md::{LennardJones, LjPair, Truncation};
use pmcore::{
    Effects, ForceTerm, Modifier, Observables, PairTerm, Particles, RandomSource, Recorder, Scene,
    SceneSettings, SimBox, Species, Vector, VelocityVerlet, lattice, observables,
};

/// Edge of the cubic cell of `lattice::fcc` (4 sites in 3D, 2 in 2D) at number density `rho`.
pub fn fcc_spacing<V: Vector>(rho: f64) -> f64 {
    if V::DIM == 3 {
        (4.0 / rho).cbrt()
    } else {
        (2.0 / rho).sqrt()
    }
}

/// Single-species Lennard-Jones with eps = sigma = 1.
pub fn lj(rc: f64, truncation: Truncation) -> LennardJones {
    LennardJones::single(
        LjPair {
            epsilon: 1.0,
            sigma: 1.0,
            rc,
        },
        truncation,
    )
    .expect("valid LJ")
}

/// What a Lennard-Jones liquid test scene is made of.
pub struct LiquidSpec {
    /// fcc cells per axis (the third is ignored in 2D).
    pub cells: [usize; 3],
    pub rho: f64,
    /// Temperature of the initial Maxwell-Boltzmann velocities.
    pub kt0: f64,
    pub rc: f64,
    pub truncation: Truncation,
    pub dt: f64,
    pub skin: f64,
    pub seed: u64,
}

/// A periodic fcc Lennard-Jones liquid (unit masses) with the given modifiers. The initial
/// velocities have zero total momentum and a kinetic temperature of exactly `kt0` over the
/// degrees of freedom the scene will use.
pub fn liquid<V: Vector>(spec: &LiquidSpec, modifiers: Vec<Box<dyn Modifier<V>>>) -> Scene<V> {
    let a0 = fcc_spacing::<V>(spec.rho);
    let pos: Vec<V> = lattice::fcc(spec.cells, a0);
    let lengths = V::from_fn(|a| spec.cells[a] as f64 * a0);
    let n = pos.len();
    let conserved = modifiers.iter().all(|m| m.conserves_momentum());
    let dof = observables::degrees_of_freedom(V::DIM, n, conserved);
    let vel = lattice::maxwell_boltzmann::<V>(
        &vec![1.0; n],
        spec.kt0,
        dof,
        &RandomSource::new(spec.seed),
    );
    let particles = unit_particles(pos, vel);
    let terms: Vec<Box<dyn ForceTerm<V>>> = vec![Box::new(
        PairTerm::new("Lennard-Jones", lj(spec.rc, spec.truncation)).expect("valid term"),
    )];
    let scene = Scene::new(
        particles,
        SimBox::periodic(lengths).expect("valid box"),
        Effects { terms, modifiers },
        Box::new(VelocityVerlet),
        SceneSettings {
            dt: spec.dt,
            skin: spec.skin,
            seed: spec.seed,
        },
    )
    .expect("valid scene");
    assert_eq!(scene.system.dof, dof);
    scene
}

/// Particles of one species of mass 1.
pub fn unit_particles<V: Vector>(pos: Vec<V>, vel: Vec<V>) -> Particles<V> {
    let n = pos.len();
    Particles::new(
        vec![Species {
            name: "A".into(),
            mass: 1.0,
        }],
        pos,
        vel,
        vec![0; n],
    )
    .expect("valid particles")
}

/// Positions and velocities ordered by particle id.
pub fn state_by_id<V: Vector>(p: &Particles<V>) -> (Vec<V>, Vec<V>) {
    let slots = p.slots_by_id();
    (
        slots.iter().map(|&s| p.pos[s as usize]).collect(),
        slots.iter().map(|&s| p.vel[s as usize]).collect(),
    )
}

/// Adds a recorder sampling every `every` steps (and at the current step), runs `steps`
/// steps, and returns the samples.
pub fn record<V: Vector>(scene: &mut Scene<V>, every: u64, steps: u64) -> Vec<Observables> {
    let (rec, samples) = Recorder::new(every);
    scene.add_observer(Box::new(rec));
    scene.observe_now().expect("observer");
    run(scene, steps);
    samples.lock().unwrap().clone()
}

/// Takes `steps` steps.
pub fn run<V: Vector>(scene: &mut Scene<V>, steps: u64) {
    for _ in 0..steps {
        scene.step().expect("stable step");
    }
}

pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Sample standard deviation.
pub fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// Means of `n_blocks` equal consecutive blocks (a remainder at the start is dropped).
pub fn block_means(x: &[f64], n_blocks: usize) -> Vec<f64> {
    let b = x.len() / n_blocks;
    assert!(b >= 1, "{} samples for {n_blocks} blocks", x.len());
    let x = &x[x.len() - b * n_blocks..];
    x.chunks(b).map(mean).collect()
}

/// Mean of a correlated time series and its standard error from `n_blocks` block means.
#[allow(unused_imports)]
pub use pm_analysis::stats::block_mean as mean_se;

/// Variance of a correlated time series and its standard error: the mean squared deviation
/// from the overall mean is computed per block, and the spread of the `n_blocks` block
/// values gives the error (blocks much longer than the correlation time are independent).
pub fn variance_se(x: &[f64], n_blocks: usize) -> (f64, f64) {
    let m = mean(x);
    let sq: Vec<f64> = x.iter().map(|v| (v - m).powi(2)).collect();
    let bm = block_means(&sq, n_blocks);
    let n = sq.len() as f64;
    // n / (n - 1): the overall mean was estimated from the same samples.
    let bessel = n / (n - 1.0);
    (
        mean(&bm) * bessel,
        std_dev(&bm) / (n_blocks as f64).sqrt() * bessel,
    )
}

/// Standard deviation of the total-energy random walk of velocity Verlet caused by a jump
/// `force_jump` of the pair force at the cutoff `rc` (see nve.rs for the derivation), after
/// time `t`, for `n` unit-mass particles at density `rho` and temperature `kt` (3D, g(rc) ~ 1):
/// `|dF| dt sqrt(nu_c t n / 3)` with `nu_c = (1/2) rho 4 pi rc^2 sqrt(4 kT / pi)` crossings per
/// particle and unit time.
pub fn cutoff_random_walk(
    force_jump: f64,
    dt: f64,
    rho: f64,
    rc: f64,
    kt: f64,
    n: f64,
    t: f64,
) -> f64 {
    let speed = (4.0 * kt / std::f64::consts::PI).sqrt();
    let nu_c = 0.5 * rho * 4.0 * std::f64::consts::PI * rc * rc * speed;
    force_jump.abs() * dt * (nu_c * t * n / 3.0).sqrt()
}
