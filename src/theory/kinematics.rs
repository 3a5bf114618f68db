//! The kinematical theory (spec 01 §2, §4.1 (2.32), §4.2 (2.34), Theorem 2).

use std::sync::Arc;

use super::program::{LinkProgram, LinkState};
use crate::buffers::refill;

/// The load a curved terrain puts on a point at arc length s, Γ(s) =
/// m g sin β(s) (spec 02 §2.1, (2.86)–(2.87)): on hills every point's load
/// depends on where it is.
#[derive(Clone)]
pub struct TerrainLoad(pub Arc<dyn Fn(f64) -> f64 + Send + Sync>);

impl std::fmt::Debug for TerrainLoad {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("TerrainLoad(..)")
    }
}

/// Two loads are equal if they are the same function.
impl PartialEq for TerrainLoad {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The mechanical data of one worm that the theory needs.
///
/// `loads[i]` is Γ_i (force, > 0 opposes forward motion, spec 01 (2.16));
/// `spiked[i]` says whether point i is in K.
#[derive(Clone, Debug, PartialEq)]
pub struct WormModel {
    /// Mass m of every point.
    pub mass: f64,
    /// Stokes drag coefficient k0 ≥ 0 (force per speed) on every point.
    pub drag: f64,
    /// Γ_i for every point i = 0..n.
    pub loads: Vec<f64>,
    /// Membership of point i in K.
    pub spiked: Vec<bool>,
    /// A curved terrain's load Γ(s) on top of `loads` (None on straight
    /// terrains, whose slope is in `loads`).
    pub terrain: Option<TerrainLoad>,
}

impl WormModel {
    /// Number of mass points N.
    pub fn points(&self) -> usize {
        self.loads.len()
    }

    /// Γ* = (1/N) Σ Γ_i (spec 01 (2.20)) of the constant loads.
    pub fn mean_load(&self) -> f64 {
        self.loads.iter().sum::<f64>() / self.points() as f64
    }

    /// Γ_i of every point at `positions` (arc lengths on a curved terrain).
    pub fn loads_at(&self, positions: &[f64]) -> Vec<f64> {
        let mut loads = Vec::new();
        self.loads_into(positions, &mut loads);
        loads
    }

    /// [`Self::loads_at`] into `loads` (its allocation kept).
    pub fn loads_into(&self, positions: &[f64], loads: &mut Vec<f64>) {
        let terrain = |s: f64| self.terrain.as_ref().map_or(0.0, |load| (load.0)(s));
        let each = self
            .loads
            .iter()
            .zip(positions)
            .map(|(l, s)| l + terrain(*s));
        refill(loads, each);
    }

    /// Γ* with the head at `head` and the points at `head − S_i`: the
    /// constant loads plus the terrain's Γ(s_i) of every point, no centre
    /// approximation (spec 02 (2.88)).
    pub fn mean_load_at(&self, head: f64, s: &[f64]) -> f64 {
        let terrain = self.terrain.as_ref().map_or(0.0, |load| {
            s.iter().map(|si| (load.0)(head - si)).sum::<f64>() / self.points() as f64
        });
        self.mean_load() + terrain
    }
}

/// Relative tolerance under which two rates Ṡ_κ count as equal (a tie in the
/// max of (2.4)); constructed gaits produce exact ties, smooth gaits none.
const TIE_TOLERANCE: f64 = 1e-9;

/// Everything the kinematical theory says at one instant (w = 0).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KinematicState {
    /// S_i = x_0 − x_i, i = 0..n (S_0 = 0).
    pub s: Vec<f64>,
    /// Ṡ_i.
    pub s_rate: Vec<f64>,
    /// V_0 = max_{κ∈K} Ṡ_κ (2.4): the head speed when w = 0.
    pub v0: f64,
    /// W_0 = V_0 − Ṡ (2.7): the centre-of-mass speed when w = 0.
    pub w0: f64,
    /// Right derivative of W_0 (the max makes W_0 only D¹).
    pub w0_rate: f64,
    /// The mode A(t) = {κ ∈ K : Ṡ_κ = V_0} (2.36): resting spiked points.
    pub resting: Vec<bool>,
    /// S̈_i.
    pub s_accel: Vec<f64>,
    /// Scratch for the link states, kept to make [`Self::fill`] allocation-free.
    links: Vec<LinkState>,
}

impl KinematicState {
    /// Evaluates the kinematical theory of `program` for the spike set `spiked` at `t`.
    pub fn at(program: &dyn LinkProgram, spiked: &[bool], t: f64) -> Self {
        let mut state = Self::default();
        state.fill(program, spiked, t);
        state
    }

    /// [`Self::at`] into an existing state, reusing its buffers (the hot path
    /// of the central equation, which evaluates it several times per step).
    pub fn fill(&mut self, program: &dyn LinkProgram, spiked: &[bool], t: f64) {
        let n_points = spiked.len();
        program.links(t, &mut self.links);
        for v in [&mut self.s, &mut self.s_rate, &mut self.s_accel] {
            v.clear();
            v.push(0.0);
        }
        for (i, link) in self.links.iter().enumerate() {
            self.s.push(self.s[i] + link.length);
            self.s_rate.push(self.s_rate[i] + link.rate);
            self.s_accel.push(self.s_accel[i] + link.accel);
        }
        let v0 = max_where(spiked, &self.s_rate);
        let scale = self.s_rate.iter().fold(1e-12_f64, |m, r| m.max(r.abs()));
        self.resting.clear();
        let tied = |(k, r): (&bool, &f64)| *k && v0 - r <= TIE_TOLERANCE * scale;
        self.resting
            .extend(spiked.iter().zip(&self.s_rate).map(tied));
        // d/dt max(Ṡ_κ) from the right is the largest S̈ among the tied κ.
        let v0_rate = max_where(&self.resting, &self.s_accel);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n_points as f64;
        self.w0 = v0 - mean(&self.s_rate);
        self.w0_rate = v0_rate - mean(&self.s_accel);
        self.v0 = v0;
    }

    /// σ = m Ẇ_0 + k0 W_0 + Γ* (2.34) with the head at `head`: the worm
    /// needs no skidding iff σ ≥ 0. On a curved terrain σ depends on where
    /// the worm is (spec 02 (2.90)).
    pub fn sigma(&self, worm: &WormModel, head: f64) -> f64 {
        worm.mass * self.w0_rate + worm.drag * self.w0 + worm.mean_load_at(head, &self.s)
    }

    /// Point velocities ẋ_i = V_0 + w − Ṡ_i (2.6) for a rigid part `w`.
    pub fn velocities(&self, w: f64) -> Vec<f64> {
        self.s_rate.iter().map(|r| self.v0 + w - r).collect()
    }
}

/// max of `values[i]` over the i where `mask[i]` (−∞ for an empty mask).
fn max_where(mask: &[bool], values: &[f64]) -> f64 {
    mask.iter()
        .zip(values)
        .filter(|(m, _)| **m)
        .map(|(_, v)| *v)
        .fold(f64::NEG_INFINITY, f64::max)
}
