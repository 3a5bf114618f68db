//! Dynamic drives (spec 01 §5 "Dynamic drive I", §6 "Dynamic drive II"):
//! the worm as N masses with impressed link forces
//!
//! ```text
//! m ẍ_i = −k0 ẋ_i − Γ_i + μ_i − μ_{i+1} + g_i,    μ_j = c (l_j − l0) + k00 l̇_j + u_j(t)   (2.57)–(2.59)
//! ```
//!
//! with the ground force g_i of each point's [`GroundLaw`] (ratchet, finite
//! spike, Coulomb). Under a dynamic drive every point is its own degree of
//! freedom, so there is no central equation; the reference solution is the
//! exact non-smooth time stepping of spec 02 §7 (the method behind the
//! spec's \[D\] numbers): internal and external forces explicit, the ground
//! force implicit through [`super::ground`], on a step of T/10⁵. At that
//! resolution it reproduces the spec's closed forms to ~1e-5 (V13, V14).

use std::sync::Arc;

use super::LinkProgram;
use super::closed_loop::ClosedLoop;
use super::ground::{GroundLaw, GroundMap, Slip, slip_of};
use super::kinematics::TerrainLoad;
use super::substeps::{FineClock, FineStepper};
use crate::buffers::refill;
use crate::time::{Scheduled, SpikeFailures};

/// Sub-steps per drive period: the scheme is first order in its step.
const SUBSTEPS_PER_PERIOD: f64 = 1e5;

/// A prescribed force per link, u_j(t) (0-based j), tension positive.
pub trait ForceProgram: Send + Sync {
    /// u_j (0-based link) at t.
    fn force(&self, j: usize, t: f64) -> f64;
}

/// The visco-elastic actuators of spec 01 (2.58), equal on all links, their
/// spring and damper possibly failing in time (spec 03 §4.2).
/// c = k00 = 0 is dynamic drive I, prescribed forces (2.57).
#[derive(Clone)]
pub struct Actuators {
    /// Spring stiffness c(t).
    pub stiffness: Scheduled,
    /// Damper k00(t).
    pub damping: Scheduled,
    /// Spring rest length l0.
    pub rest_length: f64,
    /// The force source u_j.
    pub input: ActuatorInput,
}

/// Where an actuator's input force u_j comes from.
#[derive(Clone)]
pub enum ActuatorInput {
    /// Prescribed in time.
    Open(Arc<dyn ForceProgram>),
    /// Set by a closed loop on the worm's own state (λ-tracking, spec 03
    /// §3): each side of the comparison runs its own instance, the
    /// reference integrator the [`ClosedLoop`] it is given at
    /// [`DynamicTheory::new`].
    Closed,
}

impl ActuatorInput {
    /// Whether a controller sets u (λ-tracking).
    pub fn is_closed_loop(&self) -> bool {
        matches!(self, ActuatorInput::Closed)
    }
}

impl Actuators {
    /// The spring's and damper's share of μ_j at `t`, length l and rate l̇.
    pub fn passive_force(&self, t: f64, length: f64, rate: f64) -> f64 {
        self.stiffness.at(t) * (length - self.rest_length) + self.damping.at(t) * rate
    }

    /// Whether the links have a spring or a damper at any time (drive II).
    pub fn is_visco_elastic(&self) -> bool {
        self.stiffness.max() > 0.0 || self.damping.max() > 0.0
    }
}

/// A worm under a dynamic drive.
#[derive(Clone)]
pub struct DynamicModel {
    /// Mass m of every point.
    pub mass: f64,
    /// Stokes drag k0 on every point.
    pub drag: f64,
    /// Γ_i, slope included.
    pub loads: Vec<f64>,
    /// A curved terrain's load Γ(s) on every point at its arc length s, on
    /// top of `loads` (spec 02 §2.1; None on straight terrains).
    pub terrain: Option<TerrainLoad>,
    /// The ground law along x.
    pub ground: GroundMap,
    /// Which points touch it (the set K).
    pub contact: Vec<bool>,
    /// Spikes that are off for a while (spec 03 §4.3).
    pub failures: SpikeFailures,
    /// Added to every Γ_i in time (a load Schedule, spec 03 §4.4's hill).
    pub load_change: Scheduled,
    /// The instants at which a datum changes (a spike breaks, a schedule
    /// jumps or bends, a patch comes or goes), sorted: a sub-step that
    /// contains one is split there, so the change takes effect exactly then.
    pub changes: Vec<f64>,
    /// The actuators and their input.
    pub actuators: Actuators,
}

impl DynamicModel {
    /// Whether point `i` touches the ground law at `t`: in K, its spike not
    /// broken.
    fn touches(&self, i: usize, t: f64) -> bool {
        self.contact[i] && !self.failures.is_broken(i, t)
    }

    /// Γ_i of point `i` at arc length `x`: its load plus the terrain's.
    fn load(&self, i: usize, x: f64) -> f64 {
        self.loads[i] + self.terrain.as_ref().map_or(0.0, |load| (load.0)(x))
    }

    /// The first change strictly inside (t, t + h), if any.
    fn change_within(&self, t: f64, h: f64) -> Option<f64> {
        let next = self.changes.partition_point(|&c| c <= t);
        self.changes
            .get(next)
            .copied()
            .filter(|&c| c < t + h * (1.0 - 1e-9))
    }
}

/// Work done over an interval, by kind (the terms of the power balance
/// (2.26) of spec 01 §3.4, integrated over time).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Work {
    /// ∫ −Σ μ_j l̇_j: delivered by the actuators.
    pub actuator: f64,
    /// ∫ k0 Σ ẋ_i²: dissipated by the Stokes drag.
    pub drag: f64,
    /// ∫ Σ Γ_i ẋ_i: spent against the loads.
    pub load: f64,
    /// ∫ −Σ g_i ẋ_i: dissipated by the ground (impacts, sliding friction).
    pub ground: f64,
    /// Lost to the terrain's normal reaction: none in the theory's
    /// continuous motion; a simulation's discrete path over a curve gives it
    /// a share of first order in the step.
    pub support: f64,
}

impl Work {
    /// Adds the work of another interval.
    pub fn add(&mut self, other: Work) {
        self.actuator += other.actuator;
        self.drag += other.drag;
        self.load += other.load;
        self.ground += other.ground;
        self.support += other.support;
    }

    /// Every term times `factor` (a period's work repeated, or taken away).
    pub fn scaled(self, factor: f64) -> Work {
        Work {
            actuator: factor * self.actuator,
            drag: factor * self.drag,
            load: factor * self.load,
            ground: factor * self.ground,
            support: factor * self.support,
        }
    }
}

/// The reference integrator of a [`DynamicModel`].
pub struct DynamicTheory {
    model: DynamicModel,
    clock: FineClock,
    x: Vec<f64>,
    v: Vec<f64>,
    slip: Vec<Slip>,
    forces: Vec<f64>,
    link_forces: Vec<f64>,
    inputs: Vec<f64>,
    /// ẋ_i at a piece's start (a buffer).
    before: Vec<f64>,
    /// The state's time (the clock's only moves by whole advances).
    now: f64,
    /// The loop that sets u under a closed-loop input (a trait object: the
    /// controller lives in a layer above this one).
    closed_loop: Option<Box<dyn ClosedLoop>>,
    /// A brake's forward sliding friction on every spike (see
    /// [`GroundLaw::braked`](super::ground::GroundLaw::braked)).
    brake: f64,
}

impl DynamicTheory {
    /// Starts at t = 0 at rest at `positions`, with sub-steps of at most
    /// T/10⁵. `closed_loop`, when given, sets u from the state it observes
    /// from t = 0 on: for an [`ActuatorInput::Closed`] input, a fresh
    /// instance of the theory's own, which the scene's factory makes (a
    /// closed input without one has u = 0).
    pub fn new(
        model: DynamicModel,
        positions: Vec<f64>,
        period: f64,
        closed_loop: Option<Box<dyn ClosedLoop>>,
    ) -> Self {
        let n = positions.len();
        let mut theory = Self {
            model,
            v: vec![0.0; n],
            x: positions,
            slip: vec![Slip::Resting; n],
            clock: FineClock::new(period / SUBSTEPS_PER_PERIOD, n),
            forces: vec![0.0; n],
            link_forces: vec![0.0; n - 1],
            inputs: vec![0.0; n - 1],
            before: Vec::with_capacity(n),
            now: 0.0,
            closed_loop,
            brake: 0.0,
        };
        theory.observe(0.0);
        theory
    }

    /// Brakes every spike with the forward sliding friction `friction`
    /// from now on (0 releases the brake).
    pub fn set_brake(&mut self, friction: f64) {
        self.brake = friction;
    }

    /// The law under point `i` at time `t`, braked.
    fn law_at(&self, i: usize, t: f64) -> GroundLaw {
        let contact = self.model.touches(i, t);
        (self.model.ground)
            .law_of(contact, self.x[i], t)
            .braked(self.brake)
    }

    /// The closed loop reads the points at `t`, the state's time.
    fn observe(&mut self, t: f64) {
        if let Some(closed_loop) = &mut self.closed_loop {
            closed_loop.observe(t, &self.x, &self.v);
        }
    }

    /// u_j for the sub-step from `t`: prescribed at its midpoint, or the
    /// closed loop's feedback on the state at its start.
    fn set_inputs(&mut self, t: f64, h: f64) {
        match (&self.model.actuators.input, &self.closed_loop) {
            (_, Some(closed_loop)) => self.inputs.copy_from_slice(closed_loop.inputs()),
            (ActuatorInput::Open(program), None) => {
                for (j, u) in self.inputs.iter_mut().enumerate() {
                    *u = program.force(j, t + 0.5 * h);
                }
            }
            (ActuatorInput::Closed, None) => self.inputs.fill(0.0),
        }
    }

    /// The gait a closed-loop input tracks from now on (a gear change).
    pub fn set_reference(&mut self, reference: Arc<dyn LinkProgram>) {
        if let Some(closed_loop) = &mut self.closed_loop {
            closed_loop.set_reference(reference);
        }
    }

    /// The loop that sets u, under a closed-loop input.
    pub fn closed_loop(&self) -> Option<&dyn ClosedLoop> {
        self.closed_loop.as_deref()
    }

    /// x_i, head first.
    pub fn positions(&self) -> &[f64] {
        &self.x
    }

    /// ẋ_i, head first.
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }
}

impl FineStepper for DynamicTheory {
    fn clock(&self) -> &FineClock {
        &self.clock
    }

    fn clock_mut(&mut self) -> &mut FineClock {
        &mut self.clock
    }

    fn points(&self) -> usize {
        self.x.len()
    }

    /// Point `i` is at rest on a ground law that can hold it.
    fn rests(&self, i: usize) -> bool {
        self.slip[i] == Slip::Resting && self.law_at(i, self.now).touches()
    }

    /// One sub-step, cut where a datum changes inside it.
    fn substep(&mut self, t: f64, h: f64, impulses: &mut [f64]) {
        let (mut from, end) = (t, t + h);
        while let Some(change) = self.model.change_within(from, end - from) {
            self.piece(from, change - from, impulses);
            from = change;
        }
        self.piece(from, end - from, impulses);
    }
}

impl DynamicTheory {
    /// One step of spec 02 §7 over [t, t + h], in which no datum changes:
    /// forces at the start state (input u at the midpoint), then each
    /// point's ground force from its law's bounds.
    fn piece(&mut self, t: f64, h: f64, impulses: &mut [f64]) {
        self.set_inputs(t, h);
        let m = &self.model;
        let change = m.load_change.at(t + 0.5 * h);
        for (i, f) in self.forces.iter_mut().enumerate() {
            *f = -m.drag * self.v[i] - m.load(i, self.x[i]) - change;
        }
        for j in 0..self.x.len() - 1 {
            let (l, rate) = (self.x[j] - self.x[j + 1], self.v[j] - self.v[j + 1]);
            let mu = m.actuators.passive_force(t + 0.5 * h, l, rate) + self.inputs[j];
            self.link_forces[j] = mu;
            self.forces[j] -= mu;
            self.forces[j + 1] += mu;
        }
        let mut before = std::mem::take(&mut self.before);
        refill(&mut before, self.v.iter().copied());
        for i in 0..self.x.len() {
            let load = m.load(i, self.x[i]);
            let free = self.v[i] + h * self.forces[i] / m.mass;
            let law = self.law_at(i, t + 0.5 * h);
            let (v, g) = law.step_law(self.slip[i]).solve_single(m.mass, free, h);
            self.v[i] = v;
            self.slip[i] = slip_of(v);
            self.x[i] += h * self.v[i];
            impulses[i] += g * h;
            let mid = 0.5 * (before[i] + self.v[i]);
            self.clock.work.drag += m.drag * before[i] * mid * h;
            self.clock.work.load += (load + change) * mid * h;
            self.clock.work.ground -= g * mid * h;
        }
        for (j, mu) in self.link_forces.iter().enumerate() {
            let rate = 0.5 * (before[j] - before[j + 1] + self.v[j] - self.v[j + 1]);
            self.clock.work.actuator -= mu * rate * h;
        }
        self.before = before;
        self.now = t + h;
        self.observe(self.now);
    }
}
