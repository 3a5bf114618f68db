//! A constructed gait whose gear a and stroke ε change from cycle to cycle
//! (HILLY, spec 02 §2.4–§2.5; `GearSchedule`). Every link is back at l0
//! at the end of a cycle (Σ_k r_j(k) = 0, spec 02 §2.3) and the sin² bumps
//! have zero rate there, so the link lengths and rates stay continuous
//! across a change.

use super::constructed::{ConstructedGait, Wave};
use crate::theory::thresholds::ConstructedGaitData;
use crate::theory::{LinkProgram, LinkState};

/// The cycles decided so far; a time past the last one repeats it.
#[derive(Clone, Debug, PartialEq)]
pub struct ShiftingGait {
    base: ConstructedGaitData,
    /// The first cycle's A_1.
    first_mode: Vec<usize>,
    wave: Wave,
    /// Cycle k runs over [k T, (k + 1) T).
    cycles: Vec<ConstructedGait>,
}

impl ShiftingGait {
    /// The gait that runs `first` (its a, A_1 and ε) until a cycle is decided.
    pub fn new(first: ConstructedGait) -> Self {
        Self {
            base: *first.data(),
            first_mode: first.first_mode().to_vec(),
            wave: first.wave(),
            cycles: vec![first],
        }
    }

    /// The first cycle's A_1.
    pub fn first_mode(&self) -> &[usize] {
        &self.first_mode
    }

    /// The gait with its cycle `k` set to the gear of first mode
    /// `first_mode` (a = its size) at stroke `amplitude` (0: the worm
    /// rests), replacing any decision for it and filling skipped cycles
    /// with the last gait.
    pub fn with_cycle(&self, k: usize, first_mode: Vec<usize>, amplitude: f64) -> Self {
        let mut next = self.clone();
        let data = ConstructedGaitData {
            resting: first_mode.len(),
            amplitude,
            ..self.base
        };
        next.cycles.truncate(k);
        while next.cycles.len() < k {
            let last = next.cycles[next.cycles.len() - 1].clone();
            next.cycles.push(last);
        }
        next.cycles.push(ConstructedGait::with_first_mode(
            data, self.wave, first_mode,
        ));
        next
    }

    /// Cycles decided so far.
    pub fn cycle_count(&self) -> usize {
        self.cycles.len()
    }

    /// The first cycle's parameters.
    pub fn base(&self) -> &ConstructedGaitData {
        &self.base
    }

    /// The cycle a time falls in, and the time since its start.
    fn cycle_at(&self, t: f64) -> (&ConstructedGait, f64) {
        let period = self.base.period;
        let k = ((t / period).floor().max(0.0) as usize).min(self.cycles.len() - 1);
        (&self.cycles[k], t - k as f64 * period)
    }

    /// The range a link can sweep: the first cycle's at its stroke, the
    /// largest, as throttling only lowers it (a ≥ 1 keeps it within ±ε l0).
    pub fn length_range(&self, j: usize) -> (f64, f64) {
        self.cycles
            .iter()
            .map(|c| c.length_range(j))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, b)| {
                (lo.min(a), hi.max(b))
            })
    }
}

impl LinkProgram for ShiftingGait {
    fn link_count(&self) -> usize {
        self.base.points - 1
    }

    fn link(&self, j: usize, t: f64) -> LinkState {
        let (gait, local) = self.cycle_at(t);
        gait.link(j, local)
    }

    fn links(&self, t: f64, out: &mut Vec<LinkState>) {
        let (gait, local) = self.cycle_at(t);
        gait.links(local, out)
    }

    /// The gait steps of every cycle sit on the same grid k T/N.
    fn next_break(&self, t: f64) -> f64 {
        self.cycles[0].next_break(t)
    }

    fn period(&self) -> f64 {
        self.base.period
    }
}
