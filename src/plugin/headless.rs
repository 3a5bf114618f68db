//! Headless Bevy runs: `MinimalPlugins`, the Vermis plugin, the scene's
//! simulations, `Time<Fixed>` at the scene's dt and a fixed number of fixed
//! steps per `App::update`, so a run is deterministic and independent of the
//! wall clock.
//!
//! **Herds.** Worms of one scene never touch each other (their points
//! collide only with the ground), so a scene of many worms runs as groups
//! of [`WORMS_PER_SIMULATION`] worms, each group its own simulation, which
//! the plugin steps in parallel; one rapier world of 1000 worms runs on one
//! core. The groups' reports and trajectories are merged into the scene's,
//! in its order. `physics: (one_world: true)` keeps every worm in one
//! world.

use std::time::{Duration, Instant};

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use rayon::prelude::*;

use super::{Simulation, VermisPlugin, simulation_task_pools, single_threaded_fixed_schedules};
use crate::physics::PhysicsError;
use crate::run::FinishedRun;
use crate::scene::ValidScene;
use crate::session::Session;

/// Fixed steps per app update: small enough for a smooth progress bar,
/// large enough that Bevy's per-update cost is negligible.
const STEPS_PER_UPDATE: u32 = 100;

/// Worms per simulation of a herd: the plugin then balances many small
/// simulations over the cores (groups of 10 ran 1000 worms fastest, against
/// groups of 1 and 100).
pub const WORMS_PER_SIMULATION: usize = crate::scene::limits::WORMS_PER_WORLD;

/// An app with `MinimalPlugins` (every core stepping simulations, see
/// [`simulation_task_pools`]) and [`VermisPlugin`] whose every update runs
/// exactly `steps_per_update` fixed steps of `dt`, with no simulation yet.
pub fn headless_app_with_dt(dt: f64, steps_per_update: u32) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.set(simulation_task_pools()),
        VermisPlugin::default(),
    ))
    .insert_resource(Time::<Fixed>::from_seconds(dt))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(steps_per_update));
    // Virtual time is clamped to 250 ms per update by default, which would
    // silently drop fixed steps from a large batch.
    app.world_mut()
        .resource_mut::<Time<Virtual>>()
        .set_max_delta(Duration::MAX);
    single_threaded_fixed_schedules(&mut app);
    single_threaded_main_schedules(&mut app);
    app.finish();
    app.cleanup();
    app
}

/// A headless app's per-frame schedules hold a few bookkeeping systems; the
/// multi-threaded executor's wake-ups cost more than they do (an update of
/// one simulation: 261 µs with it, 64 µs without). The simulations still
/// step in parallel on the compute pool.
fn single_threaded_main_schedules(app: &mut App) {
    for label in [
        First.intern(),
        PreUpdate.intern(),
        Update.intern(),
        PostUpdate.intern(),
        Last.intern(),
    ] {
        app.edit_schedule(label, |schedule| {
            schedule.set_executor(SingleThreadedExecutor::new());
        });
    }
}

/// [`headless_app_with_dt`] at the scene's dt, with the scene's simulation
/// spawned.
pub fn headless_app(scene: ValidScene, steps_per_update: u32) -> App {
    let mut app = headless_app_with_dt(scene.physics.dt, steps_per_update);
    app.world_mut().spawn(Simulation::new(scene));
    app
}

/// The session of an app's only simulation.
///
/// # Panics
/// If the app has no simulation or several.
pub fn single_session(app: &mut App) -> &Session {
    let world = app.world_mut();
    let mut query = world.query::<&Simulation>();
    query
        .single(world)
        .map(Simulation::session)
        .expect("one simulation")
}

/// Runs `scene` to its end in a headless app (a herd as parallel groups,
/// see the module docs); `progress(done, total)` is called after every
/// update.
pub fn run_headless(
    scene: ValidScene,
    mut progress: impl FnMut(u64, u64),
) -> Result<FinishedRun, PhysicsError> {
    let mut app = headless_app_with_dt(scene.physics.dt, STEPS_PER_UPDATE);
    // Built on every core: a world's setup (its worms' bodies, theories and
    // period scans) is independent of the others', and 1000 worms took
    // 3.6 s to set up one after the other.
    let simulations: Vec<Simulation> = (scene.worlds().into_par_iter())
        .map(|part| Simulation::new(part).without_entities())
        .collect();
    let entities: Vec<Entity> = (simulations.into_iter())
        .map(|simulation| app.world_mut().spawn(simulation).id())
        .collect();
    let started = Instant::now();
    loop {
        app.update();
        let world = app.world();
        let session = |e: Entity| world.get::<Simulation>(e).map(Simulation::session);
        let sessions: Vec<&Session> = entities.iter().filter_map(|e| session(*e)).collect();
        let done = sessions.iter().map(|s| s.world.steps()).min().unwrap_or(0);
        progress(done, sessions.first().map_or(0, |s| s.total_steps()));
        if !sessions.iter().any(|s| s.is_running()) {
            break;
        }
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    let world = app.world_mut();
    let mut sessions = Vec::with_capacity(entities.len());
    for entity in entities {
        let taken = world.entity_mut(entity).take::<Simulation>();
        sessions.extend(taken.map(Simulation::into_session));
    }
    FinishedRun::checked(sessions, wall_seconds)
}
