//! A plugin user's program, built by CI against the library without its
//! default features: a worm from the builder, a body of its own in the
//! worm's rapier world through `vermis::rapier2d`, components and
//! messages read back, and the run ended on `RunFinished`.

use bevy::prelude::*;
use vermis::prelude::*;
use vermis::rapier2d::prelude::{ColliderBuilder, RigidBodyBuilder, Vector};
use vermis::scene::GaitSpec;
use vermis::scene::builder::{SceneBuilder, WormBuilder};

fn main() -> AppExit {
    let worm = WormBuilder::new("w", 7)
        .load(19.792)
        .gait(GaitSpec::constructed(4, 0.1, 1.0));
    let scene = SceneBuilder::new("consumer", 2.0)
        .worm(worm)
        .build()
        .unwrap_or_else(|issue| panic!("{issue}"));
    let mut simulation = Simulation::new(scene);
    // A pebble of the user's own, ahead of the worm, in the same world.
    let world = &mut simulation.session_mut().world;
    let pebble = world
        .bodies
        .insert(RigidBodyBuilder::fixed().translation(Vector::new(20.0, 0.1)));
    let collider = ColliderBuilder::ball(0.1).build();
    world
        .colliders
        .insert_with_parent(collider, pebble, &mut world.bodies);

    let mut app = App::new();
    app.add_plugins((MinimalPlugins, VermisPlugin::default()))
        .insert_resource(Time::<Fixed>::from_seconds(1e-3))
        .add_systems(FixedUpdate, push.in_set(VermisSystems::Control))
        .add_systems(FixedUpdate, finish.after(VermisSystems::Writeback));
    app.world_mut().spawn(simulation);
    app.run()
}

/// A force of one's own on every point, along the ground.
fn push(mut forces: Query<&mut PointForce, With<Point>>) {
    for mut force in &mut forces {
        *force = PointForce::AlongGround(bevy::math::DVec2::new(0.1, 0.0));
    }
}

fn finish(
    mut finished: MessageReader<RunFinished>,
    points: Query<(&AlongGround, &PointPosition)>,
    mut exit: MessageWriter<AppExit>,
) {
    for run in finished.read() {
        let (along, position) = points.iter().next().expect("points");
        println!("t = {}: s = {} at {:?}", run.time, along.s, position.0);
        exit.write(AppExit::Success);
    }
}
