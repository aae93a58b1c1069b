//! Droplet analysis: the largest cluster of liquid particles, its size and shape, and the
//! densities of the two coexisting phases (review fig. 1, the drops of figs. 3, 4, 9, 10).
//!
//! 1. Local density of each particle: the particles within the link distance `l` (itself
//!    included) over the volume of a ball of radius `l`.
//! 2. A particle is *liquid* when its local density exceeds a threshold (by default the mean
//!    density `N / V` of the analysed particles, which lies between the vapour and the liquid
//!    density whenever both phases are present).
//! 3. Liquid particles closer than `l` are linked; the largest connected set (union-find) is
//!    the droplet. It is unwrapped across periodic edges by walking its links with minimum
//!    images, so a drop that straddles the box edge is measured whole.
//! 4. Shape from the gyration tensor `S = <(r - c)(r - c)^T>`: `R_g^2 = tr S`, the
//!    equivalent radius of a uniform ball `R = sqrt((D + 2) / D) R_g`, and the relative shape
//!    anisotropy `kappa^2 = D / (D - 1) tr(S^2 - (tr S / D)^2) / (tr S)^2` (Theodorou and
//!    Suter 1985): 0 for a sphere or a disc, 1 for a rod.
//! 5. Liquid density: all analysed particles within `R / 2` of the centre, over that ball's
//!    volume. Vapour density: those farther than `R + 2 l` from the centre, over the volume
//!    left (reported only when the ball of radius `R + 2 l` fits in the periodic box, so the
//!    region is well defined).

use pmcore::fragments::Fragments;
use pmcore::{CoreError, NeighbourList, Particles, SimBox, Vector};
use std::f64::consts::PI;

/// Volume of a D-ball of radius `r` (area of a disc in 2D).
pub fn ball_volume(dim: usize, r: f64) -> f64 {
    match dim {
        2 => PI * r * r,
        3 => 4.0 / 3.0 * PI * r * r * r,
        _ => 2.0 * r,
    }
}

/// What the analysis found.
#[derive(Clone, Debug, PartialEq)]
pub struct Droplet {
    /// Particles in the droplet.
    pub size: usize,
    /// Centre of mass (equal weights), wrapped into the box, 3 components (z = 0 in 2D).
    pub centre: [f64; 3],
    /// Radius of gyration `R_g`.
    pub radius_of_gyration: f64,
    /// Equivalent uniform-ball radius `sqrt((D + 2) / D) R_g`.
    pub radius: f64,
    /// Relative shape anisotropy `kappa^2` in `[0, 1]`.
    pub asphericity: f64,
    /// The gyration tensor `[xx, yy, zz, xy, xz, yz]` (its shape: [`crate::drop_shape`]).
    pub gyration: [f64; 6],
    /// Number density in the core ball of radius `R / 2`.
    pub liquid_density: f64,
    /// Number density beyond `R + 2 l`, when that region is well defined.
    pub vapour_density: Option<f64>,
}

/// Finds the largest droplet of the particles for which `include(slot)` holds, with link
/// distance `link` and liquid threshold `threshold` (number density; `None`: the mean
/// density). `None` when no particle is liquid. The particles are not changed (the search
/// works on a copy, sorted by cell).
pub fn largest_droplet<V: Vector>(
    particles: &Particles<V>,
    bx: &SimBox<V>,
    link: f64,
    threshold: Option<f64>,
    include: impl Fn(usize) -> bool,
) -> Result<Option<Droplet>, CoreError> {
    let mut copy = particles.clone();
    let keep: Vec<bool> = (0..copy.len()).map(&include).collect();
    // The copy's own neighbour list; a tiny skin, as it is used once.
    let mut list = NeighbourList::new(bx, link, 1e-9 * link)?;
    let perm = list.build(&mut copy, bx);
    let keep: Vec<bool> = perm.iter().map(|&old| keep[old as usize]).collect();
    let n = keep.iter().filter(|&&k| k).count();
    if n == 0 {
        return Ok(None);
    }
    let link2 = link * link;
    let pos = &copy.pos;
    // Links between included particles closer than `link`, each once (i < j by slot).
    let mut links: Vec<(u32, u32)> = Vec::new();
    for i in (0..copy.len()).filter(|&i| keep[i]) {
        for &j in list.partners(i) {
            if keep[j as usize] && bx.min_image(pos[i] - pos[j as usize]).norm2() < link2 {
                links.push((i as u32, j));
            }
        }
    }
    let mut count = vec![1usize; copy.len()];
    for &(i, j) in &links {
        count[i as usize] += 1;
        count[j as usize] += 1;
    }
    let mean_density = n as f64 / bx.volume();
    let threshold = threshold.unwrap_or(mean_density) * ball_volume(V::DIM, link);
    let liquid: Vec<bool> = (0..copy.len())
        .map(|i| keep[i] && count[i] as f64 > threshold)
        .collect();
    let mut sets = Fragments::new(copy.len());
    for &(i, j) in links
        .iter()
        .filter(|(i, j)| liquid[*i as usize] && liquid[*j as usize])
    {
        sets.join(i, j);
    }
    // The largest set; ties go to the set holding the smallest particle id.
    let mut size = vec![0usize; copy.len()];
    let mut min_id = vec![u32::MAX; copy.len()];
    for i in (0..copy.len()).filter(|&i| liquid[i]) {
        let r = sets.root(i as u32) as usize;
        size[r] += 1;
        min_id[r] = min_id[r].min(copy.id[i]);
    }
    let Some(root) = (0..copy.len())
        .filter(|&r| size[r] > 0)
        .max_by_key(|&r| (size[r], std::cmp::Reverse(min_id[r])))
    else {
        return Ok(None);
    };
    let members: Vec<bool> = (0..copy.len())
        .map(|i| liquid[i] && sets.root(i as u32) as usize == root)
        .collect();
    let unwrapped = unwrap_cluster(pos, bx, &links, &members);
    let m = unwrapped.len() as f64;
    let centre = unwrapped.iter().fold(V::ZERO, |a, &r| a + r) * (1.0 / m);
    // Gyration tensor as [xx, yy, zz, xy, xz, yz].
    let mut s = [0.0f64; 6];
    for &r in &unwrapped {
        let [x, y, z] = (r - centre).to_array3();
        for (k, v) in [x * x, y * y, z * z, x * y, x * z, y * z]
            .into_iter()
            .enumerate()
        {
            s[k] += v / m;
        }
    }
    let trace = s[0] + s[1] + s[2];
    let dim = V::DIM as f64;
    // tr(S^2) - (tr S)^2 / D, the squared norm of the traceless part.
    let traceless2 =
        s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
            - trace * trace / dim;
    let asphericity = if trace > 0.0 {
        (dim / (dim - 1.0) * traceless2 / (trace * trace)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let rg = trace.sqrt();
    let radius = ((dim + 2.0) / dim).sqrt() * rg;
    let (core, outer) = (0.5 * radius, radius + 2.0 * link);
    let (mut inside, mut outside) = (0usize, 0usize);
    for i in (0..copy.len()).filter(|&i| keep[i]) {
        let r2 = bx.min_image(pos[i] - centre).norm2();
        inside += (r2 < core * core) as usize;
        outside += (r2 > outer * outer) as usize;
    }
    let vapour_density = (outer < bx.half_min_periodic_length())
        .then(|| outside as f64 / (bx.volume() - ball_volume(V::DIM, outer)));
    Ok(Some(Droplet {
        size: unwrapped.len(),
        centre: bx.wrap(centre).to_array3(),
        radius_of_gyration: rg,
        radius,
        asphericity,
        gyration: s,
        liquid_density: if core > 0.0 {
            inside as f64 / ball_volume(V::DIM, core)
        } else {
            0.0
        },
        vapour_density,
    }))
}

/// Positions of the cluster `members`, made continuous across periodic edges: a breadth-first
/// walk over the links from the first member, each step by the minimum image.
fn unwrap_cluster<V: Vector>(
    pos: &[V],
    bx: &SimBox<V>,
    links: &[(u32, u32)],
    members: &[bool],
) -> Vec<V> {
    let n = pos.len();
    let mut adjacency: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &(i, j) in links
        .iter()
        .filter(|(i, j)| members[*i as usize] && members[*j as usize])
    {
        adjacency[i as usize].push(j);
        adjacency[j as usize].push(i);
    }
    let mut placed: Vec<Option<V>> = vec![None; n];
    let mut out = Vec::new();
    let first = members
        .iter()
        .position(|&m| m)
        .expect("a cluster has members");
    placed[first] = Some(pos[first]);
    let mut queue = std::collections::VecDeque::from([first]);
    while let Some(i) = queue.pop_front() {
        let ri = placed[i].expect("queued particles are placed");
        out.push(ri);
        for &j in &adjacency[i] {
            let j = j as usize;
            if placed[j].is_none() {
                placed[j] = Some(ri - bx.min_image(pos[i] - pos[j]));
                queue.push_back(j);
            }
        }
    }
    out
}
