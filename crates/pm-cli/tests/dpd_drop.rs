//! Review fig. 9, DPD: the review's fluid `E = 18.75 (2 W(r, 0.8) - W(r, 1.0))` at kT = 1 in
//! 3D (cubic B-spline of support r0), under the two scalings of `W` the review allows
//! (`pmcore::kernels`, "Convention"; docs/scenarios.md, fig. 9).
//!
//! Normalised `W` (`the_normalised_drop_is_nearly_arrested_and_stiffer_than_a_liquid`): the
//! fcc ball of radius 6.2 (DPD thermostat gamma = 0.5) forms within a few time units a drop
//! of core density ~4.3 (the slab's liquid, 3.84, compressed by the Laplace pressure), while
//! a straining field (`StrainField`, strength k = 0.03) pulls it along x. One run to t = 40
//! (4000 steps of 3468 particles), the drop measured every time unit from t = 10:
//!
//! 1. The core is nearly arrested: the mean square displacement of the particles within 3 of
//!    the centre (relative to the centre) over t = 20..40 stays below half the squared
//!    spacing `rho^(-2/3)` (0.19). Measured 0.11 (0.05 in a run without the field; self-diffusion
//!    ~1e-3). The bulk liquid at density 3.8, viscosity 18.6 +- 1.1
//!    (`crates/pm-dpd/tests/viscosity.rs`), would by Stokes-Einstein (radius half a
//!    spacing) diffuse ~0.009, an MSD ~1.1 over the same time.
//! 2. The field deforms the drop far less than it would a liquid drop of viscosity
//!    `eta >= 15.3` (the bulk value at 3.8 less 3 standard errors; the core is denser, and
//!    at 4.25 the bulk viscosity is 53 +- 4). In the linear field `k (x, -y/2, -z/2)` (which
//!    pulls harder than the scene's sine field) a liquid drop approaches
//!    `eps_eq = k rho R^3 / (8 gamma)` (the P2 amplitude; `droplet_deformation_x = 3 eps / 4`
//!    to first order) with the Stokes time `tau = 19 eta R / (20 gamma)` (Taylor's drop in a
//!    matrix, viscosity ratio to infinity; the potential-flow estimate `omega^2 / (2 beta)`,
//!    Lamb's rate `beta = 5 nu / R^2` with Rayleigh's omega, gives 1.25 in place of 0.95, an
//!    upper bound by the minimum-dissipation theorem). Since `1 - exp(-x) <= x`, by time t
//!    `eps <= eps_eq t / tau = k rho R^2 t / (7.6 eta)`: the tension drops out. Asserted: the
//!    deformation at t = 30..40 (mean + 3 standard errors) is below a fifth of that bound at
//!    t = 40 (the drop forms within a few time units, so 40 overstates the time it had:
//!    still a bound). Measured 0.020 +- 0.001 against 1.13.
//!
//! Unit-peak `W` (`the_unit_peak_drop_has_the_slab_tension`), the reading of
//! `scenarios/fig09_oscillating_drop_dpd.ron`, whose drop rings: the two static routes to
//! the tension of the same fluid agree, a flat slab's pressure anisotropy and a drop's
//! Laplace pressure jump; and the slab is in mechanical balance. The ringing itself is not
//! asserted: in a drop small enough for a test the thermal rms of the P2 mode (0.026 at
//! R = 3.35) is a third of the first overshoot, and the period against Rayleigh's is read
//! from the scenario's runs (docs/scenarios.md, fig. 9).
//!
//! `cargo test --release -p pm-cli --test dpd_drop -- --nocapture` prints every figure.

use pm_cli::analysis::Analyses;
use pm_cli::build::build_scene;
use pm_cli::stats::estimate;
use pm_cli::{RunOptions, load_str, run};
use pmcore::{DVec3, Particles};

/// The bulk viscosity's lower bound at density 3.8 (pm-dpd/tests/viscosity.rs).
const ETA_MIN: f64 = 15.3;
const STRENGTH: f64 = 0.03;

const SCENARIO: &str = r#"Scenario(
    name: "dpd_drop", dimension: 3, seed: 1,
    species: [(name: "L", mass: 1.0)],
    system: Ball(density: 3.5, radius: 6.2, lengths: [20.0, 20.0, 20.0], species: "L"),
    velocities: MaxwellBoltzmann(kt: 1.0),
    interactions: [
        KernelAttraction(kernel: CubicBSpline, pairs: [(species: ("L", "L"), s_r: 37.5, r0_r: 0.8, s_a: 18.75, r0_a: 1.0)]),
        Dpd(kt: 1.0, pairs: [(species: ("L", "L"), a: 0.0, gamma: 0.5, cutoff: 1.0)]),
        StrainField(strength: 0.03, until: 100.0),
    ],
    integrator: GrootWarren(dt: 0.01, lambda: 0.65, skin: 0.3),
    run: (steps: 4000, equilibration: 0, sample_every: 100, frame_every: 0),
    analysis: [Droplet(link: 1.0, laplace: true)],
)"#;

/// A small scene of the unit-peak fluid of `the_unit_peak_drop_has_the_slab_tension` (the
/// fluid of `scenarios/fig09_*_dpd.ron`), t = 30, statistics from t = 5: its `system`, the
/// sampling interval in steps and its analysis.
fn unit_peak_scene(name: &str, system: &str, sample_every: u64, analysis: &str) -> String {
    format!(
        r#"Scenario(
    name: "{name}", dimension: 3, seed: 3,
    species: [(name: "L", mass: 1.0)],
    system: {system},
    velocities: MaxwellBoltzmann(kt: 1.0),
    interactions: [
        KernelAttraction(kernel: CubicBSpline, scale: UnitPeak, pairs: [(species: ("L", "L"), s_r: 37.5, r0_r: 0.8, s_a: 18.75, r0_a: 1.0)]),
        Dpd(kt: 1.0, pairs: [(species: ("L", "L"), a: 0.0, gamma: 0.5, cutoff: 1.0)]),
    ],
    integrator: GrootWarren(dt: 0.01, lambda: 0.65, skin: 0.3),
    run: (steps: 3000, equilibration: 500, sample_every: {sample_every}, frame_every: 0),
    analysis: [{analysis}],
)"#
    )
}

fn positions_by_id(p: &Particles<DVec3>) -> Vec<DVec3> {
    p.slots_by_id().iter().map(|&s| p.pos[s as usize]).collect()
}

#[test]
fn the_normalised_drop_is_nearly_arrested_and_stiffer_than_a_liquid() {
    let loaded = load_str(SCENARIO, "dpd_drop").unwrap();
    let s = loaded.scenario();
    let mut scene = build_scene::<DVec3>(loaded.checked()).unwrap();
    let analyses = Analyses::of::<DVec3>(s, &mut scene).unwrap();
    let (mut late_deformation, mut radius, mut density, mut tension) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut reference: Option<(Vec<DVec3>, DVec3)> = None;
    let mut msd = f64::NAN;
    for step in 1..=4000u64 {
        scene.step().unwrap();
        if step % 20 != 0 || step < 1000 {
            continue;
        }
        analyses.refresh(&scene);
        let m = analyses.measure(scene.particles(), &scene.system.bx, scene.time());
        let get = |name: &str| m.iter().find(|(n, _)| *n == name).unwrap().1;
        radius.push(get("droplet_radius"));
        density.push(get("liquid_density"));
        tension.push(get("laplace_tension"));
        if step >= 3000 {
            late_deformation.push(get("droplet_deformation_x"));
        }
        if step == 2000 || step == 4000 {
            let bx = &scene.system.bx;
            let centre = pmcore::fields::drop_centre(scene.particles(), bx, 9.0);
            let pos = positions_by_id(scene.particles());
            match &reference {
                None => reference = Some((pos, centre)),
                Some((before, c0)) => {
                    let core: Vec<f64> = before
                        .iter()
                        .zip(&pos)
                        .filter(|(a, _)| bx.min_image(**a - *c0).length() < 3.0)
                        .map(|(a, b)| ((*b - centre) - (*a - *c0)).length_squared())
                        .collect();
                    msd = core.iter().sum::<f64>() / core.len() as f64;
                }
            }
        }
    }
    let (r, rho, gamma) = (
        estimate(&radius).mean,
        estimate(&density).mean,
        estimate(&tension),
    );
    let d = estimate(&late_deformation);
    let d = (d.mean, d.stderr);
    let gamma = (gamma.mean, gamma.stderr);
    // The Stokes bound on deformation_x at t = 40: 3/4 k rho R^2 t / (7.6 eta).
    let bound = 0.75 * STRENGTH * rho * r * r * 40.0 / (7.6 * ETA_MIN);
    eprintln!(
        "R = {r:.3}, rho = {rho:.3}, Laplace gamma = {:.3} +- {:.3}; core MSD over t = 20..40: \
         {msd:.4}; deformation_x at t = 30..40: {:.4} +- {:.4}, liquid bound at t = 40: {bound:.3}",
        gamma.0, gamma.1, d.0, d.1
    );
    let spacing2 = rho.powf(-2.0 / 3.0);
    assert!(
        msd < 0.5 * spacing2,
        "core MSD {msd} over 20 time units, against half the squared spacing {spacing2}"
    );
    assert!(
        d.0 + 3.0 * d.1 < 0.2 * bound,
        "deformation {} +- {} against a fifth of the liquid bound {bound}",
        d.0,
        d.1
    );
}

/// The unit-peak fluid (`scale: UnitPeak`, E(0) = 18.75 kT, DPD thermostat gamma = 0.5,
/// the files' fluid) in two small scenes run side by side, one thread each:
/// - a slab: an fcc block of 6 x 6 x 10 cells at 11.5 (its liquid density) across the
///   periodic 4.22 x 4.22 cross-section, 17 long (1440 particles), t = 30, sampled from t = 5
///   every 0.5: `slab_tension` `(L_z / 2)(P_zz - P_tt)`;
/// - a drop: the fcc ball of density 10 and radius 3.4 in a 12-box (1686 particles), t =
///   30, sampled from t = 5 every 0.2: `laplace_tension` `R (P_in - P_out) / 2` from the
///   region virials (`Droplet(laplace: true)`).
///
/// Reference: the two are the same tension (mechanical route of Kirkwood and Buff for the
/// flat interface, Laplace's law for the curved one; the drop, R = 3.35, is 3 interface
/// widths across, so a curvature correction of the tension (Tolman length ~0.1-0.3) of a few
/// per cent is within the errors). Asserted: they agree within 3 combined block standard
/// errors; and the slab's normal pressure equals the vapour's `rho_v kT` within 3 standard
/// errors of `P_zz` (mechanical balance, which the pressure tensor keeps only if it holds
/// every stress that matters: at gamma = 4.5 it does not, see
/// `scenarios/fig09_slab_tension_dpd.ron`). Measured: slab tension 8.84 +- 0.72 (liquid
/// 11.53), Laplace tension 7.93 +- 0.54 (R = 3.35, core density 12.52); P_zz 0.18 +- 0.23
/// against the vapour's 0.053. About 20 s of CPU (one thread each).
#[test]
fn the_unit_peak_drop_has_the_slab_tension() {
    let slab = unit_peak_scene(
        "unit_peak_slab",
        r#"Block(kind: Fcc, density: 11.5, cells: [6, 6, 10], lengths: [4.2197, 4.2197, 17.0], species: "L", jitter: 0.3)"#,
        50,
        "Slab(normal: 2, margin: 1.0)",
    );
    let drop = unit_peak_scene(
        "unit_peak_drop",
        r#"Ball(density: 10.0, radius: 3.4, lengths: [12.0, 12.0, 12.0], species: "L")"#,
        20,
        "Droplet(link: 1.0, laplace: true)",
    );
    let slab = load_str(&slab, "unit-peak slab").unwrap();
    let drop = load_str(&drop, "unit-peak drop").unwrap();
    let one_thread = RunOptions {
        threads: 1,
        ..RunOptions::default()
    };
    let (slab, drop) = std::thread::scope(|scope| {
        let slab = scope.spawn(|| run(&slab, &one_thread).unwrap());
        let drop = run(&drop, &one_thread).unwrap();
        (slab.join().unwrap(), drop)
    });
    let get = |s: &pm_cli::Summary, name: &str| {
        let e = &s.observables[name];
        (e.mean, e.stderr)
    };
    let (tension, laplace) = (get(&slab, "slab_tension"), get(&drop, "laplace_tension"));
    let (p_zz, vapour) = (get(&slab, "pressure_zz"), get(&slab, "slab_vapour_density"));
    eprintln!(
        "slab: tension {:.3} +- {:.3}, P_zz {:.4} +- {:.4}, vapour {:.4}, liquid {:.3}; drop: \
         Laplace tension {:.3} +- {:.3}, R {:.3}, core density {:.3}",
        tension.0,
        tension.1,
        p_zz.0,
        p_zz.1,
        vapour.0,
        get(&slab, "slab_liquid_density").0,
        laplace.0,
        laplace.1,
        get(&drop, "droplet_radius").0,
        get(&drop, "liquid_density").0,
    );
    let combined = tension.1.hypot(laplace.1);
    assert!(
        (tension.0 - laplace.0).abs() < 3.0 * combined,
        "slab tension {} +- {} against the drop's Laplace tension {} +- {}",
        tension.0,
        tension.1,
        laplace.0,
        laplace.1
    );
    // kT = 1: the vapour's pressure is its density (an ideal gas at 0.02).
    assert!(
        (p_zz.0 - vapour.0).abs() < 3.0 * p_zz.1,
        "P_zz {} +- {} against the vapour pressure {}",
        p_zz.0,
        p_zz.1,
        vapour.0
    );
}

/// The start's two effects (`StrainField` with its net-force removal, `Deform` with its
/// mean-shift centre) keep a run bitwise the same on 1 and 2 threads, and keep the momentum:
/// a small drop (R0 = 3.5, 718 particles) pulled until t = 1, stretched by 1.2 at t = 1.5.
#[test]
fn the_deformed_starts_are_deterministic_and_keep_momentum() {
    let text = SCENARIO
        .replace(
            "radius: 6.2, lengths: [20.0, 20.0, 20.0]",
            "radius: 3.5, lengths: [12.0, 12.0, 12.0]",
        )
        .replace("until: 100.0", "until: 1.0")
        .replace(
            "    integrator:",
            "    modifiers: [Deform(at: 1.5, stretch: 1.2, within: 5.0)],\n    integrator:",
        )
        .replace("steps: 4000", "steps: 300");
    let loaded = load_str(&text, "small drop").unwrap();
    let summary = |threads| {
        let opts = RunOptions {
            threads,
            ..RunOptions::default()
        };
        run(&loaded, &opts).unwrap()
    };
    let (one, two) = (summary(1), summary(2));
    for (name, e1) in &one.observables {
        assert_eq!(
            e1.mean.to_bits(),
            two.observables[name].mean.to_bits(),
            "{name} differs between 1 and 2 threads"
        );
    }
    for axis in ["momentum_x", "momentum_y", "momentum_z"] {
        let p = one.observables[axis].mean;
        assert!(p.abs() < 1e-9, "{axis} = {p}");
    }
}
