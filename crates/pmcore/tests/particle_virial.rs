//! The per-particle virial of a force term (`pmcore::particle_virial`) against the all-pairs
//! oracle: the shares `w_i` of a pair force sum to the total virial `sum_{i<j} r_ij . f_ij`,
//! and to the trace of the virial the scene's force pass returns. This is what the Laplace
//! pressures of a drop (`pm_analysis::laplace`) are built from. The other terms' shares
//! against their own totals: `crates/pm-analysis/tests/particle_virials.rs`.

mod common;

use common::{SmoothLj, brute, jittered_fcc, particles, thermal};
use pmcore::{
    DVec2, DVec3, Effects, ForceTerm, HookeanBonds, PairTerm, Scene, SceneSettings, SimBox, Vector,
    VelocityVerlet,
};

/// A jittered binary fluid: the shares' sum against the brute-force virial (round-off:
/// some thousands of pair terms of size `virial_scale / pairs` summed in another order, so
/// `1e-12 virial_scale` is a bound with margin), and against the scene's own virial.
fn check<V: Vector>(cells: [usize; 3]) {
    let (pos, lengths) = jittered_fcc::<V>(cells, 0.8, 0.15, 3);
    let n = pos.len();
    let species = (0..n).map(|i| (i % 2) as u16).collect();
    let p = particles(pos, thermal::<V>(n, 1.0, 4), species, 2);
    let bx = SimBox::periodic(lengths).unwrap();
    let oracle = brute(&p, &bx, &SmoothLj::binary());
    let term: Box<dyn ForceTerm<V>> = Box::new(PairTerm::new("lj", SmoothLj::binary()).unwrap());
    let effects = Effects {
        terms: vec![term],
        modifiers: Vec::new(),
    };
    let settings = SceneSettings {
        dt: 1e-3,
        skin: 0.2,
        seed: 1,
    };
    let mut scene = Scene::new(p, bx, effects, Box::new(VelocityVerlet), settings).unwrap();
    let w = scene.particle_virials().unwrap();
    let total: f64 = w.iter().sum();
    let bound = 1e-12 * oracle.virial_scale;
    assert!(
        (total - oracle.virial_trace()).abs() < bound,
        "{}D: shares sum to {total}, all pairs give {}",
        V::DIM,
        oracle.virial_trace()
    );
    let scene_virial = scene.observe().pressure * V::DIM as f64 * scene.system.bx.volume()
        - 2.0 * scene.observe().kinetic;
    assert!(
        (total - scene_virial).abs() < bound,
        "{}D: shares sum to {total}, the force pass gives {scene_virial}",
        V::DIM
    );
}

#[test]
fn particle_virials_sum_to_the_virial() {
    check::<DVec2>([12, 12, 1]);
    check::<DVec3>([5, 5, 5]);
}

/// A term that does not report (bonds: not written for it) is named in the refusal.
#[test]
fn a_term_without_shares_is_named() {
    let (pos, lengths) = jittered_fcc::<DVec2>([4, 4, 1], 0.8, 0.1, 3);
    let n = pos.len();
    let p = particles(pos, thermal::<DVec2>(n, 1.0, 4), vec![0; n], 1);
    let bx = SimBox::periodic(lengths).unwrap();
    let bonds: Box<dyn ForceTerm<DVec2>> = Box::new(HookeanBonds::new(1.0).unwrap());
    let effects = Effects {
        terms: vec![bonds],
        modifiers: Vec::new(),
    };
    let settings = SceneSettings {
        dt: 1e-3,
        skin: 0.2,
        seed: 1,
    };
    let mut scene = Scene::new(p, bx, effects, Box::new(VelocityVerlet), settings).unwrap();
    let err = scene.particle_virials().unwrap_err();
    assert_eq!(err.term, ForceTerm::<DVec2>::name(&*scene.effects.terms[0]));
    assert!(
        pmcore::ParticleVirialTap::install(&mut scene).is_err(),
        "the tap refuses it too"
    );
}
