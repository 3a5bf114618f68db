//! The library's public calls with input out of range: each is an error
//! that says what is wrong and changes nothing, never a panic; and a scene
//! file reloaded through `SceneSource` announces its new run's end.

use std::sync::Arc;

use bevy::math::DVec2;
use bevy::prelude::*;
use bevy::reflect::structs::GetField;

use vermis::control::{Command, Controller, Feedback};
use vermis::physics::point::PointError;
use vermis::plugin::headless::headless_app;
use vermis::prelude::*;
use vermis::scene::GaitSpec;
use vermis::scene::builder::{SceneBuilder, WormBuilder};

/// A worm of `points` points on the constructed gait with one resting
/// point and T = 0.1, for `duration` seconds.
fn scene(points: usize, duration: f64) -> Scene {
    SceneBuilder::new("api", duration)
        .worm(
            WormBuilder::new("w", points)
                .load(2.0)
                .gait(GaitSpec::constructed(1, 0.1, 0.1)),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// The run of `scene` to its end, untouched: what a refused call must leave.
fn untouched(scene: Scene) -> Session {
    let mut session = Session::new(crate::support::valid(scene));
    session.run_to_end().expect("no blow-up");
    session
}

/// A controller that does nothing.
struct Idle;

impl Controller for Idle {
    fn control(&mut self, _: &Feedback<'_>, _: &mut Command) {}
}

#[test]
fn a_gait_of_another_number_of_links_is_refused_and_the_worm_keeps_its_own() {
    let mut session = Session::new(crate::support::valid(scene(7, 0.5)));
    let three_points = Session::new(crate::support::valid(scene(3, 0.5)));
    let short = Arc::clone(&three_points.world.worms[0].gait);
    assert_eq!(
        session.set_gait(0, Arc::clone(&short)),
        Err(SessionError::GaitLinks {
            worm: 0,
            links: 2,
            expected: 6
        })
    );
    assert_eq!(
        session.set_gait(1, short),
        Err(SessionError::Point(PointError::NoWorm {
            worm: 1,
            worms: 1
        }))
    );
    session.run_to_end().expect("no blow-up");
    assert!(
        session.recorder == untouched(scene(7, 0.5)).recorder,
        "the refused gaits changed nothing"
    );
}

#[test]
fn worm_and_point_indices_out_of_range_are_errors_that_name_them() {
    let mut session = Session::new(crate::support::valid(scene(7, 0.5)));
    let no_worm = session.add_controller(1, Box::new(Idle));
    assert_eq!(
        no_worm,
        Err(SessionError::Point(PointError::NoWorm {
            worm: 1,
            worms: 1
        }))
    );
    assert_eq!(
        session.point_body(2, 0),
        Err(SessionError::Point(PointError::NoWorm {
            worm: 2,
            worms: 1
        }))
    );
    let no_point = session.point_body(0, 7).expect_err("points 0 to 6");
    assert_eq!(
        no_point,
        SessionError::Point(PointError::NoPoint {
            worm: 0,
            point: 7,
            points: 7
        })
    );
    assert!(
        no_point.to_string().contains("point 7 of worm 0"),
        "{no_point}"
    );
    assert!(session.point_body(0, 6).is_ok(), "the tail");
    assert!(
        session.controls[0].sim.is_empty(),
        "no controller was added"
    );
}

#[test]
fn the_worlds_point_calls_refuse_indices_out_of_range_and_removed_bodies() {
    // They panicked on an index out of range, and a force on a removed
    // body vanished in silence.
    let mut session = Session::new(crate::support::valid(scene(7, 0.5)));
    let world = &mut session.world;
    let push = rapier2d::prelude::Vector::new(1.0, 0.0);
    assert_eq!(
        world.add_point_force(1, 0, push),
        Err(PointError::NoWorm { worm: 1, worms: 1 })
    );
    let no_point = PointError::NoPoint {
        worm: 0,
        point: 7,
        points: 7,
    };
    assert_eq!(
        world.add_point_force_along_ground(0, 7, (1.0, 0.0)),
        Err(no_point)
    );
    assert_eq!(world.point_in_plane(0, 7), Err(no_point));
    let tail = world.point_body(0, 6).expect("the tail");
    assert!(world.add_point_force(0, 6, push).is_ok());
    world.bodies.remove(
        tail,
        &mut rapier2d::prelude::IslandManager::new(),
        &mut world.colliders,
        &mut world.joints,
        &mut rapier2d::prelude::MultibodyJointSet::new(),
        &mut rapier2d::prelude::SoftBodySet::new(),
        true,
    );
    let gone = world
        .add_point_force_in_plane(0, 6, push)
        .expect_err("a removed body");
    assert_eq!(
        gone,
        PointError::BodyGone {
            worm: 0,
            point: 6,
            body: tail
        }
    );
    assert!(gone.to_string().contains("was removed"), "{gone}");
}

#[test]
fn a_force_on_a_point_its_simulation_lacks_is_removed_and_the_run_goes_on() {
    let mut app = headless_app(crate::support::valid(scene(3, 0.5)), 100);
    app.update();
    let world = app.world_mut();
    let mut rogue = *world
        .query::<&Point>()
        .iter(world)
        .next()
        .expect("a point entity");
    // Point's fields are private, but reflection (an inspector, a Bevy
    // scene file) can still write them.
    *rogue.get_field_mut::<usize>("worm").expect("the field") = 99;
    let pushed = world
        .spawn((rogue, PointForce::Plane(DVec2::new(100.0, 0.0))))
        .id();
    for _ in 0..10 {
        app.update();
    }
    let world = app.world_mut();
    assert!(
        world.get::<PointForce>(pushed).is_none(),
        "the force on worm 99 is removed"
    );
    let session = world
        .query::<&Simulation>()
        .single(world)
        .expect("one simulation")
        .session();
    assert!(!session.is_running(), "the run reached its end");
    assert!(
        session.recorder == untouched(scene(3, 0.5)).recorder,
        "the force acted nowhere"
    );
}

/// The reload test's messages.
#[derive(Resource, Default)]
struct Finished(Vec<RunFinished>);

#[cfg(feature = "assets")]
#[test]
fn a_scene_file_reloaded_after_its_run_ended_announces_the_new_runs_end() {
    use bevy::time::TimeUpdateStrategy;
    use vermis::plugin::scenes::{SceneFile, SceneSource, VermisScenesPlugin};

    let valid = crate::support::valid(scene(3, 0.2));
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin::default(),
        VermisPlugin::default(),
        VermisScenesPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_seconds(valid.physics.dt))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(50))
    .init_resource::<Finished>()
    .add_systems(
        Update,
        |mut read: MessageReader<RunFinished>, mut heard: ResMut<Finished>| {
            heard.0.extend(read.read().cloned())
        },
    );
    let file =
        (app.world_mut().resource_mut::<Assets<SceneFile>>()).add(SceneFile(Ok(valid.clone())));
    let source = app.world_mut().spawn(SceneSource(file.clone())).id();
    // Saving the file replaces the asset: the plugin hears `Modified`.
    let save = |app: &mut App| {
        let mut files = app.world_mut().resource_mut::<Assets<SceneFile>>();
        files
            .insert(file.id(), SceneFile(Ok(valid.clone())))
            .expect("a live handle");
    };
    let heard = |app: &App| app.world().resource::<Finished>().0.len();
    save(&mut app);
    for _ in 0..10 {
        app.update();
    }
    assert_eq!(heard(&app), 1, "the first run ended (200 steps in 10 × 50)");
    save(&mut app);
    for _ in 0..10 {
        app.update();
    }
    let finished = &app.world().resource::<Finished>().0;
    assert_eq!(finished.len(), 2, "the reloaded run announced its end too");
    assert_eq!(finished[1].simulation, source);
    assert!(
        (finished[1].time - 0.2).abs() < 1e-9,
        "{}",
        finished[1].time
    );
}
