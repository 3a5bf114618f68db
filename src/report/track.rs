//! Per-step comparison of one simulated worm with its theory.

use super::feedback::TrackedLoops;
use crate::buffers::refill;
use crate::gait::Gait;
use crate::physics::WormMeasurement;
use crate::picture::Foot;
use crate::theory::{LinkProgram, WormTheory};

/// Relative velocity threshold under which a point counts as resting:
/// 1e-2 of the gait's characteristic speed (stroke / period).
const REST_THRESHOLD: f64 = 1e-2;

/// Σλ at most this share of the run's largest Σλ counts as no push at all
/// (an unloaded step): rounding, not a force.
const UNLOADED: f64 = 1e-9;

/// Points whose theoretical speed lies within this factor of the threshold
/// (either way) are not judged in the resting-set comparison. Under a
/// smooth gait (a strain wave) points come to rest and leave it gradually,
/// so a few always sit at the threshold, where a velocity error of 1e-6 of
/// the speed scale decides the sharp classification; with 200 cells that was
/// most steps. Constructed gaits rest exactly or move fast and lose nothing.
const REST_BAND: f64 = 2.0;

/// What a track needs to know about the worm and its gait.
#[derive(Clone, Debug)]
pub struct TrackSetup {
    /// Membership of each point in K.
    pub spiked: Vec<bool>,
    /// Rest length l0 of a link.
    pub rest_length: f64,
    /// Gait period T.
    pub period: f64,
    /// Start of the averaging window (a whole number of periods).
    pub settle: f64,
    /// Length of one gait step for constructed gaits (T/N), whose boundaries
    /// are excluded from the resting-set comparison.
    pub gait_step: Option<f64>,
    /// Speed under which a point counts as resting.
    pub rest_speed: f64,
    /// Point mass m, drag k0 and loads Γ_i (slope included), for the power balance.
    pub mass: f64,
    /// Stokes drag k0.
    pub drag: f64,
    /// Γ_i of every point.
    pub loads: Vec<f64>,
    /// A curved terrain's Γ(s) on top of `loads`.
    pub terrain: Option<crate::theory::kinematics::TerrainLoad>,
    /// Γ(t) − Γ(0) of a load Schedule, on top of `loads`.
    pub load_change: crate::time::Scheduled,
}

impl TrackSetup {
    /// Whether point `i`, moving at `velocity`, counts as resting: in K and
    /// slower than [`Self::rest_speed`] (the report's, the plugin's and the
    /// app's one rule).
    pub fn rests(&self, i: usize, velocity: f64) -> bool {
        self.spiked[i] && velocity.abs() < self.rest_speed
    }

    /// How point `i`, moving at `velocity`, meets the ground: free without
    /// a spike, else resting or sliding by [`Self::rests`].
    pub fn foot(&self, i: usize, velocity: f64) -> Foot {
        match (self.spiked[i], self.rests(i, velocity)) {
            (false, _) => Foot::Free,
            (true, true) => Foot::Resting,
            (true, false) => Foot::Sliding,
        }
    }

    /// The setup for a gait on a worm with spike set `spiked` and rest length l0.
    pub fn new(
        gait: &Gait,
        model: &crate::theory::WormModel,
        rest_length: f64,
        settle: f64,
    ) -> Self {
        let period = gait.period();
        let stroke = gait.stroke();
        let gait_step = match gait {
            Gait::Constructed(g) => Some(period / g.data().points as f64),
            Gait::Shifting(g) => Some(period / g.base().points as f64),
            Gait::Harmonic(_) | Gait::Soliton(_) | Gait::Commanded(_) => None,
        };
        // Links held at l0 (prescribed forces): a tenth of l0 per period.
        let stroke = if stroke > 0.0 {
            stroke
        } else {
            0.1 * rest_length
        };
        Self {
            spiked: model.spiked.clone(),
            mass: model.mass,
            drag: model.drag,
            loads: model.loads.clone(),
            terrain: model.terrain.clone(),
            load_change: crate::time::Scheduled::Constant(0.0),
            rest_length,
            period,
            settle,
            gait_step,
            rest_speed: REST_THRESHOLD * stroke / period,
        }
    }
}

/// The step before the one being recorded.
#[derive(Clone, Debug)]
struct LastStep {
    t: f64,
    /// x* of (sim, theory).
    com: (f64, f64),
    positions: Vec<f64>,
    theory_positions: Vec<f64>,
    /// ẋ_i of (sim, theory).
    velocities: (Vec<f64>, Vec<f64>),
}

pub use crate::theory::dynamic::Work;

impl Work {
    /// A theory's work over a step of `dt` ending at `t`, from velocities
    /// `before` to `after`, for a theory that does not tally its own: every
    /// force times the step's mean velocity (v_k + v_{k+1})/2, and the
    /// actuators' work what the balance leaves for them (μ is a reaction
    /// the kinematic theory does not compute). The simulation measures its
    /// own in the plane (`physics::work`).
    pub fn closing_step(
        setup: &TrackSetup,
        (t, dt): (f64, f64),
        positions: &[f64],
        (before, after): (&[f64], &[f64]),
    ) -> Self {
        let mid = |i: usize| 0.5 * (before[i] + after[i]);
        let drag = setup.drag * (0..after.len()).map(|i| after[i] * mid(i)).sum::<f64>() * dt;
        let change = setup.load_change.at(t - 0.5 * dt);
        let terrain = |s: f64| change + setup.terrain.as_ref().map_or(0.0, |load| (load.0)(s));
        let load = (setup.loads.iter().zip(positions).enumerate())
            .map(|(i, (l, s))| (l + terrain(*s)) * mid(i))
            .sum::<f64>()
            * dt;
        let actuator = drag + load + setup.kinetic_energy(after) - setup.kinetic_energy(before);
        Self {
            actuator,
            drag,
            load,
            ..Self::default()
        }
    }
}

impl TrackSetup {
    /// The kinetic energy of points moving at `v` along the ground.
    pub fn kinetic_energy(&self, v: &[f64]) -> f64 {
        0.5 * self.mass * v.iter().map(|v| v * v).sum::<f64>()
    }
}

/// Work over the averaging window, for the power balance (spec 01 §3.4,
/// (2.26)–(2.30), V16): what the actuators deliver, and where it goes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PowerTally {
    /// ∫ P_a = ∫ −Σ μ_j l̇_j, ∫ k0 Σ ẋ_i², ∫ Σ Γ_i ẋ_i (loads and slope),
    /// ∫ −Σ g_i ẋ_i (dissipated by the ground law; 0 for ideal spikes).
    pub work: Work,
    /// ∫ |P_a|: the scale the imbalance is measured against when the mean
    /// powers themselves vanish (prescribed forces without losses).
    pub actuator_magnitude: f64,
    /// Kinetic energy at the start of the window and now.
    pub kinetic: Option<(f64, f64)>,
    /// Length of the window.
    pub time: f64,
}

impl PowerTally {
    /// Adds a step of `dt` that did `work` and took the kinetic energy
    /// from `kinetic.0` to `kinetic.1`.
    pub fn add(&mut self, dt: f64, work: Work, kinetic: (f64, f64)) {
        let (start, _) = self.kinetic.unwrap_or((kinetic.0, 0.0));
        self.kinetic = Some((start, kinetic.1));
        self.actuator_magnitude += work.actuator.abs();
        self.work.add(work);
        self.time += dt;
    }

    /// Period means: (actuator, drag, load, ground, support, kinetic-energy
    /// change rate).
    pub fn means(&self) -> [f64; 6] {
        let t = self.time.max(f64::MIN_POSITIVE);
        let (start, end) = self.kinetic.unwrap_or_default();
        let w = &self.work;
        [
            w.actuator / t,
            w.drag / t,
            w.load / t,
            w.ground / t,
            w.support / t,
            (end - start) / t,
        ]
    }

    /// |⟨P_a⟩ − ⟨dissipation⟩ − ΔE_kin/T| relative to the largest term or ⟨|P_a|⟩.
    pub fn imbalance(&self) -> f64 {
        let [a, d, l, g, s, k] = self.means();
        let magnitude = self.actuator_magnitude / self.time.max(f64::MIN_POSITIVE);
        let scale = [a, d, l, g, s, k, magnitude]
            .iter()
            .map(|x| x.abs())
            .fold(0.0, f64::max);
        if scale > 0.0 {
            (a - d - l - g - s - k).abs() / scale
        } else {
            0.0
        }
    }
}

/// Running statistics of one worm: simulation and theory side by side.
#[derive(Clone, Debug)]
pub struct WormTrack {
    setup: TrackSetup,
    previous: LastStep,
    next_mark: f64,
    /// x* of (sim, theory) at every period boundary from `settle` on.
    pub marks: Vec<(f64, f64)>,
    /// Every point's x (sim, theory) at the first and the latest period mark.
    point_marks: Option<[(Vec<f64>, Vec<f64>); 2]>,
    /// The theory's x_i and ẋ_i of the step being recorded (buffers).
    theory_now: (Vec<f64>, Vec<f64>),
    /// x* of (sim, theory) at t = 0.
    pub first: (f64, f64),
    next_period_end: f64,
    period_backslip: Vec<f64>,
    /// Largest per-period sum of backward displacements of one spiked point.
    pub max_backslip: f64,
    /// Largest |l_j − L_j(t)| over all steps and links.
    pub max_tracking_error: f64,
    rest_compared: u64,
    rest_equal: u64,
    previous_second_half: Option<f64>,
    force_error_sq: f64,
    force_norm_sq: f64,
    /// Largest Σ λ over the run.
    pub max_spike_force_sum: f64,
    steps: u64,
    sim_skid_steps: u64,
    theory_skid_time: f64,
    elapsed: f64,
    /// Steps in which some point slid backward on a spike of finite strength.
    pub overload_steps: u64,
    /// Largest single ground force λ_i.
    pub max_spike_force: f64,
    /// Steps in which the ground pushed no spike (Σλ = 0).
    pub unloaded_steps: u64,
    /// Power tallies (sim, theory) since `settle`, running and at the last period mark.
    power: (PowerTally, PowerTally),
    /// (sim, theory) power over whole periods after `settle`.
    pub power_at_mark: (PowerTally, PowerTally),
    /// (sim, theory) λ-tracking loops, under an adaptive input (set by the
    /// session).
    pub loops: Option<TrackedLoops>,
}

impl WormTrack {
    /// Starts a track from the state at t = 0.
    pub fn new(setup: TrackSetup, start: &WormMeasurement, theory: &WormTheory) -> Self {
        let first = (start.centre_of_mass(), theory.centre_of_mass());
        Self {
            loops: None,
            next_mark: setup.settle,
            next_period_end: setup.period,
            period_backslip: vec![0.0; setup.spiked.len()],
            previous: LastStep {
                t: 0.0,
                com: first,
                positions: start.positions.clone(),
                theory_positions: theory.positions(),
                velocities: (start.velocities.clone(), theory.velocities()),
            },
            marks: Vec::new(),
            point_marks: None,
            theory_now: Default::default(),
            first,
            max_backslip: 0.0,
            max_tracking_error: 0.0,
            rest_compared: 0,
            rest_equal: 0,
            previous_second_half: None,
            force_error_sq: 0.0,
            force_norm_sq: 0.0,
            max_spike_force_sum: 0.0,
            steps: 0,
            sim_skid_steps: 0,
            theory_skid_time: 0.0,
            elapsed: 0.0,
            overload_steps: 0,
            max_spike_force: 0.0,
            unloaded_steps: 0,
            power: Default::default(),
            power_at_mark: Default::default(),
            setup,
        }
    }

    /// Room for the period marks of a run of `duration`: recording a mark
    /// then allocates nothing.
    pub fn reserve_marks(&mut self, duration: f64) {
        let periods = (duration / self.setup.period).ceil() + 2.0;
        if periods.is_finite() {
            self.marks.reserve(periods as usize);
        }
    }

    /// Folds in the state after a step ending at `t`; `theory` has been advanced to `t`.
    pub fn record(&mut self, t: f64, m: &WormMeasurement, theory: &WormTheory) {
        let LastStep {
            t: t0,
            com: (sim0, theory0),
            ..
        } = self.previous;
        let dt = t - t0;
        // Evaluated once: for the central equation they are computed, not stored.
        let (mut theory_x, mut theory_v) = std::mem::take(&mut self.theory_now);
        theory.positions_into(&mut theory_x);
        theory.velocities_into(&mut theory_v);
        let theory_com = theory_x.iter().sum::<f64>() / theory_x.len() as f64;
        let com = (m.centre_of_mass(), theory_com);
        if t > self.setup.settle + 1e-9 * self.setup.period {
            self.add_power((t, dt), m, theory, (&theory_x, &theory_v));
        }
        while t >= self.next_mark - 1e-9 * self.setup.period {
            self.power_at_mark.clone_from(&self.power);
            let f = ((self.next_mark - t0) / dt).clamp(0.0, 1.0);
            self.marks
                .push((sim0 + f * (com.0 - sim0), theory0 + f * (com.1 - theory0)));
            let lerp = |into: &mut Vec<f64>, a: &[f64], b: &[f64]| {
                refill(into, a.iter().zip(b).map(|(a, b)| a + f * (b - a)));
            };
            // The first mark is kept; the latest is overwritten in place.
            let first = self.point_marks.is_none();
            let [_, latest] = self.point_marks.get_or_insert_with(Default::default);
            lerp(&mut latest.0, &self.previous.positions, &m.positions);
            lerp(&mut latest.1, &self.previous.theory_positions, &theory_x);
            if first && let Some([start, latest]) = &mut self.point_marks {
                start.clone_from(latest);
            }
            self.next_mark += self.setup.period;
        }
        for (i, (&x0, &x1)) in self.previous.positions.iter().zip(&m.positions).enumerate() {
            if self.setup.spiked[i] {
                self.period_backslip[i] += (x0 - x1).max(0.0);
            }
        }
        if t >= self.next_period_end - 1e-9 * self.setup.period {
            self.close_period();
            self.next_period_end += self.setup.period;
        }
        for e in &m.link_errors {
            self.max_tracking_error = self.max_tracking_error.max(e.abs());
        }
        self.compare_resting(t, dt, m, &theory_v);
        self.compare_spike_forces(t, m, theory);
        if m.sliding_back.contains(&true) {
            self.overload_steps += 1;
        }
        self.steps += 1;
        self.theory_skid_time += theory.skid_fraction() * dt;
        self.elapsed += dt;
        self.previous.t = t;
        self.previous.com = com;
        self.previous.positions.clone_from(&m.positions);
        self.previous.velocities.0.clone_from(&m.velocities);
        let previous = &mut self.previous;
        std::mem::swap(&mut previous.theory_positions, &mut theory_x);
        std::mem::swap(&mut previous.velocities.1, &mut theory_v);
        self.theory_now = (theory_x, theory_v);
    }

    /// Σλ of the step against N λ* of the theory. Rapier integrates
    /// symplectically (v_{k+1} = v_k + dt a, x_{k+1} = x_k + dt v_{k+1}), so
    /// with positions on the gait, the velocities are the gait's at half
    /// steps and the impulse of the step ending at t_{k+1} is the theory's
    /// over [t_k − dt/2, t_k + dt/2]: the comparison uses that interval
    /// (second half of the previous theory step, first half of this one).
    fn compare_spike_forces(&mut self, t: f64, m: &WormMeasurement, theory: &WormTheory) {
        let force_sum: f64 = m.spike_forces.iter().sum();
        self.max_spike_force_sum = self.max_spike_force_sum.max(force_sum);
        let largest = m.spike_forces.iter().copied().fold(0.0, f64::max);
        self.max_spike_force = self.max_spike_force.max(largest);
        if force_sum <= UNLOADED * self.max_spike_force_sum {
            self.unloaded_steps += 1;
        }
        let (first, second) = theory.ground_sum_halves();
        if let Some(previous) = self.previous_second_half
            && t > self.setup.settle
        {
            let expected = 0.5 * (previous + first);
            self.force_error_sq += (force_sum - expected).powi(2);
            self.force_norm_sq += expected.powi(2);
        }
        self.previous_second_half = Some(second);
    }

    fn close_period(&mut self) {
        for slip in &mut self.period_backslip {
            self.max_backslip = self.max_backslip.max(*slip);
            *slip = 0.0;
        }
    }

    /// One step of the power balance, sim and theory.
    fn add_power(
        &mut self,
        (t, dt): (f64, f64),
        m: &WormMeasurement,
        theory: &WormTheory,
        (positions, after): (&[f64], &[f64]),
    ) {
        let theory_before = &self.previous.velocities.1;
        self.power.0.add(dt, m.work, m.kinetic);
        let velocities = (theory_before.as_slice(), after);
        let work = theory
            .last_work()
            .unwrap_or_else(|| Work::closing_step(&self.setup, (t, dt), positions, velocities));
        let kinetic = (
            self.setup.kinetic_energy(velocities.0),
            self.setup.kinetic_energy(after),
        );
        self.power.1.add(dt, work, kinetic);
    }

    fn compare_resting(&mut self, t: f64, dt: f64, m: &WormMeasurement, theory_v: &[f64]) {
        let sim = |i: usize| self.setup.rests(i, m.velocities[i]);
        let points = m.velocities.len();
        if !(0..points).any(sim) {
            self.sim_skid_steps += 1;
        }
        if let Some(step) = self.setup.gait_step {
            // A step straddling a gait-step boundary mixes two modes.
            let phase = t / step;
            if (phase - phase.round()).abs() * step < dt {
                return;
            }
        }
        self.rest_compared += 1;
        let threshold = self.setup.rest_speed;
        let undecided = |v: f64| v.abs() > threshold / REST_BAND && v.abs() < threshold * REST_BAND;
        let theory = |i: usize| self.setup.rests(i, theory_v[i]);
        let agree = (0..points).all(|i| sim(i) == theory(i) || undecided(theory_v[i]));
        if agree {
            self.rest_equal += 1;
        }
    }

    /// x* of (sim, theory) at the last recorded step.
    pub fn last(&self) -> (f64, f64) {
        self.previous.com
    }

    /// Finishes the last (possibly partial) period's back-slip.
    pub fn finish(&mut self) {
        self.close_period();
    }

    /// Mean c.o.m. speed over whole periods after `settle`, (sim, theory); None if
    /// the run holds fewer than one whole period after it.
    pub fn mean_speeds(&self) -> Option<(f64, f64)> {
        let (a, b) = (self.marks.first()?, self.marks.last()?);
        let span = (self.marks.len() - 1) as f64 * self.setup.period;
        (span > 0.0).then(|| ((b.0 - a.0) / span, (b.1 - a.1) / span))
    }

    /// Mean speed of every point over the same window as [`Self::mean_speeds`], (sim, theory).
    pub fn point_speeds(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let [(sim0, theory0), (sim1, theory1)] = self.point_marks.as_ref()?;
        let span = (self.marks.len() - 1) as f64 * self.setup.period;
        let speeds = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| (b - a) / span).collect();
        (span > 0.0).then(|| (speeds(sim0, sim1), speeds(theory0, theory1)))
    }

    /// Fraction of compared steps in which the simulated resting set equals the theory's.
    pub fn resting_agreement(&self) -> f64 {
        if self.rest_compared == 0 {
            1.0
        } else {
            self.rest_equal as f64 / self.rest_compared as f64
        }
    }

    /// RMS of Σλ_sim − N λ*_theory relative to the RMS of N λ*, after `settle`;
    /// None when the theory's spike resultant vanishes (uniform skidding).
    pub fn spike_force_rms_error(&self) -> Option<f64> {
        (self.force_norm_sq > 0.0).then(|| (self.force_error_sq / self.force_norm_sq).sqrt())
    }

    /// Fraction of steps in which no spiked point rested (sim) / time skidding (theory).
    pub fn skid_fractions(&self) -> (f64, f64) {
        let steps = self.steps.max(1) as f64;
        (
            self.sim_skid_steps as f64 / steps,
            self.theory_skid_time / self.elapsed.max(f64::MIN_POSITIVE),
        )
    }

    /// Steps recorded.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The setup this track compares with.
    pub fn setup(&self) -> &TrackSetup {
        &self.setup
    }
}
