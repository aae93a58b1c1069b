//! `cargo xtask eos`: the equation of state of review fig. 2. Runs `scenarios/fig02_eos.ron`
//! over a range of densities at kT = 0.54 and 1 (the same scene, its density and
//! temperatures replaced), fits the van der Waals equation with errors (`fit`), prints the
//! table and writes `docs/eos.md`.

use crate::fit::{State, VdwFit, fit_vdw, vdw};
use pm_cli::scenario::{InteractionSpec, SystemSpec, VelocitySpec};
use pm_cli::{RunOptions, Status, load_file};
use std::fmt::Write as _;

/// Temperatures of the review's figure.
pub const TEMPERATURES: [f64; 2] = [0.54, 1.0];
/// Densities of the sweep.
pub const DENSITIES: [f64; 11] = [0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0];
/// The van der Waals fit uses the states up to this density. Beyond it the soft repulsive
/// core of `W(r, 0.8)` takes over and the pressure rises by tens per unit of density
/// (measured: P = 85 at rho = 5, kT = 1), which the vdW excluded-volume term, meant for
/// hard cores, does not describe; those states are in the table, outside the fit.
pub const FIT_MAX_DENSITY: f64 = 4.0;
/// The review's fit (physics.md: "uncertain digits").
pub const REVIEW: (f64, f64) = (0.304, 0.016);

/// The fig. 2 scene at density `rho` and temperature `kt`, run; its pressure with error.
pub fn measure(rho: f64, kt: f64, threads: usize) -> State {
    let path = crate::workspace_root().join("scenarios/fig02_eos.ron");
    let mut loaded = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    loaded
        .edit(|s| {
            s.name = format!("fig02_eos_rho{rho}_kt{kt}");
            match &mut s.system {
                SystemSpec::Lattice { density, .. } => *density = rho,
                other => panic!("fig02_eos.ron must start on a lattice, not {other:?}"),
            }
            s.velocities = VelocitySpec::MaxwellBoltzmann { kt };
            for i in &mut s.interactions {
                if let InteractionSpec::Dpd { kt: t, .. } = i {
                    *t = kt;
                }
            }
        })
        .unwrap_or_else(|e| panic!("fig. 2 at rho {rho}, kt {kt}: {e}"));
    let opts = RunOptions {
        threads,
        ..RunOptions::default()
    };
    let summary = pm_cli::run(&loaded, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary.status, Status::Completed, "rho {rho}, kT {kt}");
    let p = summary.observables["pressure"];
    State {
        rho,
        kt,
        pressure: p.mean,
        stderr: p.stderr,
    }
}

/// The sweep, the fit and `docs/eos.md`.
pub fn eos(threads: usize) {
    let mut states = Vec::new();
    for kt in TEMPERATURES {
        for rho in DENSITIES {
            let s = measure(rho, kt, threads);
            eprintln!(
                "eos: kT {kt:<5} rho {rho:<5} P = {:.4} +- {:.4}",
                s.pressure, s.stderr
            );
            states.push(s);
        }
    }
    let fitted: Vec<State> = states
        .iter()
        .copied()
        .filter(|s| s.rho <= FIT_MAX_DENSITY)
        .collect();
    let fit = fit_vdw(&fitted).expect("enough states with errors");
    let text = report(&states, &fit);
    println!("{text}");
    plot(&states, &fit);
    let path = crate::workspace_root().join("docs/eos.md");
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("eos: wrote {}", path.display());
}

/// `docs/figures/fig02_eos.png`: the measured states of the fitted range with their errors,
/// this fit and the review's, per temperature.
fn plot(states: &[State], fit: &VdwFit) {
    use pm_render::plot::{Chart, Series, SeriesStyle, line_chart};
    let mut series = Vec::new();
    for kt in TEMPERATURES {
        let measured: Vec<_> = states
            .iter()
            .filter(|s| s.kt == kt && s.rho <= FIT_MAX_DENSITY)
            .map(|s| (s.rho, s.pressure, s.stderr))
            .collect();
        let curve = |a: f64, b: f64| -> Vec<(f64, f64, f64)> {
            (0..=80)
                .map(|k| {
                    let rho = FIT_MAX_DENSITY * k as f64 / 80.0;
                    (rho, vdw(a, b, rho, kt), 0.0)
                })
                .collect()
        };
        series.push(Series::new(
            &format!("measured, kT = {kt}"),
            SeriesStyle::Points,
            measured,
        ));
        series.push(Series::new(
            &format!("vdW fit, kT = {kt}"),
            SeriesStyle::Line,
            curve(fit.a, fit.b),
        ));
        series.push(Series::new(
            &format!("review's fit, kT = {kt}"),
            SeriesStyle::Line,
            curve(REVIEW.0, REVIEW.1),
        ));
    }
    let chart = Chart::new(
        "Attractive DPD fluid: pressure against density (review fig. 2)",
        "number density rho",
        "virial pressure P",
    );
    let path = crate::workspace_root().join("docs/figures/fig02_eos.png");
    line_chart(&path, &chart, &series).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("eos: wrote {}", path.display());
}

fn report(states: &[State], fit: &VdwFit) -> String {
    let mut t = String::new();
    writeln!(
        t,
        "# Equation of state of the attractive DPD fluid (review fig. 2)\n"
    )
    .unwrap();
    writeln!(
        t,
        "`E = 18.75 (2 W(r,0.8) - 0.95 W(r,1.0))`, cubic B-spline with support `r0`, DPD thermostat \
         (gamma = 4.5), Groot-Warren dt = 0.01; 864 particles started on an fcc lattice; \
         virial pressure (physics.md eq. 12) averaged over 3000 steps after 1000, standard \
         errors by block averaging. Made by `cargo xtask eos` from `scenarios/fig02_eos.ron`.\n"
    )
    .unwrap();
    writeln!(t, "![P against rho](figures/fig02_eos.png)\n").unwrap();
    writeln!(
        t,
        "van der Waals fit `P = rho kT / (1 - b rho) - a rho^2` to both temperatures at once, \
         over the states with rho <= {FIT_MAX_DENSITY} (see `xtask/src/eos.rs` for why):\n"
    )
    .unwrap();
    writeln!(t, "| | a | b | chi^2 / dof |\n|---|---|---|---|").unwrap();
    writeln!(
        t,
        "| this code | {:.4} +- {:.4} | {:.4} +- {:.4} | {:.1} |",
        fit.a, fit.a_err, fit.b, fit.b_err, fit.chi2_per_dof
    )
    .unwrap();
    writeln!(
        t,
        "| review (digits uncertain) | {} | {} | |\n",
        REVIEW.0, REVIEW.1
    )
    .unwrap();
    let worst = states
        .iter()
        .filter(|s| s.rho <= FIT_MAX_DENSITY)
        .map(|s| {
            (
                s,
                (s.pressure - vdw(REVIEW.0, REVIEW.1, s.rho, s.kt)) / s.stderr,
            )
        })
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .expect("fitted states");
    writeln!(
        t,
        "Reading: chi^2 / dof far above 1 means the van der Waals form does not describe the \
         measured states within their errors (inside the coexistence region the homogeneous \
         start separates into liquid and vapour, and the virial pressure of the box is not a \
         bulk pressure). The review's fit is farthest from the data at rho = {}, kT = {}: \
         measured {:.3} +- {:.3}, review fit {:.3} ({:.0} standard errors).\n",
        worst.0.rho,
        worst.0.kt,
        worst.0.pressure,
        worst.0.stderr,
        vdw(REVIEW.0, REVIEW.1, worst.0.rho, worst.0.kt),
        worst.1.abs()
    )
    .unwrap();
    writeln!(
        t,
        "| kT | rho | P | SE | vdW fit | review fit |\n|---|---|---|---|---|---|"
    )
    .unwrap();
    for s in states {
        writeln!(
            t,
            "| {} | {} | {:.4} | {:.4} | {:.4} | {:.4} |",
            s.kt,
            s.rho,
            s.pressure,
            s.stderr,
            vdw(fit.a, fit.b, s.rho, s.kt),
            vdw(REVIEW.0, REVIEW.1, s.rho, s.kt)
        )
        .unwrap();
    }
    t
}
