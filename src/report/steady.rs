//! The steady mean speed: the book's v∞ (Examples 3.15–3.17, Fig. 3.20) is
//! a limit, the mean over a period once the start-up transient has died
//! out. `mean_speed` averages every whole period after the first and so
//! keeps part of the transient; this is the mean over the last whole
//! periods only, with the window stated (docs/src/cli.md, "Steady state").
//!
//! The rule: walk back from the last whole period while each period's
//! mean speed lies within [`STEADY_TOLERANCE`] of the last one's (relative
//! to the larger of that speed and a floor for a worm held still). The
//! transient has died out if at least [`STEADY_PERIODS`] periods pass; the
//! window is those periods, the steady speed their mean. Otherwise there
//! is no steady state yet (a worm on a hill, a controller changing gears,
//! a run too short for its transient) and the report says `null`.

use serde::Serialize;

/// Largest difference between a window's period means and its last one,
/// relative to that speed: 1e-4 leaves the window's mean within 1e-4 of
/// the last period's, beyond the book's printed digits (0.816, 0.867).
pub const STEADY_TOLERANCE: f64 = 1e-4;

/// Fewest whole periods a steady window holds: one period agreeing with
/// itself says nothing.
pub const STEADY_PERIODS: usize = 2;

/// The steady mean speed and the window it was taken over.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Steady {
    /// Mean centre-of-mass speed over the window.
    pub speed: f64,
    /// [t0, t1]: whole periods, ending at the last whole period of the run.
    pub window: [f64; 2],
}

/// The steady state of periods of length `period` whose centre moved by
/// `moves[k]` in period k, the first starting at `start`, then
/// `repeats` more periods each moving as the last of `moves` (a theory
/// that found its periodic state and counts instead of integrating);
/// `floor` is the speed under which a worm counts as still.
pub fn steady(
    moves: &[f64],
    repeats: usize,
    start: f64,
    period: f64,
    floor: f64,
) -> Option<Steady> {
    let last = *moves.last()? / period;
    let allowed = STEADY_TOLERANCE * last.abs().max(floor);
    let within = |m: &f64| (m / period - last).abs() <= allowed;
    let agreeing = moves.iter().rev().take_while(|m| within(m)).count();
    let periods = agreeing + repeats;
    if periods < STEADY_PERIODS {
        return None;
    }
    let first = moves.len() - agreeing;
    let moved: f64 = moves[first..].iter().sum::<f64>() + repeats as f64 * moves[moves.len() - 1];
    let t0 = start + first as f64 * period;
    Some(Steady {
        speed: moved / (periods as f64 * period),
        window: [t0, t0 + periods as f64 * period],
    })
}

/// The moves of the periods between successive `marks` (positions at the
/// period boundaries).
pub fn moves(marks: impl Iterator<Item = f64>) -> Vec<f64> {
    let marks: Vec<f64> = marks.collect();
    marks.windows(2).map(|w| w[1] - w[0]).collect()
}
