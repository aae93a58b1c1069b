//! `cargo xtask accuracy sph`: what accuracy costs in time for SPH.
//!
//! 1. Poiseuille flow (`scenarios/sph_poiseuille.ron`: Morris, Fox and Zhu 1997, Re = 1,
//!    quintic kernel with h = spacing, Tait fluid at Mach 0.1): the largest error of the
//!    velocity profile against the series solution ([`pm_sph::channel_flow::poiseuille`])
//!    over the times `nu t / L^2` = 0.0225, 0.045, 0.1125, 0.225 and 1 (transient and
//!    steady), relative to the steady peak velocity, against the resolution (10, 20, 40
//!    particles across, dt at the viscous limit `0.125 h^2 / nu`) and against dt (20 across,
//!    dt at 1, 1/2 and 1/4 of that limit), beside the wall time of the run to `t = 1`.
//! 2. Phase-field SPH (`scenarios/fig10_phase_field_drop.ron` without its damping): the
//!    largest excursion of `E_kin + E` over `t = 10` of the relaxing block, at dt = 0.05,
//!    0.025, 0.0125, and the observed order `log2(e(dt) / e(dt/2))` (velocity Verlet: 2).
//!
//! It writes the SPH section of `docs/accuracy.md` and `docs/figures/accuracy_sph.png`,
//! `docs/figures/accuracy_sph_phase_field.png`.

use super::{markdown_table, save_chart, write_section};
use pm_cli::pm_sph::channel_flow::poiseuille;
use pm_cli::pmcore::{DVec2, Recorder, Scene};
use pm_cli::scenario::{IntegratorSpec, InteractionSpec, SystemSpec};
use pm_cli::{Loaded, load_file};
use std::fmt::Write as _;
use std::time::Instant;

/// Particles across the channel in the resolution sweep.
pub const ACROSS: [usize; 3] = [10, 20, 40];
/// Fractions of the viscous dt limit in the dt sweep (at 20 across).
pub const DT_FRACTIONS: [f64; 3] = [1.0, 0.5, 0.25];
/// The times `nu t / L^2` at which the profile is compared (Morris et al.'s).
pub const TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.0];
/// Phase-field time steps and the simulated time of each run.
pub const PHASE_FIELD_DT: [f64; 3] = [0.05, 0.025, 0.0125];
pub const PHASE_FIELD_TIME: f64 = 10.0;

/// One Poiseuille run.
#[derive(Clone, Debug)]
pub struct ChannelPoint {
    pub across: usize,
    pub dt: f64,
    /// Largest `|v - v_exact| / v_peak` over the fluid particles and [`TIMES`].
    pub error: f64,
    pub wall_seconds: f64,
}

/// One phase-field run.
#[derive(Clone, Debug)]
pub struct DriftPoint {
    pub dt: f64,
    /// Largest `|E_tot(t) - E_tot(0)|`.
    pub excursion: f64,
    /// The excursion relative to `|E_tot(0)|`.
    pub relative: f64,
    pub wall_seconds: f64,
}

fn scenario(file: &str) -> Loaded {
    let path = crate::workspace_root().join("scenarios").join(file);
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The Poiseuille channel with `across` particles across (spacing `1/across`, mass
/// `spacing^2`: density 1; support 3 spacings; skin half a spacing), dt at `fraction` of the
/// chosen (viscous) limit.
fn poiseuille_scene(across: usize, fraction: f64) -> (Loaded, f64, f64, f64) {
    let mut loaded = scenario("sph_poiseuille.ron");
    let dx = 1.0 / across as f64;
    let (mut wall, mut g, mut nu) = (0.0, 0.0, 0.0);
    loaded
        .edit(|s| {
            let SystemSpec::Channel {
                spacing,
                cells,
                wall_rows,
                ..
            } = &mut s.system
            else {
                panic!("sph_poiseuille.ron is a Channel");
            };
            *spacing = dx;
            cells[1] = across;
            wall = *wall_rows as f64 * dx;
            for sp in &mut s.species {
                sp.mass = dx * dx;
            }
            for inter in &mut s.interactions {
                match inter {
                    InteractionSpec::Sph {
                        support, fluids, ..
                    } => {
                        *support = 3.0 * dx;
                        nu = fluids[0].viscosity; // density 1: nu = mu
                    }
                    InteractionSpec::Gravity { acceleration, .. } => g = acceleration[0],
                    _ => {}
                }
            }
            s.integrator = IntegratorSpec::SphVerlet {
                dt: None,
                skin: 0.5 * dx,
            };
        })
        .unwrap_or_else(|e| panic!("Poiseuille at {across} across: {e}"));
    let dt = fraction * loaded.checked().dt();
    loaded
        .edit(|s| {
            s.integrator = IntegratorSpec::SphVerlet {
                dt: Some(dt),
                skin: 0.5 * dx,
            }
        })
        .unwrap_or_else(|e| panic!("Poiseuille at {across} across, dt {dt}: {e}"));
    (loaded, wall, g, nu)
}

/// Runs the channel to each of [`TIMES`] and measures the profile error.
pub fn measure_poiseuille(across: usize, fraction: f64) -> ChannelPoint {
    let (loaded, wall, g, nu) = poiseuille_scene(across, fraction);
    let dt = loaded.checked().dt();
    let peak = g / (8.0 * nu);
    let start = Instant::now();
    let mut scene: Scene<DVec2> =
        pm_cli::build::build_scene(loaded.checked()).unwrap_or_else(|e| panic!("{e}"));
    let mut error = 0.0f64;
    for &t in &TIMES {
        let steps = ((t - scene.time()) / dt).round() as u64;
        for _ in 0..steps {
            scene.step().unwrap_or_else(|e| panic!("Poiseuille: {e}"));
        }
        let p = scene.particles();
        for i in (0..p.len()).filter(|&i| !p.frozen[i]) {
            let exact = poiseuille(p.pos[i].y - wall, scene.time(), g, nu, 1.0);
            error = error.max((p.vel[i].x - exact).abs() / peak);
        }
    }
    ChannelPoint {
        across,
        dt,
        error,
        wall_seconds: start.elapsed().as_secs_f64(),
    }
}

/// The inviscid fig. 10 block at `dt` over [`PHASE_FIELD_TIME`].
pub fn measure_drift(dt: f64) -> DriftPoint {
    let mut loaded = scenario("fig10_phase_field_drop.ron");
    loaded
        .edit(|s| {
            for inter in &mut s.interactions {
                if let InteractionSpec::SphPhaseField { fluids, .. } = inter {
                    for f in fluids {
                        f.viscosity = 0.0;
                    }
                }
            }
            if let IntegratorSpec::SphVerlet { dt: given, .. } = &mut s.integrator {
                *given = Some(dt);
            }
        })
        .unwrap_or_else(|e| panic!("fig. 10 at dt {dt}: {e}"));
    let start = Instant::now();
    let mut scene: Scene<DVec2> =
        pm_cli::build::build_scene(loaded.checked()).unwrap_or_else(|e| panic!("{e}"));
    let (rec, samples) = Recorder::new(1);
    scene.add_observer(Box::new(rec));
    scene.observe_now().unwrap();
    for _ in 0..(PHASE_FIELD_TIME / dt).round() as u64 {
        scene.step().unwrap_or_else(|e| panic!("fig. 10: {e}"));
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    let samples = samples.lock().unwrap();
    let e0 = samples[0].kinetic + samples[0].potential;
    let excursion = samples
        .iter()
        .map(|o| (o.kinetic + o.potential - e0).abs())
        .fold(0.0, f64::max);
    DriftPoint {
        dt,
        excursion,
        relative: excursion / e0.abs(),
        wall_seconds,
    }
}

/// Runs both sweeps on a pool of `threads` and writes the SPH section of `docs/accuracy.md`.
pub fn accuracy_sph(threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let (resolution, time_step, drift) = pool.install(|| {
        let resolution: Vec<ChannelPoint> =
            ACROSS.iter().map(|&n| measure_poiseuille(n, 1.0)).collect();
        // The first dt point (20 across at the limit) is the resolution sweep's.
        let at_limit = resolution
            .iter()
            .find(|p| p.across == 20)
            .expect("20 across is in the resolution sweep")
            .clone();
        let time_step: Vec<ChannelPoint> = std::iter::once(at_limit)
            .chain(DT_FRACTIONS[1..].iter().map(|&f| measure_poiseuille(20, f)))
            .collect();
        let drift: Vec<DriftPoint> = PHASE_FIELD_DT.iter().map(|&dt| measure_drift(dt)).collect();
        (resolution, time_step, drift)
    });
    for p in resolution.iter().chain(&time_step) {
        eprintln!(
            "accuracy sph: Poiseuille {} across, dt {:.3e}: error {:.3e} of the peak, {:.2} s",
            p.across, p.dt, p.error, p.wall_seconds
        );
    }
    for p in &drift {
        eprintln!(
            "accuracy sph: phase field dt {}: excursion {:.3e} ({:.2e} of |E|), {:.2} s",
            p.dt, p.excursion, p.relative, p.wall_seconds
        );
    }
    let text = report(&resolution, &time_step, &drift, threads);
    println!("{text}");
    plot(&resolution, &time_step, &drift);
    write_section("sph", &text);
}

/// `log2` of successive ratios: the observed order of a quantity that halves its parameter.
fn orders(values: &[f64]) -> Vec<f64> {
    values.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn plot(resolution: &[ChannelPoint], time_step: &[ChannelPoint], drift: &[DriftPoint]) {
    use pm_render::plot::{Chart, Series, SeriesStyle};
    let points = |v: &[ChannelPoint]| {
        v.iter()
            .map(|p| (p.wall_seconds, 100.0 * p.error, 0.0))
            .collect()
    };
    let mut chart = Chart::new(
        "SPH Poiseuille flow: error against cost",
        "wall seconds to t = L^2 / nu",
        "largest |v - v_exact| / v_peak (%)",
    );
    chart.log_x = true;
    chart.log_y = true;
    save_chart(
        "accuracy_sph.png",
        &chart,
        &[
            Series::new(
                "10, 20, 40 across (dt at the viscous limit)",
                SeriesStyle::LinePoints,
                points(resolution),
            ),
            Series::new(
                "20 across, dt at 1, 1/2, 1/4 of the limit",
                SeriesStyle::LinePoints,
                points(time_step),
            ),
        ],
    );
    let mut chart = Chart::new(
        "Phase-field SPH without damping: energy excursion against dt",
        "dt",
        "largest |E_tot(t) - E_tot(0)| over t = 10",
    );
    chart.log_y = true;
    let measured = drift.iter().map(|p| (p.dt, p.excursion, 0.0)).collect();
    // The second-order line through the largest dt.
    let slope2 = drift
        .iter()
        .map(|p| (p.dt, drift[0].excursion * (p.dt / drift[0].dt).powi(2), 0.0))
        .collect();
    save_chart(
        "accuracy_sph_phase_field.png",
        &chart,
        &[
            Series::new("measured", SeriesStyle::LinePoints, measured),
            Series::new("dt^2", SeriesStyle::Line, slope2),
        ],
    );
}

fn report(
    resolution: &[ChannelPoint],
    time_step: &[ChannelPoint],
    drift: &[DriftPoint],
    threads: usize,
) -> String {
    let mut t = String::new();
    writeln!(t, "## SPH: Poiseuille flow and phase-field energy\n").unwrap();
    writeln!(
        t,
        "Made by `cargo xtask accuracy sph` ({threads} thread(s)). Poiseuille flow of \
         `scenarios/sph_poiseuille.ron` (Morris, Fox and Zhu 1997: Re = 1, quintic kernel with \
         h = spacing, Tait fluid at Mach 0.1, walls of 4 frozen rows with the Morris no-slip \
         treatment): the largest `|v - v_exact|` over the fluid particles at nu t / L^2 = \
         0.0225, 0.045, 0.1125, 0.225 and 1, relative to the steady peak velocity g L^2 / \
         (8 nu), against the series solution (`pm_sph::channel_flow`). Cost: wall seconds of \
         the run to t = L^2 / nu on this machine.\n"
    )
    .unwrap();
    writeln!(t, "![error against cost](figures/accuracy_sph.png)\n").unwrap();
    let row = |p: &ChannelPoint, order: Option<f64>| {
        vec![
            p.across.to_string(),
            format!("{:.3e}", p.dt),
            format!("{:.5}", 100.0 * p.error),
            order.map_or(String::new(), |o| format!("{o:.2}")),
            format!("{:.2}", p.wall_seconds),
        ]
    };
    let header = [
        "across",
        "dt",
        "max error (% of peak)",
        "observed order",
        "wall s",
    ];
    // Resolution (or dt) halves from row to row: the order is log2 of the error ratio.
    let rows_of = |points: &[ChannelPoint]| -> Vec<Vec<String>> {
        let o = orders(&points.iter().map(|p| p.error).collect::<Vec<_>>());
        points
            .iter()
            .enumerate()
            .map(|(k, p)| row(p, k.checked_sub(1).map(|k| o[k])))
            .collect()
    };
    let rows = rows_of(resolution);
    writeln!(
        t,
        "Against resolution (dt at the viscous limit 0.125 h^2 / nu):\n"
    )
    .unwrap();
    t.push_str(&markdown_table(&header, &rows));
    let rows = rows_of(time_step);
    writeln!(
        t,
        "\nAgainst dt at 20 across (1, 1/2, 1/4 of the limit; a dt above it is refused):\n"
    )
    .unwrap();
    t.push_str(&markdown_table(&header, &rows));
    writeln!(
        t,
        "\nThe error is set by the resolution: at a fixed resolution a smaller dt changes it \
         little (the time-integration error at the stability limit is already below the \
         spatial one), while each doubling of the resolution divides it by 2^order (about 4: \
         second order in the spacing).\n"
    )
    .unwrap();
    writeln!(
        t,
        "Phase-field SPH (`scenarios/fig10_phase_field_drop.ron` with the viscosity set to 0, \
         so `E_kin + E` is conserved by the exact dynamics): the largest excursion of `E_kin + \
         E` over t = {PHASE_FIELD_TIME} of the relaxing block, against dt; velocity Verlet is \
         second order, so halving dt should divide it by 4 (order 2).\n"
    )
    .unwrap();
    writeln!(
        t,
        "![energy excursion against dt](figures/accuracy_sph_phase_field.png)\n"
    )
    .unwrap();
    let drift_orders = orders(&drift.iter().map(|p| p.excursion).collect::<Vec<_>>());
    let rows: Vec<Vec<String>> = drift
        .iter()
        .enumerate()
        .map(|(k, p)| {
            vec![
                p.dt.to_string(),
                format!("{:.3e}", p.excursion),
                format!("{:.2e}", p.relative),
                k.checked_sub(1)
                    .map_or(String::new(), |k| format!("{:.2}", drift_orders[k])),
                format!("{:.2}", p.wall_seconds),
            ]
        })
        .collect();
    t.push_str(&markdown_table(
        &[
            "dt",
            "max abs(E_tot - E_tot(0))",
            "relative to abs(E_tot(0))",
            "observed order",
            "wall s",
        ],
        &rows,
    ));
    t
}
