//! The plugin's components as a Bevy user reads them: one frame (the
//! plane) for `Transform`, `PointPosition` and `PointVelocity` on every
//! terrain, the along-ground quantities in `AlongGround`, forces in the
//! frame they say, writeback only when something changed and never after
//! the run, the current gear on `Worm`, and the gear, brake and spike
//! messages.

use std::path::Path;

use bevy::math::DVec2;
use bevy::prelude::*;
use vermis::plugin::headless::{headless_app, single_session};
use vermis::prelude::*;
use vermis::terrain::Place;

fn load(path: &str) -> Scene {
    Scene::load(Path::new(path))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// Where a point `height` above the ground at arc length `s` is in the
/// plane, from the terrain's own geometry (not from the world's frame).
fn in_plane(place: Place, height: f64) -> DVec2 {
    let [nx, ny] = place.normal();
    DVec2::new(place.x + height * nx, place.y + height * ny)
}

#[test]
fn points_are_in_the_plane_and_along_the_ground_on_flat_slope_and_curve() {
    for path in [
        "scenes/gait_n7_a4.ron",
        "scenes/slope_n7_a4.ron",
        "scenes/hill_2_36_gentle.ron",
    ] {
        let scene = load(path);
        let profile = scene.terrain.profile();
        let mut app = headless_app(crate::support::valid(scene), 100);
        (0..5).for_each(|_| app.update());
        let world = app.world_mut();
        let mut points =
            world.query::<(&Transform, &PointPosition, &PointVelocity, &AlongGround)>();
        let mut heights = Vec::new();
        for (transform, position, velocity, along) in points.iter(world) {
            let place = profile.at(along.s);
            let expected = in_plane(place, along.height);
            // The feet are found to 1e-9 of the profile; the centre is then
            // its height along the normal.
            assert!(
                (position.0 - expected).length() < 1e-8,
                "{path}: PointPosition {} is not the ground's point {expected} (s = {}, h = {})",
                position.0,
                along.s,
                along.height
            );
            let drawn = transform.translation.truncate().as_dvec2();
            assert!(
                (drawn - position.0).length() < 1e-5 * (1.0 + position.0.length()),
                "{path}: the Transform is drawn where the point is"
            );
            let [tx, ty] = place.tangent;
            let along_tangent = velocity.0.dot(DVec2::new(tx, ty));
            assert!(
                (along_tangent - along.speed).abs() < 1e-9,
                "{path}: speed along the tangent {along_tangent} vs {}",
                along.speed
            );
            heights.push(position.0.y);
        }
        if path.contains("slope") {
            // 30° up: the worm (6 l0 long) is drawn inclined, not level.
            let spread = heights.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b))
                - heights.iter().fold(f64::INFINITY, |a, b| a.min(*b));
            assert!(spread > 2.5, "{path}: heights {heights:?}");
        }
    }
}

/// An unloaded copy of `scene`, pushed by `force` on every point, runs
/// like the loaded one.
fn pushed_like_loaded(scene: Scene, force: impl Fn(f64) -> PointForce) {
    let mut unloaded = scene.clone();
    let gamma = match scene.worms[0].load {
        vermis::scene::Load::Uniform(gamma) => gamma,
        ref other => panic!("a uniform load, not {other:?}"),
    };
    unloaded.worms[0].load = vermis::scene::Load::Uniform(0.0);
    let mut app = headless_app(crate::support::valid(unloaded), 100);
    let world = app.world_mut();
    let points: Vec<Entity> = (world.query_filtered::<Entity, With<Point>>())
        .iter(world)
        .collect();
    for point in points {
        world.entity_mut(point).insert(force(gamma));
    }
    (0..20).for_each(|_| app.update());
    let pushed = single_session(&mut app);
    let mut reference = Session::new(crate::support::valid(scene));
    while reference.world.steps() < pushed.world.steps() {
        reference.advance();
    }
    let (a, b) = (&pushed.latest[0].positions, &reference.latest[0].positions);
    for (a, b) in a.iter().zip(b) {
        assert!((a - b).abs() < 1e-9, "pushed {a} vs loaded {b}");
    }
}

#[test]
fn a_point_force_along_the_ground_or_in_the_plane_acts_in_its_frame() {
    let slope = load("scenes/slope_n7_a4.ron");
    let beta = 30f64.to_radians();
    // Γ acts backward along the slope: along the ground it is (−Γ, 0); in
    // the plane it points down the slope, (−Γ cos β, −Γ sin β).
    pushed_like_loaded(slope.clone(), |gamma| {
        PointForce::AlongGround(DVec2::new(-gamma, 0.0))
    });
    pushed_like_loaded(slope, |gamma| {
        PointForce::Plane(-gamma * DVec2::new(beta.cos(), beta.sin()))
    });
    let hill = load("scenes/hill_2_36_gentle.ron");
    pushed_like_loaded(hill, |gamma| {
        PointForce::AlongGround(DVec2::new(-gamma, 0.0))
    });
}

#[test]
fn nothing_is_written_after_the_run_and_only_what_changed_before() {
    let mut scene = load("scenes/gait_n7_a4.ron");
    scene.duration = 2.0;
    let mut app = headless_app(crate::support::valid(scene), 100);
    (0..21).for_each(|_| app.update());
    let world = app.world_mut();
    assert!(!single_session_of(world).is_running(), "the run ended");
    let ticks = |world: &mut World| -> Vec<_> {
        let mut points = world.query::<(Ref<PointPosition>, Ref<AlongGround>, Ref<PointMode>)>();
        let mut worms = world.query::<(Ref<Worm>, Ref<WormMotion>, Ref<TheoryMotion>)>();
        let mut all: Vec<_> = (points.iter(world))
            .flat_map(|(a, b, c)| [a.last_changed(), b.last_changed(), c.last_changed()])
            .collect();
        all.extend(
            (worms.iter(world))
                .flat_map(|(a, b, c)| [a.last_changed(), b.last_changed(), c.last_changed()]),
        );
        all
    };
    let at_the_end = ticks(world);
    (0..3).for_each(|_| app.update());
    assert_eq!(ticks(app.world_mut()), at_the_end, "written after the end");
    // A resting point's mode stays Resting over a stroke of the others: it
    // is written when it changes, not every step.
    let world = app.world_mut();
    let mut modes = world.query::<Ref<PointMode>>();
    let changed_at: Vec<_> = modes.iter(world).map(|m| m.last_changed()).collect();
    let distinct: std::collections::BTreeSet<_> = changed_at.iter().map(|t| t.get()).collect();
    assert!(
        distinct.len() > 1,
        "every mode was written in the same step: {changed_at:?}"
    );
}

fn single_session_of(world: &mut World) -> &Session {
    let mut sims = world.query::<&Simulation>();
    sims.single(world).expect("one simulation").session()
}

/// Every message of type `M`, kept as the app runs.
#[derive(Resource)]
struct Heard<M>(Vec<M>);

impl<M> Default for Heard<M> {
    fn default() -> Self {
        Self(Vec::new())
    }
}

fn hear<M: Message + Clone>(mut reader: MessageReader<M>, mut heard: ResMut<Heard<M>>) {
    heard.0.extend(reader.read().cloned());
}

fn listening(scene: Scene) -> App {
    let mut app = headless_app(crate::support::valid(scene), 100);
    app.init_resource::<Heard<GearShifted>>()
        .init_resource::<Heard<BrakeChanged>>()
        .init_resource::<Heard<SpikeFailed>>()
        .add_systems(
            FixedUpdate,
            (
                hear::<GearShifted>,
                hear::<BrakeChanged>,
                hear::<SpikeFailed>,
            )
                .after(VermisSystems::Writeback),
        );
    app
}

fn run_to_end(app: &mut App) {
    while single_session(app).is_running() {
        app.update();
    }
}

#[test]
fn the_worm_shows_its_gear_and_a_message_marks_every_shift() {
    let mut app = listening(load("scenes/hilly_gear_shift_strong_spikes.ron"));
    run_to_end(&mut app);
    let session = single_session(&mut app);
    let log = session.controls[0].cycles().expect("a controller").clone();
    let world = app.world_mut();
    let shifts = world.resource::<Heard<GearShifted>>().0.clone();
    // The log's own gear changes, counted from its cycles.
    let gears: Vec<(usize, f64)> = log
        .cycles
        .iter()
        .map(|c| (c.resting, c.amplitude))
        .collect();
    let changes = 1 + gears.windows(2).filter(|g| g[0] != g[1]).count();
    assert!(changes >= 2, "the scene shifts gear: {gears:?}");
    assert_eq!(shifts.len(), changes, "one message per shift");
    for (shift, next) in shifts.iter().zip(shifts.iter().skip(1)) {
        assert_eq!(
            next.from,
            Some(shift.to),
            "each shift starts from the last gear"
        );
        assert!(next.time > shift.time);
    }
    let last = log.cycles.last().expect("cycles");
    let mut worms = world.query::<&Worm>();
    let worm = worms.single(world).expect("one worm");
    let gear = worm.gear().expect("a gear");
    assert_eq!(
        (gear.resting, gear.amplitude),
        (last.resting, last.amplitude)
    );
    assert_eq!(shifts.last().map(|s| s.to), Some(gear));
    let shown = format!("{:?}", worm.gait());
    assert!(
        shown.contains("Shifting"),
        "the current cycle's gait: {shown}"
    );
}

#[test]
fn a_brake_and_broken_or_overloaded_spikes_send_messages() {
    // HILLY 2 brakes from its first cycle on with the same B downhill.
    let mut app = listening(load("scenes/hilly_2_descent.ron"));
    run_to_end(&mut app);
    let brakes = &app.world().resource::<Heard<BrakeChanged>>().0;
    assert_eq!(brakes.len(), 1, "{brakes:?}");
    assert!((brakes[0].brake - 6.0529).abs() < 1e-4, "{brakes:?}");

    // Spike 1 is switched off over [15, 25).
    let mut scene = load("scenes/adaptive/worm3_accident1.ron");
    scene.duration = 20.0;
    let mut app = listening(scene);
    run_to_end(&mut app);
    let failed = &app.world().resource::<Heard<SpikeFailed>>().0;
    let broken: Vec<_> = (failed.iter())
        .filter(|f| f.cause == SpikeFailure::Broken)
        .collect();
    assert_eq!(broken.len(), 1, "{failed:?}");
    assert_eq!(broken[0].point, 1);
    assert!((broken[0].time - 15.0).abs() < 1.5e-3, "{:?}", broken[0]);

    // Spikes 19 % too weak give way under their load.
    let mut app = listening(load("scenes/finite_spikes_n3_a1_weak.ron"));
    run_to_end(&mut app);
    let session = single_session(&mut app);
    let steps = session.tracks[0].overload_steps;
    let failed = &app.world().resource::<Heard<SpikeFailed>>().0;
    assert!(
        steps > 0 && !failed.is_empty(),
        "overloaded in {steps} steps"
    );
    assert!(failed.iter().all(|f| f.cause == SpikeFailure::Overloaded));
    // An onset is announced once: fewer messages than overloaded steps.
    assert!((failed.len() as u64) < steps, "{} messages", failed.len());
}
