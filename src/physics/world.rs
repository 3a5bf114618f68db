//! A rapier world built from a scene, with the solver set-up the accuracy
//! targets need.

use std::sync::Arc;

use rapier2d::prelude::*;

use super::chain::{ChainPoint, ChainSolver, MIN_LINK_COSINE, rest_tolerance};
use super::drive::{Feedback, ImpressedForces, LinkDrive, drive_actuators, input_forces};
use super::ground::GroundHooks;
use super::ground::GroundJoint;
use super::hooks::{ChainedHooks, UserHooks};
use super::measure::{MeasuredWorld, WormMeasurement};
use super::point::PointError;
use super::terrain::Frame;
use super::timing::{StepTimes, timed};
use super::work::StepForces;
use super::worm::{
    LinkMotor, WormBodies, WormLayout, aim_links, build, build_ground, centre_height,
};
use crate::buffers::refill;
use crate::control::{Command, LinkFeedback};
use crate::gait::{Drive, Gait};
use crate::scene::Scene;
use crate::terrain::{NO_SEGMENT, Place};
use crate::theory::dynamic::Work;
use crate::theory::ground::{GroundLaw, Slip, slip_of};
use crate::theory::{LinkProgram, LinkState};
use crate::time::{Scheduled, SpikeFailures};

/// Contact stiffness against the fixed ground: natural frequency (Hz) and
/// damping ratio. Rapier's default (60 Hz, ζ = 10) lets a loaded spike creep
/// back 2–5e-3 l0 per period (−2 % speed at any dt); at 1e4 Hz, ζ = 1 the
/// back-slip drops to ~1e-7 l0.
const GROUND_CONTACT_HZ: f64 = 1e4;
const GROUND_CONTACT_DAMPING: f64 = 1.0;

/// The shortest segment of a curved terrain's collider, relative to the
/// shortest rest length (see [`super::terrain::ground_shape`]).
const COLLIDER_SEGMENT: f64 = 0.1;

/// How far a point on a curved terrain may be off it, relative to the
/// rest length, before it counts as having lost contact (a crest too sharp
/// for the gait throws it off): resting points sit within 1e-6 of it.
const LOST_CONTACT: f64 = 0.02;

/// How far a point may leave its support height or a link its program
/// before the run counts as blown up, relative to the rest length.
const BLOW_UP_TOLERANCE: f64 = 0.5;

/// The farthest a body may travel in one step, in units of the world's
/// length scale (rapier's `length_unit`, the longest rest length): past it
/// a step carries a point over a whole link, and neither the contacts
/// (found at the step's start, no CCD) nor the ground's per-step
/// resistance resolve the motion. Rapier's own answer, a silent clamp of
/// every speed to 400 length units per second, is turned off; a body this
/// fast stops the run as a blow-up instead ([`PhysicsWorld::speed_bound`]).
pub const MAX_TRAVEL_PER_STEP: f64 = 1.0;

/// Why a simulation stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PhysicsError {
    /// The world left the model: a point off the ground, a link off its
    /// program, a point faster than the world resolves, a non-finite value.
    #[error("the simulation blew up at t = {t:.4}: worm `{worm}`: {what}")]
    BlowUp {
        /// Simulated time.
        t: f64,
        /// The worm's name.
        worm: String,
        /// What happened.
        what: String,
    },
    /// A body of your own in the world (not a worm's point) went
    /// non-finite or faster than [`PhysicsWorld::speed_bound`].
    #[error("the simulation blew up at t = {t:.4}: body {body:?}: {what}")]
    BodyBlowUp {
        /// Simulated time.
        t: f64,
        /// The body.
        body: RigidBodyHandle,
        /// What happened.
        what: String,
    },
}

/// Why a brake cannot be set on a worm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BrakeError {
    /// The friction is negative or not a number.
    #[error("a brake's friction F+ must be a finite force ≥ 0, got {0}")]
    Friction(f64),
    /// The worm's ground has no dry friction for the brake to add to.
    #[error(
        "worm `{0}`: a brake is forward sliding friction on spikes or dry-friction ground, and this ground is frictionless or viscous everywhere"
    )]
    NoDryFriction(String),
    /// A dynamic drive's points on a straight terrain of ideal spikes have
    /// no ground joint to carry a brake (only the scene's `Brake` builds one).
    #[error(
        "worm `{0}`: its dynamic drive's spikes have no friction joint for a brake; give the scene `control: Brake(friction: 0.0)` to build them"
    )]
    NoJoint(String),
}

/// One worm in the world: its bodies and what drives them.
pub struct SimWorm {
    /// The scene's name for the worm.
    pub name: String,
    /// Its rapier handles.
    pub bodies: WormBodies,
    /// The link program: prescribed (kinematic drive), mimicked, or l0 held
    /// (prescribed forces).
    pub gait: Arc<Gait>,
    /// Whether the links are meant to follow `gait` (false for prescribed forces).
    pub follows_gait: bool,
    /// Kinematic or actuated links.
    pub drive: Drive,
    /// Which points touch the ground law (K).
    pub contact: Vec<bool>,
    /// Spikes that are off for a while.
    pub failures: SpikeFailures,
    /// The input forces u_j applied in the last step.
    inputs: Vec<f64>,
    /// The λ-tracking law its controller set for the coming step, under an
    /// adaptive input.
    link_feedback: Option<LinkFeedback>,
    /// Rest length l0 of a link.
    pub rest_length: f64,
    /// Γ_i from the scene (the slope's share comes from tilted gravity).
    pub loads: Vec<f64>,
    /// Added to every Γ_i in time (a load Schedule).
    pub load_change: Scheduled,
    /// How high a point's centre sits above the ground along its normal
    /// ([`centre_height`]).
    pub centre_height: f64,
    /// Mass m of every point (a body's own mass is only known to rapier
    /// after its first step).
    pub mass: f64,
    /// Stokes drag k0 of every point.
    pub drag: f64,
    /// A brake's forward sliding friction on every spike
    /// ([`GroundLaw::braked`]; 0 while HILLY 2 does not brake).
    pub brake: f64,
    /// The kinematic drive's motors and the rates they were asked for.
    link_drive: LinkDrive,
    /// The exact chain solve of a kinematic worm ([`super::chain`]): its
    /// links are rigid, so its ground shares the load as the rigid model
    /// allows only if solved as a chain. `None` under dynamic drives.
    chain: Option<ChainSolver>,
    /// A link too steep to the ground for the chain solve, and its cosine
    /// ([`ChainSolver::skewed_link`]): the run stops at the next check.
    skewed_link: Option<(usize, f64)>,
    /// Every point's ground law in the coming step.
    laws: Vec<GroundLaw>,
    /// The terrain's forward tangent under every point in the coming step.
    tangents: Vec<Vector>,
    /// The unit chord of every link, from its rear point to its front one.
    chords: Vec<Vector>,
    /// The terrain segment each point's foot was last found in.
    segments: Vec<usize>,
    /// The terrain place under every point at the step's start.
    feet: Vec<Place>,
    /// The links' arc lengths at the step's start.
    lengths: Vec<f64>,
    /// The program's L_j at the measurement (for the link errors).
    program: Vec<LinkState>,
    /// The step's velocities and forces for its work.
    work: WorkBuffers,
}

/// What a worm's step work is computed from, kept from step to step.
#[derive(Default)]
struct WorkBuffers {
    /// Every point's velocity at the step's start, in the world's frame.
    start_velocities: Vec<Vector>,
    /// Its velocity at the measurement.
    end_velocities: Vec<Vector>,
    /// Its support force over the step.
    supports: Vec<Vector>,
    /// Its load Γ_i over the step.
    loads: Vec<f64>,
}

/// A rapier world with worms on the ground and the Vermis hooks.
pub struct PhysicsWorld {
    /// Rapier's bodies: the ground, the worms' points, and any of yours.
    pub bodies: RigidBodySet,
    /// Rapier's colliders.
    pub colliders: ColliderSet,
    /// Rapier's impulse joints: links, ground joints, drag, and any of yours.
    pub joints: ImpulseJointSet,
    /// Rapier's narrow phase (contact pairs, their impulses).
    pub narrow_phase: NarrowPhase,
    /// Rapier's integration parameters (dt, PGS iterations, softness).
    pub params: IntegrationParameters,
    /// Gravity, tilted by a straight slope, down on a curved terrain.
    pub gravity: Vector,
    /// How the world maps onto the terrain.
    pub frame: Frame,
    /// The fixed body the ground collider and the ground joints hang on.
    pub ground_body: RigidBodyHandle,
    /// The ground collider (tagged [`super::ground::GROUND_TAG`]).
    pub ground: ColliderHandle,
    /// The worms, in scene order.
    pub worms: Vec<SimWorm>,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    hooks: GroundHooks,
    /// A user's hooks, run after Vermis's ([`Self::set_hooks`]).
    user_hooks: Option<UserHooks>,
    /// The steps' times since last taken, if asked for ([`Self::time_steps`]).
    times: Option<StepTimes>,
    dt: f64,
    speed_bound: f64,
    steps: u64,
}

impl PhysicsWorld {
    /// Builds the world of a validated scene at t = 0.
    pub fn from_scene(scene: &Scene) -> Self {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut joints = ImpulseJointSet::new();
        let beta = scene.terrain.shape.straight_inclination();
        let frame = match beta {
            Some(beta) => Frame::Line(beta),
            None => Frame::Curve(scene.terrain.profile()),
        };
        let shortest = scene
            .worms
            .iter()
            .map(|w| w.rest_length)
            .fold(f64::INFINITY, f64::min);
        let min_segment = COLLIDER_SEGMENT * shortest;
        let (ground_body, ground) = build_ground(&frame, min_segment, &mut bodies, &mut colliders);
        let ground_map = Arc::new(scene.terrain.ground_map());
        let worms = scene
            .worms
            .iter()
            .map(|spec| {
                let gait = Arc::new(spec.gait());
                let positions = spec.initial_positions(&gait);
                let contact = spec.spike_mask();
                let model = spec.model(&scene.physics, &scene.terrain);
                let drive = spec.drive(&gait, &model);
                let links = match &drive {
                    Drive::Kinematic => LinkMotor::Velocity,
                    Drive::Actuated(a) if !a.is_visco_elastic() && !a.input.is_closed_loop() => {
                        LinkMotor::Free
                    }
                    Drive::Actuated(a) => LinkMotor::Spring {
                        stiffness: a.stiffness.at(0.0),
                        damping: a.damping.at(0.0),
                        rest_length: a.rest_length,
                    },
                };
                let kinematic = drive.is_kinematic();
                let layout = WormLayout {
                    mass: spec.mass,
                    rest_length: spec.rest_length,
                    // A kinematic worm's drag is part of its chain solve.
                    drag: if kinematic { 0.0 } else { spec.drag },
                    positions: &positions,
                    contact: &contact,
                    ground: &ground_map,
                    links,
                    frame: &frame,
                    braked: spec.brake_friction() > 0.0,
                };
                let worm_bodies = build(
                    &layout,
                    ground_body,
                    &mut bodies,
                    &mut colliders,
                    &mut joints,
                );
                SimWorm {
                    name: spec.name.clone(),
                    bodies: worm_bodies,
                    gait,
                    follows_gait: spec.gait.is_some(),
                    drive,
                    inputs: Vec::new(),
                    link_feedback: None,
                    failures: spec.failures(),
                    contact,
                    rest_length: spec.rest_length,
                    loads: spec.loads(),
                    load_change: spec.load_change(),
                    centre_height: centre_height(&frame, spec.rest_length),
                    mass: spec.mass,
                    drag: spec.drag,
                    brake: spec.brake_friction(),
                    link_drive: LinkDrive::default(),
                    chain: kinematic.then(ChainSolver::default),
                    skewed_link: None,
                    laws: Vec::new(),
                    tangents: Vec::new(),
                    chords: Vec::new(),
                    segments: Vec::new(),
                    feet: Vec::new(),
                    lengths: Vec::new(),
                    program: Vec::new(),
                    work: WorkBuffers::default(),
                }
            })
            .collect::<Vec<_>>();
        let g = scene.physics.gravity;
        let length_unit = worms.iter().map(|w| w.rest_length).fold(0.0, f64::max);
        let params = IntegrationParameters {
            dt: scene.physics.dt,
            num_solver_iterations: 1,
            num_internal_pgs_iterations: scene.pgs_iterations(),
            static_contact_softness: SpringCoefficients::new(
                GROUND_CONTACT_HZ,
                GROUND_CONTACT_DAMPING,
            ),
            length_unit,
            // Speeds are bounded by the blow-up check, not clamped.
            normalized_max_linear_velocity: Real::MAX,
            // No CCD: points move a fraction of a rest length per step and
            // rest on a half-space, which cannot be tunnelled through, but
            // their spike balls are small enough that rapier counted a
            // 200-cell worm's points as fast and swept them (4 % of its step).
            max_ccd_substeps: 0,
            ..IntegrationParameters::default()
        };
        Self {
            bodies,
            colliders,
            joints,
            narrow_phase: NarrowPhase::new(),
            params,
            gravity: frame.gravity(g, beta.unwrap_or(0.0)),
            ground_body,
            ground,
            worms,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            hooks: GroundHooks::on(ground_map, frame.clone()),
            user_hooks: None,
            times: None,
            frame,
            dt: scene.physics.dt,
            speed_bound: MAX_TRAVEL_PER_STEP * length_unit / scene.physics.dt,
            steps: 0,
        }
    }

    /// The fastest any body may move: [`MAX_TRAVEL_PER_STEP`] length units
    /// (the longest rest length) per step. A faster body, or a non-finite
    /// one, stops the run ([`Self::check_bodies`]).
    pub fn speed_bound(&self) -> f64 {
        self.speed_bound
    }

    /// The fixed step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time, steps · dt (no accumulated rounding).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// Drive: motor targets for t + dt or input forces, friction bounds,
    /// loads and drag (steps 1–2 of a fixed step).
    pub fn apply_drives(&mut self) {
        let t_next = (self.steps + 1) as f64 * self.dt;
        let middle = t_next - 0.5 * self.dt;
        self.hooks.time = middle;
        for worm in &mut self.worms {
            worm.track_feet(&self.frame, &self.bodies);
            worm.actuate(t_next, self.dt, &mut self.joints);
            refill(
                &mut worm.tangents,
                worm.feet.iter().map(|p| Vector::from(p.tangent)),
            );
            ImpressedForces {
                loads: &worm.loads,
                load_change: worm.load_change.mean_over(t_next - self.dt, t_next),
                inputs: &worm.inputs,
                tangents: &worm.tangents,
            }
            .apply(&worm.bodies, &mut self.bodies);
            if !worm.failures.0.is_empty() {
                worm.switch_spikes(middle, &mut self.colliders);
            }
            worm.laws.clear();
            for (i, ground) in worm.bodies.friction.iter_mut().enumerate() {
                let touches = worm.contact[i] && !worm.failures.is_broken(i, middle);
                let law = (self.hooks.ground)
                    .law_of(touches, worm.feet[i].s, middle)
                    .braked(worm.brake);
                worm.laws.push(law);
                if let Some(ground) = ground {
                    if self.frame.is_curved() {
                        // On a curve the centre is held on the profile itself.
                        let foot = Vector::new(worm.feet[i].x, worm.feet[i].y);
                        ground.set_place(worm.tangents[i], foot);
                    }
                    match worm.chain {
                        // The chain solve sets the constraint just before the step.
                        Some(_) => ground.law = law,
                        None => ground.prepare(law, &mut self.bodies, &mut self.joints),
                    }
                }
            }
        }
    }

    /// The rapier body of point `i` (head 0) of worm `w`, or the index out
    /// of range.
    pub fn point_body(&self, w: usize, i: usize) -> Result<RigidBodyHandle, PointError> {
        self.check_worm(w)?;
        let worm = &self.worms[w];
        let points = worm.bodies.points.len();
        (worm.bodies.points.get(i).copied()).ok_or(PointError::NoPoint {
            worm: w,
            point: i,
            points,
        })
    }

    /// Whether the world has worm `w`, or the index out of range.
    pub fn check_worm(&self, w: usize) -> Result<(), PointError> {
        match self.worms.len() {
            worms if w >= worms => Err(PointError::NoWorm { worm: w, worms }),
            _ => Ok(()),
        }
    }

    /// The body of point `i` of worm `w` and its handle, if the index and
    /// the body exist.
    fn point(&self, w: usize, i: usize) -> Result<(RigidBodyHandle, &RigidBody), PointError> {
        let handle = self.point_body(w, i)?;
        let gone = PointError::BodyGone {
            worm: w,
            point: i,
            body: handle,
        };
        Ok((handle, self.bodies.get(handle).ok_or(gone)?))
    }

    /// Adds a force on point `i` of worm `w` for the coming step, on top of
    /// what [`Self::apply_drives`] set (call it after that). `force` is in
    /// the world's frame: the line's on a straight terrain (x along it),
    /// the plane on a curve; see [`Self::add_point_force_in_plane`] and
    /// [`Self::add_point_force_along_ground`].
    pub fn add_point_force(&mut self, w: usize, i: usize, force: Vector) -> Result<(), PointError> {
        let (handle, _) = self.point(w, i)?;
        if let Some(body) = self.bodies.get_mut(handle) {
            body.add_force(force, false);
        }
        Ok(())
    }

    /// [`Self::add_point_force`] of a force given in the plane (x right, y up).
    pub fn add_point_force_in_plane(
        &mut self,
        w: usize,
        i: usize,
        force: Vector,
    ) -> Result<(), PointError> {
        let force = self.frame.from_plane(force);
        self.add_point_force(w, i, force)
    }

    /// [`Self::add_point_force`] of a force `along` the ground's forward
    /// tangent under the point and along its `normal` (pointing away from
    /// the ground), as the drive found them for the coming step (found
    /// here from the point's place if no drive has run yet).
    pub fn add_point_force_along_ground(
        &mut self,
        w: usize,
        i: usize,
        (along, normal): (f64, f64),
    ) -> Result<(), PointError> {
        let (_, body) = self.point(w, i)?;
        let tangent = match self.worms[w].tangents.get(i) {
            Some(&tangent) => tangent,
            None => Vector::from(self.frame.foot(body.translation()).tangent),
        };
        let outward = Vector::new(-tangent.y, tangent.x);
        self.add_point_force(w, i, along * tangent + normal * outward)
    }

    /// Point `i` of worm `w` in the plane: its centre and velocity.
    pub fn point_in_plane(&self, w: usize, i: usize) -> Result<(Vector, Vector), PointError> {
        let (_, body) = self.point(w, i)?;
        Ok((
            self.frame.to_plane(body.translation()),
            self.frame.to_plane(body.linvel()),
        ))
    }

    /// Runs `hooks` in every step after Vermis's ground hooks (see
    /// [`super::hooks`]): a user's contact filters and modifiers for their
    /// own bodies. They replace any hooks set before.
    pub fn set_hooks(&mut self, hooks: UserHooks) {
        self.user_hooks = Some(hooks);
    }

    /// Times the chain solve and rapier's step of every step from now on
    /// (`false`: no longer), for [`Self::take_step_times`].
    pub fn time_steps(&mut self, on: bool) {
        self.times = on.then(StepTimes::default);
    }

    /// The steps' times since the last call, if [`Self::time_steps`] is on.
    pub fn take_step_times(&mut self) -> Option<StepTimes> {
        self.times.as_mut().map(std::mem::take)
    }

    /// Step: one rapier step with the ground hooks, then a user's.
    pub fn step(&mut self) {
        let ground = self.hooks.clone();
        match self.user_hooks.clone() {
            Some(user) => self.step_with(&ChainedHooks {
                ground: &ground,
                user: user.as_ref(),
            }),
            None => self.step_with(&ground),
        }
    }

    /// One rapier step with other hooks (benchmarks compare with `&()`).
    pub fn step_with(&mut self, hooks: &dyn PhysicsHooks) {
        let mut times = self.times.take();
        timed(times.as_mut().map(|t| &mut t.chain_solve), || {
            self.share_loads()
        });
        timed(times.as_mut().map(|t| &mut t.engine), || {
            self.pipeline.step(
                self.gravity,
                &self.params,
                &mut self.islands,
                &mut self.broad_phase,
                &mut self.narrow_phase,
                &mut self.bodies,
                &mut self.colliders,
                &mut self.joints,
                &mut self.multibody_joints,
                &mut self.soft_bodies,
                &mut self.ccd,
                hooks,
                &(),
            );
        });
        self.times = times.map(|t| StepTimes {
            steps: t.steps + 1,
            ..t
        });
        for worm in &mut self.worms {
            for ground in worm.bodies.friction.iter_mut().flatten() {
                ground.finish(&self.bodies, &self.joints, &self.params);
            }
        }
        self.steps += 1;
    }

    /// Before rapier steps: every worm's chords and velocities at the
    /// step's start, its links aimed along its chords on a curve, and a
    /// kinematic worm's chain solved and its forces impressed.
    fn share_loads(&mut self) {
        let curved = self.frame.is_curved();
        for worm in &mut self.worms {
            if !worm.measure_chords(&self.bodies) {
                continue;
            }
            let velocity =
                |h: &RigidBodyHandle| self.bodies.get(*h).map_or(Vector::NAN, |b| b.linvel());
            refill(
                &mut worm.work.start_velocities,
                worm.bodies.points.iter().map(velocity),
            );
            // A chain's drive aims its links as it steers them.
            if curved && worm.chain.is_none() {
                aim_links(&worm.bodies, &worm.chords, &mut self.joints);
            }
            worm.share_load(self.gravity, self.dt, &mut self.bodies, &mut self.joints);
        }
    }

    /// Measure: the state of worm `w` after the last step.
    pub fn measure(&mut self, w: usize) -> WormMeasurement {
        let mut m = WormMeasurement::default();
        self.measure_into(w, &mut m);
        m
    }

    /// [`Self::measure`] into `m`, reusing its buffers (no allocation once
    /// they have their sizes). The link errors against the program are
    /// computed here, once per step, for both the blow-up check and the
    /// report's tracking error.
    pub fn measure_into(&mut self, w: usize, m: &mut WormMeasurement) {
        let t = self.time();
        let worm = &mut self.worms[w];
        let world = MeasuredWorld {
            ground: self.ground,
            dt: self.dt,
            bodies: &self.bodies,
            joints: &self.joints,
            narrow_phase: &self.narrow_phase,
        };
        world.read(&worm.bodies, m);
        worm.feet_into(&self.frame, &self.bodies, &mut m.feet);
        refill(&mut m.positions, m.feet.iter().map(|p| p.s));
        let points = m.feet.iter().zip(&worm.bodies.points);
        let along = |(p, &h): (&Place, &RigidBodyHandle)| {
            let velocity = self.bodies.get(h).map_or(Vector::NAN, |b| b.linvel());
            velocity.dot(Vector::from(p.tangent))
        };
        refill(&mut m.velocities, points.map(along));
        let height = |h: &RigidBodyHandle| {
            let centre = self.bodies.get(*h).map_or(Vector::NAN, |b| b.translation());
            self.frame.height(centre)
        };
        refill(&mut m.heights, worm.bodies.points.iter().map(height));
        m.sliding_back.resize(m.positions.len(), false);
        for (i, ground) in worm.bodies.friction.iter().enumerate() {
            if let Some(ground) = ground {
                m.spike_forces[i] += ground.force(&self.joints, &self.params);
                m.sliding_back[i] = ground.slip == Slip::Backward && ground.law.holds_backward();
            }
        }
        for (mu, u) in m.link_forces.iter_mut().zip(&worm.inputs) {
            *mu += u;
        }
        if let Some(chain) = &worm.chain {
            // The chain solve's forces were impressed; the constraints
            // measured above carry only what was left.
            let solution = &chain.solution;
            for ((force, g), ground) in m
                .spike_forces
                .iter_mut()
                .zip(&solution.ground)
                .zip(&worm.bodies.friction)
            {
                if ground.is_none() {
                    *force += g;
                }
            }
            for (mu, c) in m.link_forces.iter_mut().zip(&solution.links) {
                *mu += c;
            }
        }
        (m.work, m.kinetic) = worm.step_work(
            self.gravity,
            (t, self.dt),
            m,
            (&self.bodies, &self.joints, &self.params),
        );
        if worm.follows_gait {
            worm.gait.links(t, &mut worm.program);
            let lengths = m.positions.windows(2).map(|p| p[0] - p[1]);
            let errors = lengths.zip(&worm.program).map(|(l, p)| l - p.length);
            refill(&mut m.link_errors, errors);
        }
    }

    /// Whether worm `w`'s spikes can take a brake (its command's
    /// `brake_friction`): a kinematic worm's chain solve impresses the
    /// braked law's forces itself, a dynamic one needs friction joints.
    pub fn check_brake(&self, w: usize, friction: f64) -> Result<(), BrakeError> {
        let worm = &self.worms[w];
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(BrakeError::Friction(friction));
        }
        if !self.hooks.ground.laws().any(|l| l.braked(1.0) != l) {
            return Err(BrakeError::NoDryFriction(worm.name.clone()));
        }
        let contact = worm.contact.iter().zip(&worm.bodies.friction);
        let jointed = contact.filter(|(k, _)| **k).all(|(_, g)| g.is_some());
        if worm.chain.is_none() && !jointed {
            return Err(BrakeError::NoJoint(worm.name.clone()));
        }
        Ok(())
    }

    /// Carries out worm `w`'s controllers' command for the coming step.
    pub fn command(&mut self, w: usize, command: &Command) {
        let worm = &mut self.worms[w];
        if let Some(gait) = &command.gait {
            worm.set_gait(gait.clone());
        }
        if let Some(friction) = command.brake_friction {
            worm.brake = friction;
        }
        if command.link_feedback.is_some() {
            worm.link_feedback = command.link_feedback;
        }
    }

    /// Fails if any body, a worm's point or one of yours, went non-finite
    /// or moves faster than [`Self::speed_bound`]:
    /// a force too large for the world (1e300 N moves a body 1e297 l0 a
    /// step) or a state it cannot represent. Checked once per step, before
    /// the worms' own checks ([`Self::check_health`]).
    ///
    /// Rapier contains non-finite state itself: it disables such a body,
    /// rolls it back to its last valid pose and lists it in its quarantine
    /// report, so a NaN shows up there, not in the measured positions.
    pub fn check_bodies(&self) -> Result<(), PhysicsError> {
        let t = self.time();
        let quarantined = self.pipeline.quarantine().bodies();
        let unresolved = |(h, b): (RigidBodyHandle, &RigidBody)| {
            let speed = b.linvel().length();
            if quarantined.contains(&h) {
                Some((h, "went non-finite (rapier quarantined it)".to_string()))
            } else if speed.is_nan() || speed > self.speed_bound {
                Some((
                    h,
                    format!(
                        "moves at {speed:.4e}, faster than the bound {:.4e} (one length unit {:.4e} per step of dt = {}): the step cannot resolve its motion",
                        self.speed_bound, self.params.length_unit, self.dt
                    ),
                ))
            } else {
                None
            }
        };
        let Some((handle, what)) = self.bodies.iter().find_map(unresolved) else {
            return Ok(());
        };
        for worm in &self.worms {
            if let Some(i) = worm.bodies.points.iter().position(|&p| p == handle) {
                return Err(PhysicsError::BlowUp {
                    t,
                    worm: worm.name.clone(),
                    what: format!("point {i} {what}"),
                });
            }
        }
        Err(PhysicsError::BodyBlowUp {
            t,
            body: handle,
            what,
        })
    }

    /// Fails if worm `w` has left the ground, broken a link or gone
    /// non-finite; its bodies' speeds and rapier's quarantine are
    /// [`Self::check_bodies`]'s to check.
    pub fn check_health(&self, w: usize, m: &WormMeasurement) -> Result<(), PhysicsError> {
        let worm = &self.worms[w];
        let fail = |what: String| {
            Err(PhysicsError::BlowUp {
                t: self.time(),
                worm: worm.name.clone(),
                what,
            })
        };
        if let Some((j, cosine)) = worm.skewed_link {
            return fail(format!(
                "link {} stands {:.2}° off the ground under point {j} (cosine {cosine:.4} < {MIN_LINK_COSINE}): the rigid chain cannot pass its force along the ground",
                j + 1,
                cosine.clamp(-1.0, 1.0).acos().to_degrees()
            ));
        }
        let all = m.positions.iter().chain(&m.velocities).chain(&m.heights);
        if all.clone().any(|v| !v.is_finite()) {
            return fail("a position or velocity is not finite".into());
        }
        let limit = BLOW_UP_TOLERANCE * worm.rest_length;
        let contact_limit = match self.frame {
            Frame::Line(_) => limit,
            Frame::Curve(_) => LOST_CONTACT * worm.rest_length,
        };
        let off = |h: &f64| h - worm.centre_height;
        let lost = m
            .heights
            .iter()
            .map(off)
            .enumerate()
            .find(|(_, h)| h.abs() > contact_limit);
        if let Some((i, h)) = lost {
            return fail(format!(
                "point {i} lost contact with the ground (it is {h:.4} off it)"
            ));
        }
        let (first, last) = match &self.frame {
            Frame::Line(_) => (f64::NEG_INFINITY, f64::INFINITY),
            Frame::Curve(profile) => profile.ends(),
        };
        if let Some((i, s)) = m
            .positions
            .iter()
            .enumerate()
            .find(|(_, s)| !(first..=last).contains(*s))
        {
            return fail(format!(
                "point {i} ran off the end of the terrain (s = {s:.4}; the profile runs from {first:.4} to {last:.4})"
            ));
        }
        // Only rigid motors promise to hold the program; a dynamic drive's
        // links may leave it (skidding changes the link dynamics).
        let held = if worm.drive.is_kinematic() {
            m.link_errors.as_slice()
        } else {
            &[]
        };
        if let Some((j, e)) = held.iter().enumerate().find(|(_, e)| e.abs() > limit) {
            return fail(format!(
                "link {} is {e:+.4} off its programmed length",
                j + 1
            ));
        }
        // Visco-elastic actuators (dynamic drive II) follow their forces; at
        // zero length the actuator has collapsed. Prescribed forces between
        // free points (drive I) are exempt: spec 01 V13 lets the points pass
        // each other ("collisions between points must be disabled").
        let actuator = matches!(&worm.drive,
            Drive::Actuated(a) if a.is_visco_elastic() || a.input.is_closed_loop());
        if actuator && let Some((j, l)) = m.lengths().enumerate().find(|(_, l)| *l <= 0.0) {
            return fail(format!("link {} collapsed to length {l:.4} ≤ 0", j + 1));
        }
        Ok(())
    }
}

impl SimWorm {
    /// The gait from now on (a controller changed it at a cycle end): the
    /// kinematic drive's program, or the reference its tracking law follows.
    pub fn set_gait(&mut self, gait: Arc<Gait>) {
        self.link_drive.forget();
        self.gait = gait;
    }

    /// Sets the links' motors for the step to `t_next`: the kinematic
    /// drive's targets from the measured feet, or the actuators' springs,
    /// dampers and feedback and their input forces.
    fn actuate(&mut self, t_next: f64, dt: f64, joints: &mut ImpulseJointSet) {
        match &self.drive {
            // The motors are set with the chain solve, just before the step.
            Drive::Kinematic => {
                arc_lengths_between(&self.feet, &mut self.lengths);
                let program = self.gait.as_ref();
                self.link_drive.plan(program, (t_next, dt), &self.lengths)
            }
            Drive::Actuated(actuators) => {
                let middle = t_next - 0.5 * dt;
                let links = self.bodies.links.len();
                input_forces(actuators, links, middle, &mut self.inputs);
                let feedback = self.link_feedback.map(|law| Feedback {
                    law,
                    reference: self.gait.as_ref(),
                    t_next,
                });
                drive_actuators(&self.bodies, actuators, feedback, middle, dt, joints);
            }
        }
    }

    /// The chain solve of a kinematic worm for the coming step, its forces
    /// impressed on the bodies: the ground forces (the friction joints keep
    /// the slack within their bounds), the drag and the link forces along
    /// the chords between the points. The forces already impressed on the
    /// bodies (loads, a user's forces) and gravity enter the solve along
    /// the terrain. The chords must have been measured for the step
    /// ([`Self::measure_chords`]).
    fn share_load(
        &mut self,
        gravity: Vector,
        dt: f64,
        bodies: &mut RigidBodySet,
        joints: &mut ImpulseJointSet,
    ) {
        let Some(chain) = &mut self.chain else {
            return;
        };
        chain.points.clear();
        let mut offset = 0.0;
        for (i, &handle) in self.bodies.points.iter().enumerate() {
            let Some(body) = bodies.get(handle) else {
                return;
            };
            let tangent = self.tangents[i];
            let cosine = |j: Option<usize>| {
                j.and_then(|j| self.chords.get(j))
                    .map_or(1.0, |e| e.dot(tangent))
            };
            let (link_ahead, link_behind) = (cosine(i.checked_sub(1)), cosine(Some(i)));
            if i > 0 {
                offset -= self.link_drive.rates[i - 1];
            }
            let slip = self.bodies.friction[i]
                .as_ref()
                .map_or(Slip::Resting, |g| g.slip);
            chain.points.push(ChainPoint {
                mass: self.mass,
                velocity: body.linvel().dot(tangent),
                force: (body.user_force() + gravity * self.mass).dot(tangent),
                offset,
                link_ahead,
                link_behind,
                drag: self.drag,
                law: self.laws[i].step_law(slip),
            });
        }
        self.skewed_link = chain.skewed_link();
        if self.skewed_link.is_some() {
            return;
        }
        chain.solve(dt, self.rest_length);
        let (points, solution) = (&chain.points, &chain.solution);
        let frame = (self.tangents.as_slice(), self.chords.as_slice());
        self.link_drive
            .steer(&self.bodies, &solution.velocities, frame, joints);
        let tolerance = rest_tolerance(dt, self.rest_length);
        let at_rest = self.link_drive.rest_at_end(&solution.resting, tolerance);
        for (i, &handle) in self.bodies.points.iter().enumerate() {
            let tangent = self.tangents[i];
            let (g, v) = (solution.ground[i], solution.velocities[i]);
            let mut force = -self.drag * v;
            match &mut self.bodies.friction[i] {
                Some(ground) => {
                    let motion = if at_rest[i] {
                        Slip::Resting
                    } else {
                        slip_of(v)
                    };
                    ground.hold(&points[i].law, g, motion, bodies, joints);
                }
                None => force += g,
            }
            if let Some(body) = bodies.get_mut(handle) {
                body.add_force(force * tangent, false);
            }
        }
        impress_links(&self.bodies.points, &self.chords, &solution.links, bodies);
    }

    /// The work every force did over the step that ended at `t`, from the
    /// measured link and ground forces `m`, and the kinetic energy before
    /// and after it ([`super::work`]); nothing before the first step.
    fn step_work(
        &mut self,
        gravity: Vector,
        (t, dt): (f64, f64),
        m: &WormMeasurement,
        (bodies, joints, params): (&RigidBodySet, &ImpulseJointSet, &IntegrationParameters),
    ) -> (Work, (f64, f64)) {
        let b = &mut self.work;
        if b.start_velocities.len() != self.bodies.points.len() {
            return Default::default();
        }
        let velocity = |h: &RigidBodyHandle| bodies.get(*h).map_or(Vector::NAN, |b| b.linvel());
        refill(
            &mut b.end_velocities,
            self.bodies.points.iter().map(velocity),
        );
        let support = |g: &Option<GroundJoint>| {
            g.as_ref()
                .map_or(Vector::ZERO, |g| g.support_force(joints, params))
        };
        refill(&mut b.supports, self.bodies.friction.iter().map(support));
        let change = self.load_change.mean_over(t - dt, t);
        refill(&mut b.loads, self.loads.iter().map(|l| l + change));
        StepForces {
            dt,
            mass: self.mass,
            gravity,
            drag: self.drag,
            velocities: (&b.start_velocities, &b.end_velocities),
            tangents: &self.tangents,
            chords: &self.chords,
            links: &m.link_forces,
            inputs: &self.inputs,
            loads: &b.loads,
            ground: &m.spike_forces,
            supports: &b.supports,
        }
        .work()
    }

    /// The unit chord of every link, rear point to front one, into
    /// `chords`; false if a body is missing.
    fn measure_chords(&mut self, bodies: &RigidBodySet) -> bool {
        self.chords.clear();
        for pair in self.bodies.points.windows(2) {
            match (bodies.get(pair[0]), bodies.get(pair[1])) {
                (Some(front), Some(rear)) => self
                    .chords
                    .push((front.translation() - rear.translation()).normalize_or_zero()),
                _ => return false,
            }
        }
        true
    }

    /// Turns each spike collider off while its spike is broken at `t`, on
    /// otherwise (a broken spike is no spike).
    fn switch_spikes(&self, t: f64, colliders: &mut ColliderSet) {
        for (i, spike) in self.bodies.spikes.iter().enumerate() {
            let on = !self.failures.is_broken(i, t);
            if let Some(collider) = spike.and_then(|h| colliders.get_mut(h))
                && collider.is_enabled() != on
            {
                collider.set_enabled(on);
            }
        }
    }

    /// The terrain place under each point now into `feet`, searched from
    /// where each foot was the step before.
    fn feet_into(&self, frame: &Frame, bodies: &RigidBodySet, feet: &mut Vec<Place>) {
        let segment = |i: usize| self.segments.get(i).copied().unwrap_or(NO_SEGMENT);
        let foot = |(i, &h): (usize, &RigidBodyHandle)| {
            let centre = bodies.get(h).map_or(Vector::NAN, |b| b.translation());
            frame.foot_near(centre, &mut segment(i))
        };
        refill(feet, self.bodies.points.iter().enumerate().map(foot));
    }

    /// [`Self::feet_into`] the worm's own `feet`, remembering each foot's
    /// segment for the next step.
    fn track_feet(&mut self, frame: &Frame, bodies: &RigidBodySet) {
        self.segments.resize(self.bodies.points.len(), NO_SEGMENT);
        let points = self.bodies.points.iter().zip(&mut self.segments);
        let feet = points.map(|(&h, segment)| {
            let centre = bodies.get(h).map_or(Vector::NAN, |b| b.translation());
            frame.foot_near(centre, segment)
        });
        refill(&mut self.feet, feet);
    }
}

/// Impresses each link's `tensions` along its chord: forward on its rear
/// point, backward on its front one (tension positive).
fn impress_links(
    points: &[RigidBodyHandle],
    chords: &[Vector],
    tensions: &[f64],
    bodies: &mut RigidBodySet,
) {
    for ((pair, chord), &tension) in points.windows(2).zip(chords).zip(tensions) {
        let along = *chord * tension;
        if let Some(rear) = bodies.get_mut(pair[1]) {
            rear.add_force(along, false);
        }
        if let Some(front) = bodies.get_mut(pair[0]) {
            front.add_force(-along, false);
        }
    }
}

/// The links' lengths as the theory has them: the arc lengths between the
/// points' feet (x_{j−1} − x_j on a straight terrain), into `lengths`. On
/// a curve the links' motors drive the chord between the centres, and
/// their per-step feedback ((L − l)/dt with this l) makes the arcs follow
/// the gait: the bead-on-a-wire worm of spec 02 §2.1, whose ζ_i are arcs.
fn arc_lengths_between(feet: &[Place], lengths: &mut Vec<f64>) {
    refill(lengths, feet.windows(2).map(|p| p[0].s - p[1].s));
}
