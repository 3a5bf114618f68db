//! What a λ-tracking run is judged by (spec 03 §10's tables): the gain at
//! the end and its range over the last periods (k oscillates with the gait
//! in steady state), the error's peak and its maximum after the transient,
//! the share of time outside the λ-tube, and u against u_mimic.

use serde::Serialize;

use crate::control::{FeedbackSample, error_norm};

/// Share of the run, at its end, that counts as steady state: the spec's
/// tables judge [40, 50] of a 50-unit run and [8, 10] of a 10-unit one.
const STEADY_SHARE: f64 = 0.2;

/// Link rates below which u_mimic's comparison skips an instant: u_mimic
/// jumps by 2Γ where l̇ changes sign (spec 03 §10 V7: |l̇| > 0.05).
const MIMIC_RATE_FLOOR: f64 = 0.05;

/// One side's loop, sampled every step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FeedbackHistory {
    /// t of each sample.
    pub t: Vec<f64>,
    /// k.
    pub gain: Vec<f64>,
    /// ‖e‖.
    pub error: Vec<f64>,
    /// u_j.
    pub inputs: Vec<Vec<f64>>,
}

impl FeedbackHistory {
    /// Adds the loop's state at `t`.
    pub fn push(&mut self, t: f64, sample: &FeedbackSample) {
        self.t.push(t);
        self.gain.push(sample.gain);
        self.error.push(error_norm(&sample.errors));
        self.inputs.push(sample.inputs.clone());
    }

    /// The judged window: the last [`STEADY_SHARE`] of the run in whole
    /// periods of `period`, at least one.
    pub fn window(&self, period: f64) -> (f64, f64) {
        let end = self.t.last().copied().unwrap_or(0.0);
        let periods = (STEADY_SHARE * end / period + 1e-9).floor().max(1.0);
        ((end - periods * period).max(0.0), end)
    }

    /// The summary over the window of `period`, with tolerance λ and, where
    /// it is defined, u_mimic(t) and L̇(t) of link 1.
    pub fn summary(
        &self,
        period: f64,
        tolerance: f64,
        mimic: Option<&dyn Fn(f64) -> (f64, f64)>,
    ) -> FeedbackSummary {
        let window = self.window(period);
        let inside: Vec<usize> = (0..self.t.len())
            .filter(|&k| self.t[k] > window.0 && self.t[k] <= window.1)
            .collect();
        let over = |values: &[f64], pick: fn(f64, f64) -> f64, start: f64| {
            inside.iter().map(|&k| values[k]).fold(start, pick)
        };
        let (peak_at, peak) =
            self.error
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (k, &e)| {
                    if e > best.1 { (k, e) } else { best }
                });
        let outside = inside
            .iter()
            .filter(|&&k| self.error[k] > tolerance)
            .count();
        let mimic_rms = mimic.map(|mimic| {
            let gaps: Vec<f64> = inside
                .iter()
                .filter_map(|&k| {
                    let (u_mimic, rate) = mimic(self.t[k]);
                    (rate.abs() > MIMIC_RATE_FLOOR).then(|| self.inputs[k][0] - u_mimic)
                })
                .collect();
            (gaps.iter().map(|g| g * g).sum::<f64>() / gaps.len().max(1) as f64).sqrt()
        });
        FeedbackSummary {
            gain: self.gain.last().copied().unwrap_or(f64::NAN),
            gain_range: [
                over(&self.gain, f64::min, f64::INFINITY),
                over(&self.gain, f64::max, f64::NEG_INFINITY),
            ],
            window: [window.0, window.1],
            max_error: over(&self.error, f64::max, 0.0),
            peak_error: peak,
            peak_error_at: self.t.get(peak_at).copied().unwrap_or(0.0),
            outside_share: outside as f64 / inside.len().max(1) as f64,
            mimic_rms,
        }
    }
}

/// `report.json`'s `worms[].sim.tracking` and `worms[].theory.tracking`.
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
