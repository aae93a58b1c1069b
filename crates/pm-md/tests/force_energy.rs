//! Forces are minus the derivative of the energies the kernels report.
//!
//! Reference (analytic): a central pair kernel returns `u(r)` and `-u'(r)/r`, so
//! `force_over_r(r^2) * r` must equal `-du/dr`. We compare it with the central finite
//! difference `-[u(r + h) - u(r - h)] / (2h)` at `h = 1e-6 r`.
//!
//! Error of the comparison (no statistics here: it is deterministic), bounded term by term:
//! - truncation of the central difference: `h^2 |u'''(r)| / 6` (Taylor; the interval is so
//!   short that `u'''` is constant on it to ~1e-5 relative, we double it anyway);
//! - round-off of the difference: each energy carries an absolute error of at most a few ulps of
//!   the magnitudes it is built from (`|A_12| + |A_6| + |shift|` for Lennard-Jones, `A (1 + pi)`
//!   for the soft cosine, `D0 (e^2 + 2 e) (1 + 2 alpha r) + |shift|` for Morse, whose
//!   exponential carries the rounding of its argument `alpha (r - r0)` as a relative error
//!   of `alpha r` ulps), plus `|u'| * 2 eps r` from rounding `r +- h` and squaring it; the
//!   difference divides that by `h`. We take 16 ulps per energy evaluation;
//! - the force's own round-off, 8 ulps of `|F|`.
//!
//! The test then allows 4 times the sum. With `h = 1e-6 r` this is ~1e-9 relative to the force
//! at the repulsive core and ~1e-7 absolute near the potential minimum, where the force passes
//! through zero and a relative bound would be meaningless; the brief's "1e-6 relative" is a
//! looser version of the same statement. A kernel whose force and energy disagree by a sign,
//! a factor (12 vs 24 in Lennard-Jones), `r` vs `r^2`, or a wrong shift in the force, fails by
//! many orders of magnitude.
//!
//! Cost: well under a second.

use pm_md::{LennardJones, LjPair, MdError, Morse, MorsePair, SoftCosine, SoftPair, Truncation};
use pmcore::random::uniform;
use pmcore::{
    DVec3, Effects, ForceTerm, PairKernel, PairTerm, Particles, RandomSource, Scene, SceneSettings,
    SimBox, Species, StreamId, Vector, VelocityVerlet, lattice,
};
use proptest::prelude::*;
use std::f64::consts::PI;

const EPS: f64 = f64::EPSILON;
const REL_H: f64 = 1e-6;

/// Central difference `-du/dr` of a kernel between species `si`, `sj` at `r`.
fn fd_force<K: PairKernel>(k: &K, si: u16, sj: u16, r: f64, h: f64) -> f64 {
    let (rp, rm) = (r + h, r - h);
    -(k.energy(si, sj, rp * rp) - k.energy(si, sj, rm * rm)) / (2.0 * h)
}

/// Lennard-Jones reference terms at `r`: `(A_12, A_6, -u'(r), u'''(r))`.
fn lj_terms(p: &LjPair, r: f64) -> (f64, f64, f64, f64) {
    let s6 = (p.sigma / r).powi(6);
    let a12 = 4.0 * p.epsilon * s6 * s6;
    let a6 = 4.0 * p.epsilon * s6;
    let force = (12.0 * a12 - 6.0 * a6) / r;
    let third = (-12.0 * 13.0 * 14.0 * a12 + 6.0 * 7.0 * 8.0 * a6) / r.powi(3);
    (a12, a6, force, third)
}

/// The error bound of the module docs.
fn tolerance(magnitudes: f64, force: f64, third: f64, r: f64, h: f64) -> f64 {
    let truncation = 2.0 * h * h * third.abs() / 6.0;
    let per_energy = 16.0 * EPS * magnitudes + force.abs() * 2.0 * EPS * r;
    let roundoff = per_energy / h;
    4.0 * (truncation + roundoff + 8.0 * EPS * force.abs())
}

fn lj_pair() -> impl Strategy<Value = LjPair> {
    // rc from just above the WCA cut 2^(1/6) sigma to the long cutoffs of reference data.
    (0.1f64..5.0, 0.5f64..2.0, 1.0f64..4.0).prop_map(|(epsilon, sigma, rc_over_sigma)| LjPair {
        epsilon,
        sigma,
        rc: rc_over_sigma * sigma,
    })
}

fn truncation() -> impl Strategy<Value = Truncation> {
    prop_oneof![Just(Truncation::Truncated), Just(Truncation::Shifted)]
}

/// `r` in `(0.8 sigma, rc)`, kept a few `h` inside so that `r + h` stays below the cutoff.
fn r_in(lo: f64, rc: f64, frac: f64) -> f64 {
    lo + frac * (rc * (1.0 - 4.0 * REL_H) - lo)
}

proptest! {
    // No failure persistence: integration tests have no lib.rs for proptest to file it under.
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    /// Lennard-Jones, both truncations: `force_over_r * r = -du/dr`, and the shifted energy
    /// is the truncated one minus `u(rc)` with the same force.
    #[test]
    fn lj_force_is_minus_energy_gradient(p in lj_pair(), t in truncation(), frac in 0.0f64..1.0) {
        let k = LennardJones::single(p, t).unwrap();
        let r = r_in(0.8 * p.sigma, p.rc, frac);
        let h = REL_H * r;
        let (a12, a6, force, third) = lj_terms(&p, r);
        let (sc12, sc6, _, _) = lj_terms(&p, p.rc);
        let shift = if t == Truncation::Shifted { (sc12 - sc6).abs() } else { 0.0 };
        let got = k.force_over_r(0, 0, r * r) * r;
        let fd = fd_force(&k, 0, 0, r, h);
        let tol = tolerance(a12 + a6 + shift, force, third, r, h);
        prop_assert!((got - fd).abs() <= tol, "r = {r}: F r = {got}, -dE/dr (FD) = {fd}, tol {tol}");
        // And against the closed form (same bound without the FD terms is far tighter, reuse it).
        prop_assert!((got - force).abs() <= tol, "r = {r}: F r = {got}, analytic {force}");

        let other = match t { Truncation::Truncated => Truncation::Shifted, Truncation::Shifted => Truncation::Truncated };
        let k2 = LennardJones::single(p, other).unwrap();
        prop_assert_eq!(k.force_over_r(0, 0, r * r), k2.force_over_r(0, 0, r * r));
        let u_rc = sc12 - sc6;
        let (e_trunc, e_shift) = match t {
            Truncation::Truncated => (k.energy(0, 0, r * r), k2.energy(0, 0, r * r)),
            Truncation::Shifted => (k2.energy(0, 0, r * r), k.energy(0, 0, r * r)),
        };
        let e_tol = 16.0 * EPS * (a12 + a6 + u_rc.abs());
        prop_assert!((e_trunc - e_shift - u_rc).abs() <= e_tol, "shift {} vs u(rc) {u_rc}", e_trunc - e_shift);
        prop_assert!((e_trunc - (a12 - a6)).abs() <= e_tol, "u(r) = {e_trunc}, analytic {}", a12 - a6);
    }

    /// Energy and force are exactly zero at and beyond the cutoff; the shifted energy goes
    /// continuously to zero there (it is `|u'(rc)| rc delta` at `r = rc (1 - delta)`), the
    /// truncated one jumps by `u(rc)`.
    #[test]
    fn lj_cutoff(p in lj_pair(), t in truncation(), beyond in 0.0f64..3.0) {
        let k = LennardJones::single(p, t).unwrap();
        let rc2 = p.rc * p.rc;
        for r2 in [rc2, rc2 * (1.0 + beyond), rc2 * (1.0 + 4.0 * EPS), 1e6 * rc2] {
            prop_assert_eq!(k.energy(0, 0, r2), 0.0);
            prop_assert_eq!(k.force_over_r(0, 0, r2), 0.0);
        }
        let delta = 1e-7;
        let r = p.rc * (1.0 - delta);
        let (a12, a6, force_rc, _) = lj_terms(&p, p.rc);
        let e = k.energy(0, 0, r * r);
        let roundoff = 16.0 * EPS * 2.0 * (a12 + a6);
        match t {
            Truncation::Shifted => {
                // Linear in delta: u(rc(1-d)) - u(rc) = -u'(rc) rc d + O(d^2); allow 2x.
                let bound = 2.0 * force_rc.abs() * p.rc * delta + roundoff;
                prop_assert!(e.abs() <= bound, "E(rc^-) = {e}, bound {bound}");
            }
            Truncation::Truncated => {
                let jump = a12 - a6;
                let bound = 2.0 * force_rc.abs() * p.rc * delta + roundoff;
                prop_assert!((e - jump).abs() <= bound, "E(rc^-) = {e}, u(rc) = {jump}");
            }
        }
    }

    /// Soft cosine: `force_over_r * r = -du/dr`, zero at and beyond the cutoff, continuous
    /// there (the energy and the force both vanish at rc), and finite at r -> 0.
    #[test]
    fn soft_cosine_force_is_minus_energy_gradient(a in 0.1f64..100.0, rc in 0.5f64..3.0, frac in 0.0f64..1.0, beyond in 0.0f64..3.0) {
        let k = SoftCosine::new(1, &[SoftPair { a, rc }]).unwrap();
        let r = r_in(0.01 * rc, rc, frac);
        let h = REL_H * r;
        let x = PI * r / rc;
        let force = a * PI / rc * x.sin();
        let third = a * (PI / rc).powi(3) * x.sin();
        let got = k.force_over_r(0, 0, r * r) * r;
        let fd = fd_force(&k, 0, 0, r, h);
        let tol = tolerance(a * (1.0 + PI), force, third, r, h);
        prop_assert!((got - fd).abs() <= tol, "r = {r}: F r = {got}, FD {fd}, tol {tol}");
        prop_assert!((got - force).abs() <= tol);

        let rc2 = rc * rc;
        for r2 in [rc2, rc2 * (1.0 + beyond), 1e6 * rc2] {
            prop_assert_eq!(k.energy(0, 0, r2), 0.0);
            prop_assert_eq!(k.force_over_r(0, 0, r2), 0.0);
        }
        // Near rc: u = A (1 + cos(pi (1 - d))) ~ A pi^2 d^2 / 2, force ~ A pi^2 d / rc.
        let d = 1e-6;
        let rn = rc * (1.0 - d);
        let en = k.energy(0, 0, rn * rn);
        prop_assert!(en.abs() <= a * PI * PI * d * d + 16.0 * EPS * a * (1.0 + PI), "E(rc^-) = {en}");
        let fn_ = k.force_over_r(0, 0, rn * rn) * rn;
        prop_assert!(fn_.abs() <= 2.0 * a * PI * PI * d / rc + 16.0 * EPS * a * PI / rc, "F(rc^-) = {fn_}");
        // r -> 0: -u'/r -> A pi^2 / rc^2; u(0) = 2A.
        let small = 1e-8 * rc;
        let limit = a * PI * PI / rc2;
        let f0 = k.force_over_r(0, 0, small * small);
        prop_assert!((f0 - limit).abs() <= 1e-9 * limit, "force_over_r(0+) = {f0}, limit {limit}");
        prop_assert!((k.energy(0, 0, 0.0) - 2.0 * a).abs() <= 4.0 * EPS * a);
    }

    /// Two species: each of (0,0), (0,1), (1,0), (1,1) uses its own parameters and cutoff,
    /// bit for bit the single-species kernel of that pair.
    #[test]
    fn two_species_tables_pick_the_right_pair(
        pairs in proptest::array::uniform3(lj_pair()), t in truncation(), frac in 0.0f64..1.0,
        soft in proptest::array::uniform3((0.1f64..100.0, 0.5f64..3.0)),
    ) {
        let lj = LennardJones::new(2, &pairs, t).unwrap();
        let sc_pairs = soft.map(|(a, rc)| SoftPair { a, rc });
        let sc = SoftCosine::new(2, &sc_pairs).unwrap();
        let max_rc = pairs.iter().map(|p| p.rc).fold(0.0, f64::max);
        prop_assert_eq!(lj.max_cutoff(), max_rc);
        let index = |a: u16, b: u16| match (a.min(b), a.max(b)) { (0, 0) => 0, (0, 1) => 1, _ => 2 };
        for (a, b) in [(0u16, 0u16), (0, 1), (1, 0), (1, 1)] {
            let p = pairs[index(a, b)];
            let single = LennardJones::single(p, t).unwrap();
            // Sample r over (0.8 sigma_ab, max rc): beyond this pair's own cutoff both must vanish.
            let r = 0.8 * p.sigma + frac * (max_rc - 0.8 * p.sigma);
            let r2 = r * r;
            prop_assert_eq!(lj.energy(a, b, r2), single.energy(0, 0, r2));
            prop_assert_eq!(lj.force_over_r(a, b, r2), single.force_over_r(0, 0, r2));
            if r2 >= p.rc * p.rc {
                prop_assert_eq!(lj.energy(a, b, r2), 0.0);
                prop_assert_eq!(lj.force_over_r(a, b, r2), 0.0);
            }
            let q = sc_pairs[index(a, b)];
            let single = SoftCosine::new(1, &[q]).unwrap();
            let rs = frac * 3.0;
            prop_assert_eq!(sc.energy(a, b, rs * rs), single.energy(0, 0, rs * rs));
            prop_assert_eq!(sc.force_over_r(a, b, rs * rs), single.force_over_r(0, 0, rs * rs));
        }
    }
}

#[test]
fn incomplete_pair_tables_are_refused() {
    let p = LjPair {
        epsilon: 1.0,
        sigma: 1.0,
        rc: 2.5,
    };
    assert!(matches!(
        LennardJones::new(2, &[p, p], Truncation::Shifted),
        Err(MdError::IncompletePairTable {
            n_species: 2,
            expected: 3,
            got: 2
        })
    ));
    assert!(matches!(
        SoftCosine::new(3, &[SoftPair { a: 1.0, rc: 1.0 }; 5]),
        Err(MdError::IncompletePairTable {
            n_species: 3,
            expected: 6,
            got: 5
        })
    ));
}

/// Through the pair loop of a scene: a binary LJ mixture on a jittered lattice (the neighbour
/// search sorts the particles, so slots no longer match ids), whose potential energy, virial
/// and forces must equal a brute-force O(N^2) sum that takes each pair's parameters from
/// single-species kernels. Tolerance: round-off of sums of ~10^4 terms, 1e-12 relative to the
/// sum of magnitudes.
#[test]
fn binary_mixture_in_a_scene_uses_each_pair_s_parameters() {
    let pairs = [
        LjPair {
            epsilon: 1.0,
            sigma: 1.0,
            rc: 2.5,
        },
        LjPair {
            epsilon: 1.7,
            sigma: 0.9,
            rc: 2.0,
        },
        LjPair {
            epsilon: 0.6,
            sigma: 1.2,
            rc: 3.0,
        },
    ];
    let a0 = 1.6;
    let rs = RandomSource::new(5);
    let stream = StreamId(1000);
    let pos: Vec<DVec3> = lattice::simple_cubic::<DVec3>([6, 6, 6], a0)
        .into_iter()
        .enumerate()
        .map(|(id, r)| {
            let mut g = rs.particle(stream, 0, id as u32);
            r + DVec3::from_fn(|_| (uniform(&mut g) - 0.5) * 0.3)
        })
        .collect();
    let n = pos.len();
    let species: Vec<u16> = (0..n).map(|i| ((i * 7 + i / 5) % 2) as u16).collect();
    let table = vec![
        Species {
            name: "A".into(),
            mass: 1.0,
        },
        Species {
            name: "B".into(),
            mass: 2.0,
        },
    ];
    let particles =
        Particles::new(table, pos.clone(), vec![DVec3::ZERO; n], species.clone()).unwrap();
    let bx = SimBox::periodic(DVec3::splat(6.0 * a0)).unwrap();
    for t in [Truncation::Truncated, Truncation::Shifted] {
        let terms: Vec<Box<dyn ForceTerm<DVec3>>> = vec![Box::new(
            PairTerm::new("LJ", LennardJones::new(2, &pairs, t).unwrap()).unwrap(),
        )];
        let mut scene = Scene::new(
            particles.clone(),
            bx,
            Effects {
                terms,
                modifiers: vec![],
            },
            Box::new(VelocityVerlet),
            SceneSettings {
                dt: 0.001,
                skin: 0.3,
                seed: 1,
            },
        )
        .unwrap();
        let obs = scene.observe();
        let p = scene.particles();
        assert_ne!(
            p.id,
            (0..n as u32).collect::<Vec<_>>(),
            "the neighbour search should have sorted the slots"
        );
        let singles: Vec<LennardJones> = pairs
            .iter()
            .map(|&q| LennardJones::single(q, t).unwrap())
            .collect();
        let mut force = vec![DVec3::ZERO; n];
        let (mut energy, mut e_scale, mut virial, mut w_scale) = (0.0, 0.0, 0.0, 0.0);
        let mut f_scale = vec![0.0; n];
        for i in 0..n {
            for j in i + 1..n {
                let d = bx.min_image(pos[i] - pos[j]);
                let r2 = d.norm2();
                let k = &singles[species[i] as usize + species[j] as usize];
                let fr = k.force_over_r(0, 0, r2);
                let u = k.energy(0, 0, r2);
                energy += u;
                e_scale += u.abs();
                virial += fr * r2;
                w_scale += (fr * r2).abs();
                force[i] += d * fr;
                force[j] -= d * fr;
                f_scale[i] += (d * fr).length();
                f_scale[j] += (d * fr).length();
            }
        }
        assert!(
            (obs.potential - energy).abs() <= 1e-12 * e_scale,
            "{t:?}: U {} vs brute {energy}",
            obs.potential
        );
        let w_scene = obs.pressure * 3.0 * bx.volume() - 2.0 * obs.kinetic;
        assert!(
            (w_scene - virial).abs() <= 1e-10 * w_scale,
            "{t:?}: W {w_scene} vs brute {virial}"
        );
        for (slot, &id) in p.id.iter().enumerate() {
            let (f, b) = (p.force[slot], force[id as usize]);
            assert!(
                (f - b).length() <= 1e-12 * f_scale[id as usize],
                "{t:?}: force on {id}: {f} vs {b}"
            );
        }
    }
}

fn morse_pair() -> impl Strategy<Value = MorsePair> {
    // From the soft wells of molecular fits (alpha r0 ~ 1) to the stiff metals (~4 to 6).
    (0.1f64..5.0, 0.5f64..4.0, 0.8f64..1.5, 1.5f64..3.0).prop_map(|(d0, alpha, r0, rc_over_r0)| {
        MorsePair {
            d0,
            alpha,
            r0,
            rc: rc_over_r0 * r0,
        }
    })
}

/// Morse reference terms at `r`: `(e, u(r), -u'(r), u'''(r))`, `e = exp(-alpha (r - r0))`.
fn morse_terms(p: &MorsePair, r: f64) -> (f64, f64, f64, f64) {
    let e = (-p.alpha * (r - p.r0)).exp();
    let u = p.d0 * (e * e - 2.0 * e);
    let force = 2.0 * p.alpha * p.d0 * (e * e - e);
    let third = p.d0 * p.alpha.powi(3) * (2.0 * e - 8.0 * e * e);
    (e, u, force, third)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    /// Morse, both truncations: `force_over_r * r = -du/dr` (finite difference and closed
    /// form), the shifted energy is the truncated one minus `u(rc)` with the same force, and
    /// both vanish at and beyond the cutoff.
    #[test]
    fn morse_force_is_minus_energy_gradient(p in morse_pair(), t in truncation(), frac in 0.0f64..1.0, beyond in 0.0f64..3.0) {
        let k = Morse::new(1, &[p], t).unwrap();
        let r = r_in(0.7 * p.r0, p.rc, frac);
        let h = REL_H * r;
        let (e, u, force, third) = morse_terms(&p, r);
        let (_, u_rc, _, _) = morse_terms(&p, p.rc);
        let shift = if t == Truncation::Shifted { u_rc.abs() } else { 0.0 };
        let magnitudes = p.d0 * (e * e + 2.0 * e) * (1.0 + 2.0 * p.alpha * r) + shift;
        let got = k.force_over_r(0, 0, r * r) * r;
        let fd = fd_force(&k, 0, 0, r, h);
        let tol = tolerance(magnitudes, force, third, r, h);
        prop_assert!((got - fd).abs() <= tol, "r = {r}: F r = {got}, -dE/dr (FD) = {fd}, tol {tol}");
        prop_assert!((got - force).abs() <= tol, "r = {r}: F r = {got}, analytic {force}");

        let other = match t { Truncation::Truncated => Truncation::Shifted, Truncation::Shifted => Truncation::Truncated };
        let k2 = Morse::new(1, &[p], other).unwrap();
        prop_assert_eq!(k.force_over_r(0, 0, r * r), k2.force_over_r(0, 0, r * r));
        let (e_trunc, e_shift) = match t {
            Truncation::Truncated => (k.energy(0, 0, r * r), k2.energy(0, 0, r * r)),
            Truncation::Shifted => (k2.energy(0, 0, r * r), k.energy(0, 0, r * r)),
        };
        let e_tol = 16.0 * EPS * (magnitudes + u_rc.abs() * (1.0 + 2.0 * p.alpha * p.rc));
        prop_assert!((e_trunc - e_shift - u_rc).abs() <= e_tol, "shift {} vs u(rc) {u_rc}", e_trunc - e_shift);
        prop_assert!((e_trunc - u).abs() <= e_tol, "u(r) = {e_trunc}, analytic {u}");

        let rc2 = p.rc * p.rc;
        for r2 in [rc2, rc2 * (1.0 + beyond), 1e6 * rc2] {
            prop_assert_eq!(k.energy(0, 0, r2), 0.0);
            prop_assert_eq!(k.force_over_r(0, 0, r2), 0.0);
        }
    }
}

/// A refused Morse parameter names its pair (by index in the list given) and the parameter.
#[test]
fn morse_names_the_refused_pair() {
    let good = MorsePair {
        d0: 1.0,
        alpha: 2.0,
        r0: 1.0,
        rc: 2.5,
    };
    let bad = MorsePair {
        alpha: -1.0,
        ..good
    };
    let err = Morse::new(2, &[good, good, bad], Truncation::Shifted).unwrap_err();
    let MdError::Pair { index, source } = &err else {
        panic!("not a pair error: {err}");
    };
    assert_eq!(*index, 2);
    assert_eq!(
        **source,
        MdError::NotPositive {
            what: "alpha",
            value: -1.0
        }
    );
    assert!(matches!(
        Morse::new(2, &[good, good], Truncation::Shifted),
        Err(MdError::IncompletePairTable {
            n_species: 2,
            expected: 3,
            got: 2
        })
    ));
}
