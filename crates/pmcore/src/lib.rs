//! `pmcore`: the particle core shared by every engine of the workspace.
//!
//! It holds the particle state ([`Particles`]), the box ([`SimBox`]), the neighbour search
//! and the one pair loop ([`NeighbourList::for_each_pair`]), the effect traits a scene is
//! built from ([`ForceTerm`], [`Modifier`], [`Observer`]), the integrators, counter-based
//! random streams, observables and the stability guard. Generic over the dimension through
//! [`Vector`] (2D: `glam::DVec2`, 3D: `glam::DVec3`). No I/O and no clock.
//!
//! Units are reduced (mass, length, energy 1; `k_B = 1`); state is f64.

pub mod accum;
pub mod bonded;
pub mod bonds;
pub mod builder;
pub mod effect;
pub mod error;
pub mod fields;
pub mod fragments;
pub mod integrate;
pub mod kernels;
pub mod lanes;
pub mod lattice;
pub mod neighbours;
pub mod networks;
pub mod observables;
pub mod pair;
pub mod particle_virial;
pub mod particles;
pub mod random;
pub mod recorder;
pub mod reduce;
pub mod scene;
pub mod simbox;
mod slab_schedule;
pub mod system;
pub mod vector;
pub mod work;

pub use accum::Accum;
pub use bonded::{BondForces, HookeanBonds};
pub use bonds::{Bond, BondBreak, BondObservables, Bonds};
pub use builder::SceneBuilder;
pub use effect::{
    Clock, EnergyVirial, ForceContext, ForceTerm, Modifier, ModifierContext, Need, Stage, Virial,
};
pub use error::CoreError;
pub use fields::{BodyForce, CosineForce, Deform, StrainField};
pub use glam::{DVec2, DVec3};
pub use integrate::{Effects, GrootWarren, Integrator, VelocityVerlet};
pub use kernels::{Kernel, KernelKind, KernelScale};
pub use lanes::{F64x4, LANES, Real};
pub use neighbours::{BatchFn, Lanes, NeighbourList, PairBatch};
pub use observables::Observables;
pub use pair::{BatchForce, BatchForces, PairKernel, PairTable, PairTerm};
pub use particle_virial::{NoParticleVirial, ParticleVirialTap};
pub use particles::{Particles, Species};
pub use random::{RandomSource, StreamId};
pub use recorder::Recorder;
pub use scene::{Observer, ObserverError, RunError, Scene, SceneSettings};
pub use simbox::SimBox;
pub use system::System;
pub use vector::Vector;
