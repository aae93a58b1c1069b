//! The static shear response of a periodic box of a scenario's fluid to the transverse force
//! of `pmcore::CosineForce`, `f_x = m A cos(k y)`, `k = 2 pi / L_y`:
//!
//! `cargo run --release -p pm-cli --example shear_modulus -- SCENARIO A`
//!
//! An elastic solid settles at the displacement `u_x(y) = U cos(k y)` with `G k^2 U = rho A`,
//! so `G = rho A / (k^2 U)`; a liquid flows instead (`U` grows as `rho A t / (eta k^2)`).
//! `U` is the mode's projection of the displacements from the start,
//! `U = 2 sum m dx cos(k y) / sum m` (positions are unwrapped). Prints `U` and the flow
//! amplitude at ten times over the scenario's run, and `G` from the mean `U` of its last
//! fifth (2D; `rho = N m / area`). Used for the zero-temperature fig. 9 SPH fluid
//! (docs/scenarios.md, "fig. 9").

use pm_cli::build::build_scene;
use pmcore::{CosineForce, DVec2, Scene, Vector};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path, amplitude] = args.as_slice() else {
        return Err("usage: shear_modulus SCENARIO A".into());
    };
    let loaded = pm_cli::load_file(path.as_ref())?;
    let s = loaded.scenario();
    if s.dimension != 2 {
        return Err("a 2D scenario, please".into());
    }
    let mut scene: Scene<DVec2> = build_scene(loaded.checked())?;
    let drive = CosineForce::new(amplitude.parse()?, &scene.system.bx)?;
    let k = drive.wavenumber();
    scene.effects.terms.push(Box::new(drive.clone()));
    // Start positions by id (slots change when the neighbour list sorts the particles).
    let p0 = scene.particles();
    let mut reference = vec![DVec2::ZERO; p0.len()];
    for (slot, &id) in p0.id.iter().enumerate() {
        reference[id as usize] = p0.pos[slot];
    }
    let displacement_amplitude = |p: &pmcore::Particles<DVec2>| {
        let (mut proj, mut mass) = (0.0, 0.0);
        for (slot, &id) in p.id.iter().enumerate() {
            let (x, x0) = (p.pos[slot], reference[id as usize]);
            let m = p.mass(slot);
            proj += m * (x.get(0) - x0.get(0)) * (k * x0.get(1)).cos();
            mass += m;
        }
        2.0 * proj / mass
    };
    let steps = s.run.steps;
    let mut tail = Vec::new();
    scene.observe_now()?;
    while scene.step_count() < steps {
        scene.step()?;
        let n = scene.step_count();
        if n.is_multiple_of((steps / 10).max(1)) {
            println!(
                "t = {:8.2}: U = {:.5}, flow amplitude {:.6}",
                scene.time(),
                displacement_amplitude(scene.particles()),
                drive.velocity_amplitude(scene.particles())
            );
        }
        if n > steps * 4 / 5 && n.is_multiple_of(10) {
            tail.push(displacement_amplitude(scene.particles()));
        }
    }
    let u = tail.iter().sum::<f64>() / tail.len() as f64;
    let p = scene.particles();
    let mass: f64 = (0..p.len()).map(|i| p.mass(i)).sum();
    let rho = mass / scene.system.bx.volume();
    println!(
        "rho = {rho:.4}, k = {k:.5}, mean U over the last fifth {u:.5}: G = rho A / (k^2 U) = {:.4}",
        rho * drive.amplitude() / (k * k * u)
    );
    Ok(())
}
