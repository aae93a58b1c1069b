//! Review fig. 9 in the suite: the SPH van der Waals fluid of
//! `scenarios/fig09_oscillating_drop.ron`. First test: a drop stretched by 1.1 along x rings
//! in its n = 2 mode, at two radii (R0 = 7 and 10 before relaxing; the file's earlier set-up,
//! start density 1.5 and dt 0.11). Lamb (1932), 2D:
//! `T = 2 pi sqrt(rho R^3 / (n (n^2 - 1) gamma))`, so at one fluid `T ~ R^{3/2}`.
//!
//! What is asserted: both drops ring (the summary's `droplet_period` exists: at least four
//! zero crossings of `droplet_deformation_x` about its mean), and the ratio of their periods
//! is `(R_10 / R_7)^{3/2}` within three standard errors (the crossing fits' errors combined;
//! the radii's errors are below 0.5 % and ignored, their effect on the ratio below 1 %).
//!
//! What is not asserted, and why: the periods against Lamb's. They disagree (the test
//! prints Lamb's with each run's Laplace tension; docs/scenarios.md has the figures). The
//! tension is not the cause: `slab_and_eos_jump_tensions_agree` below measures it
//! independently on a flat slab (2.28) and from the equation-of-state jump into the drop,
//! and the drop's Laplace tension agrees with both. The period is shorter than
//! Lamb's and depends on the amplitude (62 at deformation ~0.05, 48-50 below ~0.02, R =
//! 9.6; at R = 13.1 the first period of a drop stretched by 1.25 is Lamb's, 109 against
//! 105, the later ones 85-89) and at small amplitude grows about as R at R = 13-16: a restoring force besides the tension, the
//! elasticity of the zero-temperature particle arrangement: the last test,
//! `thermal_drop_rings_at_lambs_period`, gives the particles thermal motion so that they
//! rearrange, and the period becomes Lamb's.
//! (These runs start from density 1.5 and include the start's collapse; their early
//! Laplace tensions, 3.3 at R = 6.7 and 2.5 at 9.5, come from it.)

use pm_cli::{RunOptions, Status, Summary, load_str, run};

fn drop_run(radius: f64, steps: u64) -> Summary {
    let text = format!(
        r#"Scenario(
    name: "drop_r{radius}", dimension: 2, seed: 1,
    species: [(name: "F", mass: 1.0)],
    system: Ball(density: 1.5, radius: {radius:.1}, lengths: [40.0, 40.0], species: "F", stretch: 1.1),
    velocities: Zero,
    interactions: [
        Sph(kernel: Lucy, support: 2.5, fluids: [(species: "F", eos: VanDerWaals(density: 1.5, a: 0.0, b: 0.5, kt: 0.5), viscosity: 0.1)]),
        SphVdwAttraction(a: 2.0, kernel: Lucy, support: 5.0),
    ],
    integrator: SphVerlet(skin: 0.3),
    run: (steps: {steps}, equilibration: 0, sample_every: 10, frame_every: 0),
    analysis: [Droplet(link: 1.2, laplace: true)],
)"#
    );
    let loaded = load_str(&text, "drop").unwrap();
    let opts = RunOptions {
        threads: 2,
        out: None,
        steps: None,
        equilibration: None,
        progress: false,
    };
    let summary = run(&loaded, &opts).unwrap();
    assert_eq!(summary.status, Status::Completed);
    summary
}

#[test]
fn drop_rings_with_a_period_scaling_as_r_to_the_three_halves() {
    // t = 166: about five periods at R0 = 7 (T ~ 29, dt = 0.11) and three at R0 = 10 (T ~ 50).
    let small = drop_run(7.0, 1500);
    let large = drop_run(10.0, 1500);
    let mut periods = Vec::new();
    for s in [&small, &large] {
        let get = |k: &str| {
            s.observables
                .get(k)
                .unwrap_or_else(|| panic!("{}: no {k}", s.scenario))
        };
        let (t, r, rho, gamma) = (
            get("droplet_period"),
            get("droplet_radius").mean,
            get("liquid_density").mean,
            get("laplace_tension").mean,
        );
        let lamb = 2.0 * std::f64::consts::PI * (rho * r.powi(3) / (6.0 * gamma)).sqrt();
        eprintln!(
            "{}: T = {:.2} +- {:.2} ({} crossings), R = {r:.3}, rho = {rho:.3}, Laplace gamma = {gamma:.3}, Lamb T = {lamb:.2}",
            s.scenario, t.mean, t.stderr, t.samples
        );
        assert!(t.samples >= 4, "{}: no ringing", s.scenario);
        periods.push((t.mean, t.stderr, r));
    }
    let ((t1, e1, r1), (t2, e2, r2)) = (periods[0], periods[1]);
    let ratio = t2 / t1;
    let error = ratio * ((e1 / t1).powi(2) + (e2 / t2).powi(2)).sqrt();
    let want = (r2 / r1).powf(1.5);
    eprintln!("period ratio {ratio:.3} +- {error:.3}, (R2/R1)^1.5 = {want:.3}");
    assert!(
        (ratio - want).abs() < 3.0 * error,
        "period ratio {ratio} +- {error} against (R2/R1)^1.5 = {want}"
    );
}

/// One run of a scenario file of `scenarios/` with the steps and equilibration given, on two
/// threads.
fn file_run(
    name: &str,
    steps: u64,
    equilibration: u64,
    edit: impl Fn(String) -> String,
) -> Summary {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/").to_owned() + name;
    let text = edit(std::fs::read_to_string(&path).unwrap());
    let loaded = load_str(&text, name).unwrap();
    let opts = RunOptions {
        threads: 2,
        out: None,
        steps: Some(steps),
        equilibration: Some(equilibration),
        progress: false,
    };
    let summary = run(&loaded, &opts).unwrap();
    assert_eq!(summary.status, Status::Completed, "{name}");
    summary
}

/// Prints a slab run's tension, pressures, thickness and densities (and its core's
/// equation-of-state pressure where the scene has one) and asserts its mechanical balance:
/// the normal pressure `P_yy` is the vapour's, 0 here (no vapour at these temperatures),
/// within 3 standard errors.
fn balanced_slab(s: &Summary) {
    let get = |k: &str| {
        s.observables
            .get(k)
            .map_or((f64::NAN, f64::NAN), |e| (e.mean, e.stderr))
    };
    let ((g, ge), (p_n, p_ne), (p_t, _)) =
        (get("slab_tension"), get("pressure_yy"), get("pressure_xx"));
    let (core, core_e) = get("slab_liquid_pressure_eos");
    eprintln!(
        "{}: tension {g:.4} +- {ge:.4}, P_yy {p_n:.5} +- {p_ne:.5}, P_xx {p_t:.5}, thickness {:.3}, liquid density {:.4}, vapour density {:.5}, core EOS pressure {core:.4} +- {core_e:.4}",
        s.scenario,
        get("slab_thickness").0,
        get("slab_liquid_density").0,
        get("slab_vapour_density").0,
    );
    assert!(
        p_n.abs() < 3.0 * p_ne,
        "{}: slab out of balance: P_yy {p_n} +- {p_ne}",
        s.scenario
    );
}

/// The surface tension of the fig. 9 SPH fluid without a region virial, two ways, which
/// agree: the flat slab's mechanical tension `(L_y / 2)(P_yy - P_xx)`
/// (`scenarios/fig09_slab_tension.ron`) and `R` times the jump of the equation-of-state
/// pressure from the slab's liquid core to the drop's (`pressure_inside_eos -
/// slab_liquid_pressure_eos`). The drop's Laplace tension `R (P_in - P_out)` from the region
/// virial is printed beside them, not asserted (with the SPH pressure term's exact pair
/// virial it reads 2.21 +- 0.06 over the file's full run; the uniform-continuum virial it
/// used before read 2.41). All three are far below the tension the ringing
/// period implies through Lamb's formula (~4; docs/scenarios.md): the period's disagreement
/// with Lamb is not a wrong tension.
///
/// Errors. The slab's statistical error (block averages, ~0.01) is below the spread of its
/// tension over lattice starts at zero temperature (the particles do not rearrange:
/// 2.22-2.32 for lattice spacings 1.06-1.10 along the interface), so the slab is run at two
/// spacings (1.08 and 1.10, both commensurate with the periodic edge) and their mean is
/// taken with the standard error `|g1 - g2| / 2` of a mean of two; the slab's core pressure
/// is the mean of the two runs', its error from their block errors. The drop's errors are
/// block-averaged standard errors over t = 83-221 (after the first ringing), R's error (0.03 %)
/// neglected. The comparison is asserted within three combined standard errors.
/// Also asserted: the slabs are in mechanical balance (`P_yy`, the normal pressure, is the
/// vapour's, 0 in this vapour-free fluid at zero temperature, within 3 standard errors), and
/// the liquid core's equation-of-state pressure is Maxwell's coexistence pressure
/// (`VanDerWaals::coexistence`, 0.0024) within 3 standard errors, i.e. its summed density is
/// the mean-field liquid's (dP/drho = 25 there: 0.03 in P is 0.001 in density).
/// Measured: slab 2.282 +- 0.041, equation-of-state jump 2.22 +- 0.25.
/// Cost: 5.6 M particle steps, 16 s of CPU in release (two threads; 25-70 s of wall time on
/// a loaded two-core machine).
#[test]
fn slab_and_eos_jump_tensions_agree() {
    use pm_cli::pm_sph::{EquationOfState, VanDerWaals};
    let slab_a = file_run("fig09_slab_tension.ron", 2500, 1000, |t| t);
    // Spacing 1.10 across: 20 cells of the lattice, periodic edge 22.0, 18 cells deep.
    let slab_b = file_run("fig09_slab_tension.ron", 2500, 1000, |t| {
        t.replace(
            "density: 1.7146776406035666, cells: [20, 18], lengths: [21.600000000000001, 50.0]",
            "density: 1.652892561983471, cells: [20, 18], lengths: [22.0000000000022, 50.0]",
        )
    });
    let drop = file_run("fig09_oscillating_drop.ron", 4000, 1500, |t| t);
    let get = |s: &Summary, k: &str| {
        *s.observables
            .get(k)
            .unwrap_or_else(|| panic!("{}: no {k}", s.scenario))
    };
    let (ga, gb) = (
        get(&slab_a, "slab_tension").mean,
        get(&slab_b, "slab_tension").mean,
    );
    let (slab, slab_err) = (0.5 * (ga + gb), 0.5 * (ga - gb).abs());
    for s in [&slab_a, &slab_b] {
        balanced_slab(s);
    }
    let (ca, cb) = (
        get(&slab_a, "slab_liquid_pressure_eos"),
        get(&slab_b, "slab_liquid_pressure_eos"),
    );
    let core = 0.5 * (ca.mean + cb.mean);
    let core_err = 0.5 * (ca.stderr.powi(2) + cb.stderr.powi(2)).sqrt();
    let fluid = VanDerWaals::new(2.0, 0.5, 0.5, 1.75).unwrap();
    let (rho_v, rho_l) = fluid.coexistence().unwrap();
    let p_coex = fluid.pressure(rho_l);
    eprintln!(
        "slab core EOS pressure {core:.4} +- {core_err:.4}; Maxwell: vapour {rho_v:.5}, liquid {rho_l:.5}, pressure {p_coex:.5}"
    );
    assert!(
        (core - p_coex).abs() < 3.0 * core_err,
        "slab core EOS pressure {core} +- {core_err} against Maxwell's {p_coex}"
    );
    let r = get(&drop, "droplet_radius").mean;
    let laplace = get(&drop, "laplace_tension");
    let (inside, inside_eos) = (
        get(&drop, "pressure_inside"),
        get(&drop, "pressure_inside_eos"),
    );
    let eos_gamma = r * (inside_eos.mean - core);
    let eos_err = r * (inside_eos.stderr.powi(2) + core_err.powi(2)).sqrt();
    eprintln!(
        "slab tension {slab:.4} +- {slab_err:.4}; drop R = {r:.3}: EOS jump {eos_gamma:.4} +- {eos_err:.4}, Laplace {:.4} +- {:.4} (core: virial {:.4}, EOS {:.4})",
        laplace.mean, laplace.stderr, inside.mean, inside_eos.mean
    );
    assert!(
        (eos_gamma - slab).abs() < 3.0 * (eos_err.powi(2) + slab_err.powi(2)).sqrt(),
        "EOS-jump tension {eos_gamma} +- {eos_err} against the slab's {slab} +- {slab_err}"
    );
}

/// Fig. 9 with thermal motion: the drop of `scenarios/fig09_oscillating_drop_thermal.ron`
/// (the fluid above plus a DPD thermostat at kT = 0.1, so that its particles rearrange) rings
/// at Lamb's period `T = 2 pi sqrt(rho R^3 / (6 gamma))`, with `gamma` measured
/// independently on the flat slab of the same fluid (`fig09_slab_tension_thermal.ron`) and
/// `rho = N / (pi R^2)` from the drop's particle count and radius. This is the test of the
/// inference above: without thermal motion the period is 25 % short of Lamb's.
///
/// What is compared: the drop's undamped period `T0 = 2 pi / sqrt(omega^2 + beta^2)` from a
/// damped cosine fitted to the deformation averaged over six seeds (`pm_cli::ringing`:
/// a damped oscillator of natural frequency `omega_0` rings at `sqrt(omega_0^2 - beta^2)`),
/// against Lamb's inviscid period.
///
/// Errors and tolerance. `T0`'s error is the jackknife over the six seeds (independent
/// runs; the samples of one run are correlated, the seeds are not). The slab's tension is the
/// mean of two seeds with the error `sqrt(e1^2 + e2^2) / 2` from their block-averaged errors
/// (at full length, 6000 steps, five seeds spread by 0.010 about 2.080 with block errors
/// 0.012-0.016 each: the block error is not an underestimate). Lamb's `T ~ gamma^{-1/2}`, so
/// its relative error is half the tension's; `R` and `N` are averages over all samples of all
/// seeds with errors below 0.1 % and are neglected. Asserted: `|T0 - T_Lamb|` below three
/// combined standard errors `3 sqrt(e_T0^2 + (T_Lamb e_gamma / (2 gamma))^2)` (a 0.3 %
/// chance of failing if they agree); also that the slab is a fluid (its mean squared
/// displacement keeps growing, `mobility.solid` false) in mechanical balance (`P_yy`, the
/// normal pressure, is the vapour's, 0 at this temperature, within 3 standard errors) and that the drop
/// does not evaporate (it keeps 98 % of its particles). `cargo test --release -p pm-cli
/// --test oscillating_drop thermal -- --nocapture` prints the figures.
/// Measured: slab gamma = 2.071 +- 0.018 (2.060, 2.082), Lamb T = 69.50 +- 0.30 (R = 9.769,
/// N = 488.96), T0 = 70.48 +- 0.71 (ringing 70.82 +- 0.75, beta = 0.0088 +- 0.0022):
/// T0 / T_Lamb = 1.014, within 1.3 combined standard errors.
/// Cost: 14.5 M particle steps (slab 3.6 M, drop 10.9 M), 34 s of CPU in release on two
/// threads (69 s of wall time on the shared, loaded two-core machine).
#[test]
fn thermal_drop_rings_at_lambs_period() {
    use pm_cli::ringing::{capillary_period, drop_runs, seed_averaged};
    let slabs: Vec<Summary> = [1, 2]
        .iter()
        .map(|seed| {
            file_run("fig09_slab_tension_thermal.ron", 2500, 1000, |t| {
                t.replace("seed: 1,", &format!("seed: {seed},"))
            })
        })
        .collect();
    let get = |s: &Summary, k: &str| {
        *s.observables
            .get(k)
            .unwrap_or_else(|| panic!("{}: no {k}", s.scenario))
    };
    for s in &slabs {
        balanced_slab(s);
        let mobility = s.mobility.as_ref().expect("MSD samples");
        eprintln!(
            "  kT {:.4}, MSD growth {:.2}",
            get(s, "temperature").mean,
            mobility.growth
        );
        assert!(!mobility.solid, "the thermal slab is solid: {mobility:?}");
    }
    let (g1, g2) = (
        get(&slabs[0], "slab_tension"),
        get(&slabs[1], "slab_tension"),
    );
    let gamma = 0.5 * (g1.mean + g2.mean);
    let gamma_err = 0.5 * g1.stderr.hypot(g2.stderr);

    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fig09_oscillating_drop_thermal.ron"
    );
    let mut loaded = pm_cli::load_file(path.as_ref()).unwrap();
    // Two periods after the release at t = 40.3 (3720 steps: t = 205.5).
    loaded.edit(|s| s.run.steps = 3720).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let runs = pool
        .install(|| drop_runs(&loaded, &[1, 2, 3, 4, 5, 6]))
        .unwrap();
    let r = seed_averaged(&runs, (5.0, 500.0)).expect("a ringing fit");
    let n_start = 489.0;
    assert!(
        r.size > 0.98 * n_start,
        "the drop lost particles: {} of {n_start}",
        r.size
    );
    let lamb = capillary_period(2, r.size, 1.0, r.radius, gamma);
    let lamb_err = 0.5 * lamb * gamma_err / gamma;
    let (t0, t0_err) = (r.fit.natural_period(), r.natural_period_error);
    eprintln!(
        "thermal drop: R = {:.4}, N = {:.2}; ringing T = {:.3} +- {:.3}, beta = {:.5} +- {:.5}, undamped T0 = {t0:.3} +- {t0_err:.3}; slab gamma = {gamma:.4} +- {gamma_err:.4}: Lamb T = {lamb:.3} +- {lamb_err:.3}; T0 / T_Lamb = {:.4}",
        r.radius,
        r.size,
        r.fit.period(),
        r.period_error,
        r.fit.rate,
        r.rate_error,
        t0 / lamb
    );
    let tolerance = 3.0 * t0_err.hypot(lamb_err);
    assert!(
        (t0 - lamb).abs() < tolerance,
        "thermal drop: T0 = {t0} +- {t0_err} against Lamb's {lamb} +- {lamb_err}"
    );
}

/// The thermal drop (SPH terms with the DPD thermostat's counter-based pair noise, the
/// one-shot `Deform`) follows the same trajectory on one and two threads: the drop's
/// deformation, radius, size and core density at every sample are equal to the bit, through
/// the release at step 730. Cost: 0.8 M particle steps, ~4 s of CPU in release.
#[test]
fn thermal_drop_is_the_same_on_one_and_two_threads() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fig09_oscillating_drop_thermal.ron"
    );
    let mut loaded = pm_cli::load_file(path.as_ref()).unwrap();
    loaded.edit(|s| s.run.steps = 800).unwrap();
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| pm_cli::ringing::drop_run(&loaded, 3))
            .unwrap()
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.time.len(), 8, "samples at steps 730, 740, .., 800");
    assert_eq!(one, two, "the thermal drop differs between 1 and 2 threads");
}
