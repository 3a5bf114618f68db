//! Trajectory samples for `trajectory.csv` and the app's plots.

use crate::physics::WormMeasurement;
use crate::theory::WormTheory;

/// One sample of one worm.
#[derive(Clone, Debug, PartialEq)]
pub struct WormSample {
    /// The simulation's measurement.
    pub sim: WormMeasurement,
    /// The theory's x_i.
    pub theory_positions: Vec<f64>,
    /// The theory's spike resultant Σλ (N λ* under kinematic drive) over the last step.
    pub theory_spike_sum: f64,
    /// σ(t) and w of the central equation (kinematic drive only).
    pub sigma: Option<f64>,
    /// The theory's skid speed w (kinematic drive only).
    pub w: Option<f64>,
    /// The reference's λ-tracking loop (adaptive input only).
    pub theory_feedback: Option<crate::control::FeedbackSample>,
}

/// What the terrain adds to `trajectory.csv` (DESIGN.md): nothing on
/// Flat; on a Slope `s<i>` (= the `x<i>` along it, as ever) and the height
/// `y<i>`; on a curved terrain `x<i>` is the plane's x of each point's foot
/// and `s<i>`, `y<i>` its arc length and height.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum TerrainColumns {
    /// Level ground: no more columns.
    #[default]
    Flat,
    /// A straight slope of this inclination (radians).
    Slope(f64),
    /// A curved terrain.
    Curve,
}

/// Samples at a fixed stride of steps, starting with t = 0.
#[derive(Clone, Debug)]
pub struct Recorder {
    /// Worm names, in scene order.
    pub names: Vec<String>,
    /// The terrain's columns.
    pub terrain: TerrainColumns,
    stride: u64,
    /// (t, one sample per worm).
    pub samples: Vec<(f64, Vec<WormSample>)>,
}

impl Recorder {
    /// A recorder that keeps every `stride`-th step (at least every step).
    pub fn new(names: Vec<String>, sample_every: f64, dt: f64) -> Self {
        let stride = ((sample_every / dt).round() as u64).max(1);
        Self {
            names,
            terrain: TerrainColumns::Flat,
            stride,
            samples: Vec::new(),
        }
    }

    /// Whether step number `step` is sampled.
    pub fn wants(&self, step: u64) -> bool {
        step.is_multiple_of(self.stride)
    }

    /// Adds a sample at `t` from every worm's measurement and theory.
    pub fn push(&mut self, t: f64, worms: &[(&WormMeasurement, &WormTheory)]) {
        let row = worms
            .iter()
            .map(|(m, theory)| WormSample {
                sim: (*m).clone(),
                theory_positions: theory.positions(),
                theory_spike_sum: theory.ground_sum(),
                sigma: theory.central().map(|(sigma, _)| sigma),
                w: theory.central().map(|(_, w)| w),
                theory_feedback: theory.feedback(),
            })
            .collect();
        self.samples.push((t, row));
    }
}
