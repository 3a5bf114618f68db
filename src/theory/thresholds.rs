//! Closed-form feasibility bounds and speeds (spec 01 §4.3–§4.5), and a
//! numerical scan of σ over one period that gives the same bounds for any gait.

use super::kinematics::{KinematicState, WormModel};
use super::program::LinkProgram;

/// Bump shape of a constructed gait's link rates (spec 01 (2.44)/(2.45)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bump {
    /// |sin| bumps (2.44): rates D⁰, lengths D¹.
    D1,
    /// sin² bumps (2.45): rates D¹, lengths D².
    D2,
}

/// Data of a constructed gait with constant card A = a (Assumption 2.20).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstructedGaitData {
    /// N: mass points.
    pub points: usize,
    /// a: resting points per step.
    pub resting: usize,
    /// Relative stroke ε per step.
    pub amplitude: f64,
    /// Rest length l0.
    pub rest_length: f64,
    /// Period T.
    pub period: f64,
    /// Bump shape.
    pub bump: Bump,
}

impl ConstructedGaitData {
    fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.period
    }

    /// (σ − Γ*) ranges over [low, high] for mass m and drag k0 (spec 01 §4.4,
    /// (2.48) and its damped generalisation; D¹ from the footnote of (2.50)).
    fn sigma_swing(&self, mass: f64, drag: f64) -> (f64, f64) {
        let (n, a) = (self.points as f64, self.resting as f64);
        let w = self.omega();
        let stroke = self.amplitude * self.rest_length;
        match self.bump {
            Bump::D2 => {
                let half = stroke * w * (n - a) / (2.0 * std::f64::consts::PI);
                let root = ((mass * w * n).powi(2) + drag * drag).sqrt();
                (half * (drag - root), half * (drag + root))
            }
            Bump::D1 => {
                let amp = stroke * w * (n - a) / 4.0;
                let b = n * w / 2.0;
                (
                    -amp * mass * b,
                    amp * ((mass * b).powi(2) + drag * drag).sqrt(),
                )
            }
        }
    }

    /// Smallest Γ* with σ ≥ 0 throughout: the no-skid threshold (2.49).
    pub fn no_skid_load(&self, mass: f64, drag: f64) -> f64 {
        -self.sigma_swing(mass, drag).0
    }

    /// Smallest spike strength λ̂ with N σ ≤ a λ̂ throughout (2.50), at load Γ*.
    pub fn spike_strength_bound(&self, mass: f64, drag: f64, mean_load: f64) -> f64 {
        let high = mean_load + self.sigma_swing(mass, drag).1;
        self.points as f64 * high / self.resting as f64
    }

    /// Mean centre-of-mass speed of the kinematical theory, (N − a) ε l0 / T (2.53).
    pub fn mean_speed(&self) -> f64 {
        (self.points - self.resting) as f64 * self.amplitude * self.rest_length / self.period
    }
}

/// Maximal no-skid operation of a D² constructed gait with k0 = 0 (spec 01 (2.54)–(2.56)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaximalSpeed {
    /// ω at which σ_min = 0 exactly (2.54).
    pub omega: f64,
    /// The mean speed reached there (2.55).
    pub mean_speed: f64,
    /// Spike strength needed there, 2NΓ*/a (2.56).
    pub spike_strength: f64,
}

/// (2.54)–(2.56) for N points, a resting, stroke ε l0, mass m and load Γ*.
pub fn maximal_speed(
    points: usize,
    resting: usize,
    amplitude: f64,
    rest_length: f64,
    mass: f64,
    mean_load: f64,
) -> MaximalSpeed {
    let (n, a) = (points as f64, resting as f64);
    let stroke = amplitude * rest_length;
    MaximalSpeed {
        omega: (2.0 * std::f64::consts::PI * mean_load / (mass * n * (n - a) * stroke)).sqrt(),
        mean_speed: (stroke * mean_load / (2.0 * std::f64::consts::PI * mass)).sqrt()
            * (1.0 - a / n).sqrt(),
        spike_strength: 2.0 * n * mean_load / a,
    }
}

/// The two-point worm with l̇ = ε l0 ω sin ωt (spec 01 §4.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPointWorm {
    /// ε.
    pub amplitude: f64,
    /// Rest length l0.
    pub rest_length: f64,
    /// ω.
    pub omega: f64,
}

impl TwoPointWorm {
    /// Kinematical theory holds iff Γ* ≥ m ε l0 ω²/2, for any k0.
    pub fn no_skid_load(&self, mass: f64) -> f64 {
        mass * self.amplitude * self.rest_length * self.omega.powi(2) / 2.0
    }

    /// Kinematic mean speed ε l0 ω / π.
    pub fn mean_speed(&self) -> f64 {
        self.amplitude * self.rest_length * self.omega / std::f64::consts::PI
    }

    /// Uniform skidding speed after T/4 when k0 = Γ = 0: ε l0 ω / 2.
    pub fn skid_speed(&self) -> f64 {
        self.amplitude * self.rest_length * self.omega / 2.0
    }
}

/// σ scanned over one period of the periodic regime: the bounds of spec 01
/// (2.39) and Theorem 2 for any gait, closed form or not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodScan {
    /// min σ over the period at the worm's own load.
    pub sigma_min: f64,
    /// max σ over the period.
    pub sigma_max: f64,
    /// Γ* at which min σ = 0: the no-skid threshold.
    pub no_skid_load: f64,
    /// Smallest λ̂ with N σ(t) ≤ card(A(t)) λ̂ for all t (2.39) at the worm's load.
    pub spike_strength_bound: f64,
    /// ⟨W_0⟩: the mean speed of the kinematical theory (2.53).
    pub kinematic_mean_speed: f64,
}

/// Samples per period for [`scan_period`]: resolves the extremes of σ to ~1e-6 relative.
const SCAN_SAMPLES: usize = 20_000;

/// On a curved terrain, σ's thresholds as bounds on the local load
/// Γ(s*) = Γ* + m g sin β(s*) at the centre (the book's centre
/// approximation, Assumption 2.34): the scan at the constant loads alone,
/// where [`scan_period`] puts the worm's head at s = 0. `None` on straight
/// terrains, where the two are the same.
pub fn local_thresholds(program: &dyn LinkProgram, worm: &WormModel) -> Option<PeriodScan> {
    worm.terrain.as_ref()?;
    let straight = WormModel {
        terrain: None,
        ..worm.clone()
    };
    Some(scan_period(program, &straight))
}

/// Scans σ(t) over one period starting at the program's periodic time
/// (on a curved terrain with the head at s = 0).
pub fn scan_period(program: &dyn LinkProgram, worm: &WormModel) -> PeriodScan {
    let start = program.periodic_from();
    let period = program.period();
    let n = worm.points() as f64;
    let (mut lo, mut hi, mut strength, mut w0_sum) =
        (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0);
    // One state's buffers for every sample.
    let mut state = KinematicState::default();
    for k in 0..SCAN_SAMPLES {
        // Sample mid-cells so that no sample sits on a gait-step boundary.
        let t = start + period * (k as f64 + 0.5) / SCAN_SAMPLES as f64;
        state.fill(program, &worm.spiked, t);
        let sigma = state.sigma(worm, 0.0);
        w0_sum += state.w0;
        lo = lo.min(sigma);
        hi = hi.max(sigma);
        let active = state.resting.iter().filter(|r| **r).count().max(1) as f64;
        strength = strength.max(n * sigma / active);
    }
    PeriodScan {
        sigma_min: lo,
        sigma_max: hi,
        no_skid_load: worm.mean_load() - lo,
        spike_strength_bound: strength,
        kinematic_mean_speed: w0_sum / SCAN_SAMPLES as f64,
    }
}
