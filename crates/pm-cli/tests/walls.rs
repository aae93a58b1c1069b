//! Walls through the scenario front end: the figure scenarios build frozen walls of the
//! wall species at the fill density with no fluid particle in the solid; a scene without
//! walls pays nothing for them (work counters); the hard cases of the issue (a drop touching
//! a wall at the start, pore throats narrower than the interaction range, grains across the
//! periodic boundary) run stably with no fluid particle ever inside the solid; bad walls
//! sections are refused with located messages.

use pm_cli::build::{build_scene, walls::geometry};
use pm_cli::load_str;
use pm_walls::{Geometry, Packing, PorousMedium, mobile_inside};
use pmcore::{DVec2, RandomSource, Scene, SimBox};
use pmcore::{observables, work};
use std::path::Path;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A small 2D wetting-drop scene: fluid "L" on a lattice at density 3.1 (the liquid
/// coexistence density of this fluid, docs/scenarios.md) in a box periodic in x,
/// walls "W", with `walls` as the walls section (empty: no walls) and gravity `g` along x.
fn scenario(walls: &str, kt: f64, g: f64, cells: [usize; 2], periodic_y: bool) -> String {
    format!(
        r#"Scenario(
    name: "walls_test",
    dimension: 2,
    seed: 17,
    species: [(name: "L", mass: 1.0), (name: "W", mass: 1.0)],
    system: Lattice(kind: Fcc, density: 3.1, cells: [{cx}, {cy}], species: "L", periodic: (true, {periodic_y}, true)),
    velocities: MaxwellBoltzmann(kt: {kt}),
    {walls}
    interactions: [
        KernelAttraction(kernel: CubicBSpline, pairs: [
            (species: ("L", "L"), s_r: 18.75, r0_r: 0.73, s_a: 9.84375, r0_a: 1.0),
            (species: ("L", "W"), s_r: 37.5, r0_r: 0.73, s_a: 19.6875, r0_a: 1.0),
            (species: ("W", "W"), s_r: 18.75, r0_r: 0.73, s_a: 9.84375, r0_a: 1.0),
        ]),
        Dpd(kt: {kt}, pairs: [
            (species: ("L", "L"), a: 0.0, gamma: 4.5, cutoff: 1.0),
            (species: ("L", "W"), a: 0.0, gamma: 4.5, cutoff: 1.0),
            (species: ("W", "W"), a: 0.0, gamma: 0.0, cutoff: 1.0),
        ]),
        Gravity(acceleration: [{g}, 0.0], species: ["L"]),
    ],
    integrator: GrootWarren(dt: 0.01, lambda: 0.65, skin: 0.3),
    run: (steps: 100, sample_every: 10, frame_every: 0),
)"#,
        cx = cells[0],
        cy = cells[1],
    )
}

/// Builds the scene and its geometry.
fn scene_and_geometry(text: &str) -> (Scene<DVec2>, Box<dyn Geometry<DVec2>>) {
    let loaded = load_str(text, "walls_test").unwrap_or_else(|e| panic!("{e}"));
    let s = loaded.scenario();
    let scene = build_scene::<DVec2>(loaded.checked()).unwrap_or_else(|e| panic!("{e}"));
    let g = geometry(s, s.walls.as_ref().unwrap(), &scene.system.bx).unwrap();
    (scene, g)
}

/// Steps `steps` times; after each, no fluid particle may be inside the solid, and the
/// energy stays bounded: the kinetic temperature of the fluid (its mean flow included) stays
/// below 3 `kt` while the lattice start relaxes (it releases or takes up potential energy:
/// measured down to 0.5 `kt` in the first 20 steps) and within 50 % of
/// the thermostat's `kt` after the first 200 steps (2 time units, many times the DPD
/// thermostat's relaxation time). Reference: the thermostat's temperature; for N >= 250
/// fluid particles in 2D its relative fluctuation is `sqrt(2 / (2 N))` <= 6 % and the
/// driven flow adds a few per cent of `kt`, so 50 % is eight standard deviations of a stable
/// run while a blow-up (a particle shot out of an overlap) exceeds it by orders of
/// magnitude (measured: at most 1.24 `kt` for the drop, 1.06 `kt` in the porous medium).
/// Returns the largest `T / kt` after the first 200 steps.
fn run_clean(scene: &mut Scene<DVec2>, g: &dyn Geometry<DVec2>, steps: u64, kt: f64) -> f64 {
    let mut hottest: f64 = 0.0;
    for _ in 0..steps {
        scene
            .step()
            .unwrap_or_else(|e| panic!("step {}: {e}", scene.step_count()));
        let p = scene.particles();
        let inside = mobile_inside(g, p, &scene.system.bx);
        assert!(
            inside.is_empty(),
            "step {}: {} fluid particles inside the solid",
            scene.step_count(),
            inside.len()
        );
        let mobile = (0..p.len()).filter(|&i| !p.frozen[i]).count();
        let dof = observables::degrees_of_freedom(2, mobile, false);
        let t = observables::temperature(observables::kinetic_energy(p), dof) / kt;
        let settled = scene.step_count() > 200;
        assert!(
            t < 3.0 && (!settled || (t - 1.0).abs() < 0.5),
            "step {}: kinetic temperature {t} kT",
            scene.step_count()
        );
        if settled {
            hottest = hottest.max(t);
        }
    }
    hottest
}

/// Area of the frozen layer `0 < sd <= thickness`, counted on a grid of `h`-sized cells.
fn layer_area(g: &dyn Geometry<DVec2>, l: DVec2, thickness: f64, h: f64) -> f64 {
    let (nx, ny) = ((l.x / h) as usize, (l.y / h) as usize);
    let mut cells = 0usize;
    for i in 0..nx {
        for j in 0..ny {
            let d = g.signed_distance(DVec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h));
            cells += usize::from(d > 0.0 && d <= thickness);
        }
    }
    cells as f64 * h * h
}

/// The figure scenarios: frozen particles are exactly those of the wall species, at rest,
/// and no fluid particle starts in the solid. The wall density equals the fill density 3.1:
/// in fig03 exactly (three lattice rows of 75 per wall in a layer of 2 x 60.24 x 1.2048:
/// 450 particles); in fig04, whose rough walls cut the lattice anywhere, within 5 % (the
/// rows cut by a rough surface average out over the 60-long walls: the layer holds ~450
/// particles, so the counting fluctuation is about sqrt(450)/450 = 5 % at worst for a
/// random cut; the grid of 0.05 cells adds well under 1 %).
#[test]
fn figure_scenarios_build_frozen_walls_at_the_fluid_density() {
    for name in ["fig03_drop_channel", "fig04_fractal_channel"] {
        let loaded = pm_cli::load_file(&root().join(format!("scenarios/{name}.ron"))).unwrap();
        let s = loaded.scenario();
        let w = s.walls.as_ref().unwrap();
        let scene = build_scene::<DVec2>(loaded.checked()).unwrap();
        let g = geometry(s, w, &scene.system.bx).unwrap();
        let p = scene.particles();
        let frozen: Vec<usize> = (0..p.len()).filter(|&i| p.frozen[i]).collect();
        assert!(
            frozen
                .iter()
                .all(|&i| p.species[i] == 1 && p.vel[i] == DVec2::ZERO)
        );
        assert!((0..p.len()).all(|i| p.frozen[i] == (p.species[i] == 1)));
        assert!(mobile_inside(&g, p, &scene.system.bx).is_empty());
        let area = layer_area(g.as_ref(), scene.system.bx.lengths(), w.thickness, 0.05);
        let density = frozen.len() as f64 / area;
        eprintln!(
            "{name}: {} wall particles in a layer of area {area:.2}: density {density:.4}; {} fluid",
            frozen.len(),
            p.len() - frozen.len()
        );
        if name == "fig03_drop_channel" {
            assert_eq!(frozen.len(), 450);
        }
        assert!(
            (density - 3.1).abs() < 0.155,
            "{name}: wall density {density}"
        );
        assert!(!scene.momentum_conserved());
    }
}

/// Reference: "a scene without walls pays nothing for them". The same scene with and
/// without a walls section: without, no bounce-back modifier exists and the per-particle
/// passes are those of the integrator alone; with walls, exactly two more per step (the
/// start-of-step copy and the inside test). Counted in a pool of the test's own.
#[test]
fn a_scene_without_walls_pays_nothing_for_them() {
    let walls = r#"walls: (geometry: Channel(width: 8.0), species: "W"),"#;
    let steps = 50;
    let count = |text: &str| {
        let loaded = load_str(text, "walls_test").unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            let mut scene = build_scene::<DVec2>(loaded.checked()).unwrap();
            let names: Vec<String> = scene
                .effects
                .modifiers
                .iter()
                .map(|m| m.name().to_owned())
                .collect();
            work::reset();
            for _ in 0..steps {
                scene.step().unwrap();
            }
            (names, work::totals().particle_passes)
        })
    };
    let (without_names, without) = count(&scenario("", 0.5, 0.0, [20, 16], false));
    let (with_names, with) = count(&scenario(walls, 0.5, 0.0, [20, 16], false));
    assert!(without_names.is_empty(), "{without_names:?}");
    assert_eq!(with_names, ["bounce-back"]);
    assert_eq!(with, without + 2 * steps, "{with} vs {without}");
}

/// Hard case: the drop's edge exactly touches the lower wall at the start (centre 5 above
/// the wall surface, radius 5). Stable, and no fluid particle ends a step in the solid.
#[test]
fn a_drop_touching_a_wall_at_the_start_is_stable() {
    // Box 16.064 high (20 cells of 0.8032), channel 10 wide about 8.032: lower wall at 3.032.
    let walls = r#"walls: (geometry: Channel(width: 10.0), species: "W",
        fluid: Drop(centre: [10.0, 8.032], radius: 5.0)),"#;
    let (mut scene, g) = scene_and_geometry(&scenario(walls, 0.5, 0.02, [40, 20], false));
    let hottest = run_clean(&mut scene, g.as_ref(), 1000, 0.5);
    eprintln!("drop touching a wall: hottest {hottest:.3} kT");
}

/// Hard case: pore throats narrower than the interaction range (gap 0.3 < rc = 1) and
/// grains across the periodic boundary of a box periodic in both axes; hot fluid
/// (kT = 5) driven by gravity 0.2. Stable, no fluid particle inside the solid.
#[test]
fn narrow_throats_and_grains_across_the_boundary_are_stable() {
    let walls = r#"walls: (geometry: Porous(porosity: 0.6, min_radius: 1.0, max_radius: 2.0, gap: 0.3), species: "W"),"#;
    let text = scenario(walls, 5.0, 0.2, [28, 28], true);
    let (mut scene, g) = scene_and_geometry(&text);
    // The same packing, inspected: throats below the range, a grain across an edge.
    let bx = scene.system.bx;
    let packing = Packing {
        porosity: 0.6,
        min_radius: 1.0,
        max_radius: 2.0,
        gap: 0.3,
        fracture: None,
        attempts: 1_000_000,
    };
    let m = PorousMedium::pack(
        SimBox::periodic(bx.lengths()).unwrap(),
        &packing,
        &RandomSource::new(17),
    )
    .unwrap();
    let l = bx.lengths();
    assert!(
        m.narrowest_throat() < 1.0,
        "throat {}",
        m.narrowest_throat()
    );
    assert!(
        m.grains().iter().any(|gr| {
            let c = gr.centre;
            c.x < gr.radius || c.y < gr.radius || c.x > l.x - gr.radius || c.y > l.y - gr.radius
        }),
        "no grain crosses the periodic boundary"
    );
    assert!((g.fluid_fraction(l, 200) - m.porosity()).abs() < 0.01);
    let hottest = run_clean(&mut scene, g.as_ref(), 1000, 5.0);
    eprintln!("narrow throats, grains across the boundary: hottest {hottest:.3} kT");
}

/// A random geometry that misses its target is refused when the scene is built, saying what
/// was reached and what to change.
#[test]
fn an_unreachable_porosity_is_refused_with_a_clear_message() {
    let walls = r#"walls: (geometry: Porous(porosity: 0.1, min_radius: 2.0, max_radius: 2.0, gap: 0.5, attempts: 20000), species: "W"),"#;
    let loaded = load_str(&scenario(walls, 0.5, 0.0, [28, 28], true), "walls_test").unwrap();
    let err = build_scene::<DVec2>(loaded.checked())
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.starts_with("walls: could not reach porosity 0.1") && err.contains("stopped at"),
        "{err}"
    );
}

/// The review's construction: the fill is first run alone in the whole box, then carved.
/// The frozen layer then has the fluid's density on average: the count in a layer of area
/// A at density 4 fluctuates by about sqrt(4 A) for uncorrelated positions and less for a
/// dense fluid, so 4 sqrt(4 A) bounds it. The build is reproducible (bitwise, from the
/// seed), and the equilibrated walls differ from the lattice's.
#[test]
fn walls_carved_from_an_equilibrated_fill_have_the_fluid_density() {
    let with_steps = |steps: u64| {
        let walls = format!(
            r#"walls: (geometry: Channel(width: 8.0), species: "W", equilibrate: {steps}),"#
        );
        let text =
            scenario(&walls, 0.5, 0.02, [30, 20], false).replace("density: 3.1", "density: 2.5");
        let loaded = load_str(&text, "walls_test").unwrap_or_else(|e| panic!("{e}"));
        let scene = build_scene::<DVec2>(loaded.checked()).unwrap();
        let p = scene.particles();
        let mut wall: Vec<[u64; 2]> = (0..p.len())
            .filter(|&i| p.frozen[i])
            .map(|i| p.pos[i].to_array().map(f64::to_bits))
            .collect();
        wall.sort_unstable();
        (wall, scene.system.bx.lengths())
    };
    let (lattice, _) = with_steps(0);
    let (a, l) = with_steps(300);
    let (b, _) = with_steps(300);
    assert_eq!(a, b, "not reproducible");
    assert_ne!(a, lattice);
    let area = 2.0 * l.x * 1.0;
    let expected = 2.5 * area;
    let n = a.len() as f64;
    eprintln!(
        "{n} wall particles, expected {expected:.1} +- {:.1}",
        (expected).sqrt()
    );
    assert!(
        (n - expected).abs() < 4.0 * expected.sqrt(),
        "{n} vs {expected}"
    );
}

/// 3D where natural: a 2D geometry is extruded along z (here the H = 0.7 fractal channel
/// becomes a slit with rough walls invariant along z). Hot fluid (kT = 5) with gravity 0.2
/// never ends a step in the 3D solid over 500 steps.
#[test]
fn extruded_fractal_slit_in_3d() {
    let text = r#"Scenario(
    name: "slit3d",
    dimension: 3,
    seed: 31,
    species: [(name: "L", mass: 1.0), (name: "W", mass: 1.0)],
    system: Lattice(kind: Fcc, density: 3.0, cells: [8, 8, 3], species: "L", periodic: (true, false, true)),
    velocities: MaxwellBoltzmann(kt: 5.0),
    walls: (geometry: FractalChannel(width: 5.0, hurst: 0.7, rms: 0.3, min_aperture: 2.0), species: "W"),
    interactions: [
        Dpd(kt: 5.0, pairs: [
            (species: ("L", "L"), a: 25.0, gamma: 4.5, cutoff: 1.0),
            (species: ("L", "W"), a: 25.0, gamma: 4.5, cutoff: 1.0),
            (species: ("W", "W"), a: 25.0, gamma: 0.0, cutoff: 1.0),
        ]),
        Gravity(acceleration: [0.2, 0.0, 0.0], species: ["L"]),
    ],
    integrator: GrootWarren(dt: 0.01, lambda: 0.65, skin: 0.3),
    run: (steps: 100, sample_every: 10, frame_every: 0),
)"#;
    let loaded = load_str(text, "slit3d").unwrap_or_else(|e| panic!("{e}"));
    let s = loaded.scenario();
    let mut scene =
        build_scene::<pmcore::DVec3>(loaded.checked()).unwrap_or_else(|e| panic!("{e}"));
    let g = geometry(s, s.walls.as_ref().unwrap(), &scene.system.bx).unwrap();
    let p = scene.particles();
    assert!(
        p.mobile_count() > 100 && p.mobile_count() < p.len(),
        "no walls or no fluid"
    );
    for _ in 0..500 {
        scene.step().unwrap();
        let inside = mobile_inside(g.as_ref(), scene.particles(), &scene.system.bx);
        assert!(
            inside.is_empty(),
            "step {}: {} inside",
            scene.step_count(),
            inside.len()
        );
    }
}

/// A drop placed entirely inside the solid holds no fluid: refused, saying so.
#[test]
fn a_drop_inside_the_solid_is_refused() {
    let walls = r#"walls: (geometry: Channel(width: 6.0), species: "W",
        fluid: Drop(centre: [10.0, 1.5], radius: 0.5)),"#;
    let loaded = load_str(&scenario(walls, 0.5, 0.0, [30, 20], false), "walls_test").unwrap();
    let err = build_scene::<DVec2>(loaded.checked())
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("no fill particle lies in the fluid region"),
        "{err}"
    );
}

/// A `Block` fluid region keeps exactly the fluid-side fill particles within the box
/// `lo <= x < hi` (oracle: the same scene with the whole fill as fluid, filtered by hand),
/// and the walls are the same in both.
#[test]
fn a_block_fluid_region_keeps_the_fill_within_it() {
    let (lo, hi) = ([4.0, 3.5], [14.0, 11.0]);
    let block = format!(
        r#"walls: (geometry: Channel(width: 8.0), species: "W",
        fluid: Block(lo: {lo:?}, hi: {hi:?})),"#
    );
    let fill = r#"walls: (geometry: Channel(width: 8.0), species: "W"),"#;
    let positions = |walls: &str| {
        let (scene, _) = scene_and_geometry(&scenario(walls, 0.5, 0.0, [30, 20], false));
        let p = scene.particles();
        let of = |frozen: bool| -> Vec<DVec2> {
            p.slots_by_id()
                .iter()
                .map(|&k| k as usize)
                .filter(|&k| p.frozen[k] == frozen)
                .map(|k| p.pos[k])
                .collect()
        };
        (of(false), of(true))
    };
    let (in_block, block_walls) = positions(&block);
    let (all_fluid, fill_walls) = positions(fill);
    let inside = |x: &DVec2| (0..2).all(|a| lo[a] <= x[a] && x[a] < hi[a]);
    let expected: Vec<DVec2> = all_fluid.into_iter().filter(inside).collect();
    assert!(expected.len() > 100, "{} particles", expected.len());
    assert_eq!(in_block, expected);
    assert_eq!(block_walls, fill_walls);
}

/// Hard case: strongly wetting walls. With the fluid-wall attraction four times the
/// fluid-fluid one (`s_a` 39.375, repulsion kept at twice), the walls pull the fluid into the
/// pockets between their surface particles, and the contact particles are bounced back
/// thousands of times per time unit. A mirror bounce (the path retraced past the crossing
/// point, the end velocity reversed) gave each an energy of order `|f| |v| dt` and heated
/// this channel to kT = 0.770 +- 0.003 and 0.784 +- 0.003 (two seeds, t = 200) at dt = 0.01,
/// 0.61 at dt = 0.005 (thermostat 0.5); the same scene without bounce-back holds 0.496.
/// Bounce-back now returns a particle to its start-of-step state with the velocity reversed
/// (the time reversal of the step, `pm_walls::BounceBack`), which exchanges no energy.
///
/// Reference: the DPD thermostat's kT = 0.5 (the integrator's own bias at dt = 0.01 is
/// below 1e-3 here: 0.4999 +- 0.003 with the file's walls, which never bounce). Statistical
/// error: the block-averaged standard error of the kinetic temperature over 500 samples
/// (t = 10..60; about 0.003); the test asks for the thermostat's value within four of
/// them (a false failure once in 1e4 runs), against the old scheme's excess of 90 of them.
/// Cost: 6000 steps of 420 particles, about 2 s.
#[test]
fn strongly_wetting_walls_hold_the_temperature() {
    let walls = r#"walls: (geometry: Channel(width: 6.0241, centre: 6.4258), species: "W",
        thickness: 1.2048),"#;
    let base = scenario(walls, 0.5, 0.0, [20, 16], false);
    let text = base.replace(
        r#"("L", "W"), s_r: 37.5, r0_r: 0.73, s_a: 19.6875"#,
        r#"("L", "W"), s_r: 37.5, r0_r: 0.73, s_a: 39.375"#,
    );
    assert_ne!(text, base);
    let loaded = load_str(&text, "walls_test").unwrap_or_else(|e| panic!("{e}"));
    let (mut scene, probes) =
        pm_cli::build::build_scene_with_probes::<DVec2>(loaded.checked()).unwrap();
    let g = geometry(
        loaded.scenario(),
        loaded.scenario().walls.as_ref().unwrap(),
        &scene.system.bx,
    )
    .unwrap();
    let mut temperatures = Vec::new();
    for step in 1..=6000 {
        scene.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
        if step > 1000 && step % 10 == 0 {
            let p = scene.particles();
            assert!(mobile_inside(&g, p, &scene.system.bx).is_empty());
            let mobile = (0..p.len()).filter(|&i| !p.frozen[i]).count();
            let dof = observables::degrees_of_freedom(2, mobile, false);
            temperatures.push(observables::temperature(
                observables::kinetic_energy(p),
                dof,
            ));
        }
    }
    let bounces = probes
        .sample(scene.particles())
        .into_iter()
        .find(|(n, _)| *n == "bounces")
        .unwrap()
        .1;
    let t = pm_cli::stats::estimate(&temperatures);
    eprintln!(
        "strongly wetting walls, dt 0.01: kT = {:.4} +- {:.4} ({} samples), {bounces} bounces",
        t.mean, t.stderr, t.samples
    );
    assert!(
        bounces > 1e4,
        "{bounces} bounces: the hard case is not exercised"
    );
    assert!(
        (t.mean - 0.5).abs() < 4.0 * t.stderr,
        "kT = {} +- {}",
        t.mean,
        t.stderr
    );
}
