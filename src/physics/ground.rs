//! Ground laws as a rapier contact modifier (`PhysicsHooks::modify_solver_contacts`).
//!
//! **Ideal spike (ratchet, spec 01 (2.2), (2.12)).** Each spiked point has a
//! small *spike collider* that reaches slightly into the ground, so it is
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
//! The ground carries the weight through a lock of the points' normal
//! translation ([`super::worm`]), which does nothing along the ground, so a
//! point that has no spike (not in K) feels no tangential ground force at all.
//!
//! With friction patches the hook looks up the law under the spike's body
//! and drops the contact where the ground is not a ratchet.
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
//! direction of the velocity. A law with an infinite backward hold
//! (`Coulomb(static_backward: inf, ..)`: spikes plus forward friction) keeps
//! its ratchet contact for that side and the joint takes [−a, 0].
//!
//! **Viscous laws (STOKY, spec 02 §3.5).** The same joint's motor becomes a
//! force-based damper, −k v, with k = k+ or k− by the direction the point
//! moved in the step before (their mean at rest). Rapier treats it as a soft
//! constraint, i.e. implicitly: stable for any k dt/m, unlike an explicit
//! force, which diverges beyond k dt/m = 2.

use std::sync::Arc;

use rapier2d::prelude::*;

use super::terrain::Frame;
use super::worm::{MOTOR_GAIN, aim_along, rotation_onto};
use crate::theory::ground::{GroundLaw, GroundMap, Slip, StepLaw, slip_of};

/// Collider `user_data` tag of a spike collider.
pub const SPIKE_TAG: u128 = 0x0053_5049_4b45; // "SPIKE"
/// Collider `user_data` tag of the ground whose contacts with spikes are
/// ratchets. A spike touching anything else (an obstacle, a payload) keeps
/// rapier's ordinary contact.
pub const GROUND_TAG: u128 = 0x4752_4f55_4e44; // "GROUND"

/// Relative margin under which a friction joint's impulse counts as saturated.
const SATURATION: f64 = 1e-5;

/// Speed (in length units per step) under which a point counts as at rest
/// when its joint saturated: the ratchet's own velocity error.
const REST_SPEED: f64 = 1e-9;

/// The contact modifier for all ground laws of a world.
#[derive(Clone, Debug)]
pub struct GroundHooks {
    /// The ground law along x.
    pub ground: Arc<GroundMap>,
    /// How the world maps onto the terrain: the ratchet acts along its
    /// tangent under the spike.
    pub frame: Frame,
    /// The middle of the coming step: patches may hold only for a while.
    pub time: f64,
}

impl GroundHooks {
    /// The hooks of `ground` on a straight terrain (the world's x axis).
    pub fn new(ground: Arc<GroundMap>) -> Self {
        Self::on(ground, Frame::Line(0.0))
    }

    /// The hooks of `ground` on the terrain `frame`.
    pub fn on(ground: Arc<GroundMap>, frame: Frame) -> Self {
        Self {
            ground,
            frame,
            time: 0.0,
        }
    }
}

impl PhysicsHooks for GroundHooks {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        let tag = |h: ColliderHandle| ctx.colliders.get(h).map(|c| (c.user_data, c.parent()));
        let (spike_first, body) = match (tag(ctx.collider1), tag(ctx.collider2)) {
            (Some((SPIKE_TAG, Some(body))), Some((GROUND_TAG, _))) => (true, body),
            (Some((GROUND_TAG, _)), Some((SPIKE_TAG, Some(body)))) => (false, body),
            _ => return,
        };
        let centre = ctx
            .bodies
            .get(body)
            .map_or(Vector::ZERO, |b| b.translation());
        let foot = self.frame.foot(centre);
        let tangent = Vector::from(foot.tangent);
        let ratchet_here = self.ground.law_at(foot.s, self.time).needs_ratchet();
        let Some(manifold) = ctx.rigid_mut() else {
            return;
        };
        if !ratchet_here {
            manifold.solver_contacts.clear();
            return;
        }
        // The tangent under the spike, not the contact's own normal rotated:
        // a ball touching a polyline near a vertex gets normals tilted by
        // tens of degrees, which would turn part of the ratchet into a lift.
        *manifold.normal = if spike_first { -tangent } else { tangent };
        *manifold.friction = 0.0;
        *manifold.restitution = 0.0;
        for contact in manifold.solver_contacts.iter_mut() {
            contact.dist = 0.0;
        }
    }
}

/// A ground law on one rapier body, through a ground friction joint (module
/// docs). Any body can have one: attach it, then call [`Self::prepare`]
/// before every step (after setting the body's other forces, it adds its
/// offset) and [`Self::finish`] after it.
#[derive(Clone, Debug)]
pub struct GroundJoint {
    /// The friction joint.
    pub joint: ImpulseJointHandle,
    /// The body it holds.
    pub body: RigidBodyHandle,
    /// The law of the current step and the slip state it started in.
    pub law: GroundLaw,
    /// Slip state at the start of the step.
    pub slip: Slip,
    /// The ground's forward tangent the law acts along (x unless set, see
    /// [`Self::set_place`]).
    pub tangent: Vector,
    /// The tangent the joint's axis is turned onto.
    aimed: Vector,
    /// Where a supporting joint holds the body's centre: its foot plus the
    /// support radius along the normal (see [`Self::supporting`]).
    support: Option<Vector>,
    offset: f64,
    /// The slip a chain solve found ([`Self::hold`]): the step ends in it
    /// whatever rapier's residual leaves.
    planned: Option<Slip>,
}

impl GroundJoint {
    /// A joint from the fixed `ground` body to `body`, free in every
    /// direction; its x motor is the friction constraint.
    pub fn attach(
        ground: RigidBodyHandle,
        body: RigidBodyHandle,
        joints: &mut ImpulseJointSet,
    ) -> Self {
        Self::with_locks(ground, body, JointAxesMask::empty(), joints)
    }

    /// [`Self::attach`], also holding the body on the terrain: its y row
    /// (the normal, once [`Self::set_place`] turns the joint) is locked at
    /// the support point, a frictionless wire the point slides along, as
    /// the theory's points ride on the profile. The body's centre stays at
    /// the exact profile's offset, found anew every step, with no contact
    /// against the collider's polyline and its vertices.
    pub fn supporting(
        ground: RigidBodyHandle,
        body: RigidBodyHandle,
        joints: &mut ImpulseJointSet,
    ) -> Self {
        let mut joint = Self::with_locks(ground, body, JointAxesMask::LIN_Y, joints);
        joint.support = Some(Vector::ZERO);
        joint
    }

    fn with_locks(
        ground: RigidBodyHandle,
        body: RigidBodyHandle,
        locked: JointAxesMask,
        joints: &mut ImpulseJointSet,
    ) -> Self {
        let joint = GenericJointBuilder::new(locked)
            .motor_model(JointAxis::LinX, MotorModel::AccelerationBased)
            .motor_velocity(JointAxis::LinX, 0.0, MOTOR_GAIN)
            .motor_max_force(JointAxis::LinX, 0.0)
            .build();
        Self {
            joint: joints.insert(ground, body, joint, true),
            body,
            law: GroundLaw::Frictionless,
            slip: Slip::Resting,
            tangent: Vector::X,
            aimed: Vector::X,
            support: None,
            offset: 0.0,
            planned: None,
        }
    }

    /// The terrain under the body for the coming step (a curved terrain
    /// sets it every step): the forward `tangent` the law acts along and,
    /// for a supporting joint, the point `centre` its body is held at.
    /// [`Self::prepare`] or [`Self::hold`] turns the joint's x axis onto
    /// the tangent, so the friction constraint, its offset force and the
    /// slip state are all along it.
    pub fn set_place(&mut self, tangent: Vector, centre: Vector) {
        self.tangent = tangent;
        if let Some(support) = &mut self.support {
            *support = centre;
        }
    }

    /// Turns the joint onto [`Self::tangent`] (and a supporting joint's
    /// anchor onto its support point) if it is not there yet: a rapier
    /// joint is touched once a step, and each touch costs its bookkeeping.
    fn aim(&mut self, data: &mut GenericJoint) {
        if let Some(support) = self.support {
            let along = rotation_onto(self.tangent);
            data.set_local_frame1(Pose::from_parts(support, along));
            data.set_local_frame2(Pose::from_parts(Vector::ZERO, along));
        } else if self.aimed != self.tangent {
            aim_along(data, self.tangent);
            self.aimed = self.tangent;
        }
    }

    /// Sets the constraint for a step under `law` and adds the offset force.
    pub fn prepare(
        &mut self,
        law: GroundLaw,
        bodies: &mut RigidBodySet,
        joints: &mut ImpulseJointSet,
    ) {
        self.law = law;
        self.offset = 0.0;
        self.planned = None;
        let Some(joint) = joints.get_mut(self.joint, false) else {
            return;
        };
        let data = &mut joint.data;
        self.aim(data);
        if let GroundLaw::Viscous(v) = law {
            let k = match self.slip {
                Slip::Forward => v.forward,
                Slip::Backward => v.backward,
                Slip::Resting => 0.5 * (v.forward + v.backward),
            };
            data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
            data.set_motor(JointAxis::LinX, 0.0, 0.0, 0.0, k);
            data.set_motor_max_force(JointAxis::LinX, f64::MAX);
            return;
        }
        let step = law.step_law(self.slip);
        // An infinite forward bound is the ratchet contact's; the joint takes the rest.
        let forward = if step.forward.is_finite() {
            step.forward
        } else {
            0.0
        };
        self.offset = 0.5 * (forward - step.backward);
        data.set_motor_model(JointAxis::LinX, MotorModel::AccelerationBased);
        data.set_motor_velocity(JointAxis::LinX, 0.0, MOTOR_GAIN);
        data.set_motor_max_force(JointAxis::LinX, 0.5 * (forward + step.backward));
        if let Some(body) = bodies.get_mut(self.body) {
            body.add_force(self.offset * self.tangent, false);
        }
    }

    /// Sets the constraint for a step whose ground force and motion the
    /// chain solve ([`super::chain`]) has found: `force` is impressed on
    /// the body, and the step ends in the slip `motion`. A resting point's
    /// constraint keeps only the slack left within the law's bounds `law`,
    /// so that it carries the round-off and what the user's own bodies
    /// add, never more than the law allows; a sliding point's force is its
    /// law's sliding value. The chain decides the slip, not the
    /// constraint's saturation: on a curve a point crossing a vertex of
    /// the terrain's collider jolts its neighbours through the rigid links
    /// by more than a spike near its strength has to spare, and read as a
    /// spike that gave way such a jolt would break it for good (M5); the
    /// next step's solve takes the jolted velocity as it is.
    pub fn hold(
        &mut self,
        law: &StepLaw,
        force: f64,
        motion: Slip,
        bodies: &mut RigidBodySet,
        joints: &mut ImpulseJointSet,
    ) {
        self.offset = force;
        // An infinite forward bound is a ratchet's: its contact takes the rest.
        let slack = match motion {
            Slip::Resting if law.forward.is_finite() => {
                (force + law.backward).min(law.forward - force).max(0.0)
            }
            _ => 0.0,
        };
        self.planned = Some(motion);
        if let Some(joint) = joints.get_mut(self.joint, false) {
            let data = &mut joint.data;
            self.aim(data);
            data.set_motor_model(JointAxis::LinX, MotorModel::AccelerationBased);
            data.set_motor_velocity(JointAxis::LinX, 0.0, MOTOR_GAIN);
            data.set_motor_max_force(JointAxis::LinX, slack);
        }
        if let Some(body) = bodies.get_mut(self.body) {
            body.add_force(force * self.tangent, false);
        }
    }

    /// Reads the slip state the step ended in: at rest while the friction
    /// constraint held (did not saturate), else by the velocity.
    pub fn finish(
        &mut self,
        bodies: &RigidBodySet,
        joints: &ImpulseJointSet,
        params: &IntegrationParameters,
    ) {
        if let Some(slip) = self.planned {
            self.slip = slip;
            return;
        }
        let dt = impulse_interval(params);
        let Some(joint) = joints.get(self.joint) else {
            return;
        };
        let v = bodies
            .get(self.body)
            .map_or(0.0, |b| b.linvel().dot(self.tangent));
        if matches!(self.law, GroundLaw::Viscous(_)) {
            self.slip = slip_of(v);
            return;
        }
        let motor = &joint.data.motors[JointAxis::LinX as usize];
        let saturated = motor.impulse.abs() >= motor.max_force * dt * (1.0 - SATURATION);
        self.slip = if !saturated || v.abs() * dt <= REST_SPEED {
            Slip::Resting
        } else {
            slip_of(v)
        };
    }

    /// The joint's ground force over the last step (its last substep),
    /// forward positive.
    pub fn force(&self, joints: &ImpulseJointSet, params: &IntegrationParameters) -> f64 {
        let dt = impulse_interval(params);
        joints.get(self.joint).map_or(0.0, |joint| {
            // The body is the joint's body 2, which a positive motor impulse pushes back.
            self.offset - joint.data.motors[JointAxis::LinX as usize].impulse / dt
        })
    }
}

impl GroundJoint {
    /// The force a supporting joint's locked normal row put on its body over
    /// the last step, in the world's frame (zero for a joint that does not
    /// support its body).
    pub fn support_force(
        &self,
        joints: &ImpulseJointSet,
        params: &IntegrationParameters,
    ) -> Vector {
        let dt = impulse_interval(params);
        match (self.support, joints.get(self.joint)) {
            // The row acts along the joint's y axis, the normal of the
            // tangent it was turned onto; like the motor's, a positive
            // impulse pushes body 2 back along it.
            (Some(_), Some(joint)) => {
                let normal = Vector::new(-self.tangent.y, self.tangent.x);
                -joint.impulses[1] / dt * normal
            }
            _ => Vector::ZERO,
        }
    }
}

/// The time a motor impulse is spent over: rapier's solver iterations are
/// substeps, and the joint keeps the last one's impulse.
fn impulse_interval(params: &IntegrationParameters) -> f64 {
    params.dt / params.num_solver_iterations.max(1) as f64
}
