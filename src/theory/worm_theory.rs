//! The theory of one worm, whichever drive moves it: the central equation
//! under kinematic drive (spec 01 §4.2), the reference integrator under
//! dynamic drives (spec 01 §5–§6). The session, the recorder and the app
//! compare the simulation with this, one step at a time.

use super::central::CentralEquation;
use super::dynamic::{DynamicTheory, Work};

/// The theory of one worm.
pub enum WormTheory {
    Kinematic(CentralEquation),
    Dynamic(DynamicTheory),
}

impl WormTheory {
    /// Advances the theory by `dt`.
    pub fn advance(&mut self, dt: f64) {
        match self {
            WormTheory::Kinematic(c) => c.advance(dt),
            WormTheory::Dynamic(d) => d.advance(dt),
        }
    }

    /// x_i, head first.
    pub fn positions(&self) -> Vec<f64> {
        match self {
            WormTheory::Kinematic(c) => c.positions(),
            WormTheory::Dynamic(d) => d.positions().to_vec(),
        }
    }

    /// ẋ_i, head first.
    pub fn velocities(&self) -> Vec<f64> {
        match self {
            WormTheory::Kinematic(c) => c.velocities(),
            WormTheory::Dynamic(d) => d.velocities().to_vec(),
        }
    }

    /// x* (equal masses).
    pub fn centre_of_mass(&self) -> f64 {
        let p = self.positions();
        p.iter().sum::<f64>() / p.len() as f64
    }

    /// Number of points N.
    pub fn points(&self) -> usize {
        match self {
            WormTheory::Kinematic(c) => c.worm().points(),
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
            WormTheory::Dynamic(d) => d.ground_sum_halves(),
        }
    }

    /// Σ of the ground forces over the last advance.
    pub fn ground_sum(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.worm().points() as f64 * c.state().lambda_star,
            WormTheory::Dynamic(d) => d.ground_forces().iter().sum(),
        }
    }

    /// The work done during the last advance under a dynamic drive; None
    /// under kinematic drive (μ is a reaction there, and ideal spikes do no work).
    pub fn last_work(&self) -> Option<Work> {
        match self {
            WormTheory::Kinematic(_) => None,
            WormTheory::Dynamic(d) => Some(d.last_work()),
        }
    }

    /// σ(t) (2.34) and the skid speed w, under kinematic drive.
    pub fn central(&self) -> Option<(f64, f64)> {
        match self {
            WormTheory::Kinematic(c) => Some((c.state().sigma, c.state().w)),
            WormTheory::Dynamic(_) => None,
        }
    }

    /// Fraction of the last advance without a resting spiked point.
    pub fn skid_fraction(&self) -> f64 {
        match self {
            WormTheory::Kinematic(c) => c.state().skid_fraction,
            WormTheory::Dynamic(d) => d.skid_fraction(),
        }
    }

    /// The resting set.
    pub fn resting(&self) -> Vec<bool> {
        match self {
            WormTheory::Kinematic(c) => c.resting(),
            WormTheory::Dynamic(d) => d.resting(),
        }
    }
}
