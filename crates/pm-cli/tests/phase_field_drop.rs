//! Fig. 10 (scenarios/fig10_phase_field_drop.ron): under phase-field SPH a rectangular block
//! of van der Waals liquid relaxes into a round drop, and with the Morris damping on, the
//! energy `E_kin + E` (E the phase-field free energy, the scene's potential energy) never
//! rises beyond the integrator's own error, measured on the same scene without damping.

use pm_analysis::droplet::largest_droplet;
use pm_cli::build::build_scene;
use pm_cli::load_file;
use pm_cli::scenario::{InteractionSpec, Scenario};
use pmcore::{DVec2, Observables, Observer, ObserverError, Particles, SimBox};
use std::path::Path;
use std::sync::{Arc, Mutex};

/// One sample: the observables, and the drop's asphericity, radius and liquid density.
#[derive(Clone, Debug)]
struct Sample {
    obs: Observables,
    asphericity: f64,
    radius: f64,
    liquid_density: f64,
}

/// Records a [`Sample`] every `every` steps.
struct DropLog {
    every: u64,
    bx: SimBox<DVec2>,
    link: f64,
    rows: Arc<Mutex<Vec<Sample>>>,
}

impl Observer<DVec2> for DropLog {
    fn every(&self) -> u64 {
        self.every
    }
    fn observe(&mut self, obs: &Observables, p: &Particles<DVec2>) -> Result<(), ObserverError> {
        let d = largest_droplet(p, &self.bx, self.link, None, |_| true)
            .expect("valid droplet analysis")
            .expect("a drop");
        self.rows.lock().unwrap().push(Sample {
            obs: obs.clone(),
            asphericity: d.asphericity,
            radius: d.radius,
            liquid_density: d.liquid_density,
        });
        Ok(())
    }
}

fn fig10() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig10_phase_field_drop.ron");
    load_file(&path).unwrap().scenario().clone()
}

/// Runs `s` for `steps` steps, sampling every `every` (box 50 x 50, link = the support 2.5,
/// as the scenario's `Droplet` analysis).
fn run(s: &Scenario, steps: u64, every: u64) -> Vec<Sample> {
    let mut scene = build_scene::<DVec2>(&pm_cli::check(s).unwrap()).unwrap();
    let rows = Arc::new(Mutex::new(Vec::new()));
    scene.add_observer(Box::new(DropLog {
        every,
        bx: SimBox::periodic(DVec2::splat(50.0)).unwrap(),
        link: 2.5,
        rows: rows.clone(),
    }));
    scene.observe_now().unwrap();
    for _ in 0..steps {
        scene.step().unwrap();
    }
    rows.lock().unwrap().clone()
}

fn total(x: &Sample) -> f64 {
    x.obs.kinetic + x.obs.potential
}

/// The largest rise of `f` over any earlier sample's lowest value.
fn largest_rise(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> f64 {
    let mut low = f64::INFINITY;
    let mut rise = 0.0f64;
    for x in samples {
        rise = rise.max(f(x) - low);
        low = low.min(f(x));
    }
    rise
}

/// The drop of fig. 10 over t = 50 (1000 steps).
///
/// Energy: with viscosity, `E_kin + E` is a Lyapunov function of the continuous dynamics
/// (pm-sph `PhaseField` docs: the viscous power is `<= 0`; the attraction on the doubled
/// kernel is a conservative pair potential), and velocity Verlet adds a bounded oscillating
/// error. That error is measured here on the same scene with the viscosity set to 0 over the
/// same 1000 steps: its largest excursion `|E_tot(t) - E_tot(0)|` (measured 0.050, 0.14 % of
/// the 36 the block releases). A rise between samples of the damped run is at most the
/// error's peak-to-peak, twice that excursion: the band allowed to `E_kin + E` (measured
/// rises: none, at every 5th step). The free energy `E` alone is not a Lyapunov function
/// (the drop rings, trading kinetic for surface energy): its largest rise is printed
/// (measured 0.098, 0.3 % of the energy released), not asserted.
///
/// Shape: the 30 x 12 rectangle starts at `kappa^2 = ((30^2 - 12^2) / (30^2 + 12^2))^2 =
/// 0.524` (gyration tensor of a uniform rectangle, up to the jitter); a disc has 0. Measured
/// 2.0e-4 at t = 50. Asserted: below 0.005 at t = 50 (axis ratio below 1.15).
/// Liquid density: the coexisting liquid of the Maxwell construction at kT = 0.6, 1.633
/// (plus the Laplace pressure's small compression); the analysis counts the ~90 particles
/// within R/2 of the centre, and the particles near that circle (about 30) make the count
/// uncertain by a few, so 5 % is allowed (measured +0.4 %).
/// Radius: the disc of the same particles at the measured liquid density, `R =
/// sqrt(N / (pi rho_l))`; the drop's surface layer (about a kernel width) is less dense than
/// its core, so the gyration radius is a little larger: measured +1.7 %, asserted within 3 %.
#[test]
fn block_relaxes_into_a_round_drop_with_falling_free_energy() {
    let steps = 1000;
    let mut inviscid = fig10();
    for inter in &mut inviscid.interactions {
        if let InteractionSpec::SphPhaseField { fluids, .. } = inter {
            for f in fluids {
                f.viscosity = 0.0;
            }
        }
    }
    let free = run(&inviscid, steps, 5);
    let excursion = free
        .iter()
        .map(|x| (total(x) - total(&free[0])).abs())
        .fold(0.0, f64::max);
    let band = 2.0 * excursion;

    let damped = run(&fig10(), steps, 5);
    let (first, last) = (&damped[0], &damped[damped.len() - 1]);
    let released = total(first) - total(last);
    let rise_total = largest_rise(&damped, total);
    let rise_free = largest_rise(&damped, |x| x.obs.potential);
    eprintln!(
        "inviscid excursion {excursion:.3e}; damped: E_kin + E {:.4} -> {:.4} (released {released:.3}), \
         largest rise {rise_total:.2e} (band {band:.2e}); free energy alone: largest rise {rise_free:.2e}",
        total(first),
        total(last),
    );
    assert!(
        rise_total <= band,
        "E_kin + E rose by {rise_total} (band {band})"
    );
    assert!(
        rise_free <= band,
        "the free energy rose by {rise_free} (band {band})"
    );
    assert!(released > 100.0 * band, "the drop released only {released}");

    let r_disc = (360.0 / (std::f64::consts::PI * last.liquid_density)).sqrt();
    eprintln!(
        "kappa^2 {:.4} -> {:.2e}; R {:.3} (disc at rho_l = {:.3}: {r_disc:.3})",
        first.asphericity, last.asphericity, last.radius, last.liquid_density
    );
    assert!(
        (first.asphericity - 0.524).abs() < 0.01,
        "start {}",
        first.asphericity
    );
    assert!(
        last.asphericity < 0.005,
        "kappa^2 = {} at t = 50",
        last.asphericity
    );
    let (_, maxwell) = pm_sph::VanDerWaals::new(2.0, 0.5, 0.6, 1.6)
        .unwrap()
        .coexistence()
        .unwrap();
    eprintln!(
        "liquid density {:.4} (Maxwell {maxwell:.4})",
        last.liquid_density
    );
    assert!(
        (last.liquid_density / maxwell - 1.0).abs() < 0.05,
        "liquid density {} against {maxwell}",
        last.liquid_density
    );
    assert!(
        (last.radius / r_disc - 1.0).abs() < 0.03,
        "R = {} against {r_disc}",
        last.radius
    );
}

/// The `Block` system of fig. 10: 30 x 12 sites of the square lattice at density 1.6
/// (spacing `a0 = 1.6^(-1/2)`), centred in the 50 x 50 box, each moved by at most `0.1 a0`
/// per axis (`jitter: 0.1`), and actually moved (not all on the lattice).
#[test]
fn block_is_centred_and_jittered() {
    let scene = build_scene::<DVec2>(&pm_cli::check(&fig10()).unwrap()).unwrap();
    let p = scene.particles();
    assert_eq!(p.len(), 360);
    let a0 = 1.6f64.powf(-0.5);
    let (half_x, half_y) = (15.0 * a0, 6.0 * a0);
    let mut largest_offset = 0.0f64;
    for r in &p.pos {
        let (x, y) = (r.x - 25.0, r.y - 25.0);
        assert!(
            x.abs() <= half_x && y.abs() <= half_y,
            "site ({x}, {y}) outside the block"
        );
        // Offset from the nearest lattice site (sites at (k + 1/2) a0 from the block's corner).
        for (c, half) in [(x, half_x), (y, half_y)] {
            let u = (c + half) / a0 - 0.5;
            let off = (u - u.round()).abs() * a0;
            assert!(off <= 0.1 * a0 + 1e-12, "offset {off} beyond the jitter");
            largest_offset = largest_offset.max(off);
        }
    }
    assert!(largest_offset > 0.05 * a0, "the sites were not jittered");
}
