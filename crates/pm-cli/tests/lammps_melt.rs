//! The LJ melt (`scenarios/lj_melt.ron`) side by side with LAMMPS running the same input
//! (`../shared/bench/lammps-lj.in`: fcc at rho* = 0.8442, 32000 atoms, T* = 1.44, lj/cut 2.5,
//! NVE, dt = 0.005, 100 steps).
//!
//! Reference: LAMMPS 22 Jul 2025 (PyPI wheel), run on this project's machine, thermo output:
//!   step 0:   Temp 1.44       E_pair -6.7733681  TotEng -4.6134356  Press -5.0197073
//!   step 100: Temp 0.7574531  E_pair -5.7585055  TotEng -4.6223613  Press  0.20726105
//! (per particle for energies; one run, one seed).
//!
//! Step 0 is deterministic (a perfect lattice and a kinetic energy fixed by the temperature),
//! so it must agree to the 8 digits LAMMPS prints (its pressure is `(dof T + W) / (3 V)`, the
//! same formula as ours). Step 100 depends on the random initial velocities (LAMMPS's generator
//! differs from ours), so it is compared statistically: our runs with several seeds give a
//! mean and a seed-to-seed standard deviation `s`; LAMMPS's single run has the same spread,
//! so the difference of the means must lie within `4 sqrt(s^2 / n + s^2)`.

use pm_cli::load_str;
use pmcore::{DVec3, Observables, Observer, ObserverError, Particles};
use std::sync::{Arc, Mutex};

struct Capture(Arc<Mutex<Vec<Observables>>>);

impl Observer<DVec3> for Capture {
    fn every(&self) -> u64 {
        100
    }
    fn observe(&mut self, obs: &Observables, _: &Particles<DVec3>) -> Result<(), ObserverError> {
        self.0.lock().unwrap().push(obs.clone());
        Ok(())
    }
}

/// (T, E_pair/N, E_total/N, P) at steps 0 and 100 for one seed.
fn melt(seed: u64) -> [[f64; 4]; 2] {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/lj_melt.ron");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("seed: 87287", &format!("seed: {seed}"));
    let loaded = load_str(&text, "lj_melt").unwrap();
    let samples = Arc::new(Mutex::new(Vec::new()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| {
        let mut scene = pm_cli::build::build_scene::<DVec3>(loaded.checked()).unwrap();
        scene.add_observer(Box::new(Capture(samples.clone())));
        scene.observe_now().unwrap();
        for _ in 0..100 {
            scene.step().unwrap();
        }
    });
    let n = 32000.0;
    let s = samples.lock().unwrap();
    assert_eq!(s.iter().map(|o| o.step).collect::<Vec<_>>(), [0, 100]);
    let row = |o: &Observables| [o.temperature, o.potential / n, o.total() / n, o.pressure];
    [row(&s[0]), row(&s[1])]
}

#[test]
fn lj_melt_agrees_with_lammps() {
    let lammps0 = [1.44, -6.7733681, -4.6134356, -5.0197073];
    let lammps100 = [0.7574531, -5.7585055, -4.6223613, 0.20726105];
    let names = ["temperature", "E_pair/N", "E_total/N", "pressure"];
    let runs: Vec<[[f64; 4]; 2]> = [87287, 1, 2, 3].into_iter().map(melt).collect();

    // Step 0: LAMMPS prints 8 significant digits.
    let expected0 = lammps0;
    for k in 0..4 {
        let ours = runs[0][0][k];
        assert!(
            (ours - expected0[k]).abs() < 2e-7 * expected0[k].abs().max(1.0),
            "step 0 {}: ours {ours}, LAMMPS {}",
            names[k],
            expected0[k]
        );
    }

    // Step 100: statistical.
    let n = runs.len() as f64;
    for k in 0..4 {
        let xs: Vec<f64> = runs.iter().map(|r| r[1][k]).collect();
        let mean = xs.iter().sum::<f64>() / n;
        let s = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let tol = 4.0 * (s * s / n + s * s).sqrt();
        eprintln!(
            "step 100 {}: ours {mean:.6} (seed sd {s:.2e}), LAMMPS {}",
            names[k], lammps100[k]
        );
        assert!(
            (mean - lammps100[k]).abs() < tol,
            "step 100 {}: ours {mean} (seed sd {s}), LAMMPS {}, tolerance {tol}",
            names[k],
            lammps100[k]
        );
    }
}
