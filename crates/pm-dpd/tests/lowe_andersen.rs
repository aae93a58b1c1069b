//! Lowe-Andersen keeps the kinetic temperature at its target for every time step it is run
//! at (Lowe 1999), and conserves momentum.
//!
//! System: the standard fluid's conservative force (a = 25, rc = 1, rho = 3; `Dpd` with
//! gamma = 0, so no DPD noise) in 3D, 1536 particles, collision rate 4.5, velocity Verlet,
//! dt = 0.01, 0.03, 0.05, the same simulated time (30 units after 5 of warm-up). Reference:
//! kT = 1 exactly. Error: block averages (10 blocks of 3 time units, several times the
//! temperature's correlation time); tolerance 4 standard errors.

mod common;

use common::{block_mean, random_fluid};
use pm_dpd::{Dpd, DpdPair, LoweAndersen};
use pmcore::Recorder;
use pmcore::{DVec3, Effects, Scene, SceneSettings, VelocityVerlet};

fn run(dt: f64) -> (f64, f64, f64) {
    let (p, bx) = random_fluid::<DVec3>(1536, 8.0, 1.0, 21);
    let conservative = Dpd::new(
        1,
        &[DpdPair {
            a: 25.0,
            gamma: 0.0,
            rc: 1.0,
        }],
        1.0,
        None,
    )
    .unwrap();
    let thermostat = LoweAndersen::new(1.0, 4.5, 1.0).unwrap();
    thermostat.check_time_step(dt).unwrap();
    let effects = Effects {
        terms: vec![Box::new(conservative)],
        modifiers: vec![Box::new(thermostat)],
    };
    // Skin 0.4: at dt = 0.05 the fastest particles move more than 0.3 in a step now and then.
    let mut scene = Scene::new(
        p,
        bx,
        effects,
        Box::new(VelocityVerlet),
        SceneSettings {
            dt,
            skin: 0.4,
            seed: 3,
        },
    )
    .unwrap();
    let every = (0.1 / dt).round() as u64;
    let (rec, samples) = Recorder::new(every);
    let warm = (5.0 / dt).round() as u64;
    let total = warm + (30.0 / dt).round() as u64;
    scene.add_observer(Box::new(rec));
    for _ in 0..total {
        scene.step().unwrap();
    }
    let s = samples.lock().unwrap();
    let t: Vec<f64> = s
        .iter()
        .filter(|o| o.step > warm)
        .map(|o| o.temperature)
        .collect();
    let p_max = s
        .iter()
        .map(|o| o.momentum.iter().map(|x| x.abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    let (mean, se) = block_mean(&t, 10);
    (mean, se, p_max)
}

#[test]
fn temperature_is_at_target_for_every_dt() {
    let results: Vec<(f64, (f64, f64, f64))> = [0.01, 0.03, 0.05]
        .into_iter()
        .map(|dt| (dt, run(dt)))
        .collect();
    for (dt, (t, se, p_max)) in results {
        eprintln!("dt = {dt}: T = {t:.5} +- {se:.5}, max |P| = {p_max:.2e}");
        assert!(
            (t - 1.0).abs() < 4.0 * se,
            "dt = {dt}: T = {t} +- {se}, target 1"
        );
        assert!(p_max < 1e-10 * 1536.0, "dt = {dt}: momentum {p_max}");
    }
}
