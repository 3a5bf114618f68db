//! Read-back after a step: positions, velocities, spike and link forces.

use rapier2d::prelude::*;

use super::drive::x_of;
use super::worm::WormBodies;
use crate::buffers::refill;

/// One worm's state after a step. Forces are impulses over the step divided by dt.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WormMeasurement {
    /// x_i, head first.
    pub positions: Vec<f64>,
    /// ẋ_i.
    pub velocities: Vec<f64>,
    /// Heights of the point centres above the ground, along its normal.
    pub heights: Vec<f64>,
    /// The terrain under each point: arc length (= `positions`), x, y and
    /// inclination.
    pub feet: Vec<crate::terrain::Place>,
    /// Spike reaction λ_i ≥ 0 (0 for points without spikes).
    pub spike_forces: Vec<f64>,
    /// Link force μ_j, tension positive (spec 01 §0), link 1 first.
    pub link_forces: Vec<f64>,
    /// l_j − L_j(t): how far each link is from its program (kinematic drive).
    pub link_errors: Vec<f64>,
    /// Points sliding backward on a ground law that should hold them (a
    /// spike of finite strength giving way).
    pub sliding_back: Vec<bool>,
    /// The λ-tracking loop's gain, errors and inputs, under an adaptive input.
    pub feedback: Option<crate::theory::FeedbackSample>,
    /// The work every force did over the step, measured in the plane
    /// ([`super::work`]).
    pub work: crate::theory::dynamic::Work,
    /// The kinetic energy at the step's start and end, in the plane.
    pub kinetic: (f64, f64),
}

impl WormMeasurement {
    /// Link lengths l_j = x_{j−1} − x_j.
    pub fn lengths(&self) -> impl Iterator<Item = f64> + '_ {
        self.positions.windows(2).map(|p| p[0] - p[1])
    }

    /// Centre of mass x* (equal masses).
    pub fn centre_of_mass(&self) -> f64 {
        self.positions.iter().sum::<f64>() / self.positions.len() as f64
    }
}

/// The rapier state one worm's measurement is read from.
pub struct MeasuredWorld<'a> {
    /// The ground collider the spikes touch.
    pub ground: ColliderHandle,
    /// The step's dt (impulses become forces).
    pub dt: f64,
    /// The bodies.
    pub bodies: &'a RigidBodySet,
    /// The joints.
    pub joints: &'a ImpulseJointSet,
    /// The narrow phase, for the spikes' contact impulses.
    pub narrow_phase: &'a NarrowPhase,
}

impl MeasuredWorld<'_> {
    /// Reads one worm's raw state after a step into `m`: x, ẋ and height in
    /// rapier's frame, the spikes' contact forces and the links' motor
    /// forces. The other fields are left for the world to fill (the
    /// feedback stays as the tracking loop last wrote it).
    pub fn read(&self, worm: &WormBodies, m: &mut WormMeasurement) {
        let (bodies, dt) = (self.bodies, self.dt);
        let body = |h: &RigidBodyHandle| bodies.get(*h);
        let spike_force = |spike: &Option<ColliderHandle>| {
            spike
                .and_then(|s| self.narrow_phase.contact_pair(s, self.ground))
                .map_or(0.0, |pair| pair.total_impulse_magnitude() / dt)
        };
        // The motor impulse is positive when it pulls body 1 (rear) forward and
        // body 2 (front) back: tension, the book's sign (checked against the
        // two-point worm's μ_1 = −Γ − m l̈ in the tests).
        let link_force = |h: &ImpulseJointHandle| {
            self.joints.get(*h).map_or(f64::NAN, |j| {
                j.data.motors[JointAxis::LinX as usize].impulse / dt
            })
        };
        refill(
            &mut m.positions,
            worm.points.iter().map(|&h| x_of(bodies, h)),
        );
        let velocity = |h| body(h).map_or(f64::NAN, |b| b.linvel().x);
        refill(&mut m.velocities, worm.points.iter().map(velocity));
        let height = |h| body(h).map_or(f64::NAN, |b| b.translation().y);
        refill(&mut m.heights, worm.points.iter().map(height));
        refill(&mut m.spike_forces, worm.spikes.iter().map(spike_force));
        refill(&mut m.link_forces, worm.links.iter().map(link_force));
        m.link_errors.clear();
        m.sliding_back.clear();
        m.feet.clear();
    }
}
