//! Wall time spent in the parts of a step, summed until taken: what a
//! diagnostics display shows (the plugin's `VermisDiagnosticsPlugin`). A
//! world or session times nothing until asked to, and then costs two
//! clock reads per part and step.

use std::time::{Duration, Instant};

/// Where the steps' time went. A world fills in its parts (the chain
/// solve, rapier's step), a session the others.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTimes {
    /// Steps taken.
    pub steps: u64,
    /// A session's whole phases: control, drive, step and measure.
    pub total: Duration,
    /// The exact chain solves of the kinematic worms.
    pub chain_solve: Duration,
    /// Rapier's pipeline step (with the ground hooks).
    pub engine: Duration,
    /// Advancing the theories beside the worms.
    pub theory: Duration,
    /// The recorder's samples.
    pub recorder: Duration,
}

impl StepTimes {
    /// These times and `other`'s together.
    pub fn add(&mut self, other: StepTimes) {
        self.steps += other.steps;
        self.total += other.total;
        self.chain_solve += other.chain_solve;
        self.engine += other.engine;
        self.theory += other.theory;
        self.recorder += other.recorder;
    }
}

/// Runs `f`, adding its wall time to `slot` if there is one.
pub fn timed<R>(slot: Option<&mut Duration>, f: impl FnOnce() -> R) -> R {
    match slot {
        Some(total) => {
            let started = Instant::now();
            let result = f();
            *total += started.elapsed();
            result
        }
        None => f(),
    }
}
