//! The dynamics under kinematic drive (spec 01 §4.2): the central equation
//!
//! ```text
//! m ẇ + k0 w + σ(t) = λ*,   w ≥ 0,  λ* ≥ 0,  w λ* = 0          (2.33)–(2.34)
//! ```
//!
//! integrated in time together with the head position x_0 = ∫ (V_0 + w).
//! With w ≡ 0 this is the kinematical theory (2.32); w > 0 is skidding
//! (mode ∅). The scheme is the velocity-level time stepping of spec 01 §10:
//! the linear part solved exactly over each sub-step with σ frozen at the
//! sub-step midpoint, then the projection w ≥ 0. It converges to the
//! event-driven complementarity solution; the sub-step is T/(N·2000), which
//! keeps its error (~1e-5 relative) far below every tolerance the
//! simulation is held to.

use std::sync::Arc;

use super::kinematics::{KinematicState, WormModel};
use super::program::LinkProgram;

/// Sub-steps per gait step (T/N). The exact exponential update of the
/// linear part is second order away from mode switches, but where w touches
/// 0 (uniform skidding touches it tangentially once per step) the projection
/// is first order: at T/(N·500) that costs 1e-3 in V8's k0 = Γ = 0 speed, at
/// T/(N·2000) less than 1e-4.
const SUBSTEPS_PER_GAIT_STEP: f64 = 2000.0;

/// The theory's state at its current time.
#[derive(Clone, Debug, PartialEq)]
pub struct TheoryState {
    /// Time.
    pub t: f64,
    /// Rigid velocity part w ≥ 0 (2.5); w > 0 means the worm skids.
    pub w: f64,
    /// Head position x_0.
    pub head: f64,
    /// λ* averaged over the last [`CentralEquation::advance`] interval
    /// (spike resultant per point, (2.19)); N·λ* = Σ λ_κ.
    pub lambda_star: f64,
    /// λ* averaged over the first and the second half of the last advance
    /// interval: lets a time-stepped simulation compare its step impulses on
    /// the staggered grid they live on (see `report::track`).
    pub lambda_star_halves: (f64, f64),
    /// Fraction of the last advance interval spent skidding (w > 0).
    pub skid_fraction: f64,
    /// Kinematical quantities at `t`.
    pub kinematics: KinematicState,
    /// σ(t) (2.34).
    pub sigma: f64,
}

/// Integrator of the central equation for one worm and one link program.
pub struct CentralEquation {
    worm: WormModel,
    program: Arc<dyn LinkProgram>,
    max_substep: f64,
    state: TheoryState,
    /// Reused for the mid-sub-step evaluations.
    scratch: KinematicState,
}

impl CentralEquation {
    /// Starts at t = 0 at rest (w = 0) with the head at `head`.
    pub fn new(worm: WormModel, program: Arc<dyn LinkProgram>, head: f64) -> Self {
        let gait_step = program.period() / worm.points() as f64;
        let kinematics = KinematicState::at(program.as_ref(), &worm.spiked, 0.0);
        let sigma = kinematics.sigma(&worm);
        Self {
            max_substep: gait_step / SUBSTEPS_PER_GAIT_STEP,
            state: TheoryState {
                t: 0.0,
                w: 0.0,
                head,
                lambda_star: sigma.max(0.0),
                lambda_star_halves: (sigma.max(0.0), sigma.max(0.0)),
                skid_fraction: 0.0,
                kinematics,
                sigma,
            },
            worm,
            program,
            scratch: KinematicState::default(),
        }
    }

    /// The worm the theory describes.
    pub fn worm(&self) -> &WormModel {
        &self.worm
    }

    /// The current state.
    pub fn state(&self) -> &TheoryState {
        &self.state
    }

    /// Advances the theory by `dt` (in sub-steps of at most T/(N·2000)).
    pub fn advance(&mut self, dt: f64) {
        let substeps = (dt / self.max_substep).ceil().max(1.0);
        let h = dt / substeps;
        let (m, k0) = (self.worm.mass, self.worm.drag);
        // m ẇ + k0 w = −σ over a sub-step with σ frozen at its midpoint:
        // w(h) = a w(0) − φ σ exactly, a = e^{−k0 h/m}, φ = (1 − a)/k0 (→ h/m).
        let decay = (-k0 * h / m).exp();
        let gain = if k0 * h / m < 1e-9 { h / m } else { -(-k0 * h / m).exp_m1() / k0 };
        let (mut impulse, mut skidding) = (0.0, 0.0);
        let (mut first_half_impulse, mut first_half_time) = (0.0, 0.0);
        let start = self.state.t;
        for step in 0..substeps as usize {
            let t0 = start + step as f64 * h;
            self.scratch.fill(self.program.as_ref(), &self.worm.spiked, t0 + 0.5 * h);
            let mid = &self.scratch;
            let sigma = mid.sigma(&self.worm);
            let w0 = self.state.w;
            let free = decay * w0 - gain * sigma;
            let w1 = if free > 0.0 {
                skidding += h;
                free
            } else {
                impulse += h * sigma - m * w0;
                0.0
            };
            if t0 + 0.5 * h < start + 0.5 * dt {
                first_half_impulse = impulse;
                first_half_time += h;
            }
            self.state.head += h * (mid.v0 + 0.5 * (w0 + w1));
            self.state.w = w1;
        }
        self.state.t = start + dt;
        self.state.kinematics.fill(self.program.as_ref(), &self.worm.spiked, self.state.t);
        self.state.sigma = self.state.kinematics.sigma(&self.worm);
        self.state.lambda_star = impulse / dt;
        let second_half_time = dt - first_half_time;
        self.state.lambda_star_halves = (
            if first_half_time > 0.0 {
                first_half_impulse / first_half_time
            } else {
                impulse / dt
            },
            if second_half_time > 0.0 {
                (impulse - first_half_impulse) / second_half_time
            } else {
                impulse / dt
            },
        );
        self.state.skid_fraction = skidding / dt;
    }

    /// Positions x_i = x_0 − S_i of all points.
    pub fn positions(&self) -> Vec<f64> {
        let s = &self.state.kinematics.s;
        s.iter().map(|si| self.state.head - si).collect()
    }

    /// Velocities ẋ_i = V_0 + w − Ṡ_i of all points.
    pub fn velocities(&self) -> Vec<f64> {
        self.state.kinematics.velocities(self.state.w)
    }

    /// Centre-of-mass position x* = x_0 − S.
    pub fn centre_of_mass(&self) -> f64 {
        let p = self.positions();
        p.iter().sum::<f64>() / p.len() as f64
    }

    /// The resting set: the kinematical mode A(t) while w = 0, empty while skidding.
    pub fn resting(&self) -> Vec<bool> {
        if self.state.w > 0.0 {
            vec![false; self.worm.points()]
        } else {
            self.state.kinematics.resting.clone()
        }
    }
}
