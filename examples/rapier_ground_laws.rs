//! Vermis's ground laws on someone else's rapier bodies, without Bevy and
//! without a worm: two sleds on a fixed ground, pushed back and forth by the
//! same force F(t) = 2 sin(2π t).
//!
//! - Sled A carries a *spike collider*: a small ball tagged with
//!   [`SPIKE_TAG`] whose contact with the ground (tagged [`GROUND_TAG`])
//!   Vermis's hook ([`GroundHooks`]) turns into a one-way ratchet, ẋ ≥ 0
//!   (spec 01 (2.12)). It only ever moves forward.
//! - Sled B has a *ground friction joint* ([`GroundJoint`]) with anisotropic
//!   Coulomb friction (spec 02 §3.2): it holds until the push exceeds the
//!   stiction bound of its direction, then slides against the sliding
//!   force. The push (amplitude 2) beats the forward bound (0.5) for most of
//!   each forward half-period and the backward one (1.5) only near the
//!   backward peaks, so B creeps forward too, more slowly, with short slides
//!   back.

//!
//! Run with `cargo run --release --example rapier_ground_laws`.

use std::f64::consts::TAU;
use std::sync::Arc;

use vermis::physics::ground::{GROUND_TAG, GroundHooks, GroundJoint, SPIKE_TAG};
use vermis::rapier2d::prelude::*;
use vermis::theory::ground::{Coulomb, GroundLaw, GroundMap};

fn main() {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut joints = ImpulseJointSet::new();
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let halfspace =
        ColliderBuilder::halfspace(vermis::rapier2d::na::Unit::new_unchecked(Vector::Y))
            .friction(0.0)
            .user_data(GROUND_TAG);
    colliders.insert_with_parent(halfspace, ground, &mut bodies);

    // Your own bodies: boxes resting on the ground, frictionless themselves.
    let sled = |x: f64, bodies: &mut RigidBodySet, colliders: &mut ColliderSet| {
        let body = bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, 0.1))
                .lock_rotations()
                .can_sleep(false),
        );
        let shell = ColliderBuilder::cuboid(0.2, 0.1)
            .density(25.0)
            .friction(0.0);
        colliders.insert_with_parent(shell, body, bodies);
        body
    };
    let a = sled(0.0, &mut bodies, &mut colliders);
    let b = sled(2.0, &mut bodies, &mut colliders);

    // Sled A's spike: a small ball reaching just below its shell, tagged for the hook.
    let spike = ColliderBuilder::ball(0.01)
        .translation(Vector::new(0.0, -0.1))
        .density(0.0)
        .friction(0.0)
        .user_data(SPIKE_TAG)
        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS);
    colliders.insert_with_parent(spike, a, &mut bodies);
    // The hook needs the ground's law along x; spikes everywhere here.
    let hooks = GroundHooks::new(Arc::new(GroundMap::uniform(GroundLaw::Ratchet)));

    // Sled B's ground friction joint and its law.
    let mut friction = GroundJoint::attach(ground, b, &mut joints);
    let law = GroundLaw::Coulomb(Coulomb {
        static_backward: 1.5,
        static_forward: 0.5,
        backward: 1.0,
        forward: 0.3,
    });

    let params = IntegrationParameters {
        dt: 1e-3,
        ..IntegrationParameters::default()
    };
    let mut pipeline = PhysicsPipeline::new();
    let (mut islands, mut broad_phase, mut narrow_phase) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut multibodies, mut soft, mut ccd) = (
        MultibodyJointSet::new(),
        SoftBodySet::new(),
        CCDSolver::new(),
    );
    let x = |bodies: &RigidBodySet, h: RigidBodyHandle| bodies[h].translation().x;

    println!(
        "{:>5} {:>8} {:>10} {:>10}",
        "t", "push", "x_A spike", "x_B coulomb"
    );
    for step in 0..3000 {
        let t = step as f64 * params.dt;
        let push = 2.0 * (TAU * t).sin();
        for h in [a, b] {
            let body = &mut bodies[h];
            body.reset_forces(false);
            body.add_force(Vector::new(push, 0.0), false);
        }
        // After the body's own forces: the joint adds its offset force.
        friction.prepare(law, &mut bodies, &mut joints);
        pipeline.step(
            Vector::new(0.0, -9.81),
            &params,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut joints,
            &mut multibodies,
            &mut soft,
            &mut ccd,
            &hooks,
            &(),
        );
        friction.finish(&bodies, &joints, &params);
        if step % 250 == 0 {
            println!(
                "{t:>5.2} {push:>8.3} {:>10.4} {:>10.4}",
                x(&bodies, a),
                x(&bodies, b)
            );
        }
    }
    println!(
        "after 3 s: the ratchet sled moved {:.4}, the Coulomb sled {:.4}",
        x(&bodies, a),
        x(&bodies, b) - 2.0
    );
}
