//! The seed-averaged ringing of a drop scenario (`pm_cli::ringing`), against the capillary
//! (Lamb / Rayleigh) period of a given tension:
//!
//! `cargo run --release -p pm-cli --example ringing -- SCENARIO SEEDS [TENSION TENSION_ERROR]`
//!
//! runs the scenario with seeds `1..=SEEDS` (its steps, equilibration and sampling: the fit
//! starts at the first sample after equilibration, so equilibrate up to the release),
//! fits a damped cosine to the mean `droplet_deformation_x` and prints the fit, its jackknife
//! errors, the drop's mean radius and size and, with a tension, the capillary period.

use pm_cli::ringing::{capillary_period, drop_runs, seed_averaged};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path, seeds, rest @ ..] = args.as_slice() else {
        return Err("usage: ringing SCENARIO SEEDS [TENSION TENSION_ERROR]".into());
    };
    let loaded = pm_cli::load_file(path.as_ref())?;
    let seeds: Vec<u64> = (1..=seeds.parse::<u64>()?).collect();
    let start = std::time::Instant::now();
    let runs = drop_runs(&loaded, &seeds)?;
    let r = seed_averaged(&runs, (5.0, 500.0)).ok_or("the fit failed")?;
    let f = r.fit;
    let d = usize::from(loaded.scenario().dimension);
    println!(
        "{}: {} seeds, {:.1} s; R = {:.4}, N = {:.2}, core density {:.4}, equimolar R_e = {:.4}",
        loaded.scenario().name,
        r.seeds,
        start.elapsed().as_secs_f64(),
        r.radius,
        r.size,
        r.liquid_density,
        r.equimolar_radius(d)
    );
    println!(
        "fit: T = {:.3} +- {:.3}, beta = {:.5} +- {:.5}, T0 (undamped) = {:.3} +- {:.3}, A = {:.4}, c = {:.5}, phase {:.3}",
        f.period(),
        r.period_error,
        f.rate,
        r.rate_error,
        f.natural_period(),
        r.natural_period_error,
        f.amplitude,
        f.offset,
        f.phase
    );
    for run in &runs {
        let [rad, n, _] = run.means();
        let last = run.deformation.len().saturating_sub(1);
        eprintln!(
            "  run: R {rad:.4}, N {n:.2}, first deformation {:.4}, last {:.4}",
            run.deformation[0], run.deformation[last]
        );
    }
    if let [g, e] = rest {
        let (g, e): (f64, f64) = (g.parse()?, e.parse()?);
        let mass = loaded.scenario().species[0].mass;
        // Density N m / V(R) with the gyration radius, and the core density with the
        // equimolar radius.
        for (what, radius) in [("R", r.radius), ("R_e", r.equimolar_radius(d))] {
            let t = capillary_period(d, r.size, mass, radius, g);
            // T ~ gamma^{-1/2}: the tension's relative error halves.
            let ratio = f.natural_period() / t;
            let ratio_err = ratio
                * ((r.natural_period_error / f.natural_period()).powi(2) + (0.5 * e / g).powi(2))
                    .sqrt();
            println!(
                "capillary period ({what}) with gamma = {g} +- {e}: {t:.3} +- {:.3}; T0 / T_cap = {ratio:.4} +- {ratio_err:.4}",
                0.5 * t * e / g,
            );
        }
    }
    Ok(())
}
