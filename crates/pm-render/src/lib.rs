//! `pm-render`: pictures of particle runs, as PNG files drawn without system fonts.
//!
//! * [`render`]: the particle frames of a trajectory written through pm-io
//!   ([`pm_io::TrajectoryWriter`], best with its [`pm_io::TrajectoryMeta`]) as discs on a
//!   plane, coloured by species or speed, one file per frame and/or a strip of them
//!   (`pm-cli render` is this call).
//! * [`plot`]: line and scatter charts with error bars and log axes ([`plot::line_chart`],
//!   xtask's figures).
//! * [`picture`]: the RGB buffer both draw into with plotters' bitmap backend, the bundled
//!   DejaVu Sans (text through ab_glyph), strips, PNG writing and reading.
//!
//! Drawing is deterministic: the same trajectory and options give the same bytes.

#![warn(missing_docs)]

pub mod picture;
pub mod plot;
pub mod render;

pub use picture::{Picture, PictureError};
pub use plot::PlotError;
pub use render::{
    ColourBy, Outputs, Plane, Progress, RenderError, RenderOptions, Selection, render,
    render_with_progress,
};
