//! Builds one worm in a rapier world: a dynamic body per mass point, a
//! prismatic joint per link, and per point the ground law's constraint: a
//! spike collider (ratchet) or a ground friction joint (Coulomb laws, see
//! [`super::ground`]).
//!
//! On flat ground and straight slopes the ground carries the points by a
//! lock of their translation normal to it: the normal reaction is the lock's
//! and does nothing along the ground (the tangential part of a slope's
//! gravity still acts). Frictionless support balls did the same job with a
//! contact each; the lock gives the same trajectories bit for bit and spares
//! the narrow phase and the solver half their ground contacts.

use rapier2d::prelude::*;

use super::ground::{GROUND_TAG, GroundJoint, SPIKE_TAG};
use crate::theory::ground::{GroundLaw, GroundMap};

/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of all worm colliders: they touch the ground, never each other.
pub const WORM_GROUP: Group = Group::GROUP_2;

/// Height of a point's centre above the ground, relative to the rest length.
const SUPPORT_RADIUS: f64 = 0.05;
/// Spike ball radius, relative to the rest length.
const SPIKE_RADIUS: f64 = 0.0125;
/// How far the spike reaches below the support, relative to the rest length:
/// enough that it never loses contact, far too little to matter otherwise.
const SPIKE_DEPTH: f64 = 1e-3;

/// Motor damping gain of the kinematic drive. With a velocity-only motor the
/// constraint's compliance is 1/(dt · gain): at 1e9 the motor is rigid to
/// 1e-6 of the velocity it is asked for, at any dt the scenes use.
pub const MOTOR_GAIN: f64 = 1e9;

/// The rapier handles of one worm, head (point 0) first.
#[derive(Clone, Debug)]
pub struct WormBodies {
    /// One body per mass point.
    pub points: Vec<RigidBodyHandle>,
    /// The spike collider of each ratchet point, `None` for the others.
    pub spikes: Vec<Option<ColliderHandle>>,
    /// The ground friction joint of each point on Coulomb or viscous
    /// ground, `None` for the others.
    pub friction: Vec<Option<GroundJoint>>,
    /// The Stokes drag joint of each point (empty without drag).
    pub drag: Vec<ImpulseJointHandle>,
    /// Link j (0-based) joins body `points[j + 1]` (rear, body 1) to `points[j]`
    /// (front, body 2), so the joint coordinate is l_j = x_{j−1} − x_j.
    pub links: Vec<ImpulseJointHandle>,
}

/// What the builder needs to know about a worm.
pub struct WormLayout<'a> {
    /// Mass m of every point.
    pub mass: f64,
    /// Rest length l0 of a link.
    pub rest_length: f64,
    /// Stokes drag k0 on every point.
    pub drag: f64,
    /// Initial x of every point, head first.
    pub positions: &'a [f64],
    /// Which points touch the ground law (K).
    pub contact: &'a [bool],
    /// The ground law along x.
    pub ground: &'a GroundMap,
    /// How the link joints are motorised.
    pub links: LinkMotor,
}

/// What the prismatic joint of a link does along its axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinkMotor {
    /// A rigid velocity motor, retargeted every step (kinematic drive).
    Velocity,
    /// The actuator's spring c and damper k00 towards l0, as rapier's
    /// force-based position motor: an implicit spring, stable for any
    /// stiffness (dynamic drive II).
    Spring {
        /// Spring constant c.
        stiffness: f64,
        /// Damper k00.
        damping: f64,
        /// Rest length l0 of the spring.
        rest_length: f64,
    },
    /// Free along the axis: only impressed forces act (dynamic drive I).
    Free,
}

/// Inserts a worm into the sets; points rest on the ground at y = 0.
pub fn build(
    layout: &WormLayout,
    ground: RigidBodyHandle,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
    joints: &mut ImpulseJointSet,
) -> WormBodies {
    let l0 = layout.rest_length;
    let radius = SUPPORT_RADIUS * l0;
    let groups = InteractionGroups::new(WORM_GROUP, GROUND_GROUP, InteractionTestMode::And);
    let mut points = Vec::new();
    let mut spikes = Vec::new();
    let mut friction = Vec::new();
    let mut drag = Vec::new();
    let ratchet_somewhere = layout.ground.laws().any(|l| l.needs_ratchet());
    let joint_somewhere = layout
        .ground
        .laws()
        .any(|l| matches!(l, GroundLaw::Coulomb(_) | GroundLaw::Viscous(_)));
    for (&x, &contact) in layout.positions.iter().zip(layout.contact) {
        let body = RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, radius))
            .locked_axes(LockedAxes::ROTATION_LOCKED | LockedAxes::TRANSLATION_LOCKED_Y)
            .additional_mass(layout.mass)
            .can_sleep(false)
            .build();
        let handle = bodies.insert(body);
        let spike = (contact && ratchet_somewhere).then(|| {
            let r = SPIKE_RADIUS * l0;
            let spike = ColliderBuilder::ball(r)
                .translation(Vector::new(0.0, -(radius - r) - SPIKE_DEPTH * l0))
                .density(0.0)
                .friction(0.0)
                .collision_groups(groups)
                .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                .user_data(SPIKE_TAG);
            colliders.insert_with_parent(spike, handle, bodies)
        });
        let joint =
            (contact && joint_somewhere).then(|| GroundJoint::attach(ground, handle, joints));
        if layout.drag > 0.0 {
            drag.push(joints.insert(ground, handle, drag_joint(layout.drag), true));
        }
        points.push(handle);
        spikes.push(spike);
        friction.push(joint);
    }
    let links = points
        .windows(2)
        .map(|pair| {
            let builder = PrismaticJointBuilder::new(Vector::X).contacts_enabled(false);
            let joint = match layout.links {
                LinkMotor::Velocity => builder
                    .motor_model(MotorModel::AccelerationBased)
                    .motor_velocity(0.0, MOTOR_GAIN),
                LinkMotor::Spring {
                    stiffness,
                    damping,
                    rest_length,
                } => builder.motor_model(MotorModel::ForceBased).motor_position(
                    rest_length,
                    stiffness,
                    damping,
                ),
                LinkMotor::Free => builder,
            };
            joints.insert(pair[1], pair[0], joint.build(), true)
        })
        .collect();
    WormBodies {
        points,
        spikes,
        friction,
        drag,
        links,
    }
}

/// The Stokes drag −k0 ẋ as a joint from the ground, free in every
/// direction, whose x motor is a force-based damper towards ẋ = 0. Rapier
/// solves it as a soft velocity constraint with compliance 1/(k0 dt): the
/// impulse is exactly −k0 ẋ_{k+1} dt, backward Euler on the end-of-step
/// velocity, for any k0 dt/m, and it is solved together with the spikes and
/// links, so a step's drag is in that step's spike impulses. (A force
/// computed before the step is explicit, and its implicit-Euler correction
/// −k0 ẋ_k/(1 + k0 dt/m) is right only for pure decay: against a constant
/// push it overshoots the terminal speed by 17 % at k0 dt/m = 1/6.)
fn drag_joint(k0: f64) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::empty())
        .motor_model(JointAxis::LinX, MotorModel::ForceBased)
        .motor_velocity(JointAxis::LinX, 0.0, k0)
        .motor_max_force(JointAxis::LinX, f64::MAX)
        .build()
}

/// The ground: a fixed half-space below y = 0, frictionless for everything
/// but what the hooks make of spike contacts. It collides with worms and
/// with any body of the user's whose groups admit [`GROUND_GROUP`].
pub fn build_ground(
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> (RigidBodyHandle, ColliderHandle) {
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let collider = ColliderBuilder::halfspace(rapier2d::na::Unit::new_unchecked(Vector::Y))
        .friction(0.0)
        .restitution(0.0)
        .user_data(GROUND_TAG)
        .collision_groups(InteractionGroups::new(
            GROUND_GROUP,
            Group::ALL,
            InteractionTestMode::And,
        ));
    (
        ground,
        colliders.insert_with_parent(collider, ground, bodies),
    )
}
