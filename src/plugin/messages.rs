//! What the plugin tells an app instead of being polled: a run reached its
//! duration, or blew up. Each is sent once per simulation, in the step it
//! happened (read them in [`super::VermisSet::Writeback`] or later).

use bevy::prelude::*;

use super::Simulation;
use crate::physics::PhysicsError;
use crate::session::Status;

/// A simulation reached its scene's duration.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct RunFinished {
    /// The simulation entity.
    pub simulation: Entity,
    /// Simulated time at the end.
    pub time: f64,
}

/// A simulation stopped because it blew up; the entity stays, its worms
/// report [`super::WormMode::Failed`].
#[derive(Message, Clone, Debug, PartialEq)]
pub struct BlowUp {
    /// The simulation entity.
    pub simulation: Entity,
    /// What went wrong, where and when.
    pub error: PhysicsError,
}

/// Whether a simulation's end was already announced.
#[derive(Component, Default)]
pub(crate) struct Announced(bool);

/// Sends the message of every simulation that ended in this step.
pub(crate) fn announce(
    mut sims: Query<(Entity, &Simulation, &mut Announced)>,
    mut finished: MessageWriter<RunFinished>,
    mut blow_ups: MessageWriter<BlowUp>,
) {
    for (simulation, sim, mut announced) in &mut sims {
        let session = sim.session();
        if announced.0 || session.is_running() {
            continue;
        }
        announced.0 = true;
        match &session.status {
            Status::Failed(error) => {
                blow_ups.write(BlowUp {
                    simulation,
                    error: error.clone(),
                });
            }
            _ => {
                finished.write(RunFinished {
                    simulation,
                    time: session.world.time(),
                });
            }
        }
    }
}
