//! Step cost of Vermis against bare rapier (issue "Benchmarks"), each group a
//! ratio measured in one run. Results and the machine: BENCHMARKS.md.
//!
//! - `overhead`: one N = 7 step of the full session (drive, hooked step,
//!   measurement, theory, recorder) against a bare `PhysicsPipeline::step` of
//!   the same bodies, colliders and joints without hooks or drives.
//! - `ratchet`: the hooked step against the same world with plain friction
//!   contacts instead of the ratchet hook.
//! - `ground_laws`: drive + step of the N = 7 worm with each ground law
//!   (ratchet hook, friction joint for finite spikes / Coulomb, damper
//!   joint for the viscous law) against plain rapier friction contacts.
//! - `real_time_headless_bevy`: the real-time targets through the headless
//!   Bevy app on the shipped N = 7 scene.
//! - `scaling`: 1–1000 worms of 7 points, one worm of 8–512 points (same
//!   gait-step length for all, T = N/7).
//! - `soliton_cells`: the earthworm of Example 2.32 with 8–1000 cells: the
//!   whole session step against its drive + rapier step alone.
//! - `hill_vs_flat_n7`: drive + step of the HILLY worm on the stretched
//!   Example 2.36 hill against the same worm on flat ground.
//! - `plugin_step_n7_dt1e-3`: one simulation's fixed step through the
//!   plugin against the plain session step and the empty app's.
//! - `adaptive`: the inch-worm's step under λ-tracking against the same
//!   worm under its open-loop mimicking input (session, and world alone).

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rapier2d::prelude::ActiveHooks;

use vermis::physics::PhysicsWorld;
use vermis::plugin::headless::headless_app;
use vermis::scene::{Scene, ValidScene};

use vermis::session::Session;

/// A benchmark's scene (changed in code) made to run as long as the scene
/// limits allow, validated: from half the steps one run may take, its
/// duration halved while the limits on steps, gait periods or recorded
/// samples refuse it. Criterion's iterations must stay inside the run
/// ([`assert_running`]), or they would time steps of a finished run.
fn valid(mut scene: Scene) -> ValidScene {
    scene.duration = 0.5 * vermis::scene::limits::MAX_STEPS * scene.physics.dt;
    loop {
        match scene.clone().validated() {
            Ok(valid) => return valid,
            Err(issue) if ["duration", "output.sample_every"].contains(&issue.field.as_str()) => {
                scene.duration *= 0.5
            }
            Err(issue) => panic!("{issue}"),
        }
    }
}

/// A bench that outran its run would have timed steps that do nothing.
fn assert_running(session: &Session) {
    assert!(
        session.is_running(),
        "the run ended inside the bench: lengthen it, or shorten the bench"
    );
}

/// [`assert_running`] for every simulation of a headless app.
fn assert_app_running(app: &mut bevy::app::App) {
    let world = app.world_mut();
    let mut sims = world.query::<&vermis::plugin::Simulation>();
    sims.iter(world)
        .for_each(|sim| assert_running(sim.session()));
}

/// A duration long enough never to finish under criterion, within the run
/// limits (the steps of one run, and its estimated wall time) for `points`
/// points in all.
fn bench_duration(points: usize, dt: f64) -> f64 {
    use vermis::scene::limits::{MAX_RUN_SECONDS, MAX_STEPS, SECONDS_PER_POINT_STEP};
    let affordable = MAX_RUN_SECONDS / (SECONDS_PER_POINT_STEP * points as f64);
    0.5 * MAX_STEPS.min(affordable) * dt
}

/// `worms` constructed worms of `points` points (a = points/2 or 1), kinematic
/// load, period `period`.
fn scene_with_period(worms: usize, points: usize, dt: f64, period: f64) -> Scene {
    let resting = (points / 2).max(1);
    let worm = |w: usize| {
        format!(
            "(name: \"w{w}\", points: {points}, mass: 1.0, rest_length: 1.0, load: 1000.0,
              gait: Constructed(resting: {resting}, amplitude: 0.1, period: {period}))"
        )
    };
    let list: Vec<String> = (0..worms).map(worm).collect();
    let duration = bench_duration(worms * points, dt);
    let text = format!(
        "(name: \"bench\", duration: {duration}, physics: (dt: {dt}), worms: [{}], output: (sample_every: {}))",
        list.join(","),
        duration / 1e3
    );
    Scene::parse(&text, Path::new("bench.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// [`scene_with_period`] with T = 1 (gait steps of T/N).
fn scene(worms: usize, points: usize, dt: f64) -> Scene {
    scene_with_period(worms, points, dt, 1.0)
}

/// A session warmed up past its first steps, so contacts exist.
fn session(worms: usize, points: usize, dt: f64) -> Session {
    warmed_up(scene(worms, points, dt))
}

fn warmed_up(scene: Scene) -> Session {
    let mut session = Session::new(valid(scene));
    for _ in 0..100 {
        session.advance();
    }
    session
}

/// The same world without hooks: spike colliders back to plain contacts with `friction`.
fn without_hooks(mut world: PhysicsWorld, friction: f64) -> PhysicsWorld {
    for (_, collider) in world.colliders.iter_mut() {
        if collider
            .active_hooks()
            .contains(ActiveHooks::MODIFY_SOLVER_CONTACTS)
        {
            collider.set_active_hooks(ActiveHooks::empty());
            collider.set_friction(friction);
        }
    }
    world
}

fn overhead(c: &mut Criterion) {
    let mut group = c.benchmark_group("overhead_n7_dt1e-3");
    let mut full = session(1, 7, 1e-3);
    group.bench_function("vermis_session_step", |b| b.iter(|| full.advance()));
    assert_running(&full);
    let mut bare = without_hooks(session(1, 7, 1e-3).world, 0.0);
    group.bench_function("bare_rapier_step", |b| b.iter(|| bare.step_with(&())));
    group.finish();
}

fn ratchet(c: &mut Criterion) {
    let mut group = c.benchmark_group("ratchet_vs_friction_n7");
    let mut hooked = session(1, 7, 1e-3).world;
    group.bench_function("ratchet_hook", |b| b.iter(|| hooked.step()));
    let mut friction = without_hooks(session(1, 7, 1e-3).world, 1.0);
    group.bench_function("plain_friction", |b| b.iter(|| friction.step_with(&())));
    group.finish();
}

/// The cost of each ground law per step (drive and rapier step, the same for all).
fn ground_laws(c: &mut Criterion) {
    use vermis::scene::GroundLaw;
    let mut group = c.benchmark_group("ground_laws_n7");
    let laws = [
        ("ratchet_hook", GroundLaw::Spikes),
        (
            "finite_spikes_joint",
            GroundLaw::FiniteSpikes { strength: 1e4 },
        ),
        (
            "coulomb_joint",
            GroundLaw::Coulomb {
                static_backward: 1e4,
                static_forward: 1.0,
                backward: 5e3,
                forward: 0.5,
            },
        ),
        (
            "viscous_joint",
            GroundLaw::Viscous {
                backward: 1e3,
                forward: 1.0,
            },
        ),
    ];
    for (name, law) in laws {
        let mut s = scene(1, 7, 1e-3);
        s.terrain.ground = law;
        let mut world = warmed_up(s).world;
        group.bench_function(name, |b| {
            b.iter(|| {
                world.apply_drives();
                world.step()
            })
        });
    }
    let mut plain = without_hooks(session(1, 7, 1e-3).world, 1.0);
    group.bench_function("plain_friction", |b| {
        b.iter(|| {
            plain.apply_drives();
            plain.step_with(&())
        })
    });
    group.finish();
}

/// Real-time targets through the headless Bevy app, on the shipped N = 7 scene
/// (and 100 copies of its worm), 100 fixed steps per measured update.
fn real_time(c: &mut Criterion) {
    let mut group = c.benchmark_group("real_time_headless_bevy");
    let shipped = Scene::load(Path::new("scenes/gait_n7_a4.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    let mut herd = shipped.clone();
    herd.worms = (0..100)
        .map(|i| renamed_copy(&shipped.worms[0], i))
        .collect();
    for (name, base, dt) in [
        ("n7_dt1e-3", &shipped, 1e-3),
        ("n7_dt1_60", &shipped, 1.0 / 60.0),
        ("100x_n7_dt1_60", &herd, 1.0 / 60.0),
    ] {
        let mut scene = base.clone();
        scene.physics.dt = dt;
        // The real-time runs record as the shipped scene does, so the
        // herd's run is the shortest (1e7 recorded values): 20 samples of
        // criterion's keep its updates inside it.
        let mut app = headless_app(valid(scene), STEPS);
        app.update();
        group.throughput(Throughput::Elements(STEPS as u64));
        if base.worms.len() > 1 {
            group.sample_size(20);
        }
        group.bench_function(name, |b| b.iter(|| app.update()));
        assert_app_running(&mut app);
    }
    group.finish();
}

/// The plugin's cost per fixed step of one simulation (the shipped N = 7
/// scene at dt = 1e-3, 100 fixed steps per update as `vermis run` has
/// them) against its parts, side by side: the plain session step, and an
/// update of the same headless app with no simulation (Bevy's empty fixed
/// steps and its per-frame schedules).
fn plugin_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("plugin_step_n7_dt1e-3");
    let shipped = Scene::load(Path::new("scenes/gait_n7_a4.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    group.throughput(Throughput::Elements(STEPS as u64));
    let mut plain = warmed_up(shipped.clone());
    group.bench_function("plain_session", |b| {
        b.iter(|| (0..STEPS).for_each(|_| plain.advance()))
    });
    assert_running(&plain);
    drop(plain);
    let mut empty = vermis::plugin::headless::headless_app_with_dt(1e-3, STEPS);
    empty.update();
    group.bench_function("empty_app", |b| b.iter(|| empty.update()));
    drop(empty);
    let mut app = headless_app(valid(shipped), STEPS);
    app.update();
    group.bench_function("plugin", |b| b.iter(|| app.update()));
    assert_app_running(&mut app);
    group.finish();
}

/// Fixed steps per app update in [`real_time`]; criterion's "elements" are steps.
const STEPS: u32 = 100;

/// The shipped worm under another name (worms need unique names).
fn renamed_copy(worm: &vermis::scene::WormSpec, i: usize) -> vermis::scene::WormSpec {
    vermis::scene::WormSpec {
        name: format!("w{i}"),
        ..worm.clone()
    }
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling_worms_of_7");
    group.sample_size(20);
    for worms in [1, 10, 100, 1000] {
        let mut s = session(worms, 7, 1e-3);
        group.throughput(Throughput::Elements((worms * 7) as u64));
        group.bench_with_input(BenchmarkId::from_parameter(worms), &worms, |b, _| {
            b.iter(|| s.advance())
        });
        assert_running(&s);
    }
    group.finish();
    let mut group = c.benchmark_group("scaling_points_of_one_worm");
    group.sample_size(20);
    // The period grows with N so that every worm has gait steps of 1/7 s, as
    // the N = 7 worm with T = 1: with T = 1 a 512-point worm's gait steps
    // would last 2 ms, two physics steps each, and the theory's sub-steps
    // per physics step (it resolves each gait step) would grow with N too.
    for points in [8, 64, 512] {
        let mut s = warmed_up(scene_with_period(1, points, 1e-3, points as f64 / 7.0));
        group.throughput(Throughput::Elements(points as u64));
        group.bench_with_input(BenchmarkId::from_parameter(points), &points, |b, _| {
            b.iter(|| black_box(&mut s).advance())
        });
        assert_running(&s);
    }
    group.finish();
}

/// Example 2.32's wave on a body of `cells` cells (M = 1, l0 = 1, Γ = 0.6 per length).
fn earthworm(cells: usize) -> Scene {
    let (m, dt) = (1.0 / cells as f64, 1e-3);
    let duration = bench_duration(cells, dt);
    let text = format!(
        "(name: \"bench\", duration: {duration}, output: (sample_every: {}),
          worms: [(name: \"w\", points: {cells}, mass: {m}, rest_length: {m}, load: {},
                   gait: Soliton(amplitude: -0.25, wave_number: 4.71238898038469,
                                 omega: 3.14159265358979))])",
        duration / 1e3,
        0.6 * m
    );
    Scene::parse(&text, Path::new("bench.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

fn soliton_cells(c: &mut Criterion) {
    let mut group = c.benchmark_group("soliton_cells");
    group.sample_size(20);
    for cells in [8, 50, 200, 1000] {
        let mut s = warmed_up(earthworm(cells));
        group.throughput(Throughput::Elements(cells as u64));
        group.bench_with_input(BenchmarkId::new("session_step", cells), &cells, |b, _| {
            b.iter(|| black_box(&mut s).advance())
        });
        assert_running(&s);
        let mut world = warmed_up(earthworm(cells)).world;
        group.bench_with_input(
            BenchmarkId::new("drive_and_rapier_step", cells),
            &cells,
            |b, _| {
                b.iter(|| {
                    world.apply_drives();
                    world.step();
                })
            },
        );
    }
    group.finish();
}

/// 1–1000 worms of 7 points at dt = 1/60 (the shipped N = 7 worm): one
/// simulation each, stepped one after the other in a plain loop on one
/// thread; the same through the plugin (simulations in parallel on Bevy's
/// compute pool, here 2 threads); the plugin with the worms in simulations
/// of 10; and all worms in one simulation (one world). One iteration is one
/// step of every worm.
fn herd(c: &mut Criterion) {
    let mut group = c.benchmark_group("herd_dt1_60");
    group.sample_size(10);
    let shipped = Scene::load(Path::new("scenes/gait_n7_a4.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    let herd_of = |worms: usize| {
        let mut scene = shipped.clone();
        scene.physics.dt = 1.0 / 60.0;
        scene.worms = (0..worms)
            .map(|i| renamed_copy(&shipped.worms[0], i))
            .collect();
        scene
    };
    for worms in [1, 10, 100, 1000] {
        group.throughput(Throughput::Elements(worms as u64));
        let mut plain: Vec<Session> = (0..worms).map(|_| warmed_up(herd_of(1))).collect();
        group.bench_with_input(
            BenchmarkId::new("plain_one_thread", worms),
            &worms,
            |b, _| b.iter(|| plain.iter_mut().for_each(Session::advance)),
        );
        plain.iter().for_each(assert_running);
        drop(plain);
        let groups = [(worms, 1), (worms / 10, 10)];
        for (name, (simulations, each)) in ["plugin_parallel", "plugin_groups_of_10"]
            .into_iter()
            .zip(groups)
        {
            if simulations == 0 || (each > 1 && worms < 100) {
                continue;
            }
            let mut app = vermis::plugin::headless::headless_app_with_dt(1.0 / 60.0, 1);
            for _ in 0..simulations {
                app.world_mut()
                    .spawn(vermis::plugin::Simulation::new(valid(herd_of(each))));
            }
            app.update();
            app.update();
            group.bench_with_input(BenchmarkId::new(name, worms), &worms, |b, _| {
                b.iter(|| app.update())
            });
            assert_app_running(&mut app);
        }
        let mut world = warmed_up(herd_of(worms));
        group.bench_with_input(BenchmarkId::new("one_world", worms), &worms, |b, _| {
            b.iter(|| world.advance())
        });
        assert_running(&world);
    }
    group.finish();
}

/// The inch-worm of spec 03 §4.1 on its visco-elastic actuator, driven by
/// `input` (its gait's mimicking input or an adaptive controller).
fn inchworm(input: &str) -> Scene {
    let duration = 0.5 * vermis::scene::limits::MAX_STEPS * 1e-3;
    let text = format!(
        "(name: \"inchworm\", duration: {duration}, output: (sample_every: {}),
          worms: [(name: \"w\", points: 2, mass: 1.0, rest_length: 1.0, load: 1.2336,
            gait: Inchworm(amplitude: 0.25, omega: 3.141592653589793),
            drive: ViscoElastic(stiffness: 9.869604401089358, damping: 6.283185307179586, input: {input}))])",
        duration / 1e3
    );
    Scene::parse(&text, Path::new("bench.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// What the λ-tracking controller adds to a step (issue 12's ≤ 10 %): the
/// inch-worm under its adaptive input against the same worm under the
/// open-loop mimicking input, as the whole session step (the reference
/// runs its own loop every sub-step) and as the rapier world's part alone
/// (drive, step and measurement, the tracking law held at the gain the
/// warm-up left).
fn adaptive(c: &mut Criterion) {
    let mimic = "Mimic";
    let tracking = "Adaptive(adaptor: A5, gamma: 500.0, delta: 0.2, hold: 1.0, tolerance: 0.02, inner: 0.015, gain: 250.0)";
    let mut group = c.benchmark_group("adaptive_inchworm_session");
    for (name, input) in [("mimic", mimic), ("adaptive", tracking)] {
        let mut session = warmed_up(inchworm(input));
        group.bench_function(name, |b| b.iter(|| session.advance()));
        assert_running(&session);
    }
    group.finish();
    let mut group = c.benchmark_group("adaptive_inchworm_world");
    for (name, input) in [("mimic", mimic), ("adaptive", tracking)] {
        let mut world = warmed_up(inchworm(input)).world;
        group.bench_function(name, |b| {
            b.iter(|| {
                world.apply_drives();
                world.step();
                black_box(world.measure(0))
            })
        });
    }
    group.finish();
}

/// The same worm (the book's N = 7, a = 6, T = 8 gait of HILLY, finite
/// spikes λ̂ = 30) on the stretched Example 2.36 hill and on flat ground
/// with the hill's mean load: drive and rapier step (the chain solve
/// included), the world alone.
fn hill_vs_flat(c: &mut Criterion) {
    let mut group = c.benchmark_group("hill_vs_flat_n7");
    let hill = std::fs::read_to_string("scenes/hill_2_36_gentle.ron")
        .unwrap_or_else(|e| panic!("{e}"))
        .replace("ground: Spikes", "ground: FiniteSpikes(strength: 30.0)");
    let flat = hill
        .replace(
            "shape: Function(expr: \"x + 9.5*sin(x/10)\", from: -20.0, to: 120.0)",
            "shape: Flat",
        )
        .replace("rest_length: 1.0,", "rest_length: 1.0, load: 3.0,");
    assert!(flat.contains("Flat") && flat.contains("load: 3.0"));
    for (name, text) in [("hill", hill), ("flat", flat)] {
        let scene = Scene::parse(&text, Path::new("bench.ron"))
            .unwrap_or_else(|e| panic!("{e}"))
            .into_scene();
        let mut world = warmed_up(scene).world;
        group.bench_function(name, |b| {
            b.iter(|| {
                world.apply_drives();
                world.step()
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    plugin_step,
    hill_vs_flat,
    adaptive,
    herd,
    overhead,
    ratchet,
    ground_laws,
    real_time,
    scaling,
    soliton_cells
);
criterion_main!(benches);
