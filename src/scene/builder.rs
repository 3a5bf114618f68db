//! Scenes built in code, no RON needed: the same types as scene files, the
//! same defaults, and the same validation, so a builder refuses exactly what
//! a file would, with the same field path and reason ([`Issue`]; only a
//! file has lines and columns).
//!
//! `examples/worms_from_code.rs` builds two worms this way (compiled by
//! `cargo test`; doc tests are off, see `Cargo.toml`).

use super::ValidScene;
use super::error::Issue;
use super::schema::*;

/// A scene under construction.
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    scene: Scene,
}

impl SceneBuilder {
    /// A scene of `duration` on flat ideal spikes at the file defaults
    /// (dt = 1e-3, g = 9.81, samples every 0.01), with no worms yet.
    pub fn new(name: impl Into<String>, duration: f64) -> Self {
        Self {
            scene: Scene {
                name: name.into(),
                duration,
                physics: PhysicsSettings::default(),
                terrain: Terrain::default(),
                worms: Vec::new(),
                output: Output::default(),
            },
        }
    }

    /// The fixed step `physics.dt`.
    pub fn dt(mut self, dt: f64) -> Self {
        self.scene.physics.dt = dt;
        self
    }

    /// `physics.solver_iterations`.
    pub fn solver_iterations(mut self, iterations: usize) -> Self {
        self.scene.physics.solver_iterations = Some(iterations);
        self
    }

    /// `physics.gravity`.
    pub fn gravity(mut self, gravity: f64) -> Self {
        self.scene.physics.gravity = gravity;
        self
    }

    /// `terrain.shape`.
    pub fn shape(mut self, shape: Shape) -> Self {
        self.scene.terrain.shape = shape;
        self
    }

    /// `terrain.ground`: the law everywhere outside the patches.
    pub fn ground(mut self, ground: GroundLaw) -> Self {
        self.scene.terrain.ground = ground;
        self
    }

    /// Adds a `terrain.patches` entry: `ground` on [from, to).
    pub fn patch(mut self, from: f64, to: f64, ground: GroundLaw) -> Self {
        self.scene.terrain.patches.push(PatchSpec {
            from,
            to,
            ground,
            during: None,
        });
        self
    }

    /// `output.sample_every`.
    pub fn sample_every(mut self, interval: f64) -> Self {
        self.scene.output.sample_every = interval;
        self
    }

    /// `output.record`: [`Recording::Summary`] keeps no samples.
    pub fn record(mut self, recording: Recording) -> Self {
        self.scene.output.record = recording;
        self
    }

    /// Adds a worm.
    pub fn worm(mut self, worm: WormBuilder) -> Self {
        self.scene.worms.push(worm.spec);
        self
    }

    /// The validated scene, or the first rule it breaks.
    pub fn build(self) -> Result<ValidScene, Issue> {
        self.scene.validated()
    }
}

/// A worm under construction.
#[derive(Clone, Debug)]
pub struct WormBuilder {
    spec: WormSpec,
}

impl WormBuilder {
    /// `points` mass points of mass 1, l0 = 1, head at 0, all spiked, no
    /// drag, no load, no gait, kinematic drive (the file defaults where a
    /// file has them).
    pub fn new(name: impl Into<String>, points: usize) -> Self {
        Self {
            spec: WormSpec {
                name: name.into(),
                points,
                mass: 1.0,
                rest_length: 1.0,
                start: 0.0,
                spikes: Spikes::All,
                spike_failures: Vec::new(),
                drag: 0.0,
                load: Load::Uniform(0.0),
                gait: None,
                drive: Drive::Kinematic,
                control: None,
            },
        }
    }

    /// Mass m of every point.
    pub fn mass(mut self, mass: f64) -> Self {
        self.spec.mass = mass;
        self
    }

    /// Rest length l0 of a link.
    pub fn rest_length(mut self, rest_length: f64) -> Self {
        self.spec.rest_length = rest_length;
        self
    }

    /// x of the head at t = 0.
    pub fn start(mut self, start: f64) -> Self {
        self.spec.start = start;
        self
    }

    /// The spike set K.
    pub fn spikes(mut self, spikes: Spikes) -> Self {
        self.spec.spikes = spikes;
        self
    }

    /// Stokes drag k0 on every point.
    pub fn drag(mut self, drag: f64) -> Self {
        self.spec.drag = drag;
        self
    }

    /// The same backward load Γ on every point.
    pub fn load(mut self, load: f64) -> Self {
        self.spec.load = Load::Uniform(load);
        self
    }

    /// Γ_i per point, head first.
    pub fn loads(mut self, loads: Vec<f64>) -> Self {
        self.spec.load = Load::Loads(loads);
        self
    }

    /// The link program.
    pub fn gait(mut self, gait: GaitSpec) -> Self {
        self.spec.gait = Some(gait);
        self
    }

    /// How the links are actuated.
    pub fn drive(mut self, drive: Drive) -> Self {
        self.spec.drive = drive;
        self
    }
}

impl GaitSpec {
    /// The constructed gait of spec 01 §4.4 with a resting points per step,
    /// stroke ε and period T, head to tail, sin² bumps (the file defaults).
    pub fn constructed(resting: usize, amplitude: f64, period: f64) -> Self {
        GaitSpec::Constructed {
            resting,
            first_mode: None,
            wave: WaveSpec::HeadToTail,
            amplitude,
            period,
            smoothness: Smoothness::D2,
        }
    }
}
