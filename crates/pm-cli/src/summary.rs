//! The summary of a run: statistics of every observable over the production part, cost,
//! and how the run ended. Printed for people, written as JSON for scripts.

use pm_analysis::Estimate;
use pm_analysis::mobility::Mobility;
use serde::Serialize;
use std::collections::BTreeMap;

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "detail")]
pub enum Status {
    /// All steps were taken.
    Completed,
    /// Stopped by Ctrl-C; the output holds everything up to the stop.
    Interrupted,
    /// Stopped by the stability guard or an observer failure, with the message.
    Failed(String),
}

/// A run's summary.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Spatial dimension.
    pub dimension: u8,
    /// Number of particles.
    pub particles: usize,
    /// Integrator name.
    pub integrator: String,
    /// Time step.
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Steps discarded before the statistics.
    pub equilibration: u64,
    /// Simulated time.
    pub time: f64,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock seconds of the stepping loop.
    pub wall_seconds: f64,
    /// Particles times steps per wall-clock second.
    pub particle_steps_per_second: f64,
    /// Neighbour-list builds.
    pub neighbour_builds: u64,
    /// Peak resident memory of the process (Linux), bytes.
    pub peak_memory_bytes: Option<u64>,
    /// Diffusion coefficient from the mean squared displacement at the end of the run,
    /// `D = <|r(t) - r(0)|^2> / (2 d t)`, with the standard error from the spread over
    /// particles (meaningful for diffusing particles at times well past the velocity
    /// relaxation time).
    pub diffusion: Option<Estimate>,
    /// Whether the particles still move like a fluid's (Kirkwood-Alder check, `mobility`).
    pub mobility: Option<Mobility>,
    /// What the bonds did, in a scene with bonds.
    pub bonds: Option<crate::bonded::BondSummary>,
    /// Statistics of each observable over the production part.
    pub observables: BTreeMap<String, Estimate>,
    /// Trajectory file written.
    pub output: Option<String>,
    /// How the run ended.
    pub status: Status,
}

impl Summary {
    /// A human-readable table.
    pub fn render(&self) -> String {
        let mut s = String::new();
        s += &format!(
            "scenario {}: {}D, {} particles, {} steps of {} (dt = {}), t = {:.4}\n",
            self.scenario,
            self.dimension,
            self.particles,
            self.steps,
            self.integrator,
            self.dt,
            self.time
        );
        s += &format!(
            "statistics over steps {}..{} (mean +- standard error, samples):\n",
            self.equilibration, self.steps
        );
        if self.observables.is_empty() {
            s += "  (no samples: the run stopped before the production part)\n";
        }
        for (name, e) in &self.observables {
            let flag = if e.error_converged { "" } else { " *" };
            s += &format!(
                "  {name:<34} {:>16.8} +- {:<12.3e} ({}){flag}\n",
                e.mean, e.stderr, e.samples
            );
        }
        if self.observables.values().any(|e| !e.error_converged) {
            s += "  * error not converged: the production part is too short for the observable's correlation time, so its error is a lower bound (run longer or sample more)\n";
        }
        s += &format!(
            "wall time {:.3} s on {} thread(s), {:.3e} particle-steps/s, {} neighbour-list builds\n",
            self.wall_seconds, self.threads, self.particle_steps_per_second, self.neighbour_builds
        );
        if let Some(d) = &self.diffusion {
            s += &format!(
                "diffusion coefficient from the MSD: {:.6} +- {:.2e}\n",
                d.mean, d.stderr
            );
        }
        if let Some(m) = &self.mobility {
            s += &if m.solid {
                format!(
                    "WARNING: the mean squared displacement stopped growing (x{:.2} over the second half of production, rms {:.3} particle spacings): the system looks SOLID (Kirkwood-Alder freezing?), so its figures are not a fluid's\n",
                    m.growth, m.rms_over_spacing
                )
            } else {
                format!(
                    "mobility: the mean squared displacement grew x{:.2} over the second half of production (rms {:.3} particle spacings): still moving, not frozen\n",
                    m.growth, m.rms_over_spacing
                )
            };
        }
        if let Some(b) = &self.bonds {
            s += &b.render();
        }
        if let Some(m) = self.peak_memory_bytes {
            s += &format!(
                "peak memory {:.1} MiB ({:.0} bytes per particle)\n",
                m as f64 / 1048576.0,
                m as f64 / self.particles.max(1) as f64
            );
        }
        if let Some(o) = &self.output {
            s += &format!("trajectory: {o}\n");
        }
        s += &match &self.status {
            Status::Completed => "status: completed\n".to_owned(),
            Status::Interrupted => {
                "status: interrupted (output is complete up to the stop)\n".to_owned()
            }
            Status::Failed(m) => format!("status: FAILED: {m}\n"),
        };
        s
    }
}

/// Peak resident set size of this process (`VmHWM` of `/proc/self/status`), where available.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
