//! `cargo xtask accuracy dpd`: what accuracy costs in time for the standard DPD fluid
//! (rho = 3, a = 25, gamma = 4.5, kT = 1; `scenarios/dpd_groot_warren.ron` and
//! `scenarios/dpd_lowe_andersen.ron`).
//!
//! For velocity Verlet (Groot-Warren with lambda = 1/2), Groot-Warren (lambda = 0.65) and
//! Lowe-Andersen, each at a list of time steps, it runs the same simulated time and reports
//! the kinetic temperature's deviation from the thermostat's kT (exact limit: 1), the
//! pressure's deviation from the small-dt limit (the error-weighted mean of the three
//! schemes at the smallest dt; the published value 23.64 is printed beside it), both with
//! their standard errors, and the cost: wall seconds per unit of simulated time and
//! particle-steps per second. It writes the table and the recommendation for 1 % accuracy
//! into its section of `docs/accuracy.md`.
//!
//! `cargo xtask accuracy sph` ([`sph`]) writes the SPH section beside it. Both share the
//! section writer ([`write_section`]), the table ([`markdown_table`]) and the chart writer
//! ([`save_chart`]).

pub mod sph;

use pm_cli::scenario::IntegratorSpec;
use pm_cli::{RunOptions, Status, Summary, load_file};
use std::fmt::Write as _;

/// Time steps of the sweep; the first is the small-dt reference.
pub const TIME_STEPS: [f64; 7] = [0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06];
/// Simulated time of each run, and of its equilibration.
pub const RUN_TIME: (f64, f64) = (30.0, 5.0);
/// The published standard-state pressure (Groot and Warren 1997; issue 3).
pub const P_REFERENCE: f64 = 23.64;

/// One scheme of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheme {
    VelocityVerlet,
    GrootWarren,
    LoweAndersen,
}

impl Scheme {
    pub const ALL: [Scheme; 3] = [
        Scheme::VelocityVerlet,
        Scheme::GrootWarren,
        Scheme::LoweAndersen,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Scheme::VelocityVerlet => "velocity Verlet (lambda 0.5)",
            Scheme::GrootWarren => "Groot-Warren (lambda 0.65)",
            Scheme::LoweAndersen => "Lowe-Andersen (rate 4.5)",
        }
    }
}

/// One measured point.
#[derive(Clone, Debug)]
pub struct Point {
    pub scheme: Scheme,
    pub dt: f64,
    pub temperature: (f64, f64),
    pub pressure: (f64, f64),
    /// Wall seconds per unit of simulated time.
    pub seconds_per_time: f64,
    pub particle_steps_per_second: f64,
    /// The run stopped (unstable) instead of completing.
    pub failed: Option<String>,
}

/// Runs one scheme at one time step.
pub fn measure(scheme: Scheme, dt: f64, threads: usize) -> Point {
    let file = match scheme {
        Scheme::LoweAndersen => "dpd_lowe_andersen.ron",
        _ => "dpd_groot_warren.ron",
    };
    let path = crate::workspace_root().join("scenarios").join(file);
    let mut loaded = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    // The guard stops a step that moves a particle beyond the skin; from the random start
    // the fastest particles move about 6 dt per step, so the skin grows with dt (more pairs
    // per step: the large steps pay for it in the cost column).
    let skin = loaded.scenario().integrator.skin().max(10.0 * dt);
    let steps = (RUN_TIME.0 / dt).round() as u64;
    let every = (0.1 / dt).round().max(1.0) as u64;
    loaded
        .edit(|s| {
            s.integrator = match scheme {
                Scheme::VelocityVerlet => IntegratorSpec::GrootWarren {
                    dt,
                    lambda: 0.5,
                    skin,
                },
                Scheme::GrootWarren => IntegratorSpec::GrootWarren {
                    dt,
                    lambda: 0.65,
                    skin,
                },
                Scheme::LoweAndersen => IntegratorSpec::VelocityVerlet { dt, skin },
            };
            s.run.sample_every = every;
        })
        .unwrap_or_else(|e| panic!("{file} at dt {dt}: {e}"));
    let opts = RunOptions {
        threads,
        steps: Some(steps),
        equilibration: Some((RUN_TIME.1 / dt).round() as u64),
        ..RunOptions::default()
    };
    let s: Summary = pm_cli::run(&loaded, &opts).unwrap_or_else(|e| panic!("{e}"));
    let get = |name: &str| {
        s.observables
            .get(name)
            .map_or((f64::NAN, f64::NAN), |e| (e.mean, e.stderr))
    };
    Point {
        scheme,
        dt,
        temperature: get("temperature"),
        pressure: get("pressure"),
        seconds_per_time: s.wall_seconds / s.time.max(1e-300),
        particle_steps_per_second: s.particle_steps_per_second,
        failed: match s.status {
            Status::Completed => None,
            other => Some(format!("{other:?}")),
        },
    }
}

/// The error-weighted mean pressure of the schemes at the smallest time step.
fn pressure_limit(points: &[Point]) -> (f64, f64) {
    let (mut num, mut den) = (0.0, 0.0);
    for p in points
        .iter()
        .filter(|p| p.dt == TIME_STEPS[0] && p.failed.is_none())
    {
        let w = 1.0 / (p.pressure.1 * p.pressure.1);
        num += w * p.pressure.0;
        den += w;
    }
    (num / den, (1.0 / den).sqrt())
}

/// Relative deviation and its standard error.
fn deviation((x, se): (f64, f64), (limit, limit_se): (f64, f64)) -> (f64, f64) {
    (
        (x - limit) / limit,
        (se * se + limit_se * limit_se).sqrt() / limit,
    )
}

/// Runs the sweep and writes `docs/accuracy.md`.
pub fn accuracy_dpd(threads: usize) {
    let mut points = Vec::new();
    for scheme in Scheme::ALL {
        for dt in TIME_STEPS {
            let p = measure(scheme, dt, threads);
            eprintln!(
                "accuracy: {:<28} dt {dt:<6} T {:.4} +- {:.4}  P {:.3} +- {:.3}  {:.2} s per time unit{}",
                scheme.label(),
                p.temperature.0,
                p.temperature.1,
                p.pressure.0,
                p.pressure.1,
                p.seconds_per_time,
                p.failed
                    .as_deref()
                    .map(|f| format!("  FAILED {f}"))
                    .unwrap_or_default()
            );
            points.push(p);
        }
    }
    let text = report(&points, threads);
    println!("{text}");
    plot(&points);
    write_section("dpd", &text);
}

/// The file the sweeps write, and its title.
const ACCURACY_FILE: &str = "docs/accuracy.md";
const TITLE: &str = "# Accuracy against cost\n";

/// Puts `text` into `docs/accuracy.md` as the section `key` (between the markers
/// `<!-- accuracy KEY -->` and `<!-- /accuracy KEY -->`), replacing that section if the file
/// has it and appending it otherwise, so each sweep rewrites only its own part.
pub fn write_section(key: &str, text: &str) {
    let path = crate::workspace_root().join(ACCURACY_FILE);
    let old = std::fs::read_to_string(&path).unwrap_or_else(|_| TITLE.to_owned());
    let (open, close) = (
        format!("<!-- accuracy {key} -->\n"),
        format!("<!-- /accuracy {key} -->\n"),
    );
    let section = format!("{open}{text}{close}");
    let new = match (old.find(&open), old.find(&close)) {
        (Some(a), Some(b)) if a < b => format!("{}{section}{}", &old[..a], &old[b + close.len()..]),
        _ => format!("{}\n{section}", old.trim_end()),
    };
    std::fs::write(&path, new).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("accuracy: wrote the {key} section of {}", path.display());
}

/// A markdown table: the header cells, then one row of cells per entry.
pub fn markdown_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let mut t = line(&header.iter().map(|h| h.to_string()).collect::<Vec<_>>());
    t.push_str(&line(&vec!["---".to_owned(); header.len()]));
    for r in rows {
        t.push_str(&line(r));
    }
    t
}

/// Draws `series` on `chart` into `docs/figures/<file>`.
pub fn save_chart(file: &str, chart: &pm_render::plot::Chart, series: &[pm_render::plot::Series]) {
    let path = crate::workspace_root().join("docs/figures").join(file);
    pm_render::plot::line_chart(&path, chart, series)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!("accuracy: wrote {}", path.display());
}

/// `docs/figures/accuracy_dpd.png`: the temperature and pressure deviations (%) against the
/// cost, one series per scheme and quantity, points joined in order of dt.
fn plot(points: &[Point]) {
    use pm_render::plot::{Chart, Series, SeriesStyle};
    let limit = pressure_limit(points);
    let mut series = Vec::new();
    for scheme in Scheme::ALL {
        let ok: Vec<&Point> = points
            .iter()
            .filter(|p| p.failed.is_none() && p.scheme == scheme)
            .collect();
        let temperature = ok
            .iter()
            .map(|p| {
                let d = deviation(p.temperature, (1.0, 0.0));
                (p.seconds_per_time, 100.0 * d.0, 100.0 * d.1)
            })
            .collect();
        let pressure = ok
            .iter()
            .map(|p| {
                let d = deviation(p.pressure, limit);
                (p.seconds_per_time, 100.0 * d.0, 100.0 * d.1)
            })
            .collect();
        series.push(Series::new(
            &format!("{}: T", scheme.label()),
            SeriesStyle::LinePoints,
            temperature,
        ));
        series.push(Series::new(
            &format!("{}: P", scheme.label()),
            SeriesStyle::LinePoints,
            pressure,
        ));
    }
    let mut chart = Chart::new(
        "Standard DPD fluid: error against cost",
        "wall seconds per unit of simulated time",
        "deviation (%)",
    );
    chart.log_x = true;
    save_chart("accuracy_dpd.png", &chart, &series);
}

/// Within 1 % at two standard errors, in temperature and in pressure.
fn within_one_percent(dt: (f64, f64), dp: (f64, f64)) -> bool {
    dt.0.abs() + 2.0 * dt.1 < 0.01 && dp.0.abs() + 2.0 * dp.1 < 0.01
}

fn report(points: &[Point], threads: usize) -> String {
    let limit = pressure_limit(points);
    let mut t = String::new();
    writeln!(
        t,
        "## DPD: the standard fluid (rho = 3, a = 25, gamma = 4.5, kT = 1)\n"
    )
    .unwrap();
    writeln!(
        t,
        "Made by `cargo xtask accuracy dpd` ({threads} thread(s), 3000 particles, {} time units \
         per run after {} of equilibration). Temperature deviation from kT = 1; pressure \
         deviation from the small-dt limit P = {:.3} +- {:.3} (error-weighted mean of the three \
         schemes at dt = {}; published: {P_REFERENCE}). Errors are one standard error (block \
         averaging). Cost is wall seconds per unit of simulated time on this machine.\n",
        RUN_TIME.0, RUN_TIME.1, limit.0, limit.1, TIME_STEPS[0]
    )
    .unwrap();
    writeln!(t, "![error against cost](figures/accuracy_dpd.png)\n").unwrap();
    let mut best: Option<(&Point, f64)> = None;
    let mut rows = Vec::new();
    for p in points {
        if let Some(f) = &p.failed {
            rows.push(vec![
                p.scheme.label().to_owned(),
                p.dt.to_string(),
                format!("unstable: {f}"),
                String::new(),
                String::new(),
                String::new(),
                "no".to_owned(),
            ]);
            continue;
        }
        let dtemp = deviation(p.temperature, (1.0, 0.0));
        let dp = deviation(p.pressure, limit);
        let ok = within_one_percent(dtemp, dp);
        if ok && best.is_none_or(|(_, c)| p.seconds_per_time < c) {
            best = Some((p, p.seconds_per_time));
        }
        rows.push(vec![
            p.scheme.label().to_owned(),
            p.dt.to_string(),
            format!("{:+.2} +- {:.2}", 100.0 * dtemp.0, 100.0 * dtemp.1),
            format!("{:+.2} +- {:.2}", 100.0 * dp.0, 100.0 * dp.1),
            format!("{:.3}", p.seconds_per_time),
            format!("{:.3e}", p.particle_steps_per_second),
            (if ok { "yes" } else { "no" }).to_owned(),
        ]);
    }
    t.push_str(&markdown_table(
        &[
            "scheme",
            "dt",
            "T - 1 (%)",
            "P deviation (%)",
            "s per time unit",
            "particle-steps/s",
            "within 1 %",
        ],
        &rows,
    ));
    // At the smallest dt every scheme should give kT = 1 within its error: the chi^2 of those
    // deviations tells whether the block-averaged errors are credible.
    let small: Vec<f64> = points
        .iter()
        .filter(|p| p.dt == TIME_STEPS[0] && p.failed.is_none())
        .map(|p| ((p.temperature.0 - 1.0) / p.temperature.1).powi(2))
        .collect();
    writeln!(
        t,
        "\nCheck of the errors: at dt = {} the temperature deviations give chi^2 = {:.1} for {} \
         schemes (expected about {} if the errors are right and the small-dt bias is negligible; \
         much more means the errors, or the bias at this dt, are larger than stated).",
        TIME_STEPS[0],
        small.iter().sum::<f64>(),
        small.len(),
        small.len()
    )
    .unwrap();
    match best {
        Some((p, _)) => writeln!(
            t,
            "\n**For 1 % accuracy** (temperature and pressure within 1 % at two standard errors) \
             the cheapest setting measured is **{} at dt = {}**, {:.3} s per unit of simulated time.",
            p.scheme.label(),
            p.dt,
            p.seconds_per_time
        )
        .unwrap(),
        None => writeln!(t, "\nNo setting measured reached 1 % accuracy.").unwrap(),
    }
    t
}
