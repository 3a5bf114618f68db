//! The gait construction algorithm (spec 01 §4.4, Assumption 2.20, Example 2.21).
//!
//! A T-periodic cycle of N steps of length T/N; in step k the mode A_k is
//! the first mode A_1 shifted by k − 1 along the wave. A_1 is the block
//! {0, …, a − 1} unless given (spec 03 §6.2, the book's Program 2: any a
//! points, gaps allowed, such as gait 2's {0, 2} of §4.4). The algorithm turns each mode
//! into symbolic rates r_j(k) ∈ {−1, 0, 1} (steps 1–3 of the algorithm) and
//! smooths them into bumps that integrate to exactly ε l0 per step (step 4,
//! (2.44)/(2.45)).

use crate::theory::thresholds::{Bump, ConstructedGaitData};
use crate::theory::{LinkProgram, LinkState};
use std::f64::consts::PI;

/// Direction in which the block of resting points travels along the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wave {
    /// A_k = {k−1, …, k+a−2} mod N (Example 2.21): a contraction wave head → tail.
    HeadToTail,
    /// The reversed cycle of Exercise 2.24(a): A_k = {1−k, …, a−k} mod N.
    TailToHead,
}

/// A constructed gait: N points, a resting, wave direction, stroke ε l0, period T.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstructedGait {
    data: ConstructedGaitData,
    /// A_1, the resting points of the first step, sorted.
    first_mode: Vec<usize>,
    /// Where the resting set travels.
    wave: Wave,
    /// `rates[k][j]` = r_{j+1}(k+1), the symbolic rate of link j+1 in step k+1.
    rates: Vec<Vec<i8>>,
    /// `before[k][j]` = Σ_{k' < k+1} r_{j+1}(k'): the link's offset (in ε l0) when step k+1 starts.
    before: Vec<Vec<i8>>,
}

impl ConstructedGait {
    /// Builds the gait whose first mode is the block {0, …, a − 1}. The
    /// caller guarantees 2 ≤ N and 1 ≤ a ≤ N − 1 (the scene validates it).
    pub fn new(data: ConstructedGaitData, wave: Wave) -> Self {
        Self::with_first_mode(data, wave, (0..data.resting).collect())
    }

    /// Builds the gait whose first mode is `first_mode`: a distinct points
    /// below N (the scene validates it), in any order.
    pub fn with_first_mode(
        data: ConstructedGaitData,
        wave: Wave,
        mut first_mode: Vec<usize>,
    ) -> Self {
        first_mode.sort_unstable();
        let n = data.points;
        let rates: Vec<Vec<i8>> = (0..n)
            .map(|k| symbolic_rates(&mode(n, &first_mode, k, wave)))
            .collect();
        let mut before = vec![vec![0i8; n - 1]; n];
        for k in 1..n {
            for j in 0..n - 1 {
                before[k][j] = before[k - 1][j] + rates[k - 1][j];
            }
        }
        Self {
            data,
            first_mode,
            wave,
            rates,
            before,
        }
    }

    /// A_1, sorted.
    pub fn first_mode(&self) -> &[usize] {
        &self.first_mode
    }

    /// Where the resting set travels.
    pub fn wave(&self) -> Wave {
        self.wave
    }

    /// The parameters of the gait.
    pub fn data(&self) -> &ConstructedGaitData {
        &self.data
    }

    /// The mode A_k (0-based step `k`) as a membership mask over the N points.
    pub fn mode(&self, k: usize) -> Vec<bool> {
        mode(self.data.points, &self.first_mode, k, self.wave)
    }

    /// The symbolic rate table r_j(k): `rates()[k][j]` for step k+1, link j+1.
    pub fn rates(&self) -> &[Vec<i8>] {
        &self.rates
    }

    /// The range [min, max] of link `j` (0-based) over a period; the bumps are
    /// monotone, so the extremes sit at step boundaries.
    pub fn length_range(&self, j: usize) -> (f64, f64) {
        let offsets = self.before.iter().map(|b| b[j]);
        let (lo, hi) = offsets.fold((0i8, 0i8), |(lo, hi), o| (lo.min(o), hi.max(o)));
        let scale = self.data.amplitude * self.data.rest_length;
        (
            self.data.rest_length + scale * lo as f64,
            self.data.rest_length + scale * hi as f64,
        )
    }
}

/// A_k for 0-based step k: A_1 shifted by k along the wave, z ↦ z + 1 mod N
/// head → tail, z ↦ z − 1 mod N tail → head (Program 2's cyc_hr, cyc_rh).
fn mode(n: usize, first_mode: &[usize], k: usize, wave: Wave) -> Vec<bool> {
    let shift = match wave {
        Wave::HeadToTail => k % n,
        Wave::TailToHead => (n - k % n) % n,
    };
    let mut resting = vec![false; n];
    for z in first_mode {
        resting[(z + shift) % n] = true;
    }
    resting
}

/// Steps 1–3 of the construction algorithm (spec 01 §4.4) for one mode.
fn symbolic_rates(resting: &[bool]) -> Vec<i8> {
    let v0: i8 = if resting[0] { 0 } else { 1 };
    let s_rate: Vec<i8> = (0..resting.len())
        .map(|i| match i {
            0 => 0,
            _ if resting[i] => v0,
            _ => v0 - 1,
        })
        .collect();
    s_rate.windows(2).map(|w| w[1] - w[0]).collect()
}

impl LinkProgram for ConstructedGait {
    fn link_count(&self) -> usize {
        self.data.points - 1
    }

    fn link(&self, j: usize, t: f64) -> LinkState {
        let bump = self.bump_at(t);
        self.link_in(j, &bump)
    }

    fn links(&self, t: f64, out: &mut Vec<LinkState>) {
        let bump = self.bump_at(t);
        out.clear();
        out.extend((0..self.data.points - 1).map(|j| self.link_in(j, &bump)));
    }

    /// Gait-step boundaries k T/N: the bumps' second derivative jumps there (D¹ even the first).
    fn next_break(&self, t: f64) -> f64 {
        let step = self.data.period / self.data.points as f64;
        let next = ((t / step).floor() + 1.0) * step;
        // Guard against t sitting a rounding error below a boundary it has reached.
        if next - t > 1e-12 * step {
            next
        } else {
            next + step
        }
    }

    fn period(&self) -> f64 {
        self.data.period
    }

    /// In gait step k the same block of points rests throughout (spec 01
    /// §4.4): the steps' boundaries are the breaks.
    fn resting_fixed_between_breaks(&self) -> bool {
        true
    }
}

/// Where in the cycle a time falls: step k, and the integrated bump B(θ) ∈ [0, 1]
/// with its first two time derivatives (per unit stroke).
struct BumpState {
    step: usize,
    value: f64,
    rate: f64,
    accel: f64,
}

impl ConstructedGait {
    fn bump_at(&self, t: f64) -> BumpState {
        let n = self.data.points as f64;
        let step_time = self.data.period / n;
        let phase = (t / self.data.period).rem_euclid(1.0) * n;
        let k = (phase.floor() as usize).min(self.data.points - 1);
        let theta = phase - k as f64;
        // Integrated bump B(θ) and its derivatives in θ (spec 01 §4.4 (d)).
        let (b, db, ddb) = match self.data.bump {
            Bump::D2 => {
                let (s, c) = (2.0 * PI * theta).sin_cos();
                (theta - s / (2.0 * PI), 1.0 - c, 2.0 * PI * s)
            }
            Bump::D1 => {
                let (s, c) = (PI * theta).sin_cos();
                ((1.0 - c) / 2.0, PI / 2.0 * s, PI * PI / 2.0 * c)
            }
        };
        BumpState {
            step: k,
            value: b,
            rate: db / step_time,
            accel: ddb / (step_time * step_time),
        }
    }

    fn link_in(&self, j: usize, bump: &BumpState) -> LinkState {
        let stroke = self.data.amplitude * self.data.rest_length;
        let r = self.rates[bump.step][j] as f64;
        LinkState {
            length: self.data.rest_length
                + stroke * (self.before[bump.step][j] as f64 + r * bump.value),
            rate: stroke * r * bump.rate,
            accel: stroke * r * bump.accel,
        }
    }
}
