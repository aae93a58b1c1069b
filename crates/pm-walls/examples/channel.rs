//! A walled channel: a 2D DPD fluid (density 3, `a = 25`, `gamma = 4.5`, `kT = 1`) between
//! frozen walls of the same fluid, driven along x by a body force `g = 0.1`, bounce-back at
//! the walls (physics.md section 5). The walls are `Channel` geometry: fluid for
//! `2 < y < 10` in a 20 x 12 box periodic along x, wall particles one cutoff deep.
//!
//! `cargo run --release -p pm-walls --example channel [-- STEPS]` (default 1500) prints the
//! velocity profile across the channel, averaged over the second half of the run.

use pm_dpd::{Dpd, DpdPair};
use pm_walls::{BounceBack, Channel, carve, mobile_inside};
use pmcore::fields::BodyForce;
use pmcore::{DVec2, GrootWarren, RandomSource, SceneBuilder, SimBox, lattice};

/// Bins across the channel.
const BINS: usize = 8;

/// The mean `v_x` of the fluid in each of [`BINS`] bins across the channel over the second
/// half of `steps` steps, and the most fluid particles found inside a wall after any step.
pub fn run(steps: u64) -> Result<([f64; BINS], usize), Box<dyn std::error::Error>> {
    let bx = SimBox::new(DVec2::new(20.0, 12.0), [true, false, true])?;
    let channel = Channel::new(1, 6.0, 8.0)?;
    let fill = lattice::random_uniform(720, bx.lengths(), &RandomSource::new(5));
    let carved = carve(&channel, &bx, &fill, 1.0)?;
    let pair = DpdPair {
        a: 25.0,
        gamma: 4.5,
        rc: 1.0,
    };
    let mut scene = SceneBuilder::new(bx, 0.02)
        .species("fluid", 1.0)
        .species("wall", 1.0)
        .positions(carved.fluid, 0)
        .frozen(carved.wall, 1)
        .temperature(1.0)
        .term(Dpd::new(2, &[pair; 3], 1.0, None)?)
        .term(BodyForce::new(DVec2::new(0.1, 0.0), vec![true, false]))
        .modifier(BounceBack::new(channel))
        .integrator(GrootWarren::new(0.65)?)
        .seed(5)
        .build()?;
    let (mut sum, mut count) = ([0.0; BINS], [0usize; BINS]);
    let mut worst_inside = 0;
    for step in 1..=steps {
        scene.step()?;
        let p = scene.particles();
        worst_inside = worst_inside.max(mobile_inside(&channel, p, &scene.system.bx).len());
        if step > steps / 2 {
            for i in (0..p.len()).filter(|&i| !p.frozen[i]) {
                let bin = ((p.pos[i].y - 2.0) / 8.0 * BINS as f64).floor() as usize;
                sum[bin.min(BINS - 1)] += p.vel[i].x;
                count[bin.min(BINS - 1)] += 1;
            }
        }
    }
    Ok((
        std::array::from_fn(|b| sum[b] / count[b] as f64),
        worst_inside,
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps = std::env::args().nth(1).map_or(Ok(1500), |s| s.parse())?;
    let (profile, inside) = run(steps)?;
    for (b, v) in profile.iter().enumerate() {
        println!(
            "y {:.1}: v_x {v:.4}",
            2.0 + 8.0 * (b as f64 + 0.5) / BINS as f64
        );
    }
    println!("fluid particles inside a wall after a step: at most {inside}");
    Ok(())
}

#[cfg(test)]
mod tests {
    /// 400 steps: no fluid particle ends a step in a wall, and the flow is faster in the
    /// middle of the channel than next to the walls.
    #[test]
    fn the_fluid_flows_between_the_walls() {
        let (profile, inside) = super::run(400).unwrap();
        assert_eq!(inside, 0);
        let centre = 0.5 * (profile[3] + profile[4]);
        let edges = 0.5 * (profile[0] + profile[7]);
        assert!(centre > edges + 0.1, "profile {profile:?}");
    }
}
