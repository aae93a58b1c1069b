//! The SPH parts of a scene: the fluid term with its equations of state, the channel of
//! frozen wall rows, and the time-step limits the loader checks `dt` against.

use super::kernel_kind;
use crate::scenario::SphFluidSpec;
use crate::scenario::{
    DensityFormSpec, EosSpec, InteractionSpec, KernelKindSpec, Scenario, SystemSpec,
};
use pm_sph::{
    ClumpingGuard, DEFAULT_BETA_MAX, DensityForm, EquationOfState, IdealGas, PhaseField, Sph,
    SphError, SphSpecies, Tait, TimeStepLimits, VanDerWaals, VdwAttraction, WallPlane,
};
use pmcore::{Kernel, SimBox, Vector};

/// The equation of state of a scenario entry.
pub(crate) fn equation_of_state(e: &EosSpec) -> Result<Box<dyn EquationOfState>, SphError> {
    Ok(match *e {
        EosSpec::IdealGas {
            density,
            sound_speed,
        } => Box::new(IdealGas::new(sound_speed, density)?),
        EosSpec::Tait {
            density,
            sound_speed,
            max_speed,
            gamma,
            background,
        } => Box::new(match (sound_speed, max_speed) {
            (Some(c0), None) => Tait::new(density, c0, gamma, background)?,
            (None, Some(v)) => Tait::for_max_speed(density, v, gamma, background)?,
            _ => {
                return Err(SphError::OutOfRange {
                    what: "Tait sound_speed / max_speed",
                    value: f64::NAN,
                    expected: "exactly one of sound_speed and max_speed",
                });
            }
        }),
        EosSpec::VanDerWaals { density, a, b, kt } => {
            Box::new(VanDerWaals::new(a, b, kt, density)?)
        }
    })
}

/// The wall surfaces of a channel system (bottom, top), as `(point on axis 1, normal sign)`.
fn channel_walls(s: &Scenario) -> Option<[(String, f64, f64); 2]> {
    match &s.system {
        SystemSpec::Channel {
            spacing,
            cells,
            wall_rows,
            walls,
            ..
        } => {
            let bottom = *wall_rows as f64 * spacing;
            let top = bottom + cells[1] as f64 * spacing;
            Some([
                (walls.0.species.clone(), bottom, 1.0),
                (walls.1.species.clone(), top, -1.0),
            ])
        }
        _ => None,
    }
}

pub(crate) fn density_form(d: DensityFormSpec) -> DensityForm {
    match d {
        DensityFormSpec::Mass => DensityForm::Mass,
        DensityFormSpec::Number => DensityForm::Number,
    }
}

pub(crate) fn smoothing_kernel<V: Vector>(
    kind: KernelKindSpec,
    support: f64,
) -> Result<Kernel, SphError> {
    Kernel::new(kernel_kind(kind), support, V::DIM).map_err(|_| SphError::OutOfRange {
        what: "SPH kernel support",
        value: support,
        expected: "a positive finite radius",
    })
}

/// The van der Waals attraction of `inter` (an `InteractionSpec::SphVdwAttraction`).
pub(crate) fn vdw_attraction<V: Vector>(
    s: &Scenario,
    inter: &InteractionSpec,
) -> Result<VdwAttraction, SphError> {
    let InteractionSpec::SphVdwAttraction {
        a,
        kernel: kind,
        support,
        density,
    } = inter
    else {
        unreachable!("called for van der Waals attractions only");
    };
    let masses: Vec<f64> = s.species.iter().map(|sp| sp.mass).collect();
    VdwAttraction::new(
        *a,
        smoothing_kernel::<V>(*kind, *support)?,
        &masses,
        density_form(*density),
    )
}

/// The SPH term of `inter` (an `InteractionSpec::Sph`), with the Morris wall treatment on
/// the walls of a channel system.
pub(crate) fn sph_term<V: Vector>(
    s: &Scenario,
    inter: &InteractionSpec,
    species_index: impl Fn(&str) -> u16,
) -> Result<Sph<V>, SphError> {
    let InteractionSpec::Sph {
        kernel,
        support,
        density,
        fluids,
        wall_beta_max,
        ..
    } = inter
    else {
        unreachable!("called for SPH interactions only");
    };
    let kernel = smoothing_kernel::<V>(*kernel, *support)?;
    let form = density_form(*density);
    let species = fluid_species(s, fluids)?;
    let beta_max = wall_beta_max.unwrap_or(DEFAULT_BETA_MAX);
    let walls = channel_walls(s)
        .into_iter()
        .flatten()
        .map(|(name, y, sign)| WallPlane {
            species: species_index(&name),
            point: V::from_fn(|a| if a == 1 { y } else { 0.0 }),
            normal: V::from_fn(|a| if a == 1 { sign } else { 0.0 }),
            beta_max,
        })
        .collect();
    Sph::new(kernel, form, species, walls)
}

/// The fluid of every species of the scene, in species order, from the `fluids` entries.
pub(crate) fn fluid_species(
    s: &Scenario,
    fluids: &[SphFluidSpec],
) -> Result<Vec<SphSpecies>, SphError> {
    s.species
        .iter()
        .map(|sp| {
            let f = fluids
                .iter()
                .find(|f| f.species == sp.name)
                .expect("validated: every species has a fluid entry");
            Ok(SphSpecies {
                eos: equation_of_state(&f.eos)?,
                viscosity: f.viscosity,
            })
        })
        .collect()
}

/// The clumping guards the SPH interactions of the scenario ask for, in the box `bx`.
pub(crate) fn clumping_guards<V: Vector>(
    s: &Scenario,
    bx: &SimBox<V>,
) -> Result<Vec<ClumpingGuard<V>>, SphError> {
    s.interactions
        .iter()
        .filter_map(|i| match i {
            InteractionSpec::Sph {
                clumping: Some(c), ..
            } => Some(ClumpingGuard::new(*bx, c.spacing, c.fraction, c.every)),
            _ => None,
        })
        .collect()
}

/// The phase-field term of `inter` (an `InteractionSpec::SphPhaseField`).
pub(crate) fn phase_field_term<V: Vector>(
    s: &Scenario,
    inter: &InteractionSpec,
) -> Result<PhaseField<V>, SphError> {
    let InteractionSpec::SphPhaseField {
        kernel,
        support,
        gradient_strength,
        fluids,
    } = inter
    else {
        unreachable!("called for phase-field interactions only");
    };
    PhaseField::new(
        smoothing_kernel::<V>(*kernel, *support)?,
        fluid_species(s, fluids)?,
        *gradient_strength,
    )
}

/// The tightest time-step limits over the SPH interactions of the scenario (with the
/// largest body acceleration), or `None` without SPH.
pub(crate) fn time_step_limits<V: Vector>(
    s: &Scenario,
    species_index: impl Fn(&str) -> u16 + Copy,
) -> Result<Option<TimeStepLimits>, SphError> {
    let g = s
        .interactions
        .iter()
        .filter_map(|i| match i {
            InteractionSpec::Gravity { acceleration, .. } => {
                Some(acceleration.iter().map(|x| x * x).sum::<f64>().sqrt())
            }
            _ => None,
        })
        .fold(0.0, f64::max);
    let mut best: Option<TimeStepLimits> = None;
    for inter in &s.interactions {
        let l = match inter {
            InteractionSpec::Sph { .. } => {
                sph_term::<V>(s, inter, species_index)?.time_step_limits(g)
            }
            InteractionSpec::SphPhaseField { .. } => {
                phase_field_term::<V>(s, inter)?.time_step_limits(g)
            }
            _ => continue,
        };
        if best.is_none_or(|b| l.max_dt() < b.max_dt()) {
            best = Some(l);
        }
    }
    Ok(best)
}

/// The particles of a channel system: positions, species, frozen flags and velocities (the
/// walls' prescribed ones; the fluid's from `fluid_velocity`).
pub(crate) struct ChannelLayout<V: Vector> {
    pub pos: Vec<V>,
    pub species: Vec<u16>,
    pub frozen: Vec<bool>,
    pub wall_velocity: Vec<Option<V>>,
}

/// Lays out a channel: rows across axis 1, bottom wall rows, fluid rows, top wall rows.
pub(crate) fn channel_layout<V: Vector>(
    s: &Scenario,
    species_index: impl Fn(&str) -> u16,
) -> ChannelLayout<V> {
    let SystemSpec::Channel {
        spacing,
        cells,
        species,
        wall_rows,
        walls,
    } = &s.system
    else {
        unreachable!("called for channel systems only");
    };
    let rows = cells[1] + 2 * wall_rows;
    let lattice_cells = [cells[0], rows, cells.get(2).copied().unwrap_or(1)];
    let pos: Vec<V> = pmcore::lattice::simple_cubic(lattice_cells, *spacing);
    let velocity = |v: &Option<Vec<f64>>| V::from_fn(|a| v.as_ref().map_or(0.0, |v| v[a]));
    let (fluid, bottom, top) = (
        species_index(species),
        species_index(&walls.0.species),
        species_index(&walls.1.species),
    );
    let (v_bottom, v_top) = (velocity(&walls.0.velocity), velocity(&walls.1.velocity));
    let mut out = ChannelLayout {
        species: Vec::with_capacity(pos.len()),
        frozen: Vec::with_capacity(pos.len()),
        wall_velocity: Vec::with_capacity(pos.len()),
        pos,
    };
    for x in &out.pos {
        let row = (x.get(1) / spacing).floor() as usize;
        let (sp, v) = if row < *wall_rows {
            (bottom, Some(v_bottom))
        } else if row < wall_rows + cells[1] {
            (fluid, None)
        } else {
            (top, Some(v_top))
        };
        out.species.push(sp);
        out.frozen.push(v.is_some());
        out.wall_velocity.push(v);
    }
    out
}
