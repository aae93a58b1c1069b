//! Bounce-back and frozen walls in running DPD scenes (physics.md section 5): no fluid
//! particle ends any step inside the solid, hot or cold, with strong gravity; the frozen
//! wall particles never move; results are the same on 1 and 2 threads.

use pm_dpd::{Dpd, DpdPair};
use pm_testkit::{bits_by_id, on_threads};
use pm_walls::{
    BounceBack, Channel, FractalChannel, Geometry, SharedTally, carve, mobile_inside,
    with_frozen_walls,
};
use pmcore::fields::BodyForce;
use pmcore::{
    DVec2, Effects, ForceTerm, GrootWarren, Modifier, RandomSource, Scene, SceneSettings, SimBox,
    Species, lattice, observables,
};

const LX: f64 = 12.0;
const LY: f64 = 10.0;
/// Channel: fluid for 2 < y < 8, walls one cutoff thick below and above.
const CENTRE: f64 = 5.0;
const WIDTH: f64 = 6.0;

/// A DPD fluid at density 3 between frozen walls of the same density (fluid species 0, wall
/// species 1, every pair a = 25, gamma = 4.5, rc = 1), gravity `g` along x on the fluid,
/// bounce-back if asked. Returns the scene and the bounce-back tally.
fn walled_scene<G: Geometry<DVec2> + Clone + 'static>(
    geometry: G,
    kt: f64,
    g: f64,
    bounce: bool,
    seed: u64,
) -> (Scene<DVec2>, Option<SharedTally>) {
    let bx = SimBox::new(DVec2::new(LX, LY), [true, false, true]).unwrap();
    let rs = RandomSource::new(seed);
    let fill = lattice::random_uniform((3.0 * LX * LY) as usize, DVec2::new(LX, LY), &rs);
    let carved = carve(&geometry, &bx, &fill, 1.0).unwrap();
    let n = carved.fluid.len();
    let vel = lattice::maxwell_boltzmann(
        &vec![1.0; n],
        kt,
        observables::degrees_of_freedom(2, n, false),
        &rs,
    );
    let table = vec![
        Species {
            name: "fluid".into(),
            mass: 1.0,
        },
        Species {
            name: "wall".into(),
            mass: 1.0,
        },
    ];
    let p = with_frozen_walls(table, carved.fluid, vel, vec![0; n], carved.wall, 1).unwrap();
    let pair = DpdPair {
        a: 25.0,
        gamma: 4.5,
        rc: 1.0,
    };
    let terms: Vec<Box<dyn ForceTerm<DVec2>>> = vec![
        Box::new(Dpd::new(2, &[pair; 3], kt, None).unwrap()),
        Box::new(BodyForce::new(DVec2::new(g, 0.0), vec![true, false])),
    ];
    let mut modifiers: Vec<Box<dyn Modifier<DVec2>>> = Vec::new();
    let mut tally = None;
    if bounce {
        let b = BounceBack::new(geometry);
        tally = Some(b.tally());
        modifiers.push(Box::new(b));
    }
    let scene = Scene::new(
        p,
        bx,
        Effects { terms, modifiers },
        Box::new(GrootWarren::new(0.65).unwrap()),
        SceneSettings {
            dt: 0.02,
            skin: 0.3,
            seed,
        },
    )
    .unwrap();
    (scene, tally)
}

fn straight() -> Channel {
    Channel::new(1, CENTRE, WIDTH).unwrap()
}

fn fractal() -> FractalChannel {
    let rs = RandomSource::new(77);
    FractalChannel::self_affine(LX, 240, 0.7, 0.4, CENTRE, WIDTH, 2.0, 2.0, &rs).unwrap()
}

/// Runs `steps` steps and counts, after every step, the fluid particles inside the solid.
/// Returns the worst count seen and the bounces made.
fn run_and_count<G: Geometry<DVec2> + Clone + 'static>(
    geometry: G,
    kt: f64,
    g: f64,
    bounce: bool,
    steps: u64,
) -> (usize, u64) {
    let (mut scene, tally) = walled_scene(geometry.clone(), kt, g, bounce, 21);
    let mut worst = 0;
    for _ in 0..steps {
        scene.step().unwrap();
        let inside = mobile_inside(&geometry, scene.particles(), &scene.system.bx).len();
        worst = worst.max(inside);
    }
    let bounces = tally.map_or(0, |t| t.lock().unwrap().bounces);
    (worst, bounces)
}

/// The hard case: 0 fluid particles inside the solid at the end of any of 2000
/// steps, at kT = 0.5 and kT = 5 with gravity 0.2. Exact count, no tolerance. The walls are
/// busy (bounces counted, and at kT = 5 the same scene without bounce-back lets particles
/// into the solid), so the zero is not vacuous.
#[test]
fn no_fluid_particle_ends_a_step_in_the_solid_straight_channel() {
    let (worst, bounces) = run_and_count(straight(), 0.5, 0.2, true, 2000);
    eprintln!("straight, kT = 0.5: worst {worst}, {bounces} bounces");
    assert_eq!(worst, 0);
    let (worst, bounces) = run_and_count(straight(), 5.0, 0.2, true, 2000);
    eprintln!("straight, kT = 5: worst {worst}, {bounces} bounces");
    assert_eq!(worst, 0);
    assert!(bounces > 100, "only {bounces} bounces at kT = 5");
    let (leaked, _) = run_and_count(straight(), 5.0, 0.2, false, 300);
    eprintln!("straight, kT = 5, no bounce-back: up to {leaked} inside");
    assert!(
        leaked > 0,
        "the control without bounce-back never entered the solid"
    );
}

#[test]
fn no_fluid_particle_ends_a_step_in_the_solid_fractal_channel() {
    for kt in [0.5, 5.0] {
        let (worst, bounces) = run_and_count(fractal(), kt, 0.2, true, 2000);
        eprintln!("fractal, kT = {kt}: worst {worst}, {bounces} bounces");
        assert_eq!(worst, 0);
        assert!(
            kt < 1.0 || bounces > 100,
            "only {bounces} bounces at kT = 5"
        );
    }
}

/// pmcore's integrator never moves a frozen particle, and the neighbour sort (which permutes
/// slots) keeps each one's flag, position and zero velocity with its id: checked bit for bit
/// by id after 500 steps with many list rebuilds.
#[test]
fn frozen_wall_particles_never_move() {
    let (mut scene, _) = walled_scene(straight(), 5.0, 0.2, true, 3);
    let frozen_by_id = |s: &Scene<DVec2>| {
        let p = s.particles();
        let mut v: Vec<(u32, [u64; 2], [u64; 2])> = (0..p.len())
            .filter(|&i| p.frozen[i])
            .map(|i| {
                (
                    p.id[i],
                    p.pos[i].to_array().map(f64::to_bits),
                    p.vel[i].to_array().map(f64::to_bits),
                )
            })
            .collect();
        v.sort_unstable_by_key(|e| e.0);
        v
    };
    let before = frozen_by_id(&scene);
    assert!(before.len() > 50, "{} wall particles", before.len());
    for _ in 0..500 {
        scene.step().unwrap();
    }
    let builds = scene.system.neighbours.as_ref().unwrap().builds();
    assert!(builds > 20, "only {builds} neighbour builds");
    let after = frozen_by_id(&scene);
    assert_eq!(before, after);
    assert!(after.iter().all(|e| e.2 == [0, 0]));
}

/// Same seed, 1 and 2 threads: bitwise the same trajectory with walls and bounce-back.
#[test]
fn walls_are_deterministic_across_thread_counts() {
    let run = |threads: usize| {
        on_threads(threads, || {
            let (mut scene, tally) = walled_scene(fractal(), 5.0, 0.2, true, 4);
            for _ in 0..300 {
                scene.step().unwrap();
            }
            (
                bits_by_id(scene.particles()),
                *tally.unwrap().lock().unwrap(),
            )
        })
    };
    let (a, ta) = run(1);
    let (b, tb) = run(2);
    assert!(ta.bounces > 0);
    assert_eq!(ta, tb);
    assert!(a == b, "trajectories differ between 1 and 2 threads");
}

/// Reference: momentum bookkeeping with walls. The fluid-fluid pair forces cancel (Newton's
/// third law), so the force on the fluid is `M g` plus the walls' reaction, minus the sum of
/// the forces on the frozen particles; the velocity-Verlet kicks change the fluid momentum by
/// `dt/2 (F(t) + F(t + dt))` per step, and each bounce by `-2 m v` (the tally's impulse).
/// Summed over 1000 steps at kT = 5, gravity 0.2 (many bounces), the fluid momentum change
/// must equal `sum dt/2 (F_n-1 + F_n) - impulse` with `F = M g - sum_frozen f` to round-off
/// (relative 1e-9 of the gross momentum flux): no momentum leaks through the walls unseen.
#[test]
fn momentum_exchanged_with_walls_is_accounted_for() {
    let (mut scene, tally) = walled_scene(fractal(), 5.0, 0.2, true, 8);
    let tally = tally.unwrap();
    let dt = 0.02;
    let fluid_force = |s: &Scene<DVec2>| {
        let p = s.particles();
        let (mut mass, mut on_walls) = (0.0, DVec2::ZERO);
        for i in 0..p.len() {
            if p.frozen[i] {
                on_walls += p.force[i];
            } else {
                mass += p.mass(i);
            }
        }
        DVec2::new(0.2 * mass, 0.0) - on_walls
    };
    let momentum = |s: &Scene<DVec2>| pmcore::observables::momentum(s.particles());
    let p0 = momentum(&scene);
    let mut last = fluid_force(&scene);
    let (mut predicted, mut gross) = (DVec2::ZERO, 0.0);
    for _ in 0..1000 {
        scene.step().unwrap();
        let now = fluid_force(&scene);
        predicted += (last + now) * (0.5 * dt);
        gross += (last.length() + now.length()) * 0.5 * dt;
        last = now;
    }
    let t = *tally.lock().unwrap();
    let impulse = DVec2::new(t.impulse[0], t.impulse[1]);
    let change = momentum(&scene) - p0;
    let residual = change - (predicted - impulse);
    eprintln!(
        "momentum change {change:?}, forces {predicted:?}, bounce impulse {impulse:?} ({} bounces), residual {residual:?}",
        t.bounces
    );
    assert!(t.bounces > 100 && impulse.length() > 1.0);
    assert!(
        residual.length() < 1e-9 * (gross + impulse.length()),
        "residual {residual:?}"
    );
}

/// Steady gravity-driven flow along the straight channel (DPD fluid, kT = 1, g = 0.1): the
/// walls hold the fluid against gravity. After 1500 steps (30 time units, more than twice
/// the viscous time `w^2 / (pi^2 nu) = 13` for w = 6, `nu ~ 0.3`), the force the fluid puts
/// on the walls, `wall_force` (the frozen particles' pair forces, time-averaged by the
/// trapezoid rule of the velocity-Verlet kicks) plus the bounce-back impulse rate, is
/// averaged over 10 blocks of 500 steps (10 time units each). Reference: `M g` (momentum
/// balance at steady state, `<dP/dt> = 0`). Statistical error: the standard error of the
/// block means (each block mean differs from `M g` by the fluid's momentum change over the
/// block over its duration, about `sqrt(2 M kT) / 10 = 2` for M = 216); tolerance three
/// standard errors, and the error itself must be below 5 % of `M g` so that the balance is
/// resolved.
#[test]
fn walls_balance_gravity_in_steady_flow() {
    let (g, dt) = (0.1, 0.02);
    let (mut scene, tally) = walled_scene(straight(), 1.0, g, true, 31);
    let tally = tally.unwrap();
    for _ in 0..1500 {
        scene.step().unwrap();
    }
    let on_walls = |s: &Scene<DVec2>| {
        let p = s.particles();
        (0..p.len())
            .filter(|&i| p.frozen[i])
            .map(|i| p.force[i].x)
            .sum::<f64>()
    };
    let p = scene.particles();
    let mass: f64 = (0..p.len())
        .filter(|&i| !p.frozen[i])
        .map(|i| p.mass(i))
        .sum();
    let (blocks, steps) = (10, 500);
    let mut means = Vec::new();
    let (mut flow, mut bounce_share) = (0.0, 0.0);
    for _ in 0..blocks {
        let impulse0 = tally.lock().unwrap().impulse[0];
        let mut last = on_walls(&scene);
        let mut held = 0.0;
        for _ in 0..steps {
            scene.step().unwrap();
            let now = on_walls(&scene);
            held += 0.5 * (last + now) * dt;
            last = now;
        }
        let bounced = tally.lock().unwrap().impulse[0] - impulse0;
        let duration = steps as f64 * dt;
        means.push((held + bounced) / duration);
        bounce_share += bounced / (held + bounced) / blocks as f64;
        flow += pmcore::observables::momentum(scene.particles()).x / mass / blocks as f64;
    }
    let mean = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
    let se = (var / blocks as f64).sqrt();
    let weight = mass * g;
    eprintln!(
        "walls hold {mean:.4} +- {se:.4} against M g = {weight:.4} (bounce-back share {bounce_share:.4}, mean flow velocity {flow:.4})"
    );
    assert!(flow > 0.05, "no flow: mean velocity {flow}");
    assert!(
        se < 0.05 * weight,
        "error {se} does not resolve M g = {weight}"
    );
    assert!(
        (mean - weight).abs() < 3.0 * se,
        "walls hold {mean} +- {se}, M g = {weight}"
    );
}
