//! SPH scenario wiring: a left-out dt is chosen at the tightest SPH limit; the channel puts
//! the walls' particles in place, frozen and moving as declared; a van der Waals fluid split
//! into its repulsive `Sph` part and the `SphVdwAttraction` pair runs.

use pm_cli::scenario::IntegratorSpec;
use pm_cli::{RunOptions, Status, load_file, load_str, run};
use std::path::Path;

fn scenario(name: &str) -> pm_cli::Loaded {
    load_file(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(name),
    )
    .unwrap()
}

fn opts(steps: u64) -> RunOptions {
    RunOptions {
        threads: 1,
        out: None,
        steps: Some(steps),
        equilibration: Some(0),
        progress: false,
    }
}

/// Poiseuille: quintic support 0.075 (h = 0.025), nu = 1: the viscous limit
/// 0.125 h^2 / nu = 7.8125e-5 is the tightest (CFL 0.25 h / c0 = 6.25e-4, body force
/// 0.25 sqrt(h / g) = 0.014). Taylor-Green: the CFL limit 0.25 (0.1/3) / 10 = 8.33e-4.
#[test]
fn left_out_dt_is_the_tightest_limit() {
    for (name, want) in [
        ("sph_poiseuille.ron", 0.125 * 0.025 * 0.025),
        ("sph_taylor_green.ron", 0.25 * (0.1 / 3.0) / 10.0),
    ] {
        let loaded = scenario(name);
        assert!(
            matches!(
                loaded.scenario().integrator,
                IntegratorSpec::SphVerlet { dt: None, .. }
            ),
            "{name}: the file gives dt"
        );
        let dt = loaded.checked().dt();
        assert!((dt - want).abs() < 1e-15, "{name}: dt = {dt}, want {want}");
    }
}

/// The Couette channel: 40 x 10 fluid particles between 2 x 4 x 10 wall particles; the top
/// wall's plate velocity sets the fluid moving (kinetic energy sampled at steps 0, 100, 200:
/// positive, and below the bound of the whole fluid at the plate speed, m N v0^2 / 2).
#[test]
fn couette_channel_is_laid_out_and_driven_by_the_top_wall() {
    let summary = run(&scenario("sph_couette.ron"), &opts(200)).unwrap();
    assert_eq!(summary.status, Status::Completed);
    assert_eq!(summary.particles, 480);
    let ke = summary.observables.get("kinetic_energy").unwrap().mean;
    // Only the fluid's kinetic energy counts (frozen walls excluded): small but positive.
    assert!(
        ke > 0.0 && ke < 0.5 * 0.000625 * 400.0,
        "kinetic energy {ke}"
    );
}

#[test]
fn van_der_waals_split_runs() {
    let text = r#"Scenario(
    name: "vdw_split", dimension: 2, seed: 3,
    species: [(name: "F", mass: 1.0)],
    system: Lattice(kind: SimpleCubic, density: 0.5, cells: [16, 16], species: "F"),
    velocities: MaxwellBoltzmann(kt: 0.2),
    interactions: [
        Sph(kernel: Lucy, support: 2.0, fluids: [(species: "F", eos: VanDerWaals(density: 0.5, a: 0.0, b: 0.5, kt: 1.0), viscosity: 0.5)]),
        SphVdwAttraction(a: 2.0, kernel: Lucy, support: 4.0),
    ],
    integrator: SphVerlet(skin: 0.3),
    run: (steps: 40, sample_every: 10, frame_every: 0),
)"#;
    let loaded = load_str(text, "vdw_split").unwrap();
    let summary = run(&loaded, &opts(40)).unwrap();
    assert_eq!(summary.status, Status::Completed);
    let p = summary.observables.get("momentum_x").unwrap().mean;
    assert!(p.abs() < 1e-10, "momentum {p}");
}

/// The `ChannelFlow` analysis of the two channel scenarios, 800 steps (t = 0.0625, in the
/// transient: nu t / L^2 = 0.0625): its reference is the Morris series for the scene's own
/// body force, plate velocity, viscosity and wall surface, so a mis-wired reference fails
/// the issue's bound of 2 % of the peak (the surface put a row higher: a mean max error of
/// 3.7 +- 0.6 % here, tried), which the flow itself meets with a wide margin
/// (pm-sph/tests/channel.rs: 0.09 % at worst at 40 across).
#[test]
fn channel_flow_analysis_follows_the_series() {
    for name in ["sph_poiseuille.ron", "sph_couette.ron"] {
        let summary = run(&scenario(name), &opts(800)).unwrap();
        for value in ["channel_flow_max_error", "channel_flow_rms_error"] {
            let e = summary.observables.get(value).unwrap();
            assert!(e.mean < 0.02, "{name}: {value} {e:?}");
            assert_eq!(e.samples, 9, "{name}: {value} sampled at every 100 steps");
        }
    }
}
