//! How the links are actuated (spec 01 §7, actuator output types (i)–(iii)).
//!
//! - [`Drive::Kinematic`]: lengths prescribed; the link force is a reaction.
//! - [`Drive::Actuated`]: impressed link forces (2.58),
//!   μ_j = c (l_j − l0) + k00 l̇_j + u_j(t). With c = k00 = 0 this is dynamic
//!   drive I (prescribed forces, §5); otherwise dynamic drive II
//!   (visco-elastic actuators, §6), whose input u_j is either prescribed
//!   ([`SineForces`]) or the gait-mimicking input of the inch-worm
//!   ([`MimicInput`], §6.2).

use std::sync::Arc;

use super::Gait;
use super::harmonic::Sine;
use crate::theory::LinkProgram;
use crate::theory::dynamic::{Actuators, ForceProgram};
use crate::time::Scheduled;

/// The drive of one worm.
#[derive(Clone)]
pub enum Drive {
    /// The joint motors track the link program (spec 01 §4).
    Kinematic,
    /// Actuator forces drive the links (spec 01 §5, §6).
    Actuated(Actuators),
}

impl Drive {
    /// Whether the links follow the gait by construction (kinematic drive).
    pub fn is_kinematic(&self) -> bool {
        matches!(self, Drive::Kinematic)
    }
}

/// u_j(t) = mean + amplitude · sin^p(…) per link, as [`Sine`] programs.
#[derive(Clone, Debug, PartialEq)]
pub struct SineForces(pub Vec<Sine>);

impl ForceProgram for SineForces {
    fn force(&self, j: usize, t: f64) -> f64 {
        self.0[j].state(t).length
    }
}

/// The gait-mimicking input of the inch-worm (spec 01 §6.2, spec 02 (3.12)):
///
/// ```text
/// u_1(t) = − [ m l̈ + (k0 + k00) l̇ + c (l − l0) + Γ sign(l̇) ]
/// ```
///
/// for the wanted gait l(t). It solves (2.67), so while the modes alternate
/// {0}, {1} (σ ≥ 0) the actuator realises the kinematic gait exactly.
#[derive(Clone, Debug)]
pub struct MimicInput {
    /// The gait the input mimics.
    pub gait: Arc<Gait>,
    /// Mass m of every point.
    pub mass: f64,
    /// Stokes drag k0.
    pub drag: f64,
    /// Γ of each of the two points (equal in the book's model).
    pub load: f64,
    /// Spring constant c(t).
    pub stiffness: Scheduled,
    /// Damper k00(t).
    pub damping: Scheduled,
    /// Rest length l0 of the spring.
    pub rest_length: f64,
}

impl MimicInput {
    /// u_mimic of link `j` at `t` with the actuator's c and k00 at `t`
    /// (spec 03 §1.2; with c = k00 = 0, Exercise 4.3's −m l̈ − Γ sign(l̇)).
    pub fn at(&self, j: usize, t: f64) -> f64 {
        let l = self.gait.link(j, t);
        let sign = if l.rate > 0.0 {
            1.0
        } else if l.rate < 0.0 {
            -1.0
        } else {
            0.0
        };
        let (c, k00) = (self.stiffness.at(t), self.damping.at(t));
        -(self.mass * l.accel
            + (self.drag + k00) * l.rate
            + c * (l.length - self.rest_length)
            + self.load * sign)
    }
}

impl ForceProgram for MimicInput {
    fn force(&self, j: usize, t: f64) -> f64 {
        self.at(j, t)
    }
}
