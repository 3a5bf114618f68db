//! Read-back after a step: positions, velocities, spike and link forces.

use rapier2d::prelude::*;

use super::drive::x_of;
use super::worm::WormBodies;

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
    pub feedback: Option<crate::control::FeedbackSample>,
}

impl WormMeasurement {
    /// Link lengths l_j = x_{j−1} − x_j.
    pub fn lengths(&self) -> Vec<f64> {
        self.positions.windows(2).map(|p| p[0] - p[1]).collect()
    }

    /// Centre of mass x* (equal masses).
    pub fn centre_of_mass(&self) -> f64 {
        self.positions.iter().sum::<f64>() / self.positions.len() as f64
    }
}

/// Reads one worm's state from the world after a step of `dt`.
pub fn measure(
    worm: &WormBodies,
    ground: ColliderHandle,
    dt: f64,
    bodies: &RigidBodySet,
    joints: &ImpulseJointSet,
    narrow_phase: &NarrowPhase,
) -> WormMeasurement {
    let body = |h: RigidBodyHandle| bodies.get(h);
    let spike_force = |spike: &Option<ColliderHandle>| {
        spike
            .and_then(|s| narrow_phase.contact_pair(s, ground))
            .map_or(0.0, |pair| pair.total_impulse_magnitude() / dt)
    };
    // The motor impulse is positive when it pulls body 1 (rear) forward and
    // body 2 (front) back: tension, the book's sign (checked against the
    // two-point worm's μ_1 = −Γ − m l̈ in the tests).
    let link_force = |h: &ImpulseJointHandle| {
        joints.get(*h).map_or(f64::NAN, |j| {
            j.data.motors[JointAxis::LinX as usize].impulse / dt
        })
    };
    WormMeasurement {
        positions: worm.points.iter().map(|&h| x_of(bodies, h)).collect(),
        velocities: worm
            .points
            .iter()
            .map(|&h| body(h).map_or(f64::NAN, |b| b.linvel().x))
            .collect(),
        heights: worm
            .points
            .iter()
            .map(|&h| body(h).map_or(f64::NAN, |b| b.translation().y))
            .collect(),
        spike_forces: worm.spikes.iter().map(spike_force).collect(),
        link_forces: worm.links.iter().map(link_force).collect(),
        link_errors: Vec::new(),
        sliding_back: Vec::new(),
        feet: Vec::new(),
        feedback: None,
    }
}
