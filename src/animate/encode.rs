//! The two animation formats, written frame by frame from palette
//! indices, each frame as the rectangle that changed: GIF (its LZW
//! compressed in parallel, a batch at a time) and APNG (the `png` crate's
//! animated PNG). Both have one palette and loop forever.

use std::io::{self, Write};

use rayon::prelude::*;

use super::palette::{Palette, TRANSPARENT};
use super::{Format, Options};

/// Frames drawn and compressed together before they are written.
pub const BATCH: usize = 32;

/// An animation being written.
pub enum Writer<W: Write> {
    /// A GIF, the frames written so far (for their delays) and the last one.
    Gif(gif::Encoder<W>, Timing, Canvas),
    /// An APNG and the last frame.
    Apng(png::Writer<W>, Canvas),
}

/// When each frame of a GIF ends, in its hundredths of a second: frame k
/// shows from k/fps to (k + 1)/fps, rounded without drift.
pub struct Timing {
    fps: u32,
    written: u32,
}

impl Timing {
    fn next_delay(&mut self) -> u16 {
        let end = |k: u32| (u64::from(k) * 100 + u64::from(self.fps) / 2) / u64::from(self.fps);
        let delay = end(self.written + 1) - end(self.written);
        self.written += 1;
        // At most 100 frames per second: a delay of 1 to 100 hundredths.
        delay as u16
    }
}

impl<W: Write> Writer<W> {
    /// Starts a file of `frames` frames of `options`' size and rate.
    pub fn new(format: Format, out: W, options: &Options, frames: usize) -> io::Result<Self> {
        let (width, height) = options.size;
        let palette = Palette::fixed().bytes();
        match format {
            Format::Gif => {
                let mut gif = gif::Encoder::new(out, width as u16, height as u16, &palette)
                    .map_err(io::Error::other)?;
                gif.set_repeat(gif::Repeat::Infinite)
                    .map_err(io::Error::other)?;
                let timing = Timing {
                    fps: options.fps,
                    written: 0,
                };
                Ok(Writer::Gif(gif, timing, Canvas::default()))
            }
            Format::Apng => {
                let mut png = png::Encoder::new(out, width, height);
                png.set_color(png::ColorType::Indexed);
                png.set_depth(png::BitDepth::Eight);
                png.set_palette(palette);
                // Every entry opaque but the one of unchanged pixels.
                let mut alpha = vec![255u8; usize::from(TRANSPARENT) + 1];
                alpha[usize::from(TRANSPARENT)] = 0;
                png.set_trns(alpha);
                png.set_compression(png::Compression::Fast);
                let frames = u32::try_from(frames).map_err(io::Error::other)?;
                png.set_animated(frames, 0).map_err(io::Error::other)?;
                png.set_frame_delay(1, options.fps as u16)
                    .map_err(io::Error::other)?;
                let png = png.write_header().map_err(io::Error::other)?;
                Ok(Writer::Apng(png, Canvas::default()))
            }
        }
    }

    /// Writes a batch of frames (palette indices, row by row), in order.
    pub fn write(&mut self, frames: Vec<Vec<u8>>, (width, height): (u32, u32)) -> io::Result<()> {
        match self {
            Writer::Gif(gif, timing, canvas) => {
                let changes: Vec<gif::Frame> = (frames.into_iter())
                    .map(|indices| canvas.change(indices, (width, height)).gif())
                    .collect();
                let compressed: Vec<gif::Frame> = changes
                    .into_par_iter()
                    .map(|mut frame| {
                        frame.make_lzw_pre_encoded();
                        frame
                    })
                    .collect();
                for mut frame in compressed {
                    frame.delay = timing.next_delay();
                    gif.write_lzw_pre_encoded_frame(&frame)
                        .map_err(io::Error::other)?;
                }
                Ok(())
            }
            Writer::Apng(png, canvas) => frames.into_iter().try_for_each(|indices| {
                canvas
                    .change(indices, (width, height))
                    .write_png(png)
                    .map_err(io::Error::other)
            }),
        }
    }

    /// Ends the file.
    pub fn finish(self) -> io::Result<()> {
        match self {
            Writer::Gif(gif, ..) => gif.into_inner().map_err(io::Error::other)?.flush(),
            Writer::Apng(png, _) => png.finish().map_err(io::Error::other),
        }
    }
}

/// What a viewer shows after the frames written so far: each new frame is
/// written as the rectangle that changed, its unchanged pixels transparent
/// (most of a frame is the same background, and the film's view stands
/// still while the worm crosses it).
#[derive(Default)]
pub struct Canvas {
    shown: Vec<u8>,
}

/// A frame as written: a rectangle of palette indices.
struct Patch {
    left: u32,
    top: u32,
    width: u32,
    height: u32,
    indices: Vec<u8>,
}

impl Canvas {
    /// The patch that turns the canvas into `indices` (a whole frame of
    /// `size` pixels), and the canvas updated.
    fn change(&mut self, indices: Vec<u8>, (width, height): (u32, u32)) -> Patch {
        let whole = |indices: Vec<u8>| Patch {
            left: 0,
            top: 0,
            width,
            height,
            indices,
        };
        if self.shown.len() != indices.len() {
            self.shown = indices.clone();
            return whole(indices);
        }
        let w = width as usize;
        let changed: Vec<usize> = (0..height as usize)
            .filter(|&k| row(&indices, w, k) != row(&self.shown, w, k))
            .collect();
        let (Some(&top), Some(&bottom)) = (changed.first(), changed.last()) else {
            // Nothing changed: one transparent pixel.
            return Patch {
                width: 1,
                height: 1,
                indices: vec![TRANSPARENT],
                ..whole(Vec::new())
            };
        };
        let differ = |k: usize, i: usize| indices[k * w + i] != self.shown[k * w + i];
        let (left, right) = changed.iter().fold((w, 0), |(l, r), &k| {
            let first = (0..w).find(|&i| differ(k, i)).unwrap_or(l);
            let last = (0..w).rfind(|&i| differ(k, i)).unwrap_or(r);
            (l.min(first), r.max(last))
        });
        let mut patch = Vec::with_capacity((bottom - top + 1) * (right - left + 1));
        for k in top..=bottom {
            let (new, old) = (row(&indices, w, k), row(&self.shown, w, k));
            let pairs = new[left..=right].iter().zip(&old[left..=right]);
            patch.extend(pairs.map(|(&n, &o)| if n == o { TRANSPARENT } else { n }));
        }
        self.shown = indices;
        Patch {
            left: left as u32,
            top: top as u32,
            width: (right - left + 1) as u32,
            height: (bottom - top + 1) as u32,
            indices: patch,
        }
    }
}

/// Row `k` of a frame `width` pixels wide.
fn row(frame: &[u8], width: usize, k: usize) -> &[u8] {
    &frame[k * width..(k + 1) * width]
}

impl Patch {
    /// The patch as a GIF frame over the last (its delay still to set).
    fn gif(self) -> gif::Frame<'static> {
        let (width, height) = (self.width as u16, self.height as u16);
        let mut frame =
            gif::Frame::from_indexed_pixels(width, height, self.indices, Some(TRANSPARENT));
        (frame.left, frame.top) = (self.left as u16, self.top as u16);
        frame
    }

    /// Writes the patch as an APNG frame blended over the last.
    fn write_png<W: Write>(&self, png: &mut png::Writer<W>) -> Result<(), png::EncodingError> {
        png.reset_frame_position()?;
        png.set_frame_dimension(self.width, self.height)?;
        png.set_frame_position(self.left, self.top)?;
        png.set_blend_op(png::BlendOp::Over)?;
        png.write_image_data(&self.indices)
    }
}
