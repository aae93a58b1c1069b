//! A one-shot deformation of a drop at a chosen time: the start of a shape-relaxation or
//! ringing run (review fig. 9) from an equilibrated drop, so that what follows is the
//! response of the drop's n = 2 mode and not the melting of a lattice start.
//!
//! At the end of the first step whose end time reaches `at`, every mobile particle within
//! `within` of the drop's centre `c` is moved affinely, `x -> c + S (x - c)` (minimum image),
//! with the constant-volume stretch `S = diag(s, s^(-1/(D-1)), ...)`; velocities are kept.
//! The centre is found by a mean-shift: from the periodic (circular) mean of all mobile
//! positions, `c` is replaced by the mean of the particles within `within` of it, eight times
//! (a drop surrounded by vapour pulls it onto its own centre of mass).

use crate::effect::{Modifier, ModifierContext, Stage};
use crate::error::CoreError;
use crate::particles::Particles;
use crate::simbox::SimBox;
use crate::vector::Vector;
use std::f64::consts::PI;

/// The one-shot constant-volume stretch of a drop (see the module).
#[derive(Clone, Debug)]
pub struct Deform {
    at: f64,
    stretch: f64,
    within: f64,
    done: bool,
}

/// Mean-shift iterations of the centre.
const CENTRE_ITERATIONS: usize = 8;

impl Deform {
    /// A stretch by `stretch` (> 0; 1 leaves the drop alone) at time `at` (>= 0) of the
    /// particles within `within` (> 0) of the drop's centre.
    pub fn new(at: f64, stretch: f64, within: f64) -> Result<Self, CoreError> {
        let check = |what, value: f64, ok: bool, expected| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(CoreError::BadParameter {
                    what,
                    value,
                    expected,
                })
            }
        };
        check("deform at", at, at >= 0.0, "a time >= 0")?;
        check(
            "deform stretch",
            stretch,
            stretch > 0.0,
            "a positive factor",
        )?;
        check("deform within", within, within > 0.0, "a positive radius")?;
        Ok(Self {
            at,
            stretch,
            within,
            done: false,
        })
    }

    /// Whether the deformation has been applied.
    pub fn done(&self) -> bool {
        self.done
    }
}

/// The drop's centre: the circular mean of the mobile positions on periodic axes (their
/// plain mean on bounded ones), then [`CENTRE_ITERATIONS`] mean-shift steps over the
/// particles within `within`.
pub fn drop_centre<V: Vector>(p: &Particles<V>, bx: &SimBox<V>, within: f64) -> V {
    let mobile = || (0..p.len()).filter(|&i| !p.frozen[i]);
    let lengths = bx.lengths();
    let mut centre = V::from_fn(|a| {
        let l = lengths.get(a);
        if bx.is_periodic(a) {
            let (mut s, mut c) = (0.0, 0.0);
            for i in mobile() {
                let phase = 2.0 * PI * p.pos[i].get(a) / l;
                s += phase.sin();
                c += phase.cos();
            }
            (s.atan2(c) / (2.0 * PI)).rem_euclid(1.0) * l
        } else {
            mobile().map(|i| p.pos[i].get(a)).sum::<f64>() / mobile().count().max(1) as f64
        }
    });
    for _ in 0..CENTRE_ITERATIONS {
        let (mut shift, mut count) = (V::ZERO, 0usize);
        for i in mobile() {
            let d = bx.min_image(p.pos[i] - centre);
            if d.norm2() < within * within {
                shift += d;
                count += 1;
            }
        }
        if count == 0 {
            break;
        }
        centre += shift * (1.0 / count as f64);
    }
    centre
}

impl<V: Vector> Modifier<V> for Deform {
    fn name(&self) -> &str {
        "deform"
    }

    fn stages(&self) -> &'static [Stage] {
        &[Stage::EndStep]
    }

    fn apply(&mut self, _stage: Stage, ctx: &mut ModifierContext<'_, V>) {
        // The end of the step (half a step of round-off margin).
        let end = ctx.clock.time + ctx.clock.dt;
        if self.done || end < self.at - 0.5 * ctx.clock.dt {
            return;
        }
        self.done = true;
        let p = &mut *ctx.particles;
        let centre = drop_centre(p, ctx.bx, self.within);
        let across = self.stretch.powf(-1.0 / (V::DIM as f64 - 1.0));
        let scale = V::from_fn(|a| if a == 0 { self.stretch } else { across });
        let within2 = self.within * self.within;
        for i in (0..p.len()).filter(|&i| !p.frozen[i]) {
            let d = ctx.bx.min_image(p.pos[i] - centre);
            if d.norm2() < within2 {
                p.pos[i] += V::from_fn(|a| (scale.get(a) - 1.0) * d.get(a));
            }
        }
    }

    fn conserves_momentum(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effect::Clock;
    use crate::random::RandomSource;
    use crate::{DVec3, Species, lattice};

    #[test]
    fn stretches_a_ball_across_the_edge_at_constant_volume() {
        // A ball of radius 3 centred on a box corner (so it straddles every periodic edge),
        // vapour-free: after the stretch its gyration tensor is diag(s^2, s^-1, s^-1) times
        // the sphere's, so the determinant (volume) is unchanged.
        let bx = SimBox::periodic(DVec3::splat(12.0)).unwrap();
        let rs = RandomSource::new(3);
        let ball = lattice::random_in_ball::<DVec3>(4000, DVec3::splat(6.0), 3.0, 0, &rs);
        let pos: Vec<DVec3> = ball
            .iter()
            .map(|&x| bx.wrap(x - DVec3::splat(6.0)))
            .collect();
        let n = pos.len();
        let species = vec![Species {
            name: "A".into(),
            mass: 1.0,
        }];
        let mut p = Particles::new(species, pos, vec![DVec3::ZERO; n], vec![0; n]).unwrap();
        let centre = drop_centre(&p, &bx, 4.0);
        let c = bx.min_image(centre);
        assert!(c.length() < 0.05, "centre {centre:?}");
        let gyration = |p: &Particles<DVec3>| {
            let mut g = DVec3::ZERO;
            for x in &p.pos {
                let d = bx.min_image(*x - centre);
                g += d * d;
            }
            g / n as f64
        };
        let before = gyration(&p);
        let mut deform = Deform::new(1.0, 1.2, 4.0).unwrap();
        let mut apply = |p: &mut Particles<DVec3>, time: f64| {
            let mut ctx = ModifierContext {
                particles: p,
                bx: &bx,
                clock: Clock {
                    step: 1,
                    time,
                    dt: 0.1,
                },
                random: &rs,
                dof: 1.0,
                neighbours: None,
            };
            deform.apply(Stage::EndStep, &mut ctx);
        };
        apply(&mut p, 0.5);
        assert_eq!(gyration(&p), before, "too early");
        apply(&mut p, 0.9);
        let after = gyration(&p);
        let expected = [1.44, 1.0 / 1.2, 1.0 / 1.2];
        for a in 0..3 {
            let ratio = after[a] / before[a];
            // The same linear map about the same centre: exact to round-off.
            assert!((ratio - expected[a]).abs() < 1e-9, "axis {a}: {ratio}");
        }
        apply(&mut p, 2.0);
        assert_eq!(gyration(&p), after, "applied once only");
    }
}
