//! The worm as a continuum under a strain wave (spec 02 §1, model cards M1
//! and M2), in the kinematical theory (w = 0, Theorem 3).
//!
//! A material point ξ sits s(ξ, t) = ξ + ∫_0^ξ ε behind the head (2.69); the
//! head moves at V0(t) = max_{ξ∈K} s_{,t}(ξ, t) (2.70), the centre of mass at
//! W0 = V0 − Ṡ with S = (1/l0) ∫ s dξ (2.72)–(2.73), and the motion needs no
//! skidding while σ = ρ0 Ẇ0 + k0 W0 + Γ ≥ 0 (2.80, Theorem 3). The spike set
//! K is a list of material points (the spiked cell centres of the earthworm
//! model, or any K of §1.7) or the whole body (§1.6).
//!
//! This works on the strain field itself, with no link program and no
//! mass points: the discrete theory and the simulation of the same worm are
//! checked against it, and converge to it as cells are added. It reads the
//! field through [`StrainField`], which the gait layer's strain-wave gaits
//! implement, so the theory names no gait (the layers of [`crate`]).

/// What the continuum theory reads of a strain wave ε(ξ, t) (spec 02
/// §1.5), as [`LinkProgram`](super::LinkProgram) is what the discrete
/// theory reads of a gait: the lag rate s_{,t} at any material point and
/// where it may have its extrema.
pub trait StrainField {
    /// Reference body length l0.
    fn body_length(&self) -> f64;

    /// One run T: the wave enters, crosses (and with a reflection comes
    /// back) and leaves; the body is relaxed again at its end.
    fn run_time(&self) -> f64;

    /// |ε̂| c, the crest's strain times the phase speed: the scale of the
    /// speeds the wave causes, to which the mean speed's integral is held.
    fn speed_scale(&self) -> f64;

    /// s_{,t}(ξ, t) = ∫_0^ξ ε_{,t} dη: how fast material point ξ falls
    /// behind the head (spec 02 §1.5), exact.
    fn lag_rate(&self, xi: f64, t: f64) -> f64;

    /// The material points inside the body where some component of the
    /// strain starts, ends or crests at time `t`, sorted, and how many
    /// components overlap the body. Between them each component is monotone.
    fn landmarks(&self, t: f64) -> (Vec<f64>, usize);
}

/// Where the spikes are.
#[derive(Clone, Debug, PartialEq)]
pub enum SpikeSet {
    /// Material points ξ ∈ [0, l0].
    Points(Vec<f64>),
    /// K = [0, l0].
    Dense,
}

/// The continuum's mechanical data per unit reference length (spec 02 §1.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// ρ0.
    pub density: f64,
    /// k0.
    pub drag: f64,
    /// Γ (> 0 opposes forward motion).
    pub load: f64,
}

/// What the continuum theory says about one run of the wave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunPrediction {
    /// v̄ = (1/T) ∫_0^T V0 dt.
    pub mean_speed: f64,
    /// max V0 over the run.
    pub peak_head_speed: f64,
    /// V0 at t = k T/8, k = 0..=8: the head speed's course over a run.
    pub head_speeds: [f64; 9],
    /// The range of W0 over the run.
    pub com_speed_range: (f64, f64),
    /// min σ over the run with the medium's load.
    pub sigma_min: f64,
    /// The smallest Γ with σ ≥ 0 throughout: max of −(ρ0 Ẇ0 + k0 W0).
    pub load_needed: f64,
}

/// Samples per run for the extrema of V0, W0 and σ.
const SCAN_SAMPLES: usize = 20_000;
/// Relative tolerance of the adaptive integral of V0.
const MEAN_TOLERANCE: f64 = 1e-12;
/// Grid on which V0 is searched while waves overlap (the reflection).
const OVERLAP_GRID: usize = 2048;

/// The continuum theory of one wave on one spike set.
pub struct Continuum<'a> {
    wave: &'a dyn StrainField,
    spikes: SpikeSet,
}

impl<'a> Continuum<'a> {
    /// The theory of `wave` on the spike set `spikes`.
    pub fn new(wave: &'a dyn StrainField, spikes: SpikeSet) -> Self {
        Self { wave, spikes }
    }

    /// s_{,t}(ξ, t): how fast ξ falls behind the head.
    fn lag_rate(&self, xi: f64, t: f64) -> f64 {
        if xi <= 0.0 {
            return 0.0;
        }
        self.wave.lag_rate(xi, t)
    }

    /// V0(t) = max_{ξ∈K} s_{,t}(ξ, t) (2.70): the head speed with w = 0.
    pub fn head_speed(&self, t: f64) -> f64 {
        match &self.spikes {
            SpikeSet::Points(points) => points
                .iter()
                .map(|&xi| self.lag_rate(xi, t))
                .fold(f64::NEG_INFINITY, f64::max),
            SpikeSet::Dense => self.dense_head_speed(t),
        }
    }

    /// The max over the whole body: exact at the landmarks while a single
    /// wave is in the body (each component is monotone between them); while
    /// the incident and the reflected wave overlap, also on a grid refined
    /// by golden-section search around its best point.
    fn dense_head_speed(&self, t: f64) -> f64 {
        let l0 = self.wave.body_length();
        let (mut candidates, active) = self.wave.landmarks(t);
        candidates.extend([0.0, l0]);
        let best =
            |c: &[f64]| {
                c.iter().map(|&xi| (xi, self.lag_rate(xi, t))).fold(
                    (0.0, f64::NEG_INFINITY),
                    |a, b| if b.1 > a.1 { b } else { a },
                )
            };
        let (_, exact) = best(&candidates);
        if active < 2 {
            return exact;
        }
        let h = l0 / OVERLAP_GRID as f64;
        let grid: Vec<f64> = (0..=OVERLAP_GRID).map(|k| k as f64 * h).collect();
        let (xi, _) = best(&grid);
        let refined = golden_max(|x| self.lag_rate(x, t), (xi - h).max(0.0), (xi + h).min(l0));
        exact.max(refined)
    }

    /// Ṡ(t) = (1/l0) ∫_0^{l0} s_{,t} dξ, by Gauss–Legendre on the pieces
    /// between the landmarks, where the integrand is smooth.
    fn mean_lag_rate(&self, t: f64) -> f64 {
        let l0 = self.wave.body_length();
        let (mut cuts, _) = self.wave.landmarks(t);
        cuts.insert(0, 0.0);
        cuts.push(l0);
        let total: f64 = cuts
            .windows(2)
            .map(|piece| gauss(|xi| self.lag_rate(xi, t), piece[0], piece[1]))
            .sum();
        total / l0
    }

    /// W0(t) = V0 − Ṡ (2.79): the centre of mass's speed with w = 0.
    pub fn com_speed(&self, t: f64) -> f64 {
        self.speeds(t).1
    }

    /// (V0, W0) at `t`, V0 evaluated once.
    fn speeds(&self, t: f64) -> (f64, f64) {
        let v0 = self.head_speed(t);
        (v0, v0 - self.mean_lag_rate(t))
    }

    /// v̄ over one run (§1.5): the head's and the centre of mass's, since the
    /// body is relaxed again when the run ends.
    pub fn mean_speed(&self) -> f64 {
        let run = self.wave.run_time();
        let scale = self.wave.speed_scale() * run;
        adaptive_simpson(&|t| self.head_speed(t), 0.0, run, MEAN_TOLERANCE * scale) / run
    }

    /// The run's mean speed, speed ranges and feasibility (Theorem 3).
    pub fn predict(&self, medium: Medium) -> RunPrediction {
        let run = self.wave.run_time();
        let h = run / SCAN_SAMPLES as f64;
        let mut peak = f64::NEG_INFINITY;
        let mut range = (f64::INFINITY, f64::NEG_INFINITY);
        let mut needed = f64::NEG_INFINITY;
        let (mut head, mut before) = self.speeds(0.0);
        for k in 0..SCAN_SAMPLES {
            let t = k as f64 * h;
            let (next_head, after) = self.speeds(t + h);
            // The right derivative over one sample: W0 is only D¹.
            let push = medium.density * (after - before) / h + medium.drag * before;
            peak = peak.max(head);
            head = next_head;
            range = (range.0.min(before), range.1.max(before));
            needed = needed.max(-push);
            before = after;
        }
        RunPrediction {
            mean_speed: self.mean_speed(),
            peak_head_speed: peak,
            head_speeds: std::array::from_fn(|k| self.head_speed(run * k as f64 / 8.0)),
            com_speed_range: range,
            sigma_min: medium.load - needed,
            load_needed: needed.max(0.0),
        }
    }
}

/// ∫_a^b f by 8 panels of 5-point Gauss–Legendre.
fn gauss(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const NODES: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683,
        0.538_469_310_105_683,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
        0.236_926_885_056_189,
    ];
    const PANELS: usize = 8;
    let width = (b - a) / PANELS as f64;
    (0..PANELS)
        .map(|p| {
            let mid = a + (p as f64 + 0.5) * width;
            NODES
                .iter()
                .zip(WEIGHTS)
                .map(|(x, w)| w * f(mid + 0.5 * width * x))
                .sum::<f64>()
                * 0.5
                * width
        })
        .sum()
}

/// ∫_a^b f by adaptive Simpson to the absolute tolerance `tol`, from 64
/// panels (so that a profile cannot hide between three first samples): V0
/// has kinks where the resting spike changes, which the bisection isolates.
fn adaptive_simpson(f: &impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    const PANELS: usize = 64;
    let width = (b - a) / PANELS as f64;
    (0..PANELS)
        .map(|p| {
            let (l, r) = (a + p as f64 * width, a + (p + 1) as f64 * width);
            let m = 0.5 * (l + r);
            let (fl, fm, fr) = (f(l), f(m), f(r));
            let whole = width / 6.0 * (fl + 4.0 * fm + fr);
            simpson_step(f, (l, fl), (m, fm), (r, fr), whole, tol / PANELS as f64, 40)
        })
        .sum()
}

fn simpson_step(
    f: &impl Fn(f64) -> f64,
    (a, fa): (f64, f64),
    (m, fm): (f64, f64),
    (b, fb): (f64, f64),
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let error = left + right - whole;
    if depth == 0 || error.abs() <= 15.0 * tol {
        return left + right + error / 15.0;
    }
    simpson_step(f, (a, fa), (lm, flm), (m, fm), left, 0.5 * tol, depth - 1)
        + simpson_step(f, (m, fm), (rm, frm), (b, fb), right, 0.5 * tol, depth - 1)
}

/// The maximiser's value of a unimodal f on [a, b], by golden-section search.
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    for _ in 0..60 {
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - ratio * (b - a);
        d = a + ratio * (b - a);
    }
    f(0.5 * (a + b))
}
