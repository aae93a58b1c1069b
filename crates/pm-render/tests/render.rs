//! `pm_render::render` on trajectories of known configurations written with pm-io: the PNGs
//! decoded and their pixels checked against where the particles are: discs of the species
//! colours over them and nothing elsewhere, walls grey, a 3D projection and slab showing only
//! what lies in them, colours by speed; and clear refusals of malformed metadata, a disc
//! larger than the box and a strip too large.

use pm_io::TrajectoryMeta;
use pm_render::picture::BACKGROUND;
use pm_render::render::{FROZEN_COLOUR, species_colour};
use pm_render::{ColourBy, Outputs, Picture, Plane, RenderError, RenderOptions, Selection, render};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pm-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// `render(TRAJ)` with `opts` (of size `size`) as a strip at `<temp>/NAME`, decoded.
fn render_strip(traj: &Path, name: &str, size: u32, opts: RenderOptions) -> Picture {
    let out = temp(name);
    let outputs = Outputs {
        frames_dir: None,
        strip: Some(out.clone()),
    };
    let written = render(traj, &RenderOptions { size, ..opts }, &outputs).unwrap();
    assert_eq!(written, vec![out.clone()]);
    Picture::read_png(&out).unwrap()
}

/// One frame: time, positions, species, speeds.
type FrameData = (f64, Vec<[f64; 3]>, Vec<u16>, Vec<f64>);

/// A trajectory of fixed frames with the scene metadata (species `fluid`, `wall`).
fn write_trajectory(
    path: &Path,
    lengths: &[f64],
    frozen_ids: &[std::ops::Range<u32>],
    frames: &[FrameData],
) {
    let meta = TrajectoryMeta {
        dimension: Some(lengths.len()),
        box_lengths: Some(lengths.to_vec()),
        species: vec!["fluid".into(), "wall".into()],
        frozen_ids: frozen_ids.to_vec(),
    };
    let mut w = pm_io::TrajectoryWriter::create_with_meta(path, &BTreeMap::new(), &meta).unwrap();
    for (k, (time, pos, species, speed)) in frames.iter().enumerate() {
        w.write_frame(k as u64 * 10, *time, pos, species, speed)
            .unwrap();
    }
    w.finish().unwrap();
}

/// The pixel of the plane point `(u, v)` in a frame of `size` pixels over a box whose
/// longer plotted edge is `l_max` and vertical edge `l_v`: the layout `render` documents
/// (margin `max(size/50, 4)` rounded, `(size - 2 margin) / l_max` pixels per unit, v up).
fn pixel_of(size: u32, l_max: f64, l_v: f64, u: f64, v: f64) -> (u32, u32) {
    let margin = (f64::from(size) / 50.0).max(4.0).round();
    let scale = (f64::from(size) - 2.0 * margin) / l_max;
    (
        (margin + u * scale).round() as u32,
        (margin + (l_v - v) * scale).round() as u32,
    )
}

fn non_background(p: &Picture, x: std::ops::Range<u32>, y: std::ops::Range<u32>) -> usize {
    let all = x.len() * y.len();
    all - p.count(x, y, BACKGROUND)
}

/// Fluid on a grid in the left half of a 20 x 10 box, a frozen wall row along its bottom:
/// fluid-coloured discs on the fluid, grey on the wall, the species-1 colour nowhere (walls
/// are grey whatever their species), and the right half empty.
#[test]
fn particles_in_the_left_half_colour_only_the_left_half() {
    let mut pos = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            pos.push([1.5 + i as f64, 1.5 + j as f64, 0.0]);
        }
    }
    let n_fluid = pos.len();
    for i in 0..9 {
        pos.push([1.0 + i as f64, 0.5, 0.0]);
    }
    let n = pos.len();
    let species: Vec<u16> = (0..n).map(|i| u16::from(i >= n_fluid)).collect();
    let path = temp("half.mcap");
    write_trajectory(
        &path,
        &[20.0, 10.0],
        std::slice::from_ref(&(n_fluid as u32..n as u32)),
        &[(0.0, pos.clone(), species, vec![0.0; n])],
    );
    let size = 400;
    let times = RenderOptions {
        selection: Selection::Times(vec![0.0]),
        ..RenderOptions::default()
    };
    let p = render_strip(&path, "half.png", size, times);
    let (_, bottom) = pixel_of(size, 20.0, 10.0, 0.0, 0.0);
    assert_eq!(p.width, size, "a 20 x 10 box drawn 400 pixels wide");
    assert!(p.height > bottom, "the caption band lies under the plot");

    for (k, r) in pos.iter().enumerate() {
        let (x, y) = pixel_of(size, 20.0, 10.0, r[0], r[1]);
        let expected = if k < n_fluid {
            species_colour(0)
        } else {
            FROZEN_COLOUR
        };
        assert_eq!(p.pixel(x, y), expected, "centre of particle {k} at {r:?}");
    }
    // Disc radius 0.5 is 9.6 pixels; the fluid's discs of radius 0.5 on a unit grid touch.
    let (x_mid, top) = pixel_of(size, 20.0, 10.0, 10.0, 10.0);
    let fluid = p.count(0..x_mid, top..bottom, species_colour(0));
    let wall = p.count(0..x_mid, top..bottom, FROZEN_COLOUR);
    assert!(
        fluid > 64 * 150,
        "64 fluid discs of ~290 pixels: {fluid} pixels"
    );
    assert!(wall > 9 * 150, "9 wall discs: {wall} pixels");
    assert_eq!(
        p.count(0..p.width, 0..p.height, species_colour(1)),
        0,
        "frozen particles of species 1 are grey, not species 1's colour"
    );
    // Right of x = 10 (+ one disc radius and a pixel of edge blending), inside the box
    // outline: nothing but the background.
    let (x_free, _) = pixel_of(size, 20.0, 10.0, 10.0 + 0.5, 0.0);
    let (x_right, _) = pixel_of(size, 20.0, 10.0, 20.0, 0.0);
    assert_eq!(
        non_background(&p, x_free + 2..x_right - 1, top + 2..bottom - 1),
        0
    );
}

/// A 10^3 box with particles only at z < 5: seen on xz (z up) they fill only the lower half
/// of the plot; on xy they cover the plane; a slab 5 <= z < 10 holds none of them. The back
/// layer on xz (y = 9.5) is of another species, hidden behind the front one (y = 0.5).
#[test]
fn a_3d_projection_and_slab_show_only_what_lies_in_them() {
    let mut pos = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            for k in 0..5 {
                pos.push([0.5 + i as f64, 0.5 + j as f64, 0.5 + k as f64]);
            }
        }
    }
    let n = pos.len();
    let species = pos.iter().map(|r| u16::from(r[1] > 9.0)).collect();
    let path = temp("lower.mcap");
    write_trajectory(
        &path,
        &[10.0, 10.0, 10.0],
        &[],
        &[(0.0, pos, species, vec![0.0; n])],
    );
    let size = 300;
    let render = |name: &str, plane: Plane, slab: Option<[f64; 2]>| {
        let opts = RenderOptions {
            plane,
            slab,
            ..RenderOptions::default()
        };
        render_strip(&path, name, size, opts)
    };
    let (left, top) = pixel_of(size, 10.0, 10.0, 0.0, 10.0);
    let (right, bottom) = pixel_of(size, 10.0, 10.0, 10.0, 0.0);
    let (_, z_mid) = pixel_of(size, 10.0, 10.0, 0.0, 5.0);
    let inside = left + 2..right - 1;

    let xz = render("xz.png", Plane::Xz, None);
    let disc_pixels = |p: &Picture, y: std::ops::Range<u32>| non_background(p, inside.clone(), y);
    // Above z = 5 + radius (+ a pixel of edge blending): empty; below: covered.
    let (_, z_clear) = pixel_of(size, 10.0, 10.0, 0.0, 5.5);
    assert_eq!(
        disc_pixels(&xz, top + 2..z_clear - 1),
        0,
        "nothing above z = 5"
    );
    // Touching discs on a unit grid cover pi/4 = 79% of it.
    let lower = (inside.len() * (bottom - 1 - z_mid) as usize) as f64;
    assert!(
        disc_pixels(&xz, z_mid..bottom - 1) as f64 > 0.7 * lower,
        "the lower half is covered by touching discs"
    );
    // Depth shading: 55% at the back of the box, 100% at its front, linear in between.
    let shaded =
        |t: f32| species_colour(0).map(|c| (f32::from(c) * (0.55 + 0.45 * t)).round() as u8);
    // On xz (seen from -y) the nearest layer, y = 0.5, is drawn over the others: t = 0.95.
    let (cx, cy) = pixel_of(size, 10.0, 10.0, 0.5, 0.5);
    assert_eq!(xz.pixel(cx, cy), shaded(0.95), "front disc on xz");

    let xy = render("xy.png", Plane::Xy, None);
    assert!(disc_pixels(&xy, top + 2..bottom - 1) as f64 > 0.7 * (inside.len() as f64).powi(2));
    // Seen from +z, the front layer is z = 4.5: t = 0.45.
    assert_eq!(xy.pixel(cx, cy), shaded(0.45), "front disc on xy");

    let slab = render("slab.png", Plane::Xy, Some([5.0, 10.0]));
    assert_eq!(
        disc_pixels(&slab, top + 2..bottom - 1),
        0,
        "no particle at z >= 5"
    );
}

/// Speeds 0 and 2 in equal numbers: viridis' two ends (the 99th percentile is 2).
#[test]
fn colour_by_speed_spans_viridis() {
    let pos: Vec<[f64; 3]> = (0..10).map(|i| [0.5 + i as f64, 5.0, 0.0]).collect();
    let speed: Vec<f64> = (0..10)
        .map(|i| if i % 2 == 0 { 0.0 } else { 2.0 })
        .collect();
    let path = temp("speed.mcap");
    write_trajectory(
        &path,
        &[10.0, 10.0],
        &[],
        &[(0.0, pos.clone(), vec![0; 10], speed)],
    );
    let by_speed = RenderOptions {
        colour_by: ColourBy::Speed,
        ..RenderOptions::default()
    };
    let p = render_strip(&path, "speed.png", 200, by_speed);
    // The ends of plotters' viridis table.
    let (viridis_0, viridis_1) = ([68, 1, 84], [254, 232, 37]);
    for (i, r) in pos.iter().enumerate() {
        let (x, y) = pixel_of(200, 10.0, 10.0, r[0], r[1]);
        let expected = if i % 2 == 0 { viridis_0 } else { viridis_1 };
        assert_eq!(p.pixel(x, y), expected, "particle {i}");
    }
}

/// Two particles in a box of at least 10 x 5 with the metadata of `meta` (raw key/values).
fn two_particles(name: &str, meta: &[(&str, &str)]) -> PathBuf {
    let path = temp(name);
    let meta = meta
        .iter()
        .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
        .collect();
    let mut w = pm_io::TrajectoryWriter::create(&path, &meta).unwrap();
    let pos = [[2.0, 2.0, 0.0], [7.0, 3.0, 0.0]];
    w.write_frame(0, 0.0, &pos, &[0, 0], &[0.0, 0.0]).unwrap();
    w.finish().unwrap();
    path
}

fn strip_of(path: &Path, opts: &RenderOptions) -> Result<Vec<PathBuf>, RenderError> {
    let outputs = Outputs {
        frames_dir: None,
        strip: Some(path.with_extension("png")),
    };
    render(path, opts, &outputs)
}

/// A reversed frozen range (once a panic slicing the frozen flags) is refused with the key
/// and value named.
#[test]
fn malformed_frozen_ids_are_an_error_not_a_panic() {
    for (name, value) in [("reversed.mcap", "[[5,2]]"), ("text.mcap", "5-2")] {
        let path = two_particles(name, &[("box", "[10.0, 10.0]"), ("frozen_ids", value)]);
        let err = strip_of(&path, &RenderOptions::default()).unwrap_err();
        assert!(
            matches!(
                &err,
                RenderError::Read {
                    source: pm_io::IoError::BadMetadata {
                        key: "frozen_ids",
                        ..
                    },
                    ..
                }
            ),
            "{value}: {err:?}"
        );
        let message = std::error::Error::source(&err).unwrap().to_string();
        assert!(message.contains(value), "{message}");
    }
}

/// A disc radius beyond the box's longer edge is refused before drawing (a radius of 1e6
/// once ran for ever); the longest accepted one draws, covering the whole box.
#[test]
fn a_radius_larger_than_the_box_is_refused() {
    let path = two_particles("radius.mcap", &[("box", "[10.0, 5.0]")]);
    let huge = RenderOptions {
        radius: 1e6,
        ..RenderOptions::default()
    };
    match strip_of(&path, &huge) {
        Err(RenderError::RadiusBeyondBox { radius, max }) => assert_eq!((radius, max), (1e6, 10.0)),
        other => panic!("expected RadiusBeyondBox, got {other:?}"),
    }
    let largest = RenderOptions {
        radius: 10.0,
        size: 100,
        ..RenderOptions::default()
    };
    let p = render_strip(&path, "largest.png", 100, largest);
    let (right, bottom) = pixel_of(100, 10.0, 5.0, 10.0, 0.0);
    let (left, top) = pixel_of(100, 10.0, 5.0, 0.0, 5.0);
    assert_eq!(
        p.count(left + 1..right, top + 1..bottom, species_colour(0)),
        ((right - left - 1) * (bottom - top - 1)) as usize,
        "the discs cover the box"
    );
}

/// Frames of the largest size in a strip of more than `MAX_STRIP_PIXELS` are refused
/// before any is drawn.
#[test]
fn a_strip_too_large_is_refused() {
    let path = temp("many.mcap");
    let frame = (0.0, vec![[1.0, 1.0, 0.0]], vec![0], vec![0.0]);
    write_trajectory(&path, &[10.0, 10.0], &[], &vec![frame; 3]);
    let big = RenderOptions {
        size: pm_render::render::SIZE_RANGE[1],
        ..RenderOptions::default()
    };
    match strip_of(&path, &big) {
        Err(RenderError::StripTooLarge {
            frames: 3,
            width: 8192,
            pixels,
            max,
            ..
        }) => {
            assert!(pixels > max && max == pm_render::render::MAX_STRIP_PIXELS);
        }
        other => panic!("expected StripTooLarge, got {other:?}"),
    }
}
