//! HILLY (spec 02 §2.4–§2.5): a worm of N spiked points with the book's
//! constructed gaits (§2.3) chooses, at the start of every cycle, the number
//! a of resting points ("gear"), a brake B and a throttled stroke ε from a
//! forecast of the terrain ahead, so that the coming cycle neither skids
//! forward nor overloads its spikes.
//!
//! With F = m ε l0 ω² N²/(2π) (the dynamic part of σ) and
//! α(Γ, a) = min{N Γ, a λ̂ − N Γ}, a cycle of gear a is feasible where
//! (N − a) F ≤ α(Γ*(s*), a) at every step end (2.93). The forecast puts the
//! centre at s*_k = s*_0 + k ε l0 (N − a)/N after step k, as the closed-form
//! speed (2.47) integrates to, and takes Γ* = Γ(s*) (the centre
//! approximation, Assumption 2.34).
//!
//! Where the book leaves the bookkeeping open, this follows spec 02 §2.5's
//! pseudo-code: brake and throttle forecasts use the displacement of gear
//! a = N − 1; the throttle acts where the braked load Γ̃ = Γ + B is positive
//! (so that a brake, which makes N Γ̃ = ½ (N − 1) λ̂, can be followed by a
//! throttle, as Case 1 asks); the original ε returns when, at the end of
//! the coming cycle, F(ε₀) < 0.75 α(Γ̃, N − 1).

use std::f64::consts::PI;

/// What the inequalities need to know about the worm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HillyWorm {
    /// N.
    pub points: usize,
    /// m of every point.
    pub mass: f64,
    /// l0.
    pub rest_length: f64,
    /// The gait's nominal stroke ε.
    pub amplitude: f64,
    /// The gait's period T (ω = 2π/T).
    pub period: f64,
    /// λ̂, the spikes' strength.
    pub strength: f64,
}

impl HillyWorm {
    fn n(&self) -> f64 {
        self.points as f64
    }

    /// F = m ε l0 ω² N²/(2π) at stroke `amplitude` (2.93).
    pub fn dynamic_force(&self, amplitude: f64) -> f64 {
        let omega = 2.0 * PI / self.period;
        self.mass * amplitude * self.rest_length * (self.n() * omega).powi(2) / (2.0 * PI)
    }

    /// α(Γ, a) = min{N Γ, a λ̂ − N Γ} (2.93).
    pub fn alpha(&self, load: f64, resting: usize) -> f64 {
        let total = self.n() * load;
        total.min(resting as f64 * self.strength - total)
    }

    /// Whether gear a at stroke ε holds at a point of load Γ: (N − a) F ≤ α(Γ, a).
    pub fn holds(&self, resting: usize, amplitude: f64, load: f64) -> bool {
        (self.n() - resting as f64) * self.dynamic_force(amplitude) <= self.alpha(load, resting)
    }

    /// The loads Γ under which gear a at stroke ε holds:
    /// [(N − a) F/N, (a λ̂ − (N − a) F)/N], `None` if empty (spec 02 §2.4's table).
    pub fn window(&self, resting: usize, amplitude: f64) -> Option<(f64, f64)> {
        let dynamic = (self.n() - resting as f64) * self.dynamic_force(amplitude);
        let low = dynamic / self.n();
        let high = (resting as f64 * self.strength - dynamic) / self.n();
        (low <= high).then_some((low, high))
    }

    /// How far the centre moves in one step of gear a: ε l0 (N − a)/N.
    pub fn step_advance(&self, resting: usize, amplitude: f64) -> f64 {
        amplitude * self.rest_length * (self.n() - resting as f64) / self.n()
    }
}

/// Which of HILLY's tools are on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tools {
    /// HILLY 1: choose a per cycle (else the gait's own a throughout).
    pub gear_shift: bool,
    /// HILLY 2: brake where the ground falls away.
    pub brake: bool,
    /// HILLY 2: throttle ε down where the spikes would be overloaded.
    pub throttle: bool,
    /// HILLY 2: brake instead of throttling ε below this share of the
    /// gait's ε (0, the book's rule: towards a smooth crest, where Γ goes
    /// to 0, the throttle then shrinks ε cycle after cycle and the
    /// forecast never reaches the far side).
    pub throttle_floor: f64,
}

/// The gait of one cycle as HILLY chose it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// a.
    pub resting: usize,
    /// ε.
    pub amplitude: f64,
    /// B (0 without brake).
    pub brake: f64,
}

/// HILLY's state between cycles: the current stroke and brake.
#[derive(Clone, Debug, PartialEq)]
pub struct Hilly {
    worm: HillyWorm,
    tools: Tools,
    /// The gait's own a, used when the gear shift is off.
    gait_resting: usize,
    amplitude: f64,
    brake: f64,
}

impl Hilly {
    /// HILLY for `worm` whose gait rests `gait_resting` points per step.
    pub fn new(worm: HillyWorm, tools: Tools, gait_resting: usize) -> Self {
        Self {
            worm,
            tools,
            gait_resting,
            amplitude: worm.amplitude,
            brake: 0.0,
        }
    }

    /// The worm it controls.
    pub fn worm(&self) -> &HillyWorm {
        &self.worm
    }

    /// The next cycle's gait for a centre at `s0`, with `load(s)` = Γ(s)
    /// the terrain's load on a point at arc length s; `Err` says why no
    /// gear is feasible (the worm must stop).
    pub fn choose(&mut self, s0: f64, load: &dyn Fn(f64) -> f64) -> Result<Choice, String> {
        let worm = self.worm;
        let last = worm.points - 1;
        if self.tools.brake {
            let lowest = step_ends(&worm, s0, self.amplitude, last)
                .map(load)
                .fold(f64::INFINITY, f64::min);
            self.brake = if lowest <= 0.0 || self.throttle_would_stall(lowest) {
                0.5 * last as f64 * worm.strength / worm.points as f64 - lowest
            } else {
                0.0
            };
        }
        let brake = self.brake;
        let braked = |s: f64| load(s) + brake;
        if self.tools.throttle {
            self.throttle(s0, &braked);
        }
        let amplitude = self.amplitude;
        let feasible = |a: usize| {
            step_ends(&worm, s0, amplitude, a).all(|s| worm.holds(a, amplitude, braked(s)))
        };
        let resting = if self.tools.gear_shift {
            (1..worm.points)
                .find(|&a| feasible(a))
                .ok_or_else(|| self.why_stuck(s0, &braked))?
        } else {
            self.gait_resting
        };
        Ok(Choice {
            resting,
            amplitude,
            brake,
        })
    }

    /// HILLY 2's throttle: ε down to F = 0.8 α_min where F > α_min > 0,
    /// back to the nominal ε once F(ε₀) < 0.75 α at the cycle's end.
    fn throttle(&mut self, s0: f64, braked: &dyn Fn(f64) -> f64) {
        let worm = self.worm;
        let last = worm.points - 1;
        let forecast: Vec<f64> = step_ends(&worm, s0, self.amplitude, last)
            .map(braked)
            .collect();
        let lowest_load = forecast.iter().copied().fold(f64::INFINITY, f64::min);
        let alpha_min = forecast
            .iter()
            .map(|&g| worm.alpha(g, last))
            .fold(f64::INFINITY, f64::min);
        let nominal = worm.amplitude;
        if lowest_load > 0.0 && worm.dynamic_force(self.amplitude) > alpha_min && alpha_min > 0.0 {
            self.amplitude = nominal * 0.8 * alpha_min / worm.dynamic_force(nominal);
        } else if self.amplitude < nominal {
            let end = forecast.last().copied().unwrap_or(0.0);
            if worm.dynamic_force(nominal) < 0.75 * worm.alpha(end, last) {
                self.amplitude = nominal;
            }
        }
    }

    /// Whether the throttle, to keep gear N − 1 from skidding at the load
    /// `lowest`, would take ε below its floor: F(ε') = 0.8 N Γ is below
    /// the floor's F(floor ε0) (spec 02 §2.5's "possible refinements").
    fn throttle_would_stall(&self, lowest: f64) -> bool {
        let worm = self.worm;
        let floor = worm.dynamic_force(self.tools.throttle_floor * worm.amplitude);
        self.tools.throttle && 0.8 * worm.points as f64 * lowest < floor
    }

    /// Why no gear holds at the start `s0`.
    fn why_stuck(&self, s0: f64, braked: &dyn Fn(f64) -> f64) -> String {
        let load = step_ends(&self.worm, s0, self.amplitude, self.worm.points - 1)
            .map(braked)
            .fold(f64::INFINITY, f64::min);
        if load <= 0.0 {
            format!(
                "no gear is feasible at s* = {s0:.4}: the load falls to Γ = {load:.4} ≤ 0 ahead (the ground falls away{}), so the worm would skid forward",
                if self.tools.brake {
                    ""
                } else {
                    "; the brake is off"
                }
            )
        } else {
            format!(
                "no gear is feasible at s* = {s0:.4}: even a = {} needs more than the spikes hold (λ̂ = {}, lowest Γ ahead {load:.4}, F = {:.4})",
                self.worm.points - 1,
                self.worm.strength,
                self.worm.dynamic_force(self.amplitude)
            )
        }
    }
}

/// The centre's forecast positions at the N step ends of a cycle of gear
/// `resting` at stroke `amplitude` from `s0`.
fn step_ends(
    worm: &HillyWorm,
    s0: f64,
    amplitude: f64,
    resting: usize,
) -> impl Iterator<Item = f64> {
    let advance = worm.step_advance(resting, amplitude);
    (1..=worm.points).map(move |k| s0 + k as f64 * advance)
}
