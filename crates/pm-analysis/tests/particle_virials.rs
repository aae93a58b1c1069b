//! The virial shares every pair term of the engines reports
//! (`pmcore::ForceTerm::add_particle_virials`) sum to the trace of the virial its force pass
//! returns, to round-off: Lennard-Jones, the soft cosine, DPD (its conservative part, all of
//! its virial), many-body DPD, the kernel and linear attractions, SPH's pressure term
//! (without viscosity, all of its virial then), the van der Waals attraction and the
//! pairwise force. A term that does not report is refused naming it
//! (`crates/pmcore/tests/particle_virial.rs`).

use pm_dpd::{
    Dpd, DpdPair, KernelAttraction, KernelPair, LinearAttraction, LinearPair, ManyBodyDpd,
};
use pm_md::{LennardJones, LjPair, SoftCosine, SoftPair, Truncation};
use pm_sph::{DensityForm, PairwiseForce, PairwiseStrength, Sph, SphSpecies, Tait, VdwAttraction};
use pmcore::lattice::random_uniform;
use pmcore::{
    DVec2, Effects, ForceTerm, Kernel, KernelKind, PairTerm, RandomSource, Scene, SceneSettings,
    SimBox, VelocityVerlet,
};

/// 600 particles at rest, placed at random in a periodic 20 x 20 box, with `term` alone.
fn scene(term: Box<dyn ForceTerm<DVec2>>) -> Scene<DVec2> {
    let lengths = DVec2::new(20.0, 20.0);
    let pos = random_uniform(600, lengths, &RandomSource::new(7));
    let n = pos.len();
    let p = pm_testkit::particles(pos, vec![DVec2::ZERO; n], vec![0; n], 1);
    let effects = Effects {
        terms: vec![term],
        modifiers: Vec::new(),
    };
    let settings = SceneSettings {
        dt: 1e-3,
        skin: 0.3,
        seed: 1,
    };
    let bx = SimBox::periodic(lengths).unwrap();
    Scene::new(p, bx, effects, Box::new(VelocityVerlet), settings).unwrap()
}

/// The shares' sum against the virial trace of the force pass (`W = D V P` at rest).
fn check(what: &str, term: Box<dyn ForceTerm<DVec2>>) {
    let mut s = scene(term);
    let shares = s.particle_virials().unwrap();
    let sum: f64 = shares.iter().sum();
    let scale: f64 = shares.iter().map(|w| w.abs()).sum();
    let trace = s.observe().pressure * 2.0 * s.system.bx.volume();
    assert!(scale > 0.0, "{what}: no pair in range");
    assert!(
        (sum - trace).abs() < 1e-12 * scale,
        "{what}: shares sum to {sum}, the force pass gives {trace}"
    );
}

fn lucy(support: f64) -> Kernel {
    Kernel::new(KernelKind::Lucy, support, 2).unwrap()
}

#[test]
fn every_pair_term_splits_its_virial_over_the_particles() {
    let lj = LjPair {
        epsilon: 1.0,
        sigma: 0.5,
        rc: 1.5,
    };
    check(
        "Lennard-Jones",
        Box::new(
            PairTerm::new("lj", LennardJones::single(lj, Truncation::Shifted).unwrap()).unwrap(),
        ),
    );
    let soft = SoftPair { a: 2.0, rc: 1.0 };
    check(
        "soft",
        Box::new(PairTerm::new("soft", SoftCosine::new(1, &[soft]).unwrap()).unwrap()),
    );
    let dpd = DpdPair {
        a: 25.0,
        gamma: 4.5,
        rc: 1.0,
    };
    check("DPD", Box::new(Dpd::new(1, &[dpd], 1.0, None).unwrap()));
    check(
        "many-body DPD",
        Box::new(ManyBodyDpd::new(-40.0, 25.0, 1.0, 0.75).unwrap()),
    );
    let kernel = KernelPair {
        s_r: 10.0,
        repulsive: lucy(1.0),
        s_a: 2.0,
        attractive: lucy(2.0),
    };
    check(
        "kernel attraction",
        Box::new(PairTerm::new("ka", KernelAttraction::new(1, &[kernel]).unwrap()).unwrap()),
    );
    let linear = LinearPair {
        s_r: 10.0,
        r0_r: 1.0,
        s_a: 2.0,
        r0_a: 2.0,
    };
    check(
        "linear attraction",
        Box::new(PairTerm::new("la", LinearAttraction::new(1, &[linear]).unwrap()).unwrap()),
    );
    let fluid = SphSpecies {
        eos: Box::new(Tait::new(1.5, 10.0, 7.0, 0.0).unwrap()),
        viscosity: 0.0,
    };
    check(
        "SPH",
        Box::new(Sph::new(lucy(2.0), DensityForm::Mass, vec![fluid], Vec::new()).unwrap()),
    );
    let vdw = VdwAttraction::new(2.0, lucy(3.0), &[1.0], DensityForm::Mass).unwrap();
    check(
        "van der Waals attraction",
        Box::new(PairTerm::new("vdw", vdw).unwrap()),
    );
    let strength = PairwiseStrength {
        strength: 1.0,
        range: 1.5,
    };
    check(
        "pairwise force",
        Box::new(PairTerm::new("pf", PairwiseForce::new(1, &[strength]).unwrap()).unwrap()),
    );
}
