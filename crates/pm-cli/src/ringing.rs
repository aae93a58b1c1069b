//! The ringing of a thermal drop (review fig. 9) over several seeds: one drop scenario run
//! once per seed, its `droplet_deformation_x` averaged over the seeds sample by sample, and
//! a damped cosine fitted to the average, with jackknife errors over the seeds.
//!
//! A drop with thermal motion has shape noise (equipartition puts `kT` into each surface
//! mode), so the zero crossings of one run (`droplet_period`) count the noise as well as the
//! ringing. The average over seeds keeps the ringing (every seed starts from the same
//! deformation) and divides the noise by `sqrt(seeds)`; the fit
//! `y(t) = c + A e^{-beta t} cos(omega t + phi)` then uses every sample. Leaving one seed out
//! at a time gives the jackknife error of each fitted value (Efron 1982; the seeds are
//! independent, the samples of one run are not).
//!
//! The fit: for fixed `(omega, beta)` the model is linear in `(A cos phi, -A sin phi, c)`,
//! solved by least squares (variable projection); `(omega, beta)` are found on a grid
//! (periods log-spaced in the range given, `beta / omega` in `[0, 1)`) and refined by
//! halving the grid cell about the best point. A damped oscillator of natural frequency
//! `omega_0` rings at `omega = sqrt(omega_0^2 - beta^2)`: [`DampedCosine::natural_period`] is
//! the period to compare with an inviscid one (Lamb's).

use crate::analysis::Analyses;
use crate::build::{BuildError, build_scene};
use crate::load::Loaded;
use pmcore::{DVec2, DVec3, RunError, Scene, Vector};
use rayon::prelude::*;
use std::f64::consts::PI;
use thiserror::Error;

/// Why a seed run of a drop could not be used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RingingError {
    /// The scenario has no `Droplet` analysis, so there is no deformation to follow.
    #[error("scenario `{scenario}` has no Droplet analysis: there is no drop deformation to fit")]
    NoDroplet { scenario: String },
    /// The scene could not be built.
    #[error("seed {seed}: {source}")]
    Build {
        seed: u64,
        #[source]
        source: BuildError,
    },
    /// A run stopped early.
    #[error("seed {seed}: {source}")]
    Step {
        seed: u64,
        #[source]
        source: RunError,
    },
    /// No drop was found at a sample (it evaporated or broke up).
    #[error("seed {seed}: no drop at t = {time}")]
    Lost { seed: u64, time: f64 },
}

/// A drop followed through one run: at every sample from the end of equilibration on, its
/// time, `droplet_deformation_x`, `droplet_radius`, `droplet_size` and `liquid_density`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DropRun {
    pub time: Vec<f64>,
    pub deformation: Vec<f64>,
    pub radius: Vec<f64>,
    pub size: Vec<f64>,
    pub liquid_density: Vec<f64>,
}

impl DropRun {
    /// The means over the run of the radius, the particle count and the core density.
    pub fn means(&self) -> [f64; 3] {
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        [
            mean(&self.radius),
            mean(&self.size),
            mean(&self.liquid_density),
        ]
    }
}

/// Runs the loaded drop scenario once with `seed` (its steps, equilibration and sampling) and
/// follows the drop of its `Droplet` analysis.
pub fn drop_run(loaded: &Loaded, seed: u64) -> Result<DropRun, RingingError> {
    if loaded.scenario().dimension == 2 {
        drop_run_in::<DVec2>(loaded, seed)
    } else {
        drop_run_in::<DVec3>(loaded, seed)
    }
}

fn drop_run_in<V: Vector>(loaded: &Loaded, seed: u64) -> Result<DropRun, RingingError> {
    let checked = loaded.checked().with_seed(seed);
    let s = checked.scenario();
    let analyses = Analyses::of::<V>(s);
    let mut scene: Scene<V> =
        build_scene(&checked).map_err(|source| RingingError::Build { seed, source })?;
    let mut out = DropRun::default();
    let step_err = |source| RingingError::Step { seed, source };
    scene.observe_now().map_err(step_err)?;
    while scene.step_count() < s.run.steps {
        scene.step().map_err(step_err)?;
        let k = scene.step_count();
        if k < s.run.equilibration || !k.is_multiple_of(s.run.sample_every) {
            continue;
        }
        let t = scene.time();
        let values = analyses.measure(scene.particles(), &scene.system.bx, t);
        let get = |name: &str| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|&(_, v)| v)
                .filter(|v| v.is_finite())
        };
        let (Some(d), Some(r), Some(n), Some(rho)) = (
            get("droplet_deformation_x"),
            get("droplet_radius"),
            get("droplet_size"),
            get("liquid_density"),
        ) else {
            return Err(RingingError::Lost { seed, time: t });
        };
        out.time.push(t);
        out.deformation.push(d);
        out.radius.push(r);
        out.size.push(n);
        out.liquid_density.push(rho);
    }
    Ok(out)
}

/// The drop runs of `seeds` (in parallel on the current pool; each run is the same on any
/// thread count, so the set is too).
pub fn drop_runs(loaded: &Loaded, seeds: &[u64]) -> Result<Vec<DropRun>, RingingError> {
    if !loaded
        .scenario()
        .analysis
        .iter()
        .any(|a| a.kind() == "Droplet")
    {
        return Err(RingingError::NoDroplet {
            scenario: loaded.scenario().name.clone(),
        });
    }
    seeds.par_iter().map(|&s| drop_run(loaded, s)).collect()
}

/// `y(t) = offset + amplitude e^{-rate t} cos(omega t + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampedCosine {
    pub offset: f64,
    pub amplitude: f64,
    /// Amplitude decay rate `beta`.
    pub rate: f64,
    /// Angular frequency of the ringing `omega`.
    pub omega: f64,
    pub phase: f64,
}

impl DampedCosine {
    /// The value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        self.offset + self.amplitude * (-self.rate * t).exp() * (self.omega * t + self.phase).cos()
    }

    /// The period of the ringing, `2 pi / omega`.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }

    /// The period of the undamped oscillator, `2 pi / sqrt(omega^2 + beta^2)`.
    pub fn natural_period(&self) -> f64 {
        2.0 * PI / self.omega.hypot(self.rate)
    }
}

/// The least-squares `(c1, c2, c0)` of `y ~ e^{-beta t} (c1 cos wt + c2 sin wt) + c0` and its
/// residual sum of squares (`None` if the normal equations are singular).
fn linear_part(t: &[f64], y: &[f64], omega: f64, rate: f64) -> Option<([f64; 3], f64)> {
    let basis = |t: f64| {
        let e = (-rate * t).exp();
        [e * (omega * t).cos(), e * (omega * t).sin(), 1.0]
    };
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (&t, &y) in t.iter().zip(y) {
        let f = basis(t);
        for i in 0..3 {
            b[i] += f[i] * y;
            for j in 0..3 {
                a[i][j] += f[i] * f[j];
            }
        }
    }
    let c = solve3(a, b)?;
    let rss = t
        .iter()
        .zip(y)
        .map(|(&t, &y)| {
            let f = basis(t);
            (y - c[0] * f[0] - c[1] * f[1] - c[2] * f[2]).powi(2)
        })
        .sum();
    Some((c, rss))
}

/// `a x = b` for a symmetric 3 x 3 system by Cramer's rule.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let scale = a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
    if d.is_nan() || d.abs() <= 1e-12 * scale.powi(3) {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let mut m = a;
        for (row, &bi) in m.iter_mut().zip(&b) {
            row[k] = bi;
        }
        det(m) / d
    }))
}

/// The damped cosine that fits `y(t)` best by least squares, its period within
/// `[shortest, longest]` and its decay rate below its angular frequency (`t` is measured
/// from the first sample). `None` with fewer than 8 samples or a range that is not one.
///
/// ```
/// use pm_cli::ringing::fit_damped_cosine;
/// let t: Vec<f64> = (0..300).map(|k| 0.5 * k as f64).collect();
/// let y: Vec<f64> = t.iter().map(|&t| 0.01 + 0.1 * (-0.02 * t).exp() * (0.3 * t + 0.4).cos()).collect();
/// let f = fit_damped_cosine(&t, &y, (5.0, 100.0)).unwrap();
/// assert!((f.omega - 0.3).abs() < 1e-6 && (f.rate - 0.02).abs() < 1e-6);
/// assert!((f.amplitude - 0.1).abs() < 1e-6 && (f.phase - 0.4).abs() < 1e-6);
/// ```
pub fn fit_damped_cosine(t: &[f64], y: &[f64], periods: (f64, f64)) -> Option<DampedCosine> {
    let (shortest, longest) = periods;
    if t.len() < 8 || t.len() != y.len() || !(0.0 < shortest && shortest < longest) {
        return None;
    }
    let t0 = t[0];
    let t: Vec<f64> = t.iter().map(|&x| x - t0).collect();
    // Search variables: u = ln omega, z = beta / omega in [0, 1).
    let (u_lo, u_hi) = ((2.0 * PI / longest).ln(), (2.0 * PI / shortest).ln());
    let rss = |u: f64, z: f64| {
        let w = u.exp();
        linear_part(&t, y, w, z * w).map_or(f64::INFINITY, |(_, r)| r)
    };
    let (nu, nz) = (160, 40);
    let (mut du, mut dz) = ((u_hi - u_lo) / nu as f64, 1.0 / nz as f64);
    let mut best = (f64::INFINITY, u_lo, 0.0);
    for i in 0..=nu {
        for j in 0..nz {
            let (u, z) = (u_lo + i as f64 * du, j as f64 * dz);
            let r = rss(u, z);
            if r < best.0 {
                best = (r, u, z);
            }
        }
    }
    // Refine: a 5 x 5 stencil about the best point, its spacing halved each round.
    for _ in 0..40 {
        du *= 0.5;
        dz *= 0.5;
        let (_, u0, z0) = best;
        for i in -2..=2 {
            for j in -2..=2 {
                let (u, z) = (u0 + i as f64 * du, (z0 + j as f64 * dz).clamp(0.0, 0.999));
                let r = rss(u, z);
                if r < best.0 {
                    best = (r, u, z);
                }
            }
        }
    }
    let (_, u, z) = best;
    let omega = u.exp();
    let rate = z * omega;
    let ([c1, c2, c0], _) = linear_part(&t, y, omega, rate)?;
    // c1 cos wt + c2 sin wt = A cos(wt + phi) with A cos phi = c1, -A sin phi = c2; the
    // phase refers to the first sample's time, moved back to t = 0 of the caller.
    let phase = (-c2).atan2(c1) - omega * t0;
    let shift = (-rate * t0).exp();
    Some(DampedCosine {
        offset: c0,
        amplitude: c1.hypot(c2) / shift,
        rate,
        omega,
        phase: phase.rem_euclid(2.0 * PI),
    })
}

/// The seed-averaged ringing of a drop and its jackknife errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ringing {
    /// The fit to the seed-averaged deformation (times from the first sample).
    pub fit: DampedCosine,
    /// Jackknife standard errors of `fit.period()`, `fit.natural_period()` and `fit.rate`.
    pub period_error: f64,
    pub natural_period_error: f64,
    pub rate_error: f64,
    /// Mean drop radius (`droplet_radius`, from the gyration tensor), particle count and core
    /// number density over all samples of all seeds.
    pub radius: f64,
    pub size: f64,
    pub liquid_density: f64,
    /// Seeds averaged.
    pub seeds: usize,
}

/// The mean over runs of `deformation`, sample by sample, over the samples all runs have,
/// with the times from the first sample.
fn average(runs: &[&DropRun]) -> (Vec<f64>, Vec<f64>) {
    let n = runs.iter().map(|r| r.time.len()).min().unwrap_or(0);
    let t: Vec<f64> = runs.first().map_or(vec![], |r| {
        r.time[..n].iter().map(|t| t - r.time[0]).collect()
    });
    let y = (0..n)
        .map(|k| runs.iter().map(|r| r.deformation[k]).sum::<f64>() / runs.len() as f64)
        .collect();
    (t, y)
}

/// The fit of the seed-averaged deformation of `runs` (at least 3) with its jackknife errors
/// (leave one seed out); `None` if a fit fails.
pub fn seed_averaged(runs: &[DropRun], periods: (f64, f64)) -> Option<Ringing> {
    let n = runs.len();
    if n < 3 {
        return None;
    }
    let all: Vec<&DropRun> = runs.iter().collect();
    let fit_of = |set: &[&DropRun]| {
        let (t, y) = average(set);
        fit_damped_cosine(&t, &y, periods)
    };
    let fit = fit_of(&all)?;
    let leave_out: Vec<DampedCosine> = (0..n)
        .map(|k| {
            let set: Vec<&DropRun> = (0..n).filter(|&j| j != k).map(|j| &runs[j]).collect();
            fit_of(&set)
        })
        .collect::<Option<_>>()?;
    let jackknife = |f: fn(&DampedCosine) -> f64| {
        let v: Vec<f64> = leave_out.iter().map(f).collect();
        let m = v.iter().sum::<f64>() / n as f64;
        ((n as f64 - 1.0) / n as f64 * v.iter().map(|x| (x - m).powi(2)).sum::<f64>()).sqrt()
    };
    let mut sums = [0.0; 3];
    for r in runs {
        for (s, m) in sums.iter_mut().zip(r.means()) {
            *s += m;
        }
    }
    let [radius, size, liquid_density] = sums.map(|s| s / n as f64);
    Some(Ringing {
        fit,
        period_error: jackknife(DampedCosine::period),
        natural_period_error: jackknife(DampedCosine::natural_period),
        rate_error: jackknife(|f| f.rate),
        radius,
        size,
        liquid_density,
        seeds: n,
    })
}

impl Ringing {
    /// The equimolar radius of the drop: that of a ball of the core density holding all its
    /// particles, `V(R_e) = size / liquid_density`. With a diffuse interface it is below the
    /// gyration radius `radius`, which the outer part of the interface weighs more.
    pub fn equimolar_radius(&self, dimension: usize) -> f64 {
        let v = self.size / self.liquid_density;
        if dimension == 2 {
            (v / PI).sqrt()
        } else {
            (3.0 * v / (4.0 * PI)).cbrt()
        }
    }
}

/// The inviscid period of the n = 2 shape mode of a drop of `size` particles (mass
/// `mass` each) and radius `radius` with surface tension `tension`, its density
/// `rho = size mass / V(R)`: Lamb (1932) in 2D, `omega^2 = 6 gamma / (rho R^3)`
/// (`n (n^2 - 1)`), Rayleigh (1879) in 3D, `omega^2 = 8 gamma / (rho R^3)`
/// (`l (l - 1) (l + 2)`); physics.md section 7.
///
/// ```
/// // 2D: rho R^3 = N m R / pi.
/// let t = pm_cli::ringing::capillary_period(2, 489.0, 1.0, 9.6, 2.28);
/// assert!((t - 2.0 * std::f64::consts::PI * (489.0 * 9.6 / (std::f64::consts::PI * 6.0 * 2.28)).sqrt()).abs() < 1e-12);
/// ```
pub fn capillary_period(dimension: usize, size: f64, mass: f64, radius: f64, tension: f64) -> f64 {
    let rho = size * mass / pmcore::droplet::ball_volume(dimension, radius);
    let k = if dimension == 2 { 6.0 } else { 8.0 };
    2.0 * PI * (rho * radius.powi(3) / (k * tension)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Noise-free samples of known damped cosines come back (to the refinement's
    /// resolution), also with a strong damping and a period near the range's edge.
    #[test]
    fn fit_recovers_known_damped_cosines() {
        for (w, b, a, p, c) in [(0.12, 0.01, 0.09, 0.0, 0.002), (0.5, 0.2, 0.2, 2.0, -0.01)] {
            let t: Vec<f64> = (0..400).map(|k| 3.0 + 0.55 * k as f64).collect();
            let y: Vec<f64> = t
                .iter()
                .map(|&t| c + a * (-b * t).exp() * (w * t + p).cos())
                .collect();
            let f = fit_damped_cosine(&t, &y, (10.0, 200.0)).unwrap();
            for (got, want) in [(f.omega, w), (f.rate, b), (f.amplitude, a), (f.offset, c)] {
                assert!((got - want).abs() < 1e-6, "{f:?}");
            }
            assert!((f.at(t[17]) - y[17]).abs() < 1e-8);
        }
    }

    /// The jackknife over seeds of noisy copies of one ringing (white noise 0.02 per sample,
    /// as a thermal drop's shape noise, on an amplitude 0.1): the error is positive and small
    /// (the period is resolved to well under a unit), and the fit lies within four of its
    /// errors of the truth (a jackknife error from eight seeds is itself uncertain by ~25 %,
    /// so four rather than three; the noise is fixed by the seeds: the test is deterministic).
    #[test]
    fn jackknife_error_covers_the_truth() {
        let truth = DampedCosine {
            offset: 0.0,
            amplitude: 0.1,
            rate: 0.01,
            omega: 0.13,
            phase: 0.0,
        };
        let runs: Vec<DropRun> = (0..8u64)
            .map(|seed| {
                let rng = pmcore::RandomSource::new(seed);
                let time: Vec<f64> = (0..500).map(|k| 0.55 * k as f64).collect();
                let deformation = time
                    .iter()
                    .enumerate()
                    .map(|(k, &t)| {
                        let mut g =
                            rng.particle(pmcore::random::streams::INITIAL_VELOCITIES, 9, k as u32);
                        truth.at(t) + 0.02 * pmcore::random::normal(&mut g)
                    })
                    .collect();
                DropRun {
                    radius: vec![9.6; time.len()],
                    size: vec![489.0; time.len()],
                    liquid_density: vec![1.69; time.len()],
                    time,
                    deformation,
                }
            })
            .collect();
        let r = seed_averaged(&runs, (10.0, 200.0)).unwrap();
        assert!(r.period_error > 0.0 && r.period_error < 1.0, "{r:?}");
        assert!(
            (r.fit.period() - truth.period()).abs() < 4.0 * r.period_error,
            "{r:?}"
        );
        assert!((r.radius - 9.6).abs() < 1e-12 && (r.size - 489.0).abs() < 1e-9 && r.seeds == 8);
        let re = r.equimolar_radius(2);
        assert!((std::f64::consts::PI * re * re * 1.69 - 489.0).abs() < 1e-9);
    }
}
