//! [`TrajectoryMeta`]: what a picture of a frame needs besides the frame, stored as keys of
//! the `"scenario"` metadata record beside the caller's own.
//!
//! | key | value |
//! |-----|-------|
//! | `dimension` ([`DIMENSION`]) | `2` or `3` |
//! | `box` ([`BOX`]) | the box lengths, `[Lx, Ly(, Lz)]` (Rust's `{:?}` of the list; the box spans `[0, L)` on every axis) |
//! | `species` ([`SPECIES`]) | the species names in index order, a JSON array: `["fluid", "wall"]` |
//! | `frozen_ids` ([`FROZEN_IDS`]) | the frozen particles (walls) as half-open id ranges `[start, end)`, `start < end`, a JSON array: `[[0, 120], [400, 410]]` |
//!
//! Frames list particles by id, so a particle's id is its index in every frame.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use pmcore::{Particles, Vector};

use crate::IoError;

/// Metadata key of the dimension.
pub const DIMENSION: &str = "dimension";
/// Metadata key of the box lengths.
pub const BOX: &str = "box";
/// Metadata key of the species names.
pub const SPECIES: &str = "species";
/// Metadata key of the frozen particle ranges.
pub const FROZEN_IDS: &str = "frozen_ids";

/// The scene a trajectory's frames show: dimension, box, species names, frozen particles.
///
/// Written with [`crate::TrajectoryWriter::create_with_meta`], read back parsed as
/// [`crate::Trajectory::meta`]. A file written without it (or by an older writer) reads back
/// with the fields absent or empty; a present but malformed value is an
/// [`IoError::BadMetadata`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrajectoryMeta {
    /// 2 or 3 (`None`: not recorded).
    pub dimension: Option<usize>,
    /// The box lengths, one per axis, finite and positive (`None`: not recorded).
    pub box_lengths: Option<Vec<f64>>,
    /// Species names by species index (empty: not recorded).
    pub species: Vec<String>,
    /// Ids of the frozen particles as ascending half-open ranges (empty: none, or not
    /// recorded).
    pub frozen_ids: Vec<Range<u32>>,
}

impl TrajectoryMeta {
    /// The metadata of a scene: its dimension, `box_lengths` (the box spans `[0, L)`), the
    /// species table of `particles` and the ids of its frozen particles, merged into
    /// ranges.
    pub fn of<V: Vector>(particles: &Particles<V>, box_lengths: &[f64]) -> Self {
        let mut frozen: Vec<u32> = (0..particles.len())
            .filter(|&s| particles.frozen[s])
            .map(|s| particles.id[s])
            .collect();
        frozen.sort_unstable();
        let mut frozen_ids: Vec<Range<u32>> = Vec::new();
        for id in frozen {
            match frozen_ids.last_mut() {
                Some(last) if last.end == id => last.end = id + 1,
                _ => frozen_ids.push(id..id + 1),
            }
        }
        Self {
            dimension: Some(V::DIM),
            box_lengths: Some(box_lengths.to_vec()),
            species: particles
                .species_table()
                .iter()
                .map(|s| s.name.clone())
                .collect(),
            frozen_ids,
        }
    }

    /// The key/values this metadata is stored as (dimension and box only when recorded).
    pub fn entries(&self) -> Vec<(&'static str, String)> {
        let mut entries = Vec::with_capacity(4);
        if let Some(d) = self.dimension {
            entries.push((DIMENSION, d.to_string()));
        }
        if let Some(l) = &self.box_lengths {
            entries.push((BOX, format!("{l:?}")));
        }
        entries.push((
            SPECIES,
            serde_json::to_string(&self.species).expect("a list of strings serialises"),
        ));
        let ranges: Vec<[u32; 2]> = self.frozen_ids.iter().map(|r| [r.start, r.end]).collect();
        entries.push((
            FROZEN_IDS,
            serde_json::to_string(&ranges).expect("a list of pairs serialises"),
        ));
        entries
    }

    /// Parses the keys of a metadata record of the file at `path` (absent keys give absent
    /// or empty fields).
    pub(crate) fn parse(metadata: &BTreeMap<String, String>, path: &Path) -> Result<Self, IoError> {
        let bad = |key: &'static str, expected: &'static str| IoError::BadMetadata {
            path: path.to_owned(),
            key,
            value: metadata[key].clone(),
            expected,
        };
        let dimension = match metadata.get(DIMENSION) {
            None => None,
            Some(text) => Some(
                text.trim()
                    .parse()
                    .ok()
                    .filter(|d| (2..=3).contains(d))
                    .ok_or_else(|| bad(DIMENSION, "2 or 3"))?,
            ),
        };
        let box_lengths = match metadata.get(BOX) {
            None => None,
            Some(text) => {
                let expected = "a list of 2 or 3 finite positive lengths, e.g. [10.0, 10.0]";
                let lengths = parse_lengths(text)
                    .filter(|l| {
                        (2..=3).contains(&l.len()) && l.iter().all(|x| x.is_finite() && *x > 0.0)
                    })
                    .ok_or_else(|| bad(BOX, expected))?;
                if dimension.is_some_and(|d| d != lengths.len()) {
                    return Err(bad(BOX, "one length per axis of the recorded dimension"));
                }
                Some(lengths)
            }
        };
        let species = match metadata.get(SPECIES) {
            None => Vec::new(),
            Some(text) => serde_json::from_str(text)
                .map_err(|_| bad(SPECIES, "a JSON array of names, e.g. [\"fluid\", \"wall\"]"))?,
        };
        let frozen_ids = match metadata.get(FROZEN_IDS) {
            None => Vec::new(),
            Some(text) => {
                let expected = "a JSON array of id ranges [start, end) with start < end, e.g. [[0, 120], [400, 410]]";
                let pairs: Vec<[u32; 2]> =
                    serde_json::from_str(text).map_err(|_| bad(FROZEN_IDS, expected))?;
                if pairs.iter().any(|[a, b]| a >= b) {
                    return Err(bad(FROZEN_IDS, expected));
                }
                pairs.into_iter().map(|[a, b]| a..b).collect()
            }
        };
        Ok(Self {
            dimension,
            box_lengths,
            species,
            frozen_ids,
        })
    }
}

/// `[a, b, ..]` as numbers, if it is such a list.
fn parse_lengths(text: &str) -> Option<Vec<f64>> {
    let inner = text.trim().strip_prefix('[')?.strip_suffix(']')?;
    inner.split(',').map(|x| x.trim().parse().ok()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use pmcore::{DVec2, Species};

    fn parse(pairs: &[(&str, &str)]) -> Result<TrajectoryMeta, IoError> {
        let map = pairs
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        TrajectoryMeta::parse(&map, Path::new("t.mcap"))
    }

    #[test]
    fn frozen_ids_are_written_as_ranges_and_read_back() {
        let n = 10;
        let species = vec![Species {
            name: "wall".into(),
            mass: 1.0,
        }];
        let mut p = Particles::new(
            species,
            vec![DVec2::ZERO; n],
            vec![DVec2::ZERO; n],
            vec![0; n],
        )
        .unwrap();
        for i in [0, 1, 2, 5, 8, 9] {
            p.frozen[i] = true;
        }
        let meta = TrajectoryMeta::of(&p, &[10.0, 2.5]);
        let entries = meta.entries();
        assert_eq!(
            entries,
            vec![
                (DIMENSION, "2".to_owned()),
                (BOX, "[10.0, 2.5]".to_owned()),
                (SPECIES, r#"["wall"]"#.to_owned()),
                (FROZEN_IDS, "[[0,3],[5,6],[8,10]]".to_owned()),
            ]
        );
        let back = parse(
            &entries
                .iter()
                .map(|(k, v)| (*k, v.as_str()))
                .collect::<Vec<_>>(),
        );
        assert_eq!(back.unwrap(), meta);
    }

    #[test]
    fn box_lengths_read_the_debug_list() {
        let text = format!("{:?}", vec![10.0, 1e-5, 2.5e20]);
        assert_eq!(
            parse(&[(BOX, &text)]).unwrap().box_lengths,
            Some(vec![10.0, 1e-5, 2.5e20])
        );
        assert_eq!(parse(&[]).unwrap(), TrajectoryMeta::default());
    }

    #[test]
    fn malformed_values_are_errors_naming_the_key() {
        let key_of = |pairs: &[(&str, &str)]| match parse(pairs) {
            Err(IoError::BadMetadata { key, .. }) => key,
            other => panic!("{pairs:?}: expected BadMetadata, got {other:?}"),
        };
        assert_eq!(key_of(&[(FROZEN_IDS, "[[5,2]]")]), FROZEN_IDS);
        assert_eq!(key_of(&[(FROZEN_IDS, "[[3,3]]")]), FROZEN_IDS);
        assert_eq!(key_of(&[(FROZEN_IDS, "5-2")]), FROZEN_IDS);
        assert_eq!(key_of(&[(FROZEN_IDS, "[[-1,2]]")]), FROZEN_IDS);
        assert_eq!(key_of(&[(SPECIES, "fluid")]), SPECIES);
        assert_eq!(key_of(&[(DIMENSION, "4")]), DIMENSION);
        assert_eq!(key_of(&[(BOX, "[1.0]")]), BOX);
        assert_eq!(key_of(&[(BOX, "[1.0, -2.0]")]), BOX);
        assert_eq!(key_of(&[(BOX, "[1.0, NaN]")]), BOX);
        assert_eq!(key_of(&[(DIMENSION, "3"), (BOX, "[1.0, 2.0]")]), BOX);
        let err = parse(&[(FROZEN_IDS, "[[5,2]]")]).unwrap_err().to_string();
        assert!(
            err.contains("frozen_ids") && err.contains("[[5,2]]"),
            "{err}"
        );
    }
}
