//! The Taylor-Green vortex in SPH: `u = U (sin kx cos ky, -cos kx sin ky)` in a periodic
//! unit square, `k = 2 pi`, decaying as `exp(-2 nu k^2 t)`, so its kinetic energy as
//! `exp(-4 nu k^2 t)`. 32 x 32 particles, quintic kernel of support `3 dx`, Tait fluid of
//! sound speed `10 U` (Mach 0.1), `nu = 0.01` (`Re = U L / nu = 100`), mass-density form,
//! the time step at the SPH limits (Morris, Fox and Zhu 1997).
//!
//! `cargo run --release -p pm-sph --example taylor_green [-- STEPS]` (default 100) prints
//! the measured decay rate of the kinetic energy against `4 nu k^2`: 1.76 against 1.58 at
//! t = 0.078 (100 steps). Later the particles leave their lattice and the decay speeds up
//! (4.58 at t = 0.78): plain SPH has no particle-regularising (transport-velocity)
//! correction.

use pm_sph::{DensityForm, Sph, SphSpecies, Tait};
use pmcore::{DVec2, Kernel, KernelKind, SceneBuilder, SimBox, lattice};
use std::f64::consts::PI;

/// Viscosity `nu` (the density is 1).
const NU: f64 = 0.01;
/// `k = 2 pi / L`.
const K: f64 = 2.0 * PI;

/// The run's decay rate of the kinetic energy, `-ln(E(t) / E(0)) / t`, and the time `t`.
pub fn run(steps: u64) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let n = 32;
    let dx = 1.0 / n as f64;
    let fluid = SphSpecies {
        eos: Box::new(Tait::new(1.0, 10.0, 7.0, 0.5)?),
        viscosity: NU,
    };
    let kernel = Kernel::new(KernelKind::Quintic, 3.0 * dx, 2)?;
    let sph = Sph::<DVec2>::new(kernel, DensityForm::Mass, vec![fluid], Vec::new())?;
    let dt = sph.time_step_limits(0.0).max_dt();
    let mut scene = SceneBuilder::new(SimBox::periodic(DVec2::splat(1.0))?, dt)
        .species("water", dx * dx)
        .positions(lattice::simple_cubic([n, n, 1], dx), 0)
        .velocity_field(|x: DVec2| {
            let (s, c) = ((K * x.x).sin_cos(), (K * x.y).sin_cos());
            DVec2::new(s.0 * c.1, -s.1 * c.0)
        })
        .term(sph)
        .build()?;
    let e0 = scene.observe().kinetic;
    for _ in 0..steps {
        scene.step()?;
    }
    let e = scene.observe().kinetic;
    Ok((-(e / e0).ln() / scene.time(), scene.time()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps = std::env::args().nth(1).map_or(Ok(100), |s| s.parse())?;
    let (rate, t) = run(steps)?;
    let exact = 4.0 * NU * K * K;
    println!(
        "kinetic energy decay rate {rate:.4} at t = {t:.4}; Navier-Stokes 4 nu k^2 = {exact:.4}"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// 100 steps (t ~ 0.08): the kinetic energy decays at the Navier-Stokes rate to 15%
    /// (measured: 12% fast).
    #[test]
    fn the_vortex_decays_at_the_viscous_rate() {
        let (rate, _) = super::run(100).unwrap();
        let exact = 4.0 * super::NU * super::K * super::K;
        assert!(
            (rate / exact - 1.0).abs() < 0.15,
            "rate {rate} against {exact}"
        );
    }
}
