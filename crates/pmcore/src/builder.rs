//! [`SceneBuilder`]: a scene in a few lines, for programs that use the core as a library.
//!
//! The pieces are those of [`Scene::new`] (the box, the particles, the effects, the
//! integrator, the settings), given one by one with defaults for the rest: the HOOMD-blue
//! pattern `md.pair.DPD(nlist, kT=1, default_r_cut=1)` + its params + an integrator. The
//! engines' examples use it: `crates/pm-dpd/examples/dpd_fluid.rs` (a Groot-Warren DPD
//! fluid), `crates/pm-md/examples/lj_liquid.rs`, `crates/pm-sph/examples/taylor_green.rs`,
//! `crates/pm-walls/examples/channel.rs`.

use crate::effect::{ForceTerm, Modifier};
use crate::error::CoreError;
use crate::integrate::{Effects, Integrator, VelocityVerlet};
use crate::lattice;
use crate::observables;
use crate::particles::{Particles, Species};
use crate::random::RandomSource;
use crate::scene::{Scene, SceneSettings, conserves_momentum};
use crate::simbox::SimBox;
use crate::vector::Vector;

/// The neighbour-list skin of a [`SceneBuilder`] unless set (HOOMD-blue's default buffer is
/// 0.4, LAMMPS's 0.3 in LJ units).
pub const DEFAULT_SKIN: f64 = 0.3;

/// A scene assembled piece by piece (see the [module](self)). Defaults: velocity Verlet,
/// skin [`DEFAULT_SKIN`], seed 1, particles at rest.
///
/// ```
/// use pmcore::{DVec2, SceneBuilder, SimBox};
/// use pmcore::fields::BodyForce;
/// let bx = SimBox::periodic(DVec2::splat(8.0)).unwrap();
/// let mut scene = SceneBuilder::new(bx, 0.01)
///     .species("A", 2.0)
///     .random(50, 0)
///     .temperature(1.0)
///     .term(BodyForce::new(DVec2::new(0.0, -1.0), vec![true]))
///     .build()
///     .unwrap();
/// assert_eq!(scene.particles().len(), 50);
/// // A body force does not conserve momentum: 2 N degrees of freedom, at kT = 1 exactly.
/// assert!((scene.observe().temperature - 1.0).abs() < 1e-12);
/// scene.step().unwrap();
/// ```
pub struct SceneBuilder<V: Vector> {
    bx: SimBox<V>,
    species: Vec<Species>,
    placements: Vec<(Placement<V>, u16)>,
    velocities: Velocities<V>,
    effects: Effects<V>,
    integrator: Box<dyn Integrator<V>>,
    settings: SceneSettings,
}

impl<V: Vector> SceneBuilder<V> {
    /// An empty scene in `bx` with time step `dt`.
    pub fn new(bx: SimBox<V>, dt: f64) -> Self {
        Self {
            bx,
            species: Vec::new(),
            placements: Vec::new(),
            velocities: Velocities::Rest,
            effects: Effects {
                terms: Vec::new(),
                modifiers: Vec::new(),
            },
            integrator: Box::new(VelocityVerlet),
            settings: SceneSettings {
                dt,
                skin: DEFAULT_SKIN,
                seed: 1,
            },
        }
    }

    /// Adds a species (index: the number of species added before it).
    pub fn species(mut self, name: impl Into<String>, mass: f64) -> Self {
        self.species.push(Species {
            name: name.into(),
            mass,
        });
        self
    }

    /// Adds particles of species `species` at `positions` (e.g. from [`lattice::fcc`]).
    pub fn positions(mut self, positions: Vec<V>, species: u16) -> Self {
        self.placements.push((Placement::At(positions), species));
        self
    }

    /// Adds frozen particles of species `species` at `positions` (walls: never moved, no
    /// velocity).
    pub fn frozen(mut self, positions: Vec<V>, species: u16) -> Self {
        self.placements
            .push((Placement::Frozen(positions), species));
        self
    }

    /// Adds `n` particles of species `species` uniformly at random in the box
    /// ([`lattice::random_uniform`], keyed by the particles' ids: a second call places
    /// others), drawn from the seed the builder has when it builds.
    pub fn random(mut self, n: usize, species: u16) -> Self {
        self.placements.push((Placement::Random(n), species));
        self
    }

    /// Maxwell-Boltzmann velocities of the mobile particles at `kt`, the kinetic
    /// temperature set exactly to `kt` over the scene's degrees of freedom ([`lattice::maxwell_boltzmann`]).
    pub fn temperature(mut self, kt: f64) -> Self {
        self.velocities = Velocities::Thermal(kt);
        self
    }

    /// Velocities `v(x)` of the mobile particles from their positions (a flow to start from), instead of a
    /// temperature.
    pub fn velocity_field(mut self, v: impl Fn(V) -> V + 'static) -> Self {
        self.velocities = Velocities::Field(Box::new(v));
        self
    }

    /// Adds a force term (a pair potential, a body force, ...), evaluated in order.
    pub fn term(mut self, term: impl ForceTerm<V> + 'static) -> Self {
        self.effects.terms.push(Box::new(term));
        self
    }

    /// Adds a modifier (a thermostat, bounce-back, ...), applied at its stages in order.
    pub fn modifier(mut self, modifier: impl Modifier<V> + 'static) -> Self {
        self.effects.modifiers.push(Box::new(modifier));
        self
    }

    /// The integrator (velocity Verlet unless set).
    pub fn integrator(mut self, integrator: impl Integrator<V> + 'static) -> Self {
        self.integrator = Box::new(integrator);
        self
    }

    /// The neighbour-list skin.
    pub fn skin(mut self, skin: f64) -> Self {
        self.settings.skin = skin;
        self
    }

    /// The seed of every random stream (positions, velocities, noise).
    pub fn seed(mut self, seed: u64) -> Self {
        self.settings.seed = seed;
        self
    }

    /// The scene, with its initial forces computed (step 0).
    pub fn build(self) -> Result<Scene<V>, CoreError> {
        let random = RandomSource::new(self.settings.seed);
        let (mut pos, mut species, mut frozen) = (Vec::new(), Vec::new(), Vec::new());
        for (placement, s) in self.placements {
            let first = pos.len();
            match placement {
                Placement::At(at) => pos.extend(at),
                Placement::Frozen(at) => {
                    frozen.extend(first..first + at.len());
                    pos.extend(at);
                }
                Placement::Random(n) => {
                    let drawn = lattice::random_uniform::<V>(first + n, self.bx.lengths(), &random);
                    pos.extend_from_slice(&drawn[first..]);
                }
            }
            species.resize(pos.len(), s);
        }
        let n = pos.len();
        let mut particles = Particles::new(self.species, pos, vec![V::ZERO; n], species)?;
        for i in frozen {
            particles.frozen[i] = true;
        }
        let mobile: Vec<usize> = (0..n).filter(|&i| !particles.frozen[i]).collect();
        let vel = match self.velocities {
            Velocities::Rest => vec![V::ZERO; mobile.len()],
            Velocities::Thermal(kt) => {
                let masses: Vec<f64> = mobile.iter().map(|&i| particles.mass(i)).collect();
                let conserved = conserves_momentum(&particles, &self.effects);
                let dof = observables::degrees_of_freedom(V::DIM, mobile.len(), conserved);
                lattice::maxwell_boltzmann::<V>(&masses, kt, dof, &random)
            }
            Velocities::Field(v) => mobile.iter().map(|&i| v(particles.pos[i])).collect(),
        };
        for (&i, v) in mobile.iter().zip(vel) {
            particles.vel[i] = v;
        }
        Scene::new(
            particles,
            self.bx,
            self.effects,
            self.integrator,
            self.settings,
        )
    }
}

/// Where [`SceneBuilder`] puts a group of particles.
enum Placement<V: Vector> {
    /// At these positions.
    At(Vec<V>),
    /// At these positions, frozen.
    Frozen(Vec<V>),
    /// This many, uniformly at random in the box.
    Random(usize),
}

/// The start velocities of a [`SceneBuilder`].
enum Velocities<V: Vector> {
    /// At rest.
    Rest,
    /// Maxwell-Boltzmann at this temperature.
    Thermal(f64),
    /// A field of the positions.
    Field(Box<dyn Fn(V) -> V>),
}
