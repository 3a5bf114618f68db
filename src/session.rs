//! One simulation run: the rapier world, the theory beside it and the
//! recorder, advanced together one fixed step at a time (the data flow of one
//! fixed step). The Bevy plugin calls the three phases from its
//! system sets; tests and benchmarks may call [`Session::advance`] directly.
//! Before every step the worms' controllers ([`WormControllers`]) read the
//! last state and set the drive for the step.

use std::sync::Arc;
use std::time::Instant;

use rapier2d::prelude::RigidBodyHandle;

pub use crate::scene::control::WormControl;

use crate::control::{Command, Controller, CycleLog, Feedback};
use crate::gait::Gait;
use crate::physics::measure::WormMeasurement;
use crate::physics::point::PointError;
use crate::physics::timing::{StepTimes, timed};
use crate::physics::{BrakeError, PhysicsError, PhysicsWorld};
use crate::report::feedback::{FeedbackStats, TrackedLoops, steady_window};
use crate::report::recorder::TerrainColumns;
use crate::report::summary::WormContext;
use crate::report::track::TrackSetup;
use crate::report::{Recorder, Report, WormReport, WormTrack};
use crate::scene::{Scene, ValidScene};
use crate::theory::thresholds::{PeriodScan, local_thresholds, scan_period};
use crate::theory::{LinkProgram, WormTheory};

/// Where a session stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Stepping.
    Running,
    /// The duration is reached.
    Finished,
    /// The simulation blew up.
    Failed(PhysicsError),
}

/// A worm or point the session does not have, or a gait that does not fit
/// its worm: a call with such input changes nothing.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SessionError {
    /// A worm or point index past the scene's worms or the worm's points.
    #[error(transparent)]
    Point(#[from] PointError),
    /// A gait with another number of links than the worm.
    #[error("a gait of {links} link(s) for worm {worm}, which has {expected}")]
    GaitLinks {
        /// The worm.
        worm: usize,
        /// The gait's links.
        links: usize,
        /// The worm's links (its points less one).
        expected: usize,
    },
}

/// A scene being simulated and compared with its theory.
pub struct Session {
    /// The validated scene.
    pub scene: Scene,
    /// The rapier world.
    pub world: PhysicsWorld,
    /// The theory of each worm, advanced in lockstep.
    pub theories: Vec<WormTheory>,
    /// Per-step comparison statistics of each worm.
    pub tracks: Vec<WormTrack>,
    /// The trajectory samples.
    pub recorder: Recorder,
    /// σ over one period of each worm (thresholds of the theory).
    pub scans: Vec<PeriodScan>,
    /// On a curved terrain, each worm's thresholds on the local load
    /// Γ(s*) at its centre ([`local_thresholds`]).
    pub local_scans: Vec<Option<PeriodScan>>,
    /// Each worm's measurement after the last step (at t = 0 before the first).
    pub latest: Vec<WormMeasurement>,
    /// The buffers the coming step is measured into.
    measured: Vec<WormMeasurement>,
    /// Where the run stands.
    pub status: Status,
    /// Each worm's controllers, the scene's first; a user may add their own
    /// ([`Self::add_controller`]).
    pub controls: Vec<WormControllers>,
    /// The controllers' command for the coming step.
    command: Command,
    /// The theory's positions and velocities, as its controllers read them.
    theory_state: (Vec<f64>, Vec<f64>),
    total_steps: u64,
    /// The phases' times since last taken, if asked for ([`Self::time_steps`]).
    times: Option<StepTimes>,
}

/// The controllers of one worm: the simulation's on its measurement, the
/// theory's on the theory's state, each run in order before every step.
#[derive(Default)]
pub struct WormControllers {
    /// On the simulation's feedback.
    pub sim: Vec<Box<dyn Controller>>,
    /// On the theory's.
    pub theory: Vec<Box<dyn Controller>>,
}

impl WormControllers {
    /// The scene's controllers of worm `w` (its gear controller, its
    /// λ-tracking loop), the simulation's gait set to the one they drive.
    fn of(scene: &Scene, w: usize, world: &mut PhysicsWorld) -> Self {
        let mut controls = Self::default();
        let gears = WormControl::of(scene, w).map(|(control, gait)| {
            world.worms[w].set_gait(Arc::new(gait));
            control
        });
        // The loop reads the last step's links before a gear decision can
        // change the gait it tracks.
        if let Some(tracking) = scene.worms[w].tracking(&world.worms[w].gait) {
            controls.sim.push(Box::new(tracking));
        }
        if let Some(WormControl { sim, theory }) = gears {
            controls.sim.push(Box::new(sim));
            controls.theory.push(Box::new(theory));
        }
        controls
    }

    /// The gear cycles the simulation's controllers chose, if any chooses gears.
    pub fn cycles(&self) -> Option<&CycleLog> {
        self.sim.iter().find_map(|c| c.cycles())
    }

    /// The gear cycles the theory's controllers chose.
    pub fn theory_cycles(&self) -> Option<&CycleLog> {
        self.theory.iter().find_map(|c| c.cycles())
    }
}

impl Session {
    /// Builds the world and the theory of a validated scene at t = 0.
    pub fn new(scene: ValidScene) -> Self {
        let scene = scene.into_scene();
        let mut world = PhysicsWorld::from_scene(&scene);
        let controls = (0..scene.worms.len())
            .map(|w| WormControllers::of(&scene, w, &mut world))
            .collect();
        let latest: Vec<_> = (0..scene.worms.len()).map(|w| world.measure(w)).collect();
        let mut theories = Vec::new();
        let mut tracks = Vec::new();
        let mut scans = Vec::new();
        let mut local_scans = Vec::new();
        for (w, spec) in scene.worms.iter().enumerate() {
            let model = spec.model(&scene.physics, &scene.terrain);
            let gait = Arc::clone(&world.worms[w].gait);
            scans.push(scan_period(gait.as_ref(), &model));
            local_scans.push(local_thresholds(gait.as_ref(), &model));
            let theory = scene.worm_theory_scanned(w, &gait, Some(&scans[w]));
            let mut setup =
                TrackSetup::new(&gait, &model, spec.rest_length, spec.gait_settle_time());
            setup.load_change = spec.load_change();
            let mut track = WormTrack::new(setup, &latest[w], &theory);
            track.reserve_marks(scene.duration);
            track.loops = spec.adaptive_law().map(|law| {
                let window = steady_window(scene.duration, gait.period());
                TrackedLoops {
                    sim: FeedbackStats::new(window, law.tolerance),
                    reference: FeedbackStats::new(window, law.tolerance),
                    mimic: spec.mimic(&gait, &model),
                }
            });
            tracks.push(track);
            theories.push(theory);
        }
        let names = scene.worms.iter().map(|w| w.name.clone()).collect();
        let total_steps = (scene.duration / scene.physics.dt).round() as u64;
        let sampling = (scene.output.sample_every, scene.physics.dt);
        let mut recorder = Recorder::new(names, sampling, total_steps);
        recorder.set_recording(scene.output.record);
        recorder.terrain = match scene.terrain.shape.straight_inclination() {
            Some(0.0) => TerrainColumns::Flat,
            Some(beta) => TerrainColumns::Slope(beta),
            None => TerrainColumns::Curve,
        };
        Self {
            scene,
            world,
            theories,
            tracks,
            recorder,
            scans,
            local_scans,
            measured: latest.clone(),
            latest,
            status: Status::Running,
            controls,
            command: Command::default(),
            theory_state: Default::default(),
            total_steps,
            times: None,
        }
    }

    /// True until the duration is reached or the simulation fails.
    pub fn is_running(&self) -> bool {
        self.status == Status::Running
    }

    /// Steps the whole run takes.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Worm `w`'s index checked against the scene.
    fn check_worm(&self, w: usize) -> Result<(), SessionError> {
        Ok(self.world.check_worm(w)?)
    }

    /// The rapier body of point `i` (head 0) of worm `w`: the handle to
    /// joint your own bodies to, or an error naming the index out of range.
    pub fn point_body(&self, w: usize, i: usize) -> Result<RigidBodyHandle, SessionError> {
        Ok(self.world.point_body(w, i)?)
    }

    /// Adds a controller of worm `w` on the simulation's feedback: it runs
    /// before every step, after the scene's own (in the plugin's
    /// `VermisSystems::Control`). An error if the scene has no worm `w`.
    pub fn add_controller(
        &mut self,
        w: usize,
        controller: Box<dyn Controller>,
    ) -> Result<(), SessionError> {
        self.check_worm(w)?;
        self.controls[w].sim.push(controller);
        Ok(())
    }

    /// Brakes every spike of worm `w` with the forward sliding friction
    /// `friction` from the coming step on, in the simulation and in its
    /// theory, each its own (what a scene's `Brake` does from the start;
    /// 0 releases it). Refused, with nothing changed, where the worm's
    /// ground or drive cannot take a brake.
    pub fn set_brake(&mut self, w: usize, friction: f64) -> Result<(), BrakeError> {
        self.world.check_brake(w, friction)?;
        let command = Command {
            brake_friction: Some(friction),
            ..Command::default()
        };
        self.world.command(w, &command);
        self.theories[w].set_brake(friction);
        Ok(())
    }

    /// Worm `w` (and its theory) follow `gait` from the coming step on, as
    /// when a controller commands a new gait; its controllers are told. A
    /// [`crate::gait::CommandedLinks`] gait moves the links at rates an
    /// outer loop chooses step by step. An error, and the worm unchanged,
    /// if the scene has no worm `w` or the gait has another number of links.
    pub fn set_gait(&mut self, w: usize, gait: Arc<Gait>) -> Result<(), SessionError> {
        self.check_worm(w)?;
        let expected = self.world.worms[w].bodies.points.len().saturating_sub(1);
        if gait.link_count() != expected {
            return Err(SessionError::GaitLinks {
                worm: w,
                links: gait.link_count(),
                expected,
            });
        }
        self.world.worms[w].set_gait(Arc::clone(&gait));
        self.theories[w].set_program(gait.clone());
        let controls = &mut self.controls[w];
        for controller in controls.sim.iter_mut().chain(controls.theory.iter_mut()) {
            controller.gait_changed(&gait);
        }
        Ok(())
    }

    /// Phase 0: every controller reads the last step's state (the
    /// simulation's its measurement, the theory's the theory's) and sets
    /// what the drive does in the coming step; that state is recorded.
    pub fn control(&mut self) {
        if self.is_running() {
            let started = self.clock();
            self.close_loops(self.world.dt());
            self.add_time(started);
        }
    }

    /// Phase 1: motor targets, loads and drag for the coming step.
    pub fn drive(&mut self) {
        if self.is_running() {
            let started = self.clock();
            self.world.apply_drives();
            self.add_time(started);
        }
    }

    /// Times every phase from now on (`false`: no longer), for
    /// [`Self::take_step_times`]: a diagnostics display's numbers.
    pub fn time_steps(&mut self, on: bool) {
        self.times = on.then(StepTimes::default);
        self.world.time_steps(on);
    }

    /// Where the steps' time went since the last call, if
    /// [`Self::time_steps`] is on.
    pub fn take_step_times(&mut self) -> Option<StepTimes> {
        let mut times = self.times.as_mut().map(std::mem::take)?;
        times.add(self.world.take_step_times().unwrap_or_default());
        Some(times)
    }

    /// The start of a timed phase, if phases are timed.
    fn clock(&self) -> Option<Instant> {
        self.times.is_some().then(Instant::now)
    }

    /// Adds a phase that began at `started` to the total.
    fn add_time(&mut self, started: Option<Instant>) {
        if let (Some(started), Some(times)) = (started, &mut self.times) {
            times.total += started.elapsed();
        }
    }

    /// Runs every worm's controllers on the state at the current time, for
    /// a coming step of `dt` (0 after the last), and records that state.
    fn close_loops(&mut self, dt: f64) {
        let t = self.world.time();
        for w in 0..self.controls.len() {
            self.control_simulation(w, t, dt);
            self.control_theory(w, t, dt);
            if let Some(loops) = &mut self.tracks[w].loops {
                loops.record(t, &self.latest[w], &self.theories[w]);
            }
        }
        if self.recorder.wants(self.world.steps()) {
            timed(self.times.as_mut().map(|t| &mut t.recorder), || {
                self.recorder.push(t, &self.latest, &self.theories);
            });
        }
    }

    /// Worm `w`'s simulation controllers on its latest measurement; a
    /// tracking loop's state goes into that measurement for the outputs.
    fn control_simulation(&mut self, w: usize, t: f64, dt: f64) {
        let controllers = &mut self.controls[w].sim;
        if controllers.is_empty() {
            return;
        }
        let m = &self.latest[w];
        let feedback = Feedback {
            t,
            dt,
            positions: &m.positions,
            velocities: &m.velocities,
            ground_forces: &m.spike_forces,
            centre: m.centre_of_mass(),
        };
        run_controllers(controllers, &feedback, &mut self.command);
        self.world.command(w, &self.command);
        if let Some(closed_loop) = controllers.iter().find_map(|c| c.closed_loop()) {
            closed_loop.sample_into(self.latest[w].feedback.get_or_insert_with(Default::default));
        }
    }

    /// Worm `w`'s theory controllers on the theory's own state.
    fn control_theory(&mut self, w: usize, t: f64, dt: f64) {
        let controllers = &mut self.controls[w].theory;
        if controllers.is_empty() {
            return;
        }
        let theory = &mut self.theories[w];
        let (positions, velocities) = &mut self.theory_state;
        theory.positions_into(positions);
        theory.velocities_into(velocities);
        let feedback = Feedback {
            t,
            dt,
            positions,
            velocities,
            ground_forces: &[],
            centre: theory.centre_of_mass(),
        };
        run_controllers(controllers, &feedback, &mut self.command);
        if let Some(gait) = &self.command.gait {
            theory.set_program(gait.clone());
        }
        if let Some(friction) = self.command.brake_friction {
            theory.set_brake(friction);
        }
    }

    /// Phase 2: one rapier step.
    pub fn step(&mut self) {
        if self.is_running() {
            let started = self.clock();
            self.world.step();
            self.add_time(started);
        }
    }

    /// Phase 3: measure, check for blow-up, advance the theory; after the
    /// last step the controllers' final reading, and the record.
    pub fn measure(&mut self) {
        if self.is_running() {
            let started = self.clock();
            self.measure_step();
            self.add_time(started);
        }
    }

    /// [`Self::measure`] of a running session.
    fn measure_step(&mut self) {
        let t = self.world.time();
        let dt = self.world.dt();
        if let Err(error) = self.world.check_bodies() {
            self.status = Status::Failed(error);
            return;
        }
        for (w, m) in self.measured.iter_mut().enumerate() {
            self.world.measure_into(w, m);
            if let Err(error) = self.world.check_health(w, m) {
                self.status = Status::Failed(error);
                return;
            }
            timed(self.times.as_mut().map(|t| &mut t.theory), || {
                self.theories[w].advance(dt);
            });
            self.tracks[w].record(t, m, &self.theories[w]);
        }
        // The step's measurements become the latest; the old ones' buffers
        // are the next step's. The controllers read them (and the recorder
        // keeps them) before the next step, or now after the last.
        std::mem::swap(&mut self.latest, &mut self.measured);
        if self.world.steps() >= self.total_steps {
            self.close_loops(0.0);
            self.tracks.iter_mut().for_each(WormTrack::finish);
            self.status = Status::Finished;
        }
    }

    /// All four phases.
    pub fn advance(&mut self) {
        self.control();
        self.drive();
        self.step();
        self.measure();
    }

    /// Runs to the end outside Bevy; the error if the simulation blew up.
    pub fn run_to_end(&mut self) -> Result<(), PhysicsError> {
        while self.is_running() {
            self.advance();
        }
        match &self.status {
            Status::Failed(error) => Err(error.clone()),
            _ => Ok(()),
        }
    }

    /// The report of the run so far.
    pub fn report(&self, wall_seconds: f64) -> Report {
        let simulated = self.world.time();
        let worms = self
            .scene
            .worms
            .iter()
            .enumerate()
            .map(|(w, spec)| {
                let context = WormContext {
                    name: &spec.name,
                    mean_load: spec
                        .model(&self.scene.physics, &self.scene.terrain)
                        .mean_load(),
                    model: self.scene.theory_model(w, self.scans[w].sigma_min),
                    spike_strength: self.scene.terrain.ground.strength(),
                    compare_spike_forces: spec.gait.is_some()
                        && self.scene.terrain.spiky()
                        && self.scans[w].sigma_min >= 0.0,
                };
                let mut report = WormReport::new(context, &self.tracks[w], &self.scans[w]);
                let control = &self.controls[w];
                if let (Some(sim), Some(theory)) = (control.cycles(), control.theory_cycles()) {
                    report.sim.control = Some(sim.into());
                    report.theory.control = Some(theory.into());
                }
                if let Some((sim, theory)) =
                    self.tracks[w].loops.as_ref().map(TrackedLoops::summaries)
                {
                    report.sim.adaptive = Some(sim);
                    report.theory.adaptive = Some(theory);
                }
                report
            })
            .collect();
        Report {
            scene: self.scene.name.clone(),
            duration: simulated,
            dt: self.world.dt(),
            steps: self.world.steps(),
            wall_seconds,
            real_time_factor: simulated / wall_seconds.max(f64::MIN_POSITIVE),
            worms,
            local_thresholds: self.local_scans.clone(),
        }
    }
}

/// Runs `controllers` in order on `feedback` into a fresh `command`, and
/// tells them all of a gait it changes.
fn run_controllers(
    controllers: &mut [Box<dyn Controller>],
    feedback: &Feedback<'_>,
    command: &mut Command,
) {
    command.clear();
    for controller in controllers.iter_mut() {
        controller.control(feedback, command);
    }
    if let Some(gait) = &command.gait {
        for controller in controllers.iter_mut() {
            controller.gait_changed(gait);
        }
    }
}
