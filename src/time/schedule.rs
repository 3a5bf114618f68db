//! Things that change at given times.
//!
//! - [`GearSchedule`] (`GearSchedule` in the scene): the gait's a from each
//!   listed time on, taking effect at the first cycle that starts at or
//!   after it, so link lengths stay continuous (spec 02 §2.3: every link is
//!   back at l0 at a cycle's end).
//! - [`Scheduled`] (`Schedule(..)` in the scene): a datum of the worm, such
//!   as an actuator's stiffness, given as a function of time.
//! - [`SpikeFailures`] (`spike_failures` in the scene): spikes that are off
//!   on time intervals.

/// A sorted list of (time, first mode A_1): the gear a is the mode's size
/// (spec 03 §4.4's gaits 1–3 are A_1 = {0}, {0, 2}, {0, 1, 2}).
#[derive(Clone, Debug, PartialEq)]
pub struct GearSchedule {
    changes: Vec<(f64, Vec<usize>)>,
}

impl GearSchedule {
    /// The schedule of `changes`, times increasing (the scene validates it).
    pub fn new(changes: Vec<(f64, Vec<usize>)>) -> Self {
        Self { changes }
    }

    /// The first mode of a cycle starting at `t`: the last change's at or
    /// before it, else `initial`.
    pub fn mode_at<'a>(&'a self, t: f64, initial: &'a [usize]) -> &'a [usize] {
        self.changes
            .iter()
            .take_while(|(at, _)| *at <= t)
            .last()
            .map_or(initial, |(_, mode)| mode)
    }
}

/// How a [`Scheduled`] value runs between its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolate {
    /// Each point's value holds until the next point.
    Step,
    /// Straight lines between the points.
    Linear,
}

/// A datum that may change in time (an actuator's c or k00, a load Γ):
/// constant, or given at increasing times, the first value before the
/// first time and the last after the last (spec 03 §4.2's failing
/// actuator: `Step` for the spring that breaks at t = 10, `Linear` for the
/// damper that fades from t = 20 to 30).
#[derive(Clone, Debug, PartialEq)]
pub enum Scheduled {
    /// The same value at all times.
    Constant(f64),
    /// (t, value) pairs, times strictly increasing (the scene validates it).
    Points {
        /// The (t, value) pairs.
        points: Vec<(f64, f64)>,
        /// Between them.
        interpolate: Interpolate,
    },
}

/// A schedule's (t, value) points and how it runs between them.
type Pieces<'a> = (&'a [(f64, f64)], Interpolate);

impl Scheduled {
    /// The points and their interpolation, or the constant value.
    fn points(&self) -> Result<Pieces<'_>, f64> {
        match self {
            Scheduled::Constant(value) => Err(*value),
            Scheduled::Points {
                points,
                interpolate,
            } => Ok((points, *interpolate)),
        }
    }

    /// The value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        let (points, interpolate) = match self.points() {
            Ok(points) => points,
            Err(constant) => return constant,
        };
        let after = points.partition_point(|(at, _)| *at <= t);
        match (after.checked_sub(1), points.get(after)) {
            (None, _) => points.first().map_or(0.0, |p| p.1),
            (Some(i), None) => points[i].1,
            (Some(i), Some(&(t1, v1))) => {
                let (t0, v0) = points[i];
                match interpolate {
                    Interpolate::Step => v0,
                    Interpolate::Linear => v0 + (v1 - v0) * (t - t0) / (t1 - t0),
                }
            }
        }
    }

    /// Its mean over [from, to] (`from` < `to`): what a fixed step of that
    /// span must apply for the right impulse when the value jumps or bends
    /// inside it (exact: the schedule is piecewise constant or linear).
    pub fn mean_over(&self, from: f64, to: f64) -> f64 {
        let (points, interpolate) = match self.points() {
            Ok(points) => points,
            Err(constant) => return constant,
        };
        let inside = points.iter().map(|p| p.0).filter(|&t| from < t && t < to);
        let cuts: Vec<f64> = std::iter::once(from).chain(inside).chain([to]).collect();
        let integral: f64 = cuts
            .windows(2)
            .map(|piece| {
                let (u, v) = (piece[0], piece[1]);
                let value = match interpolate {
                    Interpolate::Step => self.at(u),
                    Interpolate::Linear => 0.5 * (self.at(u) + self.at(v)),
                };
                value * (v - u)
            })
            .sum();
        integral / (to - from)
    }

    /// The largest value it takes.
    pub fn max(&self) -> f64 {
        match self {
            Scheduled::Constant(value) => *value,
            Scheduled::Points { points, .. } => {
                points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }
}

/// Spikes that are off for a while (spec 03 §4.3's accidents): point i
/// touches no ground law while t ∈ [from, to) of one of its entries, as a
/// point without a spike (λ_i ≡ 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpikeFailures(pub Vec<SpikeFailure>);

/// One entry of [`SpikeFailures`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpikeFailure {
    /// The point (head 0).
    pub point: usize,
    /// From this time on.
    pub from: f64,
    /// Until this time (may be ∞).
    pub to: f64,
}

impl SpikeFailures {
    /// Whether point `i`'s spike is off at `t`.
    pub fn is_broken(&self, i: usize, t: f64) -> bool {
        self.0
            .iter()
            .any(|f| f.point == i && (f.from..f.to).contains(&t))
    }
}
