//! What the plugin tells an app instead of being polled: a run reached its
//! duration or blew up (once per simulation), a controller shifted gear or
//! changed its brake, a spike broke or gave way (once per change). Each is
//! sent in the step it happened; read them in
//! [`super::VermisSystems::Writeback`] or later.

use bevy::prelude::*;

use super::Simulation;
use super::entities::{Gear, Worm, current_gear};
use crate::physics::PhysicsError;
use crate::session::{Session, Status};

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

/// A controller started a cycle in another gear than the last (its first
/// cycle included).
#[derive(Message, Clone, Debug, PartialEq)]
pub struct GearShifted {
    /// The worm entity.
    pub worm: Entity,
    /// Simulated time of the shift (the cycle's start).
    pub time: f64,
    /// The gear before (`None` for the first cycle).
    pub from: Option<Gear>,
    /// The new gear.
    pub to: Gear,
}

/// A controller's brake B changed at a cycle start (HILLY 2).
#[derive(Message, Clone, Debug, PartialEq)]
pub struct BrakeChanged {
    /// The worm entity.
    pub worm: Entity,
    /// Simulated time of the change.
    pub time: f64,
    /// The new brake (0: released).
    pub brake: f64,
}

/// A spike stopped holding: a scheduled failure began, or a spike of
/// finite strength started sliding back under its load.
#[derive(Message, Clone, Debug, PartialEq)]
pub struct SpikeFailed {
    /// The worm entity.
    pub worm: Entity,
    /// The point (head 0).
    pub point: usize,
    /// Simulated time (the end of the step it happened in).
    pub time: f64,
    /// Why.
    pub cause: SpikeFailure,
}

/// Why a spike stopped holding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpikeFailure {
    /// The scene's `spike_failures` switched it off.
    Broken,
    /// Its load exceeded its strength: it slides back.
    Overloaded,
}

/// What a worm's messages were last sent about.
#[derive(Component, Default)]
pub(crate) struct WormWatch {
    cycles: usize,
    gear: Option<Gear>,
    brake: f64,
    broken: Vec<bool>,
    overloaded: Vec<bool>,
}

impl WormWatch {
    pub(crate) fn new(points: usize) -> Self {
        Self {
            broken: vec![false; points],
            overloaded: vec![false; points],
            ..Self::default()
        }
    }
}

/// Sends every worm's gear, brake and spike messages of this step.
pub(crate) fn watch_worms(
    mut worms: Query<(Entity, &Worm, &mut WormWatch)>,
    sims: Query<&Simulation>,
    mut gears: MessageWriter<GearShifted>,
    mut brakes: MessageWriter<BrakeChanged>,
    mut spikes: MessageWriter<SpikeFailed>,
) {
    for (entity, worm, mut watch) in &mut worms {
        let Ok(sim) = sims.get(worm.simulation()) else {
            continue;
        };
        if !sim.stepped_since_writeback() {
            continue;
        }
        let session = sim.session();
        watch_cycles(
            session,
            (entity, worm.index()),
            &mut watch,
            (&mut gears, &mut brakes),
        );
        watch_spikes(session, (entity, worm.index()), &mut watch, &mut spikes);
    }
}

fn watch_cycles(
    session: &Session,
    (entity, w): (Entity, usize),
    watch: &mut WormWatch,
    (gears, brakes): (
        &mut MessageWriter<GearShifted>,
        &mut MessageWriter<BrakeChanged>,
    ),
) {
    let Some(log) = session.controls[w].cycles() else {
        return;
    };
    let cycles = &log.cycles;
    if cycles.len() == watch.cycles {
        return;
    }
    watch.cycles = cycles.len();
    let (Some(cycle), Some(gear)) = (cycles.last(), current_gear(session, w)) else {
        return;
    };
    let shifted = |g: &Gear| g.resting != gear.resting || g.amplitude != gear.amplitude;
    if watch.gear.as_ref().is_none_or(shifted) {
        gears.write(GearShifted {
            worm: entity,
            time: cycle.t,
            from: watch.gear,
            to: gear,
        });
    }
    if gear.brake != watch.brake {
        brakes.write(BrakeChanged {
            worm: entity,
            time: cycle.t,
            brake: gear.brake,
        });
    }
    (watch.gear, watch.brake) = (Some(gear), gear.brake);
}

fn watch_spikes(
    session: &Session,
    (entity, w): (Entity, usize),
    watch: &mut WormWatch,
    spikes: &mut MessageWriter<SpikeFailed>,
) {
    let t = session.world.time();
    let worm = &session.world.worms[w];
    let sliding_back = &session.latest[w].sliding_back;
    for i in 0..watch.broken.len() {
        let broken = worm.failures.is_broken(i, t);
        let overloaded = sliding_back.get(i).copied().unwrap_or(false);
        let mut send = |cause| {
            spikes.write(SpikeFailed {
                worm: entity,
                point: i,
                time: t,
                cause,
            });
        };
        if broken && !watch.broken[i] {
            send(SpikeFailure::Broken);
        }
        if overloaded && !watch.overloaded[i] {
            send(SpikeFailure::Overloaded);
        }
        (watch.broken[i], watch.overloaded[i]) = (broken, overloaded);
    }
}

/// Sends the message of every simulation that ended in this step.
pub(crate) fn announce(
    mut sims: Query<(Entity, &mut Simulation)>,
    mut finished: MessageWriter<RunFinished>,
    mut blow_ups: MessageWriter<BlowUp>,
) {
    for (simulation, mut sim) in &mut sims {
        if sim.announced || sim.session().is_running() {
            continue;
        }
        sim.announced = true;
        let session = sim.session();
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
