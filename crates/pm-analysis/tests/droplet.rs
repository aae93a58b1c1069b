//! The droplet analysis on synthetic configurations whose answers are known: uniform balls
//! and ellipsoids of "liquid" in a dilute "vapour", placed across the periodic edges.
//!
//! References (uniform solid of semi-axes a_k): gyration eigenvalues a_k^2 / (D + 2), so a
//! ball has `R = sqrt((D + 2) / D) R_g` exactly and `kappa^2 = 0`, a 3D spheroid (4, 4, 8)
//! has `kappa^2 = 1/4`, a 2D ellipse (4, 8) has `kappa^2 = ((64 - 16) / 80)^2 = 0.36`.

use pm_analysis::droplet::{ball_volume, largest_droplet};
use pmcore::lattice::{random_in_ball, random_uniform};
use pmcore::{DVec2, DVec3, RandomSource, SimBox, Vector};

/// Liquid: `n_liquid` points uniform in the solid of semi-axes `axes` about `centre`;
/// vapour: points uniform in the box at density `rho_v`, those inside the solid removed.
fn configuration<V: Vector>(
    n_liquid: usize,
    axes: V,
    centre: V,
    lengths: V,
    rho_v: f64,
    seed: u64,
) -> (pmcore::Particles<V>, SimBox<V>) {
    let random = RandomSource::new(seed);
    let bx = SimBox::periodic(lengths).unwrap();
    let unit = random_in_ball(n_liquid, V::ZERO, 1.0, 0, &random);
    let mut pos: Vec<V> = unit.iter().map(|&u| bx.wrap(centre + u * axes)).collect();
    let n_vapour = (rho_v * lengths.product()).round() as usize;
    // Vapour draws keyed by ids after the liquid's (random_uniform keys by 0..n, so offset the
    // seed instead).
    let vapour = random_uniform(n_vapour, lengths, &RandomSource::new(seed ^ 0x5eed));
    pos.extend(vapour.into_iter().filter(|&r| {
        let d = bx.min_image(r - centre) / axes;
        d.norm2() > 1.0
    }));
    let n = pos.len();
    let p = pm_testkit::particles(pos, vec![V::ZERO; n], vec![0; n], 1);
    (p, bx)
}

/// A ball of radius 6 at liquid density 3 across the x edge of a 20^3 box, vapour 0.05.
///
/// Tolerances (4 standard errors of the sampling, derived in the comments, plus the known
/// bias that vapour particles touching the surface join the drop):
/// - size: the ball's `n` plus the vapour within one link of its surface,
///   `0.05 * 4 pi 6^2 * 1 ~ 23` expected; allowed `n .. n + 70`.
/// - R: relative SE of R_g^2 is `sqrt(E r^4 / (E r^2)^2 - 1) / sqrt(n) = 0.44 / sqrt(n)`,
///   0.85 % for n = 2714, so 0.42 % in R; the joined vapour adds about 0.4 %: |dR| / R < 2.5 %.
/// - kappa^2: the sampling noise of a ball gives `E kappa^2 ~ 1.2 / n = 4e-4`: below 5e-3.
/// - liquid density: binomial count in the core ball of radius R/2 (about 339 particles),
///   SE = sqrt(339) / 113 = 0.16: |d rho_l| < 0.65.
/// - vapour density: about 293 particles in the region beyond R + 2, SE 0.0029: < 0.012.
#[test]
fn ball_across_the_periodic_edge_in_3d() {
    let (r, rho_l, rho_v) = (6.0, 3.0, 0.05);
    let n = (rho_l * ball_volume(3, r)).round() as usize;
    let (p, bx) = configuration(
        n,
        DVec3::splat(r),
        DVec3::new(19.0, 0.5, 10.0),
        DVec3::splat(20.0),
        rho_v,
        7,
    );
    let d = largest_droplet(&p, &bx, 1.0, None, |_| true)
        .unwrap()
        .unwrap();
    assert!(d.size >= n && d.size <= n + 70, "size {} for {n}", d.size);
    assert!((d.radius - r).abs() < 0.025 * r, "radius {}", d.radius);
    assert!(d.asphericity < 5e-3, "asphericity {}", d.asphericity);
    assert!(
        (d.liquid_density - rho_l).abs() < 0.65,
        "liquid {}",
        d.liquid_density
    );
    let vapour = d.vapour_density.expect("R + 2 fits in the box");
    assert!((vapour - rho_v).abs() < 0.012, "vapour {vapour}");
    // The centre, wrapped: near (19, 0.5, 10) modulo the box.
    let c = bx.min_image(DVec3::from_array(d.centre) - DVec3::new(19.0, 0.5, 10.0));
    assert!(c.length() < 0.2, "centre {:?}", d.centre);
}

/// A disc of radius 8 at density 3 across a corner of a 30^2 box (2D: R = sqrt(2) R_g).
#[test]
fn disc_across_a_corner_in_2d() {
    let (r, rho_l, rho_v) = (8.0, 3.0, 0.05);
    let n = (rho_l * ball_volume(2, r)).round() as usize;
    let (p, bx) = configuration(
        n,
        DVec2::splat(r),
        DVec2::new(29.5, 0.5),
        DVec2::splat(30.0),
        rho_v,
        11,
    );
    let d = largest_droplet(&p, &bx, 1.0, None, |_| true)
        .unwrap()
        .unwrap();
    // n = 603; perimeter vapour ~ 0.05 * 2 pi 8 ~ 3; R_g^2 relative SE
    // sqrt(E r^4 / (E r^2)^2 - 1) / sqrt(n) = sqrt(4/3 - 1) / sqrt(603) = 2.4 %: 1.2 % in R.
    assert!(d.size >= n && d.size <= n + 20, "size {} for {n}", d.size);
    assert!((d.radius - r).abs() < 0.05 * r, "radius {}", d.radius);
    // E kappa^2 ~ 1/n in 2D too (1.7e-3): below 0.012.
    assert!(d.asphericity < 0.012, "asphericity {}", d.asphericity);
}

/// kappa^2 of spheroids and ellipses, averaged over seeds: the mean within 4 standard errors
/// (of the mean over the seeds) plus the O(1/n) sampling bias of the estimator (< 3e-3 here).
#[test]
fn asphericity_of_ellipsoids_matches_the_analytic_value() {
    fn mean_and_se(values: &[f64]) -> (f64, f64) {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, (var / n).sqrt())
    }
    let spheroid: Vec<f64> = (0..8)
        .map(|seed| {
            let axes = DVec3::new(4.0, 4.0, 8.0);
            let n = (3.0 * 4.0 / 3.0 * std::f64::consts::PI * 128.0) as usize;
            let (p, bx) =
                configuration(n, axes, DVec3::splat(12.0), DVec3::splat(24.0), 0.02, seed);
            largest_droplet(&p, &bx, 1.0, None, |_| true)
                .unwrap()
                .unwrap()
                .asphericity
        })
        .collect();
    let (m, se) = mean_and_se(&spheroid);
    assert!(
        (m - 0.25).abs() < 4.0 * se + 3e-3,
        "spheroid kappa^2 {m} +- {se}"
    );
    let ellipse: Vec<f64> = (0..8)
        .map(|seed| {
            let axes = DVec2::new(4.0, 8.0);
            let n = (3.0 * std::f64::consts::PI * 32.0) as usize;
            let (p, bx) =
                configuration(n, axes, DVec2::splat(12.0), DVec2::splat(24.0), 0.02, seed);
            largest_droplet(&p, &bx, 1.0, None, |_| true)
                .unwrap()
                .unwrap()
                .asphericity
        })
        .collect();
    let (m, se) = mean_and_se(&ellipse);
    assert!(
        (m - 0.36).abs() < 4.0 * se + 3e-3,
        "ellipse kappa^2 {m} +- {se}"
    );
}

/// Only the included particles count: excluding everyone finds nothing; the analysis does not
/// change the particles it looks at.
#[test]
fn excluded_particles_are_ignored_and_the_input_is_untouched() {
    let (p, bx) = configuration(
        500,
        DVec3::splat(3.4),
        DVec3::splat(6.0),
        DVec3::splat(12.0),
        0.05,
        3,
    );
    let before = p.clone();
    assert!(
        largest_droplet(&p, &bx, 1.0, None, |_| false)
            .unwrap()
            .is_none()
    );
    let d = largest_droplet(&p, &bx, 1.0, None, |s| s % 2 == 0)
        .unwrap()
        .unwrap();
    assert!(d.size <= p.len() / 2 + 1);
    assert_eq!(p.pos, before.pos);
    assert_eq!(p.id, before.id);
}
