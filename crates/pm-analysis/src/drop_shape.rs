//! The shape and pressure of a drop against time: deformation from the gyration tensor, the
//! period of a ringing drop, and the surface tension from the Laplace law (review fig. 9;
//! physics.md section 7, "Oscillating droplet"). Engine-neutral: DPD and SPH drops use it.
//!
//! - Deformation. With `lambda_1 >= .. >= lambda_D` the eigenvalues of the gyration tensor
//!   `S = <(r - c)(r - c)^T>` of the drop, a uniform ellipse (ellipsoid) of semi-axes `a_k`
//!   has `lambda_k = a_k^2 / (D + 2)`, so `a_k ~ sqrt(lambda_k)` and the Taylor deformation
//!   is `D = (a - b) / (a + b) = (sqrt(lambda_1) - sqrt(lambda_D)) / (sqrt(lambda_1) +
//!   sqrt(lambda_D))`: 0 for a round drop. It is never negative, so a drop ringing in its
//!   n = 2 mode (long axis along x, then along y, ...) makes it oscillate at *twice* the mode's
//!   frequency. [`axis_deformation`] keeps the sign: the same ratio between the extent along
//!   x, `sqrt(S_xx)`, and across it (`sqrt(S_yy)` in 2D, `sqrt((S_yy + S_zz) / 2)` in 3D),
//!   positive when the drop is long along x; it oscillates at the mode's own frequency, and
//!   its zero crossings give the period ([`ringing_period`]).
//! - The Laplace tension of the drop: [`crate::laplace`].

/// Eigenvalues of the symmetric gyration tensor `s = [xx, yy, zz, xy, xz, yz]`, largest
/// first; in 2D only the first two are meaningful (the third is `s_zz = 0`).
pub fn principal_moments(s: [f64; 6], dim: usize) -> [f64; 3] {
    let [xx, yy, zz, xy, xz, yz] = s;
    if dim < 3 {
        // 2x2: mean +- sqrt(((xx - yy)/2)^2 + xy^2).
        let (m, d) = (0.5 * (xx + yy), (0.25 * (xx - yy).powi(2) + xy * xy).sqrt());
        return [m + d, m - d, 0.0];
    }
    // 3x3 symmetric: the trigonometric solution (Smith 1961).
    let q = (xx + yy + zz) / 3.0;
    let p1 = xy * xy + xz * xz + yz * yz;
    let p2 = (xx - q).powi(2) + (yy - q).powi(2) + (zz - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p == 0.0 {
        return [q; 3];
    }
    let (bxx, byy, bzz) = ((xx - q) / p, (yy - q) / p, (zz - q) / p);
    let (bxy, bxz, byz) = (xy / p, xz / p, yz / p);
    let det = bxx * (byy * bzz - byz * byz) - bxy * (bxy * bzz - byz * bxz)
        + bxz * (bxy * byz - byy * bxz);
    let phi = (0.5 * det).clamp(-1.0, 1.0).acos() / 3.0;
    let l1 = q + 2.0 * p * phi.cos();
    let l3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    [l1, 3.0 * q - l1 - l3, l3]
}

/// `(x - y) / (x + y)` of two extents (0 when both vanish).
fn ratio(x: f64, y: f64) -> f64 {
    if x + y > 0.0 { (x - y) / (x + y) } else { 0.0 }
}

/// The Taylor deformation `(a - b) / (a + b)` of the longest and shortest principal axes,
/// in `[0, 1)`.
///
/// ```
/// use pm_analysis::drop_shape::deformation;
/// // An ellipse of semi-axes 2 and 1 rotated by 30 degrees: S = R diag(4, 1)/4 R^T.
/// let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
/// let g = [(4.0 * c * c + s * s) / 4.0, (4.0 * s * s + c * c) / 4.0, 0.0, 3.0 * c * s / 4.0, 0.0, 0.0];
/// assert!((deformation(g, 2) - 1.0 / 3.0).abs() < 1e-12);
/// ```
pub fn deformation(s: [f64; 6], dim: usize) -> f64 {
    let l = principal_moments(s, dim);
    ratio(l[0].max(0.0).sqrt(), l[dim.min(3) - 1].max(0.0).sqrt())
}

/// The signed deformation along x: `(sqrt(S_xx) - sqrt(S_perp)) / (sqrt(S_xx) + sqrt(S_perp))`,
/// `S_perp = S_yy` (2D) or `(S_yy + S_zz) / 2` (3D); positive for a drop long along x.
pub fn axis_deformation(s: [f64; 6], dim: usize) -> f64 {
    let across = if dim < 3 { s[1] } else { 0.5 * (s[1] + s[2]) };
    ratio(s[0].max(0.0).sqrt(), across.max(0.0).sqrt())
}

/// The period of a ringing signal and its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Period {
    /// Period `T`.
    pub period: f64,
    /// Standard error of `T` from the scatter of the crossing times about the fit.
    pub error: f64,
    /// Zero crossings used.
    pub crossings: usize,
    /// Relative scatter of the intervals between successive crossings (their standard
    /// deviation over their mean): small for a ringing mode, whose crossings come every half
    /// period (the fig. 9 SPH drop: 0.21), near 1 for the crossings of a broadband noise such
    /// as the shape fluctuations of an overdamped drop (Ornstein-Uhlenbeck: about 1; the
    /// fig. 1 DPD drop: 0.67).
    pub interval_scatter: f64,
}

/// The period of `y(t) - baseline` from its zero crossings (linear interpolation between
/// samples): crossing `k` at `t_k = t_0 + k T / 2`, fitted by least squares; the error is
/// the slope's standard error from the residuals (`None` with fewer than 4 crossings, where
/// no error can be estimated). Crossings closer than `min_gap` to the previous one are
/// noise riding on a crossing and are dropped (give 0 for a smooth signal).
///
/// ```
/// use pm_analysis::drop_shape::ringing_period;
/// let t: Vec<f64> = (0..400).map(|k| 0.1 * k as f64).collect();
/// let y: Vec<f64> = t.iter().map(|t| (-0.05 * t).exp() * (2.0 * std::f64::consts::PI * t / 7.0).cos()).collect();
/// let p = ringing_period(&t, &y, 0.0, 0.0).unwrap();
/// assert!((p.period - 7.0).abs() < 1e-3 && p.crossings == 11 && p.interval_scatter < 1e-3);
/// ```
pub fn ringing_period(t: &[f64], y: &[f64], baseline: f64, min_gap: f64) -> Option<Period> {
    let mut crossings: Vec<f64> = Vec::new();
    for k in 1..t.len().min(y.len()) {
        let (a, b) = (y[k - 1] - baseline, y[k] - baseline);
        if (a < 0.0) != (b < 0.0) && a != b {
            let tc = t[k - 1] + (t[k] - t[k - 1]) * a / (a - b);
            if crossings.last().is_none_or(|&last| tc - last >= min_gap) {
                crossings.push(tc);
            }
        }
    }
    let n = crossings.len();
    if n < 4 {
        return None;
    }
    // Least squares t_k = c + h k, h = T / 2.
    let nf = n as f64;
    let kbar = (nf - 1.0) / 2.0;
    let tbar = crossings.iter().sum::<f64>() / nf;
    let skk: f64 = (0..n).map(|k| (k as f64 - kbar).powi(2)).sum();
    let skt: f64 = crossings
        .iter()
        .enumerate()
        .map(|(k, &tk)| (k as f64 - kbar) * (tk - tbar))
        .sum();
    let h = skt / skk;
    let rss: f64 = crossings
        .iter()
        .enumerate()
        .map(|(k, &tk)| (tk - tbar - h * (k as f64 - kbar)).powi(2))
        .sum();
    let se_h = (rss / (nf - 2.0) / skk).sqrt();
    let gaps: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
    let gap = gaps.iter().sum::<f64>() / gaps.len() as f64;
    let gap_var = gaps.iter().map(|g| (g - gap).powi(2)).sum::<f64>() / gaps.len() as f64;
    Some(Period {
        period: 2.0 * h,
        error: 2.0 * se_h,
        crossings: n,
        interval_scatter: gap_var.sqrt() / gap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotated ellipsoid with semi-axes 3, 2, 1: the eigenvalues come back, to round-off.
    #[test]
    fn principal_moments_of_a_rotated_ellipsoid() {
        let l = [9.0 / 5.0, 4.0 / 5.0, 1.0 / 5.0];
        // R = Rz(0.3) Rx(0.7); S = R diag(l) R^T.
        let (cz, sz, cx, sx) = (0.3f64.cos(), 0.3f64.sin(), 0.7f64.cos(), 0.7f64.sin());
        let r = [
            [cz, -sz * cx, sz * sx],
            [sz, cz * cx, -cz * sx],
            [0.0, sx, cx],
        ];
        let m = |a: usize, b: usize| (0..3).map(|k| r[a][k] * l[k] * r[b][k]).sum::<f64>();
        let s = [m(0, 0), m(1, 1), m(2, 2), m(0, 1), m(0, 2), m(1, 2)];
        let got = principal_moments(s, 3);
        for k in 0..3 {
            assert!((got[k] - l[k]).abs() < 1e-12, "{got:?}");
        }
        assert!((deformation(s, 3) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn axis_deformation_keeps_the_sign() {
        assert!((axis_deformation([4.0, 1.0, 0.0, 0.0, 0.0, 0.0], 2) - 1.0 / 3.0).abs() < 1e-15);
        assert!((axis_deformation([1.0, 4.0, 0.0, 0.0, 0.0, 0.0], 2) + 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(axis_deformation([1.0, 1.0, 1.0, 0.0, 0.0, 0.0], 3), 0.0);
    }

    /// Noisy crossings: the error bar covers the true period (|dT| < 3 sigma: a 0.3 %
    /// chance of failing for a random noise; the noise here is a fixed sequence, so the
    /// test is deterministic).
    #[test]
    fn period_error_reflects_the_noise() {
        let t: Vec<f64> = (0..2000).map(|k| 0.05 * k as f64).collect();
        let mut x = 12345u64;
        let y: Vec<f64> = t
            .iter()
            .map(|t| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let u = (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                (2.0 * std::f64::consts::PI * t / 9.0).cos() + 0.05 * u
            })
            .collect();
        let p = ringing_period(&t, &y, 0.0, 1.0).unwrap();
        assert!(
            p.error > 0.0 && (p.period - 9.0).abs() < 3.0 * p.error,
            "{p:?}"
        );
        assert_eq!(p.crossings, 22);
    }
}
