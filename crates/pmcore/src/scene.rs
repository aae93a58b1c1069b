//! A scene: the system, exactly the effects its scenario names, one integrator, and the
//! observers; plus the run loop with the stability guard at every step boundary.

use crate::bonds::{BondBreak, Bonds};
use crate::effect::{Clock, EnergyVirial, Need};
use crate::error::CoreError;
use crate::integrate::{Effects, Integrator};
use crate::neighbours::NeighbourList;
use crate::observables::{self, Observables};
use crate::particles::Particles;
use crate::random::RandomSource;
use crate::simbox::SimBox;
use crate::system::{Motion, System};
use crate::vector::Vector;

/// Something that samples the scene every `every()` steps (a trajectory writer, a
/// statistics accumulator).
pub trait Observer<V: Vector>: Send {
    /// Sampling interval in steps (0: never).
    fn every(&self) -> u64;
    /// Takes one sample. An error stops the run (for example a full disk).
    fn observe(&mut self, obs: &Observables, particles: &Particles<V>)
    -> Result<(), ObserverError>;
    /// The bonds that broke in the step just taken (or in the initial state), in the order
    /// they broke. Called after every such step, whatever [`Observer::every`] says, before
    /// that step's [`Observer::observe`]. Ignored by default.
    fn bonds_broke(&mut self, _breaks: &[BondBreak]) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// An observer's failure, carried through the core without the core knowing its type.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// Why a run stopped early.
#[derive(Debug)]
pub enum RunError {
    /// The stability guard stopped the run.
    Unstable(CoreError),
    /// An observer failed.
    Observer { step: u64, source: ObserverError },
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Unstable(e) => write!(f, "{e}"),
            RunError::Observer { step, source } => {
                write!(f, "step {step}: an observer failed: {source}")
            }
        }
    }
}

impl std::error::Error for RunError {}

/// Settings of a scene that are not effects.
#[derive(Clone, Copy, Debug)]
pub struct SceneSettings {
    /// Time step.
    pub dt: f64,
    /// Neighbour-list skin (used only when some term has a range).
    pub skin: f64,
    /// Scenario seed of the random streams.
    pub seed: u64,
}

/// The scene.
pub struct Scene<V: Vector> {
    /// State and machinery.
    pub system: System<V>,
    /// Force terms and modifiers.
    pub effects: Effects<V>,
    integrator: Box<dyn Integrator<V>>,
    observers: Vec<Box<dyn Observer<V>>>,
    /// Energy and virial of the force evaluation of step `last_step`.
    last: EnergyVirial,
    last_step: u64,
    /// The clock the force evaluation of the current step saw (its start time).
    evaluated: Clock,
    momentum_conserved: bool,
    /// Breaks already passed to the observers.
    reported_breaks: usize,
}

/// Whether `effects` acting on `particles` conserve the total momentum: no particle is
/// frozen and every term and modifier conserves it.
pub(crate) fn conserves_momentum<V: Vector>(
    particles: &Particles<V>,
    effects: &Effects<V>,
) -> bool {
    particles.mobile_count() == particles.len()
        && effects.terms.iter().all(|t| t.conserves_momentum())
        && effects.modifiers.iter().all(|m| m.conserves_momentum())
}

impl<V: Vector> Scene<V> {
    /// Assembles a scene without bonds and computes the initial forces (step 0).
    pub fn new(
        particles: Particles<V>,
        bx: SimBox<V>,
        effects: Effects<V>,
        integrator: Box<dyn Integrator<V>>,
        settings: SceneSettings,
    ) -> Result<Self, CoreError> {
        Self::with_bonds(
            particles,
            bx,
            Bonds::default(),
            effects,
            integrator,
            settings,
        )
    }

    /// Assembles a scene whose particles are joined by `bonds` and computes the initial
    /// forces (step 0; bonds overstretched from the start break there).
    pub fn with_bonds(
        particles: Particles<V>,
        bx: SimBox<V>,
        bonds: Bonds,
        effects: Effects<V>,
        integrator: Box<dyn Integrator<V>>,
        settings: SceneSettings,
    ) -> Result<Self, CoreError> {
        if bonds.initial_count() > 0 && bonds.particle_count() != particles.len() {
            return Err(CoreError::LengthMismatch {
                field: "bond topology (particles)",
                expected: particles.len(),
                got: bonds.particle_count(),
            });
        }
        if !(settings.dt.is_finite() && settings.dt > 0.0) {
            return Err(CoreError::BadTimeStep { dt: settings.dt });
        }
        let ranges = effects.terms.iter().filter_map(|t| t.range());
        let range = ranges
            .chain(effects.modifiers.iter().filter_map(|m| m.range()))
            .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
        let neighbours = range
            .map(|rc| NeighbourList::new(&bx, rc, settings.skin))
            .transpose()?;
        let momentum_conserved = conserves_momentum(&particles, &effects);
        let dof =
            observables::degrees_of_freedom(V::DIM, particles.mobile_count(), momentum_conserved);
        let mut system = System {
            particles,
            bx,
            neighbours,
            bonds,
            random: RandomSource::new(settings.seed),
            clock: Clock {
                step: 0,
                time: 0.0,
                dt: settings.dt,
            },
            dof,
        };
        let mut effects = effects;
        let last = system.compute_forces(&mut effects.terms, Need::Observables);
        let evaluated = system.clock;
        Ok(Self {
            system,
            effects,
            integrator,
            observers: Vec::new(),
            last,
            last_step: 0,
            evaluated,
            momentum_conserved,
            reported_breaks: 0,
        })
    }

    /// Adds an observer; it is sampled at step 0 and then every `every()` steps.
    pub fn add_observer(&mut self, o: Box<dyn Observer<V>>) {
        self.observers.push(o);
    }

    /// The integrator's name.
    pub fn integrator_name(&self) -> &str {
        self.integrator.name()
    }

    /// Whether the dynamics conserves total momentum (see [`observables::degrees_of_freedom`]).
    pub fn momentum_conserved(&self) -> bool {
        self.momentum_conserved
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.system.clock.step
    }

    /// Simulated time so far.
    pub fn time(&self) -> f64 {
        self.system.clock.time
    }

    /// The particles.
    pub fn particles(&self) -> &Particles<V> {
        &self.system.particles
    }

    /// The standard observables of the current state, whenever it is called.
    ///
    /// A step an observer samples evaluates its forces with their energy and virial
    /// ([`Need::Observables`]); the other steps skip them. After such a step the energy and
    /// virial are evaluated here, by the same force terms on a copy of the system (the
    /// positions, neighbour list, bonds and random source of the step, at the clock its
    /// force evaluation saw, so a counter-based noise draws the same numbers), and kept for
    /// further calls at this step. The copy's forces are dropped and the state is not
    /// touched (no sort, no bond break, no force changes): a run with extra `observe()`
    /// calls is bitwise the run without them (`crates/pm-dpd/tests/observe.rs`). The terms'
    /// per-particle buffers (SPH densities) are recomputed by the next step's evaluation.
    /// An energy or virial of the positions alone is then bitwise what a sampled step
    /// reports; a virial of a velocity-dependent force would see the velocities at the end
    /// of the step rather than those of the step's evaluation (the engines' virials are
    /// conservative: DPD's pressure uses the conservative virial).
    pub fn observe(&mut self) -> Observables {
        if self.last_step != self.system.clock.step {
            self.last = self.energy_virial_now();
            self.last_step = self.system.clock.step;
        }
        let p = &self.system.particles;
        let kinetic = observables::kinetic_energy(p);
        let m = observables::momentum(p).to_array3();
        Observables {
            step: self.system.clock.step,
            time: self.system.clock.time,
            kinetic,
            potential: self.last.energy,
            reservoir: self
                .effects
                .modifiers
                .iter()
                .map(|m| m.reservoir_energy())
                .sum(),
            temperature: observables::temperature(kinetic, self.system.dof),
            pressure: observables::pressure(
                kinetic,
                &self.last.virial,
                V::DIM,
                self.system.bx.volume(),
            ),
            pressure_tensor: observables::pressure_tensor(
                observables::kinetic_tensor(p),
                self.last.virial,
                self.system.bx.volume(),
            ),
            dim: V::DIM,
            momentum: m,
            bonds: (self.system.bonds.initial_count() > 0).then(|| self.system.bonds.observables()),
        }
    }

    /// The energy and virial of the current state, evaluated on a copy of the system (see
    /// [`Scene::observe`]).
    fn energy_virial_now(&mut self) -> EnergyVirial {
        let s = &self.system;
        let mut copy = System {
            particles: s.particles.clone(),
            bx: s.bx,
            neighbours: s.neighbours.clone(),
            bonds: s.bonds.clone(),
            random: s.random,
            clock: self.evaluated,
            dof: s.dof,
        };
        copy.compute_forces(&mut self.effects.terms, Need::Observables)
    }

    fn due(&self, step: u64) -> bool {
        self.observers
            .iter()
            .any(|o| o.every() > 0 && step.is_multiple_of(o.every()))
    }

    fn notify(&mut self) -> Result<(), RunError> {
        let step = self.system.clock.step;
        let breaks = &self.system.bonds.breaks()[self.reported_breaks..];
        if !breaks.is_empty() {
            for o in self.observers.iter_mut() {
                o.bonds_broke(breaks)
                    .map_err(|source| RunError::Observer { step, source })?;
            }
            self.reported_breaks += breaks.len();
        }
        if !self.due(step) {
            return Ok(());
        }
        let obs = self.observe();
        for o in self
            .observers
            .iter_mut()
            .filter(|o| o.every() > 0 && step.is_multiple_of(o.every()))
        {
            o.observe(&obs, &self.system.particles)
                .map_err(|source| RunError::Observer { step, source })?;
        }
        Ok(())
    }

    /// Samples the observers due at the current step (call once before the first step).
    pub fn observe_now(&mut self) -> Result<(), RunError> {
        self.notify()
    }

    /// Takes one step, then checks it: a non-finite position, velocity or force, or a
    /// displacement beyond the neighbour skin, stops the run with the step, the particle id,
    /// the quantity and a suggestion.
    pub fn step(&mut self) -> Result<(), RunError> {
        let next = self.system.clock.step + 1;
        let need = if self.due(next) {
            Need::Observables
        } else {
            Need::Forces
        };
        self.system.clock.step = next;
        self.evaluated = self.system.clock;
        let outcome = self
            .integrator
            .step(&mut self.system, &mut self.effects, need);
        self.system.clock.time += self.system.clock.dt;
        self.guard(outcome.motion).map_err(RunError::Unstable)?;
        if need == Need::Observables {
            self.last = outcome.energy_virial;
            self.last_step = next;
        }
        self.notify()
    }

    fn guard(&self, motion: Motion) -> Result<(), CoreError> {
        let sys = &self.system;
        let step = sys.clock.step;
        let dt = sys.clock.dt;
        let id = |slot: usize| sys.particles.id[slot];
        if let Some(slot) = motion.non_finite {
            return Err(CoreError::NonFinite {
                step,
                id: id(slot),
                quantity: "position",
                value: format!("{:?}", sys.particles.pos[slot]),
                suggestion: format!(
                    "the forces diverged; reduce dt (now {dt}) or check for overlapping particles at the start"
                ),
            });
        }
        if let Some((slot, quantity)) = sys.first_non_finite_velocity_or_force() {
            let value = if quantity == "velocity" {
                sys.particles.vel[slot]
            } else {
                sys.particles.force[slot]
            };
            return Err(CoreError::NonFinite {
                step,
                id: id(slot),
                quantity,
                value: format!("{value:?}"),
                suggestion: format!("reduce dt (now {dt}) or soften the potential"),
            });
        }
        if let Some(list) = &sys.neighbours
            && motion.max_displacement > list.skin()
        {
            return Err(CoreError::MovedTooFar {
                step,
                id: id(motion.argmax),
                distance: motion.max_displacement,
                skin: list.skin(),
                dt,
                suggested_dt: dt * list.skin() / motion.max_displacement,
            });
        }
        Ok(())
    }
}
