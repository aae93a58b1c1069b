//! Turning a validated scenario into a scene: the scene holds exactly the effects the
//! scenario names.

pub(crate) use crate::interactions::sph::{
    density_form, fluid_species, smoothing_kernel, vdw_attraction,
};

use crate::interactions::{CheckedTerm, kernel_kind, md, sph};
use crate::load::{Checked, box_lengths};
use crate::scenario::{
    AttractionPairSpec, FluidVelocitySpec, IntegratorSpec, InteractionSpec, KernelKindSpec,
    KernelScaleSpec, LatticeKind, ModifierSpec, PairwiseSpec, Scenario, SystemSpec, VelocitySpec,
};
use pm_dpd::{
    BondedDpd, Dpd, DpdPair, KernelAttraction, KernelPair, LinearAttraction, LinearPair,
    LoweAndersen, ManyBodyDpd,
};
use pm_md::{Andersen, Berendsen, FluidVelocity, Langevin, NoseHooverChain};
use pm_sph::{PairwiseForce, PairwiseStrength};
use pmcore::{
    Bonds, CoreError, Effects, ForceTerm, GrootWarren, HookeanBonds, Integrator, Kernel,
    KernelScale, Modifier, PairTerm, Particles, RandomSource, Scene, SceneSettings, SimBox,
    Species, Vector, VelocityVerlet, lattice, observables,
};
use thiserror::Error;

pub mod walls;

/// A scene could not be built from a scenario that passed validation (a value the engines
/// refuse for a reason validation does not know).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BuildError {
    /// The core refused a value.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// The MD engine refused a value.
    #[error(transparent)]
    Md(#[from] pm_md::MdError),
    /// The DPD engine refused a value.
    #[error(transparent)]
    Dpd(#[from] pm_dpd::DpdError),
    /// The walls could not be built (a random geometry that misses its target, walls that
    /// close).
    #[error("walls: {0}")]
    Walls(#[from] pm_walls::WallError),
    /// The fluid region of the walls section holds no fluid particle.
    #[error(
        "walls: no fill particle lies in the fluid region ({region}) outside the solid; move or enlarge it"
    )]
    NoFluid { region: String },
    /// The run of the fill before the walls are carved stopped.
    #[error("walls: equilibrating the fill before carving the walls: {0}")]
    Equilibration(#[source] pmcore::RunError),
    /// The SPH engine refused a value.
    #[error(transparent)]
    Sph(#[from] pm_sph::SphError),
}

pub(crate) fn species_index(s: &Scenario, name: &str) -> u16 {
    s.species
        .iter()
        .position(|sp| sp.name == name)
        .expect("validated species name") as u16
}

/// The fcc (centred square) sites of `density` within `radius` of `centre`, then stretched
/// at constant volume by `stretch` along x (`stretch^(-1/(D-1))` across); with `cut`, the
/// unstretched sites within that ellipse (ellipsoid) instead.
fn lattice_ball<V: Vector>(
    centre: V,
    radius: f64,
    density: f64,
    stretch: f64,
    cut: bool,
) -> Vec<V> {
    let per_cell = if V::DIM == 3 { 4.0 } else { 2.0 };
    let a0 = (per_cell / density).powf(1.0 / V::DIM as f64);
    let scale = |a: usize| stretch_factor::<V>(stretch, a);
    // The lattice covers what is kept: the ball (then stretched), or the ellipse.
    let reach = if cut {
        radius * scale(0).max(scale(1))
    } else {
        radius
    };
    let cells = (2.0 * reach / a0).ceil() as usize + 1;
    let c = [cells, cells, if V::DIM == 3 { cells } else { 1 }];
    let half = V::splat(0.5 * cells as f64 * a0);
    let sites = lattice::fcc::<V>(c, a0)
        .into_iter()
        .map(|r| r - half + centre);
    if cut {
        // The sites of the unstrained lattice inside the stretched ellipse.
        sites
            .filter(|&r| {
                let d = r - centre;
                (0..V::DIM)
                    .map(|a| (d.get(a) / scale(a)).powi(2))
                    .sum::<f64>()
                    <= radius * radius
            })
            .collect()
    } else {
        sites
            .filter(|&r| (r - centre).norm2() <= radius * radius)
            .map(|r| centre + V::from_fn(|a| (r - centre).get(a) * scale(a)))
            .collect()
    }
}

/// The sites of `cells` unit cells (edge `a0`) of a `kind` lattice centred on `centre`, each
/// moved by up to `jitter a0` per axis (uniform; stream `INITIAL_POSITIONS` at key 1, the
/// site's index as id).
fn lattice_block<V: Vector>(
    kind: LatticeKind,
    cells: &[usize],
    a0: f64,
    centre: V,
    jitter: f64,
    random: &RandomSource,
) -> Vec<V> {
    let c = [cells[0], cells[1], cells.get(2).copied().unwrap_or(1)];
    let sites: Vec<V> = match kind {
        LatticeKind::Fcc => lattice::fcc(c, a0),
        LatticeKind::SimpleCubic => lattice::simple_cubic(c, a0),
    };
    let half = V::from_fn(|a| 0.5 * c[a] as f64 * a0);
    sites
        .into_iter()
        .enumerate()
        .map(|(k, r)| {
            let mut g = random.particle(pmcore::random::streams::INITIAL_POSITIONS, 1, k as u32);
            r - half
                + centre
                + V::from_fn(|_| jitter * a0 * (2.0 * pmcore::random::uniform(&mut g) - 1.0))
        })
        .collect()
}

/// The scale of axis `a` in a constant-volume stretch by `stretch` along axis 0.
fn stretch_factor<V: Vector>(stretch: f64, a: usize) -> f64 {
    if a == 0 {
        stretch
    } else {
        stretch.powf(-1.0 / (V::DIM as f64 - 1.0))
    }
}

/// Pairs `(a, b)` with `a <= b` in upper-triangle order, mapped through `param`.
fn pair_list<P, T>(
    s: &Scenario,
    pairs: &[P],
    species: impl Fn(&P) -> &(String, String),
    param: impl Fn(&P) -> T,
) -> Vec<T> {
    let n = s.species.len();
    let mut out = Vec::with_capacity(n * (n + 1) / 2);
    for a in 0..n {
        for b in a..n {
            let p = pairs
                .iter()
                .find(|p| {
                    let (x, y) = species(p);
                    let (x, y) = (species_index(s, x) as usize, species_index(s, y) as usize);
                    (x.min(y), x.max(y)) == (a, b)
                })
                .expect("validated: every species pair is listed");
            out.push(param(p));
        }
    }
    out
}

/// The kernel-energy attraction of a `KernelAttraction` interaction; a `UnitPeak` scale is
/// folded into the strengths (`S W / W(0)`).
pub(crate) fn kernel_attraction<V: Vector>(
    s: &Scenario,
    kernel: KernelKindSpec,
    scale: KernelScaleSpec,
    pairs: &[AttractionPairSpec],
) -> Result<KernelAttraction, BuildError> {
    let kind = kernel_kind(kernel);
    let scale = match scale {
        KernelScaleSpec::Normalised => KernelScale::Normalised,
        KernelScaleSpec::UnitPeak => KernelScale::UnitPeak,
    };
    let w = |r0: f64| Kernel::new(kind, r0, V::DIM);
    let mut list = Vec::new();
    for p in pair_list(s, pairs, |p| &p.species, |p| p.clone()) {
        let (repulsive, attractive) = (w(p.r0_r)?, w(p.r0_a)?);
        list.push(KernelPair {
            s_r: p.s_r * scale.factor(&repulsive),
            repulsive,
            s_a: p.s_a * scale.factor(&attractive),
            attractive,
        });
    }
    Ok(KernelAttraction::new(s.species.len(), &list)?)
}

/// The Tartakovsky-Meakin pairwise force of an `SphPairwise` interaction.
pub(crate) fn pairwise_force(
    s: &Scenario,
    pairs: &[PairwiseSpec],
) -> Result<PairwiseForce, BuildError> {
    let list = pair_list(
        s,
        pairs,
        |p| &p.species,
        |p| PairwiseStrength {
            strength: p.strength,
            range: p.cutoff,
        },
    );
    Ok(PairwiseForce::new(s.species.len(), &list)?)
}

fn force_terms<V: Vector>(c: &Checked) -> Result<Vec<Box<dyn ForceTerm<V>>>, BuildError> {
    let s = c.scenario();
    let n = s.species.len();
    let mut terms: Vec<Box<dyn ForceTerm<V>>> = Vec::new();
    for (inter, checked) in s.interactions.iter().zip(c.terms()) {
        if let CheckedTerm::Md(kernel) = checked {
            terms.push(md::term::<V>(kernel)?);
            continue;
        }
        match inter {
            // Built from their checked kernels above.
            InteractionSpec::LennardJones { .. }
            | InteractionSpec::SoftCosine { .. }
            | InteractionSpec::Morse { .. } => {}
            InteractionSpec::KernelAttraction {
                kernel,
                scale,
                pairs,
            } => {
                terms.push(Box::new(PairTerm::new(
                    "kernel attraction",
                    kernel_attraction::<V>(s, *kernel, *scale, pairs)?,
                )?));
            }
            InteractionSpec::LinearAttraction { pairs } => {
                let list = pair_list(
                    s,
                    pairs,
                    |p| &p.species,
                    |p| LinearPair {
                        s_r: p.s_r,
                        r0_r: p.r0_r,
                        s_a: p.s_a,
                        r0_a: p.r0_a,
                    },
                );
                terms.push(Box::new(PairTerm::new(
                    "linear attraction",
                    LinearAttraction::new(n, &list)?,
                )?));
            }
            InteractionSpec::ManyBodyDpd {
                a,
                b,
                cutoff,
                density_cutoff,
            } => {
                terms.push(Box::new(ManyBodyDpd::new(
                    *a,
                    *b,
                    *cutoff,
                    *density_cutoff,
                )?));
            }
            InteractionSpec::Sph { .. } => {
                terms.push(Box::new(sph::sph_term::<V>(s, inter, |n| {
                    species_index(s, n)
                })?));
            }
            InteractionSpec::SphPhaseField { .. } => {
                terms.push(Box::new(sph::phase_field_term::<V>(s, inter)?));
            }
            InteractionSpec::SphVdwAttraction { .. } => {
                terms.push(Box::new(PairTerm::new(
                    "van der Waals attraction",
                    vdw_attraction::<V>(s, inter)?,
                )?));
            }
            InteractionSpec::SphPairwise { pairs } => {
                terms.push(Box::new(PairTerm::new(
                    "pairwise force",
                    pairwise_force(s, pairs)?,
                )?));
            }
            InteractionSpec::StrainField { strength, until } => {
                terms.push(Box::new(pmcore::StrainField::new(*strength, *until)?));
            }
            InteractionSpec::Gravity {
                acceleration,
                species,
            } => {
                let acts_on = (0..n)
                    .map(|k| {
                        species
                            .iter()
                            .any(|name| species_index(s, name) as usize == k)
                    })
                    .collect();
                terms.push(Box::new(pmcore::fields::BodyForce::new(
                    V::from_fn(|a| acceleration[a]),
                    acts_on,
                )));
            }
            InteractionSpec::Dpd { kt, sigma, pairs } => {
                let list = pair_list(
                    s,
                    pairs,
                    |p| &p.species,
                    |p| DpdPair {
                        a: p.a,
                        gamma: p.gamma,
                        rc: p.cutoff,
                    },
                );
                terms.push(Box::new(Dpd::new(n, &list, *kt, *sigma)?));
            }
            InteractionSpec::HookeanBonds { k, .. } => {
                // The breaking strain is the topology's (crate::bonded::topology).
                terms.push(Box::new(HookeanBonds::<V>::new(*k)?));
            }
            InteractionSpec::BondedDpd { kt, gamma, cutoff } => {
                terms.push(Box::new(BondedDpd::<V>::new(*kt, *gamma, *cutoff)?));
            }
        }
    }
    Ok(terms)
}

fn modifiers<V: Vector>(s: &Scenario) -> Result<Vec<Box<dyn Modifier<V>>>, BuildError> {
    let mut out: Vec<Box<dyn Modifier<V>>> = Vec::new();
    for m in &s.modifiers {
        out.push(match m {
            ModifierSpec::Andersen { kt, nu } => Box::new(Andersen::new(*kt, *nu)?),
            ModifierSpec::Berendsen { kt, tau } => Box::new(Berendsen::new(*kt, *tau)?),
            ModifierSpec::LoweAndersen { kt, rate, cutoff } => {
                Box::new(LoweAndersen::new(*kt, *rate, *cutoff)?)
            }
            ModifierSpec::NoseHoover { kt, tau, chain } => {
                Box::new(NoseHooverChain::new(*kt, *tau, *chain)?)
            }
            ModifierSpec::Deform {
                at,
                stretch,
                within,
            } => Box::new(pmcore::Deform::new(*at, *stretch, *within)?),
            ModifierSpec::Brownian {
                kt,
                gamma,
                fluid_velocity,
            } => {
                let fluid = match fluid_velocity {
                    None => FluidVelocity::Uniform(V::ZERO),
                    Some(FluidVelocitySpec::Uniform(v)) => {
                        FluidVelocity::Uniform(V::from_fn(|a| v[a]))
                    }
                    Some(FluidVelocitySpec::Shear {
                        rate,
                        flow_axis,
                        gradient_axis,
                    }) => FluidVelocity::Shear {
                        rate: *rate,
                        flow_axis: *flow_axis,
                        gradient_axis: *gradient_axis,
                    },
                };
                Box::new(Langevin::new(*kt, *gamma, fluid)?)
            }
        });
    }
    Ok(out)
}

/// Builds the scene of a checked scenario in dimension `V::DIM`.
pub fn build_scene<V: Vector>(c: &Checked) -> Result<Scene<V>, BuildError> {
    Ok(build_scene_with_probes(c)?.0)
}

/// Builds the scene and the extra observables its scenario calls for.
pub fn build_scene_with_probes<V: Vector>(
    c: &Checked,
) -> Result<(Scene<V>, crate::probes::Probes), BuildError> {
    let (s, dt) = (c.scenario(), c.dt());
    let lengths = box_lengths(s);
    // The bond topology of a bonded system (none otherwise).
    let mut bonds = Bonds::default();
    let mut frozen_velocity: Vec<Option<V>> = Vec::new();
    let mut species_of: Vec<u16> = Vec::new();
    let (periodic, species_name, pos) = match &s.system {
        SystemSpec::Lattice {
            kind,
            cells,
            species,
            periodic,
            ..
        } => {
            let a0 = lengths[0] / cells[0] as f64;
            let c = [cells[0], cells[1], cells.get(2).copied().unwrap_or(1)];
            let pos: Vec<V> = match kind {
                LatticeKind::Fcc => lattice::fcc(c, a0),
                LatticeKind::SimpleCubic => lattice::simple_cubic(c, a0),
            };
            (*periodic, species, pos)
        }
        SystemSpec::Ball {
            density,
            radius,
            species,
            periodic,
            stretch,
            cut,
            ..
        } => {
            let centre = V::from_fn(|a| 0.5 * lengths[a]);
            let pos = lattice_ball(centre, *radius, *density, *stretch, *cut);
            (*periodic, species, pos)
        }
        SystemSpec::Block {
            kind,
            density,
            cells,
            species,
            jitter,
            periodic,
            ..
        } => {
            let a0 = crate::load::lattice_constant(*kind, *density, s.dimension);
            let centre = V::from_fn(|a| 0.5 * lengths[a]);
            let pos = lattice_block(
                *kind,
                cells,
                a0,
                centre,
                *jitter,
                &RandomSource::new(s.seed),
            );
            (*periodic, species, pos)
        }
        SystemSpec::Random {
            count,
            species,
            periodic,
            ..
        } => {
            let l = V::from_fn(|a| lengths[a]);
            (
                *periodic,
                species,
                lattice::random_uniform(*count, l, &RandomSource::new(s.seed)),
            )
        }
        SystemSpec::Membrane {
            columns,
            rows,
            spacing,
            margin,
            species,
        } => {
            let net = crate::bonded::membrane::<V>(*columns, *rows, *spacing, *margin, &lengths);
            bonds = crate::bonded::topology(s, &net)?;
            ([false; 3], species, net.positions)
        }
        SystemSpec::Channel { species, .. } => {
            let layout = sph::channel_layout::<V>(s, |n| species_index(s, n));
            species_of = layout.species;
            frozen_velocity = layout.wall_velocity;
            ([true, false, true], species, layout.pos)
        }
    };
    let bx = SimBox::new(V::from_fn(|a| lengths[a]), periodic)?;
    let table: Vec<Species> = s
        .species
        .iter()
        .map(|sp| Species {
            name: sp.name.clone(),
            mass: sp.mass,
        })
        .collect();
    let sp = species_index(s, species_name);
    let skin = s.integrator.skin();
    let terms = force_terms::<V>(c)?;
    let mut mods = modifiers::<V>(s)?;
    let walled = match &s.walls {
        Some(w) => {
            let fill = walls::equilibrated_fill::<V>(c, w, pos.clone())?;
            Some(walls::carve_walls(s, w, &bx, &fill)?)
        }
        None => None,
    };
    let pos = walled.as_ref().map_or(pos, |w| w.fluid.clone());
    let n = pos.len();
    if species_of.is_empty() {
        species_of = vec![sp; n];
    }
    let conserved = walled.is_none()
        && terms.iter().all(|t| t.conserves_momentum())
        && mods.iter().all(|m| m.conserves_momentum());
    let vel = match s.velocities {
        VelocitySpec::Zero => vec![V::ZERO; n],
        VelocitySpec::MaxwellBoltzmann { kt } => {
            let dof = observables::degrees_of_freedom(V::DIM, n, conserved);
            let masses: Vec<f64> = species_of.iter().map(|&k| table[k as usize].mass).collect();
            lattice::maxwell_boltzmann(&masses, kt, dof, &RandomSource::new(s.seed))
        }
        VelocitySpec::TaylorGreen { amplitude } => {
            let k = [0, 1].map(|a| 2.0 * std::f64::consts::PI / lengths[a]);
            pos.iter()
                .map(|x| {
                    let (kx, ky) = (k[0] * x.get(0), k[1] * x.get(1));
                    let u = [kx.sin() * ky.cos(), -kx.cos() * ky.sin()];
                    V::from_fn(|a| if a < 2 { amplitude * u[a] } else { 0.0 })
                })
                .collect()
        }
    };
    let mut probes = crate::probes::Probes::default();
    let mut particles = match walled {
        Some(w) => {
            probes = crate::probes::Probes::walls(w.tally);
            mods.push(w.bounce_back);
            pm_walls::with_frozen_walls(table, pos, vel, species_of, w.wall, w.wall_species)?
        }
        None => Particles::new(table, pos, vel, species_of)?,
    };
    // A channel's wall rows: frozen, at their prescribed velocity.
    for (slot, v) in frozen_velocity.into_iter().enumerate() {
        if let Some(v) = v {
            particles.frozen[slot] = true;
            particles.vel[slot] = v;
        }
    }
    let effects = Effects {
        terms,
        modifiers: mods,
    };
    let integrator: Box<dyn Integrator<V>> = match s.integrator {
        IntegratorSpec::VelocityVerlet { .. } | IntegratorSpec::SphVerlet { .. } => {
            Box::new(VelocityVerlet)
        }
        IntegratorSpec::GrootWarren { lambda, .. } => Box::new(GrootWarren::new(lambda)?),
    };
    let guards = sph::clumping_guards::<V>(s, &bx)?;
    let mut scene = Scene::with_bonds(
        particles,
        bx,
        bonds,
        effects,
        integrator,
        SceneSettings {
            dt,
            skin,
            seed: s.seed,
        },
    )?;
    for g in guards {
        scene.add_observer(Box::new(g));
    }
    Ok((scene, probes))
}
