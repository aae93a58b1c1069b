//! The pairwise forces of Tartakovsky and Meakin (2005), the second two-phase route: the
//! force is minus the gradient of its energy (so NVE conserves energy), and added to the
//! repulsive part of a van der Waals SPH fluid it holds a drop together at the liquid
//! density of the mean-field equation of state it makes, and separates a uniform box inside
//! that equation's spinodal into liquid and vapour.

mod common;

use common::{gradient_error, particles, perturbed_fluid, scene, sph};
use pm_analysis::droplet::largest_droplet;
use pm_sph::{DensityForm, PairwiseForce, PairwiseStrength, SphSpecies, VanDerWaals};
use pmcore::{DVec2, DVec3, ForceTerm, KernelKind, PairTerm, SimBox, Vector};

fn pairwise(n_species: usize) -> PairTerm<PairwiseForce> {
    // Pairs (0,0), (0,1), (1,1): different strengths and ranges, one repulsive-only sign.
    let all = [
        PairwiseStrength {
            strength: 0.8,
            range: 2.4,
        },
        PairwiseStrength {
            strength: -0.3,
            range: 2.0,
        },
        PairwiseStrength {
            strength: 0.5,
            range: 2.6,
        },
    ];
    let pairs = if n_species == 1 { &all[..1] } else { &all[..] };
    PairTerm::new("pairwise", PairwiseForce::new(n_species, pairs).unwrap()).unwrap()
}

/// Two species with three pair strengths (one repulsive-only sign), 2D and 3D; the bound
/// `1e-7` on the relative error of the central differences is derived at
/// `common::gradient_error`.
#[test]
fn forces_are_minus_the_energy_gradient() {
    let (p, bx) = perturbed_fluid::<DVec2>(8, 0.9, 0.3, 0.0, &[1.0, 2.0], 5);
    let e2 = gradient_error(&mut pairwise(2), &p, &bx);
    let (p, bx) = perturbed_fluid::<DVec3>(6, 0.9, 0.3, 0.0, &[1.0, 2.0], 6);
    let e3 = gradient_error(&mut pairwise(2), &p, &bx);
    assert!(e2 < 1e-7 && e3 < 1e-7, "2D {e2:e}, 3D {e3:e}");
}

#[test]
fn bad_parameters_are_refused() {
    let bad =
        |strength: f64, range: f64| PairwiseForce::new(1, &[PairwiseStrength { strength, range }]);
    assert!(bad(f64::NAN, 1.0).is_err());
    assert!(bad(1.0, 0.0).is_err());
    assert!(
        PairwiseForce::new(
            2,
            &[PairwiseStrength {
                strength: 1.0,
                range: 1.0
            }]
        )
        .is_err()
    );
}

/// A 2D drop of 97 particles (a disc of radius 4.5 at density 1.5, in vacuum) under the
/// repulsive van der Waals pressure `rho kT / (1 - b rho)` (kT = 0.5, b = 0.5) plus the
/// pairwise force of range h = 5, whose mean-field pressure is `-A rho^2` with
/// `A = -(pi / 2) s h^3 I`, `I = int_0^1 x^2 cos(3 pi x / 2) dx = -0.193095`; `s = 0.0528`
/// gives `A = 2.0`. The mean-field liquid in vacuum has `P(rho_l) = 0`:
/// `kT = A rho (1 - b rho)`, `rho_l = 1 + 1/sqrt(2) = 1.707`. Over steps 300-600 (t = 30-60,
/// the drop ringing from its lattice start) every particle stays in the drop (link 2: the
/// pair repulsion below h/3 spaces the surface particles), there is no vapour, and the mean
/// core density lies within 10 % of `rho_l`. Measured: 1.869 (+9.5 %). Of that, the
/// Laplace pressure `gamma / R ~ 1.1` compresses the drop by `1.1 / (dP/drho = 16.5)`, ~4 %;
/// the rest is the mean field's error (it counts neighbours as a continuum, `g(r) = 1`).
/// The bound is systematic, not statistical (the run is deterministic), and nearly used up:
/// it says the force makes the liquid of the mean-field EOS to 10 %, no better.
/// (The scene, its particle count and box; the test is
/// [`pairwise_attraction_holds_a_drop_at_the_liquid_density`].)
fn drop_scene() -> (pmcore::Scene<DVec2>, usize, SimBox<DVec2>) {
    let (density, radius, l) = (1.5, 4.5, 30.0);
    let a0 = (2.0f64 / density).sqrt();
    let cells = (2.0 * radius / a0).ceil() as usize + 1;
    let half = 0.5 * cells as f64 * a0;
    let centre = DVec2::splat(0.5 * l);
    let pos: Vec<DVec2> = pmcore::lattice::fcc::<DVec2>([cells, cells, 1], a0)
        .into_iter()
        .map(|r| r - DVec2::splat(half) + centre)
        .filter(|&r| (r - centre).norm2() <= radius * radius)
        .collect();
    let n = pos.len();
    let p = particles(pos, vec![0; n], &[1.0]);
    let bx = SimBox::periodic(DVec2::splat(l)).unwrap();
    (scene(p, bx, two_phase_terms(), 0.1, 0.3), n, bx)
}

/// The fluid of [`drop_scene`]: the repulsive van der Waals SPH pressure (Lucy support 2.5,
/// kT = 0.5, b = 0.5, mu = 0.1) and the pairwise attraction `s = 0.0528`, `h = 5`
/// (mean-field `A = 2`).
fn two_phase_terms() -> Vec<Box<dyn ForceTerm<DVec2>>> {
    let fluid = sph::<DVec2>(
        common::kernel::<DVec2>(KernelKind::Lucy, 2.5),
        DensityForm::Mass,
        vec![SphSpecies {
            eos: Box::new(VanDerWaals::new(0.0, 0.5, 0.5, 1.5).unwrap()),
            viscosity: 0.1,
        }],
        Vec::new(),
    );
    let force = PairwiseForce::new(
        1,
        &[PairwiseStrength {
            strength: 0.0528,
            range: 5.0,
        }],
    )
    .unwrap();
    vec![
        Box::new(fluid),
        Box::new(PairTerm::new("pairwise", force).unwrap()),
    ]
}

/// The drop of [`drop_scene`] holds together at the liquid density (see there).
#[test]
fn pairwise_attraction_holds_a_drop_at_the_liquid_density() {
    let (mut s, n, bx) = drop_scene();
    // The core density rings with the drop: average it over the last 300 steps.
    let (mut sum, mut samples) = (0.0, 0);
    let rho_l = 1.0 + 0.5f64.sqrt();
    for step in 1..=600 {
        s.step().unwrap();
        if step > 300 && step % 10 == 0 {
            let drop = largest_droplet(s.particles(), &bx, 2.0, None, |_| true)
                .unwrap()
                .unwrap();
            assert_eq!(drop.size, n, "step {step}: particles left the drop");
            assert_eq!(drop.vapour_density, Some(0.0), "step {step}");
            sum += drop.liquid_density;
            samples += 1;
        }
    }
    let rho = sum / samples as f64;
    eprintln!("mean core density {rho} over {samples} samples (mean field {rho_l})");
    assert!(
        (rho - rho_l).abs() < 0.1 * rho_l,
        "liquid density {rho} against the mean-field {rho_l}"
    );
}

/// The pairwise force runs through the deterministic pair loop: 1 and 2 threads give the
/// same trajectory bit for bit.
#[test]
fn drop_is_bitwise_identical_on_one_and_two_threads() {
    let one = common::state_after(1, 50, || drop_scene().0);
    let two = common::state_after(2, 50, || drop_scene().0);
    assert!(one == two, "1 and 2 threads differ");
}

/// Route 2 makes two phases out of one: a uniform periodic box (400 particles on a lattice
/// jittered by 0.1 spacings, at rest) of the [`two_phase_terms`] fluid at density 0.75,
/// inside the mean-field spinodal (`dP/drho = kT / (1 - b rho)^2 - 2 A rho` < 0 for
/// 0.15 < rho < 1.4), separates by itself. Liquid: local density above 1.2 (between the
/// mean 0.75 and the mean-field liquid 1.707), clusters linked within 2. At the start no
/// particle is liquid. By the lever rule (vapour near 0 at kT = 0.5) nearly all the
/// particles end in liquid, in one drop or several; the test asks that over steps 500-1000
/// (t = 50-100) the largest liquid cluster holds more than half of them at every sample
/// (measured: 304-319 of the 400 from step 400 on, the rest in smaller drops). The
/// density of the liquid is the drop test's business: this cluster is not round (its core
/// ball can lie in vapour). 1000 steps, about 4 s.
#[test]
fn pairwise_attraction_separates_a_uniform_box() {
    let dx = (1.0f64 / 0.75).sqrt();
    let (p, bx) = perturbed_fluid::<DVec2>(20, dx, 0.1, 0.0, &[1.0], 3);
    let n = p.len();
    let mut s = scene(p, bx, two_phase_terms(), 0.1, 0.3);
    let liquid = |s: &pmcore::Scene<DVec2>| {
        largest_droplet(s.particles(), &bx, 2.0, Some(1.2), |_| true).unwrap()
    };
    assert!(liquid(&s).is_none(), "liquid in the uniform start");
    for step in 1..=1000 {
        s.step().unwrap();
        if step >= 500 && step % 50 == 0 {
            let drop = liquid(&s).expect("a liquid cluster");
            assert!(
                2 * drop.size > n,
                "step {step}: largest cluster {}",
                drop.size
            );
        }
    }
}
