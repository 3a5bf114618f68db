//! A frame's pixels: the picture stroked through a [`Pen`] onto an RGB
//! bitmap (plotters' anti-aliased lines, two pixels wide as the app's
//! gizmos), with the time in a corner, then reduced to the palette.

use plotters::prelude::DrawingBackend;
use plotters::prelude::{BitMapBackend, IntoFont, RGBAColor, TextStyle};
use rayon::prelude::*;

use super::Options;
use super::camera::{Aim, Camera};
use super::cast::Cast;
use super::palette::{Palette, to_bytes};
use crate::picture::{BACKGROUND, Colour, Foot, Pen, V2, WHITE};
use crate::report::Recorder;

/// Draws the frames showing `shots` (a sample of the recorder and where
/// the frame aims along the ground), in parallel, as palette indices.
pub fn draw_batch(
    cast: &Cast,
    recorder: &Recorder,
    camera: &Camera,
    options: &Options,
    shots: &[(usize, Aim)],
) -> Vec<Vec<u8>> {
    crate::report::plot::ensure_font();
    shots
        .par_iter()
        .map(|&shot| {
            let rgb = draw_frame(cast, recorder, camera, options.size, shot);
            Palette::fixed().indices(&rgb, options.size.0 as usize)
        })
        .collect()
}

/// Sample `k` of the run as an RGB frame of `size` pixels, aimed by `aim`.
pub(super) fn draw_frame(
    cast: &Cast,
    recorder: &Recorder,
    camera: &Camera,
    size: (u32, u32),
    (k, aim): (usize, Aim),
) -> Vec<u8> {
    let t = recorder.times()[k];
    let mut pixels = to_bytes(BACKGROUND).repeat(size.0 as usize * size.1 as usize);
    {
        let mut canvas = Canvas {
            backend: BitMapBackend::with_buffer(&mut pixels, size),
            centre: aim.centre,
            per_pixel: camera.per_pixel,
            size,
        };
        let mut feet: Vec<Foot> = Vec::new();
        for (w, actor) in cast.actors().iter().enumerate() {
            let sample = recorder.sample(k, w);
            actor.feet_into(&sample, &mut feet);
            let look = actor.look(w, t, &sample, &feet);
            let reach = camera.reach(actor.unit());
            look.draw(
                &mut canvas,
                &camera.ground,
                &cast.terrain.patches,
                (aim.along, reach),
            );
        }
        canvas.label(&format!("t = {t:.2} s"), aim.label);
    }
    pixels
}

/// The bitmap as the picture's pen: the plane mapped to pixels.
struct Canvas<'a> {
    backend: BitMapBackend<'a>,
    /// The plane's point at the frame's centre.
    centre: V2,
    per_pixel: f32,
    size: (u32, u32),
}

impl Canvas<'_> {
    /// Pixel coordinates (right and down) of a point of the plane.
    fn pixel(&self, p: V2) -> [f32; 2] {
        [
            (p.x - self.centre.x) / self.per_pixel + 0.5 * self.size.0 as f32,
            (self.centre.y - p.y) / self.per_pixel + 0.5 * self.size.1 as f32,
        ]
    }

    /// The time, its top left at `at` (kept inside the frame).
    fn label(&mut self, text: &str, at: V2) {
        let white = rgba(WHITE);
        let style = TextStyle::from(("sans-serif", 15).into_font()).color(&white);
        let [x, y] = self.pixel(at);
        let top = (y.round() as i32).clamp(4, self.size.1 as i32 - 20);
        // Drawing into memory cannot fail.
        let _ = self.backend.draw_text(text, &style, (x as i32 + 8, top));
    }
}

impl Pen for Canvas<'_> {
    fn line(&mut self, from: V2, to: V2, colour: Colour) {
        let (w, h) = (self.size.0 as f32, self.size.1 as f32);
        let Some([a, b]) = clip([self.pixel(from), self.pixel(to)], [w, h]) else {
            return;
        };
        let colour = rgba(colour);
        // Two pixels wide: the line and its neighbour across its main direction.
        let steep = (b[1] - a[1]).abs() > (b[0] - a[0]).abs();
        let beside = |p: [f32; 2]| {
            if steep {
                [p[0] + 1.0, p[1]]
            } else {
                [p[0], p[1] + 1.0]
            }
        };
        for (p, q) in [(a, b), (beside(a), beside(b))] {
            // Drawing into memory cannot fail.
            let _ = self.backend.draw_line(coord(p), coord(q), &colour);
        }
    }

    fn circle(&mut self, centre: V2, radius: f32, colour: Colour) {
        let [x, y] = self.pixel(centre);
        let r = (radius / self.per_pixel).max(1.0);
        let (w, h) = (self.size.0 as f32, self.size.1 as f32);
        if x + r < 0.0 || y + r < 0.0 || x - r > w || y - r > h {
            return;
        }
        let colour = rgba(colour);
        for ring in [r, r - 1.0] {
            if ring >= 1.0 {
                // Drawing into memory cannot fail.
                let _ =
                    self.backend
                        .draw_circle(coord([x, y]), ring.round() as u32, &colour, false);
            }
        }
    }
}

fn coord([x, y]: [f32; 2]) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

fn rgba(colour: Colour) -> RGBAColor {
    let [r, g, b] = to_bytes(colour);
    RGBAColor(r, g, b, f64::from(colour.rgba[3]))
}

/// The part of the segment `[a, b]` inside the frame (of `size` pixels,
/// a pixel's margin around it), or `None` (Liang–Barsky).
fn clip([a, b]: [[f32; 2]; 2], size: [f32; 2]) -> Option<[[f32; 2]; 2]> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for k in 0..2 {
        for (p, q) in [(-d[k], a[k] + 2.0), (d[k], size[k] + 2.0 - a[k])] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
                continue;
            }
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    let at = |t: f32| [a[0] + t * d[0], a[1] + t * d[1]];
    (t0 <= t1).then(|| [at(t0), at(t1)])
}
