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
//! event-driven complementarity solution. Sub-steps never straddle a break
//! point of the program (gait-step boundaries, link onsets), where σ jumps,
//! so the scheme stays second order; at 1/500 of the program's time scale (the gait step T/N) its error (~1e-5
//! relative) is far below every tolerance the simulation is held to. Beside
//! a simulation of a coarse step the sub-steps may be up to dt/8 long
//! ([`CentralEquation::beside_steps_of`]). A worm that provably never skids
//! moves in closed form instead
//! ([`CentralEquation::closed_form_without_skidding`]).

use std::sync::Arc;

use super::kinematics::{KinematicState, WormModel};
use super::program::LinkProgram;
use super::thresholds::PeriodScan;
use crate::buffers::{mean, refill};

/// Sub-steps per [`LinkProgram::time_scale`] (the gait step T/N of the book's gaits). The linear part is solved exactly with σ
/// at sub-step midpoints, sub-steps end at the program's break points (where
/// σ jumps), and a sub-step in which w reaches 0 is integrated only up to
/// that instant. Without the last two the scheme is first order (V8's
/// k0 = Γ = 0 speed off by 1e-3 at this resolution); with them it reproduces
/// every spec number to < 1e-4 relative.
const SUBSTEPS_PER_GAIT_STEP: f64 = 500.0;

/// Sub-steps per simulation step that a theory run beside a simulation
/// needs at least (see [`CentralEquation::beside_steps_of`]).
const SUBSTEPS_PER_SIMULATION_STEP: f64 = 8.0;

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

/// Where the left limit at a break point is evaluated, relative to the period.
const BREAK_OFFSET: f64 = 1e-9;

/// Impulses and times summed over one [`CentralEquation::advance`].
#[derive(Default)]
struct Accumulator {
    middle: f64,
    impulse: f64,
    first_half_impulse: f64,
    first_half_time: f64,
    skidding: f64,
}

/// Integrator of the central equation for one worm and one link program.
pub struct CentralEquation {
    worm: WormModel,
    program: Arc<dyn LinkProgram>,
    max_substep: f64,
    state: TheoryState,
    /// Reused for the mid-sub-step evaluations.
    scratch: KinematicState,
    /// The kinematics at the end of a closed-form piece.
    piece_end: KinematicState,
    /// Whether w stays 0 for good ([`Self::closed_form_without_skidding`]).
    never_skids: bool,
    /// The spikes' impulse of a program change's rate jump, counted in the
    /// next advance.
    pending_impulse: f64,
}

impl CentralEquation {
    /// Starts at t = 0 at rest (w = 0) with the head at `head`.
    pub fn new(worm: WormModel, program: Arc<dyn LinkProgram>, head: f64) -> Self {
        let kinematics = KinematicState::at(program.as_ref(), &worm.spiked, 0.0);
        let sigma = kinematics.sigma(&worm, head);
        Self {
            max_substep: program.time_scale() / SUBSTEPS_PER_GAIT_STEP,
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
            piece_end: KinematicState::default(),
            never_skids: false,
            pending_impulse: 0.0,
        }
    }

    /// Advances in closed form where the worm provably never skids: σ > 0
    /// over the whole period (the period scan, with a margin of 1e-6 of its
    /// range for the scan's resolution), V_0 never falls at a break point
    /// (where w would take up the fall), loads that do not depend on where
    /// the worm is, and a program whose resting set changes only at its
    /// break points (a constructed gait). Then w ≡ 0 is the kinematical
    /// theory (2.32): over a piece between breaks the head moves by
    /// S_κ(b) − S_κ(a) for any resting κ, and the spikes' impulse is
    /// ∫ σ = m ΔW_0 + k0 ∫ W_0 + Γ* (b − a) with ∫ W_0 = Δ(S_κ − S̄), all
    /// exact. The sub-stepped scheme is second order: beside dt = 1/60 its
    /// mean speed of Example 2.21 was 4.2e-6 off the exact 0.3, and it
    /// evaluated the program 9 times a step where this takes 2.
    ///
    /// `scan` is [`super::thresholds::scan_period`] of this program and worm.
    pub fn closed_form_without_skidding(mut self, scan: &PeriodScan) -> Self {
        if !self.program.resting_fixed_between_breaks() || self.worm.terrain.is_some() {
            return self;
        }
        let range = scan.sigma_max.abs().max(scan.sigma_min.abs());
        self.never_skids = scan.sigma_min > 1e-6 * range
            && self.no_fall_at_breaks(1e-9 * scan.kinematic_mean_speed.abs());
        self
    }

    /// W_0 (and so V_0 − mean Ṡ) falls by no more than `tolerance` at any
    /// break of a period (a D² gait's rates meet there to rounding, 3e-16).
    fn no_fall_at_breaks(&mut self, tolerance: f64) -> bool {
        let program = Arc::clone(&self.program);
        let from = program.periodic_from();
        let until = from + program.period();
        let mut brk = program.next_break(from);
        while brk <= until {
            let (before, after) = self.w0_around(program.as_ref(), brk);
            if after - before < -tolerance {
                return false;
            }
            brk = program.next_break(brk);
        }
        true
    }

    /// (W_0(t⁻), W_0(t⁺)) at a break `t`.
    fn w0_around(&mut self, program: &dyn LinkProgram, t: f64) -> (f64, f64) {
        let left = t - BREAK_OFFSET * program.period();
        self.scratch.fill(program, &self.worm.spiked, left);
        let before = self.scratch.w0;
        self.scratch.fill(program, &self.worm.spiked, t);
        (before, self.scratch.w0)
    }

    /// The theory run beside a simulation of step `dt`: sub-steps of
    /// 1/500 of the program's time scale, or of dt/8 where that is longer.
    /// At dt = 1e-3 and the book's gaits the first rule holds (4 sub-steps
    /// per step, as before); at dt = 1/60 the second (8 instead of 59).
    /// Measured at dt = 1/60 over 20 periods of Example 2.21, the theory's
    /// mean speed moves by 4.2e-6 (kinematic: 0.3000013 against the exact
    /// 0.3) and 3.8e-5 (its skidding load) relative to sub-steps of dt/30,
    /// both far below the simulation's own error at that dt (1.2e-3 and
    /// 2.2e-2, README "Accuracy"); a herd's step costs ~15 % less.
    pub fn beside_steps_of(mut self, dt: f64) -> Self {
        self.max_substep = self.max_substep.max(dt / SUBSTEPS_PER_SIMULATION_STEP);
        self
    }

    /// Replaces the link program from now on (a controller changed the
    /// gait, an agent commanded new rates; the lengths it prescribes must
    /// be continuous at the change). The rates may jump there: the worm
    /// crosses the change as it crosses a break of one program (the spikes
    /// take the jump's impulse, or the worm skids on). The new program is
    /// sub-stepped: nothing has proved it never skids.
    pub fn set_program(&mut self, program: Arc<dyn LinkProgram>) {
        let t = self.state.t;
        let before = self.state.kinematics.w0;
        self.program = program;
        self.never_skids = false;
        let kinematics = &mut self.state.kinematics;
        kinematics.fill(self.program.as_ref(), &self.worm.spiked, t);
        let after = kinematics.w0;
        self.pending_impulse += self.jump(before, after);
        self.state.sigma = self.state.kinematics.sigma(&self.worm, self.state.head);
    }

    /// Whether a sub-step solves a piece between the program's breaks
    /// exactly: σ is constant there (constant rates on a straight terrain)
    /// and, without drag, w is linear in time, which the head's trapezoid
    /// integrates exactly.
    fn exact_pieces(&self) -> bool {
        self.program.rates_constant_between_breaks()
            && self.worm.terrain.is_none()
            && self.worm.drag == 0.0
    }

    /// The link program it follows.
    pub fn program(&self) -> &Arc<dyn LinkProgram> {
        &self.program
    }

    /// The worm the theory describes.
    pub fn worm(&self) -> &WormModel {
        &self.worm
    }

    /// The current state.
    pub fn state(&self) -> &TheoryState {
        &self.state
    }

    /// Advances the theory by `dt`, in sub-steps of at most 1/500 of the program's time scale (longer beside a coarse simulation, see [`Self::beside_steps_of`]) that
    /// never straddle a break point of the program (see [`LinkProgram::next_break`]).
    pub fn advance(&mut self, dt: f64) {
        let start = self.state.t;
        if self.never_skids && start >= self.program.periodic_from() {
            self.advance_in_closed_form(dt);
            return;
        }
        let end = start + dt;
        let pending = std::mem::take(&mut self.pending_impulse);
        let mut acc = Accumulator {
            middle: start + 0.5 * dt,
            impulse: pending,
            first_half_impulse: pending,
            ..Accumulator::default()
        };
        let mut t = start;
        while t < end {
            let brk = self.program.next_break(t);
            let segment_end = brk.min(end);
            // At least two, so that each half of the interval has its own λ*.
            let substeps = match self.exact_pieces() {
                true => 2.0,
                false => ((segment_end - t) / self.max_substep).ceil().max(2.0),
            };
            let h = (segment_end - t) / substeps;
            for k in 0..substeps as usize {
                self.substep(t + k as f64 * h, h, &mut acc);
            }
            t = segment_end;
            if brk <= end {
                self.cross_break(brk, &mut acc);
            }
        }
        self.state.t = end;
        self.state
            .kinematics
            .fill(self.program.as_ref(), &self.worm.spiked, end);
        self.state.sigma = self.state.kinematics.sigma(&self.worm, self.state.head);
        self.state.lambda_star = acc.impulse / dt;
        let mean = |impulse: f64, time: f64| {
            if time > 1e-9 * dt {
                impulse / time
            } else {
                acc.impulse / dt
            }
        };
        self.state.lambda_star_halves = (
            mean(acc.first_half_impulse, acc.first_half_time),
            mean(
                acc.impulse - acc.first_half_impulse,
                dt - acc.first_half_time,
            ),
        );
        self.state.skid_fraction = acc.skidding / dt;
    }

    /// One sub-step [t0, t0 + h]: m ẇ + k0 w = −σ solved exactly with σ frozen
    /// at the midpoint, w(h) = a w(0) − φ σ with a = e^{−k0 h/m},
    /// φ = (1 − a)/k0 (→ h/m), then the projection w ≥ 0 (mode (b) takes the rest).
    fn substep(&mut self, t0: f64, h: f64, acc: &mut Accumulator) {
        let (m, k0) = (self.worm.mass, self.worm.drag);
        let decay = (-k0 * h / m).exp();
        let gain = if k0 * h / m < 1e-9 {
            h / m
        } else {
            -(-k0 * h / m).exp_m1() / k0
        };
        self.scratch
            .fill(self.program.as_ref(), &self.worm.spiked, t0 + 0.5 * h);
        let w0 = self.state.w;
        // The head at the sub-step's midpoint, for a σ that depends on position.
        let head = self.state.head + 0.5 * h * (self.scratch.v0 + w0);
        let sigma = self.scratch.sigma(&self.worm, head);
        let free = decay * w0 - gain * sigma;
        // Time spent skidding in this sub-step: all of it, or until w reaches 0
        // (w0 e^{−cτ} = (σ/k0)(1 − e^{−cτ}), c = k0/m; τ = m w0/σ as k0 → 0).
        let skid = if free > 0.0 {
            h
        } else if w0 <= 0.0 {
            0.0
        } else if k0 * w0 < 1e-9 * sigma {
            m * w0 / sigma
        } else {
            (m / k0) * (k0 * w0 / sigma).ln_1p()
        };
        let w1 = free.max(0.0);
        acc.skidding += skid;
        // Mode (b) for the rest of the sub-step: λ* = σ.
        acc.impulse += sigma * (h - skid);
        // Sub-step midpoints sit on either side of the interval's middle (or,
        // with an odd count, one on it): a rounding-proof test.
        if t0 + 0.5 * h < acc.middle - 1e-9 * h {
            acc.first_half_impulse = acc.impulse;
            acc.first_half_time += h;
        }
        self.state.head += h * self.scratch.v0 + 0.5 * skid * (w0 + w1);
        self.state.w = w1;
    }

    /// [`Self::advance`] with w ≡ 0, piece by piece between the program's
    /// breaks (see [`Self::closed_form_without_skidding`]): two evaluations
    /// of the program a step, one more at a break.
    fn advance_in_closed_form(&mut self, dt: f64) {
        let start = self.state.t;
        let end = start + dt;
        let mut acc = Accumulator {
            middle: start + 0.5 * dt,
            ..Accumulator::default()
        };
        let mut a = start;
        loop {
            let brk = self.program.next_break(a);
            let b = brk.min(end);
            let w0_before = (brk <= end).then(|| self.w0_left_of(brk));
            let program = self.program.as_ref();
            self.piece_end.fill(program, &self.worm.spiked, b);
            let w0_before = w0_before.unwrap_or(self.piece_end.w0);
            self.closed_form_piece(a, b, w0_before, &mut acc);
            if brk <= end {
                // W_0 rises at the break (never falls, see above): an impulse.
                acc.impulse += self.worm.mass * (self.piece_end.w0 - w0_before);
                if brk < acc.middle {
                    acc.first_half_impulse = acc.impulse;
                }
            }
            std::mem::swap(&mut self.state.kinematics, &mut self.piece_end);
            if b >= end {
                break;
            }
            a = b;
        }
        self.state.t = end;
        self.state.sigma = self.state.kinematics.sigma(&self.worm, self.state.head);
        self.state.lambda_star = acc.impulse / dt;
        let second = acc.impulse - acc.first_half_impulse;
        self.state.lambda_star_halves = (acc.first_half_impulse / (0.5 * dt), second / (0.5 * dt));
        self.state.skid_fraction = 0.0;
    }

    /// W_0(t⁻), the left limit at a break `t`.
    fn w0_left_of(&mut self, t: f64) -> f64 {
        let left = t - BREAK_OFFSET * self.program.period();
        self.scratch
            .fill(self.program.as_ref(), &self.worm.spiked, left);
        self.scratch.w0
    }

    /// One piece [a, b] without a break inside, from the kinematics at a⁺
    /// (`state.kinematics`) to those at b (`piece_end`, W_0(b⁻) =
    /// `w0_before`): the head's move and the spikes' impulse, and the first
    /// half's share of it where the step's middle falls inside.
    fn closed_form_piece(&mut self, a: f64, b: f64, w0_before: f64, acc: &mut Accumulator) {
        let middle = acc.middle;
        let inside = a < middle && middle < b;
        let inner = if inside { middle } else { 0.5 * (a + b) };
        self.scratch
            .fill(self.program.as_ref(), &self.worm.spiked, inner);
        // The resting set inside the piece (at its ends all rates may tie).
        let kappa = self.scratch.resting.iter().position(|&r| r).unwrap_or(0);
        let (worm, from) = (&self.worm, &self.state.kinematics);
        let impulse = |to: &KinematicState, w0_to: f64, length: f64| {
            let moved = to.s[kappa] - from.s[kappa];
            let rigid = moved - (mean(&to.s) - mean(&from.s));
            worm.mass * (w0_to - from.w0) + worm.drag * rigid + worm.mean_load() * length
        };
        let piece = impulse(&self.piece_end, w0_before, b - a);
        if inside {
            acc.first_half_impulse =
                acc.impulse + impulse(&self.scratch, self.scratch.w0, middle - a);
        } else if b <= middle {
            acc.first_half_impulse = acc.impulse + piece;
        }
        acc.impulse += piece;
        self.state.head += self.piece_end.s[kappa] - from.s[kappa];
    }

    /// A break point at `t`: if W_0 jumps there, v* = W_0 + w cannot jump down
    /// (nothing pulls the worm back), so w takes up a fall of W_0; a rise is an
    /// impulse of the spikes: w ← max(0, w + W_0(t⁻) − W_0(t⁺)).
    fn cross_break(&mut self, t: f64, acc: &mut Accumulator) {
        let left = t - BREAK_OFFSET * self.program.period();
        self.scratch
            .fill(self.program.as_ref(), &self.worm.spiked, left);
        let before = self.scratch.w0;
        self.scratch
            .fill(self.program.as_ref(), &self.worm.spiked, t);
        let after = self.scratch.w0;
        acc.impulse += self.jump(before, after);
        if t < acc.middle {
            acc.first_half_impulse = acc.impulse;
        }
    }

    /// W_0 jumps from `before` to `after`: the worm keeps its velocity
    /// where it can (w takes the fall, w ≥ 0) and the spikes take the
    /// rest, impulsively. Returns that impulse.
    fn jump(&mut self, before: f64, after: f64) -> f64 {
        let w = (self.state.w + before - after).max(0.0);
        let impulse = self.worm.mass * (after - before + w - self.state.w);
        self.state.w = w;
        impulse
    }

    /// Positions x_i = x_0 − S_i of all points.
    pub fn positions(&self) -> Vec<f64> {
        let mut x = Vec::new();
        self.positions_into(&mut x);
        x
    }

    /// [`Self::positions`] into `x` (its allocation kept).
    pub fn positions_into(&self, x: &mut Vec<f64>) {
        let s = &self.state.kinematics.s;
        refill(x, s.iter().map(|si| self.state.head - si));
    }

    /// Velocities ẋ_i = V_0 + w − Ṡ_i of all points.
    pub fn velocities(&self) -> Vec<f64> {
        let mut v = Vec::new();
        self.velocities_into(&mut v);
        v
    }

    /// [`Self::velocities`] into `v` (its allocation kept).
    pub fn velocities_into(&self, v: &mut Vec<f64>) {
        let k = &self.state.kinematics;
        refill(v, k.s_rate.iter().map(|r| k.v0 + self.state.w - r));
    }

    /// Centre-of-mass position x* = x_0 − S̄.
    pub fn centre_of_mass(&self) -> f64 {
        self.state.head - mean(&self.state.kinematics.s)
    }

    /// Centre-of-mass velocity ẋ* = V_0 + w − mean(Ṡ).
    pub fn centre_velocity(&self) -> f64 {
        let k = &self.state.kinematics;
        k.v0 + self.state.w - mean(&k.s_rate)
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
