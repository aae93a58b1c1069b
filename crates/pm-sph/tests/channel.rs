//! Channel flows between fixed boundary particles (Morris, Fox and Zhu 1997, J. Comput.
//! Phys. 136, 214, section 4): body-force driven Poiseuille flow and Couette flow, against
//! the analytic series solutions (their eqs. 21 and 22) at several times of the transient
//! and at steady state, at 10 and 20 particles across in CI and at 40 (as in their runs) in
//! an ignored test.
//!
//! Reduced units: channel width L = 1, density 1, kinematic viscosity nu = 1, so the
//! viscous time is L^2 / nu = 1. Poiseuille: body force g = 8 (peak steady velocity
//! g L^2 / (8 nu) = 1); Couette: the top plate moves at v0 = 1. Reynolds number 1; Tait
//! fluid with c0 = 10 (Mach 0.1). Quintic kernel with h = dx (support 3 dx) as Morris et
//! al.; walls of four lattice rows (the support plus one row, so that the wall particles that
//! reach the fluid have a complete density sum). The times are Morris et al.'s
//! nu t / L^2 = 0.0225, 0.045, 0.1125, 0.225 and 1 (steady: the slowest transient mode is
//! then down by exp(-pi^2) = 5e-5).
//!
//! Tolerance: the 2 % of the peak velocity.

mod common;

use common::{kernel, particles, scene, sph, tait_species};
use pm_sph::{DEFAULT_BETA_MAX, DensityForm, WallPlane};
use pmcore::fields::BodyForce;
use pmcore::{DVec2, ForceTerm, KernelKind, Scene, SimBox};

const ALONG: usize = 10;
const WALL_ROWS: usize = 4;
const NU: f64 = 1.0;
const TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.0];

fn poiseuille(y: f64, t: f64, g: f64) -> f64 {
    pm_sph::channel_flow::poiseuille(y, t, g, NU, 1.0)
}

fn couette(y: f64, t: f64, v0: f64) -> f64 {
    pm_sph::channel_flow::couette(y, t, v0, NU, 1.0)
}

/// The largest `|v_x - v(y, t)|` over the fluid particles at each of [`TIMES`], for walls
/// moving at `v_bottom`, `v_top` and a body force `g`.
/// The channel scene with `across` particles across, body force `g` and top-wall velocity
/// `v_top` (dt at the tightest limit), and the height of the bottom wall surface.
fn channel_scene(across: usize, g: f64, v_top: f64) -> (Scene<DVec2>, f64) {
    let dx = 1.0 / across as f64;
    let wall = WALL_ROWS as f64 * dx;
    let rows = across + 2 * WALL_ROWS;
    let mut pos = Vec::new();
    let mut species = Vec::new();
    for j in 0..rows {
        for i in 0..ALONG {
            pos.push(DVec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx));
            species.push(if j < WALL_ROWS {
                1
            } else if j < WALL_ROWS + across {
                0
            } else {
                2
            });
        }
    }
    let m = dx * dx; // density 1
    let mut p = particles(pos, species, &[m, m, m]);
    for k in 0..p.len() {
        p.frozen[k] = p.species[k] != 0;
        if p.species[k] == 2 {
            p.vel[k] = DVec2::new(v_top, 0.0);
        }
    }
    let bx = SimBox::new(
        DVec2::new(ALONG as f64 * dx, rows as f64 * dx),
        [true, false, true],
    )
    .unwrap();
    let k = kernel::<DVec2>(KernelKind::Quintic, 3.0 * dx);
    let c0 = 11.0;
    let fluid = || tait_species(1.0, c0, 0.0, NU);
    let walls = vec![
        WallPlane {
            species: 1,
            point: DVec2::new(0.0, wall),
            normal: DVec2::new(0.0, 1.0),
            beta_max: DEFAULT_BETA_MAX,
        },
        WallPlane {
            species: 2,
            point: DVec2::new(0.0, wall + 1.0),
            normal: DVec2::new(0.0, -1.0),
            beta_max: DEFAULT_BETA_MAX,
        },
    ];
    let term = sph(k, DensityForm::Mass, vec![fluid(), fluid(), fluid()], walls);
    let limits = term.time_step_limits(g);
    let dt = limits.max_dt();
    let mut terms: Vec<Box<dyn ForceTerm<DVec2>>> = vec![Box::new(term)];
    if g != 0.0 {
        terms.push(Box::new(BodyForce::new(
            DVec2::new(g, 0.0),
            vec![true, false, false],
        )));
    }
    (scene(p, bx, terms, dt, 0.5 * dx), wall)
}

fn channel_errors(
    across: usize,
    g: f64,
    v_top: f64,
    reference: impl Fn(f64, f64) -> f64,
) -> Vec<(f64, f64)> {
    let (mut s, wall) = channel_scene(across, g, v_top);
    let dt = s.system.clock.dt;
    let c0 = 11.0;
    let mut out = Vec::new();
    let mut mach = 0.0f64;
    for &t in &TIMES {
        let steps = ((t - s.time()) / dt).round() as u64;
        for _ in 0..steps {
            s.step().unwrap();
        }
        let p = s.particles();
        let mut worst = 0.0f64;
        for i in 0..p.len() {
            if p.frozen[i] {
                continue;
            }
            let y = p.pos[i].y - wall;
            worst = worst.max((p.vel[i].x - reference(y, s.time())).abs());
            mach = mach.max(p.vel[i].length() / c0);
        }
        out.push((s.time(), worst));
    }
    assert!(mach < 0.1, "Mach {mach}");
    out
}

/// The largest error over the times, relative to `peak`.
fn worst(errors: &[(f64, f64)], peak: f64) -> f64 {
    errors.iter().map(|e| e.1 / peak).fold(0.0, f64::max)
}

/// The CI check at 20 particles across: below the 2 % at every time, and second-order
/// convergence from 10 to 20 across (the error falls by more than 3; measured 4.0 for
/// Poiseuille, 4.3 for Couette), which puts the error at 40 across below a third of that at 20.
fn check(name: &str, errors10: &[(f64, f64)], errors20: &[(f64, f64)], peak: f64) {
    for (t, e) in errors20 {
        eprintln!(
            "{name} 20 across, t = {t:.4}: max |v - v_exact| / v_peak = {:.5}",
            e / peak
        );
    }
    let (w10, w20) = (worst(errors10, peak), worst(errors20, peak));
    eprintln!(
        "{name}: worst error 10 across {w10:.5}, 20 across {w20:.5}, ratio {:.2}",
        w10 / w20
    );
    assert!(
        w20 < 0.02,
        "{name}: error {w20} of the peak velocity at 20 across"
    );
    assert!(
        w10 / w20 > 3.0,
        "{name}: error ratio 10 -> 20 across {} (not second order)",
        w10 / w20
    );
}

#[test]
fn poiseuille_flow_matches_the_series_solution() {
    let g = 8.0;
    let run = |across| channel_errors(across, g, 0.0, |y, t| poiseuille(y, t, g));
    check("Poiseuille", &run(10), &run(20), g / (8.0 * NU));
}

#[test]
fn couette_flow_matches_the_series_solution() {
    let v0 = 1.0;
    let run = |across| channel_errors(across, 0.0, v0, |y, t| couette(y, t, v0));
    check("Couette", &run(10), &run(20), v0);
}

/// The resolution, 40 particles across (about 10 s each in release mode). Measured:
/// Poiseuille 0.088 %, Couette 0.063 % of the peak velocity at worst over the five times.
#[test]
fn forty_across_within_two_percent() {
    let g = 8.0;
    let p = channel_errors(40, g, 0.0, |y, t| poiseuille(y, t, g));
    let c = channel_errors(40, 0.0, 1.0, |y, t| couette(y, t, 1.0));
    let (wp, wc) = (worst(&p, g / (8.0 * NU)), worst(&c, 1.0));
    eprintln!("40 across: Poiseuille {wp:.5}, Couette {wc:.5}");
    assert!(wp < 0.02 && wc < 0.02);
}

/// With walls (the Morris path of the pair pass) and a body force, the trajectory is bitwise
/// the same on 1 and 2 threads.
#[test]
fn channel_is_the_same_on_one_and_two_threads() {
    let run = |threads| common::state_after(threads, 300, || channel_scene(20, 8.0, 1.0).0);
    assert!(
        run(1) == run(2),
        "the channel trajectories differ between 1 and 2 threads"
    );
}

/// The steady Poiseuille profile between the particles (`PointSums`): at 200 random points of
/// the channel (walls' surfaces included), the linear fit of the fluid particles' velocities
/// (volumes `m / rho` from the summed density, walls included) against the series solution at
/// `t = 1`, 20 particles across. Tolerance: the 2 % of the peak velocity. Expected
/// error: the particles' own (0.33 % at worst, `check` above) plus the fit's on a parabola,
/// `(g / 2 nu) <(y_j - y)^2>_w`, of order `4 (dx)^2 = 1 %` for a support of 3 dx (largest
/// where the neighbourhood is one-sided, at the walls). Measured: 1.04 % of the peak.
#[test]
fn poiseuille_profile_between_the_particles() {
    use pm_sph::PointSums;
    let g = 8.0;
    let (mut s, wall) = channel_scene(20, g, 0.0);
    let steps = (1.0 / s.system.clock.dt).round() as u64;
    for _ in 0..steps {
        s.step().unwrap();
    }
    let (p, bx) = (s.particles(), s.system.bx);
    let k = kernel::<DVec2>(KernelKind::Quintic, 3.0 / 20.0);
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| !p.frozen[i]).collect();
    let pos: Vec<DVec2> = fluid.iter().map(|&i| p.pos[i]).collect();
    let rho = PointSums::new(&pos, &p.pos, &bx, &k)
        .unwrap()
        .density(|j| p.mass(j));
    let vol: Vec<f64> = fluid
        .iter()
        .zip(&rho)
        .map(|(&i, r)| p.mass(i) / r)
        .collect();
    let vx: Vec<f64> = fluid.iter().map(|&i| p.vel[i].x).collect();
    let along = bx.lengths().x;
    let points: Vec<DVec2> = (0..200u32)
        .map(|q| {
            let u = |k| 0.5 * (1.0 + common::jitter(4, q, k));
            DVec2::new(along * u(0), wall + u(1))
        })
        .collect();
    let fit = PointSums::new(&points, &pos, &bx, &k)
        .unwrap()
        .linear_fit(&vol, &vx);
    let worst = points
        .iter()
        .zip(&fit)
        .map(|(r, f)| (f.expect("fluid in reach").0 - poiseuille(r.y - wall, s.time(), g)).abs())
        .fold(0.0, f64::max);
    let peak = g / (8.0 * NU);
    eprintln!(
        "Poiseuille profile between the particles, 20 across: max error {:.5} of the peak",
        worst / peak
    );
    assert!(
        worst < 0.02 * peak,
        "error {worst} of the peak velocity {peak}"
    );
}
