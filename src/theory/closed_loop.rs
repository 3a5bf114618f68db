//! The input of a closed-loop reference. Under λ-tracking (spec 03 §2–§3)
//! the reference integrator's link inputs u_j come from a controller that
//! reads the integrator's own state after every sub-step. Controllers live
//! in the `control` layer, above the theory (a closed-loop reference
//! takes its input through a small trait that `control` implements): the
//! theory drives one through [`ClosedLoop`]
//! and never names it, and the layer that builds the worm (the scene's
//! factory) hands it a fresh instance.

use std::sync::Arc;

use super::LinkProgram;
use crate::buffers::refill;

/// A controller that sets the link inputs u_j from the points' state: what
/// [`DynamicTheory`](super::dynamic::DynamicTheory) needs of it, and what
/// the outputs show of it.
pub trait ClosedLoop: Send + Sync {
    /// Reads the points' positions and velocities (head first) at `t` and
    /// sets the inputs for what follows.
    fn observe(&mut self, t: f64, positions: &[f64], velocities: &[f64]);

    /// Follows `reference` from now on (a gear change at a cycle end, where
    /// the old and the new gait agree).
    fn set_reference(&mut self, reference: Arc<dyn LinkProgram>);

    /// u_j of the last observation, link 1 first (tension positive).
    fn inputs(&self) -> &[f64];

    /// The errors e_j the last observation read, link 1 first.
    fn errors(&self) -> &[f64];

    /// The gain k now.
    fn gain(&self) -> f64;

    /// What the loop shows: k, e_j and u_j of the last observation.
    fn sample(&self) -> FeedbackSample {
        let mut sample = FeedbackSample::default();
        self.sample_into(&mut sample);
        sample
    }

    /// [`Self::sample`] into `sample`, keeping its buffers.
    fn sample_into(&self, sample: &mut FeedbackSample) {
        sample.gain = self.gain();
        refill(&mut sample.errors, self.errors().iter().copied());
        refill(&mut sample.inputs, self.inputs().iter().copied());
    }
}

/// A closed loop's state at one instant, for the outputs: plain data, so
/// that the theory, the simulation's measurement and the recorder share it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FeedbackSample {
    /// k.
    pub gain: f64,
    /// e_j = l_j − L_j(t), link 1 first.
    pub errors: Vec<f64>,
    /// u_j = k (e_j + κ ė_j).
    pub inputs: Vec<f64>,
}
