//! Per-link harmonic programs (spec 01 Examples 2.13–2.15 and §4.5).

use crate::theory::{LinkProgram, LinkState};
use std::f64::consts::PI;

/// l(t) = mean + amplitude · sin^power(2π (t − delay)/period + phase) for t ≥ delay,
/// held at its t = delay value before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sine {
    /// Mean length.
    pub mean: f64,
    /// Amplitude of the oscillation.
    pub amplitude: f64,
    /// Period.
    pub period: f64,
    /// Start time; the link holds its length before it.
    pub delay: f64,
    /// Phase offset (radians).
    pub phase: f64,
    /// Exponent p ≥ 1: sin³ gives a D² program (Example 2.14).
    pub power: u32,
}

impl Sine {
    /// Value and first two time derivatives at `t`.
    pub fn state(&self, t: f64) -> LinkState {
        let omega = 2.0 * PI / self.period;
        let started = t >= self.delay;
        let angle = omega * (t.max(self.delay) - self.delay) + self.phase;
        let (s, c) = angle.sin_cos();
        let p = self.power as i32;
        let value = s.powi(p);
        if !started {
            return LinkState {
                length: self.mean + self.amplitude * value,
                rate: 0.0,
                accel: 0.0,
            };
        }
        let d1 = p as f64 * s.powi(p - 1) * c;
        let d2 = if p >= 2 {
            p as f64 * ((p - 1) as f64 * s.powi(p - 2) * c * c - s.powi(p))
        } else {
            -s
        };
        LinkState {
            length: self.mean + self.amplitude * value,
            rate: self.amplitude * omega * d1,
            accel: self.amplitude * omega * omega * d2,
        }
    }

    /// The range [min, max] the program sweeps once started.
    pub fn range(&self) -> (f64, f64) {
        let low = if self.power % 2 == 1 { -1.0 } else { 0.0 };
        let (a, b) = (self.mean + self.amplitude * low, self.mean + self.amplitude);
        (a.min(b), a.max(b))
    }
}

/// One [`Sine`] per link.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicGait {
    /// One program per link, head link first.
    pub links: Vec<Sine>,
}

impl LinkProgram for HarmonicGait {
    fn link_count(&self) -> usize {
        self.links.len()
    }

    fn link(&self, j: usize, t: f64) -> LinkState {
        self.links[j].state(t)
    }

    /// The longest link period (all links share it in the book's examples).
    fn period(&self) -> f64 {
        self.links.iter().map(|l| l.period).fold(0.0, f64::max)
    }

    /// The links' onsets: their rates jump from 0 there.
    fn next_break(&self, t: f64) -> f64 {
        self.links
            .iter()
            .map(|l| l.delay)
            .filter(|d| *d > t)
            .fold(f64::INFINITY, f64::min)
    }

    fn periodic_from(&self) -> f64 {
        self.links.iter().map(|l| l.delay).fold(0.0, f64::max)
    }
}
