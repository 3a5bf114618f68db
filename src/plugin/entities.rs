//! Worms and mass points as entities: spawned when a [`Simulation`] is
//! added, written back after every step that changed them, and the one
//! way in for forces of your own ([`PointForce`]).
//!
//! **Frames.** [`PointPosition`], [`PointVelocity`] and `Transform` are in
//! the plane, where the point is drawn: x right, y up, on every terrain (a
//! slope's worm climbs in them). Along-ground quantities (arc length,
//! height over the ground, speed along its tangent, the ground's force)
//! are in [`AlongGround`], which is what the theory speaks of ([`TheoryPoint`],
//! [`WormMotion`]). `Transform` is relative to the simulation entity, in
//! f32; the others are f64, as the world has them.
//!
//! **Change detection.** A component is written only when its value
//! changes, and nothing is written once the run has ended, so
//! `Changed<T>` means what it says.

use std::sync::Arc;

use bevy::app::{FixedFirst, FixedLast, FixedMain, FixedPostUpdate, FixedPreUpdate};
use bevy::ecs::intern::Interned;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::math::DVec2;
use bevy::prelude::*;
use rapier2d::prelude::Vector;

use super::Simulation;
use crate::gait::Gait;
use crate::picture::Foot;
use crate::session::{Session, Status};

/// The schedule the plugin runs in, for the time-step check at spawn.
#[derive(Resource)]
pub(crate) struct PluginSchedule(pub Interned<dyn ScheduleLabel>);

/// A worm of a simulation; child of the simulation entity.
#[derive(Component, Clone, Debug, Reflect)]
#[reflect(Component, Debug, from_reflect = false)]
#[require(Transform, WormMotion, TheoryMotion)]
pub struct Worm {
    simulation: Entity,
    index: usize,
    name: String,
    rest_length: f64,
    #[reflect(ignore)]
    gait: Arc<Gait>,
    gear: Option<Gear>,
}

/// Only the plugin makes a worm, so that its simulation and index always
/// name a worm that simulation has.
impl Worm {
    /// The simulation entity.
    pub fn simulation(&self) -> Entity {
        self.simulation
    }

    /// Index in the scene's `worms`.
    pub fn index(&self) -> usize {
        self.index
    }

    /// The scene's name for it.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Rest length l0 of a link.
    pub fn rest_length(&self) -> f64 {
        self.rest_length
    }

    /// The link program the worm follows now: its gait, or a controller's
    /// current cycle (l0 held for prescribed forces).
    pub fn gait(&self) -> &Arc<Gait> {
        &self.gait
    }

    /// A controller's current gear (`None` without a controller, or before
    /// its first cycle).
    pub fn gear(&self) -> Option<Gear> {
        self.gear
    }
}

/// The gear of a controller's current cycle (HILLY, a gear schedule).
#[derive(Clone, Copy, Debug, PartialEq, Reflect)]
pub struct Gear {
    /// Resting points a.
    pub resting: usize,
    /// Stroke ε.
    pub amplitude: f64,
    /// Brake B (0 unbraked).
    pub brake: f64,
    /// ε' where HILLY 2's throttle holds the stroke below ε.
    pub throttle: Option<f64>,
}

impl From<&crate::control::Cycle> for Gear {
    fn from(cycle: &crate::control::Cycle) -> Self {
        Self {
            resting: cycle.resting,
            amplitude: cycle.amplitude,
            brake: cycle.brake,
            throttle: cycle.throttle,
        }
    }
}

/// What a worm is doing in the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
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

/// The simulated worm after the last step, along the ground.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct WormMotion {
    /// What the worm is doing.
    pub mode: WormMode,
    /// Points of K at rest (speed below the report's rest threshold).
    pub resting: usize,
    /// Centre of mass x* (arc length).
    pub centre_of_mass: f64,
    /// ẋ* along the ground.
    pub velocity: f64,
    /// The running average (x*(t) − x*(0)) / t. Not report.json's
    /// `mean_speed`, which averages whole gait periods after the first.
    pub average_speed: f64,
}

/// The theory's worm at the same time (the prediction the run is checked
/// against), along the ground.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct TheoryMotion {
    /// Centre of mass x*.
    pub centre_of_mass: f64,
    /// ẋ*.
    pub velocity: f64,
    /// The running average (x*(t) − x*(0)) / t.
    pub average_speed: f64,
}

/// A mass point of a worm (head 0); child of its [`Worm`] entity.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Reflect)]
#[reflect(Component, Debug)]
#[require(
    Transform,
    PointPosition,
    PointVelocity,
    PointMode,
    AlongGround,
    TheoryPoint
)]
pub struct Point {
    simulation: Entity,
    worm: usize,
    index: usize,
}

/// Only the plugin makes a point, so that its indices name a point of its
/// simulation (a copy edited through reflection is refused where it is
/// used, see the plugin's `apply_point_forces`).
impl Point {
    /// The simulation entity.
    pub fn simulation(&self) -> Entity {
        self.simulation
    }

    /// The worm's index in the scene.
    pub fn worm(&self) -> usize {
        self.worm
    }

    /// The point's index, head 0.
    pub fn index(&self) -> usize {
        self.index
    }
}

/// The point's centre in the plane (x right, y up), where it is drawn.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct PointPosition(pub DVec2);

/// The point's velocity in the plane.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct PointVelocity(pub DVec2);

/// The point along the ground: what the theory's x_i, ẋ_i and λ_i are.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct AlongGround {
    /// Arc length s of its foot (x on Flat).
    pub s: f64,
    /// Its centre's height over the ground, along the normal.
    pub height: f64,
    /// Its speed along the ground's forward tangent.
    pub speed: f64,
    /// The ground's force along the ground over the last step, forward
    /// positive: a spike's reaction λ_i, a friction or viscous force.
    pub force: f64,
}

/// How the point meets the ground in the last step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
#[reflect(Component, Debug, Default)]
pub enum PointMode {
    /// Not in the ground law's set K: the ground does not hold it.
    #[default]
    Free,
    /// In K and at rest (speed below the report's rest threshold).
    Resting,
    /// In K and moving.
    Sliding,
}

impl From<Foot> for PointMode {
    fn from(foot: Foot) -> Self {
        match foot {
            Foot::Free => PointMode::Free,
            Foot::Resting => PointMode::Resting,
            Foot::Sliding => PointMode::Sliding,
        }
    }
}

impl From<PointMode> for Foot {
    fn from(mode: PointMode) -> Self {
        match mode {
            PointMode::Free => Foot::Free,
            PointMode::Resting => Foot::Resting,
            PointMode::Sliding => Foot::Sliding,
        }
    }
}

/// The theory's x and ẋ of the same point, along the ground.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub struct TheoryPoint {
    /// The theory's x_i (arc length).
    pub x: f64,
    /// The theory's ẋ_i.
    pub velocity: f64,
}

/// A force of your own on the point, applied in every step's Drive until
/// you change it (insert it on the point entity).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Reflect)]
#[reflect(Component, Debug, Default)]
pub enum PointForce {
    /// No force.
    #[default]
    None,
    /// In the plane: x right, y up.
    Plane(DVec2),
    /// Along the ground's forward tangent under the point (x) and its
    /// outward normal (y), as they are at the step's start.
    AlongGround(DVec2),
}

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
    if !sim.has_entities() {
        return;
    }
    let mut theory = TheoryBuffers::default();
    for (w, spec) in session.scene.worms.iter().enumerate() {
        theory.fill(session, w);
        let worm = Worm {
            simulation,
            index: w,
            name: spec.name.clone(),
            rest_length: spec.rest_length,
            gait: Arc::clone(&session.world.worms[w].gait),
            gear: None,
        };
        let entity = commands
            .spawn((
                Name::new(spec.name.clone()),
                worm_motion(session, w),
                theory_motion(session, w),
                super::messages::WormWatch::new(spec.points),
                worm,
                ChildOf(simulation),
            ))
            .id();
        for index in 0..spec.points {
            let point = Point {
                simulation,
                worm: w,
                index,
            };
            let state = point_state(session, &theory, &point);
            let name = Name::new(format!("{} point {index}", spec.name));
            commands.spawn((point, name, state, ChildOf(entity)));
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
    AlongGround,
    TheoryPoint,
);

/// The theory's x_i and ẋ_i of one worm, computed once for all its points
/// into buffers kept from step to step.
#[derive(Default)]
pub(crate) struct TheoryBuffers {
    positions: Vec<f64>,
    velocities: Vec<f64>,
}

impl TheoryBuffers {
    fn fill(&mut self, session: &Session, w: usize) {
        let theory = &session.theories[w];
        theory.positions_into(&mut self.positions);
        theory.velocities_into(&mut self.velocities);
    }
}

/// A point's components from the session's latest measurement and theory.
fn point_state(session: &Session, theory: &TheoryBuffers, point: &Point) -> PointState {
    let m = &session.latest[point.worm];
    let i = point.index;
    // A point whose body a user removed is drawn nowhere.
    let nowhere = (Vector::NAN, Vector::NAN);
    let (centre, velocity) = session
        .world
        .point_in_plane(point.worm, i)
        .unwrap_or(nowhere);
    let setup = session.tracks[point.worm].setup();
    let mode = PointMode::from(setup.foot(i, m.velocities[i]));
    (
        Transform::from_xyz(centre.x as f32, centre.y as f32, 0.0),
        PointPosition(DVec2::new(centre.x, centre.y)),
        PointVelocity(DVec2::new(velocity.x, velocity.y)),
        mode,
        AlongGround {
            s: m.positions[i],
            height: m.heights[i],
            speed: m.velocities[i],
            force: m.spike_forces[i],
        },
        TheoryPoint {
            x: theory.positions[i],
            velocity: theory.velocities[i],
        },
    )
}

/// Adds every [`PointForce`] to its body for the coming step. A force on
/// a point its simulation does not have (a [`Point`] edited through
/// reflection, or whose simulation is gone) is removed, with a warning.
pub(crate) fn apply_point_forces(
    points: Query<(Entity, &Point, &PointForce)>,
    mut sims: Query<&mut Simulation>,
    mut commands: Commands,
) {
    for (entity, point, force) in &points {
        let (w, i) = (point.worm, point.index);
        let Ok(mut sim) = sims.get_mut(point.simulation) else {
            let gone = format!("its simulation {} is gone", point.simulation);
            refuse_force(&mut commands, entity, gone);
            continue;
        };
        if let Err(e) = sim.session().point_body(w, i) {
            refuse_force(&mut commands, entity, e.to_string());
            continue;
        }
        if !sim.session().is_running() {
            continue;
        }
        let world = &mut sim.session_mut().world;
        // A point whose body a user removed from the world takes no force.
        let applied = match *force {
            PointForce::None => Ok(()),
            PointForce::Plane(f) => world.add_point_force_in_plane(w, i, Vector::new(f.x, f.y)),
            PointForce::AlongGround(f) => world.add_point_force_along_ground(w, i, (f.x, f.y)),
        };
        if let Err(e) = applied {
            refuse_force(&mut commands, entity, e.to_string());
        }
    }
}

/// Removes the force of a point entity that names no point of a
/// simulation, and says why.
fn refuse_force(commands: &mut Commands, entity: Entity, why: String) {
    warn!("the PointForce of {entity} is removed: {why}");
    commands.entity(entity).remove::<PointForce>();
}

type PointComponents<'a> = (
    &'a Point,
    Mut<'a, Transform>,
    Mut<'a, PointPosition>,
    Mut<'a, PointVelocity>,
    Mut<'a, PointMode>,
    Mut<'a, AlongGround>,
    Mut<'a, TheoryPoint>,
);

/// Writes every point's components that changed in the step just taken,
/// worm by worm (the theory's points are computed once per worm).
pub(crate) fn write_points(
    worms: Query<(&Worm, &Children)>,
    mut points: Query<PointComponents>,
    sims: Query<&Simulation>,
    mut theory: Local<TheoryBuffers>,
) {
    for (worm, children) in &worms {
        let Ok(sim) = sims.get(worm.simulation) else {
            continue;
        };
        if !sim.stepped_since_writeback() {
            continue;
        }
        let session = sim.session();
        theory.fill(session, worm.index);
        let mut each = points.iter_many_mut(children);
        while let Some((point, mut t, mut x, mut v, mut mode, mut along, mut th)) =
            each.fetch_next()
        {
            let (t1, x1, v1, mode1, along1, th1) = point_state(session, &theory, point);
            t.set_if_neq(t1);
            x.set_if_neq(x1);
            v.set_if_neq(v1);
            mode.set_if_neq(mode1);
            along.set_if_neq(along1);
            th.set_if_neq(th1);
        }
    }
}

/// Writes every worm's motion, its theory's and its gait and gear, where
/// they changed.
pub(crate) fn write_worms(
    mut worms: Query<(&mut Worm, &mut WormMotion, &mut TheoryMotion)>,
    sims: Query<&Simulation>,
) {
    for (mut worm, mut motion, mut theory) in &mut worms {
        let Ok(sim) = sims.get(worm.simulation) else {
            continue;
        };
        if !sim.stepped_since_writeback() {
            continue;
        }
        let session = sim.session();
        motion.set_if_neq(worm_motion(session, worm.index));
        theory.set_if_neq(theory_motion(session, worm.index));
        let gait = &session.world.worms[worm.index].gait;
        if !Arc::ptr_eq(&worm.gait, gait) {
            worm.gait = Arc::clone(gait);
        }
        let gear = current_gear(session, worm.index);
        if worm.gear != gear {
            worm.gear = gear;
        }
    }
}

/// Marks every simulation's step as written back.
pub(crate) fn mark_written(mut sims: Query<&mut Simulation>) {
    for mut sim in &mut sims {
        if sim.stepped_since_writeback() {
            sim.mark_written();
        }
    }
}

/// The gear of worm `w`'s current cycle.
pub(crate) fn current_gear(session: &Session, w: usize) -> Option<Gear> {
    session.controls[w].cycles()?.cycles.last().map(Gear::from)
}

/// (x*(t) − x*(0)) / t, 0 at t = 0.
fn average_speed(now: f64, start: f64, t: f64) -> f64 {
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
        velocity: crate::buffers::mean(&m.velocities),
        average_speed: average_speed(centre_of_mass, start, session.world.time()),
    }
}

fn theory_motion(session: &Session, w: usize) -> TheoryMotion {
    let theory = &session.theories[w];
    let start = session.tracks[w].first.1;
    let centre_of_mass = theory.centre_of_mass();
    TheoryMotion {
        centre_of_mass,
        velocity: theory.centre_velocity(),
        average_speed: average_speed(centre_of_mass, start, session.world.time()),
    }
}
