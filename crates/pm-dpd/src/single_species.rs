//! One-species DPD in one call: HOOMD-blue's `md.pair.DPD(nlist, kT, default_r_cut=rc)`
//! with `params[('A', 'A')] = dict(A=a, gamma=gamma)`.

use crate::{Dpd, DpdError, DpdPair};

impl Dpd {
    /// The standard DPD forces of a one-species fluid: repulsion `a`, friction `gamma`,
    /// temperature `kt` and cutoff `rc`, with `sigma = sqrt(2 gamma kT)` ([`Dpd::new`]
    /// validates them).
    ///
    /// ```
    /// let dpd = pm_dpd::Dpd::single_species(25.0, 4.5, 1.0, 1.0).unwrap();
    /// assert_eq!(dpd.sigma(0, 0), 3.0);
    /// assert!(pm_dpd::Dpd::single_species(25.0, -1.0, 1.0, 1.0).is_err());
    /// ```
    pub fn single_species(a: f64, gamma: f64, kt: f64, rc: f64) -> Result<Self, DpdError> {
        Self::new(1, &[DpdPair { a, gamma, rc }], kt, None)
    }
}
