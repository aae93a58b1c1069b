//! A Lennard-Jones liquid in the microcanonical ensemble: 864 atoms from an fcc lattice at
//! density 0.8442 and `kT = 1.44`, which melts to `kT ~ 0.72` (LAMMPS's `melt` example,
//! doubled in temperature); `rc = 2.5`, shifted, `dt = 0.005`, velocity Verlet.
//!
//! `cargo run --release -p pm-md --example lj_liquid [-- STEPS]` (default 2000) prints the
//! temperature, the pressure and the drift of the total energy.

use pm_md::{LennardJones, LjPair, Truncation};
use pmcore::{DVec3, PairTerm, SceneBuilder, SimBox, lattice};

/// The first and last sample of a run (every 100 steps).
pub struct Run {
    pub first: pmcore::Observables,
    pub last: pmcore::Observables,
}

/// `steps` steps of the liquid.
pub fn run(steps: u64) -> Result<Run, Box<dyn std::error::Error>> {
    let cells = 6;
    let a0 = (4.0 / 0.8442f64).cbrt();
    let lj = LjPair {
        epsilon: 1.0,
        sigma: 1.0,
        rc: 2.5,
    };
    let mut scene = SceneBuilder::new(SimBox::periodic(DVec3::splat(cells as f64 * a0))?, 0.005)
        .species("Ar", 1.0)
        .positions(lattice::fcc([cells; 3], a0), 0)
        .temperature(1.44)
        .term(PairTerm::new(
            "LJ",
            LennardJones::single(lj, Truncation::Shifted)?,
        )?)
        .seed(87287)
        .build()?;
    let first = scene.observe();
    for _ in 0..steps {
        scene.step()?;
    }
    Ok(Run {
        first,
        last: scene.observe(),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps = std::env::args().nth(1).map_or(Ok(2000), |s| s.parse())?;
    let Run { first, last } = run(steps)?;
    let energy = |o: &pmcore::Observables| o.kinetic + o.potential;
    println!(
        "step {}: kT {:.4}, P {:.4}",
        last.step, last.temperature, last.pressure
    );
    println!(
        "total energy per atom {:.6} -> {:.6}",
        energy(&first) / 864.0,
        energy(&last) / 864.0
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// 200 steps: the lattice melts (the temperature falls towards half the start) while the
    /// total energy stays within 1e-3 of its start per atom (velocity Verlet at dt = 0.005).
    #[test]
    fn the_lattice_melts_at_constant_energy() {
        let super::Run { first, last } = super::run(200).unwrap();
        assert!(
            (first.temperature - 1.44).abs() < 1e-12,
            "start kT {}",
            first.temperature
        );
        assert!(last.temperature < 1.1, "kT {}", last.temperature);
        let drift = (last.kinetic + last.potential - first.kinetic - first.potential) / 864.0;
        assert!(drift.abs() < 1e-3, "energy drift per atom {drift}");
    }
}
