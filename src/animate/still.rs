//! Frames of a running session, one at a time, drawn as the films are
//! (the same cast, camera and raster): what an environment's
//! `render_mode="rgb_array"` returns. The scale never shrinks between two
//! frames of one [`Stills`], so that a video of an episode does not breathe
//! with the worm's length; the frame is centred on the first worm.

use super::camera::Camera;
use super::cast::Cast;
use super::{AnimateError, SIZES, raster};
use crate::report::Recorder;
use crate::session::Session;

/// Frames of one session's episode, `size` pixels each.
#[derive(Clone, Debug)]
pub struct Stills {
    size: (u32, u32),
    /// The largest scale (scene units per pixel) drawn so far.
    per_pixel: f32,
}

impl Stills {
    /// Frames of `size` pixels (width, height), or why not.
    pub fn new(size: (u32, u32)) -> Result<Self, AnimateError> {
        if !SIZES.contains(&size.0) || !SIZES.contains(&size.1) {
            return Err(AnimateError::Size(size));
        }
        Ok(Self {
            size,
            per_pixel: 0.0,
        })
    }

    /// The frames' size, pixels (width, height).
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The session as it is now, as RGB bytes, rows top down
    /// (height × width × 3).
    pub fn draw(&mut self, session: &Session) -> Vec<u8> {
        let cast = Cast::of(std::slice::from_ref(session));
        let mut recorder = Recorder::new(session.recorder.names.clone(), (1.0, 1.0), 1);
        recorder.terrain = session.recorder.terrain;
        recorder.push(session.world.time(), &session.latest, &session.theories);
        let mut camera = Camera::new(&cast, &recorder, &[0], self.size);
        self.per_pixel = self.per_pixel.max(camera.per_pixel);
        camera.per_pixel = self.per_pixel;
        let along = recorder.sample(0, 0).centre_of_mass() as f32;
        let aim = camera.aims([along])[0];
        crate::report::plot::ensure_font();
        raster::draw_frame(&cast, &recorder, &camera, self.size, (0, aim))
    }
}
