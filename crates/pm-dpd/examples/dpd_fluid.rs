//! A Groot-Warren DPD fluid and its pressure: density 3, `a = 25`, `gamma = 4.5`, `kT = 1`,
//! `rc = 1`, `dt = 0.04`, `lambda = 0.65` (Groot and Warren 1997). The default run gives
//! `P = 23.66`, `kT = 1.003`.
//!
//! `cargo run --release -p pm-dpd --example dpd_fluid [-- STEPS]` (default 1000: 200 to
//! equilibrate from the random start, then a sample every 10 steps).

use pm_dpd::Dpd;
use pmcore::{DVec3, GrootWarren, Recorder, SceneBuilder, SimBox};

/// Samples of the pressure and temperature after equilibration.
pub struct Run {
    pub pressure: Vec<f64>,
    pub temperature: Vec<f64>,
}

/// `steps` steps of 3000 particles in a periodic box of edge 10; the samples after the
/// first fifth of the run.
pub fn run(steps: u64) -> Result<Run, Box<dyn std::error::Error>> {
    let (recorder, samples) = Recorder::new(10);
    let mut scene = SceneBuilder::new(SimBox::periodic(DVec3::splat(10.0))?, 0.04)
        .species("A", 1.0)
        .random(3000, 0)
        .temperature(1.0)
        .term(Dpd::single_species(25.0, 4.5, 1.0, 1.0)?)
        .integrator(GrootWarren::new(0.65)?)
        .seed(1)
        .build()?;
    scene.add_observer(Box::new(recorder));
    for _ in 0..steps {
        scene.step()?;
    }
    let samples = samples.lock().unwrap();
    let production = samples.iter().filter(|o| o.step > steps / 5);
    let (pressure, temperature) = production.map(|o| (o.pressure, o.temperature)).unzip();
    Ok(Run {
        pressure,
        temperature,
    })
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps = std::env::args().nth(1).map_or(Ok(1000), |s| s.parse())?;
    let run = run(steps)?;
    // The block-averaged standard error, and whether the blocks reached their plateau.
    let p = pm_analysis::estimate(&run.pressure);
    let converged = if p.error_converged {
        ""
    } else {
        " (error not converged: a lower bound)"
    };
    println!(
        "pressure {:.3} +- {:.3} over {} samples{converged}",
        p.mean, p.stderr, p.samples
    );
    println!("temperature {:.4}", mean(&run.temperature));
    Ok(())
}

#[cfg(test)]
mod tests {
    /// 250 steps: after 50 steps (2 time units) from the random start (whose overlaps heat
    /// the fluid at first), the pressure is within 2% of the default run's 23.66 and the
    /// temperature within 3% of 1 (measured: 23.68 and 1.012).
    #[test]
    fn a_short_run_is_near_the_long_one() {
        let run = super::run(250).unwrap();
        assert_eq!(run.pressure.len(), 20);
        let (p, t) = (super::mean(&run.pressure), super::mean(&run.temperature));
        assert!((p - 23.66).abs() < 0.02 * 23.66, "pressure {p}");
        assert!((t - 1.0).abs() < 0.03, "temperature {t}");
    }
}
