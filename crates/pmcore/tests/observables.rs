//! Degrees of freedom of the kinetic temperature, Maxwell-Boltzmann initial velocities, and
//! conservation of total momentum by NVE velocity Verlet.

mod common;

use common::{SmoothLj, jittered_fcc};
use pmcore::observables::{self, degrees_of_freedom, kinetic_energy, momentum, temperature};
use pmcore::{DVec2, DVec3, RandomSource, SimBox, Vector, lattice};
use proptest::prelude::*;

fn fluid_scene<V: Vector>(cells: [usize; 3], frozen: Option<usize>) -> pmcore::Scene<V> {
    let (pos, lengths) = jittered_fcc::<V>(cells, 0.8, 0.05, 4);
    let n = pos.len();
    let vel = common::thermal::<V>(n, 1.0, 8);
    let mut p = common::particles(pos, vel, vec![0; n], 1);
    if let Some(k) = frozen {
        p.frozen[k] = true;
    }
    common::scene(
        p,
        SimBox::periodic(lengths).unwrap(),
        Some(SmoothLj::standard()),
        0.005,
        0.3,
    )
}

#[test]
fn momentum_conserving_scene_removes_d_degrees_of_freedom() {
    let mut s3 = fluid_scene::<DVec3>([3, 3, 3], None);
    let n3 = s3.particles().len();
    assert_eq!(n3, 108);
    assert!(s3.momentum_conserved());
    assert_eq!(s3.system.dof, (3 * n3 - 3) as f64);

    let s2 = fluid_scene::<DVec2>([6, 6, 1], None);
    let n2 = s2.particles().len();
    assert_eq!(n2, 72);
    assert!(s2.momentum_conserved());
    assert_eq!(s2.system.dof, (2 * n2 - 2) as f64);

    // The scene's temperature uses these degrees of freedom.
    let obs = s3.observe();
    assert!(
        (obs.temperature - 2.0 * obs.kinetic / (3 * n3 - 3) as f64).abs()
            <= 1e-15 * obs.temperature
    );

    // A frozen particle breaks momentum conservation: D per mobile particle, none removed.
    let f3 = fluid_scene::<DVec3>([3, 3, 3], Some(5));
    assert!(!f3.momentum_conserved());
    assert_eq!(f3.system.dof, (3 * (n3 - 1)) as f64);

    assert_eq!(degrees_of_freedom(3, 100, true), 297.0);
    assert_eq!(degrees_of_freedom(2, 100, true), 198.0);
    assert_eq!(degrees_of_freedom(3, 100, false), 300.0);
    assert_eq!(degrees_of_freedom(3, 1, true), 3.0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Zero total momentum to round-off and exactly the requested temperature for the dof
    /// given, with unequal masses.
    #[test]
    fn maxwell_boltzmann_has_zero_momentum_and_the_requested_temperature(
        n in 2usize..600,
        kt in 0.01f64..10.0,
        seed in any::<u64>(),
        heavy_every in 1usize..5,
        three_d in any::<bool>(),
        conserved in any::<bool>(),
    ) {
        fn check<V: Vector>(n: usize, kt: f64, seed: u64, heavy_every: usize, conserved: bool) -> Result<(), TestCaseError> {
            let species: Vec<u16> = (0..n).map(|i| (i % heavy_every == 0) as u16).collect();
            let masses: Vec<f64> = species.iter().map(|&s| 1.0 + s as f64).collect();
            let dof = degrees_of_freedom(V::DIM, n, conserved);
            let vel = lattice::maxwell_boltzmann::<V>(&masses, kt, dof, &RandomSource::new(seed));
            let p = common::particles(vec![V::ZERO; n], vel, species, 2);
            let scale: f64 = (0..n).map(|i| p.mass(i) * p.vel[i].norm2().sqrt()).sum();
            let pm = momentum(&p);
            prop_assert!(pm.norm2().sqrt() <= 1e-13 * scale, "momentum {:?} (scale {})", pm, scale);
            let t = temperature(kinetic_energy(&p), dof);
            prop_assert!((t - kt).abs() <= 1e-13 * kt, "temperature {} instead of {}", t, kt);
            // Not all alike: a thermal spread of speeds. Two equal masses with zero total
            // momentum move with opposite velocities, so their speeds are equal by force.
            if n > 2 || heavy_every > 1 {
                let speeds: Vec<f64> = p.vel.iter().map(|v| v.norm2()).collect();
                prop_assert!(speeds.iter().any(|&s| s != speeds[0]));
            }
            Ok(())
        }
        if three_d { check::<DVec3>(n, kt, seed, heavy_every, conserved)?; } else { check::<DVec2>(n, kt, seed, heavy_every, conserved)?; }
    }
}

fn momentum_over_nve<V: Vector>(cells: [usize; 3]) {
    let mut scene = fluid_scene::<V>(cells, None);
    let n = scene.particles().len();
    let p0 = momentum(scene.particles());
    assert!(
        p0.norm2().sqrt() < 1e-12 * n as f64,
        "initial momentum {p0:?}"
    );
    let mut largest: f64 = 0.0;
    for _ in 0..200 {
        scene.step().unwrap();
        largest = largest.max(momentum(scene.particles()).norm2().sqrt());
    }
    assert!(
        largest < 1e-10 * n as f64,
        "|P| reached {largest} for N = {n}"
    );
    // The run did something: the forces are not zero and the particles moved.
    let f_max = scene
        .particles()
        .force
        .iter()
        .map(|f| f.norm2().sqrt())
        .fold(0.0, f64::max);
    assert!(f_max > 1.0);
    assert!(scene.system.neighbours.as_ref().unwrap().builds() >= 2);
    // The scene's observables report the same momentum and temperature.
    let obs = scene.observe();
    let m = momentum(scene.particles()).to_array3();
    assert_eq!(obs.momentum, m);
    let dof = observables::degrees_of_freedom(V::DIM, n, true);
    assert_eq!(
        obs.temperature,
        temperature(kinetic_energy(scene.particles()), dof)
    );
}

#[test]
fn nve_velocity_verlet_conserves_momentum_3d() {
    momentum_over_nve::<DVec3>([6, 6, 6]);
}

#[test]
fn nve_velocity_verlet_conserves_momentum_2d() {
    momentum_over_nve::<DVec2>([16, 16, 1]);
}
