//! One scene's session stepped from outside: the four phases of a step,
//! with the forces and link rates Python sets between them, and the state
//! read out as flat (worm, point) arrays.

use std::sync::Arc;
use std::time::Instant;

use vermis::animate::AnimateError;
use vermis::animate::still::Stills;
use vermis::gait::{CommandedLinks, Drive, Gait};
use vermis::physics::PhysicsError;
use vermis::physics::drive::input_forces;
use vermis::physics::point::PointError;
use vermis::scene::{Recording, ValidScene};
use vermis::session::{Session, SessionError, Status};
use vermis::theory::LinkProgram;

/// Samples per period when the scene's drive is scanned for action bounds.
const BOUND_SAMPLES: usize = 2000;

/// A session with what Python adds to it.
pub struct Stepper {
    pub session: Session,
    /// Points of every worm.
    pub points: Vec<usize>,
    /// The most points of any worm: the arrays' width.
    pub width: usize,
    /// Forces along the ground on every point, `width` per worm (empty:
    /// none set).
    forces: Vec<f64>,
    /// Input forces of every link, tension positive, `width − 1` per worm.
    inputs: Vec<f64>,
    /// ∫ −Σ μ_j l̇_j dt of every worm since it was last taken.
    work: Vec<f64>,
    /// ∫ Σ |μ_j l̇_j| dt of every worm since it was last taken.
    energy: Vec<f64>,
    /// Every worm's gait as the scene gives it, kept when commanded rates
    /// replace it.
    own_gaits: Vec<Arc<Gait>>,
    /// The frames drawn so far (none before the first).
    stills: Option<Stills>,
    /// Every worm's velocities before the step (the work takes the step's
    /// mean velocity, as the report's power balance does).
    before: Vec<Vec<f64>>,
    /// Wall-clock seconds spent stepping.
    pub wall_seconds: f64,
    /// What every worm's own drive does, as bounds for actions.
    pub bounds: Vec<DriveBounds>,
}

/// What a worm's own drive does over a period: the scale of an agent's
/// actions in its place.
#[derive(Clone, Debug)]
pub struct DriveBounds {
    /// [min_j, max_j] of every link under the scene's gait (kinematic
    /// drive; the links' lengths otherwise).
    pub strokes: Vec<(f64, f64)>,
    /// The largest |l̇_j| of any link (kinematic drive) or |u_j| per link
    /// (dynamic), per link.
    pub scale: Vec<f64>,
    /// The drive's period T, s: the gait's, or the input forces' longest.
    pub period: f64,
}

impl DriveBounds {
    fn of(session: &Session, w: usize) -> Self {
        let worm = &session.world.worms[w];
        let links = worm.gait.link_count();
        let strokes = (0..links).map(|j| worm.gait.length_range(j)).collect();
        let period = match worm.drive {
            Drive::Kinematic => worm.gait.period(),
            Drive::Actuated(_) => session.scene.worms[w].drive_period(),
        };
        let times = (0..BOUND_SAMPLES).map(|k| period * k as f64 / BOUND_SAMPLES as f64);
        let mut scale = vec![0.0_f64; links];
        let mut forces = Vec::new();
        for t in times {
            match &worm.drive {
                Drive::Kinematic => {
                    for (j, s) in scale.iter_mut().enumerate() {
                        *s = s.max(worm.gait.link(j, t).rate.abs());
                    }
                }
                Drive::Actuated(actuators) => {
                    input_forces(actuators, links, t, &mut forces);
                    for (s, u) in scale.iter_mut().zip(&forces) {
                        *s = s.max(u.abs());
                    }
                }
            }
        }
        if matches!(worm.drive, Drive::Kinematic) {
            // One rate for every link: the gait's fastest. Sampled per link,
            // a constructed gait's equal maxima differ in their fifth digit,
            // and equal actions would then give links rates that nearly
            // tie, to which the ideal ratchet's theory is ill-conditioned
            // (their order decides which jump the spikes absorb).
            let fastest = scale.iter().copied().fold(0.0, f64::max);
            scale.iter_mut().for_each(|s| *s = fastest);
        }
        Self {
            strokes,
            scale,
            period,
        }
    }
}

impl Stepper {
    pub fn new(scene: ValidScene) -> Self {
        let points: Vec<usize> = scene.worms.iter().map(|w| w.points).collect();
        let width = points.iter().copied().max().unwrap_or(0);
        let worms = points.len();
        let session = Session::new(scene);
        let bounds = (0..worms).map(|w| DriveBounds::of(&session, w)).collect();
        let own_gaits = (session.world.worms.iter())
            .map(|worm| Arc::clone(&worm.gait))
            .collect();
        Self {
            session,
            own_gaits,
            stills: None,
            energy: vec![0.0; worms],
            bounds,
            points,
            width,
            forces: Vec::new(),
            inputs: Vec::new(),
            work: vec![0.0; worms],
            before: vec![Vec::new(); worms],
            wall_seconds: 0.0,
        }
    }

    /// Keeps the report's statistics only, no samples (`record: Summary`).
    pub fn without_samples(mut self) -> Self {
        self.session.recorder.set_recording(Recording::Summary);
        self
    }

    /// Steps `n` times or to the run's end; the blow-up if there was one
    /// (now or before).
    pub fn advance(&mut self, n: u64) -> Result<(), PhysicsError> {
        let started = Instant::now();
        for _ in 0..n {
            if !self.session.is_running() {
                break;
            }
            self.step_once();
        }
        self.wall_seconds += started.elapsed().as_secs_f64();
        match &self.session.status {
            Status::Failed(error) => Err(error.clone()),
            _ => Ok(()),
        }
    }

    fn step_once(&mut self) {
        let session = &mut self.session;
        session.control();
        session.drive();
        if (!self.forces.is_empty() || !self.inputs.is_empty())
            && let Err(gone) = self.push_forces()
        {
            // A worm without one of its bodies has left the model.
            let session = &mut self.session;
            session.status = Status::Failed(PhysicsError::BlowUp {
                t: session.world.time(),
                worm: session.scene.worms[gone.worm()].name.clone(),
                what: gone.to_string(),
            });
            return;
        }
        let session = &mut self.session;
        for (before, m) in self.before.iter_mut().zip(&session.latest) {
            before.clear();
            before.extend_from_slice(&m.velocities);
        }
        session.step();
        session.measure();
        if session.is_running() || session.status == Status::Finished {
            let dt = session.world.dt();
            for (w, (work, energy)) in self.work.iter_mut().zip(&mut self.energy).enumerate() {
                let (net, spent) = actuator_power(&session.latest[w], &self.before[w]);
                *work += dt * net;
                *energy += dt * spent;
            }
        }
    }

    /// Adds the forces set from Python to the points for the coming step;
    /// the point whose body a user removed, if one did.
    fn push_forces(&mut self) -> Result<(), PointError> {
        let width = self.width;
        for (w, &n) in self.points.iter().enumerate() {
            for i in 0..n {
                let mut along = self.forces.get(w * width + i).copied().unwrap_or(0.0);
                if !self.inputs.is_empty() {
                    let input = |j: usize| self.inputs[w * (width - 1) + j];
                    // Point i is the front of link i and the rear of link i − 1.
                    along += if i + 1 < n { -input(i) } else { 0.0 };
                    along += if i > 0 { input(i - 1) } else { 0.0 };
                }
                self.session
                    .world
                    .add_point_force_along_ground(w, i, (along, 0.0))?;
            }
        }
        Ok(())
    }

    /// Forces along the ground on every point from now on (`width` per
    /// worm, forward positive).
    pub fn set_point_forces(&mut self, forces: &[f64]) {
        self.forces.clear();
        self.forces.extend_from_slice(forces);
    }

    /// Input forces of every link from now on, on top of the drive's own
    /// (`width − 1` per worm, tension positive).
    pub fn set_link_inputs(&mut self, inputs: &[f64]) {
        self.inputs.clear();
        self.inputs.extend_from_slice(inputs);
    }

    /// Worm `w`'s links move at `rates` from now on, within the strokes of
    /// the scene's gait (kinematic drive); an error for a worm the scene
    /// does not have.
    pub fn set_link_rates(&mut self, w: usize, rates: &[f64]) -> Result<(), SessionError> {
        let now = self.session.world.time();
        let gait = Arc::clone(&self.session.world.worms[w].gait);
        let links = gait.link_count();
        let start = (0..links).map(|j| gait.link(j, now).length).collect();
        let strokes = self.bounds[w].strokes.clone();
        let commanded =
            CommandedLinks::new(now, start, &rates[..links], strokes, gait.time_scale());
        self.session
            .set_gait(w, Arc::new(Gait::Commanded(commanded)))
    }

    /// Whether worm `w`'s links follow a gait (kinematic drive).
    pub fn is_kinematic(&self, w: usize) -> bool {
        self.session.world.worms[w].drive.is_kinematic()
    }

    /// Worm `w`'s actuator work since the last call (∫ −Σ μ_j l̇_j dt).
    pub fn take_work(&mut self, w: usize) -> f64 {
        std::mem::take(&mut self.work[w])
    }

    /// Worm `w`'s actuator energy since the last call (∫ Σ |μ_j l̇_j| dt):
    /// what the links spend, pushing or braking, none of it recovered.
    pub fn take_energy(&mut self, w: usize) -> f64 {
        std::mem::take(&mut self.energy[w])
    }

    /// The link rates that take worm `w`'s links from their lengths now to
    /// the lengths of the scene's own gait `span` seconds later (its mean
    /// rates over the coming span, while the links follow it); the scene's
    /// own gait's are followed as long as no rates were commanded.
    pub fn gait_rates(&self, w: usize, span: f64) -> Vec<f64> {
        let now = self.session.world.time();
        let current = &self.session.world.worms[w].gait;
        let own = &self.own_gaits[w];
        (0..own.link_count())
            .map(|j| (own.link(j, now + span).length - current.link(j, now).length) / span)
            .collect()
    }

    /// The session now as an RGB frame of `size` pixels (height × width
    /// × 3 bytes), drawn as `vermis run --animate` draws its frames; the
    /// scale never shrinks within one stepper's frames of one size.
    pub fn frame(&mut self, size: (u32, u32)) -> Result<Vec<u8>, AnimateError> {
        let stills = match self.stills.take() {
            Some(stills) if stills.size() == size => stills,
            _ => Stills::new(size)?,
        };
        let stills = self.stills.insert(stills);
        Ok(stills.draw(&self.session))
    }

    /// Fills `out` (`width` per worm, NaN past a worm's points) with
    /// `value(w, i)`.
    pub fn fill(&self, out: &mut Vec<f64>, value: impl Fn(usize, usize) -> f64) {
        out.clear();
        for (w, &n) in self.points.iter().enumerate() {
            out.extend((0..self.width).map(|i| if i < n { value(w, i) } else { f64::NAN }));
        }
    }

    /// Point modes: 0 free (the ground law does not hold it), 1 resting,
    /// 2 sliding; −1 past a worm's points.
    pub fn modes(&self) -> Vec<i8> {
        let mut out = Vec::with_capacity(self.points.len() * self.width);
        for (w, &n) in self.points.iter().enumerate() {
            let setup = self.session.tracks[w].setup();
            let v = &self.session.latest[w].velocities;
            out.extend((0..self.width).map(|i| match i < n {
                false => -1,
                true if !setup.spiked[i] => 0,
                true if setup.rests(i, v[i]) => 1,
                true => 2,
            }));
        }
        out
    }

    /// The theory's x_i (`positions`) or ẋ_i of every point.
    pub fn theory(&self, velocities: bool) -> Vec<f64> {
        let mut buffer = Vec::new();
        let mut out = Vec::with_capacity(self.points.len() * self.width);
        for theory in &self.session.theories {
            match velocities {
                false => theory.positions_into(&mut buffer),
                true => theory.velocities_into(&mut buffer),
            }
            buffer.resize(self.width, f64::NAN);
            out.extend_from_slice(&buffer);
        }
        out
    }
}

/// −Σ μ_j l̇_j and Σ |μ_j l̇_j| over a step of a worm's latest
/// measurement, with l̇_j from the step's mean velocities (v_k + v_{k+1})/2:
/// with impulses constant over a step that is exactly their share of the
/// kinetic energy's change (tension positive, l_j = x_j − x_{j+1} 0-based).
fn actuator_power(m: &vermis::physics::measure::WormMeasurement, before: &[f64]) -> (f64, f64) {
    let mid = |i: usize| 0.5 * (before[i] + m.velocities[i]);
    let powers = (m.link_forces.iter().enumerate()).map(|(j, mu)| -mu * (mid(j) - mid(j + 1)));
    powers.fold((0.0, 0.0), |(net, spent), p| (net + p, spent + p.abs()))
}
