//! RGB pictures shared by [`crate::render`] and [`crate::plot`]: an owned pixel buffer that
//! plotters draws into, the bundled font its text uses, side-by-side strips and PNG files
//! (written, and read back for checks).

use plotters::prelude::BitMapBackend;
use plotters::style::FontStyle;
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;
use thiserror::Error;

/// DejaVu Sans 2.37 (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`): text needs
/// no system font at run time.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Colours of species and of chart series, in order (Okabe and Ito, "Color universal
/// design", 2008: told apart also with the common colour-vision deficiencies).
pub const PALETTE: [[u8; 3]; 7] = [
    [0, 114, 178],   // blue
    [230, 159, 0],   // orange
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [86, 180, 233],  // sky blue
    [213, 94, 0],    // vermillion
    [240, 228, 66],  // yellow
];

/// A colour as plotters takes it.
pub fn rgb(c: [u8; 3]) -> plotters::style::RGBColor {
    plotters::style::RGBColor(c[0], c[1], c[2])
}

/// The background of every picture.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// A picture could not be drawn or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PictureError {
    /// Plotters refused to draw (a bad coordinate range or a text it cannot lay out).
    #[error("cannot draw {what}")]
    Draw {
        /// What was being drawn.
        what: &'static str,
        /// Plotters' error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The PNG file could not be created.
    #[error("cannot create {}", path.display())]
    Create {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The PNG file could not be opened.
    #[error("cannot open {}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The PNG file could not be decoded.
    #[error("cannot decode PNG {}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: png::DecodingError,
    },
    /// The PNG is not 8-bit RGB, the only kind [`Picture::write_png`] writes.
    #[error("PNG {} is {colour:?} at {depth:?}: expected 8-bit RGB", path.display())]
    NotRgb8 {
        /// The file.
        path: PathBuf,
        /// Its colour type.
        colour: png::ColorType,
        /// Its bit depth.
        depth: png::BitDepth,
    },
    /// The PNG's pixels do not fit in this machine's address space.
    #[error("PNG {} of {width} x {height} pixels is too large to read", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// Encoding or writing the PNG failed.
    #[error("cannot write PNG {}", path.display())]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's error.
        #[source]
        source: png::EncodingError,
    },
}

/// Wraps a plotters error as [`PictureError::Draw`].
pub fn draw_error<E: std::error::Error + Send + Sync + 'static>(
    what: &'static str,
) -> impl FnOnce(E) -> PictureError {
    move |e| PictureError::Draw {
        what,
        source: Box::new(e),
    }
}

/// An 8-bit RGB picture, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 * width * height` bytes, row-major.
    pub rgb: Vec<u8>,
}

impl Picture {
    /// A picture of the background colour.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            rgb: BACKGROUND.repeat(width as usize * height as usize),
        }
    }

    /// A plotters backend drawing into this picture (the bundled font registered first).
    pub fn backend(&mut self) -> BitMapBackend<'_> {
        register_font();
        BitMapBackend::with_buffer(&mut self.rgb, (self.width, self.height))
    }

    /// The colour at column `x`, row `y` (from the top left).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The number of pixels of `colour` in columns `x` and rows `y`.
    pub fn count(&self, x: Range<u32>, y: Range<u32>, colour: [u8; 3]) -> usize {
        y.flat_map(|y| x.clone().map(move |x| (x, y)))
            .filter(|&(x, y)| self.pixel(x, y) == colour)
            .count()
    }

    /// The pictures side by side, left to right, top-aligned; shorter ones are padded below
    /// with the background. The width is the sum of the widths.
    pub fn side_by_side(pictures: &[Picture]) -> Picture {
        let width = pictures.iter().map(|p| p.width).sum();
        let height = pictures.iter().map(|p| p.height).max().unwrap_or(0);
        let mut out = Picture::new(width, height);
        let mut x0 = 0;
        for p in pictures {
            out.blit(p, x0, 0);
            x0 += p.width;
        }
        out
    }

    /// This picture with `below` under it, left-aligned; the narrower one is padded on the
    /// right with the background.
    pub fn above(&self, below: &Picture) -> Picture {
        let mut out = Picture::new(self.width.max(below.width), self.height + below.height);
        out.blit(self, 0, 0);
        out.blit(below, 0, self.height);
        out
    }

    /// Copies `p` into this picture with its top left corner at `(x0, y0)` (it must fit).
    fn blit(&mut self, p: &Picture, x0: u32, y0: u32) {
        let (row_bytes, w) = (3 * self.width as usize, 3 * p.width as usize);
        for (y, row) in p.rgb.chunks_exact(w).enumerate() {
            let start = (y0 as usize + y) * row_bytes + 3 * x0 as usize;
            self.rgb[start..start + w].copy_from_slice(row);
        }
    }

    /// Writes the picture as an 8-bit RGB PNG, creating the parent directory if needed.
    pub fn write_png(&self, path: &Path) -> Result<(), PictureError> {
        let create = |source| PictureError::Create {
            path: path.to_owned(),
            source,
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(create)?;
        }
        let file = File::create(path).map_err(create)?;
        let encode = |source| PictureError::Encode {
            path: path.to_owned(),
            source,
        };
        let mut encoder = png::Encoder::new(BufWriter::new(file), self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(encode)?;
        writer.write_image_data(&self.rgb).map_err(encode)?;
        writer.finish().map_err(encode)
    }
}

impl Picture {
    /// Reads an 8-bit RGB PNG (as [`Picture::write_png`] writes).
    pub fn read_png(path: &Path) -> Result<Picture, PictureError> {
        let file = File::open(path).map_err(|source| PictureError::Open {
            path: path.to_owned(),
            source,
        })?;
        let decode = |source| PictureError::Decode {
            path: path.to_owned(),
            source,
        };
        let mut reader = png::Decoder::new(BufReader::new(file))
            .read_info()
            .map_err(decode)?;
        let (colour, depth) = reader.output_color_type();
        if (colour, depth) != (png::ColorType::Rgb, png::BitDepth::Eight) {
            return Err(PictureError::NotRgb8 {
                path: path.to_owned(),
                colour,
                depth,
            });
        }
        let info = reader.info();
        let (width, height) = (info.width, info.height);
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| PictureError::TooLarge {
                path: path.to_owned(),
                width,
                height,
            })?;
        let mut rgb = vec![0; size];
        let info = reader.next_frame(&mut rgb).map_err(decode)?;
        rgb.truncate(info.buffer_size());
        Ok(Picture {
            width: info.width,
            height: info.height,
            rgb,
        })
    }
}

/// Registers the bundled font as plotters' `sans-serif` family (once per process).
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the bundled DejaVu Sans is a valid font"));
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_by_side_places_pictures_left_to_right() {
        let mut a = Picture::new(2, 1);
        a.rgb[..3].copy_from_slice(&[1, 2, 3]);
        let mut b = Picture::new(3, 2);
        b.rgb[3 * 4..3 * 5].copy_from_slice(&[7, 8, 9]);
        let s = Picture::side_by_side(&[a, b.clone()]);
        assert_eq!((s.width, s.height), (5, 2));
        assert_eq!(s.pixel(0, 0), [1, 2, 3]);
        assert_eq!(s.pixel(3, 1), [7, 8, 9], "b's (1, 1) lands at (2 + 1, 1)");
        assert_eq!(s.pixel(0, 1), BACKGROUND, "a is padded below");
        let v = s.above(&b);
        assert_eq!((v.width, v.height), (5, 4));
        assert_eq!(v.pixel(1, 3), [7, 8, 9], "b's (1, 1) lands at (1, 2 + 1)");
        assert_eq!(v.pixel(4, 3), BACKGROUND, "b is padded on the right");
    }
}
