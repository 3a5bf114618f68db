//! What a λ-tracking run is judged by (spec 03 §10's tables): the gain at
//! the end and its range over the last periods (k oscillates with the gait
//! in steady state), the error's peak and its maximum after the transient,
//! the share of time outside the λ-tube, and u against u_mimic. Folded in
//! step by step: a run of 10⁸ steps keeps a few numbers, not its history
//! (the recorder's samples hold that).

use serde::Serialize;

use crate::control::error_norm;
use crate::gait::MimicInput;
use crate::physics::WormMeasurement;
use crate::theory::{LinkProgram, WormTheory};

/// Share of the run, at its end, that counts as steady state: the spec's
/// tables judge [40, 50] of a 50-unit run and [8, 10] of a 10-unit one.
const STEADY_SHARE: f64 = 0.2;

/// Link rates below which u_mimic's comparison skips an instant: u_mimic
/// jumps by 2Γ where l̇ changes sign (spec 03 §10 V7: |l̇| > 0.05).
const MIMIC_RATE_FLOOR: f64 = 0.05;

/// The judged window of a run of `duration`: its last fifth
/// (`STEADY_SHARE`) in whole periods of `period`, at least one.
pub fn steady_window(duration: f64, period: f64) -> (f64, f64) {
    let periods = (STEADY_SHARE * duration / period + 1e-9).floor().max(1.0);
    ((duration - periods * period).max(0.0), duration)
}

/// One side's loop, folded in every step.
#[derive(Clone, Debug, PartialEq)]
pub struct FeedbackStats {
    window: (f64, f64),
    tolerance: f64,
    gain: f64,
    gain_range: (f64, f64),
    max_error: f64,
    peak: (f64, f64),
    in_window: u64,
    outside: u64,
    mimic_square_sum: f64,
    mimic_count: u64,
}

/// One step's state of a loop.
pub struct LoopState<'a> {
    /// t.
    pub t: f64,
    /// k.
    pub gain: f64,
    /// e_j.
    pub errors: &'a [f64],
    /// u_j.
    pub inputs: &'a [f64],
}

impl FeedbackStats {
    /// Judged over `window`, with tolerance λ; nothing folded in yet.
    pub fn new(window: (f64, f64), tolerance: f64) -> Self {
        Self {
            window,
            tolerance,
            gain: f64::NAN,
            gain_range: (f64::INFINITY, f64::NEG_INFINITY),
            max_error: 0.0,
            peak: (f64::NEG_INFINITY, 0.0),
            in_window: 0,
            outside: 0,
            mimic_square_sum: 0.0,
            mimic_count: 0,
        }
    }

    /// Folds in one step; `mimic` is (u_mimic, L̇) of link 1 at `state.t`
    /// where u_mimic exists.
    pub fn add(&mut self, state: &LoopState, mimic: Option<(f64, f64)>) {
        let error = error_norm(state.errors);
        self.gain = state.gain;
        if error > self.peak.0 {
            self.peak = (error, state.t);
        }
        if !(state.t > self.window.0 && state.t <= self.window.1) {
            return;
        }
        self.in_window += 1;
        self.outside += u64::from(error > self.tolerance);
        self.max_error = self.max_error.max(error);
        self.gain_range = (
            self.gain_range.0.min(state.gain),
            self.gain_range.1.max(state.gain),
        );
        if let (Some((u_mimic, rate)), Some(u)) = (mimic, state.inputs.first())
            && rate.abs() > MIMIC_RATE_FLOOR
        {
            self.mimic_square_sum += (u - u_mimic).powi(2);
            self.mimic_count += 1;
        }
    }

    /// The summary; `has_mimic` whether u_mimic was compared.
    pub fn summary(&self, has_mimic: bool) -> FeedbackSummary {
        FeedbackSummary {
            gain: self.gain,
            gain_range: [self.gain_range.0, self.gain_range.1],
            window: [self.window.0, self.window.1],
            max_error: self.max_error,
            peak_error: self.peak.0,
            peak_error_at: self.peak.1,
            outside_share: self.outside as f64 / self.in_window.max(1) as f64,
            mimic_rms: has_mimic
                .then(|| (self.mimic_square_sum / self.mimic_count.max(1) as f64).sqrt()),
        }
    }
}

/// Both loops of one worm (the simulation's, the reference's), and the
/// u_mimic they are compared with.
#[derive(Clone, Debug)]
pub struct TrackedLoops {
    /// The simulation's.
    pub sim: FeedbackStats,
    /// The reference's.
    pub reference: FeedbackStats,
    /// u_mimic(t), for an inch-worm.
    pub mimic: Option<MimicInput>,
}

impl TrackedLoops {
    /// Folds in both loops after a step ending at `t`.
    pub fn record(&mut self, t: f64, m: &WormMeasurement, theory: &WormTheory) {
        let mimic = self
            .mimic
            .as_ref()
            .map(|mimic| (mimic.at(0, t), mimic.gait.link(0, t).rate));
        if let Some(ours) = &m.feedback {
            let state = LoopState {
                t,
                gain: ours.gain,
                errors: &ours.errors,
                inputs: &ours.inputs,
            };
            self.sim.add(&state, mimic);
        }
        if let Some(theirs) = theory.closed_loop() {
            let state = LoopState {
                t,
                gain: theirs.gain(),
                errors: theirs.errors(),
                inputs: theirs.inputs(),
            };
            self.reference.add(&state, mimic);
        }
    }

    /// (sim, reference) summaries.
    pub fn summaries(&self) -> (FeedbackSummary, FeedbackSummary) {
        let has_mimic = self.mimic.is_some();
        (
            self.sim.summary(has_mimic),
            self.reference.summary(has_mimic),
        )
    }
}

/// `report.json`'s `worms[].sim.adaptive` and `worms[].theory.adaptive`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FeedbackSummary {
    /// k at the end.
    pub gain: f64,
    /// [min, max] of k over the window.
    pub gain_range: [f64; 2],
    /// The judged window: the last fifth of the run in whole gait periods.
    pub window: [f64; 2],
    /// The largest ‖e‖ in the window.
    pub max_error: f64,
    /// The largest ‖e‖ of the run (the transient's overshoot).
    pub peak_error: f64,
    /// When it was reached.
    pub peak_error_at: f64,
    /// The share of the window with ‖e‖ > λ.
    pub outside_share: f64,
    /// RMS of u_1 − u_mimic over the window where |L̇| > 0.05 (the
    /// inch-worm only; null elsewhere).
    pub mimic_rms: Option<f64>,
}

impl FeedbackSummary {
    /// One line of the summary table.
    pub fn line(&self) -> String {
        let mimic = self
            .mimic_rms
            .map_or(String::new(), |rms| format!(", RMS(u − u_mimic) {rms:.3}"));
        format!(
            "k(end) {:.2}, k {:.2}–{:.2}, max ‖e‖ {:.4}, outside λ {:.1} %, peak ‖e‖ {:.4} at t = {:.3}{mimic}",
            self.gain,
            self.gain_range[0],
            self.gain_range[1],
            self.max_error,
            100.0 * self.outside_share,
            self.peak_error,
            self.peak_error_at
        )
    }
}
