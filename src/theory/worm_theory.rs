//! The theory of one worm, whichever drive moves it: the central equation
//! under kinematic drive on spikes (spec 01 §4.2), its generalisation to any
//! ground under kinematic drive, the reference integrator under dynamic
//! drives (spec 01 §5–§6). The session, the recorder and the app
//! compare the simulation with this, one step at a time.

use super::central::CentralEquation;
use super::closed_loop::{ClosedLoop, FeedbackSample};
use super::dynamic::{DynamicTheory, Work};
use super::ground::{GroundLaw, GroundMap};
use super::kinematic_ground::KinematicGroundTheory;
use super::substeps::{FineClock, FineStepper};
use crate::buffers::{mean, refill};

/// The theory of one worm.
pub enum WormTheory {
    /// Kinematic drive on ideal spikes: the central equation.
    Kinematic(CentralEquation),
    /// Kinematic drive on ground other than ideal spikes.
    Ground(KinematicGroundTheory),
    /// Dynamic drives: the reference integrator.
    Dynamic(DynamicTheory),
}

impl WormTheory {
    /// The clock of the fine-stepping theories (all but the central equation).
    fn fine(&self) -> Option<&FineClock> {
        match self {
            WormTheory::Kinematic(_) => None,
            WormTheory::Ground(g) => Some(g.clock()),
            WormTheory::Dynamic(d) => Some(d.clock()),
        }
    }

    /// Replaces the link program from now on (a controller changed the
    /// gait): the kinematic drive's lengths, or the gait an adaptive input
    /// tracks (other dynamic drives follow forces, not programs).
    pub fn set_program(&mut self, program: std::sync::Arc<dyn crate::theory::LinkProgram>) {
        match self {
            WormTheory::Kinematic(c) => c.set_program(program),
            WormTheory::Ground(g) => g.set_program(program),
            WormTheory::Dynamic(d) => d.set_reference(program),
        }
    }

    /// Brakes every spike with the forward sliding friction `friction`
    /// from now on (HILLY 2, spec 02 §2.5; a scene's or a user's constant
    /// brake). The central equation knows only the ideal spike, so a brake
    /// on it hands its state over to the kinematic drive's ground theory,
    /// whose law is then the ratchet with forward friction.
    pub fn set_brake(&mut self, friction: f64) {
        if let WormTheory::Kinematic(c) = self
            && friction > 0.0
        {
            let state = (c.state().t, c.centre_of_mass(), c.centre_velocity());
            let ground = GroundMap::uniform(GroundLaw::Ratchet);
            let (worm, program) = (c.worm().clone(), c.program().clone());
            *self =
                WormTheory::Ground(KinematicGroundTheory::resumed(worm, ground, program, state));
        }
        match self {
            WormTheory::Kinematic(_) => {}
            WormTheory::Ground(g) => g.set_brake(friction),
            WormTheory::Dynamic(d) => d.set_brake(friction),
        }
    }

    /// Advances the theory by `dt`.
    pub fn advance(&mut self, dt: f64) {
        match self {
            WormTheory::Kinematic(c) => c.advance(dt),
            WormTheory::Ground(g) => FineStepper::advance(g, dt),
            WormTheory::Dynamic(d) => FineStepper::advance(d, dt),
        }
    }

    /// x_i, head first.
    pub fn positions(&self) -> Vec<f64> {
        let mut x = Vec::new();
        self.positions_into(&mut x);
        x
    }

    /// x_i, head first, into `x` (its allocation kept).
    pub fn positions_into(&self, x: &mut Vec<f64>) {
        match self {
            WormTheory::Kinematic(c) => c.positions_into(x),
            WormTheory::Ground(g) => g.positions_into(x),
            WormTheory::Dynamic(d) => refill(x, d.positions().iter().copied()),
        }
    }

    /// ẋ_i, head first.
    pub fn velocities(&self) -> Vec<f64> {
        let mut v = Vec::new();
        self.velocities_into(&mut v);
        v
    }

    /// ẋ_i, head first, into `v` (its allocation kept).
    pub fn velocities_into(&self, v: &mut Vec<f64>) {
        match self {
            WormTheory::Kinematic(c) => c.velocities_into(v),
            WormTheory::Ground(g) => g.velocities_into(v),
            WormTheory::Dynamic(d) => refill(v, d.velocities().iter().copied()),
        }
    }

    /// x* (equal masses).
    pub fn centre_of_mass(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.centre_of_mass(),
            WormTheory::Ground(g) => g.centre_of_mass(),
            WormTheory::Dynamic(d) => mean(d.positions()),
        }
    }

    /// ẋ* (equal masses).
    pub fn centre_velocity(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.centre_velocity(),
            WormTheory::Ground(g) => g.centre_velocity(),
            WormTheory::Dynamic(d) => mean(d.velocities()),
        }
    }

    /// Number of points N.
    pub fn points(&self) -> usize {
        match self {
            WormTheory::Kinematic(c) => c.worm().points(),
            WormTheory::Ground(g) => g.worm().points(),
            WormTheory::Dynamic(d) => d.positions().len(),
        }
    }

    /// Σ of the ground forces over the first and the second half of the last
    /// advance: N λ* for spikes under kinematic drive.
    pub fn ground_sum_halves(&self) -> (f64, f64) {
        match self {
            WormTheory::Kinematic(c) => {
                let (a, b) = c.state().lambda_star_halves;
                let n = c.worm().points() as f64;
                (n * a, n * b)
            }
            _ => self
                .fine()
                .map_or((0.0, 0.0), |c| c.tally.ground_sum_halves),
        }
    }

    /// Every point's mean ground force over the last advance; None for the
    /// central equation, which only determines their sum.
    pub fn ground_forces(&self) -> Option<Vec<f64>> {
        self.fine().map(|c| c.tally.ground_forces.clone())
    }

    /// Σ of the ground forces over the last advance.
    pub fn ground_sum(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.worm().points() as f64 * c.state().lambda_star,
            _ => self
                .fine()
                .map_or(0.0, |c| c.tally.ground_forces.iter().sum()),
        }
    }

    /// The work done during the last advance; None for the central equation
    /// (μ is a reaction there and ideal spikes do no work: the report takes
    /// the actuators' share from the balance).
    pub fn last_work(&self) -> Option<Work> {
        self.fine().map(|c| c.work)
    }

    /// σ(t) (2.34) and the skid speed w, under kinematic drive.
    pub fn central(&self) -> Option<(f64, f64)> {
        match self {
            WormTheory::Kinematic(c) => Some((c.state().sigma, c.state().w)),
            WormTheory::Ground(_) | WormTheory::Dynamic(_) => None,
        }
    }

    /// Fraction of the last advance without a resting spiked point.
    pub fn skid_fraction(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.state().skid_fraction,
            _ => self.fine().map_or(0.0, |c| c.tally.skid_fraction),
        }
    }

    /// The reference's closed loop (λ-tracking), under a closed-loop input.
    pub fn closed_loop(&self) -> Option<&dyn ClosedLoop> {
        match self {
            WormTheory::Dynamic(d) => d.closed_loop(),
            WormTheory::Kinematic(_) | WormTheory::Ground(_) => None,
        }
    }

    /// k, e_j and u_j of the reference's closed loop, under a closed-loop input.
    pub fn feedback(&self) -> Option<FeedbackSample> {
        self.closed_loop().map(ClosedLoop::sample)
    }

    /// The resting set.
    pub fn resting(&self) -> Vec<bool> {
        match self {
            WormTheory::Kinematic(c) => c.resting(),
            WormTheory::Ground(g) => g.resting(),
            WormTheory::Dynamic(d) => d.resting(),
        }
    }
}
