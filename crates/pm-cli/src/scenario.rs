//! The scenario schema: what a `.ron` file may say. Every struct denies unknown fields.
//!
//! Units are reduced (mass, length, energy 1; `k_B = 1`, so temperatures are `kT`).

use serde::Deserialize;

/// A whole scenario file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for default output paths.
    pub name: String,
    /// What the scenario is for.
    #[serde(default)]
    pub description: String,
    /// Spatial dimension: 2 or 3.
    pub dimension: u8,
    /// Seed of every random stream.
    pub seed: u64,
    /// Particle kinds.
    pub species: Vec<SpeciesSpec>,
    /// Box and initial positions.
    pub system: SystemSpec,
    /// Initial velocities.
    pub velocities: VelocitySpec,
    /// Force terms (empty: free particles, no neighbour list).
    #[serde(default)]
    pub interactions: Vec<InteractionSpec>,
    /// Thermostats and other modifiers, applied in this order at their stages.
    #[serde(default)]
    pub modifiers: Vec<ModifierSpec>,
    /// Solid walls carved out of the initial fill (optional; none: no walls, no bounce-back).
    #[serde(default)]
    pub walls: Option<WallsSpec>,
    /// Time stepping.
    pub integrator: IntegratorSpec,
    /// Run length and sampling.
    pub run: RunSpec,
    /// Measurements taken at every sample besides the standard observables.
    #[serde(default)]
    pub analysis: Vec<AnalysisSpec>,
}

/// A measurement taken at every sample, reported in the summary and the MCAP file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AnalysisSpec {
    /// The largest droplet (`pm_analysis::droplet`): size, radius of gyration, radius,
    /// asphericity, liquid and vapour density.
    Droplet {
        /// Link distance: particles closer than this are neighbours (use the interaction
        /// range).
        link: f64,
        /// Local number density above which a particle is liquid (default: the mean density).
        #[serde(default)]
        threshold: Option<f64>,
        /// Species analysed (default: every species).
        #[serde(default)]
        species: Vec<String>,
        /// Also the pressures inside and outside the drop from the virial per particle and
        /// the surface tension from the Laplace law (`crate::laplace`).
        #[serde(default)]
        laplace: bool,
    },
    /// The liquid in the pore space of a scene with walls (`pm_walls::OccupancyGrid`, a grid
    /// occupancy of the xy plane): `saturation`, `drop_particles`, `left_behind`,
    /// `left_behind_per_length`, `advancing_angle`, `receding_angle` (degrees).
    PoreLiquid {
        /// Number density from which a bin is liquid (about half the liquid's density).
        threshold: f64,
        /// Bin edge (default 1; rounded to a whole number of bins per box length).
        #[serde(default = "one")]
        cell: f64,
        /// Species counted (default: every mobile species).
        #[serde(default)]
        species: Vec<String>,
    },
    /// The flow of a `Channel` system against the series solution of Morris, Fox and Zhu
    /// (1997) for its body force and wall velocity (`crate::analysis` module `channel`):
    /// `channel_flow_max_error` and `channel_flow_rms_error` over the fluid particles, as
    /// fractions of the steady profile's peak.
    ChannelFlow,
    /// A planar liquid slab across axis `normal` of a periodic box, two flat interfaces
    /// (`crate::analysis` `slab`): `slab_tension` `(L_n / 2) (P_nn - P_tt)` from the global
    /// pressure tensor, the equimolar `slab_thickness`, `slab_liquid_density` (core, within a
    /// quarter thickness of the centre) and `slab_vapour_density` (beyond `margin` from the
    /// interfaces), and for SPH scenes `slab_liquid_pressure_eos` (the equation of state at
    /// the core particles' summed densities).
    Slab {
        /// The axis across the slab (0, 1 or 2; default 1, y).
        #[serde(default = "axis_y")]
        normal: usize,
        /// The vapour region starts this far beyond the interfaces (use the interaction range).
        margin: f64,
        /// Species analysed (default: every species).
        #[serde(default)]
        species: Vec<String>,
    },
}

impl AnalysisSpec {
    /// The variant's name, as written in a scenario.
    pub fn kind(&self) -> &'static str {
        match self {
            AnalysisSpec::Droplet { .. } => "Droplet",
            AnalysisSpec::PoreLiquid { .. } => "PoreLiquid",
            AnalysisSpec::ChannelFlow => "ChannelFlow",
            AnalysisSpec::Slab { .. } => "Slab",
        }
    }
}

/// One particle kind.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesSpec {
    /// Name referred to elsewhere in the file.
    pub name: String,
    /// Mass.
    #[serde(default = "one")]
    pub mass: f64,
}

fn one() -> f64 {
    1.0
}

fn all_periodic() -> [bool; 3] {
    [true; 3]
}

fn unit_stretch() -> f64 {
    1.0
}

/// Lattice kinds.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum LatticeKind {
    /// Face-centred cubic (4 per cell; 2 per cell in 2D).
    Fcc,
    /// Simple cubic (square in 2D).
    SimpleCubic,
}

/// Box and initial positions.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SystemSpec {
    /// A lattice filling a box of `cells` unit cells at number density `density`.
    Lattice {
        kind: LatticeKind,
        density: f64,
        cells: Vec<usize>,
        species: String,
        #[serde(default = "all_periodic")]
        periodic: [bool; 3],
    },
    /// A drop to relax: the sites of an fcc lattice (square-centred in 2D) of number density
    /// `density` that lie within `radius` of the centre of a box of edge lengths `lengths`.
    /// `stretch` (default 1) deforms it at constant volume into an ellipse (ellipsoid of
    /// revolution): axis x scaled by `stretch`, the others by `stretch^(-1/(D-1))` (the
    /// deformed drop of fig. 9).
    Ball {
        density: f64,
        radius: f64,
        lengths: Vec<f64>,
        species: String,
        #[serde(default = "all_periodic")]
        periodic: [bool; 3],
        #[serde(default = "unit_stretch")]
        stretch: f64,
        /// With `cut: true` the ellipse is cut out of the unstrained lattice instead (the
        /// same shape with its sites unstretched: a start without elastic strain in the
        /// particle arrangement; default false).
        #[serde(default)]
        cut: bool,
    },
    /// A block of lattice sites to relax into a drop (fig. 10): `cells` unit cells of a
    /// lattice of `kind` at number density `density`, centred in a box of edge lengths
    /// `lengths`, each site moved by up to `jitter` lattice spacings per axis (uniform, from
    /// the seed; default 0).
    Block {
        kind: LatticeKind,
        density: f64,
        cells: Vec<usize>,
        lengths: Vec<f64>,
        species: String,
        #[serde(default)]
        jitter: f64,
        #[serde(default = "all_periodic")]
        periodic: [bool; 3],
    },
    /// `count` particles placed uniformly at random in a box of edge lengths `lengths`.
    Random {
        count: usize,
        lengths: Vec<f64>,
        species: String,
        #[serde(default = "all_periodic")]
        periodic: [bool; 3],
    },
    /// A triangular sheet of `columns x rows` nodes at spacing `spacing` (the bonds' rest
    /// length) in the xy plane, each bonded to its nearest neighbours (six inside), in an
    /// open (non-periodic) box leaving `margin` free around the sheet on every side. Needs
    /// `HookeanBonds` among the interactions.
    Membrane {
        columns: usize,
        rows: usize,
        #[serde(default = "one")]
        spacing: f64,
        species: String,
        margin: f64,
    },
    /// A channel across axis 1 (y): a square (cubic) lattice of `cells` points of spacing
    /// `spacing` of the fluid `species`, between two walls of `wall_rows` lattice rows each of
    /// frozen particles (`walls`: bottom, then top), periodic along the other axes. The wall
    /// surfaces lie halfway between the last wall row and the first fluid row, at
    /// `y = wall_rows spacing` and `y = (wall_rows + cells[1]) spacing`; the box spans
    /// `cells[1] + 2 wall_rows` rows across.
    Channel {
        spacing: f64,
        cells: Vec<usize>,
        species: String,
        wall_rows: usize,
        walls: (WallLayerSpec, WallLayerSpec),
    },
}

/// One wall of a [`SystemSpec::Channel`]: its (frozen) species and prescribed velocity.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallLayerSpec {
    /// The wall's species (frozen; used by no fluid particle).
    pub species: String,
    /// The wall velocity (a Couette plate moves along the wall; default at rest).
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
}

/// Initial velocities.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum VelocitySpec {
    /// All at rest.
    Zero,
    /// Maxwell-Boltzmann at `kt`, zero total momentum, kinetic temperature exactly `kt`.
    MaxwellBoltzmann { kt: f64 },
    /// The 2D Taylor-Green vortex of a periodic box `L_x x L_y`:
    /// `u = U sin(2 pi x/L_x) cos(2 pi y/L_y)`, `v = -U cos(2 pi x/L_x) sin(2 pi y/L_y)`.
    TaylorGreen { amplitude: f64 },
}

/// How a pair potential ends at its cutoff.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum TruncationSpec {
    /// Cut only (energy jumps at the cutoff).
    Truncated,
    /// Cut and shifted to zero at the cutoff.
    Shifted,
}

/// Lennard-Jones parameters of one species pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LjPairSpec {
    /// The two species.
    pub species: (String, String),
    /// Well depth.
    pub epsilon: f64,
    /// Length scale.
    pub sigma: f64,
    /// Cutoff.
    pub cutoff: f64,
}

/// Morse parameters of one species pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorsePairSpec {
    /// The two species.
    pub species: (String, String),
    /// Well depth `D0`.
    pub d0: f64,
    /// Stiffness `alpha` (inverse length).
    pub alpha: f64,
    /// Position of the minimum `r0`.
    pub r0: f64,
    /// Cutoff.
    pub cutoff: f64,
}

/// Soft-repulsion parameters of one species pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftPairSpec {
    /// The two species.
    pub species: (String, String),
    /// Strength A.
    pub a: f64,
    /// Cutoff.
    pub cutoff: f64,
}

/// One species pair of `SphPairwise`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairwiseSpec {
    /// The two species.
    pub species: (String, String),
    /// Strength `s_ij` (`> 0`: cohesive).
    pub strength: f64,
    /// Interaction range `h`.
    pub cutoff: f64,
}

/// Force terms.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InteractionSpec {
    /// Lennard-Jones; every species pair must be listed.
    LennardJones {
        truncation: TruncationSpec,
        pairs: Vec<LjPairSpec>,
    },
    /// Soft cosine repulsion `A [1 + cos(pi r / rc)]`.
    SoftCosine { pairs: Vec<SoftPairSpec> },
    /// Morse `D0 [e^{-2 alpha (r - r0)} - 2 e^{-alpha (r - r0)}]` (LAMMPS `pair_style
    /// morse`); every species pair must be listed.
    Morse {
        truncation: TruncationSpec,
        pairs: Vec<MorsePairSpec>,
    },
    /// Kernel-energy repulsion plus attraction `E = S_r W(r, r0_r) - S_a W(r, r0_a)`
    /// (energies in the scene's units; the review's figures give them in units of kT).
    KernelAttraction {
        kernel: KernelKindSpec,
        /// How `W(r, r0)` is scaled: `Normalised` (default) or `UnitPeak`
        /// (`pmcore::kernels`, "Convention").
        #[serde(default)]
        scale: KernelScaleSpec,
        pairs: Vec<AttractionPairSpec>,
    },
    /// Linear repulsion plus attraction `[S_r (1 - r/r0_r)_+ - S_a (1 - r/r0_a)_+] e_ij`.
    LinearAttraction { pairs: Vec<AttractionPairSpec> },
    /// Many-body DPD (Warren 2003): `[a (1 - r/cutoff)_+ + b (rho_i + rho_j)
    /// (1 - r/density_cutoff)_+] e_ij` with local densities over `density_cutoff`; acts on
    /// every pair whatever the species. Add `Dpd` with `a: 0` for the thermostat.
    ManyBodyDpd {
        a: f64,
        b: f64,
        cutoff: f64,
        density_cutoff: f64,
    },
    /// Hookean bonds `k/2 (l - l0)^2` on the bonds of the system (a `Membrane`); a bond
    /// whose strain `|l - l0| / l0` exceeds `breaking_strain` breaks for good (leave it out
    /// for unbreakable bonds).
    HookeanBonds {
        k: f64,
        #[serde(default)]
        breaking_strain: Option<f64>,
    },
    /// DPD dissipative and random forces between bonded particles only, within `cutoff`
    /// (`-gamma w^2 (e . v_ij)` and `sigma w theta / sqrt(dt)`, `w = 1 - r/cutoff`,
    /// `sigma^2 = 2 gamma kt`); no conservative part, no neighbour list.
    BondedDpd { kt: f64, gamma: f64, cutoff: f64 },
    /// A straining field that holds a drop deformed until time `until`, then lets it go
    /// (fig. 9's equilibrated deformed start): per unit mass `k_a (L_a / 2 pi) sin(2 pi
    /// (x_a - c_a) / L_a)` about the box centre, `k_x = strength`, the other axes
    /// `-strength / (D - 1)` (pmcore::fields::strain).
    StrainField { strength: f64, until: f64 },
    /// A uniform body force `m g` on the particles of the listed species (gravity; the
    /// driving pressure gradient of a channel flow).
    Gravity {
        acceleration: Vec<f64>,
        species: Vec<String>,
    },
    /// Smoothed particle hydrodynamics (pm-sph): density by summation with `kernel` of
    /// support `support`, in `density` form, the symmetric pressure term and the Morris
    /// viscosity; one entry of `fluids` per species (wall species too: their density and
    /// pressure enter the sums). In a `Channel` system the two walls get the no-slip velocity
    /// treatment of Morris et al. (1997), with the extrapolation factor capped at
    /// `wall_beta_max` (default 4). With `clumping`, the run stops with the step and the
    /// pair named once two particles come closer than a fraction of the spacing (the
    /// tensile instability; pm-sph `ClumpingGuard`).
    Sph {
        kernel: KernelKindSpec,
        support: f64,
        #[serde(default = "mass_form")]
        density: DensityFormSpec,
        fluids: Vec<SphFluidSpec>,
        #[serde(default)]
        wall_beta_max: Option<f64>,
        #[serde(default)]
        clumping: Option<ClumpingSpec>,
    },
    /// The attractive part `-a rho^2` of a van der Waals pressure on its own kernel of
    /// support `support` (Nugent and Posch 2000: twice the repulsion's range), as the pair
    /// potential `-2 a m_i m_j W(r)` (`density: Number`: `-a (m_i^2 + m_j^2) W(r)`); pair it
    /// with an `Sph` term whose fluids use `VanDerWaals` with `a: 0`.
    SphVdwAttraction {
        a: f64,
        kernel: KernelKindSpec,
        support: f64,
        #[serde(default = "mass_form")]
        density: DensityFormSpec,
    },
    /// Phase-field SPH (pm-sph `PhaseField`, seed eqs. 26-29): forces exactly minus the
    /// gradient of the free energy `sum_i m_i [A(rho_i) + (k/2) |grad rho_i|^2 / rho_i]`,
    /// `A` the free energy per unit mass of each fluid's equation of state, `k` =
    /// `gradient_strength`, mass density by summation with `kernel` of support `support`; the
    /// fluids' `viscosity` (Morris) is the damping that lets a drop relax. One entry of
    /// `fluids` per species. Its potential energy is the free energy.
    SphPhaseField {
        kernel: KernelKindSpec,
        support: f64,
        gradient_strength: f64,
        fluids: Vec<SphFluidSpec>,
    },
    /// Pairwise forces added to SPH (Tartakovsky and Meakin 2005, the second two-phase
    /// route): `F_ij = strength cos(3 pi r / (2 cutoff)) e_ij` for `r < cutoff`, repulsive
    /// below `cutoff / 3` and attractive beyond for `strength > 0`; every species pair listed.
    SphPairwise { pairs: Vec<PairwiseSpec> },
    /// Standard DPD: conservative `a (1 - r/rc)`, dissipative and random forces at `kt`
    /// (`sigma^2 = 2 gamma kt`; a `sigma` that contradicts it is refused).
    Dpd {
        kt: f64,
        #[serde(default)]
        sigma: Option<f64>,
        pairs: Vec<DpdPairSpec>,
    },
}

/// The smoothing kernels of `pmcore::kernels` (each given by its support radius).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum KernelKindSpec {
    /// Cubic B-spline (the review's choice), `h = r0 / 2`.
    CubicBSpline,
    /// Lucy.
    Lucy,
    /// Wendland C2.
    WendlandC2,
    /// Quintic spline, `h = r0 / 3`.
    Quintic,
}

/// The scale of a kernel energy's `W(r, r0)` (`pmcore::KernelScale`).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum KernelScaleSpec {
    /// The normalised kernel (integral 1 in the scene's dimension).
    #[default]
    Normalised,
    /// The same bell scaled to `W(0, r0) = 1`.
    UnitPeak,
}

/// Which density the SPH sums use.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum DensityFormSpec {
    /// Mass density `rho_i = sum_j m_j W_ij` (seed eqs. 13, 23).
    Mass,
    /// Number density `n_i = sum_j W_ij` (seed eqs. 16, 24).
    Number,
}

fn mass_form() -> DensityFormSpec {
    DensityFormSpec::Mass
}

fn seven() -> f64 {
    7.0
}

/// The clumping check of an SPH fluid: every `every` steps (default 10), a pair closer than
/// `fraction` (in (0, 1)) of the particle spacing `spacing` (that of the densest phase)
/// stops the run.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpingSpec {
    /// The particle spacing of the densest phase.
    pub spacing: f64,
    /// The fraction of it below which a pair counts as a clump.
    pub fraction: f64,
    /// Steps between checks.
    #[serde(default = "ten")]
    pub every: u64,
}

fn ten() -> u64 {
    10
}

/// The SPH fluid of one species.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphFluidSpec {
    /// The species.
    pub species: String,
    /// Its equation of state.
    pub eos: EosSpec,
    /// Dynamic viscosity `mu` (kinematic `nu = mu / rho0`).
    pub viscosity: f64,
}

/// Equations of state (pm-sph), each with the reference density `density` the fluid is set
/// up at.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum EosSpec {
    /// Isothermal ideal gas `P = c^2 rho`.
    IdealGas { density: f64, sound_speed: f64 },
    /// Tait `P = rho0 c0^2 / gamma [(rho/rho0)^gamma - 1] + background`; give `sound_speed`,
    /// or `max_speed` (the largest flow speed) to have `c0 = 10 max_speed` (Mach 0.1).
    Tait {
        density: f64,
        #[serde(default)]
        sound_speed: Option<f64>,
        #[serde(default)]
        max_speed: Option<f64>,
        #[serde(default = "seven")]
        gamma: f64,
        #[serde(default)]
        background: f64,
    },
    /// Van der Waals `P = rho kT / (1 - b rho) - a rho^2`.
    VanDerWaals {
        density: f64,
        a: f64,
        b: f64,
        kt: f64,
    },
}

impl EosSpec {
    /// The reference density the fluid is set up at.
    pub fn reference_density(&self) -> f64 {
        match *self {
            EosSpec::IdealGas { density, .. }
            | EosSpec::Tait { density, .. }
            | EosSpec::VanDerWaals { density, .. } => density,
        }
    }
}

/// Repulsion plus attraction of one species pair: strengths and ranges.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttractionPairSpec {
    /// The two species.
    pub species: (String, String),
    /// Repulsion strength.
    pub s_r: f64,
    /// Repulsion range (kernel support).
    pub r0_r: f64,
    /// Attraction strength.
    pub s_a: f64,
    /// Attraction range (kernel support).
    pub r0_a: f64,
}

/// DPD parameters of one species pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DpdPairSpec {
    /// The two species.
    pub species: (String, String),
    /// Conservative strength.
    pub a: f64,
    /// Friction.
    pub gamma: f64,
    /// Cutoff.
    pub cutoff: f64,
}

/// Solvent velocity for Brownian dynamics.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FluidVelocitySpec {
    /// Quiescent or uniformly moving.
    Uniform(Vec<f64>),
    /// `v[flow_axis] = rate * r[gradient_axis]`.
    Shear {
        rate: f64,
        flow_axis: usize,
        gradient_axis: usize,
    },
}

/// Thermostats and other modifiers.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ModifierSpec {
    /// Andersen thermostat with collision frequency `nu`.
    Andersen { kt: f64, nu: f64 },
    /// Berendsen velocity rescaling with time constant `tau`.
    Berendsen { kt: f64, tau: f64 },
    /// Nose-Hoover chain of `chain` thermostats with time constant `tau`.
    NoseHoover {
        kt: f64,
        tau: f64,
        #[serde(default = "three")]
        chain: usize,
    },
    /// Lowe-Andersen pair thermostat: pairs closer than `cutoff` thermalised with
    /// probability `rate * dt` per step (use with conservative forces, e.g. `Dpd` with
    /// `gamma: 0`).
    LoweAndersen { kt: f64, rate: f64, cutoff: f64 },
    /// A one-shot constant-volume stretch of a drop at time `at`: the mobile particles within
    /// `within` of the drop's centre move by `diag(s, s^(-1/(D-1)), ...)` about it (velocities
    /// kept); an equilibrated drop deformed for its shape relaxation (fig. 9).
    Deform { at: f64, stretch: f64, within: f64 },
    /// Brownian dynamics: drag `gamma` toward the solvent velocity, with thermal noise.
    Brownian {
        kt: f64,
        gamma: f64,
        #[serde(default)]
        fluid_velocity: Option<FluidVelocitySpec>,
    },
}

fn three() -> usize {
    3
}

fn default_skin() -> f64 {
    0.3
}

/// Time stepping.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum IntegratorSpec {
    /// Velocity Verlet with time step `dt` and neighbour skin `skin`.
    VelocityVerlet {
        dt: f64,
        #[serde(default = "default_skin")]
        skin: f64,
    },
    /// Velocity Verlet for SPH: `dt` is checked against the SPH time-step limits (sound
    /// speed, viscosity, body force) and refused above them; without `dt` the largest
    /// admissible one is chosen when the scenario is checked.
    SphVerlet {
        #[serde(default)]
        dt: Option<f64>,
        #[serde(default = "default_skin")]
        skin: f64,
    },
    /// Groot-Warren modified velocity Verlet (DPD): forces see the velocity predicted with
    /// `lambda` (0.5: plain velocity Verlet; 0.65: Groot and Warren's choice).
    GrootWarren {
        dt: f64,
        lambda: f64,
        #[serde(default = "default_skin")]
        skin: f64,
    },
}

impl IntegratorSpec {
    /// The time step the file gives (`None`: `SphVerlet` without `dt`, chosen by
    /// `load::check`; the scene's step is `Checked::dt`).
    pub fn given_dt(&self) -> Option<f64> {
        match *self {
            IntegratorSpec::VelocityVerlet { dt, .. } | IntegratorSpec::GrootWarren { dt, .. } => {
                Some(dt)
            }
            IntegratorSpec::SphVerlet { dt, .. } => dt,
        }
    }

    /// The neighbour-list skin.
    pub fn skin(&self) -> f64 {
        match *self {
            IntegratorSpec::VelocityVerlet { skin, .. }
            | IntegratorSpec::GrootWarren { skin, .. }
            | IntegratorSpec::SphVerlet { skin, .. } => skin,
        }
    }
}

/// Run length, sampling and output.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Steps to take.
    pub steps: u64,
    /// Steps discarded from the statistics at the start.
    #[serde(default)]
    pub equilibration: u64,
    /// Observables sampled every this many steps.
    pub sample_every: u64,
    /// Particle frames written every this many steps (0: only the first and last).
    pub frame_every: u64,
    /// The short version run by `cargo xtask regress` (default: the full run).
    #[serde(default)]
    pub regress: Option<ShortRun>,
}

/// A shorter run of the same scene, for regression snapshots.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShortRun {
    /// Steps to take.
    pub steps: u64,
    /// Steps discarded from the statistics.
    pub equilibration: u64,
}

/// Walls: the geometry of the solid, and how its frozen particles are made (physics.md
/// section 5). The initial fill (`system`) covers the whole box; particles inside the solid
/// no deeper than `thickness` become frozen particles of `species`, deeper ones are removed,
/// and of those in the fluid only the ones in `fluid` are kept. Fluid particles that end a
/// step inside the solid are bounced back.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallsSpec {
    /// The solid.
    pub geometry: GeometrySpec,
    /// Species of the frozen wall particles (list its pairs in the interactions).
    pub species: String,
    /// Depth of the frozen layer (default 1: one interaction range).
    #[serde(default = "one")]
    pub thickness: f64,
    /// Which of the fluid-side particles are kept (default: all).
    #[serde(default)]
    pub fluid: FluidRegionSpec,
    /// Steps of the fill alone in the whole box (the scenario's interactions without
    /// gravity, its modifiers and integrator) before the walls are carved out of it, as the
    /// review builds its walls (default 0: carve the initial fill).
    #[serde(default)]
    pub equilibrate: u64,
}

/// Where the fluid starts.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FluidRegionSpec {
    /// Everywhere outside the solid.
    #[default]
    Fill,
    /// A drop: the particles within `radius` of `centre` (a disc in 2D, a ball in 3D).
    Drop { centre: Vec<f64>, radius: f64 },
    /// A block: the particles with `lo[a] <= x[a] < hi[a]` along every axis `a` (box
    /// coordinates), e.g. a slug across an aperture without its side branches.
    Block { lo: Vec<f64>, hi: Vec<f64> },
}

/// Solid geometries. All but `Channel` are two-dimensional (in 3D, extruded along z); all
/// are periodic along x with the box.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum GeometrySpec {
    /// Straight channel: fluid where `|x[normal_axis] - centre| < width / 2`.
    Channel {
        width: f64,
        /// Default: the middle of the box.
        #[serde(default)]
        centre: Option<f64>,
        #[serde(default = "axis_y")]
        normal_axis: usize,
    },
    /// Channel along x between two independent self-affine walls of Hurst exponent `hurst`
    /// and rms height `rms` about the mean aperture `width`, sampled every `spacing`.
    FractalChannel {
        width: f64,
        hurst: f64,
        rms: f64,
        #[serde(default)]
        centre: Option<f64>,
        #[serde(default = "profile_spacing")]
        spacing: f64,
        /// Narrowest aperture allowed (a realisation closer than this is refused).
        #[serde(default)]
        min_aperture: f64,
    },
    /// Fracture aperture along x of `width`, with dead-end side branches.
    Fracture {
        width: f64,
        #[serde(default)]
        centre: Option<f64>,
        branches: Vec<BranchSpec>,
    },
    /// Non-overlapping disc grains packed at random to `porosity`, radii uniform in
    /// `[min_radius, max_radius]`, at least `gap` apart, optionally with a grain-free
    /// microfracture.
    Porous {
        porosity: f64,
        min_radius: f64,
        max_radius: f64,
        #[serde(default)]
        gap: f64,
        #[serde(default)]
        microfracture: Option<MicrofractureSpec>,
        #[serde(default = "packing_attempts")]
        attempts: usize,
    },
}

fn axis_y() -> usize {
    1
}

fn profile_spacing() -> f64 {
    0.05
}

fn packing_attempts() -> usize {
    1_000_000
}

/// Which wall of the aperture a side branch opens into.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum SideSpec {
    /// Below the aperture.
    Lower,
    /// Above it.
    Upper,
}

/// A dead-end side branch of a fracture.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BranchSpec {
    /// Centre along x.
    pub x: f64,
    /// Width along x.
    pub width: f64,
    /// Depth beyond the aperture wall.
    pub depth: f64,
    /// Which wall.
    pub side: SideSpec,
}

/// A grain-free band through a porous medium.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MicrofractureSpec {
    /// Axis it runs along (0: x, 1: y).
    pub along: usize,
    /// Midline coordinate on the other axis.
    pub at: f64,
    /// Width.
    pub width: f64,
}
