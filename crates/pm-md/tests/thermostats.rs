//! Thermostats drive a Lennard-Jones liquid started at another temperature to their target,
//! and sample (or, for Berendsen, fail to sample) the canonical kinetic-energy fluctuations.
//!
//! System: 3D fcc 4x4x4 cells = 256 unit-mass particles at rho = 0.8, LJ truncated and shifted
//! at rc = 2.5, dt = 0.005, target kT = 1.0 (a dense liquid; the lattice melts within the
//! equilibration).
//!
//! References:
//! - Mean kinetic temperature `<2K / N_f> = kT` for any thermostat whose stationary state has
//!   the target's kinetic temperature (equipartition). For Berendsen the rescaling changes K by
//!   exactly `(dt / tau) (N_f kT / 2 - K)` per step, so its stationary mean is also `N_f kT / 2`.
//! - Canonical ensemble: K is a sum of N_f independent quadratic terms, Gamma distributed with
//!   `var(K) / <K>^2 = 2 / N_f` (e.g. Frenkel and Smit, ch. 6). `N_f = D N` for Andersen (it does
//!   not conserve momentum), `D N - D` for a Nose-Hoover chain (total momentum stays zero).
//! - Berendsen (1984) interpolates between an isokinetic (tau -> 0) and a microcanonical
//!   (tau -> infinity) kinetic energy; the microcanonical fluctuations are already smaller,
//!   `var_NVE / var_NVT = 1 - D k / (2 c_V)` (Lebowitz, Percus and Verlet 1967), about 0.4 here
//!   with `c_V ~ 2.5 k` per particle. So Berendsen's relative variance lies clearly below
//!   `2 / N_f`: we require less than half of it.
//! - Nose-Hoover chain: `H' = K + U + reservoir` is conserved by the dynamics (Martyna, Klein
//!   and Tuckerman 1992); velocity Verlet keeps it to its dt^2 fluctuation (~2e-4 per particle
//!   at dt = 0.005, ~0.05 in total) plus the random walk of the force jump at rc (~0.08 in
//!   total over the production, see nve.rs), while K fluctuates by `<K> sqrt(2 / N_f)` ~ 20.
//!
//! Errors: block averaging (Flyvbjerg and Petersen 1989) over 20 blocks of the production
//! part, each block 1-3 time units long, much longer than the ~0.1-0.3 correlation time of K
//! under these couplings. The variance's error comes from the spread of the per-block mean
//! squared deviations. Tolerances: 4 standard errors.
//!
//! Cost: 9000 + 4600 + 13000 steps of 256 particles, about 7 s wall (the three tests run in
//! parallel).

mod common;

use common::*;
use pm_md::{Andersen, Berendsen, NoseHooverChain, Truncation};
use pmcore::{DVec3, Modifier, Observables, PairKernel};

const KT: f64 = 1.0;
const DT: f64 = 0.005;
const BLOCKS: usize = 20;

fn spec(kt0: f64, seed: u64) -> LiquidSpec {
    LiquidSpec {
        cells: [4, 4, 4],
        rho: 0.8,
        kt0,
        rc: 2.5,
        truncation: Truncation::Shifted,
        dt: DT,
        skin: 0.3,
        seed,
    }
}

/// Samples every 5 steps of an equilibration of `eq` steps and a production of `prod` steps;
/// returns (all samples, index of the first production sample, N_f).
fn thermostatted(
    kt0: f64,
    seed: u64,
    m: Box<dyn Modifier<DVec3>>,
    eq: u64,
    prod: u64,
) -> (Vec<Observables>, usize, f64) {
    let mut scene = liquid::<DVec3>(&spec(kt0, seed), vec![m]);
    let s = record(&mut scene, 5, eq + prod);
    assert_eq!(s.len() as u64, (eq + prod) / 5 + 1);
    (s, (eq / 5) as usize + 1, scene.system.dof)
}

struct Stats {
    t: (f64, f64),
    /// `var(K) / <K>^2` divided by `2 / N_f`, and its standard error.
    ratio: (f64, f64),
}

fn stats(name: &str, prod: &[Observables], dof: f64, t0: f64) -> Stats {
    let t: Vec<f64> = prod.iter().map(|o| o.temperature).collect();
    let k: Vec<f64> = prod.iter().map(|o| o.kinetic).collect();
    let (tm, tse) = mean_se(&t, BLOCKS);
    let (var, var_se) = variance_se(&k, BLOCKS);
    let km = mean(&k);
    let canonical = 2.0 / dof;
    let ratio = (var / (km * km) / canonical, var_se / (km * km) / canonical);
    eprintln!(
        "{name}: start T {t0:.3}; <T> = {tm:.4} +- {tse:.4} (target {KT}); var(K)/<K>^2 = {:.3e} +- {:.1e}, 2/N_f = {canonical:.3e} \
         (N_f = {dof}): ratio {:.3} +- {:.3}",
        var / (km * km),
        var_se / (km * km),
        ratio.0,
        ratio.1
    );
    Stats {
        t: (tm, tse),
        ratio,
    }
}

fn assert_temperature(name: &str, s: &Stats) {
    let (tm, tse) = s.t;
    assert!(
        (tm - KT).abs() <= 4.0 * tse,
        "{name}: <T> = {tm} +- {tse}, target {KT}"
    );
}

/// Andersen, collision rate 10 per particle and time unit, started at T = 2.
#[test]
fn andersen_reaches_kt_with_canonical_fluctuations() {
    let (s, start, dof) = thermostatted(
        2.0,
        3,
        Box::new(Andersen::new(KT, 10.0).unwrap()),
        1000,
        8000,
    );
    assert_eq!(dof, 3.0 * 256.0);
    let st = stats("Andersen", &s[start..], dof, s[0].temperature);
    assert_temperature("Andersen", &st);
    let (r, se) = st.ratio;
    assert!(
        (r - 1.0).abs() <= 4.0 * se,
        "Andersen: var(K)/<K>^2 is {r} +- {se} times 2/N_f, expected 1"
    );
}

/// Nose-Hoover chain of 3, tau = 0.1, started at T = 0.5.
#[test]
fn nose_hoover_chain_reaches_kt_with_canonical_fluctuations_and_conserves_h() {
    let (s, start, dof) = thermostatted(
        0.5,
        4,
        Box::new(NoseHooverChain::new(KT, 0.1, 3).unwrap()),
        1000,
        12000,
    );
    assert_eq!(dof, 3.0 * 256.0 - 3.0);
    let st = stats("Nose-Hoover chain", &s[start..], dof, s[0].temperature);
    assert_temperature("Nose-Hoover chain", &st);
    let (r, se) = st.ratio;
    assert!(
        (r - 1.0).abs() <= 4.0 * se,
        "Nose-Hoover chain: var(K)/<K>^2 is {r} +- {se} times 2/N_f, expected 1"
    );

    // Conserved quantity. Production: the mean of H' over the last 10% may differ from that
    // over the first 10% by 4 standard deviations of the random walk from the force jump at
    // rc (nve.rs; 0.08 over the 54 time units between the window centres) combined with the
    // window means' block errors; that bound is under 2% of sd(K).
    let prod = &s[start..];
    let h: Vec<f64> = prod.iter().map(|o| o.total() + o.reservoir).collect();
    let k: Vec<f64> = prod.iter().map(|o| o.kinetic).collect();
    let sd_k = std_dev(&k);
    let w = h.len() / 10;
    let (first, se_first) = mean_se(&h[..w], 10);
    let (last, se_last) = mean_se(&h[h.len() - w..], 10);
    let drift = last - first;
    let jump = lj(2.5, Truncation::Shifted).force_over_r(0, 0, 2.5 * 2.5 * (1.0 - 1e-12)) * 2.5;
    let elapsed = (prod[prod.len() - w / 2].time - prod[w / 2].time).abs();
    let sigma_rw = cutoff_random_walk(jump, DT, 0.8, 2.5, KT, 256.0, elapsed);
    let bound = 4.0 * (sigma_rw.powi(2) + se_first.powi(2) + se_last.powi(2)).sqrt();
    // Whole run, equilibration included (the reservoir takes up the heat that brings T from
    // 0.5 to 1 and the thermostat is far from equilibrium at first, so its splitting error is
    // largest then): max |H' - H'(0)| was 0.35-0.49 over 5 seeds while writing this test. The
    // bound, 5% of sd(K), is an engineering bound ~2x that; a reservoir term missing or of the
    // wrong sign would be off by the heat exchanged, ~470.
    let h_all: Vec<f64> = s.iter().map(|o| o.total() + o.reservoir).collect();
    let max_dev = h_all
        .iter()
        .map(|x| (x - h_all[0]).abs())
        .fold(0.0, f64::max);
    let heat = s[s.len() - 1].reservoir - s[0].reservoir;
    eprintln!(
        "Nose-Hoover chain: production H' drift {drift:.3e} (bound {bound:.3e}, cutoff random walk {sigma_rw:.3e}); \
         whole run max |H' - H'(0)| {max_dev:.3e}; sd(K) {sd_k:.3}; heat into reservoir {heat:.1}"
    );
    assert!(
        drift.abs() <= bound,
        "H' drifted by {drift}, more than {bound}"
    );
    assert!(
        bound <= 0.02 * sd_k,
        "the drift bound {bound} should be far below sd(K) = {sd_k}"
    );
    assert!(
        max_dev <= 0.05 * sd_k,
        "H' moved by {max_dev}, more than 5% of sd(K) = {sd_k}"
    );
    // The thermostat did work: the reservoir changed by much more than the bounds above.
    assert!(
        heat.abs() > 10.0 * sd_k,
        "reservoir energy changed by only {heat}"
    );
    for o in &s {
        assert!(
            o.momentum.iter().all(|c| c.abs() < 1e-10),
            "momentum {:?}",
            o.momentum
        );
    }
}

/// Berendsen, tau = 0.1, started at T = 2.
#[test]
fn berendsen_reaches_kt_and_suppresses_fluctuations() {
    let (s, start, dof) = thermostatted(
        2.0,
        5,
        Box::new(Berendsen::new(KT, 0.1).unwrap()),
        600,
        4000,
    );
    assert_eq!(dof, 3.0 * 256.0 - 3.0);
    let st = stats("Berendsen", &s[start..], dof, s[0].temperature);
    assert_temperature("Berendsen", &st);
    let (r, se) = st.ratio;
    assert!(
        r + 4.0 * se < 0.5,
        "Berendsen: var(K)/<K>^2 is {r} +- {se} times 2/N_f, expected clearly below 1 (< 0.5)"
    );
}
