//! One degree of freedom on Coulomb ground (spec 02 §3.2): the block of
//! Example 3.1 (C8) under a prescribed force, and the classical stick-slip
//! oscillator of Exercise 3.3 (C9).

use super::ground::{GroundLaw, Slip, slip_of};

/// The velocity of a block of mass m, at rest at t = 0, under the force
/// f(t) and the ground law `law`, at `until`: the exact non-smooth time
/// stepping of spec 02 §7 (f at the sub-step midpoint, the ground force from
/// the law's step bounds) on sub-steps of at most `h`.
pub fn block_velocity(
    law: GroundLaw,
    mass: f64,
    force: impl Fn(f64) -> f64,
    until: f64,
    h: f64,
) -> f64 {
    let steps = (until / h).ceil().max(1.0) as usize;
    let h = until / steps as f64;
    let (mut v, mut slip) = (0.0, Slip::Resting);
    for k in 0..steps {
        let free = v + h * force((k as f64 + 0.5) * h) / mass;
        v = law.step_law(slip).solve_single(mass, free, h).0;
        slip = slip_of(v);
    }
    v
}

/// A block of mass m on isotropic Coulomb ground (stiction F0, sliding
/// F < F0), pulled by a spring c whose far end moves at v0, starting at rest
/// with the spring relaxed (Exercise 3.3). Closed forms of spec 02 C9.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StickSlip {
    /// Mass of the block.
    pub mass: f64,
    /// Spring constant of the pull.
    pub stiffness: f64,
    /// Speed of the spring's far end.
    pub speed: f64,
    /// Stiction bound.
    pub static_friction: f64,
    /// Sliding friction.
    pub sliding_friction: f64,
}

impl StickSlip {
    /// The first slip starts when the spring force reaches F0: t = F0/(c v0).
    pub fn first_slip(&self) -> f64 {
        self.static_friction / (self.stiffness * self.speed)
    }

    /// Each slip lasts [π + 2 arctan(v0 √(m c)/(F0 − F))] / √(c/m).
    pub fn slip_duration(&self) -> f64 {
        let excess = self.static_friction - self.sliding_friction;
        let omega = (self.stiffness / self.mass).sqrt();
        (std::f64::consts::PI
            + 2.0 * (self.speed * (self.mass * self.stiffness).sqrt() / excess).atan())
            / omega
    }

    /// A slip ends with spring force 2F − F0; sticking then lasts 2(F0 − F)/(c v0).
    pub fn stick_duration(&self) -> f64 {
        2.0 * (self.static_friction - self.sliding_friction) / (self.stiffness * self.speed)
    }

    /// The onset of the k-th slip (k = 0 first).
    pub fn slip_onset(&self, k: usize) -> f64 {
        self.first_slip() + k as f64 * (self.slip_duration() + self.stick_duration())
    }
}
