//! Validation of the SPH parts of a scenario: the channel system, the SPH and body-force
//! interactions, and the time step against the SPH limits (refused above them with the
//! limit named, or chosen when the file leaves it out).

use super::{Problem, positive, problem, require};
use crate::interactions::sph::time_step_limits;
use crate::scenario::{EosSpec, InteractionSpec, Scenario, SphFluidSpec, SystemSpec};
use pmcore::{DVec2, DVec3};

/// The check that a species name is defined, reporting at the given field path.
type KnownSpecies<'a> = dyn Fn(&str, &[&str]) -> Result<(), Problem> + 'a;

/// Checks a channel system (`SystemSpec::Channel`).
pub(super) fn validate_channel(
    s: &Scenario,
    d: usize,
    known: &KnownSpecies,
) -> Result<(), Problem> {
    let SystemSpec::Channel {
        spacing,
        cells,
        species,
        wall_rows,
        walls,
    } = &s.system
    else {
        return Ok(());
    };
    positive(*spacing, &["system", "spacing"])?;
    require(
        cells.len() == d && cells.iter().all(|&c| c > 0),
        &["system", "cells"],
        format!("expected {d} positive lattice counts (one per axis)"),
    )?;
    require(
        *wall_rows > 0,
        &["system", "wall_rows"],
        "expected at least one wall row",
    )?;
    known(species, &["system", "species"])?;
    for w in [&walls.0, &walls.1] {
        known(&w.species, &["system", "walls", "species"])?;
        require(
            w.species != *species,
            &["system", "walls", "species"],
            format!(
                "wall species `{}` is also the fluid's; walls are frozen, give them a species of their own",
                w.species
            ),
        )?;
        if let Some(v) = &w.velocity {
            require(
                v.len() == d && v.iter().all(|x| x.is_finite()) && v[1] == 0.0,
                &["system", "walls", "velocity"],
                format!("expected {d} finite components with none across the channel (axis 1)"),
            )?;
        }
    }
    require(
        walls.0.species != walls.1.species,
        &["system", "walls", "species"],
        "the two walls need distinct species (each has its own surface)",
    )?;
    Ok(())
}

/// Checks a `ChannelFlow` analysis: the series it compares against describe a Newtonian
/// fluid in a `Channel` system driven by a body force along the channel (x) and the top
/// wall, so the scene must be one: an `Sph` entry for the channel's fluid, no interaction
/// but `Sph` and `Gravity`, the fluid's gravity along x only, the bottom wall at rest.
pub(super) fn validate_channel_flow(s: &Scenario) -> Result<(), Problem> {
    let at = ["analysis", "ChannelFlow"];
    let SystemSpec::Channel { species, walls, .. } = &s.system else {
        return Err(problem(
            &at,
            "compares a Channel system's flow with the Morris et al. series: use system: Channel(...)",
        ));
    };
    let has_fluid = s.interactions.iter().any(|i| match i {
        InteractionSpec::Sph { fluids, .. } => fluids.iter().any(|f| f.species == *species),
        _ => false,
    });
    require(
        has_fluid,
        &at,
        format!("the channel's fluid `{species}` needs an Sph entry (its viscosity and density)"),
    )?;
    for i in &s.interactions {
        match i {
            InteractionSpec::Sph { .. } => {}
            InteractionSpec::Gravity {
                acceleration,
                species: on,
            } => require(
                !on.contains(species) || acceleration.iter().skip(1).all(|&a| a == 0.0),
                &at,
                "the series know a body force along the channel (x) only; this Gravity has a component across it",
            )?,
            _ => {
                return Err(problem(
                    &at,
                    "the series describe a Newtonian fluid: the scene may have Sph and Gravity interactions only",
                ));
            }
        }
    }
    require(
        walls
            .0
            .velocity
            .as_ref()
            .is_none_or(|v| v.iter().all(|&x| x == 0.0)),
        &at,
        "the series have the bottom wall at rest: move the top wall instead",
    )
}

fn eos_values(e: &EosSpec) -> Vec<(&'static str, Option<f64>)> {
    match *e {
        EosSpec::IdealGas {
            density,
            sound_speed,
        } => vec![
            ("density", Some(density)),
            ("sound_speed", Some(sound_speed)),
        ],
        EosSpec::Tait {
            density,
            sound_speed,
            max_speed,
            gamma,
            ..
        } => vec![
            ("density", Some(density)),
            ("sound_speed", sound_speed),
            ("max_speed", max_speed),
            ("gamma", Some(gamma)),
        ],
        EosSpec::VanDerWaals { density, b, kt, .. } => {
            vec![("density", Some(density)), ("b", Some(b)), ("kt", Some(kt))]
        }
    }
}

/// A kernel support: positive, and below half the shortest periodic box edge.
fn kernel_support(support: f64, half_box: f64, at: &[&str]) -> Result<(), Problem> {
    positive(support, at)?;
    require(
        support < half_box,
        at,
        format!("{support} is not below half the shortest periodic box edge ({half_box:.4})"),
    )
}

/// Checks the `fluids` of the SPH interaction `section`: known species, viscosity, equation
/// of state, exactly one entry per species.
fn validate_fluids(
    s: &Scenario,
    section: &'static str,
    fluids: &[SphFluidSpec],
    known: &KnownSpecies,
) -> Result<(), Problem> {
    for f in fluids {
        known(&f.species, &["interactions", section, "fluids", "species"])?;
        require(
            f.viscosity.is_finite() && f.viscosity >= 0.0,
            &["interactions", section, "fluids", "viscosity"],
            format!("got {}, expected a dynamic viscosity >= 0", f.viscosity),
        )?;
        for (field, v) in eos_values(&f.eos) {
            if let Some(v) = v {
                positive(v, &["interactions", section, "fluids", "eos", field])?;
            }
        }
        if let EosSpec::Tait {
            sound_speed,
            max_speed,
            background,
            ..
        } = f.eos
        {
            require(
                sound_speed.is_some() != max_speed.is_some(),
                &["interactions", section, "fluids", "eos", "Tait"],
                "give exactly one of sound_speed and max_speed (c0 = 10 max_speed: Mach 0.1)",
            )?;
            require(
                background.is_finite() && background >= 0.0,
                &["interactions", section, "fluids", "eos", "background"],
                format!("got {background}, expected a pressure >= 0"),
            )?;
        }
        if let Err(e) = crate::interactions::sph::equation_of_state(&f.eos) {
            return Err(problem(
                &["interactions", section, "fluids", "eos"],
                e.to_string(),
            ));
        }
    }
    for sp in &s.species {
        let n = fluids.iter().filter(|f| f.species == sp.name).count();
        require(
            n == 1,
            &["interactions", section, "fluids"],
            format!(
                "species `{}` has {n} fluid entries; every species (walls too) needs exactly one",
                sp.name
            ),
        )?;
    }
    Ok(())
}

/// Checks an `Sph`, `SphPhaseField` or `SphVdwAttraction` interaction; other interactions
/// pass.
pub(super) fn validate_interaction(
    s: &Scenario,
    inter: &InteractionSpec,
    half_box: f64,
    known: &KnownSpecies,
) -> Result<(), Problem> {
    match inter {
        InteractionSpec::Sph {
            support,
            fluids,
            wall_beta_max,
            clumping,
            ..
        } => {
            let at = |f: &'static str| ["interactions", "Sph", f];
            kernel_support(*support, half_box, &at("support"))?;
            validate_fluids(s, "Sph", fluids, known)?;
            if let Some(b) = wall_beta_max {
                require(
                    b.is_finite() && *b >= 1.0,
                    &at("wall_beta_max"),
                    format!("got {b}, expected a number >= 1"),
                )?;
            }
            if let Some(c) = clumping {
                let at = |f: &'static str| ["interactions", "Sph", "clumping", f];
                positive(c.spacing, &at("spacing"))?;
                require(
                    c.fraction > 0.0 && c.fraction < 1.0,
                    &at("fraction"),
                    format!(
                        "got {}, expected a fraction of the spacing in (0, 1)",
                        c.fraction
                    ),
                )?;
                require(
                    c.every > 0,
                    &at("every"),
                    "expected a positive number of steps between checks",
                )?;
            }
            Ok(())
        }
        InteractionSpec::SphPhaseField {
            support,
            gradient_strength,
            fluids,
            ..
        } => {
            let at = |f: &'static str| ["interactions", "SphPhaseField", f];
            kernel_support(*support, half_box, &at("support"))?;
            require(
                gradient_strength.is_finite() && *gradient_strength >= 0.0,
                &at("gradient_strength"),
                format!(
                    "got {gradient_strength}, expected a gradient-energy strength k >= 0 (0: no capillary term)"
                ),
            )?;
            validate_fluids(s, "SphPhaseField", fluids, known)
        }
        InteractionSpec::SphVdwAttraction { a, support, .. } => {
            let at = |f: &'static str| ["interactions", "SphVdwAttraction", f];
            require(
                a.is_finite() && *a >= 0.0,
                &at("a"),
                format!("got {a}, expected an attraction >= 0"),
            )?;
            kernel_support(*support, half_box, &at("support"))
        }
        _ => Ok(()),
    }
}

/// Checks an SPH scene with a DPD thermostat (a `Dpd` interaction at `kt > 0` with friction:
/// thermal motion for the SPH fluid, so that its particles rearrange; fig. 9's thermal drop):
/// the Morris viscosity of the `Sph` fluids must then be 0, since it dissipates without the
/// matching noise and holds the kinetic temperature below the thermostat's (measured: 0.084
/// at `kt: 0.1` with `viscosity: 0.1`); the fluid's viscosity is the thermostat's (`gamma`).
pub(super) fn validate_thermostat(s: &Scenario) -> Result<(), Problem> {
    let thermostat = s.interactions.iter().find_map(|i| match i {
        InteractionSpec::Dpd { kt, pairs, .. }
            if *kt > 0.0 && pairs.iter().any(|p| p.gamma > 0.0) =>
        {
            Some(*kt)
        }
        _ => None,
    });
    let Some(kt) = thermostat else {
        return Ok(());
    };
    for i in &s.interactions {
        if let InteractionSpec::Sph { fluids, .. } = i {
            for f in fluids {
                require(
                    f.viscosity == 0.0,
                    &["interactions", "Sph", "fluids", "viscosity"],
                    format!(
                        "species `{}` has the Morris viscosity {} beside the Dpd thermostat at kt = {kt}: it dissipates without noise, so the fluid would run colder than kt; set it to 0 (the thermostat's gamma is the fluid's viscosity)",
                        f.species, f.viscosity
                    ),
                )?;
            }
        }
    }
    Ok(())
}

/// The time step of an SPH scene: a given `dt` is checked against the SPH limits (an error
/// names the limit); `SphVerlet` without `dt` gets the largest admissible one. Scenes
/// without SPH keep their `dt`.
pub(super) fn time_step(s: &Scenario, given: Option<f64>) -> Result<f64, Problem> {
    let index = |n: &str| {
        s.species
            .iter()
            .position(|sp| sp.name == n)
            .expect("validated species name") as u16
    };
    let limits = if s.dimension == 2 {
        time_step_limits::<DVec2>(s, index)
    } else {
        time_step_limits::<DVec3>(s, index)
    }
    .map_err(|e| problem(&["interactions", "Sph"], e.to_string()))?;
    match (limits, given) {
        (None, Some(dt)) => Ok(dt),
        (None, None) => Err(problem(
            &["integrator", "SphVerlet"],
            "SphVerlet without dt chooses it from the SPH limits, but there is no Sph interaction; give dt",
        )),
        (Some(l), Some(dt)) => l
            .check(dt)
            .map_err(|e| problem(&["integrator", "dt"], e.to_string())),
        (Some(l), None) => match silent_fluid(s) {
            Some((species, density)) => Err(problem(
                &["integrator", "SphVerlet"],
                format!(
                    "species `{species}` has no sound speed at its reference density {density} (a van der Waals fluid set up inside its spinodal), so the sound-speed (CFL) limit cannot be taken there; give dt (0.25 h / c with the sound speed of the densest phase)"
                ),
            )),
            None => Ok(l.max_dt()),
        },
    }
}

/// The first SPH fluid whose sound speed at its reference density is 0, and that density:
/// its sound-speed limit says nothing about the speeds the fluid will reach.
fn silent_fluid(s: &Scenario) -> Option<(String, f64)> {
    s.interactions.iter().find_map(|i| match i {
        InteractionSpec::Sph { fluids, .. } => fluids.iter().find_map(|f| {
            let eos = crate::interactions::sph::equation_of_state(&f.eos).ok()?;
            let rho0 = eos.reference_density();
            (eos.sound_speed(rho0) == 0.0).then(|| (f.species.clone(), rho0))
        }),
        _ => None,
    })
}
