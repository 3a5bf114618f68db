//! Builds one worm in a rapier world: a dynamic body per mass point, a
//! motorised joint per link (a slider along the ground on a straight
//! terrain), and per point the ground law's constraint: a
//! spike collider (ratchet) or a ground friction joint (Coulomb laws, see
//! [`super::ground`]).
//!
//! On a curved terrain (see [`super::terrain`]) the points are free in the
//! plane (their rotations locked: a point is a ball) and each is held on
//! the terrain by its ground joint, whose locked normal row keeps the
//! centre at the support radius above the foot found on the exact profile
//! every step ([`GroundJoint::supporting`]); each link is the same one-row
//! motor as on a straight terrain, its axis turned onto the chord between
//! its points before every step ([`aim_links`]), so the worm bends over
//! crests and into valleys. Balls resting on the terrain's polyline
//! collider did the normal's job with contacts that lost energy at every
//! vertex (a free slide down y = −0.005 x² ran 0.4 % short of its theory),
//! and pin-slot links did the links' with a second row and a rotating
//! point for the slot.
//!
//! On flat ground and straight slopes the ground carries the points by a
//! lock of their translation normal to it: the normal reaction is the lock's
//! and does nothing along the ground (the tangential part of a slope's
//! gravity still acts). Frictionless support balls did the same job with a
//! contact each; the lock gives the same trajectories bit for bit and spares
//! the narrow phase and the solver half their ground contacts.

use rapier2d::prelude::*;

use super::ground::{GROUND_TAG, GroundJoint, SPIKE_TAG};
use super::terrain::{Frame, ground_shape};
use crate::theory::ground::{GroundLaw, GroundMap};

/// Collision group of the ground.
pub const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of all worm colliders: they touch the ground, never each other.
pub const WORM_GROUP: Group = Group::GROUP_2;
/// Collision group of the terrain's collider. A worm's spikes touch it;
/// on a curve its points' support balls do not (a joint holds each point
/// on the terrain, see [`GroundJoint::supporting`]), but a user's bodies in
/// [`GROUND_GROUP`] still touch them.
pub const TERRAIN_GROUP: Group = Group::GROUP_3;

/// Height of a point's centre above the ground, relative to the rest length.
const SUPPORT_RADIUS: f64 = 0.05;
/// How high a point's centre sits above the terrain: the support radius
/// on a straight terrain (the bodies' y is locked there), 0 on a curve,
/// where its ground joint holds the centre on the profile itself as the
/// theory's points are (a centre a radius r above it moves 1 − κr times
/// as fast as its foot, and a slide over a crest ran 1e-3 ahead of the
/// theory).
pub fn centre_height(frame: &Frame, rest_length: f64) -> f64 {
    if frame.is_curved() {
        0.0
    } else {
        SUPPORT_RADIUS * rest_length
    }
}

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
    /// Initial arc length of every point, head first (x on a straight terrain).
    pub positions: &'a [f64],
    /// How the world maps onto the terrain.
    pub frame: &'a Frame,
    /// Which points touch the ground law (K).
    pub contact: &'a [bool],
    /// The ground law along x.
    pub ground: &'a GroundMap,
    /// How the link joints are motorised.
    pub links: LinkMotor,
    /// Whether a constant brake acts on the spikes (they then need a
    /// ground friction joint for its forward friction, ideal ones too).
    pub braked: bool,
}

/// What a link's joint does along its axis.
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
    let spike_groups = InteractionGroups::new(
        WORM_GROUP,
        GROUND_GROUP | TERRAIN_GROUP,
        InteractionTestMode::And,
    );
    let mut points = Vec::new();
    let mut spikes = Vec::new();
    let mut friction = Vec::new();
    let mut drag = Vec::new();
    let ratchet_somewhere = layout.ground.laws().any(|l| l.needs_ratchet());
    // A brake turns every law with dry friction into a Coulomb law.
    let joint_somewhere = layout.braked
        || layout
            .ground
            .laws()
            .any(|l| matches!(l, GroundLaw::Coulomb(_) | GroundLaw::Viscous(_)));
    let curved = layout.frame.is_curved();
    for (&s, &contact) in layout.positions.iter().zip(layout.contact) {
        let centre = layout.frame.centre_at(s, centre_height(layout.frame, l0));
        let locked = if curved {
            LockedAxes::ROTATION_LOCKED
        } else {
            LockedAxes::ROTATION_LOCKED | LockedAxes::TRANSLATION_LOCKED_Y
        };
        let body = RigidBodyBuilder::dynamic()
            .translation(centre)
            .locked_axes(locked)
            .additional_mass(layout.mass)
            .can_sleep(false)
            .build();
        let handle = bodies.insert(body);
        if curved {
            let support = ColliderBuilder::ball(radius)
                .density(0.0)
                .friction(0.0)
                .restitution(0.0)
                .collision_groups(groups);
            colliders.insert_with_parent(support, handle, bodies);
        }
        let spike = (contact && ratchet_somewhere).then(|| {
            let spike = if curved {
                ColliderBuilder::ball(radius + SPIKE_DEPTH * l0)
            } else {
                let r = SPIKE_RADIUS * l0;
                ColliderBuilder::ball(r)
                    .translation(Vector::new(0.0, -(radius - r) - SPIKE_DEPTH * l0))
            };
            let spike = spike
                .density(0.0)
                .friction(0.0)
                .collision_groups(spike_groups)
                .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                .user_data(SPIKE_TAG);
            colliders.insert_with_parent(spike, handle, bodies)
        });
        let joint = if curved {
            Some(GroundJoint::supporting(ground, handle, joints))
        } else {
            (contact && joint_somewhere).then(|| GroundJoint::attach(ground, handle, joints))
        };
        if layout.drag > 0.0 {
            drag.push(joints.insert(ground, handle, drag_joint(layout.drag, curved), true));
        }
        points.push(handle);
        spikes.push(spike);
        friction.push(joint);
    }
    let links = points
        .windows(2)
        .map(|pair| joints.insert(pair[1], pair[0], link_joint(layout.links), true))
        .collect();
    WormBodies {
        points,
        spikes,
        friction,
        drag,
        links,
    }
}

/// A link: only its motor along its axis (x of both frames; the chord on
/// a curve, see [`aim_links`]). A prismatic joint would also lock the
/// relative normal translation and rotation, which the points' own locks
/// and the ground already fix: three solver rows a link where one does
/// the work, and PGS sweeps them all (a 200-cell step spent a tenth of
/// its time there).
fn link_joint(motor: LinkMotor) -> GenericJoint {
    let axis = JointAxis::LinX;
    let builder = GenericJointBuilder::new(JointAxesMask::empty()).contacts_enabled(false);
    let builder = match motor {
        LinkMotor::Velocity => builder
            .motor_model(axis, MotorModel::AccelerationBased)
            .motor_velocity(axis, 0.0, MOTOR_GAIN),
        LinkMotor::Spring {
            stiffness,
            damping,
            rest_length,
        } => builder
            .motor_model(axis, MotorModel::ForceBased)
            .motor_position(axis, rest_length, stiffness, damping),
        LinkMotor::Free => builder,
    };
    builder.build()
}

/// Turns a joint's x axis onto the world direction `along` (a unit
/// vector) in both of its frames: a link's onto its chord, a ground
/// joint's onto the terrain's tangent. A worm's points never turn (their
/// rotations are locked at the identity), so a body's frame is the world's.
pub fn aim_along(data: &mut GenericJoint, along: Vector) {
    let along = rotation_onto(along);
    let (anchor1, anchor2) = (data.local_anchor1(), data.local_anchor2());
    data.set_local_frame1(Pose::from_parts(anchor1, along));
    data.set_local_frame2(Pose::from_parts(anchor2, along));
}

/// The rotation that turns the x axis onto the unit vector `along`.
pub fn rotation_onto(along: Vector) -> Rotation {
    Rotation {
        re: along.x,
        im: along.y,
    }
}

/// Turns every link's axis onto its chord `chords[j]` (rear point to
/// front one) for the coming step: on a curve the chords turn as the worm
/// moves, and a link's motor must act along its own.
pub fn aim_links(worm: &WormBodies, chords: &[Vector], joints: &mut ImpulseJointSet) {
    for (&link, &chord) in worm.links.iter().zip(chords) {
        if let Some(joint) = joints.get_mut(link, false) {
            aim_along(&mut joint.data, chord);
        }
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
///
/// In the plane (a curved terrain) the drag is isotropic, −k0 v: the same
/// damper on both axes.
fn drag_joint(k0: f64, curved: bool) -> GenericJoint {
    let axes: &[JointAxis] = if curved {
        &[JointAxis::LinX, JointAxis::LinY]
    } else {
        &[JointAxis::LinX]
    };
    let mut builder = GenericJointBuilder::new(JointAxesMask::empty());
    for &axis in axes {
        builder = builder
            .motor_model(axis, MotorModel::ForceBased)
            .motor_velocity(axis, 0.0, k0)
            .motor_max_force(axis, f64::MAX);
    }
    builder.build()
}

/// The ground: a fixed half-space below y = 0 (a curve's polyline),
/// frictionless for everything but what the hooks make of spike contacts.
/// It collides with worms' spikes and with any body of the user's whose
/// groups admit [`TERRAIN_GROUP`] (all do by default).
pub fn build_ground(
    frame: &Frame,
    min_segment: f64,
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> (RigidBodyHandle, ColliderHandle) {
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let collider = ground_shape(frame, min_segment)
        .friction(0.0)
        .restitution(0.0)
        .user_data(GROUND_TAG)
        .collision_groups(InteractionGroups::new(
            TERRAIN_GROUP,
            Group::ALL,
            InteractionTestMode::And,
        ));
    (
        ground,
        colliders.insert_with_parent(collider, ground, bodies),
    )
}
