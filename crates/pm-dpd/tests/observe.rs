//! `Scene::observe()` between samples: it reports the state of the step just taken (not the
//! energy and virial of the last sampled step), and calling it leaves the run bitwise
//! unchanged (its evaluation runs on a copy; the DPD noise is counter-based by step).

mod common;

use common::{random_fluid, scene_with, standard_dpd};
use pm_testkit::Fingerprint;
use pmcore::{DVec3, GrootWarren, Recorder, Scene};

/// The Groot-Warren fluid: rho = 3, kT = 1, a = 25, gamma = 4.5, lambda = 0.65, dt = 0.04.
fn fluid() -> Scene<DVec3> {
    let (p, bx) = random_fluid::<DVec3>(648, 6.0, 1.0, 7);
    let gw = GrootWarren::new(0.65).unwrap();
    scene_with(
        p,
        bx,
        vec![Box::new(standard_dpd(1.0))],
        Box::new(gw),
        0.04,
        7,
    )
}

#[test]
fn observe_between_samples_reports_the_current_state() {
    // A is sampled every 25 steps; B has no observer and is asked at the same steps.
    let mut a = fluid();
    let (recorder, samples) = Recorder::new(25);
    a.add_observer(Box::new(recorder));
    a.observe_now().unwrap();
    let mut b = fluid();
    let start = b.observe();
    for _ in 0..50 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let now = b.observe();
    let sampled = samples.lock().unwrap();
    assert_eq!(sampled.len(), 3);
    // The energy and the (conservative) virial of the positions: bitwise the sample's.
    assert_eq!(
        now, sampled[2],
        "observe() at step 50 against the sampled step 50"
    );
    // The lattice-free random start relaxes: the step-0 values are far from these.
    assert!(
        (now.pressure - start.pressure).abs() > 0.1 && now.potential != start.potential,
        "step 0: P {} U {}, step 50: P {} U {}",
        start.pressure,
        start.potential,
        now.pressure,
        now.potential
    );
    // Asked again at the same step: the same values.
    assert_eq!(b.observe(), now);
}

#[test]
fn extra_observe_calls_leave_the_run_bitwise_unchanged() {
    let run = |ask_every_step: bool| {
        let mut scene = fluid();
        let (recorder, samples) = Recorder::new(10);
        scene.add_observer(Box::new(recorder));
        scene.observe_now().unwrap();
        for _ in 0..60 {
            scene.step().unwrap();
            if ask_every_step {
                scene.observe();
            }
        }
        let samples = samples.lock().unwrap().clone();
        Fingerprint::of(&scene, &samples)
    };
    run(true).assert_same(&run(false), "a run with observe() after every step");
}
