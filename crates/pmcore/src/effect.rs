//! The effects a scene is made of: force terms and modifiers. A scene holds exactly the
//! effects its scenario names, as trait objects (one dynamic call per effect per step, never
//! per pair); each effect's inner loops are generic and monomorphised.

use crate::accum::Accum;
use crate::bonds::Bonds;
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::random::RandomSource;
use crate::simbox::SimBox;
use crate::vector::Vector;
use thiserror::Error;

/// Step-level context shared by every effect.
#[derive(Clone, Copy, Debug)]
pub struct Clock {
    /// Index of the step being taken (the first step is 1; 0 is the initial state).
    pub step: u64,
    /// Simulated time at the start of the step.
    pub time: f64,
    /// Time step.
    pub dt: f64,
}

/// What a force evaluation must also return besides forces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// Forces only (most steps).
    Forces,
    /// Forces, potential energy and virial (steps where an observer samples).
    Observables,
}

/// The pair virial tensor `W_ab = sum_{i<j} r_ij,a f_ij,b` (Irving-Kirkwood, the pair part
/// of the pressure tensor `P_ab V = sum_i m_i v_i,a v_i,b + W_ab`), stored symmetrised as
/// `[xx, yy, zz, xy, xz, yz]`; in 2D the z entries are 0. Its trace is the scalar virial
/// `W = sum_{i<j} r_ij . f_ij` of physics.md eq. 12.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Virial(pub [f64; 6]);

impl Virial {
    /// The virial of one pair at separation `d = r_i - r_j` with force `f` on i.
    #[inline]
    pub fn of_pair<V: Vector>(d: V, f: V) -> Self {
        let [dx, dy, dz] = d.to_array3();
        let [fx, fy, fz] = f.to_array3();
        Self([
            dx * fx,
            dy * fy,
            dz * fz,
            0.5 * (dx * fy + dy * fx),
            0.5 * (dx * fz + dz * fx),
            0.5 * (dy * fz + dz * fy),
        ])
    }

    /// `W_xx + W_yy + W_zz`.
    pub fn trace(&self) -> f64 {
        self.0[0] + self.0[1] + self.0[2]
    }
}

impl Accum for Virial {
    const ZERO: Self = Self([0.0; 6]);
    #[inline]
    fn add(&mut self, other: Self) {
        self.0.add(other.0);
    }
    #[inline]
    fn masked(self, keep: f64) -> Self {
        Self(self.0.masked(keep))
    }
}

/// Potential energy and virial tensor of one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyVirial {
    /// Potential energy.
    pub energy: f64,
    /// Pair virial tensor (physics.md eq. 12 uses its trace, `W / (D V)`).
    pub virial: Virial,
}

impl EnergyVirial {
    /// Component-wise sum.
    pub fn plus(self, o: Self) -> Self {
        let mut virial = self.virial;
        virial.add(o.virial);
        Self {
            energy: self.energy + o.energy,
            virial,
        }
    }
}

/// A force term that cannot split its virial over the particles (a bonded or many-body
/// term not written for it, a one-body field with a virial of its own).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error(
    "the force term `{term}` does not report its virial per particle, so region pressures (Laplace tension) cannot include it"
)]
pub struct NoParticleVirial {
    /// The term's name ([`ForceTerm::name`]).
    pub term: String,
}

/// Read access to the system during a force evaluation.
pub struct ForceContext<'a, V: Vector> {
    /// Particle state (its `force` array is empty during the evaluation: forces go to the
    /// separate `force` slice).
    pub particles: &'a Particles<V>,
    /// The box.
    pub bx: &'a SimBox<V>,
    /// The neighbour list, built if any term has a range.
    pub neighbours: Option<&'a NeighbourList<V>>,
    /// The bond topology (empty in a scene without bonds), its slots resolved and its
    /// overstretched bonds already broken for the positions of this evaluation.
    pub bonds: &'a Bonds,
    /// Step clock.
    pub clock: Clock,
    /// Random source.
    pub random: &'a RandomSource,
}

/// A contribution to the forces: a pair potential, a body force, a bonded term.
pub trait ForceTerm<V: Vector>: Send {
    /// Short name for logs and summaries.
    fn name(&self) -> &str;
    /// Interaction range, if the term acts on pairs through the neighbour list.
    fn range(&self) -> Option<f64> {
        None
    }
    /// A per-particle pass that must see every particle before any force is computed (SPH or
    /// many-body DPD densities). Runs for all terms before any [`ForceTerm::add_forces`].
    fn prepare(&mut self, _ctx: &ForceContext<'_, V>) {}
    /// Adds this term's forces to `force`; returns energy and virial when `need` asks.
    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial;
    /// Whether the term conserves total momentum (pair forces do; a body force does not).
    fn conserves_momentum(&self) -> bool {
        true
    }
    /// Adds each particle's share of this term's pair virial to `out` (by slot):
    /// `w_i = (1/2) sum_j r_ij . f_ij`, the trace of `(1/2) sum_j r_ij (x) f_ij`, so that
    /// `sum_i w_i` is the trace of the [`Virial`] the term returns (the pair part of the
    /// pressure, physics.md eq. 12; Irving-Kirkwood's per-particle split). The force is the
    /// part that enters that virial, the reversible one: DPD's conservative force, SPH's
    /// pressure term without the viscosity. Called at a step boundary, after the force
    /// evaluation at the same positions (the term's [`ForceTerm::prepare`] state is that of
    /// the current slots); it changes no state and draws no random number. A term that
    /// cannot say returns [`NoParticleVirial`] naming itself (the default).
    fn add_particle_virials(
        &self,
        _ctx: &ForceContext<'_, V>,
        _out: &mut [f64],
    ) -> Result<(), NoParticleVirial> {
        Err(NoParticleVirial {
            term: self.name().to_owned(),
        })
    }
}

/// Where in a step a modifier acts (LAMMPS's `setmask`, as data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Before the first half kick (Nose-Hoover chain half step).
    PreStep,
    /// Between the two half drifts (the Langevin "O" step of BAOAB).
    MidDrift,
    /// After the second half kick (Andersen, Berendsen, Nose-Hoover second half step).
    EndStep,
}

/// Mutable access to the system for a modifier.
pub struct ModifierContext<'a, V: Vector> {
    /// Particle state.
    pub particles: &'a mut Particles<V>,
    /// The box.
    pub bx: &'a SimBox<V>,
    /// Step clock.
    pub clock: Clock,
    /// Random source.
    pub random: &'a RandomSource,
    /// Degrees of freedom of the kinetic temperature.
    pub dof: f64,
    /// The neighbour list (fresh for the current positions), present when some term or
    /// modifier has a range.
    pub neighbours: Option<&'a NeighbourList<V>>,
}

/// A change to velocities or positions outside the force law: thermostats, Brownian noise,
/// bounce-back.
pub trait Modifier<V: Vector>: Send {
    /// Short name for logs and summaries.
    fn name(&self) -> &str;
    /// The stages at which [`Modifier::apply`] is called.
    fn stages(&self) -> &'static [Stage];
    /// Interaction range, if the modifier acts on pairs through the neighbour list.
    fn range(&self) -> Option<f64> {
        None
    }
    /// Acts on the system at `stage`.
    fn apply(&mut self, stage: Stage, ctx: &mut ModifierContext<'_, V>);
    /// Whether the modifier conserves total momentum.
    fn conserves_momentum(&self) -> bool;
    /// Extra energy the modifier holds (a Nose-Hoover chain's), for conserved-quantity checks.
    fn reservoir_energy(&self) -> f64 {
        0.0
    }
}
