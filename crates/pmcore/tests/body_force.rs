//! The body force: velocity Verlet integrates a constant force exactly, so a particle under
//! gravity follows `x0 + v0 t + g t^2 / 2` to round-off; other species and frozen particles
//! feel nothing; `E_kin - sum m g . x` is conserved.

use pmcore::fields::BodyForce;
use pmcore::{DVec2, Effects, Particles, Scene, SceneSettings, SimBox, Species, VelocityVerlet};

#[test]
fn gravity_gives_the_exact_parabola_on_chosen_species_only() {
    let species = vec![
        Species {
            name: "fluid".into(),
            mass: 2.0,
        },
        Species {
            name: "tracer".into(),
            mass: 1.0,
        },
    ];
    let x0 = vec![
        DVec2::new(1.0, 5.0),
        DVec2::new(2.0, 5.0),
        DVec2::new(3.0, 5.0),
    ];
    let v0 = vec![
        DVec2::new(0.3, 0.1),
        DVec2::new(0.3, 0.1),
        DVec2::new(0.0, 0.0),
    ];
    let mut particles = Particles::new(species, x0.clone(), v0.clone(), vec![0, 1, 0]).unwrap();
    particles.frozen[2] = true;
    let g = DVec2::new(0.0, -0.02);
    let bx = SimBox::new(DVec2::new(10.0, 10.0), [true, true, false]).unwrap();
    let effects = Effects {
        terms: vec![Box::new(BodyForce::new(g, vec![true, false]))],
        modifiers: vec![],
    };
    let dt = 0.01;
    let mut scene = Scene::new(
        particles,
        bx,
        effects,
        Box::new(VelocityVerlet),
        SceneSettings {
            dt,
            skin: 0.3,
            seed: 1,
        },
    )
    .unwrap();
    assert!(!scene.momentum_conserved());
    // E_kin + E_pot of the particle gravity acts on (mass 2).
    let energy = |x: DVec2, v: DVec2| 0.5 * 2.0 * v.length_squared() - 2.0 * g.dot(x);
    let e0 = energy(x0[0], v0[0]);
    for _ in 0..1000 {
        scene.step().unwrap();
    }
    let t = scene.time();
    let p = scene.particles();
    let by_id = p.slots_by_id();
    let at = |id: usize| p.pos[by_id[id] as usize];
    let expect = x0[0] + v0[0] * t + g * (0.5 * t * t);
    assert!(
        (at(0) - expect).length() < 1e-12,
        "{:?} vs {:?}",
        at(0),
        expect
    );
    assert!(
        (at(1) - (x0[1] + v0[1] * t)).length() < 1e-12,
        "tracer feels no gravity"
    );
    assert_eq!(at(2), x0[2], "frozen particles never move");
    let x1 = at(0);
    let e1 = energy(x1, p.vel[by_id[0] as usize]);
    assert!((e1 - e0).abs() < 1e-12, "energy {e0} -> {e1}");
    // No observer sampled: the potential is evaluated for the state at step 1000.
    let reported = scene.observe().potential;
    assert!(
        (reported - -2.0 * g.dot(x1)).abs() < 1e-15,
        "step-1000 potential {reported}, -m g . x = {}",
        -2.0 * g.dot(x1)
    );
}
