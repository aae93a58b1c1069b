//! SPH hard cases through the scenario files (fixtures in tests/scenarios): the van der Waals
//! quench on one kernel clumps and the `clumping` check stops the run with the step and the
//! pair named; on the doubled attraction range the same quench completes; a bad clumping
//! fraction is refused at load with the field located; a `dt` exactly at the CFL limit loads
//! and the next float above it is refused with the limit named.

use pm_cli::{RunOptions, Status, load_file, load_str, run};
use std::path::Path;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/scenarios");

fn fixture(name: &str) -> pm_cli::Loaded {
    load_file(&Path::new(FIXTURES).join(name)).unwrap()
}

/// The load error of the clumping fixture with `from` replaced by `to`.
fn clumping_fixture_error(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(Path::new(FIXTURES).join("sph_vdw_clumping.ron")).unwrap();
    assert!(text.contains(from), "the fixture has no `{from}`");
    load_str(&text.replace(from, to), "edited fixture")
        .unwrap_err()
        .to_string()
}

fn opts() -> RunOptions {
    RunOptions {
        threads: 1,
        out: None,
        steps: None,
        equilibration: Some(0),
        progress: false,
    }
}

/// The one-kernel quench stops before its 800 steps with the clumping error (measured: at
/// step 100 in the library test of the same state); the summary's status carries the message.
#[test]
fn one_kernel_quench_is_stopped_by_the_clumping_check() {
    let summary = run(&fixture("sph_vdw_clumping.ron"), &opts()).unwrap();
    let Status::Failed(msg) = &summary.status else {
        panic!("the one-kernel quench ran to the end: {:?}", summary.status);
    };
    eprintln!("{msg}");
    assert!(
        msg.contains("tensile instability") && msg.contains("particles "),
        "{msg}"
    );
    assert!(summary.steps < 800, "stopped at {}", summary.steps);
}

/// The doubled attraction range: the same quench runs its 800 steps without a clump.
#[test]
fn doubled_range_quench_completes() {
    let summary = run(&fixture("sph_vdw_doubled.ron"), &opts()).unwrap();
    assert_eq!(summary.status, Status::Completed);
}

#[test]
fn a_clumping_fraction_outside_zero_one_is_refused() {
    let err = clumping_fixture_error("fraction: 0.2", "fraction: 1.5");
    assert!(err.contains("fraction"), "{err}");
}

/// The time-step boundary through a scenario file: `sph_taylor_green.ron` without `dt` gets
/// the CFL limit; that exact value given as `dt` loads, the next float above it is refused
/// at load with the limit named and the field located.
#[test]
fn dt_at_the_cfl_limit_loads_and_just_above_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sph_taylor_green.ron");
    let text = std::fs::read_to_string(path).unwrap();
    let chosen = load_str(&text, "taylor-green").unwrap().checked().dt();
    let with_dt = |dt: f64| {
        text.replace(
            "SphVerlet(skin: 0.0166)",
            &format!("SphVerlet(dt: {dt:?}, skin: 0.0166)"),
        )
    };
    assert!(text.contains("SphVerlet(skin: 0.0166)"));
    let at = load_str(&with_dt(chosen), "at the limit").unwrap();
    assert_eq!(at.checked().dt(), chosen);
    let err = load_str(&with_dt(chosen.next_up()), "above the limit")
        .unwrap_err()
        .to_string();
    eprintln!("{err}");
    assert!(
        err.contains("sound-speed (CFL)") && err.contains("0.25 h / c") && err.contains("dt"),
        "{err}"
    );
}

/// A van der Waals fluid set up inside its spinodal has no sound speed at its reference
/// density, so `SphVerlet` cannot choose dt from the CFL limit: without `dt` the quench is
/// refused at load, naming the species and asking for a dt.
#[test]
fn a_fluid_without_sound_speed_needs_its_dt_given() {
    let err = clumping_fixture_error("SphVerlet(dt: 0.1, skin: 0.42)", "SphVerlet(skin: 0.42)");
    assert!(
        err.contains("species `F` has no sound speed") && err.contains("give dt"),
        "{err}"
    );
}
