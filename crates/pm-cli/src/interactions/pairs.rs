//! The rules a species-pair list obeys as the file gives it, whatever the potential: each
//! pair names known species, is listed once, every pair is listed, and its range is below half
//! the shortest periodic box edge. The engines take the pairs in upper-triangle order
//! (`pmcore::PairTable`); a [`PairList`] keeps which file entry each table slot came from, so
//! an engine's error about a pair names the entry in the file.

use crate::check_error::CheckError;
use crate::scenario::Scenario;

/// One entry of a pair list as the file gives it: its species and its range.
pub(crate) struct PairEntry<'a> {
    species: &'a (String, String),
    range_field: &'static str,
    range: f64,
}

impl<'a> PairEntry<'a> {
    /// An entry of `species` whose range is its field `range_field` of value `range`.
    pub(crate) fn new(
        species: &'a (String, String),
        range_field: &'static str,
        range: f64,
    ) -> Self {
        Self {
            species,
            range_field,
            range,
        }
    }
}

/// A checked pair list of `interactions[at]`, variant `section`.
pub(crate) struct PairList {
    at: usize,
    section: &'static str,
    /// The file index of the entry of each table slot `(0,0), (0,1), .., (1,1), ..`.
    order: Vec<usize>,
}

impl PairList {
    /// Checks the file's rules on `entries` (the pairs of `interactions[at]`, in file order).
    pub(crate) fn check<'a>(
        s: &Scenario,
        at: usize,
        section: &'static str,
        entries: impl IntoIterator<Item = PairEntry<'a>>,
        half_box: f64,
    ) -> Result<Self, CheckError> {
        let n = s.species.len();
        let mut list = Self {
            at,
            section,
            order: Vec::new(),
        };
        let mut slot_of = vec![None; n * (n + 1) / 2];
        for (k, e) in entries.into_iter().enumerate() {
            let index = |name: &str| {
                s.species
                    .iter()
                    .position(|sp| sp.name == name)
                    .ok_or_else(|| {
                        list.entry(
                            k,
                            "species",
                            format!(
                                "unknown species `{name}`; defined: {}",
                                s.species
                                    .iter()
                                    .map(|sp| sp.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })
            };
            let (a, b) = (index(&e.species.0)?, index(&e.species.1)?);
            let (a, b) = (a.min(b), a.max(b));
            let slot = a * n - a * (a + 1) / 2 + b;
            if slot_of[slot].replace(k).is_some() {
                let (x, y) = e.species;
                return Err(list.entry(k, "species", format!("pair ({x}, {y}) is listed twice")));
            }
            if e.range.is_nan() || e.range >= half_box {
                return Err(list.entry(
                    k,
                    e.range_field,
                    format!(
                        "cutoff {} is not below half the shortest periodic box edge ({half_box:.4}); enlarge the box or shorten the cutoff",
                        e.range
                    ),
                ));
            }
        }
        let given = slot_of.iter().flatten().count();
        list.order = slot_of.into_iter().flatten().collect();
        if given < n * (n + 1) / 2 {
            return Err(list.whole(format!(
                "{given} of the {} species pairs are given; list every pair",
                n * (n + 1) / 2
            )));
        }
        Ok(list)
    }

    /// The parameters of the file's entries `pairs` in table order.
    pub(crate) fn in_table_order<P, T>(&self, pairs: &[P], param: impl Fn(&P) -> T) -> Vec<T> {
        self.order.iter().map(|&k| param(&pairs[k])).collect()
    }

    /// A problem with `field` of the pair in table slot `slot`.
    pub(crate) fn field(&self, slot: usize, field: &str, problem: String) -> CheckError {
        self.entry(
            self.order.get(slot).copied().unwrap_or(slot),
            field,
            problem,
        )
    }

    /// A problem with `field` of the file's entry `k`.
    fn entry(&self, k: usize, field: &str, problem: String) -> CheckError {
        CheckError {
            path: vec![
                format!("interactions[{}]", self.at),
                self.section.to_owned(),
                format!("pairs[{k}]"),
                field.to_owned(),
            ],
            problem,
        }
    }

    /// A problem with the whole list.
    pub(crate) fn whole(&self, problem: String) -> CheckError {
        CheckError {
            path: vec![
                format!("interactions[{}]", self.at),
                self.section.to_owned(),
                "pairs".to_owned(),
            ],
            problem,
        }
    }
}
