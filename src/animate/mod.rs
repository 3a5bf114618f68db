//! Animations of a run: the worm on its terrain as the app draws it
//! ([`crate::picture`]), with the theory's ghost and the points' modes,
//! frame by frame from the run's samples, written as GIF or APNG without
//! a window. `vermis run --animate` and the app's export both write one
//! through [`write()`], so they are the same file for the same run.
//!
//! - [`cast`]: the worms of a run, what the samples do not say;
//! - [`camera`]: where each frame looks;
//! - [`raster`]: a frame's pixels, stroked through the picture's pen;
//! - [`palette`]: the fixed 256 colours every frame is reduced to;
//! - [`encode`]: the GIF and APNG writers;
//! - [`still`]: single frames of a running session (an environment's render).

pub mod camera;
pub mod cast;
pub mod encode;
pub mod palette;
pub mod raster;
pub mod still;

use std::path::{Path, PathBuf};

pub use cast::Cast;

use crate::report::Recorder;
use crate::scene::{Recording, Scene};

/// Frames per second at most: GIF counts delays in hundredths of a second.
pub const MAX_FPS: u32 = 100;
/// A frame's width and height, pixels.
const SIZES: std::ops::RangeInclusive<u32> = 16..=4096;

/// How an animation is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Frames per second of the animation.
    pub fps: u32,
    /// Width and height, pixels.
    pub size: (u32, u32),
    /// Simulated seconds per second of the animation (1: real time).
    pub speed: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            fps: 25,
            size: (640, 360),
            speed: 1.0,
        }
    }
}

impl Options {
    /// The options, or why they cannot be drawn.
    pub fn new(fps: u32, size: (u32, u32), speed: f64) -> Result<Self, AnimateError> {
        if !(1..=MAX_FPS).contains(&fps) {
            return Err(AnimateError::Fps(fps));
        }
        if !SIZES.contains(&size.0) || !SIZES.contains(&size.1) {
            return Err(AnimateError::Size(size));
        }
        if !(speed.is_finite() && speed > 0.0 && speed <= 1e6) {
            return Err(AnimateError::Speed(speed));
        }
        Ok(Self { fps, size, speed })
    }

    /// Simulated seconds between frames.
    fn frame_interval(&self) -> f64 {
        self.speed / f64::from(self.fps)
    }

    /// Whether samples `every` simulated seconds are enough: a frame per
    /// sample at most (100 per second on samples every 0.01 s).
    fn check_samples(&self, every: f64) -> Result<(), AnimateError> {
        let needed = self.frame_interval();
        if needed < every * (1.0 - 1e-9) {
            return Err(AnimateError::TooFine {
                fps: self.fps,
                speed: self.speed,
                needed,
                every,
            });
        }
        Ok(())
    }

    /// Whether a run of `scene` will keep the samples these options need,
    /// known before it runs.
    pub fn check_scene(&self, scene: &Scene) -> Result<(), AnimateError> {
        if scene.output.record == Recording::Summary {
            return Err(AnimateError::NoSamples);
        }
        // The recorder's stride: a whole number of steps.
        let dt = scene.physics.dt;
        let every = (scene.output.sample_every / dt).round().max(1.0) * dt;
        self.check_samples(every)
    }

    /// Simulated time of frame `k`.
    fn time(&self, k: usize) -> f64 {
        k as f64 * self.frame_interval()
    }
}

/// The file formats, by the path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.gif`: plays everywhere.
    Gif,
    /// `.apng` or `.png`: an animated PNG (a still viewer shows frame 0).
    Apng,
}

impl Format {
    /// The format `path`'s extension names.
    pub fn of(path: &Path) -> Result<Self, AnimateError> {
        let extension = path.extension().and_then(|e| e.to_str());
        match extension.map(str::to_ascii_lowercase).as_deref() {
            Some("gif") => Ok(Format::Gif),
            Some("apng" | "png") => Ok(Format::Apng),
            _ => Err(AnimateError::Format(path.to_path_buf())),
        }
    }
}

/// Why an animation was not written.
#[derive(Debug, thiserror::Error)]
pub enum AnimateError {
    /// An extension of neither format.
    #[error("{0}: an animation is written as .gif, .apng or .png")]
    Format(PathBuf),
    /// Frames per second out of range.
    #[error("--fps {0}: frames per second must be a whole number from 1 to {MAX_FPS}")]
    Fps(u32),
    /// A frame too small or too large.
    #[error("--size {}x{}: width and height must be from 16 to 4096 pixels", .0.0, .0.1)]
    Size((u32, u32)),
    /// A playback speed that is not a positive number.
    #[error("--speed {0}: simulated seconds per second must be a number in (0, 1e6]")]
    Speed(f64),
    /// A run that kept no samples.
    #[error(
        "the run kept no samples (`output: (record: Summary)`, or it has not started), and an animation is drawn from them"
    )]
    NoSamples,
    /// Frames closer than the samples.
    #[error(
        "{fps} frames per second at {speed}× need a sample every {needed:.4} s, \
         and the run samples every {every:.4} s: lower --fps, raise --speed or \
         sample more often (`output: (sample_every: ..)`)"
    )]
    TooFine {
        /// The frames per second asked for.
        fps: u32,
        /// The playback speed asked for.
        speed: f64,
        /// Simulated seconds between frames.
        needed: f64,
        /// Simulated seconds between samples.
        every: f64,
    },
    /// Writing the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The animation's path.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
}

/// What was written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Written {
    /// Frames in the file.
    pub frames: usize,
    /// Its size, bytes.
    pub bytes: u64,
}

/// Writes the animation of `cast`'s run from its samples in `recorder` to
/// `path` (GIF or APNG by the extension). The same run, options and path
/// give the same bytes.
pub fn write(
    path: &Path,
    cast: &Cast,
    recorder: &Recorder,
    options: &Options,
) -> Result<Written, AnimateError> {
    let format = Format::of(path)?;
    let samples = frame_samples(recorder, options)?;
    let io = |source| AnimateError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io)?;
    let out = std::io::BufWriter::new(file);
    let mut frames = encode::Writer::new(format, out, options, samples.len()).map_err(io)?;
    let camera = camera::Camera::new(cast, recorder, &samples, options.size);
    let along = samples
        .iter()
        .map(|&k| recorder.sample(k, 0).centre_of_mass() as f32);
    let shots: Vec<_> = samples.iter().copied().zip(camera.aims(along)).collect();
    // Frames are drawn in parallel batches and written in order, so that
    // memory holds one batch whatever the run's length.
    for batch in shots.chunks(encode::BATCH) {
        let drawn = raster::draw_batch(cast, recorder, &camera, options, batch);
        frames.write(drawn, options.size).map_err(io)?;
    }
    frames.finish().map_err(io)?;
    Ok(Written {
        frames: samples.len(),
        bytes: std::fs::metadata(path).map_err(io)?.len(),
    })
}

/// The sample each frame shows: the one nearest its time, through the
/// run's last sample.
fn frame_samples(recorder: &Recorder, options: &Options) -> Result<Vec<usize>, AnimateError> {
    let times = recorder.times();
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return Err(AnimateError::NoSamples);
    };
    let needed = options.frame_interval();
    options.check_samples(times.get(1).map_or(needed, |&t| t - first))?;
    let frames = ((last - first) / needed + 1e-9).floor() as usize + 1;
    Ok((0..frames)
        .map(|k| {
            let t = first + options.time(k);
            let after = times.partition_point(|&s| s < t).min(times.len() - 1);
            match after {
                0 => 0,
                _ if t - times[after - 1] <= times[after] - t => after - 1,
                _ => after,
            }
        })
        .collect())
}
