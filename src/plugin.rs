//! The Bevy plugin: a [`Session`] as a resource, advanced in `FixedUpdate`
//! by three public, ordered system sets (DESIGN.md "Data flow of one fixed
//! step"):
//!
//! 1. [`VermisSet::Drive`]: motor targets for t + dt, loads and drag;
//! 2. [`VermisSet::Step`]: one rapier step with the ground hooks;
//! 3. [`VermisSet::Measure`]: read-back, blow-up check, theory advanced to
//!    the same t, recorder.
//!
//! A controller runs `.after(VermisSet::Measure)`: it sees this step's
//! measurement, and what it sets acts in the next fixed step's `Drive` (the
//! sets are chained Drive → Step → Measure within one step, so asking for
//! `.before(VermisSet::Drive)` as well would be a cycle). The plugin renders nothing
//! and runs under `MinimalPlugins`; [`headless`] drives such an app to the
//! end of a scene.

pub mod headless;

use bevy::app::{FixedFirst, FixedLast, FixedMain, FixedPostUpdate, FixedPreUpdate};
use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;

use crate::scene::Scene;
use crate::session::Session;

/// The simulation resource: one scene's world, theory and recorder.
#[derive(Resource)]
pub struct Simulation(pub Session);

/// The ordered phases of one fixed step.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VermisSet {
    Drive,
    Step,
    Measure,
}

/// Simulates a scene in `FixedUpdate` at the scene's dt.
pub struct VermisPlugin {
    scene: Scene,
}

impl VermisPlugin {
    /// The plugin for a validated scene.
    pub fn new(scene: Scene) -> Self {
        Self { scene }
    }
}

impl Plugin for VermisPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(Time::<Fixed>::from_seconds(self.scene.physics.dt))
            .insert_resource(Simulation(Session::new(self.scene.clone())))
            .configure_sets(
                FixedUpdate,
                (VermisSet::Drive, VermisSet::Step, VermisSet::Measure).chain(),
            )
            .add_systems(
                FixedUpdate,
                (
                    drive.in_set(VermisSet::Drive),
                    step.in_set(VermisSet::Step),
                    measure.in_set(VermisSet::Measure),
                ),
            );
    }
}

fn drive(mut sim: ResMut<Simulation>) {
    sim.0.drive();
}

fn step(mut sim: ResMut<Simulation>) {
    sim.0.step();
}

fn measure(mut sim: ResMut<Simulation>) {
    sim.0.measure();
}

/// Runs the fixed schedules on the single-threaded executor.
///
/// They run once per physics step (1000 times per simulated second at the
/// default dt) and Vermis's systems in them are a chain with nothing to run
/// in parallel. The multi-threaded executor's wake-ups then dominate: ~125 µs
/// per fixed step on 2 cores, 5× the step itself (N = 7). Headless runs call
/// this; an app whose own fixed-step systems profit from parallelism should not.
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
