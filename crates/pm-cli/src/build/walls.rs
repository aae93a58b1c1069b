//! Walls of a scenario: its geometry, the frozen wall particles carved out of the initial
//! fill, the fluid region kept, and the bounce-back modifier (pm-walls).

use super::{BuildError, species_index};
use crate::load::Checked;
use crate::scenario::{FluidRegionSpec, GeometrySpec, Scenario, SideSpec, WallsSpec};
use pm_walls::{
    BounceBack, Branch, Channel, Extruded, FractalChannel, Fracture, Geometry, Microfracture,
    Packing, PorousMedium, Side,
};
use pmcore::{DVec2, Modifier, RandomSource, SimBox, Vector};

/// The particles and the modifier that walls add to a scene.
pub(super) struct Walled<V: Vector> {
    /// Fluid particles kept.
    pub fluid: Vec<V>,
    /// Frozen wall particles.
    pub wall: Vec<V>,
    /// Their species.
    pub wall_species: u16,
    /// Bounce-back at the geometry's surface.
    pub bounce_back: Box<dyn Modifier<V>>,
    /// Its tally (bounces, momentum given to the walls).
    pub tally: pm_walls::SharedTally,
}

/// The middle of the box along `axis`, or the given centre.
fn centre_or_middle(centre: Option<f64>, lengths: &[f64], axis: usize) -> f64 {
    centre.unwrap_or(0.5 * lengths[axis])
}

/// The solid of a validated walls section in the scene's box. 2D geometries are extruded
/// along z in 3D. Random geometry comes from the scenario's seed.
pub fn geometry<V: Vector>(
    s: &Scenario,
    w: &WallsSpec,
    bx: &SimBox<V>,
) -> Result<Box<dyn Geometry<V>>, BuildError> {
    let l: Vec<f64> = (0..V::DIM).map(|a| bx.lengths().get(a)).collect();
    let random = RandomSource::new(s.seed);
    // The distance must be exact to the depth of the frozen layer.
    let reach = w.thickness + 1.0;
    Ok(match &w.geometry {
        GeometrySpec::Channel {
            width,
            centre,
            normal_axis,
        } => Box::new(Channel::new(
            *normal_axis,
            centre_or_middle(*centre, &l, *normal_axis),
            *width,
        )?),
        GeometrySpec::FractalChannel {
            width,
            hurst,
            rms,
            centre,
            spacing,
            min_aperture,
        } => {
            let c = FractalChannel::self_affine(
                l[0],
                ((l[0] / spacing).round() as usize).max(4),
                *hurst,
                *rms,
                centre_or_middle(*centre, &l, 1),
                *width,
                *min_aperture,
                reach,
                &random,
            )?;
            let (lo, hi) = c.extent();
            let needed = (lo - w.thickness, hi + w.thickness);
            if !bx.is_periodic(1) && (needed.0 < 0.0 || needed.1 > l[1]) {
                return Err(pm_walls::WallError::DoesNotFit {
                    what: "this realisation of the fractal walls with their frozen layer",
                    axis: 1,
                    needed: needed.1 - needed.0.min(0.0),
                    length: l[1],
                }
                .into());
            }
            Box::new(Extruded(c))
        }
        GeometrySpec::Fracture {
            width,
            centre,
            branches,
        } => {
            let branches: Vec<Branch> = branches
                .iter()
                .map(|b| Branch {
                    x: b.x,
                    width: b.width,
                    depth: b.depth,
                    side: match b.side {
                        SideSpec::Lower => Side::Lower,
                        SideSpec::Upper => Side::Upper,
                    },
                })
                .collect();
            Box::new(Extruded(Fracture::new(
                l[0],
                centre_or_middle(*centre, &l, 1),
                *width,
                &branches,
            )?))
        }
        GeometrySpec::Porous {
            porosity,
            min_radius,
            max_radius,
            gap,
            microfracture,
            attempts,
        } => {
            let plane = SimBox::new(
                DVec2::new(l[0], l[1]),
                [bx.is_periodic(0), bx.is_periodic(1), true],
            )?;
            let packing = Packing {
                porosity: *porosity,
                min_radius: *min_radius,
                max_radius: *max_radius,
                gap: *gap,
                fracture: microfracture.as_ref().map(|f| Microfracture {
                    along: f.along,
                    at: f.at,
                    width: f.width,
                }),
                attempts: *attempts,
            };
            Box::new(Extruded(PorousMedium::pack(plane, &packing, &random)?))
        }
    })
}

/// The fill to carve: `fill` itself, or, with `equilibrate` steps, the fill after that many
/// steps alone in the whole box (the scenario without its walls and without gravity),
/// wrapped into the box. The walls then have the fluid's structure as well as its density.
pub(super) fn equilibrated_fill<V: Vector>(
    c: &Checked,
    w: &WallsSpec,
    fill: Vec<V>,
) -> Result<Vec<V>, BuildError> {
    if w.equilibrate == 0 {
        return Ok(fill);
    }
    let mut scene = super::build_scene::<V>(&c.fill_alone())?;
    for _ in 0..w.equilibrate {
        scene.step().map_err(BuildError::Equilibration)?;
    }
    let p = scene.particles();
    let bx = scene.system.bx;
    Ok(p.slots_by_id()
        .iter()
        .map(|&k| bx.wrap(p.pos[k as usize]))
        .collect())
}

/// Carves the walls out of `fill`: frozen particles within `thickness` inside the solid,
/// fluid particles in the fluid region, the rest dropped.
pub(super) fn carve_walls<V: Vector>(
    s: &Scenario,
    w: &WallsSpec,
    bx: &SimBox<V>,
    fill: &[V],
) -> Result<Walled<V>, BuildError> {
    let g = geometry(s, w, bx)?;
    let carved = pm_walls::carve(&g, bx, fill, w.thickness)?;
    let fluid = match &w.fluid {
        FluidRegionSpec::Fill => carved.fluid,
        FluidRegionSpec::Drop { centre, radius } => {
            let c = V::from_fn(|a| centre[a]);
            carved
                .fluid
                .into_iter()
                .filter(|&x| bx.min_image(x - c).norm2() < radius * radius)
                .collect()
        }
        FluidRegionSpec::Block { lo, hi } => carved
            .fluid
            .into_iter()
            .filter(|&x| (0..V::DIM).all(|a| (lo[a]..hi[a]).contains(&x.get(a))))
            .collect(),
    };
    if fluid.is_empty() {
        return Err(BuildError::NoFluid {
            region: format!("{:?}", w.fluid),
        });
    }
    let bounce_back = BounceBack::new(g);
    Ok(Walled {
        fluid,
        wall: carved.wall,
        wall_species: species_index(s, &w.species),
        tally: bounce_back.tally(),
        bounce_back: Box::new(bounce_back),
    })
}
