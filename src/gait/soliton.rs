//! Strain-wave gaits (spec 02 §1.5–§1.7): a short travelling wave of strain
//! ε(ξ, t) = Π(κ ξ − ω t) runs through the body, and the links between the
//! cell centres of the earthworm model (spec 02 §1.4) follow it.
//!
//! The body is N cells of reference length r (l0 = N r); the N mass points sit
//! at the cell centres ξ_i = (i + ½) r, head first. A link's length is the
//! integral of 1 + ε between two centres, and a cell's length the integral
//! over the cell. Both come from the profile's antiderivative, exactly: no
//! sampling of the strain, so a cell of 1/1000 of the body is as exact as a
//! cell of 1/8.

use super::Wave;
use crate::theory::continuum::StrainField;
use crate::theory::{LinkProgram, LinkState};
use std::f64::consts::PI;

/// The profile p(u) on [−u0, 0] (u0 = π here), zero outside, with p and p′
/// zero at both ends (spec 02 §1.5), peak value 1 at u = −π/2.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Profile {
    /// p(u) = sin² u, the book's profile (§1.6, §1.7).
    #[default]
    SinSquared,
    /// p(u) = 16 v² (1 − v)², v = (u + π)/π: the same support and peak,
    /// flatter ends and a narrower crest (8/15 π area against π/2).
    Quartic,
}

/// Width u0 of the profile's support [−u0, 0].
pub const WIDTH: f64 = PI;

impl Profile {
    /// p(u) and p′(u); both 0 outside [−π, 0].
    pub fn value(self, u: f64) -> (f64, f64) {
        if !(-WIDTH..=0.0).contains(&u) {
            return (0.0, 0.0);
        }
        match self {
            Profile::SinSquared => (u.sin().powi(2), (2.0 * u).sin()),
            Profile::Quartic => {
                let v = (u + WIDTH) / WIDTH;
                let bump = v * (1.0 - v);
                (16.0 * bump * bump, 32.0 / WIDTH * bump * (1.0 - 2.0 * v))
            }
        }
    }

    /// F(u) = ∫_{−π}^{u} p: 0 before the support, the area after it.
    pub fn antiderivative(self, u: f64) -> f64 {
        let u = u.clamp(-WIDTH, 0.0);
        match self {
            Profile::SinSquared => 0.5 * (u + WIDTH) - 0.25 * (2.0 * u).sin(),
            Profile::Quartic => {
                let v = (u + WIDTH) / WIDTH;
                16.0 * WIDTH * v.powi(3) * (1.0 / 3.0 - v / 2.0 + v * v / 5.0)
            }
        }
    }

    /// Where p peaks: the only interior extremum, which bounds p on any interval.
    pub fn crest(self) -> f64 {
        -0.5 * WIDTH
    }
}

/// A travelling strain wave through a body of `cells` cells of length `cell_length`.
#[derive(Clone, Debug, PartialEq)]
pub struct Soliton {
    /// The strain profile p.
    pub profile: Profile,
    /// ε̂: the strain at the crest; < 0 contracts, > 0 extends, |ε̂| < 1.
    pub amplitude: f64,
    /// κ > 0.
    pub wave_number: f64,
    /// ω > 0.
    pub omega: f64,
    /// HeadToTail is the book's "←" (2.84), TailToHead its "→" (2.85).
    pub direction: Wave,
    /// Whether the wave is reflected at the far end with a phase jump, coming
    /// back as −Π (Example 2.33, spec 02 §1.7).
    pub reflect: bool,
    /// N: cells, one mass point at each centre.
    pub cells: usize,
    /// r: a cell's reference length (the scene's `rest_length`), l0 = N r.
    pub cell_length: f64,
}

/// One travelling component σ Π(κ d(ξ) − φ) of the strain, d(ξ) = ξ (head → tail)
/// or l0 − ξ (tail → head).
#[derive(Clone, Copy, Debug)]
struct Component {
    sign: f64,
    direction: Wave,
    phase: f64,
}

impl Soliton {
    /// Reference body length l0 = N r.
    pub fn body_length(&self) -> f64 {
        self.cells as f64 * self.cell_length
    }

    /// Phase speed c = ω/κ.
    pub fn phase_speed(&self) -> f64 {
        self.omega / self.wave_number
    }

    /// Time from the wave's entry until the front reaches the far end, κ l0/ω.
    pub fn crossing_time(&self) -> f64 {
        self.wave_number * self.body_length() / self.omega
    }

    /// One run: the wave enters, crosses and leaves, T = (κ l0 + u0)/ω; with
    /// reflection it also comes back, T = (2 κ l0 + u0)/ω. Runs repeat.
    pub fn run_time(&self) -> f64 {
        let crossings = if self.reflect { 2.0 } else { 1.0 };
        crossings * self.crossing_time() + WIDTH / self.omega
    }

    /// Material coordinate of cell centre `i`, ξ_i = (i + ½) r.
    pub fn centre(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.cell_length
    }

    /// The components of the strain at time `t` (the current run's).
    fn components(&self, t: f64) -> impl Iterator<Item = Component> + '_ {
        let tau = t.rem_euclid(self.run_time());
        let incident = Component {
            sign: 1.0,
            direction: self.direction,
            phase: self.omega * tau,
        };
        let reflected = self.reflect.then(|| Component {
            sign: -1.0,
            direction: match self.direction {
                Wave::HeadToTail => Wave::TailToHead,
                Wave::TailToHead => Wave::HeadToTail,
            },
            phase: self.omega * (tau - self.crossing_time()),
        });
        std::iter::once(incident).chain(reflected)
    }

    /// The argument κ d(ξ) − φ of a component at ξ.
    fn argument(&self, c: &Component, xi: f64) -> f64 {
        let d = match c.direction {
            Wave::HeadToTail => xi,
            Wave::TailToHead => self.body_length() - xi,
        };
        self.wave_number * d - c.phase
    }

    /// ε(ξ, t).
    pub fn strain(&self, xi: f64, t: f64) -> f64 {
        self.components(t)
            .map(|c| c.sign * self.amplitude * self.profile.value(self.argument(&c, xi)).0)
            .sum()
    }

    /// ∫_0^ξ ε dη up to a constant, and its first two time derivatives:
    /// differences of it are exact strain integrals. With u = κ d(ξ) − φ,
    /// ∫ Π(u) dξ = ±F(u)/κ ([`Self::scale`]); ∂u/∂t = −ω.
    fn primitive(&self, xi: f64, t: f64) -> LinkState {
        let w = self.omega;
        let mut state = LinkState::default();
        for c in self.components(t) {
            let (u, scale) = (self.argument(&c, xi), self.scale(&c));
            let (p, dp) = self.profile.value(u);
            state.length += scale * self.profile.antiderivative(u);
            state.rate -= scale * w * p;
            state.accel += scale * w * w * dp;
        }
        state
    }

    /// The factor of ±F(u)/κ in a component's primitive: its sign, its
    /// orientation (+ for d(ξ) = ξ, − for d(ξ) = l0 − ξ), ε̂ and 1/κ.
    fn scale(&self, c: &Component) -> f64 {
        let orientation = match c.direction {
            Wave::HeadToTail => 1.0,
            Wave::TailToHead => -1.0,
        };
        orientation * c.sign * self.amplitude / self.wave_number
    }

    /// ∫_a^b (1 + ε) dξ and its first two time derivatives: the current length
    /// of the material segment [a, b] (a < b).
    pub fn segment(&self, a: f64, b: f64, t: f64) -> LinkState {
        difference(b - a, self.primitive(a, t), self.primitive(b, t))
    }

    /// The range [min, max] of any segment of length r (a link, or a cell)
    /// over time: r + ε̂ times the largest area of the profile under a window of
    /// width κ r, which for a symmetric single-crested profile is the window
    /// centred on the crest. Exact for one wave; with the reflection, whose
    /// strain has the opposite sign, a bound.
    pub fn length_range(&self) -> (f64, f64) {
        let r = self.cell_length;
        let half = 0.5 * self.wave_number * r;
        let crest = self.profile.crest();
        let window = (self.profile.antiderivative(crest + half)
            - self.profile.antiderivative(crest - half))
            / self.wave_number;
        let swing = self.amplitude * window;
        let swings = [0.0, swing, if self.reflect { -swing } else { 0.0 }];
        let lo = swings.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = swings.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (r + lo, r + hi)
    }

    /// Current length of every cell, head cell first (spec 02 §1.4).
    pub fn cell_lengths(&self, t: f64) -> Vec<f64> {
        (0..self.cells)
            .map(|i| {
                let from = i as f64 * self.cell_length;
                self.segment(from, from + self.cell_length, t).length
            })
            .collect()
    }
}

/// The segment state from the primitives at its two ends.
fn difference(length: f64, from: LinkState, to: LinkState) -> LinkState {
    LinkState {
        length: length + to.length - from.length,
        rate: to.rate - from.rate,
        accel: to.accel - from.accel,
    }
}

/// The continuum theory's view of the wave (spec 02 §1.5–§1.7): the field
/// alone, without the cells.
impl StrainField for Soliton {
    fn body_length(&self) -> f64 {
        Soliton::body_length(self)
    }

    fn run_time(&self) -> f64 {
        Soliton::run_time(self)
    }

    fn speed_scale(&self) -> f64 {
        self.amplitude.abs() * self.phase_speed()
    }

    /// The rate part of the primitive alone: the continuum theory needs
    /// nothing else, and many of them.
    fn lag_rate(&self, xi: f64, t: f64) -> f64 {
        let rate = |x: f64| -> f64 {
            self.components(t)
                .map(|c| -self.scale(&c) * self.omega * self.profile.value(self.argument(&c, x)).0)
                .sum()
        };
        rate(xi) - rate(0.0)
    }

    fn landmarks(&self, t: f64) -> (Vec<f64>, usize) {
        let l0 = self.body_length();
        let mut points = Vec::new();
        let mut active = 0;
        for c in self.components(t) {
            let (u_head, u_tail) = (self.argument(&c, 0.0), self.argument(&c, l0));
            if u_head.min(u_tail) < 0.0 && u_head.max(u_tail) > -WIDTH {
                active += 1;
            }
            for u in [0.0, self.profile.crest(), -WIDTH] {
                // Invert u = κ d(ξ) − φ.
                let d = (u + c.phase) / self.wave_number;
                let xi = match c.direction {
                    Wave::HeadToTail => d,
                    Wave::TailToHead => l0 - d,
                };
                if xi > 0.0 && xi < l0 {
                    points.push(xi);
                }
            }
        }
        points.sort_by(f64::total_cmp);
        (points, active)
    }
}

impl LinkProgram for Soliton {
    fn link_count(&self) -> usize {
        self.cells - 1
    }

    /// Link j joins the centres of cells j and j + 1.
    fn link(&self, j: usize, t: f64) -> LinkState {
        self.segment(self.centre(j), self.centre(j + 1), t)
    }

    /// Every link from one primitive per cell centre (half the work of
    /// evaluating the links one by one, which the theory does several times a step).
    fn links(&self, t: f64, out: &mut Vec<LinkState>) {
        out.clear();
        let mut before = self.primitive(self.centre(0), t);
        for i in 1..self.cells {
            let after = self.primitive(self.centre(i), t);
            out.push(difference(self.cell_length, before, after));
            before = after;
        }
    }

    fn period(&self) -> f64 {
        self.run_time()
    }

    /// A quarter of the crest's passage π/ω: the program's rates change on
    /// this scale whatever the number of cells, so the theory's sub-steps do
    /// not shrink as cells are added. (The central equation then agrees with
    /// the continuum on the cell centres to 2e-7; at π/ω, 9e-7.)
    fn time_scale(&self) -> f64 {
        0.25 * WIDTH / self.omega
    }
}
