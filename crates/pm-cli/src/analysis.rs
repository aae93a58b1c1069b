//! Measurements a scenario asks for in `analysis:`, taken at every sample beside the standard
//! observables and reported the same way (summary statistics, the MCAP `/observables`
//! channel).

mod channel;
mod pore;
mod slab;

use crate::build::species_index;
use crate::laplace::Laplace;
use crate::scenario::{AnalysisSpec, Scenario};
use pm_analysis::Estimate;
use pm_analysis::drop_shape::{axis_deformation, deformation, ringing_period as period_of};
use pm_analysis::droplet::{Droplet, largest_droplet};
use pmcore::{NoParticleVirial, Observables, ParticleVirialTap, Particles, Scene, SimBox, Vector};
use std::collections::BTreeMap;

/// The largest droplet of some species (`pm_analysis::droplet`).
struct DropletAnalysis {
    link: f64,
    threshold: Option<f64>,
    /// `analysed[s]`: whether species `s` is analysed.
    analysed: Vec<bool>,
    /// The Laplace-law surface tension, when asked for.
    laplace: Option<Laplace>,
}

/// Every analysis of a scenario.
pub struct Analyses {
    droplets: Vec<DropletAnalysis>,
    pores: Vec<pore::PoreAnalysis>,
    channels: Vec<channel::ChannelFlowAnalysis>,
    slabs: Vec<slab::SlabAnalysis>,
    /// The scene's virial shares, when some analysis needs them.
    tap: Option<ParticleVirialTap>,
}

impl Analyses {
    /// The analyses a (validated) scenario lists, for its built `scene`. A Laplace analysis
    /// installs a virial tap on the scene's terms (`pmcore::ParticleVirialTap`), which
    /// refuses a term that does not report its virial per particle.
    pub fn of<V: Vector>(s: &Scenario, scene: &mut Scene<V>) -> Result<Self, NoParticleVirial> {
        let mut tap = None;
        let mut droplets = Vec::new();
        let mut pores = Vec::new();
        let mut channels = Vec::new();
        let mut slabs = Vec::new();
        for a in &s.analysis {
            match a {
                AnalysisSpec::Droplet {
                    link,
                    threshold,
                    species,
                    laplace,
                } => {
                    let mut analysed = vec![species.is_empty(); s.species.len()];
                    for name in species {
                        analysed[species_index(s, name) as usize] = true;
                    }
                    droplets.push(DropletAnalysis {
                        link: *link,
                        threshold: *threshold,
                        analysed,
                        laplace: match (laplace, &tap) {
                            (false, _) => None,
                            (true, Some(t)) => {
                                Some(Laplace::of::<V>(s, ParticleVirialTap::clone(t)))
                            }
                            (true, None) => {
                                let t = ParticleVirialTap::install(scene)?;
                                tap = Some(t.clone());
                                Some(Laplace::of::<V>(s, t))
                            }
                        },
                    });
                }
                AnalysisSpec::PoreLiquid {
                    threshold,
                    cell,
                    species,
                } => pores.push(pore::PoreAnalysis::new(s, *threshold, *cell, species)),
                AnalysisSpec::ChannelFlow => channels.push(channel::ChannelFlowAnalysis::new(s)),
                AnalysisSpec::Slab {
                    normal,
                    margin,
                    species,
                } => slabs.push(slab::SlabAnalysis::new::<V>(s, *normal, *margin, species)),
            }
        }
        Ok(Self {
            droplets,
            pores,
            channels,
            slabs,
            tap,
        })
    }

    /// Records the virial shares of `scene` now, for a caller that steps the scene itself
    /// and measures at a step no observer was due at (an observer's samples are recorded by
    /// the force evaluation). Nothing to do without a Laplace analysis.
    pub fn refresh<V: Vector>(&self, scene: &Scene<V>) {
        if let Some(t) = &self.tap {
            t.refresh(scene)
                .expect("checked when the tap was installed");
        }
    }

    /// The named values at time `t`, the same names at every sample (the MCAP channel's schema
    /// lists the first sample's): NaN where a value is not defined (no liquid particle, or
    /// the vapour region does not fit in the box). NaN is written as `null` and left out of
    /// the statistics.
    pub fn measure<V: Vector>(
        &self,
        p: &Particles<V>,
        bx: &SimBox<V>,
        t: f64,
    ) -> Vec<(&'static str, f64)> {
        let mut out = Vec::new();
        for d in &self.droplets {
            let include = |slot: usize| !p.frozen[slot] && d.analysed[p.species[slot] as usize];
            // The link was validated against the box, so the search cannot fail.
            let drop = largest_droplet(p, bx, d.link, d.threshold, include)
                .ok()
                .flatten();
            let value = |f: fn(&Droplet) -> f64| drop.as_ref().map_or(f64::NAN, f);
            out.extend([
                ("droplet_size", value(|d| d.size as f64)),
                ("droplet_radius", value(|d| d.radius)),
                (
                    "droplet_radius_of_gyration",
                    value(|d| d.radius_of_gyration),
                ),
                ("droplet_asphericity", value(|d| d.asphericity)),
                (
                    "droplet_deformation",
                    value(|d| deformation(d.gyration, V::DIM)),
                ),
                (
                    "droplet_deformation_x",
                    value(|d| axis_deformation(d.gyration, V::DIM)),
                ),
                ("liquid_density", value(|d| d.liquid_density)),
                (
                    "vapour_density",
                    value(|d| d.vapour_density.unwrap_or(f64::NAN)),
                ),
            ]);
            if let Some(laplace) = &d.laplace {
                let v = drop
                    .as_ref()
                    .map(|drop| laplace.measure(p, bx, drop, d.link, include));
                let value = |f: fn(&pm_analysis::laplace::LaplaceValues) -> f64| {
                    v.as_ref().map_or(f64::NAN, |(v, _)| f(v))
                };
                out.extend([
                    ("pressure_inside", value(|v| v.inside)),
                    ("pressure_outside", value(|v| v.outside)),
                    ("laplace_tension", value(|v| v.tension)),
                ]);
                if laplace.has_eos() {
                    out.push((
                        "pressure_inside_eos",
                        v.as_ref().and_then(|(_, eos)| *eos).unwrap_or(f64::NAN),
                    ));
                }
            }
        }
        for a in &self.pores {
            out.extend(a.measure(p, bx));
        }
        for a in &self.channels {
            out.extend(a.measure(p, t));
        }
        for a in &self.slabs {
            out.extend(a.measure(p, bx));
        }
        out
    }

    /// The values that come from the sample's pressure tensor (the `Slab` tension), after
    /// those of [`Analyses::measure`] at every sample.
    pub fn from_pressure<V: Vector>(
        &self,
        obs: &Observables,
        bx: &SimBox<V>,
    ) -> Vec<(&'static str, f64)> {
        self.slabs.iter().map(|a| a.tension(obs, bx)).collect()
    }
}

/// Crossing intervals scattering by more than this fraction of their mean are not a ringing
/// mode (`pm_analysis::drop_shape::Period::interval_scatter`, crossings closer than two samples
/// merged). Measured: the fig. 9 SPH drop's clear ringing 0.21 (its first, large-amplitude
/// half period is longer); a damped oscillator driven by white noise (simulated, 4000
/// crossings) 0.21, 0.37, 0.51, 0.66 at quality factors 20, 5, 2, 1; an Ornstein-Uhlenbeck
/// signal (the shape noise of an overdamped drop) sampled every 2 to 0.1 correlation
/// times 0.45-1.1. So below 0.4: a mode with a quality factor above about 4.
pub const RINGING_SCATTER: f64 = 0.4;

/// A period is resolved by at least this many samples (fewer: the crossings of noise that
/// changes between samples).
pub const SAMPLES_PER_PERIOD: f64 = 8.0;

/// `droplet_crossing_scatter` and `droplet_period`: the zero crossings of
/// `droplet_deformation_x` about its mean over the production samples (taken every
/// `interval` time units), fitted as `t_k = t_0 + k T / 2`
/// (`pm_analysis::drop_shape::ringing_period`). The scatter of the intervals between crossings
/// (error: `s / sqrt(2 (n - 1))`, a normal sample's, over the `n - 1` intervals) tells a
/// ringing mode from noise; the period, with the fit's standard error (`samples` counts the
/// crossings), is given only when the scatter is below [`RINGING_SCATTER`] and the period
/// spans at least [`SAMPLES_PER_PERIOD`] samples (a ringing that has decayed into noise for
/// much of the production is refused too: sample its ringing part). Both are left
/// out when the drop was not analysed or crossed its mean fewer than 4 times (an
/// overdamped drop with little noise).
pub fn ringing_period(
    samples: &BTreeMap<String, Vec<f64>>,
    interval: f64,
) -> Vec<(String, Estimate)> {
    let Some(d) = samples.get("droplet_deformation_x") else {
        return Vec::new();
    };
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let t: Vec<f64> = (0..d.len()).map(|k| k as f64 * interval).collect();
    // Crossings closer than two samples are noise riding on one crossing.
    let Some(p) = period_of(&t, d, mean, 2.0 * interval) else {
        return Vec::new();
    };
    let scatter = Estimate {
        mean: p.interval_scatter,
        stderr: p.interval_scatter / (2.0 * (p.crossings - 2) as f64).sqrt(),
        samples: p.crossings - 1,
        error_converged: true,
    };
    let mut out = vec![("droplet_crossing_scatter".to_owned(), scatter)];
    if p.interval_scatter < RINGING_SCATTER && p.period >= SAMPLES_PER_PERIOD * interval {
        out.push((
            "droplet_period".to_owned(),
            Estimate {
                mean: p.period,
                stderr: p.error,
                samples: p.crossings,
                // The error of a fit to the crossings, not of a correlated series.
                error_converged: true,
            },
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed pseudo-random sequence of unit-variance normals (Box-Muller on an LCG), so
    /// the tests are deterministic.
    fn normals(n: usize) -> Vec<f64> {
        let mut x = 2024u64;
        let mut uniform = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos())
            .collect()
    }

    fn series(d: Vec<f64>) -> BTreeMap<String, Vec<f64>> {
        BTreeMap::from([("droplet_deformation_x".to_owned(), d)])
    }

    /// The shape noise of an overdamped drop (an Ornstein-Uhlenbeck signal, correlation
    /// time 3 samples, 2000 samples: ~500 crossings, scatter ~0.7) gives no period; a
    /// damped ringing (period 40 samples, decay time 1000 samples) under the same noise at
    /// a hundredth of its start amplitude gives one, within 3 of its standard errors.
    #[test]
    fn noise_has_no_period_and_ringing_has_its_own() {
        let noise = normals(2000);
        let a = (-1.0f64 / 3.0).exp();
        let mut x = 0.0;
        let ou: Vec<f64> = noise
            .iter()
            .map(|w| {
                x = a * x + (1.0 - a * a).sqrt() * w;
                x
            })
            .collect();
        let got = ringing_period(&series(ou.clone()), 1.0);
        assert_eq!(got.len(), 1, "{got:?}");
        assert!(
            got[0].1.mean > RINGING_SCATTER + 3.0 * got[0].1.stderr,
            "{got:?}"
        );

        let ringing: Vec<f64> = (0..2000)
            .map(|k| {
                let t = k as f64;
                (-t / 1000.0).exp() * (std::f64::consts::TAU * t / 40.0).cos() + 0.01 * ou[k]
            })
            .collect();
        let got = ringing_period(&series(ringing), 1.0);
        let (name, period) = &got[1];
        assert_eq!(name, "droplet_period");
        assert!((period.mean - 40.0).abs() < 3.0 * period.stderr, "{got:?}");
    }
}
