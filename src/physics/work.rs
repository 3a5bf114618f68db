//! The work every force did on a worm over one step, measured in the plane.
//!
//! Each force is multiplied by the mean velocity (v_k + v_{k+1})/2 of the
//! point it acts on, as a vector. Rapier's step changes a velocity by the
//! step's impulses, m Δv = Σ F dt, so with forces constant over the step
//! their work adds up to the kinetic energy's change exactly:
//! m Δv · v̄ = Δ(m |v|²/2). The balance then holds step by step, impacts
//! included, and any force this tally misses (a user's body pushing a
//! point, a force dropped by the engine) shows as an imbalance.
//!
//! On a straight terrain every force acts along the ground and the terms
//! are the book's power balance (2.26)–(2.30) of §2.3. On a curve each
//! force has its own direction:
//! - the links pull along their chords, the straight lines between their
//!   points, so a link's power is its tension times the rate of its chord,
//!   not of the arc between its feet;
//! - gravity acts in the plane, on the step's real displacement;
//! - loads, drag and the ground law act along the tangent of the step;
//! - the **support**, the terrain's normal reaction, holds every point on
//!   the profile. It does no work in continuous time, where a point's
//!   velocity stays tangent. A step, though, moves a point along a straight
//!   line; the next step's tangent has turned by the curvature times the
//!   distance moved, and the support's impulse turns the velocity onto it.
//!   That impulse has a share along the mean velocity, so on a discrete
//!   path the support does work of first order in dt. It is the one term of
//!   the balance that the continuous theory does not have, and it is
//!   reported as its own term.

use rapier2d::prelude::*;

use crate::theory::dynamic::Work;

/// What acted on a worm's points over one step, and how they moved.
pub struct StepForces<'a> {
    /// The step's length.
    pub dt: f64,
    /// Mass m of every point.
    pub mass: f64,
    /// Gravity in the world's frame.
    pub gravity: Vector,
    /// Stokes drag k0 of every point: an isotropic −k0 v_{k+1}.
    pub drag: f64,
    /// Every point's velocity at the step's start and at its end.
    pub velocities: (&'a [Vector], &'a [Vector]),
    /// The ground's forward tangent under every point for the step: the
    /// direction of its load, its ground force and the links' input forces.
    pub tangents: &'a [Vector],
    /// Every link's unit chord, rear point to front one, for the step.
    pub chords: &'a [Vector],
    /// Every link's tension μ_j over the step (its inputs included).
    pub links: &'a [f64],
    /// The part of each μ_j that the drive's input forces u_j impress along
    /// the tangents, not the chord (empty under a kinematic drive).
    pub inputs: &'a [f64],
    /// Γ_i of every point over the step (a schedule's change included).
    pub loads: &'a [f64],
    /// Every point's ground force along its tangent, forward positive.
    pub ground: &'a [f64],
    /// Every point's support force in the world's frame (zero where the
    /// terrain is straight: a lock, not a force, holds the point there).
    pub supports: &'a [Vector],
}

impl StepForces<'_> {
    /// The work of the step by kind, and the kinetic energy at its start
    /// and end.
    pub fn work(&self) -> (Work, (f64, f64)) {
        let (start, end) = self.velocities;
        let mean = |i: usize| 0.5 * (start[i] + end[i]);
        let along = |i: usize| self.tangents[i].dot(mean(i));
        let mut work = Work::default();
        for (i, v) in end.iter().enumerate() {
            work.drag += self.drag * v.dot(mean(i));
            work.load += self.loads[i] * along(i) - self.mass * self.gravity.dot(mean(i));
            work.ground -= self.ground[i] * along(i);
            work.support -= self.supports[i].dot(mean(i));
        }
        for (j, (&tension, chord)) in self.links.iter().zip(self.chords).enumerate() {
            // Link j joins point j (its front) to point j + 1 (its rear).
            let input = self.inputs.get(j).copied().unwrap_or(0.0);
            // −l̇_j along the chord, and along the tangents the inputs act on.
            let shortening = chord.dot(mean(j + 1) - mean(j));
            work.actuator += (tension - input) * shortening + input * (along(j + 1) - along(j));
        }
        let kinetic =
            |v: &[Vector]| 0.5 * self.mass * v.iter().map(|v| v.length_squared()).sum::<f64>();
        (work.scaled(self.dt), (kinetic(start), kinetic(end)))
    }
}
