//! The Bevy plugin: scenes simulated as entities (docs/src/plugin.md).
//!
//! Spawn an entity with a [`Simulation`] (a scene file, or a scene built in
//! code with [`crate::scene::builder`]); the plugin gives it a child entity
//! per worm ([`Worm`], [`WormMotion`], [`TheoryMotion`], `Name`) and a
//! grandchild per mass point ([`Point`], `Transform`, [`PointPosition`],
//! [`PointVelocity`], [`AlongGround`], [`PointMode`], [`TheoryPoint`],
//! `Name`), written back after every step that changes them (see
//! [`entities`] for their frames). Several simulations may run at once,
//! each its own rapier world; despawning the entity ends its run and
//! removes its worms. Each step runs in the plugin's schedule
//! (`FixedUpdate` unless [`VermisPlugin::in_schedule`] says otherwise) as
//! five ordered, public sets:
//!
//! 1. [`VermisSystems::Control`]: every worm's controllers read the last
//!    step's state and set the drive for this one, the scene's (HILLY's
//!    gear shift and brake, a gear schedule, λ-tracking) and those added
//!    with [`Session::add_controller`], all behind one interface
//!    ([`crate::control::Controller`]). Your systems go here too: what they
//!    put in a point's [`PointForce`] acts in this step.
//! 2. [`VermisSystems::Drive`]: motor targets for t + dt, loads, ground
//!    laws, the points' [`PointForce`]s.
//! 3. [`VermisSystems::Step`]: one rapier step with the ground hooks.
//! 4. [`VermisSystems::Measure`]: read-back, blow-up check, the theory
//!    advanced to the same t, the recorder; the messages ([`RunFinished`],
//!    [`BlowUp`], [`GearShifted`], [`BrakeChanged`], [`SpikeFailed`]).
//! 5. [`VermisSystems::Writeback`]: the components above.
//!
//! Simulations do not interact, so Drive, Step and Measure run them in
//! parallel on Bevy's compute task pool; each one's trajectory is the plain
//! [`Session`]'s, bit for bit, at any thread count.
//!
//! **Time.** Every run of the schedule advances every simulation by one step
//! of its scene's dt. The plugin never writes `Time<Fixed>`: set it to your
//! scenes' dt for real time (the headless runner and the desktop app do);
//! a simulation whose dt differs from it is warned about when it spawns.
//!
//! **Your own rapier bodies** go into a simulation's world
//! (`Simulation::session_mut().world`): a payload jointed to a worm's tail,
//! an obstacle on the ground. The ground admits every collision group;
//! Vermis's hook turns only spike–ground contacts into ratchets. Your own
//! rapier hooks run after it ([`VermisPlugin::with_hooks`]).

#[cfg(feature = "debug-draw")]
pub mod debug;
pub mod diagnostics;
pub mod entities;
pub mod headless;
pub mod messages;
#[cfg(feature = "assets")]
pub mod scenes;

use bevy::app::{
    FixedFirst, FixedLast, FixedMain, FixedPostUpdate, FixedPreUpdate, TaskPoolOptions,
    TaskPoolThreadAssignmentPolicy,
};
use bevy::ecs::batching::BatchingStrategy;
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;

pub use diagnostics::VermisDiagnosticsPlugin;
pub use entities::{
    AlongGround, Gear, Point, PointForce, PointMode, PointPosition, PointVelocity, TheoryMotion,
    TheoryPoint, Worm, WormMode, WormMotion,
};
pub use messages::{BlowUp, BrakeChanged, GearShifted, RunFinished, SpikeFailed, SpikeFailure};

use std::sync::Arc;

use rapier2d::prelude::PhysicsHooks;

use crate::physics::hooks::UserHooks;
use crate::scene::ValidScene;
use crate::session::Session;

/// A scene being simulated: put it on an entity to run it. The plugin adds
/// its worm and point entities as children.
#[derive(Component)]
#[require(Transform)]
pub struct Simulation {
    session: Session,
    /// The step the components were last written for.
    written: Option<u64>,
    /// Whether the plugin gives it worm and point entities.
    entities: bool,
    /// Whether its end was announced ([`RunFinished`] or [`BlowUp`]): kept
    /// here, not on the entity, so that a simulation that replaces another
    /// on the same entity (a reloaded scene file) announces its own end.
    announced: bool,
}

impl Simulation {
    /// A simulation of a validated scene at t = 0.
    pub fn new(scene: ValidScene) -> Self {
        Self {
            session: Session::new(scene),
            written: None,
            entities: true,
            announced: false,
        }
    }

    /// The same simulation without worm and point entities: a headless run
    /// that reads only the session (`vermis run` does) saves writing a
    /// herd's points back every step. Only [`RunFinished`] and [`BlowUp`]
    /// are sent for it.
    pub fn without_entities(mut self) -> Self {
        self.entities = false;
        self
    }

    /// Whether the plugin gives it worm and point entities.
    pub fn has_entities(&self) -> bool {
        self.entities
    }

    /// The engine underneath: world, theory, recorder.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The engine, mutably: add your own bodies to `session_mut().world`.
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// The engine, taken out (a finished run's report and recorder).
    pub fn into_session(self) -> Session {
        self.session
    }

    /// Whether a step was taken since the components were last written.
    fn stepped_since_writeback(&self) -> bool {
        self.written != Some(self.session.world.steps())
    }

    fn mark_written(&mut self) {
        self.written = Some(self.session.world.steps());
    }
}

/// The ordered phases of one step; see the module docs.
#[deprecated(
    since = "0.2.0",
    note = "renamed `VermisSystems`, as Bevy names its sets"
)]
pub type VermisSet = VermisSystems;

/// The ordered phases of one step; see the module docs.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VermisSystems {
    /// Every worm's controllers (the scene's and those added to its
    /// session) on the last step's state; your systems that read the last
    /// step's components and set [`PointForce`].
    Control,
    /// Motor targets, loads, ground laws and point forces for the coming step.
    Drive,
    /// One rapier step per simulation.
    Step,
    /// Read-back, blow-up check, theory, messages.
    Measure,
    /// Worm and point components from this step's measurement.
    Writeback,
}

/// Simulates every [`Simulation`] entity, one step per run of its schedule.
pub struct VermisPlugin {
    schedule: Interned<dyn ScheduleLabel>,
    hooks: Option<UserHooks>,
}

impl Default for VermisPlugin {
    /// The plugin in `FixedUpdate`.
    fn default() -> Self {
        Self::in_schedule(FixedUpdate)
    }
}

impl VermisPlugin {
    /// The plugin running in `schedule` (e.g. `FixedPostUpdate`, or `Update`
    /// for one step per frame).
    pub fn in_schedule(schedule: impl ScheduleLabel) -> Self {
        Self {
            schedule: schedule.intern(),
            hooks: None,
        }
    }

    /// The plugin with your rapier `hooks` in every simulation's world, run
    /// after Vermis's ground hooks in each step (contact filters and
    /// modifiers for your own bodies; see [`crate::physics::hooks`]).
    pub fn with_hooks(mut self, hooks: impl PhysicsHooks + Send + Sync + 'static) -> Self {
        self.hooks = Some(Arc::new(hooks));
        self
    }
}

/// The hooks [`VermisPlugin::with_hooks`] installs in every simulation.
#[derive(Resource)]
struct PluginHooks(UserHooks);

/// Installs the plugin's user hooks in a new simulation's world.
fn install_hooks(
    add: On<Add, Simulation>,
    hooks: Res<PluginHooks>,
    mut sims: Query<&mut Simulation>,
) {
    if let Ok(mut sim) = sims.get_mut(add.entity) {
        sim.session_mut().world.set_hooks(Arc::clone(&hooks.0));
    }
}

impl Plugin for VermisPlugin {
    fn build(&self, app: &mut App) {
        use VermisSystems::*;
        app.add_message::<RunFinished>()
            .add_message::<BlowUp>()
            .add_message::<GearShifted>()
            .add_message::<BrakeChanged>()
            .add_message::<SpikeFailed>()
            .register_type::<Worm>()
            .register_type::<WormMotion>()
            .register_type::<TheoryMotion>()
            .register_type::<Point>()
            .register_type::<PointPosition>()
            .register_type::<PointVelocity>()
            .register_type::<AlongGround>()
            .register_type::<PointMode>()
            .register_type::<TheoryPoint>()
            .register_type::<PointForce>()
            .insert_resource(entities::PluginSchedule(self.schedule))
            .add_observer(entities::spawn_worms)
            .configure_sets(
                self.schedule,
                (Control, Drive, Step, Measure, Writeback).chain(),
            )
            .add_systems(
                self.schedule,
                (
                    control.in_set(Control),
                    (drive, entities::apply_point_forces).chain().in_set(Drive),
                    step.in_set(Step),
                    (measure, messages::announce, messages::watch_worms)
                        .chain()
                        .in_set(Measure),
                    (
                        (entities::write_points, entities::write_worms),
                        entities::mark_written,
                    )
                        .chain()
                        .in_set(Writeback),
                ),
            );
        if let Some(hooks) = &self.hooks {
            app.insert_resource(PluginHooks(Arc::clone(hooks)))
                .add_observer(install_hooks);
        }
    }
}

/// One simulation per task: with Bevy's default of one batch per thread the
/// batches did not balance (the scope's own thread takes one too) and 1000
/// worms in simulations of 10 ran only 1.2× faster on 2 cores than on one
/// (15.8 against 18.3 ms a step with it; eight batches per thread: 21 ms).
fn batches() -> BatchingStrategy {
    BatchingStrategy::fixed(1)
}

fn control(sims: Query<&mut Simulation>) {
    each_simulation(sims, Session::control);
}

fn drive(sims: Query<&mut Simulation>) {
    each_simulation(sims, Session::drive);
}

fn step(sims: Query<&mut Simulation>) {
    each_simulation(sims, Session::step);
}

fn measure(sims: Query<&mut Simulation>) {
    each_simulation(sims, Session::measure);
}

/// Runs one phase on every simulation: in parallel on the compute pool
/// when there are several, directly when there is one (a task scope per
/// phase and step costs thread wake-ups worth several times a small
/// world's step).
fn each_simulation(mut sims: Query<&mut Simulation>, phase: fn(&mut Session)) {
    if sims.iter().nth(1).is_none() {
        for mut sim in &mut sims {
            phase(sim.session_mut());
        }
    } else {
        sims.par_iter_mut()
            .batching_strategy(batches())
            .for_each(|mut sim| phase(sim.session_mut()));
    }
}

/// Bevy's task pools with every core in the compute pool, which steps the
/// simulations in parallel. Bevy's default gives a quarter of the cores
/// each to I/O and async tasks, at least one each: on 2 cores that leaves
/// the compute pool one thread, and 1000 worms ran no faster on two cores
/// than on one (BENCHMARKS.md). Here those two pools get one thread each
/// (idle in a headless run).
pub fn simulation_task_pools() -> TaskPoolPlugin {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let one = || TaskPoolThreadAssignmentPolicy {
        min_threads: 1,
        max_threads: 1,
        percent: 0.0,
        on_thread_spawn: None,
        on_thread_destroy: None,
    };
    TaskPoolPlugin {
        task_pool_options: TaskPoolOptions {
            min_total_threads: cores + 2,
            max_total_threads: cores + 2,
            io: one(),
            async_compute: one(),
            ..TaskPoolOptions::default()
        },
    }
}

/// Runs the fixed schedules on the single-threaded executor.
///
/// They run once per physics step (1000 times per simulated second at the
/// default dt) and Vermis's systems in them are a chain with nothing to run
/// in parallel. The multi-threaded executor's wake-ups then dominate: ~125 µs
/// per fixed step on 2 cores, 5× the step itself (N = 7). Simulations are
/// still stepped in parallel (on the compute task pool, not the executor).
/// Headless runs call this; an app whose own fixed-step systems profit from
/// the parallel executor should not.
pub fn single_threaded_fixed_schedules(app: &mut App) {
    fn single(app: &mut App, label: impl ScheduleLabel) {
        app.edit_schedule(label, |schedule| {
            schedule.set_executor(SingleThreadedExecutor::new());
        });
    }
    single(app, FixedMain);
    single(app, FixedFirst);
    single(app, FixedPreUpdate);
    single(app, FixedUpdate);
    single(app, FixedPostUpdate);
    single(app, FixedLast);
}
