//! Trajectory samples for `trajectory.csv` and the app's plots.
//!
//! A sample is not a copy of the measurement: each worm's samples are rows
//! of one flat `f64` buffer (x_i, ẋ_i, λ_i, μ_j, the theory's x_i and Σλ, σ
//! and w, the feet on a curve, the tracking loops), reserved for the whole
//! run when the recorder is made. Recording therefore allocates nothing
//! per sample, and a run that keeps only its summary
//! ([`Recording::Summary`]) keeps no samples at all.

use crate::physics::WormMeasurement;
use crate::scene::Recording;
use crate::theory::FeedbackSample;
use crate::theory::WormTheory;

/// What the terrain adds to `trajectory.csv` (docs/src/cli.md): nothing on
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

/// Where each quantity sits in one worm's row. Fixed for a run: the
/// points, the terrain and which loops exist do not change.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Layout {
    points: usize,
    /// σ and w exist (the central equation).
    central: bool,
    /// The feet's plane x and y are kept (a curved terrain).
    feet: bool,
    /// The simulation's and the reference's tracking loops exist.
    feedback: (bool, bool),
}

impl Layout {
    fn of(m: &WormMeasurement, theory: &WormTheory, terrain: TerrainColumns) -> Self {
        Self {
            points: m.positions.len(),
            central: theory.central().is_some(),
            feet: terrain == TerrainColumns::Curve,
            feedback: (m.feedback.is_some(), theory.feedback().is_some()),
        }
    }

    /// k, e_j and u_j of one loop.
    fn loop_width(&self) -> usize {
        1 + 2 * (self.points - 1)
    }

    fn width(&self) -> usize {
        let n = self.points;
        let feet = if self.feet { 2 * n } else { 0 };
        let loops = usize::from(self.feedback.0) + usize::from(self.feedback.1);
        // x, v, λ, μ, theory x, theory Σλ, σ, w.
        4 * n + (n - 1) + 3 + feet + loops * self.loop_width()
    }
}

/// One worm's samples: fixed-width rows in one buffer.
#[derive(Clone, Debug)]
struct Trace {
    layout: Layout,
    values: Vec<f64>,
}

impl Trace {
    /// Appends a row; `theory_x` is a buffer.
    fn push(&mut self, m: &WormMeasurement, theory: &WormTheory, theory_x: &mut Vec<f64>) {
        let v = &mut self.values;
        v.extend_from_slice(&m.positions);
        v.extend_from_slice(&m.velocities);
        v.extend_from_slice(&m.spike_forces);
        v.extend_from_slice(&m.link_forces);
        theory.positions_into(theory_x);
        v.extend_from_slice(theory_x);
        let central = theory.central();
        v.push(theory.ground_sum());
        v.push(central.map_or(f64::NAN, |(sigma, _)| sigma));
        v.push(central.map_or(f64::NAN, |(_, w)| w));
        if self.layout.feet {
            v.extend(m.feet.iter().map(|p| p.x));
            v.extend(m.feet.iter().map(|p| p.y));
        }
        if let Some(f) = &m.feedback {
            push_loop(v, f.gain, &f.errors, &f.inputs);
        }
        if let Some(closed_loop) = theory.closed_loop() {
            push_loop(
                v,
                closed_loop.gain(),
                closed_loop.errors(),
                closed_loop.inputs(),
            );
        }
    }
}

fn push_loop(values: &mut Vec<f64>, gain: f64, errors: &[f64], inputs: &[f64]) {
    values.push(gain);
    values.extend_from_slice(errors);
    values.extend_from_slice(inputs);
}

/// One worm at one sample time: a view into the recorder's buffer.
#[derive(Clone, Copy, Debug)]
pub struct WormSample<'a> {
    layout: Layout,
    row: &'a [f64],
}

impl<'a> WormSample<'a> {
    /// Per-point block `block` of the row (x, v, λ, μ, theory x); μ has
    /// one value less than the others.
    fn column(&self, block: usize, len: usize) -> &'a [f64] {
        let n = self.layout.points;
        let start = if block <= 3 { block * n } else { 4 * n - 1 };
        &self.row[start..start + len]
    }

    /// What follows the per-point blocks: Σλ, σ, w, feet, loops.
    fn tail(&self) -> &'a [f64] {
        &self.row[5 * self.layout.points - 1..]
    }

    /// The simulation's x_i (arc length s_i on a curve).
    pub fn positions(&self) -> &'a [f64] {
        self.column(0, self.layout.points)
    }

    /// The simulation's ẋ_i along the ground.
    pub fn velocities(&self) -> &'a [f64] {
        self.column(1, self.layout.points)
    }

    /// The spikes' (or the ground's) forces λ_i.
    pub fn spike_forces(&self) -> &'a [f64] {
        self.column(2, self.layout.points)
    }

    /// The link forces μ_j, link 1 first.
    pub fn link_forces(&self) -> &'a [f64] {
        self.column(3, self.layout.points - 1)
    }

    /// The theory's x_i.
    pub fn theory_positions(&self) -> &'a [f64] {
        self.column(4, self.layout.points)
    }

    /// The theory's ground resultant Σλ over the last step (N λ* under
    /// kinematic drive).
    pub fn theory_spike_sum(&self) -> f64 {
        self.tail()[0]
    }

    /// σ(t) of the central equation (kinematic drive on spikes only).
    pub fn sigma(&self) -> Option<f64> {
        self.layout.central.then(|| self.tail()[1])
    }

    /// The theory's skid speed w (kinematic drive on spikes only).
    pub fn w(&self) -> Option<f64> {
        self.layout.central.then(|| self.tail()[2])
    }

    /// The feet's plane x and y, on a curved terrain.
    pub fn feet(&self) -> Option<(&'a [f64], &'a [f64])> {
        let n = self.layout.points;
        let feet = &self.tail()[3..];
        self.layout.feet.then(|| (&feet[..n], &feet[n..2 * n]))
    }

    /// The simulation's λ-tracking loop, under an adaptive input.
    pub fn feedback(&self) -> Option<FeedbackView<'a>> {
        self.layout.feedback.0.then(|| self.feedback_at(0))
    }

    /// The reference's λ-tracking loop, under an adaptive input.
    pub fn theory_feedback(&self) -> Option<FeedbackView<'a>> {
        let before = usize::from(self.layout.feedback.0);
        self.layout.feedback.1.then(|| self.feedback_at(before))
    }

    fn feedback_at(&self, index: usize) -> FeedbackView<'a> {
        let feet = if self.layout.feet {
            2 * self.layout.points
        } else {
            0
        };
        let width = self.layout.loop_width();
        let start = 3 + feet + index * width;
        let block = &self.tail()[start..start + width];
        let links = self.layout.points - 1;
        FeedbackView {
            gain: block[0],
            errors: &block[1..1 + links],
            inputs: &block[1 + links..],
        }
    }

    /// The simulation's centre of mass x*.
    pub fn centre_of_mass(&self) -> f64 {
        crate::buffers::mean(self.positions())
    }

    /// The theory's centre of mass x*.
    pub fn theory_centre_of_mass(&self) -> f64 {
        crate::buffers::mean(self.theory_positions())
    }
}

/// A tracking loop's k, e_j and u_j in a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeedbackView<'a> {
    /// k.
    pub gain: f64,
    /// e_j, link 1 first.
    pub errors: &'a [f64],
    /// u_j.
    pub inputs: &'a [f64],
}

impl FeedbackView<'_> {
    /// An owned copy.
    pub fn to_sample(&self) -> FeedbackSample {
        FeedbackSample {
            gain: self.gain,
            errors: self.errors.to_vec(),
            inputs: self.inputs.to_vec(),
        }
    }
}

/// Samples at a fixed stride of steps, starting with t = 0.
#[derive(Clone, Debug)]
pub struct Recorder {
    /// Worm names, in scene order.
    pub names: Vec<String>,
    /// The terrain's columns.
    pub terrain: TerrainColumns,
    stride: u64,
    recording: Recording,
    /// Samples the run will take (the buffers are reserved for them).
    expected: usize,
    times: Vec<f64>,
    traces: Vec<Trace>,
    /// The theory's x_i of the worm being sampled (a buffer).
    theory_x: Vec<f64>,
}

impl Recorder {
    /// A recorder that keeps every `stride`-th step (at least every step)
    /// of a run of `total_steps`, or nothing but the summary.
    pub fn new(names: Vec<String>, (sample_every, dt): (f64, f64), total_steps: u64) -> Self {
        let stride = ((sample_every / dt).round() as u64).max(1);
        let expected = usize::try_from(total_steps / stride + 1).unwrap_or(usize::MAX);
        Self {
            names,
            terrain: TerrainColumns::Flat,
            stride,
            recording: Recording::Samples,
            expected,
            times: Vec::new(),
            traces: Vec::new(),
            theory_x: Vec::new(),
        }
    }

    /// Keeps only the summary from now on (no samples) if `recording` says so.
    pub fn set_recording(&mut self, recording: Recording) {
        self.recording = recording;
    }

    /// Whether step number `step` is sampled.
    pub fn wants(&self, step: u64) -> bool {
        self.recording == Recording::Samples && step.is_multiple_of(self.stride)
    }

    /// Adds a sample at `t` from every worm's measurement and theory.
    pub fn push(&mut self, t: f64, measured: &[WormMeasurement], theories: &[WormTheory]) {
        if self.recording == Recording::Summary {
            return;
        }
        if self.traces.is_empty() {
            self.lay_out(measured, theories);
        }
        self.times.push(t);
        for ((trace, m), theory) in self.traces.iter_mut().zip(measured).zip(theories) {
            trace.push(m, theory, &mut self.theory_x);
        }
    }

    /// The rows' layouts from the first sample, with every buffer
    /// reserved for the whole run.
    fn lay_out(&mut self, measured: &[WormMeasurement], theories: &[WormTheory]) {
        // A run longer than this many values grows its buffers as it goes.
        const RESERVED_VALUES: usize = 1 << 28;
        self.times.reserve(self.expected.min(RESERVED_VALUES));
        self.traces = (measured.iter().zip(theories))
            .map(|(m, theory)| {
                let layout = Layout::of(m, theory, self.terrain);
                let values = self.expected.saturating_mul(layout.width());
                Trace {
                    layout,
                    values: Vec::with_capacity(values.min(RESERVED_VALUES)),
                }
            })
            .collect();
    }

    /// This recorder's samples, leaving it empty.
    pub fn take(&mut self) -> Recorder {
        let empty = Recorder {
            names: Vec::new(),
            terrain: self.terrain,
            stride: self.stride,
            recording: self.recording,
            expected: 0,
            times: Vec::new(),
            traces: Vec::new(),
            theory_x: Vec::new(),
        };
        std::mem::replace(self, empty)
    }

    /// The recorders of simultaneous runs (a herd's groups, same dt and
    /// sampling) as one: their worms side by side, in order.
    pub fn side_by_side(parts: Vec<Recorder>) -> Recorder {
        let mut parts = parts.into_iter();
        let Some(mut whole) = parts.next() else {
            return Recorder::new(Vec::new(), (1.0, 1.0), 0);
        };
        for part in parts {
            whole.names.extend(part.names);
            whole.traces.extend(part.traces);
        }
        whole
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True before the first sample (or when only the summary is kept).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Worm `w` at sample `k`.
    pub fn sample(&self, k: usize, w: usize) -> WormSample<'_> {
        let trace = &self.traces[w];
        let width = trace.layout.width();
        WormSample {
            layout: trace.layout,
            row: &trace.values[k * width..(k + 1) * width],
        }
    }

    /// Worm `w`'s samples with their times.
    pub fn worm(
        &self,
        w: usize,
    ) -> impl DoubleEndedIterator<Item = (f64, WormSample<'_>)> + Clone + '_ {
        (0..self.len()).map(move |k| (self.times[k], self.sample(k, w)))
    }

    /// Bytes the samples take (reserved buffers included).
    pub fn bytes(&self) -> usize {
        let traces: usize = self.traces.iter().map(|t| t.values.capacity()).sum();
        (traces + self.times.capacity()) * size_of::<f64>()
    }
}

impl PartialEq for Recorder {
    /// The same samples, bit for bit (NaN equal to NaN: σ is NaN where it
    /// does not exist).
    fn eq(&self, other: &Self) -> bool {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        self.names == other.names
            && self.terrain == other.terrain
            && bits(&self.times) == bits(&other.times)
            && self.traces.len() == other.traces.len()
            && (self.traces.iter().zip(&other.traces))
                .all(|(a, b)| a.layout == b.layout && bits(&a.values) == bits(&b.values))
    }
}
