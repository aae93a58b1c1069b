//! Mean and standard error of a correlated time series by block averaging (Flyvbjerg and
//! Petersen 1989), with a check that the blocking error has reached its plateau.

/// Mean, standard error and sample count of one observable.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Estimate {
    /// Sample mean.
    pub mean: f64,
    /// Standard error of the mean, corrected for correlation between samples.
    pub stderr: f64,
    /// Number of samples.
    pub samples: usize,
    /// Whether the error is trustworthy: for a time series, the blocking error reached a
    /// plateau (see [`estimate`]); `false` means the series is too short for its correlation
    /// time and `stderr` is a lower bound. For independent samples, always `true`.
    pub error_converged: bool,
}

/// Minimum number of blocks a blocking level must have to be trusted.
const MIN_BLOCKS: usize = 16;

/// The naive standard error `sqrt(var / (n - 1))` of `xs` taken as independent.
fn naive_stderr(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n;
    (var / (n - 1.0)).sqrt()
}

/// The mean with its standard error.
///
/// The samples are averaged pairwise repeatedly; at each level with `n_k` blocks the naive
/// error `e_k = sqrt(var_k / (n_k - 1))` is computed, whose own statistical error is
/// `e_k / sqrt(2 (n_k - 1))` (Flyvbjerg and Petersen 1989, eq. 28). The largest `e_k` over
/// the levels with at least [`MIN_BLOCKS`] blocks is returned (the plateau value for a
/// well-sampled series, a conservative bound otherwise). The error counts as converged when
/// the last trusted level rose above the one before by no more than that level's own error
/// (blocks longer than the correlation time no longer change the error). With fewer than
/// `2 * MIN_BLOCKS` samples there is no blocked level: the naive error of the raw series is
/// returned, not converged.
pub fn estimate(samples: &[f64]) -> Estimate {
    let n = samples.len();
    let mean = if n == 0 {
        f64::NAN
    } else {
        samples.iter().sum::<f64>() / n as f64
    };
    if n < 2 {
        return Estimate {
            mean,
            stderr: f64::NAN,
            samples: n,
            error_converged: false,
        };
    }
    let mut level: Vec<f64> = samples.to_vec();
    let mut previous = naive_stderr(&level);
    let mut best = previous;
    let mut converged = false;
    while level.len() / 2 >= MIN_BLOCKS {
        level = level.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
        let e = naive_stderr(&level);
        let own_error = e / (2.0 * (level.len() as f64 - 1.0)).sqrt();
        converged = e - previous <= own_error;
        best = best.max(e);
        previous = e;
    }
    Estimate {
        mean,
        stderr: best,
        samples: n,
        error_converged: converged,
    }
}

/// Mean and standard error of the mean of a series by block averaging: the series is cut
/// into `blocks` equal blocks (a remainder at the start is dropped) and the error is the
/// standard deviation of the block means over `sqrt(blocks)` (Flyvbjerg and Petersen 1989:
/// valid once a block is much longer than the correlation time; [`estimate`] finds the
/// block length itself). Panics with fewer than 2 blocks or samples than blocks.
pub fn block_mean(xs: &[f64], blocks: usize) -> (f64, f64) {
    assert!(
        blocks >= 2 && xs.len() >= blocks,
        "{} samples in {blocks} blocks",
        xs.len()
    );
    let len = xs.len() / blocks;
    let xs = &xs[xs.len() - len * blocks..];
    let means: Vec<f64> = xs
        .chunks(len)
        .map(|c| c.iter().sum::<f64>() / len as f64)
        .collect();
    let mean = means.iter().sum::<f64>() / blocks as f64;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
    (mean, (var / blocks as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pmcore::RandomSource;
    use pmcore::random::normal;

    /// An AR(1) series `x_t = phi x_{t-1} + sqrt(1 - phi^2) z_t` of unit variance: its
    /// correlation time is `(1 + phi) / (1 - phi)` samples, and the variance of the mean of
    /// `n` samples is `(1 + phi) / ((1 - phi) n)` for `n` much larger than that.
    fn ar1(n: usize, phi: f64, seed: u64) -> Vec<f64> {
        let rs = RandomSource::new(seed);
        let mut g = rs.particle(pmcore::StreamId(1000), 0, 0);
        let mut x = normal(&mut g);
        (0..n)
            .map(|_| {
                x = phi * x + (1.0 - phi * phi).sqrt() * normal(&mut g);
                x
            })
            .collect()
    }

    #[test]
    fn uncorrelated_error_is_sigma_over_sqrt_n() {
        // Alternating +-1 has variance 1; its blocks average to 0, so the naive level wins.
        let xs: Vec<f64> = (0..1024)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let e = estimate(&xs);
        assert_eq!(e.mean, 0.0);
        assert!((e.stderr - (1.0f64 / 1023.0).sqrt()).abs() < 1e-12);
        assert!(e.error_converged);
    }

    /// Reference: the AR(1) formula above. With 2^17 samples at correlation time 19 (phi =
    /// 0.9) the top trusted level has 16-31 blocks, so the returned error (the largest over
    /// levels) scatters by about 1/sqrt(2 * 15) = 18 % about the true one and is biased up
    /// by taking the maximum: accepted within [0.8, 1.5] of the formula, and the plateau is
    /// found. Five seeds, each must pass.
    #[test]
    fn correlated_error_matches_the_ar1_formula_and_converges() {
        let (n, phi) = (1 << 17, 0.9);
        let exact = ((1.0 + phi) / ((1.0 - phi) * n as f64)).sqrt();
        for seed in 1..=5 {
            let e = estimate(&ar1(n, phi, seed));
            let ratio = e.stderr / exact;
            assert!(
                (0.8..1.5).contains(&ratio),
                "seed {seed}: stderr {} vs {exact} (ratio {ratio})",
                e.stderr
            );
            assert!(e.error_converged, "seed {seed}: no plateau found");
        }
    }

    /// A series only a few correlation times long (phi = 0.995: correlation time 400
    /// samples, 2048 samples) is flagged: its blocking error is still rising at the last
    /// trusted level (blocks of 64-128 samples against a correlation of 400).
    #[test]
    fn a_series_shorter_than_its_correlation_is_flagged() {
        for seed in 1..=5 {
            let e = estimate(&ar1(2048, 0.995, seed));
            assert!(
                !e.error_converged,
                "seed {seed}: claimed converged with stderr {}",
                e.stderr
            );
        }
    }

    #[test]
    fn correlated_series_gets_a_larger_error() {
        // Runs of 64 equal values: 16 independent values of +-1, error about 1/sqrt(15).
        let xs: Vec<f64> = (0..1024)
            .map(|i| if (i / 64) % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let e = estimate(&xs);
        assert!(e.stderr > 0.2, "stderr {}", e.stderr);
        assert!(!e.error_converged);
    }
}
