//! The review's findings on its pore-scale figures, run on the figure scenarios themselves
//! (physics at the fluid's measured liquid coexistence density, docs/scenarios.md): the
//! drop in the H = 0.7 fractal channel (fig. 4) moves slower than in the straight one
//! (fig. 3; same fluid, gravity, start and mean aperture) and leaves more liquid behind,
//! between the asperities (figs. 3/4); with strongly wetting walls, liquid enters a side
//! branch of a fracture aperture and bridges it (fig. 5).
//!
//! Cost: figs. 3/4, four runs of 12000 steps of about 800 particles, about 33 s in release
//! on two threads; fig. 5, 30000 steps of 715 particles, about 30 s.

use pm_cli::analysis::Analyses;
use pm_cli::build::build_scene_with_probes;
use pm_cli::load_file;
use pm_cli::stats::estimate;
use pmcore::DVec2;
use std::path::Path;

/// What a run gives: the drop's mean velocity along x in each block (its centre-of-mass
/// displacement over the block over the block's duration) and the mean liquid left behind
/// in each block.
struct Track {
    velocity: Vec<f64>,
    left_behind: Vec<f64>,
}

/// Runs a figure scenario with its seed plus `seed_offset` for `blocks` blocks of `block`
/// steps after `equilibration`, sampling every 50 steps.
fn track(name: &str, seed_offset: u64, equilibration: u64, blocks: usize, block: u64) -> Track {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    let mut loaded = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    loaded.edit(|s| s.seed += seed_offset).unwrap();
    let s = loaded.scenario();
    let (mut scene, probes) = build_scene_with_probes::<DVec2>(loaded.checked()).unwrap();
    let analyses = Analyses::of::<DVec2>(s, &mut scene).unwrap();
    let value = |named: &[(&'static str, f64)], key: &str| {
        named
            .iter()
            .find(|(n, _)| *n == key)
            .map(|(_, v)| *v)
            .unwrap()
    };
    let com =
        |scene: &pmcore::Scene<DVec2>| value(&probes.sample(scene.particles()), "fluid_com_x");
    for _ in 0..equilibration {
        scene.step().unwrap();
    }
    let dt = loaded.checked().dt();
    let (mut velocity, mut left_behind) = (Vec::new(), Vec::new());
    for _ in 0..blocks {
        let x0 = com(&scene);
        let (mut sum, mut n) = (0.0, 0);
        for k in 1..=block {
            scene.step().unwrap();
            if k % 50 == 0 {
                let named = analyses.measure(scene.particles(), &scene.system.bx, scene.time());
                sum += value(&named, "left_behind");
                n += 1;
            }
        }
        velocity.push((com(&scene) - x0) / (block as f64 * dt));
        left_behind.push(sum / n as f64);
    }
    Track {
        velocity,
        left_behind,
    }
}

/// Mean and standard error of block values (few blocks: the naive error of the means).
fn mean_se(v: &[f64]) -> (f64, f64) {
    let e = estimate(v);
    (e.mean, e.stderr)
}

/// Reference: the review's fig. 3 / fig. 4 comparison (qualitative: slower, liquid left
/// between asperities). Statistical error: block averages (8 blocks of 10 time units after
/// 20 of equilibration; the straight channel on three seeds, 24 blocks: its plug moves in
/// stick-slip and one seed's error, 0.004, left the speed difference at 2.9 standard errors),
/// the standard error of each mean; the differences must exceed three combined standard
/// errors. Measured: speed 0.0160 +- 0.0027 straight, 0.0006 +- 0.0029 fractal (3.8
/// standard errors apart); left behind 0.78 +- 0.15 and 4.02 +- 0.59 (5.3).
#[test]
fn the_drop_in_the_fractal_channel_is_slower_and_leaves_liquid_between_asperities() {
    let mut straight = track("fig03_drop_channel.ron", 0, 2000, 8, 1250);
    for offset in [1, 2] {
        let more = track("fig03_drop_channel.ron", offset, 2000, 8, 1250);
        straight.velocity.extend(more.velocity);
        straight.left_behind.extend(more.left_behind);
    }
    let fractal = track("fig04_fractal_channel.ron", 0, 2000, 8, 1250);
    let (us, es) = mean_se(&straight.velocity);
    let (uf, ef) = mean_se(&fractal.velocity);
    let (ls, els) = mean_se(&straight.left_behind);
    let (lf, elf) = mean_se(&fractal.left_behind);
    eprintln!(
        "drop velocity: straight {us:.5} +- {es:.5}, fractal {uf:.5} +- {ef:.5}; left behind: straight {ls:.2} +- {els:.2}, fractal {lf:.2} +- {elf:.2}"
    );
    let speed_error = (es * es + ef * ef).sqrt();
    assert!(
        us - uf > 3.0 * speed_error,
        "not slower: {us} vs {uf} +- {speed_error}"
    );
    let left_error = (els * els + elf * elf).sqrt();
    assert!(
        lf - ls > 3.0 * left_error,
        "no more liquid left: {lf} vs {ls} +- {left_error}"
    );
}

/// What a fig. 5 run gives over its sampled part, sampled every 50 steps and averaged per
/// block: the liquid particles in the first branch (`13 < x < 15` beyond the aperture's
/// upper wall at y = 15.06), the branch cross-sections spanned by liquid (`PoreLiquid`
/// `spanned_sections`) and the kinetic temperature.
struct Branch {
    in_branch: Vec<f64>,
    spanned: Vec<f64>,
    temperature: Vec<f64>,
}

/// Runs `s` for `equilibration` steps, then `blocks` blocks of `block` steps.
fn branch_track(c: &pm_cli::Checked, equilibration: u64, blocks: usize, block: u64) -> Branch {
    let (mut scene, _) = build_scene_with_probes::<DVec2>(c).unwrap();
    let analyses = Analyses::of::<DVec2>(c.scenario(), &mut scene).unwrap();
    for _ in 0..equilibration {
        scene.step().unwrap();
    }
    let mut out = Branch {
        in_branch: Vec::new(),
        spanned: Vec::new(),
        temperature: Vec::new(),
    };
    for _ in 0..blocks {
        let (mut sums, mut n) = ([0.0; 3], 0.0);
        for k in 1..=block {
            scene.step().unwrap();
            if k % 50 != 0 {
                continue;
            }
            let p = scene.particles();
            let mobile: Vec<usize> = (0..p.len()).filter(|&i| !p.frozen[i]).collect();
            let inside = mobile
                .iter()
                .filter(|&&i| {
                    let x = scene.system.bx.wrap(p.pos[i]);
                    (13.0..15.0).contains(&x.x) && x.y > 15.06025
                })
                .count();
            let named = analyses.measure(p, &scene.system.bx, scene.time());
            let spanned = named
                .iter()
                .find(|(n, _)| *n == "spanned_sections")
                .unwrap()
                .1;
            let dof = pmcore::observables::degrees_of_freedom(2, mobile.len(), false);
            let t = pmcore::observables::temperature(pmcore::observables::kinetic_energy(p), dof);
            for (sum, v) in sums.iter_mut().zip([inside as f64, spanned, t]) {
                *sum += v;
            }
            n += 1.0;
        }
        out.in_branch.push(sums[0] / n);
        out.spanned.push(sums[1] / n);
        out.temperature.push(sums[2] / n);
    }
    out
}

/// Reference: the review's fig. 5 finding (qualitative: fluid enters the side branches and
/// bridges them), on `fig05_fracture_aperture_wetting.ron` (fluid-wall attraction four
/// times fluid-fluid) against the same file with fig05's walls (twice), the control.
/// Statistical error: block averages (10 blocks of 10 time units over t = 100..200 for the
/// wetting walls, where a bridge has formed on every seed tried; 5 blocks over t = 50..100
/// for the control, which holds steady), the standard error of each mean. The wetting walls
/// must put more liquid in the first branch than the control by three combined standard
/// errors, and span its cross-sections a share of the time three standard errors above 0,
/// which the control never does. Measured on seeds 505/506/507: 13-17 particles in the
/// branch at t = 200 against 5-7, spanned 0.29 +- 0.06, 0.64 +- 0.09, 0.29 +- 0.08 against 0.
/// The temperature holds (within 0.02 of the thermostat's 0.5: four standard errors of
/// about 0.0025 plus the integrator's own bias at dt = 0.01 with these walls, -0.006 +-
/// 0.0013 in `walls.rs`'s channel; the mirror bounce ran this set-up at 0.84).
/// Cost: 20000 + 10000 steps of 715 particles, about 30 s on two threads.
#[test]
fn liquid_enters_a_side_branch_and_bridges_it_with_strongly_wetting_walls() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/fig05_fracture_aperture_wetting.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let wetting = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let control_text = text.replace(
        r#"("L", "W"), s_r: 37.5, r0_r: 0.73, s_a: 39.375"#,
        r#"("L", "W"), s_r: 37.5, r0_r: 0.73, s_a: 19.6875"#,
    );
    assert_ne!(control_text, text);
    let control = pm_cli::load_str(&control_text, "control").unwrap();
    let w = branch_track(wetting.checked(), 10000, 10, 1000);
    let c = branch_track(control.checked(), 5000, 5, 1000);
    let (nw, enw) = mean_se(&w.in_branch);
    let (nc, enc) = mean_se(&c.in_branch);
    let (sw, esw) = mean_se(&w.spanned);
    let (sc, _) = mean_se(&c.spanned);
    let (tw, _) = mean_se(&w.temperature);
    eprintln!(
        "first branch: wetting {nw:.2} +- {enw:.2} particles, spanned {sw:.3} +- {esw:.3}, kT {tw:.4}; control {nc:.2} +- {enc:.2}, spanned {sc:.3}"
    );
    let error = (enw * enw + enc * enc).sqrt();
    assert!(nw - nc > 3.0 * error, "{nw} vs {nc} +- {error}");
    assert!(sw > 3.0 * esw, "spanned {sw} +- {esw}");
    assert_eq!(sc, 0.0, "the control bridged its branch");
    assert!((tw - 0.5).abs() < 0.02, "kT {tw}");
}
