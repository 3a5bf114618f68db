//! Link rates commanded step by step: the program of a worm whose links a
//! learning agent (or any outer loop) moves, rather than a gait.
//!
//! From the command at t0 each link moves at its commanded rate r_j until
//! the next command, l_j(t) = l_j(t0) + r_j (t − t0), and stops at the
//! bounds of its stroke [min_j, max_j] (a real actuator's travel). A
//! command starts where the program it replaces stood at t0, so the
//! lengths stay continuous and only the rates jump.

use crate::theory::{LinkProgram, LinkState};

/// Piecewise-linear link lengths from commanded rates.
#[derive(Clone, Debug, PartialEq)]
pub struct CommandedLinks {
    /// Time t0 of the command.
    since: f64,
    /// l_j(t0).
    start: Vec<f64>,
    /// r_j.
    rates: Vec<f64>,
    /// [min_j, max_j] of every link.
    strokes: Vec<(f64, f64)>,
    /// The time scale the theory sub-steps on (the replaced gait's).
    time_scale: f64,
}

impl CommandedLinks {
    /// Links that stand at `start` (clamped into `strokes`) at `since` and
    /// move at `rates` within `strokes`; `time_scale` is that of the motion they replace (the
    /// theory integrates 500 sub-steps per scale).
    ///
    /// # Panics
    /// If the three lists differ in length.
    pub fn new(
        since: f64,
        start: Vec<f64>,
        rates: &[f64],
        strokes: Vec<(f64, f64)>,
        time_scale: f64,
    ) -> Self {
        assert!(start.len() == rates.len() && rates.len() == strokes.len());
        let start: Vec<f64> = (start.iter().zip(&strokes))
            .map(|(&l, &(min, max))| l.clamp(min, max))
            .collect();
        Self {
            since,
            start,
            rates: rates.to_vec(),
            strokes,
            time_scale,
        }
    }

    /// [min_j, max_j] of link `j`.
    pub fn stroke_of(&self, j: usize) -> (f64, f64) {
        self.strokes[j]
    }

    /// The widest stroke max_j − min_j.
    pub fn largest_stroke(&self) -> f64 {
        (self.strokes.iter()).fold(0.0, |widest, (min, max)| f64::max(widest, max - min))
    }

    /// When link `j` reaches the end of its stroke it moves towards (∞ if
    /// it stands still).
    fn stop_time(&self, j: usize) -> f64 {
        let (min, max) = self.strokes[j];
        let rate = self.rates[j];
        let end = if rate > 0.0 {
            max
        } else if rate < 0.0 {
            min
        } else {
            return f64::INFINITY;
        };
        self.since + (end - self.start[j]) / rate
    }
}

impl LinkProgram for CommandedLinks {
    fn link_count(&self) -> usize {
        self.start.len()
    }

    fn link(&self, j: usize, t: f64) -> LinkState {
        let stop = self.stop_time(j);
        let elapsed = (t.min(stop) - self.since).max(0.0);
        let moving = t >= self.since && t < stop;
        LinkState {
            length: self.start[j] + self.rates[j] * elapsed,
            rate: if moving { self.rates[j] } else { 0.0 },
            accel: 0.0,
        }
    }

    /// The command's time and every link's stop at its stroke's end.
    fn next_break(&self, t: f64) -> f64 {
        let stops = (0..self.start.len()).map(|j| self.stop_time(j));
        std::iter::once(self.since)
            .chain(stops)
            .filter(|&b| b > t)
            .fold(f64::INFINITY, f64::min)
    }

    /// No period: the time scale, so that the theory's sub-steps stay those
    /// of the replaced motion.
    fn period(&self) -> f64 {
        self.time_scale * (self.start.len() + 1) as f64
    }

    fn time_scale(&self) -> f64 {
        self.time_scale
    }

    fn rates_constant_between_breaks(&self) -> bool {
        true
    }
}
