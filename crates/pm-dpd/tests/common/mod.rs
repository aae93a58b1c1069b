//! Shared helpers of the pm-dpd integration tests: scene builders for the standard DPD fluid,
//! an independent brute-force evaluation of the DPD pair forces (physics.md section 4) and
//! block averaging (samples are recorded by `pmcore::Recorder`).
#![allow(dead_code)]

use pm_dpd::{Dpd, DpdPair};
use pmcore::random::{normal, streams, uniform};
use pmcore::{
    Effects, ForceTerm, GrootWarren, Integrator, Particles, RandomSource, Scene, SceneSettings,
    SimBox, Vector, lattice, observables,
};

// Each test binary uses a part of this module (hence the allowances).
#[allow(unused_imports)]
pub use pm_testkit::{TEST_STREAM, normal_vector, particles};

/// The standard Groot-Warren pair: a = 25, gamma = 4.5, rc = 1.
pub const GW_PAIR: DpdPair = DpdPair {
    a: 25.0,
    gamma: 4.5,
    rc: 1.0,
};

/// The standard DPD fluid start: `n` unit-mass particles uniformly at random in a periodic
/// box of edge `l`, Maxwell-Boltzmann velocities at `kt` with `D N - D` degrees of freedom
/// (as LAMMPS's `create_atoms random` + `velocity create`).
pub fn random_fluid<V: Vector>(n: usize, l: f64, kt: f64, seed: u64) -> (Particles<V>, SimBox<V>) {
    let lengths = V::splat(l);
    let rs = RandomSource::new(seed);
    let pos = lattice::random_uniform::<V>(n, lengths, &rs);
    let dof = observables::degrees_of_freedom(V::DIM, n, true);
    let vel = lattice::maxwell_boltzmann::<V>(&vec![1.0; n], kt, dof, &rs);
    (
        particles(pos, vel, vec![0; n], 1),
        SimBox::periodic(lengths).unwrap(),
    )
}

/// A uniform point in the ball of radius `radius` around `centre` (rejection sampling).
pub fn point_in_ball<V: Vector>(rs: &RandomSource, id: u32, centre: V, radius: f64) -> V {
    let mut g = rs.particle(TEST_STREAM, 1, id);
    loop {
        let x = V::from_fn(|_| 2.0 * uniform(&mut g) - 1.0);
        if x.norm2() <= 1.0 {
            return centre + x * radius;
        }
    }
}

/// A one-species DPD term with the standard pair at `kt`.
pub fn standard_dpd(kt: f64) -> Dpd {
    Dpd::new(1, &[GW_PAIR], kt, None).expect("valid DPD parameters")
}

/// A scene with the given force terms and integrator.
pub fn scene_with<V: Vector>(
    p: Particles<V>,
    bx: SimBox<V>,
    terms: Vec<Box<dyn ForceTerm<V>>>,
    integrator: Box<dyn Integrator<V>>,
    dt: f64,
    seed: u64,
) -> Scene<V> {
    Scene::new(
        p,
        bx,
        Effects {
            terms,
            modifiers: Vec::new(),
        },
        integrator,
        SceneSettings {
            dt,
            skin: 0.3,
            seed,
        },
    )
    .expect("valid scene")
}

/// A scene with one DPD term.
pub fn dpd_scene<V: Vector>(
    p: Particles<V>,
    bx: SimBox<V>,
    dpd: Dpd,
    integrator: Box<dyn Integrator<V>>,
    dt: f64,
    seed: u64,
) -> Scene<V> {
    scene_with(p, bx, vec![Box::new(dpd)], integrator, dt, seed)
}

/// The Groot-Warren integrator.
pub fn groot_warren<V: Vector>(lambda: f64) -> Box<dyn Integrator<V>> {
    Box::new(GrootWarren::<V>::new(lambda).expect("lambda in [0, 1]"))
}

/// The forces of the last evaluation, by particle id.
pub fn forces_by_id<V: Vector>(p: &Particles<V>) -> Vec<V> {
    p.slots_by_id()
        .iter()
        .map(|&s| p.force[s as usize])
        .collect()
}

/// Brute-force O(N^2) DPD forces, written from physics.md section 4 independently of the
/// crate: `f_ij = [a w - gamma w^2 (e . v_ij) + sigma w theta_ij / sqrt(dt)] e`,
/// `w = 1 - r/rc`, `sigma = sqrt(2 gamma kT)`, `theta_ij` from the pair stream of the ids.
pub struct BruteDpd<V: Vector> {
    /// Force per slot.
    pub force: Vec<V>,
    /// `sum_j |f_ij|` per slot, the scale of the round-off of a force.
    pub scale: Vec<f64>,
    /// Pairs with `0 < r < rc` of their species pair.
    pub pairs: u64,
    /// Conservative energy `sum a rc w^2 / 2`.
    pub energy: f64,
    /// Conservative virial `sum r f^C`.
    pub virial: f64,
}

/// `pairs` in the order of [`Dpd::new`]; `step` and `seed` key the noise.
#[allow(clippy::too_many_arguments)]
pub fn brute_dpd<V: Vector>(
    p: &Particles<V>,
    bx: &SimBox<V>,
    n_species: usize,
    pairs: &[DpdPair],
    kt: f64,
    dt: f64,
    step: u64,
    seed: u64,
) -> BruteDpd<V> {
    let rs = RandomSource::new(seed);
    let param = |a: u16, b: u16| {
        let (a, b) = (a.min(b) as usize, a.max(b) as usize);
        pairs[a * n_species - a * (a + 1) / 2 + b]
    };
    let n = p.len();
    let mut out = BruteDpd {
        force: vec![V::ZERO; n],
        scale: vec![0.0; n],
        pairs: 0,
        energy: 0.0,
        virial: 0.0,
    };
    for i in 0..n {
        for j in i + 1..n {
            let q = param(p.species[i], p.species[j]);
            let d = bx.min_image(p.pos[i] - p.pos[j]);
            let r = d.norm2().sqrt();
            if r >= q.rc || r == 0.0 {
                continue;
            }
            let e = d * (1.0 / r);
            let w = 1.0 - r / q.rc;
            let theta = normal(&mut rs.pair(streams::DPD_PAIR, step, p.id[i], p.id[j]));
            let sigma = (2.0 * q.gamma * kt).sqrt();
            let fc = q.a * w;
            let fd = -q.gamma * w * w * e.dot(p.vel[i] - p.vel[j]);
            let fr = sigma * w * theta / dt.sqrt();
            let f = e * (fc + fd + fr);
            out.force[i] += f;
            out.force[j] -= f;
            let m = fc.abs() + fd.abs() + fr.abs();
            out.scale[i] += m;
            out.scale[j] += m;
            out.pairs += 1;
            out.energy += 0.5 * q.a * q.rc * w * w;
            out.virial += fc * r;
        }
    }
    out
}

// Not every test binary that includes this module uses it (as `dead_code` above).
#[allow(unused_imports)]
pub use pm_analysis::stats::block_mean;
