//! NVE velocity Verlet on a Lennard-Jones liquid: the energy error scales as dt^2, does not
//! drift beyond the random walk the cutoff causes, and total momentum is conserved to round-off.
//!
//! System: 3D fcc 4x4x4 cells = 256 particles at rho = 0.8, LJ truncated and shifted at
//! rc = 2.5 (continuous energy; the force still jumps by |u'(rc)| = 0.039 at rc), equilibrated
//! at T = 1.0 with an Andersen thermostat before the thermostat is removed.
//!
//! References:
//! - Velocity Verlet (Swope et al. 1982) is symplectic and second order: the total energy
//!   oscillates about a conserved shadow energy with an amplitude proportional to dt^2
//!   (Hairer, Lubich and Wanner, "Geometric numerical integration", ch. IX). Halving dt over
//!   the same simulated time divides the RMS energy fluctuation by 4.
//! - The force jump at rc adds, each time a pair crosses the cutoff at a uniformly random phase
//!   of the step, an energy error of zero mean and RMS `|dF| dt sqrt(<v_r^3>/<|v_r|>) / sqrt(12)`
//!   (the half kicks average the two forces instead of weighting them by the time spent on each
//!   side). With `<v_r^3>/<|v_r|> = 4 kT / m` for the flux-weighted radial speed, `nu_c =
//!   (1/2) rho 4 pi rc^2 g(rc) <|v_r|>` crossings per particle and time and `g(rc) ~ 1`, the
//!   energy per particle random-walks with standard deviation
//!   `sigma_rw(t) = |dF| dt sqrt(nu_c t / (3 N))` (1.2e-4 per particle after 8 time units at
//!   dt = 0.005). That is the only drift allowed.
//!
//! Cost: ~7200 steps of 256 particles over the two tests (equilibration included), about 1.5 s
//! wall with the two tests in parallel.

mod common;

use common::*;
use pm_md::{Andersen, Truncation};
use pmcore::{
    DVec3, Effects, ForceTerm, PairKernel, PairTerm, Scene, SceneSettings, SimBox, VelocityVerlet,
};

const RHO: f64 = 0.8;
const KT: f64 = 1.0;
const RC: f64 = 2.5;
const DT: f64 = 0.005;
const SKIN: f64 = 0.3;

struct State {
    pos: Vec<DVec3>,
    vel: Vec<DVec3>,
    bx: SimBox<DVec3>,
}

/// Independent equilibrated states at T = 1: an Andersen run (collision rate 5 per particle
/// and unit time), sampled every 2 time units after 5 units of equilibration; the total momentum
/// of each state is then removed.
fn states(count: usize) -> Vec<State> {
    let spec = LiquidSpec {
        cells: [4, 4, 4],
        rho: RHO,
        kt0: KT,
        rc: RC,
        truncation: Truncation::Shifted,
        dt: DT,
        skin: SKIN,
        seed: 7,
    };
    let mut scene = liquid::<DVec3>(&spec, vec![Box::new(Andersen::new(KT, 5.0).unwrap())]);
    run(&mut scene, 1000);
    let mut out = Vec::new();
    for k in 0..count {
        if k > 0 {
            run(&mut scene, 400);
        }
        let (pos, mut vel) = state_by_id(scene.particles());
        let v_cm = vel.iter().fold(DVec3::ZERO, |a, &v| a + v) / vel.len() as f64;
        for v in &mut vel {
            *v -= v_cm;
        }
        out.push(State {
            pos,
            vel,
            bx: scene.system.bx,
        });
    }
    out
}

/// Total energy and momentum samples every 0.01 time units of an NVE run of `span` at `dt`.
fn nve(
    s: &State,
    truncation: Truncation,
    dt: f64,
    span: f64,
) -> (Vec<f64>, Vec<[f64; 3]>, Vec<f64>) {
    let terms: Vec<Box<dyn ForceTerm<DVec3>>> =
        vec![Box::new(PairTerm::new("LJ", lj(RC, truncation)).unwrap())];
    let mut scene = Scene::new(
        unit_particles(s.pos.clone(), s.vel.clone()),
        s.bx,
        Effects {
            terms,
            modifiers: vec![],
        },
        Box::new(VelocityVerlet),
        SceneSettings {
            dt,
            skin: SKIN,
            seed: 1,
        },
    )
    .unwrap();
    assert!(scene.momentum_conserved());
    let every = (0.01 / dt).round() as u64;
    let samples = record(&mut scene, every, (span / dt).round() as u64);
    (
        samples.iter().map(|o| o.total()).collect(),
        samples.iter().map(|o| o.momentum).collect(),
        samples.iter().map(|o| o.temperature).collect(),
    )
}

/// RMS deviation of the total energy from its mean over the run (the fluctuation about the
/// shadow energy; the mean removes the arbitrary offset of the starting point).
fn rms_fluctuation(e: &[f64]) -> f64 {
    let m = mean(e);
    (e.iter().map(|x| (x - m).powi(2)).sum::<f64>() / e.len() as f64).sqrt()
}

/// dt^2 scaling. Span 1 time unit (200 and 400 steps), from 3 independent states.
///
/// Expected ratio 4. Its spread, measured over independent starting states while writing
/// this test, is ~0.1 (ratios 3.82-4.17 for spans of 0.5-2 time units); the O(dt^4) part of
/// the error moves it by a few per cent, the cutoff's random walk (which scales as dt, and
/// lowers the ratio) is below 10% of the fluctuation over one time unit. The accepted band
/// [3, 5] is several times that spread, and excludes a first-order error (ratio 2), the
/// energy jumps of an unshifted cutoff (ratio ~1, checked below as a control) and a
/// fourth-order scheme (16).
#[test]
fn energy_fluctuation_scales_as_dt_squared() {
    let n = 256.0;
    let all = states(3);
    let mut ratios = Vec::new();
    for (k, s) in all.iter().enumerate() {
        let (coarse, p1, _) = nve(s, Truncation::Shifted, DT, 1.0);
        let (fine, p2, _) = nve(s, Truncation::Shifted, 0.5 * DT, 1.0);
        assert_eq!(coarse.len(), fine.len());
        let (ec, ef) = (rms_fluctuation(&coarse) / n, rms_fluctuation(&fine) / n);
        let ratio = ec / ef;
        eprintln!(
            "state {k}: RMS energy fluctuation per particle {ec:.3e} (dt = {DT}), {ef:.3e} (dt/2): ratio {ratio:.3}"
        );
        assert!(
            (3.0..=5.0).contains(&ratio),
            "state {k}: ratio {ratio} outside [3, 5]"
        );
        ratios.push(ratio);
        // Momentum: pair forces are exactly antisymmetric, so only round-off remains: the
        // sum of 256 momenta of size ~1 carries ~1e-14, accumulated over 400 steps it stays
        // far below 1e-10; any asymmetric pair force would show at ~1e-3.
        for p in p1.iter().chain(&p2) {
            assert!(p.iter().all(|c| c.abs() < 1e-10), "total momentum {p:?}");
        }
    }
    let m = mean(&ratios);
    eprintln!(
        "mean ratio {m:.3} +- {:.3} (3 states)",
        std_dev(&ratios) / 3f64.sqrt()
    );

    // Control: with an unshifted cutoff the energy jumps by u(rc) whenever a pair crosses rc,
    // independently of dt, so the same measurement gives a ratio near 1 (0.99-1.07 measured):
    // the test above can tell a smooth energy from a broken one.
    let s = &all[0];
    let (coarse, _, _) = nve(s, Truncation::Truncated, DT, 1.0);
    let (fine, _, _) = nve(s, Truncation::Truncated, 0.5 * DT, 1.0);
    let control = rms_fluctuation(&coarse) / rms_fluctuation(&fine);
    eprintln!("control (unshifted cutoff): ratio {control:.3}");
    assert!(
        control < 2.0,
        "unshifted cutoff: ratio {control}, expected ~1"
    );
}

/// No secular drift: over 10 time units (2000 steps at dt = 0.005) the mean energy of the last
/// 2 time units may differ from that of the first 2 by no more than 4 standard deviations of
/// the expected random walk from the force jump at rc (see the module docs) combined with the
/// block-averaged standard errors of the two window means.
#[test]
fn energy_does_not_drift() {
    let s = &states(1)[0];
    let n = s.pos.len() as f64;
    let (e, p, t) = nve(s, Truncation::Shifted, DT, 10.0);
    let w = 200; // samples in 2 time units
    let (first, se_first) = mean_se(&e[..w], 10);
    let (last, se_last) = mean_se(&e[e.len() - w..], 10);
    let drift = (last - first) / n;

    let kernel = lj(RC, Truncation::Shifted);
    let jump = kernel.force_over_r(0, 0, RC * RC * (1.0 - 1e-12)) * RC;
    let elapsed = 8.0; // between the window centres
    let sigma_rw = cutoff_random_walk(jump, DT, RHO, RC, mean(&t), n, elapsed) / n;
    let sigma = (sigma_rw.powi(2) + ((se_first.powi(2) + se_last.powi(2)) / (n * n))).sqrt();
    eprintln!(
        "drift per particle over 8 time units: {drift:.3e}; expected spread {sigma:.3e} (cutoff random walk {sigma_rw:.3e}, \
         window SEs {:.1e} {:.1e}); RMS fluctuation {:.3e}; |dF(rc)| = {:.4}",
        se_first / n,
        se_last / n,
        rms_fluctuation(&e) / n,
        jump.abs()
    );
    assert!(
        drift.abs() <= 4.0 * sigma,
        "energy drift {drift:.3e} per particle exceeds 4 x {sigma:.3e}"
    );
    for q in &p {
        assert!(q.iter().all(|c| c.abs() < 1e-10), "total momentum {q:?}");
    }
}
