//! The one interface every controller has: HILLY's gear shift, brake and
//! throttle, a gear schedule, λ-tracking, and a user's own. Before each
//! step a controller reads a plain [`Feedback`] (one worm's state after the
//! last step, numbers along the ground) and writes into a [`Command`] what
//! the drive does in the coming step. The simulation and the theory each
//! run their own instances on their own feedback, so a controller's
//! decisions are compared, not shared.
//!
//! A session runs its controllers in order; a later one's command
//! overrides an earlier one's field by field, and a gait that changes is
//! announced to all of them ([`Controller::gait_changed`]).

use std::sync::Arc;

use super::cycles::CycleLog;
use crate::gait::Gait;
use crate::theory::ClosedLoop;

/// One worm's state after the last step, as a controller reads it.
#[derive(Clone, Copy, Debug)]
pub struct Feedback<'a> {
    /// The time of the state.
    pub t: f64,
    /// The coming step's length; 0 once the run has ended (read the state,
    /// decide nothing).
    pub dt: f64,
    /// Arc length s_i of every point along the ground, head first.
    pub positions: &'a [f64],
    /// ṡ_i, head first.
    pub velocities: &'a [f64],
    /// The ground's force on each point along the ground, head first
    /// (spike reaction or friction); empty where the side does not resolve
    /// it point by point (the theories).
    pub ground_forces: &'a [f64],
    /// The centre of mass s* (equal masses).
    pub centre: f64,
}

impl Feedback<'_> {
    /// Link lengths l_j = s_{j−1} − s_j, link 1 first.
    pub fn lengths(&self) -> impl Iterator<Item = f64> + '_ {
        self.positions.windows(2).map(|p| p[0] - p[1])
    }

    /// Whether the run has ended: the controller reads, the drive is idle.
    pub fn is_final(&self) -> bool {
        self.dt == 0.0
    }
}

/// The λ-tracking law a dynamic drive folds into its links' implicit
/// spring-damper for the coming step: u_j = k (e_j + κ ė_j), e = l − L,
/// L the gait the drive follows (spec 03 §2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFeedback {
    /// k.
    pub gain: f64,
    /// κ, the weight of ė.
    pub kappa: f64,
}

/// What the controllers ask of the drive for the coming step; `None`
/// leaves a field as it was.
#[derive(Clone, Debug, Default)]
pub struct Command {
    /// The gait from now on (a new cycle's gear and stroke).
    pub gait: Option<Arc<Gait>>,
    /// The forward sliding friction F+ on every spike (HILLY's brake).
    pub brake_friction: Option<f64>,
    /// The links' tracking law, under an adaptive input.
    pub link_feedback: Option<LinkFeedback>,
}

impl Command {
    /// Nothing asked yet.
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// A controller of one worm on one side (the simulation's or the theory's).
pub trait Controller: Send + Sync {
    /// Reads the state after the last step and writes what the drive does
    /// in the coming step into `command`.
    fn control(&mut self, feedback: &Feedback<'_>, command: &mut Command);

    /// The drive follows `gait` from now on (a controller's command changed
    /// it at a cycle end).
    fn gait_changed(&mut self, _gait: &Arc<Gait>) {}

    /// The cycles it chose, if it chooses gears.
    fn cycles(&self) -> Option<&CycleLog> {
        None
    }

    /// Its loop's gain, errors and inputs, if it is a tracking loop.
    fn closed_loop(&self) -> Option<&dyn ClosedLoop> {
        None
    }
}
