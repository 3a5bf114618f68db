//! One simulation run: the rapier world, the theory beside it and the
//! recorder, advanced together one fixed step at a time (DESIGN.md "Data flow
//! of one fixed step"). The Bevy plugin calls the three phases from its
//! system sets; tests and benchmarks may call [`Session::advance`] directly.

use std::sync::Arc;

pub use crate::scene::control::WormControl;

use crate::gait::Gait;
use crate::physics::measure::WormMeasurement;
use crate::physics::{PhysicsError, PhysicsWorld};
use crate::report::feedback::{FeedbackStats, TrackedLoops, steady_window};
use crate::report::recorder::TerrainColumns;
use crate::report::summary::WormContext;
use crate::report::track::TrackSetup;
use crate::report::{Recorder, Report, WormReport, WormTrack};
use crate::scene::{Scene, ValidScene};
use crate::theory::thresholds::{PeriodScan, scan_period};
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
    /// Each worm's measurement after the last step (at t = 0 before the first).
    pub latest: Vec<WormMeasurement>,
    /// The buffers the coming step is measured into.
    measured: Vec<WormMeasurement>,
    /// Where the run stands.
    pub status: Status,
    /// Each worm's controllers, if it has any.
    pub controls: Vec<Option<WormControl>>,
    total_steps: u64,
}

impl Session {
    /// Builds the world and the theory of a validated scene at t = 0.
    pub fn new(scene: ValidScene) -> Self {
        let scene = scene.into_scene();
        let mut world = PhysicsWorld::from_scene(&scene);
        let mut controls = Vec::new();
        for w in 0..scene.worms.len() {
            let control = WormControl::of(&scene, w).map(|(control, gait)| {
                world.worms[w].set_gait(Arc::new(gait));
                control
            });
            controls.push(control);
        }
        let latest: Vec<_> = (0..scene.worms.len())
            .map(|w| {
                let mut m = world.measure(w);
                world.observe(w, &mut m);
                m
            })
            .collect();
        let mut theories = Vec::new();
        let mut tracks = Vec::new();
        let mut scans = Vec::new();
        for (w, spec) in scene.worms.iter().enumerate() {
            let model = spec.model(&scene.physics, &scene.terrain);
            let gait = Arc::clone(&world.worms[w].gait);
            scans.push(scan_period(gait.as_ref(), &model));
            let theory = scene.worm_theory(w, &gait);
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
            if let Some(loops) = &mut track.loops {
                loops.record(0.0, &latest[w], &theory);
            }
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
        recorder.push(0.0, &latest, &theories);
        Self {
            scene,
            world,
            theories,
            tracks,
            recorder,
            scans,
            measured: latest.clone(),
            latest,
            status: Status::Running,
            controls,
            total_steps,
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

    /// Phase 1: the controllers' decisions at cycle starts, then motor
    /// targets, loads and drag for the coming step.
    pub fn drive(&mut self) {
        if self.is_running() {
            self.control();
            self.world.apply_drives();
        }
    }

    /// Each controller decides a cycle that starts within the coming step,
    /// the simulation's from the measured centre, the theory's from its own.
    fn control(&mut self) {
        let (t, dt) = (self.world.time(), self.world.dt());
        for (w, control) in self.controls.iter_mut().enumerate() {
            let Some(control) = control else { continue };
            let centre = self.latest[w].centre_of_mass();
            if let Some(cycle) = control.sim.before_step(t, dt, centre) {
                let worm = &mut self.world.worms[w];
                worm.set_gait(Arc::new(Gait::Shifting(cycle.gait.clone())));
                worm.brake = cycle.brake_friction;
            }
            let centre = self.theories[w].centre_of_mass();
            if let Some(cycle) = control.theory.before_step(t, dt, centre) {
                let theory = &mut self.theories[w];
                theory.set_program(Arc::new(Gait::Shifting(cycle.gait.clone())));
                theory.set_brake(cycle.brake_friction);
            }
        }
    }

    /// Phase 2: one rapier step.
    pub fn step(&mut self) {
        if self.is_running() {
            self.world.step();
        }
    }

    /// Phase 3: measure, check for blow-up, advance the theory, record.
    pub fn measure(&mut self) {
        if !self.is_running() {
            return;
        }
        let t = self.world.time();
        let dt = self.world.dt();
        for (w, m) in self.measured.iter_mut().enumerate() {
            self.world.measure_into(w, m);
            self.world.observe(w, m);
            if let Err(error) = self.world.check_health(w, m) {
                self.status = Status::Failed(error);
                return;
            }
            self.theories[w].advance(dt);
            self.tracks[w].record(t, m, &self.theories[w]);
        }
        // The step's measurements become the latest; the old ones' buffers
        // are the next step's.
        std::mem::swap(&mut self.latest, &mut self.measured);
        if self.recorder.wants(self.world.steps()) {
            self.recorder.push(t, &self.latest, &self.theories);
        }
        if self.world.steps() >= self.total_steps {
            self.tracks.iter_mut().for_each(WormTrack::finish);
            self.status = Status::Finished;
        }
    }

    /// All three phases.
    pub fn advance(&mut self) {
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
                if let Some(control) = &self.controls[w] {
                    report.sim.control = Some(control.sim.log().into());
                    report.theory.control = Some(control.theory.log().into());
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
        }
    }
}
