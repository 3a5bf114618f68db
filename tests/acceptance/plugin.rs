//! The Bevy plugin under `MinimalPlugins`: simulations as entities, driven
//! by `app.update()`.

use bevy::math::DVec2;
use bevy::prelude::*;

use vermis::plugin::headless::{headless_app, headless_app_with_dt, run_headless, single_session};
use vermis::prelude::*;
use vermis::scene::GaitSpec;
use vermis::scene::builder::{SceneBuilder, WormBuilder};

use crate::physics::constructed_scene;

fn scene() -> Scene {
    constructed_scene(4, 2, "TailToHead", 0.1, "D2", 4.0, 1.0, 1e-3, 2.0)
}

/// Two worms of the book's examples, built in code.
fn two_worms_from_code() -> Scene {
    SceneBuilder::new("from code", 2.0)
        .worm(
            WormBuilder::new("seven", 7)
                .load(19.792)
                .gait(GaitSpec::constructed(4, 0.1, 1.0)),
        )
        .worm(
            WormBuilder::new("three", 3)
                .start(4.0)
                .load(2.0)
                .gait(GaitSpec::constructed(1, 0.1, 1.0)),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// Every message of type `M` the plugin sends, in order.
#[derive(Resource)]
struct Heard<M>(Vec<M>);

/// Makes `app` keep every `M` in [`Heard<M>`], read after the writeback.
fn listen<M: Message + Clone>(app: &mut App) {
    app.insert_resource(Heard::<M>(Vec::new())).add_systems(
        FixedUpdate,
        (|mut read: MessageReader<M>, mut heard: ResMut<Heard<M>>| {
            heard.0.extend(read.read().cloned())
        })
        .after(VermisSystems::Writeback),
    );
}

/// Updates until every simulation has finished; the messages on the way.
fn run_all(app: &mut App) -> Vec<RunFinished> {
    listen::<RunFinished>(app);
    for _ in 0..1000 {
        app.update();
        let world = app.world_mut();
        if world
            .query::<&Simulation>()
            .iter(world)
            .all(|s| !s.session().is_running())
        {
            return std::mem::take(&mut app.world_mut().resource_mut::<Heard<RunFinished>>().0);
        }
    }
    panic!("the simulations did not finish");
}

#[test]
fn each_update_runs_the_requested_fixed_steps_in_order() {
    #[derive(Resource, Default)]
    struct Seen(Vec<u64>);
    let mut app = headless_app(crate::support::valid(scene()), 25);
    app.init_resource::<Seen>().add_systems(
        FixedUpdate,
        (|sims: Query<&Simulation>, mut seen: ResMut<Seen>| {
            seen.0
                .extend(sims.iter().map(|s| s.session().world.steps()))
        })
        .after(VermisSystems::Measure),
    );
    // Bevy's first update only starts the clock; every later one runs 25 steps.
    for _ in 0..5 {
        app.update();
    }
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len(), 100, "4 timed updates × 25 fixed steps");
    assert_eq!(
        *seen,
        (1..=100).collect::<Vec<u64>>(),
        "a system after Measure sees every step once, in order"
    );
}

#[test]
fn a_headless_bevy_run_equals_the_plain_session_bit_for_bit() {
    // A kinematic drive on spikes, and a dynamic drive on stiction, whose
    // ground joints carry a slip state from step to step.
    let sticky =
        Scene::load("scenes/inchworm_sticky.ron".as_ref()).unwrap_or_else(|e| panic!("{e}"));
    for (scene, steps) in [(scene(), 2000), (sticky.into_scene(), 8000)] {
        let bevy_run =
            run_headless(crate::support::valid(scene.clone()), |_, _| {}).expect("no blow-up");
        let mut plain = Session::new(crate::support::valid(scene));
        plain.run_to_end().expect("no blow-up");
        let bevy_run = &bevy_run.sessions[0];
        assert_eq!(bevy_run.world.steps(), steps);
        assert_eq!(bevy_run.recorder, plain.recorder);
        let (a, b) = (bevy_run.report(1.0), plain.report(1.0));
        assert_eq!(a.worms, b.worms);
    }
}

#[test]
fn two_worms_from_code_and_one_from_a_scene_file_share_an_app_as_entities() {
    let file = Scene::load("scenes/gait_n3_a1.ron".as_ref())
        .map(|s| s.with_duration(Some(2.0)).expect("valid duration"))
        .unwrap_or_else(|e| panic!("{e}"));
    let code = two_worms_from_code();
    let mut app = headless_app_with_dt(1e-3, 100);
    let from_code = app
        .world_mut()
        .spawn(Simulation::new(crate::support::valid(code.clone())))
        .id();
    let from_file = app
        .world_mut()
        .spawn(Simulation::new(crate::support::valid(file.clone())))
        .id();
    let finished = run_all(&mut app);

    let mut ends: Vec<_> = finished.iter().map(|f| (f.simulation, f.time)).collect();
    ends.sort_by_key(|(e, _)| *e);
    let mut expected = vec![(from_code, 2.0), (from_file, 2.0)];
    expected.sort_by_key(|(e, _)| *e);
    assert_eq!(
        ends, expected,
        "one RunFinished per simulation, at its duration"
    );

    let world = app.world_mut();
    let mut worms: Vec<_> = world
        .query::<&Worm>()
        .iter(world)
        .map(|w| (w.simulation(), w.index(), w.name().to_string()))
        .collect();
    worms.sort();
    let mut want = vec![
        (from_code, 0, "seven".to_string()),
        (from_code, 1, "three".into()),
        (from_file, 0, file.worms[0].name.clone()),
    ];
    want.sort();
    assert_eq!(worms, want, "a worm entity per worm of each scene");

    for (entity, scene) in [(from_code, code), (from_file, file.into_scene())] {
        let mut plain = Session::new(crate::support::valid(scene));
        plain.run_to_end().expect("no blow-up");
        let session = world
            .get::<Simulation>(entity)
            .expect("simulation")
            .session();
        assert_eq!(
            session.recorder, plain.recorder,
            "each simulation is its plain session"
        );
        let mut points = world.query::<(&Point, &PointPosition, &Transform, &TheoryPoint)>();
        let mine: Vec<_> = points
            .iter(world)
            .filter(|(p, ..)| p.simulation() == entity)
            .collect();
        let total: usize = plain.scene.worms.iter().map(|w| w.points).sum();
        assert_eq!(mine.len(), total, "a point entity per mass point");
        for (point, position, transform, theory) in mine {
            let x = plain.latest[point.worm()].positions[point.index()];
            assert_eq!(position.0.x, x, "written back in f64");
            assert_eq!(transform.translation.x, x as f32, "and in the Transform");
            assert_eq!(
                theory.x,
                plain.theories[point.worm()].positions()[point.index()]
            );
        }
        let mut motions = world.query::<(&Worm, &WormMotion, &TheoryMotion)>();
        for (worm, motion, theory) in motions
            .iter(world)
            .filter(|(w, ..)| w.simulation() == entity)
        {
            assert_eq!(motion.mode, WormMode::Finished);
            assert_eq!(
                motion.centre_of_mass,
                plain.latest[worm.index()].centre_of_mass()
            );
            assert_eq!(
                theory.centre_of_mass,
                plain.theories[worm.index()].centre_of_mass()
            );
        }
    }

    world.entity_mut(from_code).despawn();
    let left: Vec<_> = world
        .query::<&Point>()
        .iter(world)
        .map(|p| p.simulation())
        .collect();
    assert!(
        !left.is_empty() && left.iter().all(|&s| s == from_file),
        "despawning a simulation removes its worms and points"
    );
}

#[test]
fn the_plugin_leaves_the_apps_fixed_timestep_alone() {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins)
        .insert_resource(Time::<Fixed>::from_hz(240.0))
        .add_plugins(VermisPlugin::default());
    app.world_mut()
        .spawn(Simulation::new(crate::support::valid(scene())));
    for _ in 0..3 {
        app.update();
    }
    let fixed = app.world().resource::<Time<Fixed>>();
    assert_eq!(fixed.timestep(), Time::<Fixed>::from_hz(240.0).timestep());
}

#[test]
fn a_blow_up_arrives_as_a_message_and_fails_the_worm() {
    let mut app = headless_app(crate::support::valid(scene()), 10);
    listen::<BlowUp>(&mut app);
    app.update();
    app.update();
    // Your own hand in the world: a NaN velocity on point 1.
    let world = app.world_mut();
    let mut sims = world.query::<&mut Simulation>();
    let mut sim = sims.single_mut(world).expect("one simulation");
    let session = sim.session_mut();
    let body = session.point_body(0, 1).expect("point 1 of worm 0");
    session.world.bodies[body].set_linvel(rapier2d::prelude::Vector::new(f64::NAN, 0.0), true);
    for _ in 0..3 {
        app.update();
    }
    let blow_ups = &app.world().resource::<Heard<BlowUp>>().0;
    assert_eq!(blow_ups.len(), 1, "one message, not one per step");
    let text = blow_ups[0].error.to_string();
    assert!(
        text.contains("blew up at t = 0.0110") && text.contains("non-finite"),
        "{text}"
    );
    let world = app.world_mut();
    let modes: Vec<_> = world
        .query::<&WormMotion>()
        .iter(world)
        .map(|m| m.mode)
        .collect();
    assert_eq!(modes, [WormMode::Failed]);
}

#[test]
fn a_point_force_of_minus_gamma_on_every_point_is_the_load_gamma() {
    let loaded = scene();
    let mut unloaded = loaded.clone();
    unloaded.worms[0].load = vermis::scene::Load::Uniform(0.0);
    let gamma = 4.0;
    let mut app = headless_app(crate::support::valid(unloaded), 100);
    let world = app.world_mut();
    let points: Vec<Entity> = world
        .query_filtered::<Entity, With<Point>>()
        .iter(world)
        .collect();
    for point in points {
        world
            .entity_mut(point)
            .insert(PointForce::Plane(DVec2::new(-gamma, 0.0)));
    }
    for _ in 0..25 {
        app.update();
    }
    let pushed = single_session(&mut app);
    let mut reference = Session::new(crate::support::valid(loaded));
    reference.run_to_end().expect("no blow-up");
    assert_eq!(pushed.world.steps(), reference.world.steps());
    for (a, b) in pushed.latest[0]
        .positions
        .iter()
        .zip(&reference.latest[0].positions)
    {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}

#[test]
fn progress_reaches_the_total() {
    let mut last = (0, 1);
    run_headless(crate::support::valid(scene()), |done, total| {
        last = (done, total)
    })
    .expect("no blow-up");
    assert_eq!(last, (2000, 2000));
}

#[test]
fn the_builder_refuses_what_a_scene_file_refuses_with_the_same_field_and_reason() {
    let file = |resting: usize, mass: f64| {
        format!(
            "(name: \"b\", duration: 2.0, worms: [(name: \"w\", points: 7, mass: {mass:?}, rest_length: 1.0,
               gait: Constructed(resting: {resting}, amplitude: 0.1, period: 1.0))])"
        )
    };
    let built = |resting: usize, mass: f64| {
        SceneBuilder::new("b", 2.0)
            .worm(
                WormBuilder::new("w", 7)
                    .mass(mass)
                    .gait(GaitSpec::constructed(resting, 0.1, 1.0)),
            )
            .build()
    };
    for (resting, mass) in [(7, 1.0), (4, -1.0), (0, 1.0)] {
        let issue = built(resting, mass).expect_err("refused");
        match Scene::parse(&file(resting, mass), "b.ron".as_ref()) {
            Err(vermis::scene::SceneError::Invalid { field, reason, .. }) => {
                assert_eq!((issue.field, issue.reason), (field, reason));
            }
            other => panic!("the file must be refused too: {other:?}"),
        }
    }
    let from_file = Scene::parse(&file(4, 1.0), "b.ron".as_ref()).expect("valid");
    assert_eq!(
        built(4, 1.0).expect("valid"),
        from_file,
        "same defaults as a file"
    );
}

#[test]
fn the_plugin_steps_in_the_schedule_it_is_given() {
    // In `Update`: one step per frame, whatever Time<Fixed> says.
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, VermisPlugin::in_schedule(Update)));
    app.world_mut()
        .spawn(Simulation::new(crate::support::valid(scene())));
    for _ in 0..7 {
        app.update();
    }
    assert_eq!(single_session(&mut app).world.steps(), 7);
}

#[test]
fn the_diagnostics_plugin_puts_the_steps_times_and_counts_into_bevys_store() {
    use bevy::diagnostic::DiagnosticsStore;
    use vermis::plugin::{VermisDiagnosticsPlugin as D, VermisPlugin};
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, VermisPlugin::default(), D));
    app.finish();
    let valid = crate::support::valid(scene());
    let [kept, broken] =
        [(); 2].map(|_| app.world_mut().spawn(Simulation::new(valid.clone())).id());
    use bevy::diagnostic::{Diagnostic, DiagnosticPath};
    fn read(app: &App, path: &DiagnosticPath, how: fn(&Diagnostic) -> Option<f64>) -> f64 {
        let store = app.world().resource::<DiagnosticsStore>();
        store.get(path).and_then(how).unwrap_or(f64::NAN)
    }
    fn average(app: &App, path: &DiagnosticPath) -> f64 {
        read(app, path, Diagnostic::average)
    }
    let counts = |app: &App| {
        let latest = |path| read(app, path, Diagnostic::value);
        (latest(&D::WORMS), latest(&D::BLOW_UPS))
    };
    for _ in 0..20 {
        app.world_mut().run_schedule(FixedUpdate);
    }
    // Each of two simulations of one kinematic worm: every part took time
    // (the recorder's samples, every tenth step, in the steps' average),
    // and the parts fit in the step.
    let step = average(&app, &D::STEP_TIME);
    let parts: Vec<f64> = [
        &D::CHAIN_SOLVE_TIME,
        &D::ENGINE_TIME,
        &D::THEORY_TIME,
        &D::RECORDER_TIME,
    ]
    .map(|p| average(&app, p))
    .to_vec();
    assert!(parts.iter().all(|p| *p > 0.0), "{parts:?}");
    assert!(
        parts.iter().sum::<f64>() < step,
        "{parts:?} in a step of {step} ms"
    );
    assert_eq!(counts(&app), (2.0, 0.0));
    // One simulation blows up: one worm runs on.
    let mut sim = app
        .world_mut()
        .get_mut::<Simulation>(broken)
        .expect("spawned");
    let session = sim.session_mut();
    let body = session.point_body(0, 1).expect("point 1");
    session.world.bodies[body].set_linvel(rapier2d::prelude::Vector::new(f64::NAN, 0.0), true);
    app.world_mut().run_schedule(FixedUpdate);
    assert_eq!(counts(&app), (1.0, 1.0));
    assert!(app.world().get::<Simulation>(kept).is_some());
}
