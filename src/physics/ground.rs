//! Ground laws as a rapier contact modifier (`PhysicsHooks::modify_solver_contacts`).
//!
//! **Ideal spike (ratchet, spec 01 (2.2), (2.12)).** Each spiked point has a
//! small *spike collider* that reaches slightly below its support, so it is
//! always in contact with the ground. The hook turns that contact into a
//! one-sided velocity constraint along the ground's forward tangent:
//!
//! - the normal becomes ±x. Rapier's solver enforces (v2 − v1)·n ≥ 0 with the
//!   normal pointing from collider 1 to collider 2, so n = −x when the spike is
//!   collider 1 and +x when it is collider 2: either way ẋ_spike ≥ 0, and the
//!   contact impulse is exactly the spike reaction λ ≥ 0 of (2.12) (zero while
//!   the point slides forward, since a contact only pushes).
//! - every solver contact's `dist` is set to 0. The geometric `dist` measures
//!   the vertical overlap of the spike with the ground; read along the new
//!   normal it would be a forward push (measured: +15–20 % fake speed), or,
//!   if positive, a speculative gap that lets the point slip back.
//! - friction and restitution are 0: the ratchet is the whole tangential law.
//!
//! The support colliders carry the weight and are frictionless, so a point
//! that has no spike (not in K) feels no tangential ground force at all.
//!
//! **Coulomb laws and finite spikes (spec 01 §4.3, spec 02 §3.2).** Rapier's
//! contacts give one-sided constraints with unbounded impulses (the ratchet
//! above) and friction boxes that are symmetric and scale with the normal
//! force; neither bounds a spike's force by λ̂ or makes stiction anisotropic.
//! Those laws are therefore a *ground friction joint* per point: a rapier
//! joint from the ground body, free in every direction, whose x motor is a
//! rigid velocity constraint ẋ = 0 with an impulse bound, the constraint
//! Box2D calls a friction joint. Each step, from the point's slip state, the
//! law gives its force bounds [−a, b] ([`crate::theory::ground`]); the motor
//! gets the symmetric half-width (a + b)/2 and an impressed force (b − a)/2
//! shifts the box to [−a, b]. The solver then finds, together with the links
//! and the other points, the ground force that stops the point if it lies
//! within the bounds, and the bound otherwise: stiction and sliding friction
//! in one constraint, no chatter at v = 0. After the step the slip state is
//! read back: at rest if the motor did not saturate, else sliding in the
//! direction of the velocity.

use rapier2d::prelude::*;

use super::worm::WormBodies;
use crate::theory::ground::{GroundLaw, Slip};

/// Relative margin under which a friction joint's impulse counts as saturated.
const SATURATION: f32 = 1e-5;

/// Sets every friction joint's bound for the coming step and returns the
/// offset force of each point (0 where there is no friction joint).
pub fn set_friction_bounds(
    worm: &WormBodies,
    laws: &[GroundLaw],
    slip: &[Slip],
    joints: &mut ImpulseJointSet,
) -> Vec<f64> {
    let mut offsets = vec![0.0; laws.len()];
    for (i, handle) in worm.friction.iter().enumerate() {
        let Some(joint) = handle.and_then(|h| joints.get_mut(h, false)) else {
            continue;
        };
        let bounds = laws[i].bounds(slip[i]);
        offsets[i] = 0.5 * (bounds.forward - bounds.backward);
        joint.data.set_motor_max_force(
            JointAxis::LinX,
            (0.5 * (bounds.forward + bounds.backward)) as f32,
        );
    }
    offsets
}

/// The ground force of every friction-joint point over the last step
/// (forward positive) given the offsets it was stepped with; 0 elsewhere.
pub fn friction_forces(
    worm: &WormBodies,
    offsets: &[f64],
    dt: f64,
    joints: &ImpulseJointSet,
) -> Vec<f64> {
    worm.friction
        .iter()
        .zip(offsets)
        .map(|(handle, offset)| {
            handle.and_then(|h| joints.get(h)).map_or(0.0, |joint| {
                // The point is the joint's body 2, which a positive motor impulse pushes back.
                offset - joint.data.motors[JointAxis::LinX as usize].impulse as f64 / dt
            })
        })
        .collect()
}

/// The slip state each friction-joint point ends the last step in.
pub fn update_slip(
    worm: &WormBodies,
    slip: &mut [Slip],
    bodies: &RigidBodySet,
    joints: &ImpulseJointSet,
    dt: f32,
) {
    for (i, handle) in worm.friction.iter().enumerate() {
        let Some(joint) = handle.and_then(|h| joints.get(h)) else {
            continue;
        };
        let motor = &joint.data.motors[JointAxis::LinX as usize];
        let saturated = motor.impulse.abs() >= motor.max_force * dt * (1.0 - SATURATION);
        let v = bodies.get(worm.points[i]).map_or(0.0, |b| b.linvel().x);
        slip[i] = if !saturated || v == 0.0 {
            Slip::Resting
        } else if v > 0.0 {
            Slip::Forward
        } else {
            Slip::Backward
        };
    }
}

/// Collider `user_data` tag of a spike collider.
pub const SPIKE_TAG: u128 = 0x0053_5049_4b45; // "SPIKE"

/// The contact modifier for all ground laws of a world.
#[derive(Clone, Copy, Debug, Default)]
pub struct GroundHooks;

impl PhysicsHooks for GroundHooks {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        let is_spike = |h: ColliderHandle| {
            ctx.colliders
                .get(h)
                .is_some_and(|c| c.user_data == SPIKE_TAG)
        };
        let spike_first = is_spike(ctx.collider1);
        if !spike_first && !is_spike(ctx.collider2) {
            return;
        }
        let Some(manifold) = ctx.rigid_mut() else {
            return;
        };
        *manifold.normal = if spike_first { -Vector::X } else { Vector::X };
        *manifold.friction = 0.0;
        *manifold.restitution = 0.0;
        for contact in manifold.solver_contacts.iter_mut() {
            contact.dist = 0.0;
        }
    }
}
