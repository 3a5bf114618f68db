//! Worms and mass points as entities: spawned when a [`Simulation`] is
//! added, written back every step, and the one way in for forces of your
//! own ([`PointForce`]).
//!
//! Coordinates are the simulation's: x along the ground (forward, f64, as
//! the world has it), y normal to it. `Transform` carries the same in f32,
//! relative to the simulation entity, for drawing and for systems that work
//! in Bevy's types.

use std::sync::Arc;

use bevy::app::{FixedFirst, FixedLast, FixedMain, FixedPostUpdate, FixedPreUpdate};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::math::DVec2;
use bevy::prelude::*;
use rapier2d::prelude::Vector;

use super::Simulation;
use crate::gait::Gait;
use crate::session::{Session, Status};

/// The schedule the plugin runs in, for the time-step check at spawn.
#[derive(Resource)]
pub(crate) struct PluginSchedule(pub Interned<dyn ScheduleLabel>);

/// A worm of a simulation; child of the simulation entity.
#[derive(Component, Clone, Debug)]
#[require(Transform, WormMotion, TheoryMotion)]
pub struct Worm {
    /// The simulation entity.
    pub simulation: Entity,
    /// Index in the scene's `worms`.
    pub index: usize,
    /// The scene's name for it.
    pub name: String,
    /// Rest length l0 of a link.
    pub rest_length: f64,
    /// The link program the worm follows (its gait; l0 held for prescribed forces).
    pub gait: Arc<Gait>,
}

/// What a worm is doing in the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WormMode {
    /// Not stepped yet.
    #[default]
    Starting,
    /// At least one point of the ground law's set K at rest: the worm holds
    /// on (the kinematic mode of the theory on spikes).
    Holding,
    /// No point at rest: the whole worm slides.
    Skidding,
    /// The scene's duration is reached.
    Finished,
    /// The simulation blew up ([`super::BlowUp`] says why).
    Failed,
}

/// The simulated worm after the last step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct WormMotion {
    /// What the worm is doing.
    pub mode: WormMode,
    /// Points of K at rest (speed below the report's rest threshold).
    pub resting: usize,
    /// Centre of mass x*.
    pub centre_of_mass: f64,
    /// ẋ*.
    pub velocity: f64,
    /// (x*(t) − x*(0)) / t.
    pub mean_speed: f64,
}

/// The theory's worm at the same time (the prediction the run is checked
/// against).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct TheoryMotion {
    /// Centre of mass x*.
    pub centre_of_mass: f64,
    /// ẋ*.
    pub velocity: f64,
    /// (x*(t) − x*(0)) / t.
    pub mean_speed: f64,
}

/// A mass point of a worm (head 0); child of its [`Worm`] entity.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
#[require(
    Transform,
    PointPosition,
    PointVelocity,
    PointMode,
    GroundForce,
    TheoryPoint
)]
pub struct Point {
    /// The simulation entity.
    pub simulation: Entity,
    /// The worm's index in the scene.
    pub worm: usize,
    /// The point's index, head 0.
    pub index: usize,
}

/// The point's position: x along the ground (the arc length s on a curved
/// terrain), y its centre's height along the ground's normal. Its
/// `Transform` is in the line's frame on a straight terrain and in the
/// plane on a curved one.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct PointPosition(pub DVec2);

/// The point's velocity.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct PointVelocity(pub DVec2);

/// How the point meets the ground in the last step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PointMode {
    /// Not in the ground law's set K: the ground does not hold it.
    #[default]
    Free,
    /// In K and at rest (speed below the report's rest threshold).
    Resting,
    /// In K and moving.
    Sliding,
}

/// The ground's force along the ground on the point over the last step,
/// forward positive: a spike's reaction λ_i, a friction or viscous force.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundForce(pub f64);

/// The theory's x and ẋ of the same point.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct TheoryPoint {
    /// The theory's x_i.
    pub x: f64,
    /// The theory's ẋ_i.
    pub velocity: f64,
}

/// A force of your own on the point, applied in every step's Drive until
/// you change it (insert it on the point entity).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct PointForce(pub DVec2);

/// Spawns the worm and point entities of a new simulation.
pub(crate) fn spawn_worms(
    add: On<Add, Simulation>,
    sims: Query<&Simulation>,
    schedule: Res<PluginSchedule>,
    fixed: Option<Res<Time<Fixed>>>,
    mut commands: Commands,
) {
    let simulation = add.entity;
    let Ok(sim) = sims.get(simulation) else {
        return;
    };
    let session = sim.session();
    warn_on_timestep_mismatch(session, &schedule, fixed.as_deref());
    for (w, spec) in session.scene.worms.iter().enumerate() {
        let theory = TheoryPoints::of(session, w);
        let worm = commands
            .spawn((
                Worm {
                    simulation,
                    index: w,
                    name: spec.name.clone(),
                    rest_length: spec.rest_length,
                    gait: Arc::clone(&session.world.worms[w].gait),
                },
                worm_motion(session, w),
                theory_motion(session, w),
                ChildOf(simulation),
            ))
            .id();
        for index in 0..spec.points {
            let point = Point {
                simulation,
                worm: w,
                index,
            };
            let mut entity = commands.spawn((point, ChildOf(worm)));
            entity.insert(point_state(session, &theory, &point));
        }
    }
}

/// One step per schedule run is real time only if the schedule runs at the
/// scene's dt.
fn warn_on_timestep_mismatch(
    session: &Session,
    schedule: &PluginSchedule,
    fixed: Option<&Time<Fixed>>,
) {
    let fixed_schedules = [
        FixedMain.intern(),
        FixedFirst.intern(),
        FixedPreUpdate.intern(),
        FixedUpdate.intern(),
        FixedPostUpdate.intern(),
        FixedLast.intern(),
    ];
    let dt = session.world.dt();
    if let Some(fixed) = fixed
        && fixed_schedules.contains(&schedule.0)
        // `Time::<Fixed>::from_seconds(dt)` rounds dt to nanoseconds this way.
        && fixed.timestep() != std::time::Duration::from_secs_f64(dt)
    {
        warn!(
            "scene `{}` steps dt = {dt} s once per fixed step of {} s: it runs at {:.3}× real time",
            session.scene.name,
            fixed.timestep().as_secs_f64(),
            dt / fixed.timestep().as_secs_f64()
        );
    }
}

type PointState = (
    Transform,
    PointPosition,
    PointVelocity,
    PointMode,
    GroundForce,
    TheoryPoint,
);

/// The theory's x_i and ẋ_i of one worm, computed once for all its points.
struct TheoryPoints {
    positions: Vec<f64>,
    velocities: Vec<f64>,
}

impl TheoryPoints {
    fn of(session: &Session, w: usize) -> Self {
        let theory = &session.theories[w];
        Self {
            positions: theory.positions(),
            velocities: theory.velocities(),
        }
    }
}

/// A point's components from the session's latest measurement and theory.
fn point_state(session: &Session, theory: &TheoryPoints, point: &Point) -> PointState {
    let m = &session.latest[point.worm];
    let i = point.index;
    let position = DVec2::new(m.positions[i], m.heights[i]);
    // The Transform is where the point is drawn: in the line's frame on a
    // straight terrain, in the plane on a curved one (its foot plus its
    // height along the normal).
    let placed = match m.feet.get(i) {
        Some(foot) if session.world.frame.is_curved() => {
            let [nx, ny] = foot.normal();
            DVec2::new(foot.x + position.y * nx, foot.y + position.y * ny)
        }
        _ => position,
    };
    let setup = session.tracks[point.worm].setup();
    let mode = match (setup.spiked[i], setup.rests(i, m.velocities[i])) {
        (false, _) => PointMode::Free,
        (true, true) => PointMode::Resting,
        (true, false) => PointMode::Sliding,
    };
    (
        Transform::from_xyz(placed.x as f32, placed.y as f32, 0.0),
        PointPosition(position),
        PointVelocity(DVec2::new(m.velocities[i], 0.0)),
        mode,
        GroundForce(m.spike_forces[i]),
        TheoryPoint {
            x: theory.positions[i],
            velocity: theory.velocities[i],
        },
    )
}

/// Adds every [`PointForce`] to its body for the coming step.
pub(crate) fn apply_point_forces(
    points: Query<(&Point, &PointForce)>,
    mut sims: Query<&mut Simulation>,
) {
    for (point, force) in &points {
        if let Ok(mut sim) = sims.get_mut(point.simulation)
            && sim.session().is_running()
        {
            let force = Vector::new(force.0.x, force.0.y);
            sim.session_mut()
                .world
                .add_point_force(point.worm, point.index, force);
        }
    }
}

type PointComponents<'a> = (
    &'a Point,
    &'a mut Transform,
    &'a mut PointPosition,
    &'a mut PointVelocity,
    &'a mut PointMode,
    &'a mut GroundForce,
    &'a mut TheoryPoint,
);

/// Writes every point's components, worm by worm (the theory's points are
/// computed once per worm).
pub(crate) fn write_points(
    worms: Query<(&Worm, &Children)>,
    mut points: Query<PointComponents>,
    sims: Query<&Simulation>,
) {
    for (worm, children) in &worms {
        let Ok(sim) = sims.get(worm.simulation) else {
            continue;
        };
        let session = sim.session();
        let theory = TheoryPoints::of(session, worm.index);
        let mut each = points.iter_many_mut(children);
        while let Some((point, mut t, mut x, mut v, mut mode, mut f, mut th)) = each.fetch_next() {
            (*t, *x, *v, *mode, *f, *th) = point_state(session, &theory, point);
        }
    }
}

/// Writes every worm's motion and its theory's.
pub(crate) fn write_worms(
    mut worms: Query<(&Worm, &mut WormMotion, &mut TheoryMotion)>,
    sims: Query<&Simulation>,
) {
    for (worm, mut motion, mut theory) in &mut worms {
        if let Ok(sim) = sims.get(worm.simulation) {
            *motion = worm_motion(sim.session(), worm.index);
            *theory = theory_motion(sim.session(), worm.index);
        }
    }
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// (x*(t) − x*(0)) / t, 0 at t = 0.
fn mean_speed(now: f64, start: f64, t: f64) -> f64 {
    if t > 0.0 { (now - start) / t } else { 0.0 }
}

fn worm_motion(session: &Session, w: usize) -> WormMotion {
    let m = &session.latest[w];
    let setup = session.tracks[w].setup();
    let resting = (m.velocities.iter().enumerate())
        .filter(|(i, v)| setup.rests(*i, **v))
        .count();
    let mode = match (&session.status, session.world.steps(), resting) {
        (Status::Failed(_), _, _) => WormMode::Failed,
        (Status::Finished, _, _) => WormMode::Finished,
        (_, 0, _) => WormMode::Starting,
        (_, _, 0) => WormMode::Skidding,
        _ => WormMode::Holding,
    };
    let start = session.tracks[w].first.0;
    let centre_of_mass = m.centre_of_mass();
    WormMotion {
        mode,
        resting,
        centre_of_mass,
        velocity: mean(&m.velocities),
        mean_speed: mean_speed(centre_of_mass, start, session.world.time()),
    }
}

fn theory_motion(session: &Session, w: usize) -> TheoryMotion {
    let theory = &session.theories[w];
    let start = session.tracks[w].first.1;
    let centre_of_mass = theory.centre_of_mass();
    TheoryMotion {
        centre_of_mass,
        velocity: mean(&theory.velocities()),
        mean_speed: mean_speed(centre_of_mass, start, session.world.time()),
    }
}
