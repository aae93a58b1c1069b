//! The Morse fcc solid (`scenarios/morse_fcc.ron`) against the analytic lattice sum: at rest
//! on its perfect lattice, the potential energy per particle is `(1/2) sum_j u(r_j)` and the
//! virial pressure `(rho / 6) sum_j r_j f(r_j)` (`f = -u'`), both over the lattice vectors
//! `r_j = (a/2) (i, j, k)`, `i + j + k` even, shorter than the cutoff: the shells of the fcc
//! lattice (12 at `a / sqrt 2`, 6 at `a`, 24 at `a sqrt(3/2)`, ...), enumerated here directly,
//! with the closed form of the potential (not the engine's kernel, not the pair loop).
//!
//! Tolerance: both are sums of about 80 terms per particle, each within a few ulps; the scene
//! sums 500 particles' worth through the pair loop: 1e-12 relative to the sum of the terms'
//! magnitudes.

use pm_cli::load_file;
use pm_cli::scenario::{InteractionSpec, SystemSpec, VelocitySpec};
use pmcore::DVec3;

#[test]
fn static_fcc_lattice_energy_and_pressure_match_the_lattice_sum() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/morse_fcc.ron");
    let mut loaded = load_file(&path).unwrap();
    loaded.edit(|s| s.velocities = VelocitySpec::Zero).unwrap();
    let s = loaded.scenario();
    let SystemSpec::Lattice { density, .. } = s.system else {
        panic!("morse_fcc.ron starts on a lattice");
    };
    let InteractionSpec::Morse { pairs, .. } = &s.interactions[0] else {
        panic!("morse_fcc.ron is a Morse solid");
    };
    let p = &pairs[0];
    let (d0, alpha, r0, rc) = (p.d0, p.alpha, p.r0, p.cutoff);
    let u = |r: f64| {
        let e = (-alpha * (r - r0)).exp();
        d0 * (e * e - 2.0 * e)
    };
    let f = |r: f64| {
        let e = (-alpha * (r - r0)).exp();
        2.0 * alpha * d0 * (e * e - e)
    };
    let a = (4.0 / density).cbrt();
    let reach = (2.0 * rc / a).ceil() as i32;
    let (mut energy, mut virial, mut scale, mut neighbours) = (0.0, 0.0, 0.0, 0);
    for i in -reach..=reach {
        for j in -reach..=reach {
            for k in -reach..=reach {
                let r = 0.5 * a * f64::from(i * i + j * j + k * k).sqrt();
                if (i + j + k) % 2 != 0 || r == 0.0 || r >= rc {
                    continue;
                }
                // Shifted: u(r) - u(rc).
                energy += 0.5 * (u(r) - u(rc));
                virial += r * f(r);
                scale += (r * f(r)).abs();
                neighbours += 1;
            }
        }
    }
    let pressure = density * virial / 6.0;
    let mut scene = pm_cli::build::build_scene::<DVec3>(loaded.checked()).unwrap();
    let n = scene.particles().len() as f64;
    let obs = scene.observe();
    let per_particle = obs.potential / n;
    eprintln!(
        "Morse fcc, {neighbours} neighbours within rc: E/N = {per_particle} (lattice sum {energy}), P = {} (lattice sum {pressure})",
        obs.pressure
    );
    assert_eq!(obs.kinetic, 0.0);
    assert!(
        (per_particle - energy).abs() <= 1e-12 * energy.abs(),
        "E/N = {per_particle}, lattice sum {energy}"
    );
    assert!(
        (obs.pressure - pressure).abs() <= 1e-12 * density * scale / 6.0,
        "P = {}, lattice sum {pressure}",
        obs.pressure
    );
}
