//! Things that change at given times.
//!
//! - [`GearSchedule`] (`GearSchedule` in the scene): the gait's a from each
//!   listed time on, taking effect at the first cycle that starts at or
//!   after it, so link lengths stay continuous (spec 02 §2.3: every link is
//!   back at l0 at a cycle's end).
//! - [`Scheduled`] (`Schedule(..)` in the scene): a datum of the worm, such
//!   as an actuator's stiffness, given as a function of time.

/// A sorted list of (time, a).
#[derive(Clone, Debug, PartialEq)]
pub struct GearSchedule {
    changes: Vec<(f64, usize)>,
}

impl GearSchedule {
    /// The schedule of `changes`, times increasing (the scene validates it).
    pub fn new(changes: Vec<(f64, usize)>) -> Self {
        Self { changes }
    }

    /// The a of a cycle starting at `t`: the last change at or before it,
    /// else `initial`.
    pub fn resting_at(&self, t: f64, initial: usize) -> usize {
        self.changes
            .iter()
            .take_while(|(at, _)| *at <= t)
            .last()
            .map_or(initial, |&(_, a)| a)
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

impl Scheduled {
    /// The value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        let (points, interpolate) = match self {
            Scheduled::Constant(value) => return *value,
            Scheduled::Points {
                points,
                interpolate,
            } => (points, *interpolate),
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
