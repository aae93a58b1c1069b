//! Particle frames of a trajectory as pictures, the review's figure view (`pm-cli render`).
//!
//! Every particle is a disc of radius [`RenderOptions::radius`] (length units) in the box,
//! seen on a plane: in 2D the plane itself, in 3D the projection onto `xy`, `xz` or `yz`
//! (optionally only a slab along the axis normal to it), the nearer particles drawn over the
//! farther. Discs are coloured by species (the Okabe-Ito colour-blind-safe palette,
//! [`species_colour`], farther discs darker in 3D; frozen wall particles in grey,
//! [`FROZEN_COLOUR`]) or by speed (viridis from 0 to the 99th percentile of the mobile
//! particles' speeds in the chosen frames, one scale for all of them). Under each frame, a
//! caption band gives its time and a legend. A strip puts the chosen frames side by side in
//! one picture. Discs are not repeated across periodic edges: one near an edge is cut there.
//!
//! The box, the species names and the frozen particles come from the trajectory's metadata
//! ([`pm_io::TrajectoryMeta`], written by [`pm_io::TrajectoryWriter::create_with_meta`]); a
//! file without a box is drawn in the bounds of its particles.
//!
//! ```no_run
//! use pm_render::{Outputs, RenderOptions, Selection, render};
//! let opts = RenderOptions {
//!     selection: Selection::Times(vec![0.0, 24.0]),
//!     ..RenderOptions::default()
//! };
//! let out = Outputs {
//!     strip: Some("strip.png".into()),
//!     ..Outputs::default()
//! };
//! let written = render("run.mcap".as_ref(), &opts, &out).unwrap();
//! assert_eq!(written, vec![std::path::PathBuf::from("strip.png")]);
//! ```

use crate::picture::{PALETTE, Picture, PictureError, draw_error, rgb};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use rayon::prelude::*;
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The colour of frozen (wall) particles, whatever their species.
pub const FROZEN_COLOUR: [u8; 3] = [96, 96, 96];

/// The colour of the box outline.
const BOX_COLOUR: RGBColor = RGBColor(160, 160, 160);

/// The colour of mobile particles of species `index` when colouring by species (in 2D, and in
/// 3D for the nearest particles; farther ones are darker).
pub fn species_colour(index: u16) -> [u8; 3] {
    PALETTE[index as usize % PALETTE.len()]
}

/// The plane a frame is drawn on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// x to the right, y up, seen from +z.
    Xy,
    /// x to the right, z up, seen from -y.
    Xz,
    /// y to the right, z up, seen from +x.
    Yz,
}

impl Plane {
    /// The horizontal axis, the vertical axis, the normal axis and the sign that makes the
    /// normal coordinate grow toward the viewer (right x up = toward the viewer).
    fn axes(self) -> (usize, usize, usize, f32) {
        match self {
            Plane::Xy => (0, 1, 2, 1.0),
            Plane::Xz => (0, 2, 1, -1.0),
            Plane::Yz => (1, 2, 0, 1.0),
        }
    }
}

impl fmt::Display for Plane {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Plane::Xy => "xy",
            Plane::Xz => "xz",
            Plane::Yz => "yz",
        })
    }
}

/// What the disc colours show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourBy {
    /// One colour per species; frozen particles grey.
    Species,
    /// Viridis by speed; frozen particles grey.
    Speed,
}

/// Which frames to draw.
#[derive(Clone, Debug, PartialEq)]
pub enum Selection {
    /// Every frame.
    All,
    /// Every k-th frame, starting with the first.
    Every(usize),
    /// The frame nearest each time, in the order given.
    Times(Vec<f64>),
}

/// How to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Which frames.
    pub selection: Selection,
    /// The plane (2D runs: only `xy`).
    pub plane: Plane,
    /// Only particles with `lo <= normal coordinate < hi` (3D only).
    pub slab: Option<[f64; 2]>,
    /// Disc colours.
    pub colour_by: ColourBy,
    /// Width of a frame in pixels when the plane's horizontal edge is the longer one
    /// (otherwise its height above the caption).
    pub size: u32,
    /// Disc radius in length units (0.5: discs of diameter 1, the usual particle size), at
    /// most the longer plotted edge of the box.
    pub radius: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            selection: Selection::All,
            plane: Plane::Xy,
            slab: None,
            colour_by: ColourBy::Species,
            size: 600,
            radius: 0.5,
        }
    }
}

/// Smallest and largest accepted `size`.
pub const SIZE_RANGE: [u32; 2] = [64, 8192];

/// Most pixels of a strip (`3` bytes each): 128 Mi pixels, 384 MiB.
pub const MAX_STRIP_PIXELS: u64 = 1 << 27;

/// Why a trajectory could not be rendered.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The file does not exist.
    #[error(
        "{} does not exist: expected an MCAP trajectory written by `pm-cli run`",
        path.display()
    )]
    Missing {
        /// The file.
        path: PathBuf,
    },
    /// The file could not be read as one of our trajectories.
    #[error(
        "cannot read {}: expected an MCAP trajectory written by `pm-cli run`",
        path.display()
    )]
    Read {
        /// The file.
        path: PathBuf,
        /// The reader's error.
        #[source]
        source: pm_io::IoError,
    },
    /// The file is an MCAP file but holds no particle frames.
    #[error(
        "{} holds no particle frames on {topic} (its channels: {channels}); expected an MCAP trajectory written by `pm-cli run`",
        path.display()
    )]
    NoFrames {
        /// The file.
        path: PathBuf,
        /// The frame topic looked for.
        topic: &'static str,
        /// The topics found, with their message counts.
        channels: String,
    },
    /// A requested time is not within the run.
    #[error(
        "time {time} is outside the run: its {count} frames span t = {first} to {last}; ask for times in that range"
    )]
    TimeOutsideRun {
        /// The requested time.
        time: f64,
        /// Time of the first frame.
        first: f64,
        /// Time of the last frame.
        last: f64,
        /// Number of frames.
        count: usize,
    },
    /// `--every 0`.
    #[error("--every 0: expected a frame stride of at least 1")]
    ZeroStride,
    /// No times in `--times`.
    #[error("--times is empty: expected one or more times, e.g. --times 0,10,20")]
    NoTimes,
    /// A plane other than `xy` for a 2D run.
    #[error("--plane {plane}: the run is 2D, so its only plane is xy")]
    PlaneIn2d {
        /// The plane asked for.
        plane: Plane,
    },
    /// A slab for a 2D run.
    #[error("--slab: the run is 2D, so there is no axis to cut a slab along")]
    SlabIn2d,
    /// A slab that is empty or not finite.
    #[error(
        "--slab {lo},{hi}: expected two finite numbers lo < hi along the axis normal to the plane"
    )]
    BadSlab {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// A frame size out of range.
    #[error("--size {size}: expected {} to {} pixels", SIZE_RANGE[0], SIZE_RANGE[1])]
    BadSize {
        /// The size asked for.
        size: u32,
    },
    /// A disc radius that is not positive and finite.
    #[error("--radius {radius}: expected a positive length")]
    BadRadius {
        /// The radius asked for.
        radius: f64,
    },
    /// A disc radius larger than the box (its disc would be larger than the frame).
    #[error(
        "--radius {radius}: expected at most {max}, the longer edge of the box on the plane (a larger disc covers the whole frame)"
    )]
    RadiusBeyondBox {
        /// The radius asked for.
        radius: f64,
        /// The longer plotted edge of the box.
        max: f64,
    },
    /// A strip of too many pixels.
    #[error(
        "--strip: {frames} frames of {width} x {height} pixels make a strip of {pixels} pixels, more than {max}; choose fewer frames (--every, --times) or a smaller --size"
    )]
    StripTooLarge {
        /// Frames in the strip.
        frames: usize,
        /// Width of a frame.
        width: u32,
        /// Height of a frame.
        height: u32,
        /// Pixels of the strip.
        pixels: u64,
        /// [`MAX_STRIP_PIXELS`].
        max: u64,
    },
    /// Drawing or writing a picture failed.
    #[error(transparent)]
    Picture(#[from] PictureError),
}

/// What the trajectory says about the scene: dimension, box, species, frozen particles.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// 2 or 3.
    pub dimension: usize,
    /// Box lengths (the box spans `[0, L)`); `L_z = 0` in 2D.
    pub lengths: [f64; 3],
    /// Species names by index (may be shorter than the species present).
    pub species: Vec<String>,
    /// Whether each particle (by id, the frame index) is frozen.
    pub frozen: Vec<bool>,
}

impl View {
    /// The view of a trajectory with at least one frame. Frozen id ranges beyond the
    /// frame's particles are cut to them.
    pub fn of(t: &pm_io::Trajectory) -> View {
        let lengths_meta = t.meta.box_lengths.as_ref();
        let dimension = t
            .meta
            .dimension
            .or(lengths_meta.map(Vec::len))
            .unwrap_or_else(|| {
                let flat = t
                    .frames
                    .iter()
                    .flat_map(|f| &f.positions)
                    .all(|p| p[2] == 0.0);
                if flat { 2 } else { 3 }
            });
        let mut lengths = [0.0; 3];
        match lengths_meta {
            Some(l) => lengths.iter_mut().zip(l).for_each(|(to, &l)| *to = l),
            None => {
                for p in t.frames.iter().flat_map(|f| &f.positions) {
                    for a in 0..dimension {
                        lengths[a] = lengths[a].max(f64::from(p[a]));
                    }
                }
                for l in &mut lengths[..dimension] {
                    *l = l.max(1.0);
                }
            }
        }
        let n = t.frames.first().map_or(0, |f| f.positions.len());
        let mut frozen = vec![false; n];
        for r in &t.meta.frozen_ids {
            let r = (r.start as usize).min(n)..(r.end as usize).min(n);
            if let Some(ids) = frozen.get_mut(r) {
                ids.fill(true);
            }
        }
        View {
            dimension,
            lengths,
            species: t.meta.species.clone(),
            frozen,
        }
    }

    /// Checks the options against this view.
    pub fn check(&self, opts: &RenderOptions) -> Result<(), RenderError> {
        if !(SIZE_RANGE[0]..=SIZE_RANGE[1]).contains(&opts.size) {
            return Err(RenderError::BadSize { size: opts.size });
        }
        if !(opts.radius.is_finite() && opts.radius > 0.0) {
            return Err(RenderError::BadRadius {
                radius: opts.radius,
            });
        }
        if self.dimension == 2 && opts.plane != Plane::Xy {
            return Err(RenderError::PlaneIn2d { plane: opts.plane });
        }
        let (a, b, _, _) = opts.plane.axes();
        let max = self.lengths[a].max(self.lengths[b]);
        if opts.radius > max {
            return Err(RenderError::RadiusBeyondBox {
                radius: opts.radius,
                max,
            });
        }
        if let Some([lo, hi]) = opts.slab {
            if self.dimension == 2 {
                return Err(RenderError::SlabIn2d);
            }
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(RenderError::BadSlab { lo, hi });
            }
        }
        Ok(())
    }

    fn species_name(&self, index: u16) -> String {
        self.species
            .get(index as usize)
            .cloned()
            .unwrap_or_else(|| format!("species {index}"))
    }
}

/// Reads a trajectory for rendering: it must be ours and hold frames.
pub fn open(path: &Path) -> Result<pm_io::Trajectory, RenderError> {
    if !path.exists() {
        return Err(RenderError::Missing {
            path: path.to_owned(),
        });
    }
    let t = pm_io::read_trajectory(path).map_err(|source| RenderError::Read {
        path: path.to_owned(),
        source,
    })?;
    if t.frames.is_empty() {
        let channels: Vec<String> = t
            .channels
            .iter()
            .map(|c| format!("{} ({} messages)", c.topic, c.message_count))
            .collect();
        return Err(RenderError::NoFrames {
            path: path.to_owned(),
            topic: pm_io::PARTICLES_TOPIC,
            channels: if channels.is_empty() {
                "none".to_owned()
            } else {
                channels.join(", ")
            },
        });
    }
    Ok(t)
}

/// The indices of the chosen frames. A requested time is refused if it lies more than half
/// the mean frame spacing outside the first and last frame times.
pub fn select_frames(
    frames: &[pm_io::Frame],
    selection: &Selection,
) -> Result<Vec<usize>, RenderError> {
    let n = frames.len();
    match selection {
        Selection::All => Ok((0..n).collect()),
        Selection::Every(0) => Err(RenderError::ZeroStride),
        Selection::Every(k) => Ok((0..n).step_by(*k).collect()),
        Selection::Times(times) if times.is_empty() => Err(RenderError::NoTimes),
        Selection::Times(times) => {
            let (first, last) = (frames[0].time, frames[n - 1].time);
            let half_spacing = if n > 1 {
                0.5 * (last - first) / (n - 1) as f64
            } else {
                0.0
            };
            let tolerance = half_spacing + 1e-9 * last.abs().max(1.0);
            times
                .iter()
                .map(|&time| {
                    if !(time >= first - tolerance && time <= last + tolerance) {
                        return Err(RenderError::TimeOutsideRun {
                            time,
                            first,
                            last,
                            count: n,
                        });
                    }
                    Ok((0..n)
                        .min_by(|&a, &b| {
                            (frames[a].time - time)
                                .abs()
                                .total_cmp(&(frames[b].time - time).abs())
                        })
                        .expect("at least one frame"))
                })
                .collect()
        }
    }
}

/// What all frames of one rendering share: the colour scale and the time format.
#[derive(Clone, Debug, PartialEq)]
pub struct Look {
    /// The speed mapped to the top of the colour scale.
    pub speed_max: f32,
    /// Decimals of the times under the frames.
    pub time_decimals: usize,
}

impl Look {
    /// Most speeds the colour scale is taken from.
    pub const SPEED_SAMPLE: usize = 1 << 20;

    /// The look of the chosen frames: the 99th percentile of their mobile particles'
    /// speeds (of an even sample of at most [`Look::SPEED_SAMPLE`] of them); the fewest
    /// decimals (at most 3) that write all their times exactly.
    pub fn of(view: &View, frames: &[&pm_io::Frame]) -> Look {
        let total: usize = frames.iter().map(|f| f.speed.len()).sum();
        let mut speeds: Vec<f32> = frames
            .iter()
            .flat_map(|f| {
                f.speed
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| !view.frozen.get(*i).copied().unwrap_or(false))
                    .map(|(_, &s)| s)
            })
            .step_by(total.div_ceil(Self::SPEED_SAMPLE).max(1))
            .filter(|s| s.is_finite())
            .collect();
        let speed_max = if speeds.is_empty() {
            1.0
        } else {
            let k = (speeds.len() - 1) * 99 / 100;
            let (_, &mut p99, _) = speeds.select_nth_unstable_by(k, f32::total_cmp);
            if p99 > 0.0 { p99 } else { 1.0 }
        };
        let exact = |d: usize| {
            let scale = 10f64.powi(d as i32);
            frames.iter().all(|f| {
                let x = f.time * scale;
                (x - x.round()).abs() <= 1e-6 * x.abs().max(1.0)
            })
        };
        Look {
            speed_max,
            time_decimals: (0..3).find(|&d| exact(d)).unwrap_or(3),
        }
    }
}

/// Frame layout in pixels.
#[derive(Clone, Copy, Debug)]
struct Layout {
    margin: f64,
    /// Pixels per length unit.
    scale: f64,
    width: u32,
    plot_height: u32,
    caption_height: u32,
}

impl Layout {
    fn new(view: &View, plane: Plane, size: u32) -> Layout {
        let (a, b, _, _) = plane.axes();
        let (la, lb) = (view.lengths[a], view.lengths[b]);
        let size = f64::from(size);
        let margin = (size / 50.0).max(4.0).round();
        let scale = (size - 2.0 * margin) / la.max(lb);
        Layout {
            margin,
            scale,
            width: (2.0 * margin + la * scale).round() as u32,
            plot_height: (2.0 * margin + lb * scale).round() as u32,
            caption_height: (size * 0.12).clamp(40.0, 140.0).round() as u32,
        }
    }

    /// Pixel of the point `(u, v)` on the plane (v up).
    fn pixel(&self, u: f64, v: f64, lv: f64) -> (i32, i32) {
        (
            (self.margin + u * self.scale).round() as i32,
            (self.margin + (lv - v) * self.scale).round() as i32,
        )
    }
}

/// Draws one frame with its caption.
pub fn render_frame(
    view: &View,
    frame: &pm_io::Frame,
    opts: &RenderOptions,
    look: &Look,
) -> Result<Picture, RenderError> {
    let layout = Layout::new(view, opts.plane, opts.size);
    let (a, b, normal, toward) = opts.plane.axes();
    let (la, lb) = (view.lengths[a], view.lengths[b]);
    // The plot and the caption are drawn apart, so that discs at the box edge are cut
    // there rather than drawn over the caption.
    let mut picture = Picture::new(layout.width, layout.plot_height);
    let mut caption = Picture::new(layout.width, layout.caption_height);
    {
        let plot = picture.backend().into_drawing_area();
        let box_corners = [layout.pixel(0.0, lb, lb), layout.pixel(la, 0.0, lb)];
        plot.draw(&Rectangle::new(box_corners, BOX_COLOUR.stroke_width(1)))
            .map_err(draw_error("the box outline"))?;

        // Depth: the normal coordinate toward the viewer, over the slab or the box.
        let [lo, hi] = opts.slab.unwrap_or([0.0, view.lengths[normal]]);
        let in_slab = |p: &[f32; 3]| {
            view.dimension == 2 || (f64::from(p[normal]) >= lo && f64::from(p[normal]) < hi)
        };
        let mut order: Vec<usize> = (0..frame.positions.len())
            .filter(|&i| in_slab(&frame.positions[i]))
            .collect();
        let depth = |i: usize| toward * frame.positions[i][normal];
        if view.dimension == 3 {
            order.sort_by(|&i, &j| depth(i).total_cmp(&depth(j)));
        }
        let (near_lo, near_hi) = if toward > 0.0 {
            (lo as f32, hi as f32)
        } else {
            (-hi as f32, -lo as f32)
        };
        let r = (opts.radius * layout.scale).round().max(1.0) as i32;
        for i in order {
            let mut colour = disc_colour(view, frame, i, opts.colour_by, look);
            if view.dimension == 3 && opts.colour_by == ColourBy::Species {
                // Farther discs darker (not when the colour is a speed): 55% at the back of the slab, 100% at the front.
                let t = ((depth(i) - near_lo) / (near_hi - near_lo).max(f32::MIN_POSITIVE))
                    .clamp(0.0, 1.0);
                colour = shade(colour, 0.55 + 0.45 * t);
            }
            let p = frame.positions[i];
            let centre = layout.pixel(f64::from(p[a]), f64::from(p[b]), lb);
            plot.draw(&Circle::new(centre, r, rgb(colour).filled()))
                .map_err(draw_error("a particle"))?;
            if r >= 4 {
                plot.draw(&Circle::new(
                    centre,
                    r,
                    rgb(shade(colour, 0.6)).stroke_width(1),
                ))
                .map_err(draw_error("a particle outline"))?;
            }
        }
    }
    draw_caption(
        &caption.backend().into_drawing_area(),
        view,
        frame,
        opts,
        look,
        layout,
    )?;
    Ok(picture.above(&caption))
}

fn disc_colour(view: &View, frame: &pm_io::Frame, i: usize, by: ColourBy, look: &Look) -> [u8; 3] {
    if view.frozen.get(i).copied().unwrap_or(false) {
        return FROZEN_COLOUR;
    }
    match by {
        ColourBy::Species => species_colour(frame.species[i]),
        ColourBy::Speed => speed_colour(frame.speed[i], look.speed_max),
    }
}

fn speed_colour(speed: f32, speed_max: f32) -> [u8; 3] {
    let c = ViridisRGB.get_color_normalized(speed.clamp(0.0, speed_max), 0.0, speed_max);
    [c.0, c.1, c.2]
}

fn shade(c: [u8; 3], f: f32) -> [u8; 3] {
    c.map(|x| (f32::from(x) * f).round() as u8)
}

/// The species of the mobile (`frozen` false) or frozen particles of a frame, ascending.
fn species_present(view: &View, frame: &pm_io::Frame, frozen: bool) -> Vec<u16> {
    let mut species: Vec<u16> = frame
        .species
        .iter()
        .enumerate()
        .filter(|(i, _)| view.frozen.get(*i).copied().unwrap_or(false) == frozen)
        .map(|(_, &s)| s)
        .collect();
    species.sort_unstable();
    species.dedup();
    species
}

/// The caption band: the time on the first line, the legend on the second.
fn draw_caption(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    view: &View,
    frame: &pm_io::Frame,
    opts: &RenderOptions,
    look: &Look,
    layout: Layout,
) -> Result<(), RenderError> {
    let h = f64::from(layout.caption_height);
    let w = layout.width as i32;
    let time = format!("t = {:.*}", look.time_decimals, frame.time);
    let big = ("sans-serif", h * 0.4).into_font().color(&BLACK);
    area.draw_text(
        &time,
        &big.pos(Pos::new(HPos::Center, VPos::Top)),
        (w / 2, (h * 0.04) as i32),
    )
    .map_err(draw_error("the time"))?;

    let small = ("sans-serif", h * 0.26).into_font().color(&BLACK);
    let row = (h * 0.74) as i32;
    let mid = small.pos(Pos::new(HPos::Left, VPos::Center));
    let swatch = (h * 0.08).round().max(2.0) as i32;
    let mut x = layout.margin as i32;
    // A legend entry: a disc of the colour, then the name.
    let entry = |colour: [u8; 3], name: &str, x: &mut i32| -> Result<(), RenderError> {
        area.draw(&Circle::new(
            (*x + swatch, row),
            swatch,
            rgb(colour).filled(),
        ))
        .map_err(draw_error("the legend"))?;
        *x += 3 * swatch;
        area.draw_text(name, &mid, (*x, row))
            .map_err(draw_error("the legend"))?;
        let (tw, _) = area
            .estimate_text_size(name, &small)
            .map_err(draw_error("the legend"))?;
        *x += tw as i32 + 3 * swatch;
        Ok(())
    };
    match opts.colour_by {
        ColourBy::Species => {
            for s in species_present(view, frame, false) {
                entry(species_colour(s), &view.species_name(s), &mut x)?;
            }
        }
        ColourBy::Speed => {
            let label = "speed 0";
            area.draw_text(label, &mid, (x, row))
                .map_err(draw_error("the colour bar"))?;
            let (tw, _) = area
                .estimate_text_size(label, &small)
                .map_err(draw_error("the colour bar"))?;
            let bar_start = x + tw as i32 + swatch;
            let bar_end = (w / 2).max(bar_start + 10);
            for px in bar_start..bar_end {
                let s = look.speed_max * (px - bar_start) as f32 / (bar_end - bar_start) as f32;
                area.draw(&PathElement::new(
                    [(px, row - swatch), (px, row + swatch)],
                    rgb(speed_colour(s, look.speed_max)),
                ))
                .map_err(draw_error("the colour bar"))?;
            }
            let top = format!("{:.3}", look.speed_max);
            area.draw_text(&top, &mid, (bar_end + swatch, row))
                .map_err(draw_error("the colour bar"))?;
            let (tw, _) = area
                .estimate_text_size(&top, &small)
                .map_err(draw_error("the colour bar"))?;
            x = bar_end + tw as i32 + 4 * swatch;
        }
    }
    let frozen = species_present(view, frame, true);
    if !frozen.is_empty() {
        let names: Vec<String> = frozen.iter().map(|&s| view.species_name(s)).collect();
        entry(
            FROZEN_COLOUR,
            &format!("{} (frozen)", names.join(", ")),
            &mut x,
        )?;
    }
    Ok(())
}

/// Where [`render`] writes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// One PNG per chosen frame in this directory, named `<stem>_<step>.png`.
    pub frames_dir: Option<PathBuf>,
    /// The chosen frames side by side in one PNG.
    pub strip: Option<PathBuf>,
}

/// Told of the frames as they are drawn (a progress bar); frames are drawn in parallel, so
/// `frame_done` is called from several threads.
pub trait Progress: Sync {
    /// Drawing of `frames` frames begins.
    fn start(&self, frames: usize);
    /// One more frame is drawn (and written).
    fn frame_done(&self);
    /// All frames are drawn.
    fn finish(&self);
}

/// No progress report.
impl Progress for () {
    fn start(&self, _: usize) {}
    fn frame_done(&self) {}
    fn finish(&self) {}
}

/// Renders the chosen frames of the trajectory at `path` (written through pm-io) and returns
/// the files written: the frame files in frame order, then the strip.
pub fn render(
    path: &Path,
    opts: &RenderOptions,
    out: &Outputs,
) -> Result<Vec<PathBuf>, RenderError> {
    render_with_progress(path, opts, out, &())
}

/// [`render`], telling `progress` of each frame drawn.
pub fn render_with_progress(
    path: &Path,
    opts: &RenderOptions,
    out: &Outputs,
    progress: &dyn Progress,
) -> Result<Vec<PathBuf>, RenderError> {
    let t = open(path)?;
    let view = View::of(&t);
    view.check(opts)?;
    let chosen = select_frames(&t.frames, &opts.selection)?;
    let frames: Vec<&pm_io::Frame> = chosen.iter().map(|&i| &t.frames[i]).collect();
    if out.strip.is_some() {
        let layout = Layout::new(&view, opts.plane, opts.size);
        let (width, height) = (layout.width, layout.plot_height + layout.caption_height);
        let pixels = frames.len() as u64 * u64::from(width) * u64::from(height);
        if pixels > MAX_STRIP_PIXELS {
            return Err(RenderError::StripTooLarge {
                frames: frames.len(),
                width,
                height,
                pixels,
                max: MAX_STRIP_PIXELS,
            });
        }
    }
    let look = Look::of(&view, &frames);
    let stem = path
        .file_stem()
        .map_or_else(|| "frame".into(), |s| s.to_string_lossy().into_owned());
    progress.start(frames.len());
    let rendered: Vec<(Option<PathBuf>, Option<Picture>)> = frames
        .par_iter()
        .map(|frame| {
            let picture = render_frame(&view, frame, opts, &look)?;
            let file = match &out.frames_dir {
                Some(dir) => {
                    let file = dir.join(format!("{stem}_{:08}.png", frame.step));
                    picture.write_png(&file)?;
                    Some(file)
                }
                None => None,
            };
            progress.frame_done();
            Ok((file, out.strip.is_some().then_some(picture)))
        })
        .collect::<Result<_, RenderError>>()?;
    progress.finish();
    let (mut written, pictures): (Vec<Option<PathBuf>>, Vec<Option<Picture>>) =
        rendered.into_iter().unzip();
    if let Some(strip) = &out.strip {
        let pictures: Vec<Picture> = pictures.into_iter().flatten().collect();
        Picture::side_by_side(&pictures).write_png(strip)?;
        written.push(Some(strip.clone()));
    }
    Ok(written.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(times: &[f64]) -> Vec<pm_io::Frame> {
        times
            .iter()
            .map(|&time| pm_io::Frame {
                time,
                ..Default::default()
            })
            .collect()
    }

    #[test]
    fn times_take_the_nearest_frame_and_stop_half_a_spacing_outside() {
        let f = frames(&[0.0, 0.5, 1.0, 1.5, 2.0]);
        let pick = |t: &[f64]| select_frames(&f, &Selection::Times(t.to_vec()));
        assert_eq!(pick(&[1.4, 0.0, 0.2, 2.2]).unwrap(), vec![3, 0, 0, 4]);
        assert!(matches!(
            pick(&[2.3]),
            Err(RenderError::TimeOutsideRun { count: 5, .. })
        ));
        assert!(pick(&[-0.3]).is_err() && pick(&[f64::NAN]).is_err());
        assert!(matches!(pick(&[]), Err(RenderError::NoTimes)));
        assert_eq!(
            select_frames(&f, &Selection::Every(2)).unwrap(),
            vec![0, 2, 4]
        );
        assert!(matches!(
            select_frames(&f, &Selection::Every(0)),
            Err(RenderError::ZeroStride)
        ));
    }

    #[test]
    fn times_are_written_with_the_decimals_they_need() {
        let view = View {
            dimension: 2,
            lengths: [1.0, 1.0, 0.0],
            species: vec![],
            frozen: vec![],
        };
        let decimals = |t: &[f64]| {
            let f = frames(t);
            Look::of(&view, &f.iter().collect::<Vec<_>>()).time_decimals
        };
        assert_eq!(decimals(&[0.0, 26.0, 40.0]), 0);
        assert_eq!(decimals(&[0.0, 0.5, 24.0]), 1);
        assert_eq!(decimals(&[0.25, 0.3]), 2);
        assert_eq!(decimals(&[1.0 / 3.0]), 3);
    }
}
