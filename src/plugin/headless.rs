//! Headless Bevy runs: `MinimalPlugins`, the Vermis plugin, one simulation
//! entity, `Time<Fixed>` at the scene's dt and a fixed number of fixed steps
//! per `App::update`, so a run is deterministic and independent of the wall
//! clock.

use std::time::{Duration, Instant};

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

use super::{Simulation, VermisPlugin, simulation_task_pools, single_threaded_fixed_schedules};
use crate::physics::PhysicsError;
use crate::scene::Scene;
use crate::session::{Session, Status};

/// Fixed steps per app update: small enough for a smooth progress bar,
/// large enough that Bevy's per-update cost is negligible.
const STEPS_PER_UPDATE: u32 = 100;

/// A finished headless run.
pub struct HeadlessRun {
    /// The session at its end.
    pub session: Session,
    /// Wall-clock time of the stepping loop.
    pub wall_seconds: f64,
}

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
pub fn headless_app(scene: Scene, steps_per_update: u32) -> App {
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

/// Runs `scene` to its end in a headless app; `progress(done, total)` is
/// called after every update.
pub fn run_headless(
    scene: Scene,
    mut progress: impl FnMut(u64, u64),
) -> Result<HeadlessRun, PhysicsError> {
    let mut app = headless_app(scene, STEPS_PER_UPDATE);
    let started = Instant::now();
    loop {
        app.update();
        let session = single_session(&mut app);
        progress(session.world.steps(), session.total_steps());
        if !session.is_running() {
            break;
        }
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    let world = app.world_mut();
    let entity = world
        .query_filtered::<Entity, With<Simulation>>()
        .single(world)
        .expect("one simulation");
    let Some(session) = world
        .entity_mut(entity)
        .take::<Simulation>()
        .map(Simulation::into_session)
    else {
        unreachable!("the entity holds the simulation");
    };
    match &session.status {
        Status::Failed(error) => Err(error.clone()),
        _ => Ok(HeadlessRun {
            session,
            wall_seconds,
        }),
    }
}
