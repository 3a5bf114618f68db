//! Kinematic drive on any ground: spikes of finite strength, Coulomb
//! friction (COULY, STICKY, SLIDY), viscous friction (STOKY) and patches.
//!
//! With every l_j(t) prescribed the worm keeps one degree of freedom, its
//! centre of mass x*; point i sits at x_i = x* + ζ_i(t) with the shape
//! ζ_i = S̄ − S_i of the gait (spec 01 §2). Newton for the whole worm,
//!
//! ```text
//! N m v̇* = −N k0 v* − Σ Γ_i + Σ g_i(v* + ζ̇_i(t)),
//! ```
//!
//! is the central equation (2.33) once the ground forces g_i are the
//! ratchet's, and spec 02's (3.16) once they are viscous. Each sub-step is
//! backward Euler in v* with every point's [`StepLaw`]: the residual is
//! monotone and piecewise linear in v*, with kinks where a point comes to
//! rest (v* = −ζ̇_i), so it is solved exactly by walking the kinks, no
//! iteration and no chatter at v = 0. First order; at T/20000 per sub-step
//! it reproduces the central equation's ratchet numbers to ~1e-4.

use std::sync::Arc;

use super::dynamic::Work;
use super::ground::{GroundLaw, GroundMap, Slip, StepLaw, slip_of};
use super::kinematics::{KinematicState, WormModel};
use super::program::LinkProgram;
use super::substeps::{FineClock, FineStepper};
use crate::buffers::{mean, refill};

/// Sub-steps per gait period.
const SUBSTEPS_PER_PERIOD: f64 = 2e4;

/// The kinematic-drive theory on a general ground.
pub struct KinematicGroundTheory {
    worm: WormModel,
    ground: GroundMap,
    program: Arc<dyn LinkProgram>,
    clock: FineClock,
    /// x* and v*.
    com: f64,
    speed: f64,
    slip: Vec<Slip>,
    kinematics: KinematicState,
    /// x_i now (kept with the state: the resting test reads it per point).
    x: Vec<f64>,
    /// The sub-step's buffers.
    scratch: Scratch,
    /// The state's time (the clock's only moves by whole advances).
    now: f64,
    /// A brake's forward friction on every spike (see [`GroundLaw::braked`]).
    brake: f64,
}

impl KinematicGroundTheory {
    /// Starts at t = 0 at rest with the head at `head`.
    pub fn new(
        worm: WormModel,
        ground: GroundMap,
        program: Arc<dyn LinkProgram>,
        head: f64,
    ) -> Self {
        let kinematics = KinematicState::at(program.as_ref(), &worm.spiked, 0.0);
        let n = worm.points() as f64;
        let mean_s = kinematics.s.iter().sum::<f64>() / n;
        let com = head - mean_s;
        Self {
            clock: FineClock::new(program.period() / SUBSTEPS_PER_PERIOD, worm.points()),
            x: kinematics.s.iter().map(|si| com + mean_s - si).collect(),
            scratch: Scratch::default(),
            com,
            speed: 0.0,
            slip: vec![Slip::Resting; worm.points()],
            kinematics,
            worm,
            ground,
            program,
            now: 0.0,
            brake: 0.0,
        }
    }

    /// Takes over a worm at time `t` with its centre at `com` moving at
    /// `speed` (the central equation's state when a brake comes on): the
    /// points whose velocity is 0 rest, the others slide.
    pub fn resumed(
        worm: WormModel,
        ground: GroundMap,
        program: Arc<dyn LinkProgram>,
        (t, com, speed): (f64, f64, f64),
    ) -> Self {
        let mut theory = Self::new(worm, ground, program, 0.0);
        theory
            .kinematics
            .fill(theory.program.as_ref(), &theory.worm.spiked, t);
        let s_mean = mean(&theory.kinematics.s);
        let x = theory.kinematics.s.iter().map(|si| com + s_mean - si);
        refill(&mut theory.x, x);
        (theory.com, theory.speed, theory.now) = (com, speed, t);
        theory.clock.t = t;
        let mut v = Vec::new();
        theory.velocities_into(&mut v);
        refill(&mut theory.slip, v.iter().map(|&v| slip_of(v)));
        theory
    }

    /// The worm's mechanical data.
    pub fn worm(&self) -> &WormModel {
        &self.worm
    }

    /// Replaces the link program from now on (see
    /// [`super::CentralEquation::set_program`]).
    pub fn set_program(&mut self, program: Arc<dyn LinkProgram>) {
        self.program = program;
    }

    /// Brakes with the forward sliding friction `friction` on every spike
    /// from now on (0 releases the brake).
    pub fn set_brake(&mut self, friction: f64) {
        self.brake = friction;
    }

    /// The law under point `i` at `x` and time `t`, braked.
    fn law_at(&self, i: usize, x: f64, t: f64) -> GroundLaw {
        (self.ground)
            .law_of(self.worm.spiked[i], x, t)
            .braked(self.brake)
    }

    /// x_i = x* + S̄ − S_i, into `x`.
    pub fn positions_into(&self, x: &mut Vec<f64>) {
        refill(x, self.x.iter().copied());
    }

    /// ẋ_i = v* + mean(Ṡ) − Ṡ_i, into `v`.
    pub fn velocities_into(&self, v: &mut Vec<f64>) {
        let r = &self.kinematics.s_rate;
        let r_mean = mean(r);
        refill(v, r.iter().map(|ri| self.speed + r_mean - ri));
    }

    /// x*.
    pub fn centre_of_mass(&self) -> f64 {
        self.com
    }

    /// ẋ* = v*.
    pub fn centre_velocity(&self) -> f64 {
        self.speed
    }
}

impl FineStepper for KinematicGroundTheory {
    fn clock(&self) -> &FineClock {
        &self.clock
    }

    fn clock_mut(&mut self) -> &mut FineClock {
        &mut self.clock
    }

    fn points(&self) -> usize {
        self.worm.points()
    }

    /// Point `i` is in K and at rest on a law that holds it.
    fn rests(&self, i: usize) -> bool {
        self.slip[i] == Slip::Resting && self.law_at(i, self.x[i], self.now).touches()
    }

    /// One backward-Euler step of v* to `t0 + h`.
    fn substep(&mut self, t0: f64, h: f64, impulses: &mut [f64]) {
        let n = self.worm.points();
        let nf = n as f64;
        let (m, k0) = (self.worm.mass, self.worm.drag);
        let mut b = std::mem::take(&mut self.scratch);
        self.velocities_into(&mut b.before);
        let law = |i: usize| {
            self.law_at(i, self.x[i], t0 + 0.5 * h)
                .step_law(self.slip[i])
        };
        refill(&mut b.laws, (0..n).map(law));
        self.worm.loads_into(&self.x, &mut b.loads);
        self.kinematics
            .fill(self.program.as_ref(), &self.worm.spiked, t0 + h);
        // ζ̇_i(t0 + h): the velocities with the old v* taken out.
        self.velocities_into(&mut b.shape);
        b.shape.iter_mut().for_each(|v| *v -= self.speed);
        let load: f64 = b.loads.iter().sum();
        let inertia = nf * m / h + nf * k0;
        let constant = -nf * m * self.speed / h + load;
        let speed = solve(inertia, constant, &b.laws, &b.shape, &mut b.kinks);
        // Ground forces: determinate for sliding points; resting points share the rest.
        refill(&mut b.forces, std::iter::repeat_n(0.0, n));
        b.resting.clear();
        for i in 0..n {
            let v = speed + b.shape[i];
            let at_rest = v.abs() <= 1e-12 * (1.0 + b.shape[i].abs());
            self.slip[i] = if at_rest { Slip::Resting } else { slip_of(v) };
            if at_rest && b.laws[i] != StepLaw::NONE {
                b.resting.push(i);
            } else {
                b.forces[i] = -b.laws[i].resistance(v).0;
            }
        }
        let sliding: f64 = b.forces.iter().sum();
        let rest_total = inertia * speed + constant - sliding;
        for &i in &b.resting {
            b.forces[i] = rest_total / b.resting.len() as f64;
        }
        self.speed = speed;
        self.com += h * speed;
        let s_mean = mean(&self.kinematics.s);
        let x = self.kinematics.s.iter().map(|si| self.com + s_mean - si);
        refill(&mut self.x, x);
        self.velocities_into(&mut b.after);
        let mut step = Work::default();
        for (i, impulse) in impulses.iter_mut().enumerate().take(n) {
            let mid = 0.5 * (b.before[i] + b.after[i]);
            *impulse += b.forces[i] * h;
            step.drag += k0 * b.after[i] * mid * h;
            step.load += b.loads[i] * mid * h;
            step.ground -= b.forces[i] * mid * h;
        }
        let kinetic = |v: &[f64]| 0.5 * m * v.iter().map(|v| v * v).sum::<f64>();
        step.actuator =
            step.drag + step.load + step.ground + kinetic(&b.after) - kinetic(&b.before);
        self.clock.work.add(step);
        self.now = t0 + h;
        self.scratch = b;
    }
}

/// The buffers of one sub-step, kept from one to the next.
#[derive(Clone, Debug, Default)]
struct Scratch {
    before: Vec<f64>,
    after: Vec<f64>,
    shape: Vec<f64>,
    loads: Vec<f64>,
    forces: Vec<f64>,
    laws: Vec<StepLaw>,
    resting: Vec<usize>,
    kinks: Vec<f64>,
}

/// The v* with 0 ∈ R(v*) = inertia·v* + constant + Σ_i r_i(v* + shape_i),
/// r_i the resistance of point i's step law: R is monotone and piecewise
/// linear, with set-valued kinks at v* = −shape_i.
/// `kinks` is a buffer.
fn solve(
    inertia: f64,
    constant: f64,
    laws: &[StepLaw],
    shape: &[f64],
    kinks: &mut Vec<f64>,
) -> f64 {
    let residual = |v: f64| {
        let mut range = (inertia * v + constant, inertia * v + constant);
        for (law, s) in laws.iter().zip(shape) {
            let (lo, hi) = law.resistance(v + s);
            range = (range.0 + lo, range.1 + hi);
        }
        range
    };
    let held = laws
        .iter()
        .zip(shape)
        .filter(|(law, _)| **law != StepLaw::NONE);
    refill(kinks, held.map(|(_, s)| -s));
    kinks.sort_by(f64::total_cmp);
    kinks.dedup();
    let mut left = f64::NEG_INFINITY;
    for &kink in kinks.iter() {
        let (lo, hi) = residual(kink);
        if hi >= 0.0 {
            if lo <= 0.0 {
                return kink;
            }
            return affine_root(&residual, left, kink);
        }
        left = kink;
    }
    affine_root(&residual, left, f64::INFINITY)
}

/// The root of R on the open interval (left, right), where R is affine.
fn affine_root(residual: &impl Fn(f64) -> (f64, f64), left: f64, right: f64) -> f64 {
    let (a, b) = match (left.is_finite(), right.is_finite()) {
        (true, true) => (left + 0.25 * (right - left), left + 0.75 * (right - left)),
        (true, false) => (left + 1.0, left + 2.0),
        (false, true) => (right - 2.0, right - 1.0),
        (false, false) => (-1.0, 1.0),
    };
    let (ra, rb) = (residual(a).0, residual(b).0);
    a - ra * (b - a) / (rb - ra)
}
