//! Hookean bonds and their breaking (physics.md section 6): forces are minus the gradient of
//! the energy, momentum and energy are conserved without a thermostat (the energy error of
//! velocity Verlet shrinking as dt^2), a bond breaks in exactly the step whose end
//! positions strain it beyond the limit and never below it, and a scene of bonds only does
//! no pair work at all.

mod common;

use common::TEST_STREAM;
use pm_testkit::counted_on_threads;
use pmcore::Recorder;
use pmcore::networks::{Network, chain, triangular_sheet};
use pmcore::random::uniform;
use pmcore::work::WorkTotals;
use pmcore::{
    Bond, BondBreak, Bonds, DVec2, DVec3, Effects, HookeanBonds, Observables, Observer,
    ObserverError, Particles, RandomSource, Scene, SceneSettings, SimBox, Vector, VelocityVerlet,
};
use proptest::prelude::*;
use std::sync::{Arc, Mutex};

/// The review's stiffness: strain 0.1 of a unit bond stores `k/2 (0.1)^2 = 1`.
const K: f64 = 200.0;

/// An open (non-periodic) box large enough for everything here.
fn open_box<V: Vector>() -> SimBox<V> {
    SimBox::new(V::splat(200.0), [false; 3]).unwrap()
}

/// A velocity-Verlet scene of Hookean bonds only.
fn hookean_scene<V: Vector>(
    pos: Vec<V>,
    vel: Vec<V>,
    bonds: Vec<Bond>,
    breaking_strain: Option<f64>,
    dt: f64,
) -> Scene<V> {
    let n = pos.len();
    let p = common::particles(pos, vel, vec![0; n], 1);
    let topology = Bonds::new(n, bonds, breaking_strain).unwrap();
    let effects = Effects {
        terms: vec![Box::new(HookeanBonds::<V>::new(K).unwrap())],
        modifiers: Vec::new(),
    };
    Scene::with_bonds(
        p,
        open_box(),
        topology,
        effects,
        Box::new(VelocityVerlet),
        SceneSettings {
            dt,
            skin: 0.3,
            seed: 5,
        },
    )
    .unwrap()
}

/// The network with every position moved by a uniform random vector in `[-jitter, jitter)`
/// per component, placed well inside the open box.
fn jittered<V: Vector>(net: &Network<V>, jitter: f64, seed: u64) -> Vec<V> {
    let rs = RandomSource::new(seed);
    net.positions
        .iter()
        .enumerate()
        .map(|(id, &r)| {
            let mut g = rs.particle(TEST_STREAM, 0, id as u32);
            r + V::splat(50.0) + V::from_fn(|_| (2.0 * uniform(&mut g) - 1.0) * jitter)
        })
        .collect()
}

/// Energy and forces (by id) of a configuration, from the scene's initial evaluation.
fn energy_and_forces<V: Vector>(pos: &[V], bonds: &[Bond]) -> (f64, Vec<V>) {
    let n = pos.len();
    let mut scene = hookean_scene(pos.to_vec(), vec![V::ZERO; n], bonds.to_vec(), None, 0.01);
    let p = scene.particles();
    let forces = p
        .slots_by_id()
        .iter()
        .map(|&s| p.force[s as usize])
        .collect();
    (scene.observe().potential, forces)
}

/// Force = -dE/dx by central differences, `(E(x + h) - E(x - h)) / 2h`, and the energy
/// against `sum k/2 (l - l0)^2` summed here. Tolerance: the truncation error of the central
/// difference is `h^2/6 |E'''|`, with `|E'''| ~ k / l0 ~ 200` here, i.e. 3e-9 at h = 1e-5;
/// the round-off is `eps |E| / h ~ 1e-16 * 10 / 1e-5 = 1e-10`. Forces are of order
/// `k * 0.1 = 20`, so 1e-6 absolute is a margin of 300 over both.
fn check_gradient<V: Vector>(net: &Network<V>, seed: u64) {
    let pos = jittered(net, 0.08, seed);
    let (energy, forces) = energy_and_forces(&pos, &net.bonds);
    let direct: f64 = net
        .bonds
        .iter()
        .map(|b| {
            let l = (pos[b.a as usize] - pos[b.b as usize]).norm2().sqrt();
            0.5 * K * (l - b.l0).powi(2)
        })
        .sum();
    assert!(
        (energy - direct).abs() < 1e-12 * direct.max(1.0),
        "{energy} vs {direct}"
    );
    assert!(energy > 0.1, "the jitter strains the bonds: E = {energy}");
    let h = 1e-5;
    for id in 0..pos.len() {
        for axis in 0..V::DIM {
            let shifted = |s: f64| {
                let mut q = pos.clone();
                q[id] += V::from_fn(|a| if a == axis { s } else { 0.0 });
                energy_and_forces(&q, &net.bonds).0
            };
            let numeric = -(shifted(h) - shifted(-h)) / (2.0 * h);
            let analytic = forces[id].get(axis);
            assert!(
                (numeric - analytic).abs() < 1e-6,
                "particle {id} axis {axis}: -dE/dx = {numeric}, force {analytic}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn force_is_minus_the_energy_gradient_on_a_sheet(seed in 0u64..1_000_000) {
        check_gradient(&triangular_sheet::<DVec2>(4, 4, 1.0, DVec2::ZERO), seed);
    }

    #[test]
    fn force_is_minus_the_energy_gradient_on_a_3d_chain(seed in 0u64..1_000_000) {
        // A chain of varying rest lengths, jittered in all three axes (a bent chain).
        let mut net = chain::<DVec3>(8, 0.9, DVec3::ZERO, DVec3::new(1.0, 1.0, 0.5));
        for (k, b) in net.bonds.iter_mut().enumerate() {
            b.l0 *= 1.0 + 0.05 * k as f64;
        }
        check_gradient(&net, seed);
    }
}

/// Total energies every `every` steps over `span` at time step `dt`, for a thermal sheet
/// of unbreakable bonds; checks on the way that the total momentum stays zero.
fn sheet_energies(dt: f64, span: f64, every_time: f64) -> Vec<f64> {
    let net = triangular_sheet::<DVec2>(12, 12, 1.0, DVec2::ZERO);
    let n = net.positions.len();
    let pos = jittered(&net, 0.0, 0);
    let vel = common::thermal::<DVec2>(n, 0.2, 8);
    let mut scene = hookean_scene(pos, vel, net.bonds, None, dt);
    let every = (every_time / dt).round() as u64;
    let (recorder, samples) = Recorder::new(every);
    scene.add_observer(Box::new(recorder));
    scene.observe_now().unwrap();
    for _ in 0..(span / dt).round() as u64 {
        scene.step().unwrap();
    }
    let samples = samples.lock().unwrap();
    for o in samples.iter() {
        // Momentum: a sum of n terms of size |v| ~ 0.5 cancelling to round-off, 1e-16 each.
        let p = o.momentum.iter().map(|x| x.abs()).fold(0.0, f64::max);
        assert!(p < 1e-12, "step {}: total momentum {p}", o.step);
    }
    samples.iter().map(|o| o.total()).collect()
}

/// Velocity Verlet's energy error on the sheet shrinks as dt^2. Reference: the scheme is
/// second-order symplectic; on a harmonic mode of frequency omega it conserves exactly
/// `H~ = p^2/2 + omega^2 x^2 (1 - omega^2 dt^2 / 4) / 2`, so the energy oscillates between
/// `H~` and `H~ (1 + (omega dt)^2 / 4)`, an error proportional to dt^2: the ratio of the rms
/// errors at dt and dt/2 over the same span is 4 to leading order. Band [3.4, 4.6]: the
/// harmonic network has no chaos to separate the two trajectories, the O(dt^4) correction
/// at `omega_max dt = sqrt(6 k) dt = 0.14` (the M point of the triangular lattice,
/// `omega^2 = 6 k / m`) is about 0.5 %, the finite sample of 500 correlated values some
/// percent more; a first-order error would give 2.
///
/// Bound: with every mode at `omega_max` and its error at the extreme, the error per
/// particle (two modes of energy kT each) is at most `2 kT (omega_max dt)^2 / 4`.
#[test]
fn energy_error_shrinks_as_dt_squared() {
    let (dt, span) = (0.004, 4.0);
    let coarse = sheet_energies(dt, span, 0.008);
    let fine = sheet_energies(0.5 * dt, span, 0.008);
    assert_eq!(coarse.len(), fine.len());
    let rms =
        |e: &[f64]| (e.iter().map(|x| (x - e[0]).powi(2)).sum::<f64>() / e.len() as f64).sqrt();
    let (ec, ef) = (rms(&coarse), rms(&fine));
    let ratio = ec / ef;
    let n = 144.0;
    eprintln!(
        "rms energy error per particle {:.3e} (dt = {dt}) / {:.3e} (dt/2) = {ratio:.3}",
        ec / n,
        ef / n
    );
    assert!((3.4..=4.6).contains(&ratio), "ratio {ratio}, expected ~4");
    // Bounded by the harmonic estimate above, and no drift.
    let bound = 2.0 * 0.2 * ((6.0 * K).sqrt() * dt).powi(2) / 4.0;
    assert!(
        ec / n < bound,
        "rms error per particle {} above {bound}",
        ec / n
    );
    let q = coarse.len() / 4;
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let drift = mean(&coarse[coarse.len() - q..]) - mean(&coarse[..q]);
    assert!(drift.abs() < 2.0 * ec, "drift {drift} against rms {ec}");
}

/// Two unit masses, bonded at rest length 1, on the x axis at separation `l`, moving apart
/// with relative speed `u`.
fn dimer(l: f64, u: f64, breaking_strain: f64, dt: f64) -> Scene<DVec2> {
    let c = DVec2::splat(100.0);
    let half = DVec2::new(0.5 * l, 0.0);
    let v = DVec2::new(0.5 * u, 0.0);
    hookean_scene(
        vec![c - half, c + half],
        vec![-v, v],
        vec![Bond {
            a: 0,
            b: 1,
            l0: 1.0,
        }],
        Some(breaking_strain),
        dt,
    )
}

fn strain_of(scene: &Scene<DVec2>) -> f64 {
    let p = scene.particles();
    let s = p.slots_by_id();
    let l = (p.pos[s[1] as usize] - p.pos[s[0] as usize]).length();
    (l - 1.0).abs()
}

/// A dimer released at rest just inside the limit (strain `0.1 (1 - 1e-9)`, stretched or
/// compressed) never breaks: velocity Verlet's positions of a harmonic oscillator released
/// at rest are exactly `A cos(n theta)` (`cos theta = 1 - omega^2 dt^2 / 2`), never beyond
/// the release amplitude. Over 20 periods it comes back to within 1e-3 of it.
/// Just outside (`0.1 (1 + 1e-9)`) the bond is gone in the initial state, step 0.
#[test]
fn a_bond_just_below_the_limit_never_breaks_and_just_above_breaks_at_once() {
    let limit = 0.1;
    for sign in [1.0, -1.0] {
        let mut below = dimer(1.0 + sign * limit * (1.0 - 1e-9), 0.0, limit, 0.005);
        let mut max_strain: f64 = 0.0;
        // omega = sqrt(2k/m) = 20: a period is 0.314, 63 steps; 1300 steps are 20 periods.
        for _ in 0..1300 {
            below.step().unwrap();
            max_strain = max_strain.max(strain_of(&below));
        }
        assert!(below.system.bonds.breaks().is_empty());
        assert_eq!(below.system.bonds.intact().len(), 1);
        assert!(
            max_strain > 0.999 * limit && max_strain <= limit,
            "the dimer came near the limit: {max_strain}"
        );

        let mut above = dimer(1.0 + sign * limit * (1.0 + 1e-9), 0.0, limit, 0.005);
        let b = above.system.bonds.breaks()[0];
        assert_eq!((b.step, b.time, b.a, b.b), (0, 0.0, 0, 1));
        assert!(b.strain > limit);
        assert!(above.system.bonds.is_empty());
        // No force is left: the two stay at rest.
        above.step().unwrap();
        assert!(above.particles().vel.iter().all(|v| *v == DVec2::ZERO));
    }
}

/// An observer that records the breaks it is told of, with the step it was told at.
struct BreakLog(Arc<Mutex<Vec<(u64, BondBreak)>>>, Arc<Mutex<u64>>);

impl<V: Vector> Observer<V> for BreakLog {
    fn every(&self) -> u64 {
        1
    }

    fn observe(&mut self, obs: &Observables, _: &Particles<V>) -> Result<(), ObserverError> {
        *self.1.lock().unwrap() = obs.step;
        Ok(())
    }

    fn bonds_broke(&mut self, breaks: &[BondBreak]) -> Result<(), ObserverError> {
        // Told before the step's sample: the last sample is the step before.
        let step = *self.1.lock().unwrap() + 1;
        let mut log = self.0.lock().unwrap();
        log.extend(breaks.iter().map(|b| (step, *b)));
        Ok(())
    }
}

/// A dimer moving apart (amplitude 0.15 > 0.1) breaks in the first step whose end positions
/// strain it beyond the limit, not a step earlier or later, with that strain and time; from
/// then on no force acts (the two keep their velocities). Observers are told of the break
/// once, in that step, before its sample.
#[test]
fn a_bond_breaks_in_the_step_that_overstretches_it() {
    // Released at l0 with relative speed u: amplitude u / omega = 0.15 at omega = 20.
    let mut scene = dimer(1.0, 3.0, 0.1, 0.002);
    let log = Arc::new(Mutex::new(Vec::new()));
    scene.add_observer(Box::new(BreakLog(log.clone(), Arc::new(Mutex::new(0)))));
    scene.observe_now().unwrap();
    let mut broke_at = None;
    for step in 1..=400u64 {
        scene.step().unwrap();
        let strain = strain_of(&scene);
        let breaks = scene.system.bonds.breaks();
        match broke_at {
            None if strain > 0.1 => {
                assert_eq!(breaks.len(), 1, "step {step}: strain {strain}, no break");
                assert_eq!(breaks[0].step, step);
                assert_eq!(breaks[0].time, scene.time());
                assert!((breaks[0].strain - strain).abs() < 1e-14);
                broke_at = Some((step, scene.particles().vel.clone()));
            }
            None => assert!(breaks.is_empty(), "step {step}: broke at strain {strain}"),
            Some((_, ref v)) => {
                assert_eq!(breaks.len(), 1);
                assert_eq!(&scene.particles().vel, v, "a force after the break");
            }
        }
    }
    let (step, _) = broke_at.expect("the bond broke");
    let log = log.lock().unwrap();
    assert_eq!(log.len(), 1, "told once");
    assert_eq!((log[0].0, log[0].1), (step, scene.system.bonds.breaks()[0]));
    // Analytic crossing: 0.15 sin(omega t) = 0.1 at t = asin(2/3) / 20 = 0.0365 (step ~18).
    assert!((15..=22).contains(&step), "broke at step {step}");
}

/// A scene of bonds only has no neighbour list and does no pair work: the work counters
/// show no list build, no pair evaluation, no random number, and exactly one bond
/// evaluation per bond and force evaluation (the initial one and one per step), on 1 and 2
/// threads (exact counts, no tolerance).
#[test]
fn bonds_only_do_no_pair_work() {
    for threads in [1, 2] {
        let net = triangular_sheet::<DVec2>(30, 30, 1.0, DVec2::ZERO);
        let n = net.positions.len();
        let bonds = net.bonds.len() as u64;
        let pos = jittered(&net, 0.02, 3);
        let ((), totals) = counted_on_threads(threads, || {
            let mut scene = hookean_scene(pos, vec![DVec2::ZERO; n], net.bonds, Some(0.1), 0.005);
            assert!(scene.system.neighbours.is_none());
            for _ in 0..50 {
                scene.step().unwrap();
            }
            assert!(scene.system.neighbours.is_none());
            assert_eq!(scene.system.bonds.intact().len() as u64, bonds);
        });
        assert_eq!(
            totals,
            WorkTotals {
                random_generators: 0,
                pair_evaluations: 0,
                neighbour_builds: 0,
                particle_passes: totals.particle_passes,
                bond_evaluations: 51 * bonds,
            },
            "{threads} thread(s)"
        );
    }
}
