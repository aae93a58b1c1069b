//! Many-body DPD (Pagonabarraga and Frenkel 2001; Warren 2003).

use crate::DpdError;
use pmcore::{EnergyVirial, ForceContext, ForceTerm, Need, Vector};
use std::f64::consts::PI;

/// Warren's (2003) many-body DPD conservative force (physics.md section 4):
///
/// `f_ij = [A w_c(r) + B (rho_i + rho_j) w_d(r)] e_ij`, `w_c = (1 - r/rc)_+`, `w_d = (1 - r/rd)_+`,
///
/// with the local densities `rho_i = sum_{j != i} w_rho(r_ij)` of weight
/// `w_rho(r) = N_D (1 - r/rd)_+^2`, normalised over space (`N_3 = 15 / (2 pi rd^3)`,
/// `N_2 = 6 / (pi rd^2)`), computed in a first pass over all pairs
/// ([`ForceTerm::prepare`]) before any force. `A < 0` attracts, `B > 0` repels at high
/// density, so that the fluid can hold a liquid-vapour interface with `rd < rc`.
///
/// The forces are exactly `-grad` of `E = sum_{i<j} A rc w_c^2 / 2 + sum_i c rho_i^2` with
/// `c = pi rd^4 B / 30` (3D) or `pi rd^3 B / 24` (2D). Add [`crate::Dpd`] with `a = 0` for
/// the dissipative and random forces.
#[derive(Clone, Debug, PartialEq)]
pub struct ManyBodyDpd {
    a: f64,
    b: f64,
    rc: f64,
    rd: f64,
    density: Vec<f64>,
}

impl ManyBodyDpd {
    /// Strengths `A`, `B`, the range `rc` of the `A` term and `rd` (< `rc` is usual) of the
    /// density and of the `B` term.
    pub fn new(a: f64, b: f64, rc: f64, rd: f64) -> Result<Self, DpdError> {
        let (a, b) = (crate::finite("A", a)?, crate::finite("B", b)?);
        let (rc, rd) = (crate::positive("rc", rc)?, crate::positive("rd", rd)?);
        Ok(Self {
            a,
            b,
            rc,
            rd,
            density: Vec::new(),
        })
    }

    /// The local densities of the last force evaluation, by slot.
    pub fn densities(&self) -> &[f64] {
        &self.density
    }

    fn weight_norm(&self, dim: usize) -> f64 {
        if dim == 3 {
            15.0 / (2.0 * PI * self.rd.powi(3))
        } else {
            6.0 / (PI * self.rd.powi(2))
        }
    }

    fn energy_coefficient(&self, dim: usize) -> f64 {
        if dim == 3 {
            PI * self.rd.powi(4) * self.b / 30.0
        } else {
            PI * self.rd.powi(3) * self.b / 24.0
        }
    }
}

impl<V: Vector> ForceTerm<V> for ManyBodyDpd {
    fn name(&self) -> &str {
        "many-body DPD"
    }

    fn range(&self) -> Option<f64> {
        Some(self.rc.max(self.rd))
    }

    fn prepare(&mut self, ctx: &ForceContext<'_, V>) {
        let list = ctx
            .neighbours
            .expect("a pair term always gets a neighbour list");
        let (norm, inv_rd) = (self.weight_norm(V::DIM), 1.0 / self.rd);
        self.density.clear();
        self.density.resize(ctx.particles.len(), 0.0);
        list.for_each_pair(
            &ctx.particles.pos,
            ctx.bx,
            self.rd * self.rd,
            &mut self.density,
            |_, _, _, r2| {
                let w = 1.0 - r2.sqrt() * inv_rd;
                let rho = norm * w * w;
                (rho, rho, ())
            },
        );
    }

    fn add_forces(
        &mut self,
        ctx: &ForceContext<'_, V>,
        force: &mut [V],
        need: Need,
    ) -> EnergyVirial {
        let pairs = pmcore::pair::force_pass(ctx, self.rc.max(self.rd), force, need, self.pair());
        if need == Need::Forces {
            return pairs;
        }
        let c = self.energy_coefficient(V::DIM);
        let density_energy: f64 = pmcore::reduce::sum_by_chunks(&self.density, |_, &r| c * r * r);
        EnergyVirial {
            energy: pairs.energy + density_energy,
            virial: pairs.virial,
        }
    }

    /// The pair force's share `w_i = (1/2) sum_j r_ij . f_ij` at the densities of the last
    /// [`ForceTerm::prepare`] (the force is the exact gradient of the energy, all of it in
    /// the virial, as in [`ForceTerm::add_forces`]).
    fn add_particle_virials(
        &self,
        ctx: &ForceContext<'_, V>,
        out: &mut [f64],
    ) -> Result<(), pmcore::NoParticleVirial> {
        pmcore::pair::virial_pass(ctx, self.rc.max(self.rd), out, self.pair());
        Ok(())
    }
}

impl ManyBodyDpd {
    /// The pair function of the force pass at the current densities: force on i, the
    /// pair energy `a rc wc^2 / 2`, and the force again for the virial.
    fn pair<V: Vector>(&self) -> impl Fn(usize, usize, V, f64) -> (V, f64, V) + Sync + '_ {
        let (a, b, rc, rd) = (self.a, self.b, self.rc, self.rd);
        let rho = &self.density;
        move |i, j, d, r2| {
            let r = r2.sqrt();
            let wc = (1.0 - r / rc).max(0.0);
            let wd = (1.0 - r / rd).max(0.0);
            let f = a * wc + b * (rho[i] + rho[j]) * wd;
            // r = 0 has no direction and no force.
            let fr = if r > 0.0 { f / r } else { 0.0 };
            let f = d * fr;
            (f, 0.5 * a * rc * wc * wc, f)
        }
    }
}
