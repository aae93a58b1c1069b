//! The SPH fluid force term: density by summation in [`ForceTerm::prepare`], then the
//! symmetric pressure term and Morris's viscosity in one pass over the pairs.

use crate::density::{DensityForm, Smoothing};
use crate::error::{SphError, non_negative};
use crate::species::SphSpecies;
use crate::time_step::TimeStepLimits;
use crate::wall::WallPlane;
use pmcore::PairBatch;
use pmcore::lanes::{F64x4, LANES};
use pmcore::pair::{BatchForce, BatchForces};
use pmcore::{EnergyVirial, ForceContext, ForceTerm, Kernel, Need, Real, Vector};
use rayon::prelude::*;

/// Per-particle coefficients of the pair pass, set by the density pass: `P_i / sigma_i^2`,
/// `1 / sigma_i`, the weight `w_i` (`m_i` or 1) and `mu_i`; of one particle (`T = f64`) or
/// of the partners of a pair batch (`T = F64x4`, [`Coefficients::gather`]).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C)]
struct Coefficients<T = f64> {
    p_over_sigma2: T,
    inv_sigma: T,
    weight: T,
    mu: T,
}

impl Coefficients {
    /// The coefficients in every lane.
    #[inline(always)]
    fn splat(&self) -> Coefficients<F64x4> {
        Coefficients {
            p_over_sigma2: F64x4::splat(self.p_over_sigma2),
            inv_sigma: F64x4::splat(self.inv_sigma),
            weight: F64x4::splat(self.weight),
            mu: F64x4::splat(self.mu),
        }
    }

    /// The coefficients of the particles `j`, by lane.
    #[inline(always)]
    fn gather(all: &[Coefficients], j: &[usize; LANES]) -> Coefficients<F64x4> {
        // One 32-byte load per partner and a 4 x 4 transpose.
        let rows: [F64x4; LANES] = std::array::from_fn(|l| {
            let c = &all[j[l]];
            F64x4::from_array([c.p_over_sigma2, c.inv_sigma, c.weight, c.mu])
        });
        let [p_over_sigma2, inv_sigma, weight, mu] = F64x4::transpose(rows);
        Coefficients {
            p_over_sigma2,
            inv_sigma,
            weight,
            mu,
        }
    }
}

/// SPH with summation density and the Morris viscosity (physics.md section 7), in the mass-
/// density form (seed eq. 23)
///
/// `m_i dv_i/dt = - sum_j m_i m_j (P_i/rho_i^2 + P_j/rho_j^2) W'(r) e_ij
///               + sum_j m_i m_j (mu_i + mu_j) / (rho_i rho_j) (W'(r) / r) v_ij`
///
/// or the number-density form (seed eq. 24), the same with `m_i m_j -> 1` and `rho -> n`.
/// The first sum is the symmetric pressure term (seed eq. 21), the second Morris, Fox and
/// Zhu's (1997) viscous term. Both forms are `f_ij = w_i w_j [-(a_i + a_j) r_ij + (mu_i +
/// mu_j) v_ij / (sigma_i sigma_j)] W'(r)/r` with `a = P / sigma^2` and the weights and
/// densities of [`DensityForm`], so each pair obeys Newton's third law exactly. `P_i` is the
/// species' equation of state at the mass density `rho_i`.
///
/// Without viscosity the forces are exactly `-grad E` for `E = sum_i m_i u(rho_i)` (the
/// internal energy of [`crate::EquationOfState::internal_energy`]); that `E` is the
/// potential energy reported on observed steps. Walls: [`WallPlane`]s give frozen species the Morris no-slip
/// velocity treatment in the viscous term. A body force (seed eq. 22) is the separate term
/// `pmcore::fields::BodyForce`.
#[derive(Debug)]
pub struct Sph<V: Vector> {
    kernel: Kernel,
    form: DensityForm,
    species: Vec<SphSpecies>,
    /// The wall surface of each species, if it is a wall with the Morris treatment.
    plane_of: Vec<Option<WallPlane<V>>>,
    sigma: Vec<f64>,
    coeff: Vec<Coefficients>,
}

impl<V: Vector> Sph<V> {
    /// The fluid of `species` (one entry per species of the scene) with `kernel`, densities
    /// in `form`, and the Morris treatment at `walls`.
    pub fn new(
        kernel: Kernel,
        form: DensityForm,
        species: Vec<SphSpecies>,
        walls: Vec<WallPlane<V>>,
    ) -> Result<Self, SphError> {
        for s in &species {
            non_negative("SPH viscosity mu", s.viscosity)?;
        }
        if kernel.dim() != V::DIM {
            return Err(SphError::OutOfRange {
                what: "SPH kernel dimension",
                value: kernel.dim() as f64,
                expected: "the dimension of the scene",
            });
        }
        let mut plane_of = vec![None; species.len()];
        for w in walls {
            let slot =
                plane_of
                    .get_mut(w.species as usize)
                    .ok_or(SphError::UnknownWallSpecies {
                        species: w.species,
                        n_species: species.len(),
                    })?;
            *slot = Some(w.normalised()?);
        }
        Ok(Self {
            kernel,
            form,
            species,
            plane_of,
            sigma: Vec::new(),
            coeff: Vec::new(),
        })
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The density form.
    pub fn form(&self) -> DensityForm {
        self.form
    }

    /// The summed densities `sigma_i` (`rho_i` or `n_i`) of the last evaluation, by slot.
    pub fn densities(&self) -> &[f64] {
        &self.sigma
    }

    /// The time-step limits of this fluid under a body acceleration of magnitude
    /// `body_acceleration` (0 without one): the largest sound speed and kinematic viscosity
    /// `mu / rho0` over the species, at their reference densities.
    pub fn time_step_limits(&self, body_acceleration: f64) -> TimeStepLimits {
        TimeStepLimits::of_species(&self.kernel, &self.species, body_acceleration)
    }

    fn check_species(&self, n_species: usize) {
        assert_eq!(
            self.species.len(),
            n_species,
            "the SPH term needs one fluid description per species"
        );
    }
}

impl<V: Vector> ForceTerm<V> for Sph<V> {
    fn name(&self) -> &str {
        "SPH"
    }

    fn range(&self) -> Option<f64> {
        Some(self.kernel.support())
    }

    /// The density pass (seed eq. 13 or 16), then the pressures from the equations of state.
    fn prepare(&mut self, ctx: &ForceContext<'_, V>) {
        let p = ctx.particles;
        self.check_species(p.species_table().len());
        let form = self.form;
        let weight: Vec<f64> = p
            .species_table()
            .iter()
            .map(|s| form.weight(s.mass))
            .collect();
        let smoothing = Smoothing {
            list: ctx
                .neighbours
                .expect("a pair term always gets a neighbour list"),
            pos: &p.pos,
            bx: ctx.bx,
            kernel: &self.kernel,
        };
        let sp = &p.species;
        // One weight for all (one species, or the number form): no per-pair lookup.
        if weight.iter().all(|&w| w == weight[0]) {
            let w = weight[0];
            smoothing.sum_weights(|_| w, &mut self.sigma);
        } else {
            smoothing.sum_weights(|i| weight[sp[i] as usize], &mut self.sigma);
        }
        let species = &self.species;
        self.coeff.resize(p.len(), Coefficients::default());
        self.coeff
            .par_iter_mut()
            .zip(self.sigma.par_iter())
            .enumerate()
            .for_each(|(i, (c, &sigma))| {
                let s = sp[i] as usize;
                let rho = form.mass_density(sigma, p.mass(i));
                let inv_sigma = 1.0 / sigma;
                *c = Coefficients {
                    p_over_sigma2: species[s].eos.pressure(rho) * inv_sigma * inv_sigma,
                    inv_sigma,
                    weight: weight[s],
                    mu: species[s].viscosity,
                };
            });
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let k = &self.kernel;
        let (coeff, vel, pos) = (&self.coeff[..], &ctx.particles.vel[..], &ctx.particles.pos);
        let pairs = if self.plane_of.iter().all(Option::is_none) {
            // The hot path: four pairs per call.
            let pairs = FluidPairs::<V, true> { k, coeff, vel };
            pmcore::pair::force_pass_batched(ctx, k.support(), force, need, pairs)
        } else {
            let (sp, planes) = (&ctx.particles.species, &self.plane_of);
            pmcore::pair::force_pass(ctx, k.support(), force, need, |i, j, d, r2| {
                let beta = match (&planes[sp[i] as usize], &planes[sp[j] as usize]) {
                    (None, Some(w)) => w.beta(pos[i], pos[j]),
                    (Some(w), None) => w.beta(pos[j], pos[i]),
                    _ => 1.0,
                };
                let vij = ((vel[i] - vel[j]) * beta).to_array3();
                let f = pair_force(k, &coeff[i], &coeff[j], d.to_array3(), r2, vij);
                (V::from_fn(|a| f[a]), 0.0, V::from_fn(|a| f[a]))
            })
        };
        if need == Need::Forces {
            return pairs;
        }
        let (p, form, species) = (ctx.particles, self.form, &self.species);
        let internal: f64 = pmcore::reduce::sum_by_chunks(&self.sigma, |i, &sigma| {
            let m = p.mass(i);
            m * species[p.species[i] as usize]
                .eos
                .internal_energy(form.mass_density(sigma, m))
        });
        EnergyVirial {
            energy: internal,
            virial: pairs.virial,
        }
    }

    /// The symmetric pressure term's exact pair virial (physics.md section 7, eq. 21),
    /// `w_i = (1/2) sum_j r . f = -(1/2) sum_j w_i w_j (P_i / s_i^2 + P_j / s_j^2) r W'(r)`
    /// at the pressures of the last [`ForceTerm::prepare`]; the Morris viscosity, a
    /// dissipative stress like DPD's, is left out (it is part of the virial
    /// [`ForceTerm::add_forces`] returns: the two agree for `mu = 0`). (Not
    /// `D P_i m_i / rho_i`, the value in a uniform continuum, where `sum_j m_j r W'(r) =
    /// -D rho`: in a thermal, disordered SPH liquid that reads the pressure twice too high,
    /// 0.43 against the exact virial's 0.21 at density 1.69, kT 0.1.)
    fn add_particle_virials(
        &self,
        ctx: &ForceContext<'_, V>,
        out: &mut [f64],
    ) -> Result<(), pmcore::NoParticleVirial> {
        let (k, coeff, vel) = (&self.kernel, &self.coeff[..], &ctx.particles.vel[..]);
        let pressure = FluidPairs::<V, false> { k, coeff, vel };
        pmcore::pair::virial_pass_batched(ctx, k.support(), out, pressure);
        Ok(())
    }
}

/// The pressure and viscous forces of a batch of pairs without walls (the hot path), or
/// without `VISCOUS` the pressure term alone ([`pair_force`] at zero relative velocity: the
/// virial shares).
struct FluidPairs<'a, V: Vector, const VISCOUS: bool> {
    k: &'a Kernel,
    coeff: &'a [Coefficients],
    vel: &'a [V],
}

impl<V: Vector, const VISCOUS: bool> BatchForce for FluidPairs<'_, V, VISCOUS> {
    #[inline(always)]
    fn forces(&self, i: usize, b: &PairBatch) -> BatchForces {
        let vij: [F64x4; 3] = if VISCOUS {
            let vi = self.vel[i].to_array3();
            let vj: [[f64; 3]; LANES] = std::array::from_fn(|l| self.vel[b.j[l]].to_array3());
            std::array::from_fn(|a| {
                F64x4::splat(vi[a])
                    - F64x4::from(std::array::from_fn::<f64, LANES, _>(|l| vj[l][a]))
            })
        } else {
            [F64x4::ZERO; 3]
        };
        let f = pair_force(
            self.k,
            &self.coeff[i].splat(),
            &Coefficients::gather(self.coeff, &b.j),
            b.d,
            b.r2,
            vij,
        );
        BatchForces {
            f,
            u: F64x4::ZERO,
            fw: f,
        }
    }
}

/// `f_ij = w_i w_j [-(a_i + a_j) r_ij + (mu_i + mu_j) v_ij / (sigma_i sigma_j)] W'(r)/r` by
/// axis, with `v_ij` the (possibly wall-corrected) relative velocity: for one pair
/// (`T = f64`) or the lanes of a batch (`T = F64x4`), the same operations in the same order.
#[inline(always)]
fn pair_force<T: Real>(
    k: &Kernel,
    ci: &Coefficients<T>,
    cj: &Coefficients<T>,
    d: [T; 3],
    r2: T,
    vij: [T; 3],
) -> [T; 3] {
    let fr = k.dw_dr_over_r_of(r2.sqrt());
    let p = -(ci.p_over_sigma2 + cj.p_over_sigma2);
    let visc = (ci.mu + cj.mu) * ci.inv_sigma * cj.inv_sigma;
    let scale = ci.weight * cj.weight * fr;
    std::array::from_fn(|a| (d[a] * p + vij[a] * visc) * scale)
}
