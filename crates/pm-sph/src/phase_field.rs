//! Phase-field SPH, the third two-phase route of the review (physics.md section 7, seed eqs.
//! 26-29): the forces are exactly minus the gradient of the free energy
//!
//! `E = sum_i m_i [ A(rho_i) + (k/2) |g_i|^2 / rho_i ]`,
//!
//! `A` the Helmholtz free energy per unit mass of the equation of state at its temperature
//! ([`crate::EquationOfState::internal_energy`]: at fixed `T`, `dA/drho = P/rho^2`, which is what
//! that function satisfies; for [`crate::VanDerWaals`] it is `-a rho - kT ln(1/rho - b)`),
//! `k` the strength of the Cahn-Hilliard (Landau-Ginzburg) gradient term,
//! `rho_i = sum_j m_j W(r_ij)` the summation density (seed eq. 13, self term included) and
//! `g_i = sum_j m_j grad_i W(r_ij)` its SPH gradient (seed eq. 15 with `A = rho`: `(m_j /
//! rho_j) rho_j = m_j`).
//!
//! # The force, derived
//!
//! With `psi_i = P_i/rho_i^2 - (k/2) |g_i|^2/rho_i^2` (`dE/drho_i = m_i psi_i`) and
//! `G_i = k g_i / rho_i` (`dE/dg_i = m_i G_i`), the chain rule through `rho_i(r)` and
//! `g_i(r)` gives, for each pair, with `r_ij = r_i - r_j`, `e = r_ij / r`,
//!
//! `f_ij = -m_i m_j [ (psi_i + psi_j) W'(r) e + S_ij (G_i - G_j) ]` on `i`, `-f_ij` on `j`,
//!
//! where `S_ij = (I - e e) W'(r)/r + e e W''(r)` is the Hessian of `W(|r_ij|)` (the tensor
//! of seed eqs. 28-29): a pair contributes `m_j W` to `rho_i` and `m_i W` to `rho_j`, and
//! `m_j grad W` to `g_i` and `-m_i grad W` to `g_j`. The first part is the SPH pressure term
//! (seed eq. 21) with the capillary correction to `P/rho^2`; the second is the capillary
//! force proper. Each pair obeys Newton's third law (momentum is conserved; the `S` part is
//! not central, so angular momentum is not), and without viscosity velocity Verlet keeps
//! `E_kin + E` within a band of order `dt^2` (tests/phase_field.rs).
//!
//! # Damping
//!
//! The Morris viscous term of [`crate::Sph`] (seed eq. 23) with a viscosity per species:
//! `+ m_i m_j (mu_i + mu_j) v_ij / (rho_i rho_j) (W'/r)`. Its power is
//! `sum_pairs m_i m_j (mu_i + mu_j) |v_ij|^2 W'/r / (rho_i rho_j) <= 0` (`W' <= 0`), so with
//! it `E_kin + E` only decreases (up to the integrator's error): the drop of fig. 10 relaxes.
//!
//! Mass-density form only (for one species of equal masses the number form is the same
//! fluid). Reduced units of the scene, `k_B = 1`; `k` has units of energy length^(D+2) /
//! mass^2.

use crate::error::{SphError, non_negative};
use crate::species::SphSpecies;
use crate::time_step::TimeStepLimits;
use pmcore::{EnergyVirial, ForceContext, ForceTerm, Kernel, Need, Vector};
use rayon::prelude::*;

/// Per-particle coefficients of the pair pass, set by the density pass.
#[derive(Clone, Copy, Debug, Default)]
struct Coefficients<V: Vector> {
    /// `m_i`.
    mass: f64,
    /// `psi_i = (P_i - (k/2) |g_i|^2) / rho_i^2`.
    psi: f64,
    /// `G_i = k g_i / rho_i`.
    capillary: V,
    /// `1 / rho_i`.
    inv_rho: f64,
    /// `mu_i`.
    mu: f64,
}

/// The phase-field SPH force term (see the [module](self) for the free energy and the
/// derived force), with the Morris viscosity as damping. The energy reported on observed
/// steps is the free energy `E`.
#[derive(Debug)]
pub struct PhaseField<V: Vector> {
    kernel: Kernel,
    species: Vec<SphSpecies>,
    gradient_strength: f64,
    /// `(rho_i, g_i)` of the last evaluation, by slot.
    fields: Vec<(f64, V)>,
    coeff: Vec<Coefficients<V>>,
}

impl<V: Vector> PhaseField<V> {
    /// The fluid of `species` (one entry per species of the scene: equation of state, whose
    /// `internal_energy` is the free energy per unit mass `A`, and damping viscosity `mu`)
    /// with `kernel` and gradient strength `k >= 0`.
    pub fn new(
        kernel: Kernel,
        species: Vec<SphSpecies>,
        gradient_strength: f64,
    ) -> Result<Self, SphError> {
        for s in &species {
            non_negative("phase-field viscosity mu", s.viscosity)?;
        }
        let gradient_strength = non_negative("phase-field gradient strength k", gradient_strength)?;
        if kernel.dim() != V::DIM {
            return Err(SphError::OutOfRange {
                what: "phase-field kernel dimension",
                value: kernel.dim() as f64,
                expected: "the dimension of the scene",
            });
        }
        Ok(Self {
            kernel,
            species,
            gradient_strength,
            fields: Vec::new(),
            coeff: Vec::new(),
        })
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The densities `rho_i` and their gradients `g_i` of the last evaluation, by slot.
    pub fn fields(&self) -> &[(f64, V)] {
        &self.fields
    }

    /// The time-step limits of this fluid under a body acceleration of magnitude
    /// `body_acceleration` (sound speed and viscosity at the species' reference densities,
    /// as [`crate::Sph::time_step_limits`]).
    pub fn time_step_limits(&self, body_acceleration: f64) -> TimeStepLimits {
        TimeStepLimits::of_species(&self.kernel, &self.species, body_acceleration)
    }
}

impl<V: Vector> ForceTerm<V> for PhaseField<V> {
    fn name(&self) -> &str {
        "phase-field SPH"
    }

    fn range(&self) -> Option<f64> {
        Some(self.kernel.support())
    }

    /// One pass for `rho_i` and `g_i` (self term `m_i W(0)` in the density), then `psi_i`
    /// and `G_i` from the equations of state.
    fn prepare(&mut self, ctx: &ForceContext<'_, V>) {
        let p = ctx.particles;
        assert_eq!(
            self.species.len(),
            p.species_table().len(),
            "the phase-field term needs one fluid description per species"
        );
        let k = &self.kernel;
        let w0 = k.w(0.0);
        self.fields.clear();
        self.fields
            .extend((0..p.len()).map(|i| (p.mass(i) * w0, V::ZERO)));
        let list = ctx
            .neighbours
            .expect("a pair term always gets a neighbour list");
        list.for_each_pair(
            &p.pos,
            ctx.bx,
            k.support().powi(2),
            &mut self.fields,
            |i, j, d, r2| {
                let r = r2.sqrt();
                let w = k.w(r);
                // grad_i W = W' e_ij = (W'/r) d; grad_j W = -grad_i W.
                let g = d * k.dw_dr_over_r(r);
                let (mi, mj) = (p.mass(i), p.mass(j));
                ((mj * w, g * mj), (mi * w, g * (-mi)), ())
            },
        );
        let (species, half_k) = (&self.species, 0.5 * self.gradient_strength);
        let kg = self.gradient_strength;
        self.coeff.resize(p.len(), Coefficients::default());
        self.coeff
            .par_iter_mut()
            .zip(self.fields.par_iter())
            .enumerate()
            .for_each(|(i, (c, &(rho, g)))| {
                let s = &species[p.species[i] as usize];
                let inv_rho = 1.0 / rho;
                *c = Coefficients {
                    mass: p.mass(i),
                    psi: (s.eos.pressure(rho) - half_k * g.norm2()) * inv_rho * inv_rho,
                    capillary: g * (kg * inv_rho),
                    inv_rho,
                    mu: s.viscosity,
                };
            });
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let (k, coeff, vel) = (&self.kernel, &self.coeff, &ctx.particles.vel);
        let pairs = pmcore::pair::force_pass(ctx, k.support(), force, need, |i, j, d, r2| {
            let f = pair_force(k, &coeff[i], &coeff[j], d, r2, vel[i] - vel[j]);
            (f, 0.0, f)
        });
        if need == Need::Forces {
            return pairs;
        }
        let (p, species, half_k) = (ctx.particles, &self.species, 0.5 * self.gradient_strength);
        let free: f64 = pmcore::reduce::sum_by_chunks(&self.fields, |i, &(rho, g)| {
            let a = species[p.species[i] as usize].eos.internal_energy(rho);
            p.mass(i) * (a + half_k * g.norm2() / rho)
        });
        EnergyVirial {
            energy: free,
            virial: pairs.virial,
        }
    }
}

/// `f_ij = m_i m_j [ -(psi_i + psi_j) W' e - S_ij (G_i - G_j) + (mu_i + mu_j) v_ij (W'/r) /
/// (rho_i rho_j) ]`, with `S_ij x = (W'/r) x + (W'' - W'/r) e (e . x)`.
#[inline(always)]
fn pair_force<V: Vector>(
    k: &Kernel,
    ci: &Coefficients<V>,
    cj: &Coefficients<V>,
    d: V,
    r2: f64,
    vij: V,
) -> V {
    let r = r2.sqrt();
    let (dw, d2w) = (k.dw_dr(r), k.d2w_dr2(r));
    let dw_r = k.dw_dr_over_r(r);
    // e = 0 for coincident particles (d = 0): finite, as the pair loop requires.
    let e = d * (1.0 / r.max(f64::MIN_POSITIVE));
    let gij = ci.capillary - cj.capillary;
    let s_g = gij * dw_r + e * ((d2w - dw_r) * e.dot(gij));
    (e * (-(ci.psi + cj.psi) * dw) - s_g + vij * ((ci.mu + cj.mu) * ci.inv_rho * cj.inv_rho * dw_r))
        * (ci.mass * cj.mass)
}
