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

use rapier2d::prelude::*;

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
