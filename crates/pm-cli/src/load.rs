//! Reading and validating scenario files. A bad file gets one message with the file, line
//! and column, the field, and what was expected, rendered with the offending line by miette.

mod sph;

use crate::check_error::{CheckError, positive, problem, require};
use crate::interactions::{CheckedTerm, md};
use crate::scenario::{
    AnalysisSpec, IntegratorSpec, InteractionSpec, LatticeKind, ModifierSpec, Scenario, SystemSpec,
    VelocitySpec,
};
use miette::{Diagnostic, NamedSource, SourceSpan};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use thiserror::Error;

mod slab;
mod walls;

/// Why a scenario was refused.
#[derive(Debug, Error, Diagnostic)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The text is not a valid scenario (syntax, unknown or missing field, wrong type).
    #[error("{path}:{line}:{column}: {message}")]
    #[diagnostic(help("see docs/scenarios.md for the fields each section takes"))]
    Syntax {
        path: String,
        line: usize,
        column: usize,
        message: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("here")]
        span: SourceSpan,
    },
    /// The scenario parses but a value is physically or logically invalid.
    #[error("{path}:{line}:{column}: `{field}`: {problem}")]
    Invalid {
        path: String,
        line: usize,
        column: usize,
        field: String,
        problem: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("{problem}")]
        span: SourceSpan,
    },
}

/// A scenario that passed every check, with what the checks decided: the time step (given,
/// or chosen from the SPH limits). Only [`check`] makes one, so a `Checked` is valid; the
/// scenario inside is read-only (an edit goes through [`check`] again).
#[derive(Clone, Debug)]
pub struct Checked {
    scenario: Scenario,
    dt: f64,
    /// What the check of each interaction produced, in the scenario's order.
    terms: Vec<CheckedTerm>,
}

impl Checked {
    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The time step of the scene (the file's, or the largest the SPH limits admit).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// What the check of each interaction produced, in the scenario's order.
    pub(crate) fn terms(&self) -> &[CheckedTerm] {
        &self.terms
    }

    /// The scenario without its walls and its gravity, stepped by the same dt: the walls'
    /// fill run alone in the whole box before they are carved (`build::walls`).
    pub(crate) fn fill_alone(&self) -> Checked {
        let mut out = self.clone();
        out.scenario.walls = None;
        let keep: Vec<bool> = self
            .scenario
            .interactions
            .iter()
            .map(|i| !matches!(i, InteractionSpec::Gravity { .. }))
            .collect();
        let mut k = keep.iter();
        out.scenario
            .interactions
            .retain(|_| *k.next().unwrap_or(&true));
        let mut k = keep.iter();
        out.terms.retain(|_| *k.next().unwrap_or(&true));
        out
    }

    /// The same scenario with another seed (no check depends on the seed).
    pub fn with_seed(&self, seed: u64) -> Checked {
        let mut out = self.clone();
        out.scenario.seed = seed;
        out
    }
}

/// Checks every value of a scenario: the scene [`crate::build::build_scene`] makes of the
/// result holds only what the scenario names, with every value the engines accept.
pub fn check(s: &Scenario) -> Result<Checked, CheckError> {
    let (dt, terms) = validate(s)?;
    Ok(Checked {
        scenario: s.clone(),
        dt,
        terms,
    })
}

/// A parsed, checked scenario with its source text (kept for the output's metadata).
#[derive(Clone, Debug)]
pub struct Loaded {
    checked: Checked,
    /// The file's text.
    pub text: String,
    /// Where it came from.
    pub origin: String,
}

impl Loaded {
    /// The checked scenario.
    pub fn checked(&self) -> &Checked {
        &self.checked
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.checked.scenario
    }

    /// Changes the scenario in code (a sweep's variant of a loaded file, e.g. in `cargo
    /// xtask accuracy`) and checks the result as loading checks a file (the `SphVerlet` dt
    /// it leaves out is chosen again). On an error the loaded scenario is unchanged; the
    /// error names the field and the problem (there is no text to locate it in).
    pub fn edit(&mut self, change: impl FnOnce(&mut Scenario)) -> Result<(), CheckError> {
        let mut s = self.checked.scenario.clone();
        change(&mut s);
        self.checked = check(&s)?;
        Ok(())
    }
}

/// Reads, parses and checks a scenario file.
pub fn load_file(path: &Path) -> Result<Loaded, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        path: path.to_owned(),
        source,
    })?;
    load_str(&text, &path.display().to_string())
}

/// Parses and checks scenario text; `origin` names it in messages.
pub fn load_str(text: &str, origin: &str) -> Result<Loaded, ScenarioError> {
    let options =
        ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let scenario: Scenario = options.from_str(text).map_err(|e| {
        let (line, column) = (e.position.line, e.position.col);
        let offset = offset_of(text, line, column);
        let message = match field_before(text, offset) {
            Some(field) => format!("`{field}`: {}", e.code),
            None => e.code.to_string(),
        };
        ScenarioError::Syntax {
            path: origin.to_owned(),
            line,
            column,
            message,
            src: NamedSource::new(origin, text.to_owned()),
            span: offset.into(),
        }
    })?;
    let checked = check(&scenario).map_err(|p| {
        let offset = locate(text, &p.path);
        let (line, column) = line_col(text, offset);
        ScenarioError::Invalid {
            path: origin.to_owned(),
            line,
            column,
            field: p.path.join("."),
            problem: p.problem,
            src: NamedSource::new(origin, text.to_owned()),
            span: (offset, p.path.last().map_or(1, |s| s.len())).into(),
        }
    })?;
    Ok(Loaded {
        checked,
        text: text.to_owned(),
        origin: origin.to_owned(),
    })
}

fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + column.saturating_sub(1)).min(text.len())
}

/// The field whose value starts at `offset` (`name:` just before it on the same line).
fn field_before(text: &str, offset: usize) -> Option<&str> {
    let line_start = text[..offset].rfind('\n').map_or(0, |k| k + 1);
    let before = text[line_start..offset]
        .trim_end()
        .strip_suffix(':')?
        .trim_end();
    let start = before
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .map_or(0, |k| k + 1);
    let name = &before[start..];
    (!name.is_empty()).then_some(name)
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
    (line, column)
}

/// Finds the field path in the text: each segment is the next occurrence, after the
/// previous one, of the identifier followed by `:` or `(`; a segment `name[k]` then moves to
/// the `k`-th entry of the list that follows. Falls back to the last segment found (or the
/// file start).
fn locate(text: &str, path: &[String]) -> usize {
    let mut from = 0;
    for seg in path {
        let (name, index) = match seg.split_once('[') {
            Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (seg.as_str(), None),
        };
        let Some(at) = find_field(text, from, name) else {
            break;
        };
        from = at;
        if let Some(k) = index {
            match nth_entry(text, from, k) {
                Some(at) => from = at,
                None => break,
            }
        }
    }
    from
}

/// The next occurrence at or after `from` of the identifier `name` followed by `:` or `(`.
fn find_field(text: &str, from: usize, name: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let is_ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut search = from;
    while let Some(k) = text[search..].find(name) {
        let at = search + k;
        let end = at + name.len();
        let before_ok = at == 0 || !is_ident(bytes[at - 1]);
        let after = text[end..].trim_start();
        if before_ok && (after.starts_with(':') || after.starts_with('(')) {
            return Some(at);
        }
        search = end;
    }
    None
}

/// The start of entry `k` of the first list (`[...]`) opening after `from`, skipping strings
/// and `//` comments; `None` if the list has fewer entries.
fn nth_entry(text: &str, from: usize, k: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let open = from + text[from..].find('[')?;
    let (mut depth, mut count, mut i) = (0usize, 0usize, open);
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'"' {
            if depth == 1 && count == k {
                return Some(i);
            }
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
        } else if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
            i += text[i..].find('\n').unwrap_or(text.len() - i);
            continue;
        } else {
            if depth == 1 && count == k && !b.is_ascii_whitespace() && b != b',' && b != b']' {
                return Some(i);
            }
            match b {
                b'[' | b'(' | b'{' => depth += 1,
                b']' | b')' | b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        return None;
                    }
                }
                b',' if depth == 1 => count += 1,
                _ => {}
            }
        }
        i += 1;
    }
    None
}

type Problem = CheckError;

/// The edge of the unit cell of a `kind` lattice at number `density` in `dimension`
/// dimensions (fcc: 4 sites per cell in 3D, 2 in 2D; simple cubic: 1).
pub fn lattice_constant(kind: LatticeKind, density: f64, dimension: u8) -> f64 {
    let per_cell = match (kind, dimension) {
        (LatticeKind::Fcc, 3) => 4.0,
        (LatticeKind::Fcc, _) => 2.0,
        (LatticeKind::SimpleCubic, _) => 1.0,
    };
    (per_cell / density).powf(1.0 / f64::from(dimension))
}

/// Box edge lengths the scenario implies (the first `dimension` entries are used).
pub fn box_lengths(s: &Scenario) -> Vec<f64> {
    match &s.system {
        SystemSpec::Lattice {
            kind,
            density,
            cells,
            ..
        } => {
            let a0 = lattice_constant(*kind, *density, s.dimension);
            cells.iter().map(|&c| c as f64 * a0).collect()
        }
        SystemSpec::Random { lengths, .. }
        | SystemSpec::Ball { lengths, .. }
        | SystemSpec::Block { lengths, .. } => lengths.clone(),
        SystemSpec::Membrane {
            columns,
            rows,
            spacing,
            margin,
            ..
        } => crate::bonded::membrane_box(*columns, *rows, *spacing, *margin, s.dimension),
        SystemSpec::Channel {
            spacing,
            cells,
            wall_rows,
            ..
        } => cells
            .iter()
            .enumerate()
            .map(|(a, &c)| (c + if a == 1 { 2 * wall_rows } else { 0 }) as f64 * spacing)
            .collect(),
    }
}

fn periodic(s: &Scenario) -> [bool; 3] {
    match &s.system {
        SystemSpec::Lattice { periodic, .. }
        | SystemSpec::Random { periodic, .. }
        | SystemSpec::Ball { periodic, .. }
        | SystemSpec::Block { periodic, .. } => *periodic,
        SystemSpec::Membrane { .. } => [false; 3],
        SystemSpec::Channel { .. } => [true, false, true],
    }
}

/// Half the shortest periodic box edge (infinite without periodic axes).
fn half_box_of(s: &Scenario) -> f64 {
    let lengths = box_lengths(s);
    let per = periodic(s);
    (0..usize::from(s.dimension))
        .filter(|&a| per[a])
        .map(|a| 0.5 * lengths[a])
        .fold(f64::INFINITY, f64::min)
}

/// The bonded interactions: their values, and that bonds and bonded terms come together (a
/// `Membrane` needs exactly one `HookeanBonds`; bonded terms need a bonded system).
fn validate_bonds(s: &Scenario) -> Result<(), Problem> {
    let bonded = matches!(s.system, SystemSpec::Membrane { .. });
    let mut hookean = 0;
    for inter in &s.interactions {
        let section = match *inter {
            InteractionSpec::HookeanBonds { k, breaking_strain } => {
                hookean += 1;
                positive(k, &["interactions", "HookeanBonds", "k"])?;
                if let Some(strain) = breaking_strain {
                    positive(strain, &["interactions", "HookeanBonds", "breaking_strain"])?;
                }
                require(
                    hookean == 1,
                    &["interactions", "HookeanBonds"],
                    "HookeanBonds is given twice; a system's bonds have one stiffness",
                )?;
                "HookeanBonds"
            }
            InteractionSpec::BondedDpd { kt, gamma, cutoff } => {
                for (field, v, what) in
                    [("kt", kt, "a temperature"), ("gamma", gamma, "a friction")]
                {
                    require(
                        v.is_finite() && v >= 0.0,
                        &["interactions", "BondedDpd", field],
                        format!("got {v}, expected {what} >= 0"),
                    )?;
                }
                positive(cutoff, &["interactions", "BondedDpd", "cutoff"])?;
                "BondedDpd"
            }
            _ => continue,
        };
        require(
            bonded,
            &["interactions", section],
            "bonded interactions need a system with bonds (system: Membrane(..))",
        )?;
    }
    require(
        !bonded || hookean == 1,
        &["system"],
        "a Membrane's bonds need HookeanBonds(k, breaking_strain) among the interactions",
    )
}

/// The `system.lengths` of a box: `d` positive edges.
fn box_edges(lengths: &[f64], d: usize) -> Result<(), Problem> {
    require(
        lengths.len() == d,
        &["system", "lengths"],
        format!("got {} entries, expected {d} (one per axis)", lengths.len()),
    )?;
    for &l in lengths {
        positive(l, &["system", "lengths"])?;
    }
    Ok(())
}

/// Checks every value; returns the time step (given, or chosen from the SPH limits) and what
/// the check of each interaction produced.
fn validate(s: &Scenario) -> Result<(f64, Vec<CheckedTerm>), Problem> {
    let d = usize::from(s.dimension);
    require(
        d == 2 || d == 3,
        &["dimension"],
        format!("got {d}, expected 2 or 3"),
    )?;
    require(
        !s.species.is_empty(),
        &["species"],
        "expected at least one species",
    )?;
    let per = periodic(s);
    let mut names = BTreeSet::new();
    for sp in &s.species {
        require(
            names.insert(sp.name.as_str()),
            &["species", &sp.name],
            "species names must be unique",
        )?;
        positive(sp.mass, &["species", &sp.name, "mass"])?;
    }
    let known = |n: &str, path: &[&str]| {
        require(
            names.contains(n),
            path,
            format!(
                "unknown species `{n}`; defined: {}",
                names.iter().copied().collect::<Vec<_>>().join(", ")
            ),
        )
    };
    match &s.system {
        SystemSpec::Lattice {
            density,
            cells,
            species,
            ..
        } => {
            positive(*density, &["system", "density"])?;
            require(
                cells.len() == d,
                &["system", "cells"],
                format!("got {} entries, expected {d} (one per axis)", cells.len()),
            )?;
            require(
                cells.iter().all(|&c| c > 0),
                &["system", "cells"],
                "every axis needs at least one cell",
            )?;
            known(species, &["system", "species"])?;
        }
        SystemSpec::Random {
            lengths, species, ..
        }
        | SystemSpec::Ball {
            lengths, species, ..
        } => {
            match s.system {
                SystemSpec::Random { count, .. } => require(
                    count > 0,
                    &["system", "count"],
                    "expected at least one particle",
                )?,
                SystemSpec::Ball { density, .. } => positive(density, &["system", "density"])?,
                SystemSpec::Lattice { .. }
                | SystemSpec::Block { .. }
                | SystemSpec::Membrane { .. }
                | SystemSpec::Channel { .. } => {}
            }
            box_edges(lengths, d)?;
            known(species, &["system", "species"])?;
            if let SystemSpec::Ball {
                radius, stretch, ..
            } = s.system
            {
                positive(radius, &["system", "radius"])?;
                positive(stretch, &["system", "stretch"])?;
                // The longest semi-axis of the stretched ball.
                let widest = stretch.max(stretch.powf(-1.0 / (d as f64 - 1.0)));
                let smallest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
                require(
                    2.0 * radius * widest <= smallest,
                    &["system", "radius"],
                    format!(
                        "got {radius} (stretched to a semi-axis {}); the ball must fit in the box (at most {})",
                        radius * widest,
                        0.5 * smallest
                    ),
                )?;
            }
        }
        SystemSpec::Block {
            kind,
            density,
            cells,
            lengths,
            species,
            jitter,
            ..
        } => {
            positive(*density, &["system", "density"])?;
            require(
                cells.len() == d && cells.iter().all(|&c| c > 0),
                &["system", "cells"],
                format!("expected {d} positive cell counts (one per axis)"),
            )?;
            box_edges(lengths, d)?;
            let a0 = lattice_constant(*kind, *density, s.dimension);
            require(
                cells.iter().zip(lengths).all(|(&c, &l)| c as f64 * a0 <= l),
                &["system", "cells"],
                format!("the block of cells of edge {a0:.4} does not fit in the box {lengths:?}"),
            )?;
            require(
                jitter.is_finite() && (0.0..0.5).contains(jitter),
                &["system", "jitter"],
                format!("got {jitter}, expected a fraction of the spacing in [0, 0.5)"),
            )?;
            known(species, &["system", "species"])?;
        }
        SystemSpec::Membrane {
            columns,
            rows,
            spacing,
            margin,
            species,
        } => {
            for (field, count) in [("columns", columns), ("rows", rows)] {
                require(
                    *count >= 2,
                    &["system", field],
                    format!("got {count}, expected at least 2 (a sheet)"),
                )?;
            }
            positive(*spacing, &["system", "spacing"])?;
            require(
                margin.is_finite() && *margin >= 0.0,
                &["system", "margin"],
                format!("got {margin}, expected a length >= 0"),
            )?;
            known(species, &["system", "species"])?;
        }
        SystemSpec::Channel { .. } => sph::validate_channel(s, d, &known)?,
    }
    if let VelocitySpec::TaylorGreen { amplitude } = s.velocities {
        require(
            amplitude.is_finite() && per[0] && per[1],
            &["velocities", "TaylorGreen"],
            format!("amplitude {amplitude} must be finite and the box periodic along x and y"),
        )?;
    }
    for kind in ["Droplet", "PoreLiquid", "ChannelFlow", "Slab"] {
        require(
            s.analysis.iter().filter(|a| a.kind() == kind).count() <= 1,
            &["analysis"],
            format!("expected at most one {kind} analysis (their values would share names)"),
        )?;
    }
    for a in &s.analysis {
        let AnalysisSpec::Droplet {
            link,
            threshold,
            species,
            laplace,
        } = a
        else {
            match a {
                AnalysisSpec::ChannelFlow => sph::validate_channel_flow(s)?,
                _ => {
                    walls::validate_analysis(s, a, &known)?;
                    slab::validate_slab(s, a, &known)?;
                }
            }
            continue;
        };
        if *laplace
            && let Some(term) = s
                .interactions
                .iter()
                .find_map(crate::interactions::without_particle_virial)
        {
            return Err(problem(
                &["analysis", "Droplet", "laplace"],
                format!(
                    "the Laplace pressures need every force's virial per particle; `{term}` does not report one (pair forces and StrainField do)"
                ),
            ));
        }
        positive(*link, &["analysis", "Droplet", "link"])?;
        require(
            *link < half_box_of(s),
            &["analysis", "Droplet", "link"],
            format!("got {link}, expected less than half the shortest periodic edge"),
        )?;
        if let Some(t) = threshold {
            positive(*t, &["analysis", "Droplet", "threshold"])?;
        }
        for sp in species {
            known(sp, &["analysis", "Droplet", "species"])?;
        }
    }
    validate_bonds(s)?;
    if let VelocitySpec::MaxwellBoltzmann { kt } = s.velocities {
        require(
            kt.is_finite() && kt >= 0.0,
            &["velocities", "kt"],
            format!("got {kt}, expected a temperature >= 0"),
        )?;
    }
    let skin = s.integrator.skin();
    if let IntegratorSpec::GrootWarren { lambda, .. } = s.integrator {
        require(
            (0.0..=1.0).contains(&lambda),
            &["integrator", "lambda"],
            format!(
                "got {lambda}, expected a number in [0, 1] (0.5: velocity Verlet; 0.65: Groot and Warren)"
            ),
        )?;
    }
    let given_dt = s.integrator.given_dt();
    if let Some(dt) = given_dt {
        positive(dt, &["integrator", "dt"])?;
    }
    positive(skin, &["integrator", "skin"])?;
    let half_box = half_box_of(s);
    if let Some(w) = &s.walls {
        let lengths = box_lengths(s);
        walls::validate_walls(s, w, &lengths[..d], periodic(s), &known)?;
    }
    let mut terms = Vec::with_capacity(s.interactions.len());
    for (at, inter) in s.interactions.iter().enumerate() {
        if let Some(kernel) = md::check(s, at, inter, half_box) {
            terms.push(CheckedTerm::Md(kernel?));
            continue;
        }
        terms.push(CheckedTerm::FromSpec);
        if matches!(
            inter,
            InteractionSpec::HookeanBonds { .. } | InteractionSpec::BondedDpd { .. }
        ) {
            continue; // validate_bonds
        }
        if let InteractionSpec::Gravity {
            acceleration,
            species,
        } = inter
        {
            walls::validate_gravity(acceleration, species, d, &known)?;
            continue;
        }
        if let InteractionSpec::StrainField { strength, until } = *inter {
            require(
                strength.is_finite(),
                &["interactions", "StrainField", "strength"],
                format!("got {strength}, expected a finite strength"),
            )?;
            require(
                until.is_finite() && until >= 0.0,
                &["interactions", "StrainField", "until"],
                format!("got {until}, expected a time >= 0"),
            )?;
            continue;
        }
        if matches!(
            inter,
            InteractionSpec::Sph { .. }
                | InteractionSpec::SphVdwAttraction { .. }
                | InteractionSpec::SphPhaseField { .. }
        ) {
            sph::validate_interaction(s, inter, half_box, &known)?;
            continue;
        }
        if let InteractionSpec::ManyBodyDpd {
            a,
            b,
            cutoff,
            density_cutoff,
        } = *inter
        {
            for (field, v) in [("a", a), ("b", b)] {
                require(
                    v.is_finite(),
                    &["interactions", "ManyBodyDpd", field],
                    format!("got {v}, expected a finite strength"),
                )?;
            }
            for (field, v) in [("cutoff", cutoff), ("density_cutoff", density_cutoff)] {
                positive(v, &["interactions", "ManyBodyDpd", field])?;
                require(
                    v < half_box,
                    &["interactions", "ManyBodyDpd", field],
                    format!("{v} is not below half the shortest periodic box edge ({half_box:.4})"),
                )?;
            }
            continue;
        }
        let (section, pairs): (&str, Vec<(&(String, String), Vec<(&str, f64)>)>) = match inter {
            InteractionSpec::KernelAttraction { pairs, .. }
            | InteractionSpec::LinearAttraction { pairs } => {
                let section = if matches!(inter, InteractionSpec::LinearAttraction { .. }) {
                    "LinearAttraction"
                } else {
                    "KernelAttraction"
                };
                for p in pairs {
                    for (field, v) in [("s_r", p.s_r), ("s_a", p.s_a)] {
                        require(
                            v.is_finite(),
                            &["interactions", section, field],
                            format!("got {v}, expected a finite strength"),
                        )?;
                    }
                }
                (
                    section,
                    pairs
                        .iter()
                        .map(|p| (&p.species, vec![("r0_r", p.r0_r), ("r0_a", p.r0_a)]))
                        .collect(),
                )
            }
            InteractionSpec::SphPairwise { pairs } => {
                for p in pairs {
                    require(
                        p.strength.is_finite(),
                        &["interactions", "SphPairwise", "strength"],
                        format!("got {}, expected a finite strength", p.strength),
                    )?;
                }
                (
                    "SphPairwise",
                    pairs
                        .iter()
                        .map(|p| (&p.species, vec![("cutoff", p.cutoff)]))
                        .collect(),
                )
            }
            // Checked above (each branch ends in `continue`).
            InteractionSpec::LennardJones { .. }
            | InteractionSpec::SoftCosine { .. }
            | InteractionSpec::Morse { .. }
            | InteractionSpec::ManyBodyDpd { .. }
            | InteractionSpec::HookeanBonds { .. }
            | InteractionSpec::BondedDpd { .. }
            | InteractionSpec::Gravity { .. }
            | InteractionSpec::StrainField { .. }
            | InteractionSpec::Sph { .. }
            | InteractionSpec::SphVdwAttraction { .. }
            | InteractionSpec::SphPhaseField { .. } => continue,
            InteractionSpec::Dpd { kt, sigma, pairs } => {
                require(
                    kt.is_finite() && *kt >= 0.0,
                    &["interactions", "Dpd", "kt"],
                    format!("got {kt}, expected a temperature >= 0"),
                )?;
                for p in pairs {
                    require(
                        p.gamma.is_finite() && p.gamma >= 0.0,
                        &["interactions", "Dpd", "gamma"],
                        format!("got {}, expected a friction >= 0", p.gamma),
                    )?;
                    require(
                        p.a.is_finite(),
                        &["interactions", "Dpd", "a"],
                        format!(
                            "got {}, expected a finite strength (0: no conservative force)",
                            p.a
                        ),
                    )?;
                    let s2 = 2.0 * p.gamma * kt;
                    if let Some(sigma) = sigma {
                        require(
                            (sigma * sigma - s2).abs() <= 1e-12 * s2.max(f64::MIN_POSITIVE),
                            &["interactions", "Dpd", "sigma"],
                            format!(
                                "sigma = {sigma} contradicts sigma^2 = 2 gamma kT = {s2}; leave sigma out (it follows from gamma and kt)"
                            ),
                        )?;
                    }
                }
                (
                    "Dpd",
                    pairs
                        .iter()
                        .map(|p| (&p.species, vec![("cutoff", p.cutoff)]))
                        .collect(),
                )
            }
        };
        let mut seen = BTreeSet::new();
        for ((a, b), values) in &pairs {
            known(a, &["interactions", section, "species"])?;
            known(b, &["interactions", section, "species"])?;
            let key = if a <= b {
                (a.as_str(), b.as_str())
            } else {
                (b.as_str(), a.as_str())
            };
            require(
                seen.insert(key),
                &["interactions", section, "species"],
                format!("pair ({a}, {b}) is listed twice"),
            )?;
            for &(field, v) in values {
                positive(v, &["interactions", section, field])?;
            }
            // The pair's range: its cutoff, or the larger of its two kernel supports.
            let (range_field, rc) = values
                .iter()
                .filter(|(f, _)| matches!(*f, "cutoff" | "r0_r" | "r0_a"))
                .fold(
                    ("cutoff", 0.0),
                    |m, &(f, v)| if v > m.1 { (f, v) } else { m },
                );
            require(
                rc < half_box,
                &["interactions", section, range_field],
                format!(
                    "cutoff {rc} is not below half the shortest periodic box edge ({half_box:.4}); enlarge the box or shorten the cutoff"
                ),
            )?;
        }
        let n = names.len();
        require(
            seen.len() == n * (n + 1) / 2,
            &["interactions", section, "pairs"],
            format!(
                "{} of the {} species pairs are given; list every pair",
                seen.len(),
                n * (n + 1) / 2
            ),
        )?;
    }
    sph::validate_thermostat(s)?;
    let dt = sph::time_step(s, given_dt)?;
    for m in &s.modifiers {
        match *m {
            ModifierSpec::Andersen { kt, nu } => {
                positive(kt, &["modifiers", "Andersen", "kt"])?;
                positive(nu, &["modifiers", "Andersen", "nu"])?;
                require(
                    nu * dt <= 1.0,
                    &["modifiers", "Andersen", "nu"],
                    format!("nu * dt = {} must not exceed 1", nu * dt),
                )?;
            }
            ModifierSpec::Berendsen { kt, tau } => {
                positive(kt, &["modifiers", "Berendsen", "kt"])?;
                positive(tau, &["modifiers", "Berendsen", "tau"])?;
            }
            ModifierSpec::NoseHoover { kt, tau, chain } => {
                positive(kt, &["modifiers", "NoseHoover", "kt"])?;
                positive(tau, &["modifiers", "NoseHoover", "tau"])?;
                require(
                    chain >= 1,
                    &["modifiers", "NoseHoover", "chain"],
                    "expected at least one thermostat in the chain",
                )?;
            }
            ModifierSpec::LoweAndersen { kt, rate, cutoff } => {
                positive(kt, &["modifiers", "LoweAndersen", "kt"])?;
                positive(rate, &["modifiers", "LoweAndersen", "rate"])?;
                positive(cutoff, &["modifiers", "LoweAndersen", "cutoff"])?;
                require(
                    rate * dt <= 1.0,
                    &["modifiers", "LoweAndersen", "rate"],
                    format!("rate * dt = {} must not exceed 1", rate * dt),
                )?;
                require(
                    cutoff < half_box,
                    &["modifiers", "LoweAndersen", "cutoff"],
                    format!(
                        "cutoff {cutoff} is not below half the shortest periodic box edge ({half_box:.4})"
                    ),
                )?;
            }
            ModifierSpec::Deform {
                at,
                stretch,
                within,
            } => {
                let end = s.run.steps as f64 * dt;
                require(
                    at.is_finite() && (0.0..end).contains(&at),
                    &["modifiers", "Deform", "at"],
                    format!("got {at}, expected a time within the run [0, {end})"),
                )?;
                positive(stretch, &["modifiers", "Deform", "stretch"])?;
                positive(within, &["modifiers", "Deform", "within"])?;
                require(
                    within < half_box,
                    &["modifiers", "Deform", "within"],
                    format!(
                        "within {within} is not below half the shortest periodic box edge ({half_box:.4})"
                    ),
                )?;
            }
            ModifierSpec::Brownian {
                kt,
                gamma,
                ref fluid_velocity,
            } => {
                positive(kt, &["modifiers", "Brownian", "kt"])?;
                positive(gamma, &["modifiers", "Brownian", "gamma"])?;
                match fluid_velocity {
                    Some(crate::scenario::FluidVelocitySpec::Uniform(v)) => require(
                        v.len() == d,
                        &["modifiers", "Brownian", "fluid_velocity"],
                        format!("got {} components, expected {d}", v.len()),
                    )?,
                    Some(crate::scenario::FluidVelocitySpec::Shear {
                        flow_axis,
                        gradient_axis,
                        ..
                    }) => require(
                        *flow_axis < d && *gradient_axis < d && flow_axis != gradient_axis,
                        &["modifiers", "Brownian", "fluid_velocity"],
                        format!("flow and gradient axes must differ and be below {d}"),
                    )?,
                    None => {}
                }
            }
        }
    }
    let r = &s.run;
    require(r.steps > 0, &["run", "steps"], "expected at least one step")?;
    require(
        r.sample_every > 0,
        &["run", "sample_every"],
        "expected a positive sampling interval",
    )?;
    require(
        r.equilibration < r.steps,
        &["run", "equilibration"],
        format!(
            "equilibration {} must be shorter than the run ({} steps)",
            r.equilibration, r.steps
        ),
    )?;
    if let Some(short) = r.regress {
        require(
            short.steps > 0 && short.equilibration < short.steps,
            &["run", "regress"],
            "expected 0 <= equilibration < steps",
        )?;
    }
    Ok((dt, terms))
}
