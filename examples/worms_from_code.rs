//! Worms built in code (no RON), spawned into your Bevy app, with rapier
//! bodies of your own in their world:
//!
//! - worm `tug` drags a **payload** behind its tail: a box on Coulomb
//!   friction F = 10 (Vermis's ground friction joint), held by a rigid rod.
//!   That is the book's tail end force F1 = F (spec 02 Remark 2.30): the
//!   worm, on a load that lets it skid, skids less and is slower (0.319
//!   against 0.336 alone; the acceptance test `payload` checks this against
//!   the theory with that end force, 0.3186);
//! - worm `dozer`, the same worm, runs into an **obstacle**: a box lying on
//!   the ground ahead, on the same friction, which its head spike shoves
//!   forward from the first touch on: an end force F0 = F at the head,
//!   which by Remark 2.30 acts on the centre of mass as F1 does (0.320).
//!
//! The theory beside each worm knows neither body, so the printout shows
//! what they cost: the simulated mean speed against the theory's.
//!
//! Run with `cargo run --release --example worms_from_code`.

use bevy::prelude::*;
use vermis::physics::ground::GroundJoint;
use vermis::plugin::headless::headless_app_with_dt;
use vermis::prelude::*;
use vermis::rapier2d::prelude::*;
use vermis::scene::GaitSpec;
use vermis::scene::builder::{SceneBuilder, WormBuilder};
use vermis::theory::ground::{Coulomb, GroundLaw};

/// The ground friction joints of your bodies; the Vermis worms have their own.
#[derive(Resource, Default)]
struct OwnFriction(Vec<GroundJoint>);

fn main() -> Result<(), vermis::scene::error::Issue> {
    let gait = GaitSpec::constructed(4, 0.1, 1.0);
    let scene = SceneBuilder::new("payload and obstacle", 6.0)
        .solver_iterations(64)
        .worm(WormBuilder::new("tug", 7).load(8.0).gait(gait.clone()))
        .worm(
            WormBuilder::new("dozer", 7)
                .start(12.0)
                .load(8.0)
                .gait(gait),
        )
        .build()?;
    // MinimalPlugins, the plugin, Time<Fixed> at dt, 100 fixed steps per update.
    let mut app = headless_app_with_dt(scene.physics.dt, 100);
    app.init_resource::<OwnFriction>()
        .add_systems(Startup, add_payload_and_obstacle)
        .add_systems(FixedUpdate, prepare_friction.in_set(VermisSystems::Control))
        .add_systems(
            FixedUpdate,
            finish_friction
                .after(VermisSystems::Step)
                .before(VermisSystems::Measure),
        )
        .add_systems(Update, report_at_the_end);
    app.world_mut().spawn(Simulation::new(scene));
    app.run();
    Ok(())
}

/// A box of half extents (0.2, 0.1) sliding on Coulomb friction `f`, held
/// at its height like the worm's points.
fn sled(
    world: &mut vermis::physics::PhysicsWorld,
    x: f64,
    f: f64,
) -> (RigidBodyHandle, GroundJoint) {
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, 0.1))
            .locked_axes(LockedAxes::ROTATION_LOCKED | LockedAxes::TRANSLATION_LOCKED_Y)
            .can_sleep(false),
    );
    let shell = ColliderBuilder::cuboid(0.2, 0.1)
        .density(0.25)
        .friction(0.0);
    world
        .colliders
        .insert_with_parent(shell, body, &mut world.bodies);
    let mut friction = GroundJoint::attach(world.ground_body, body, &mut world.joints);
    friction.law = GroundLaw::Coulomb(Coulomb {
        static_backward: f,
        static_forward: f,
        backward: f,
        forward: f,
    });
    (body, friction)
}

fn add_payload_and_obstacle(mut sims: Query<&mut Simulation>, mut own: ResMut<OwnFriction>) {
    let Ok(mut sim) = sims.single_mut() else {
        return;
    };
    let session = sim.session_mut();
    // The tug's tail (point 6) and the dozer's head (point 0).
    let (Ok(tail), Ok(head)) = (session.point_body(0, 6), session.point_body(1, 0)) else {
        error!("the scene has no tug of 7 points and dozer");
        return;
    };
    let world = &mut session.world;
    // The payload: a rod from the tug's tail to a sled 0.5 behind it.
    let x = world.bodies[tail].translation().x - 0.5;
    let (payload, friction) = sled(world, x, 10.0);
    let rod = FixedJointBuilder::new().local_anchor1(Vector::new(-0.5, 0.1 - 0.05));
    world.joints.insert(tail, payload, rod, true);
    own.0.push(friction);
    // The obstacle: a sled lying 0.5 ahead of the dozer's head (0.3 of free ground).
    let head = world.bodies[head].translation().x;
    let (_, friction) = sled(world, head + 0.5, 10.0);
    own.0.push(friction);
}

/// Your bodies' friction for the coming step (after Control, Drive only
/// touches Vermis's own bodies).
fn prepare_friction(mut sims: Query<&mut Simulation>, mut own: ResMut<OwnFriction>) {
    let Ok(mut sim) = sims.single_mut() else {
        return;
    };
    let world = &mut sim.session_mut().world;
    for joint in &mut own.0 {
        world.bodies[joint.body].reset_forces(false);
        joint.prepare(joint.law, &mut world.bodies, &mut world.joints);
    }
}

/// Their slip state after the rapier step.
fn finish_friction(sims: Query<&Simulation>, mut own: ResMut<OwnFriction>) {
    let Ok(sim) = sims.single() else {
        return;
    };
    let world = &sim.session().world;
    for joint in &mut own.0 {
        joint.finish(&world.bodies, &world.joints, &world.params);
    }
}

fn report_at_the_end(
    mut finished: MessageReader<RunFinished>,
    worms: Query<(&Worm, &WormMotion, &TheoryMotion)>,
    sims: Query<&Simulation>,
    own: Res<OwnFriction>,
    mut exit: MessageWriter<AppExit>,
) {
    for run in finished.read() {
        if let (Ok(sim), Some(obstacle)) = (sims.single(), own.0.get(1)) {
            let x = sim.session().world.bodies[obstacle.body].translation().x;
            println!("the obstacle was shoved to x = {x:.3} (from 12.5)");
        }
        for (worm, sim, theory) in &worms {
            println!(
                "{:>5}: mean speed {:.4} simulated, {:.4} by the theory without your bodies",
                worm.name(),
                sim.average_speed,
                theory.average_speed
            );
        }
        println!("finished at t = {}", run.time);
        exit.write(AppExit::Success);
    }
}
