//! Per-step comparison of one simulated worm with its theory.

use crate::gait::Gait;
use crate::physics::WormMeasurement;
use crate::theory::{CentralEquation, LinkProgram};

/// Relative velocity threshold under which a point counts as resting:
/// 1e-2 of the gait's characteristic speed (stroke / period).
const REST_THRESHOLD: f64 = 1e-2;

/// What a track needs to know about the worm and its gait.
#[derive(Clone, Debug)]
pub struct TrackSetup {
    pub spiked: Vec<bool>,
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
}

impl TrackSetup {
    /// The setup for a gait on a worm with spike set `spiked` and rest length l0.
    pub fn new(gait: &Gait, spiked: Vec<bool>, rest_length: f64, settle: f64) -> Self {
        let period = gait.period();
        let (stroke, gait_step) = match gait {
            Gait::Constructed(g) => {
                let d = g.data();
                (d.amplitude * d.rest_length, Some(period / d.points as f64))
            }
            Gait::Harmonic(h) => (
                h.links
                    .iter()
                    .map(|l| l.amplitude.abs())
                    .fold(0.0, f64::max),
                None,
            ),
        };
        Self {
            spiked,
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
}

/// Running statistics of one worm: simulation and theory side by side.
#[derive(Clone, Debug)]
pub struct WormTrack {
    setup: TrackSetup,
    previous: LastStep,
    next_mark: f64,
    /// x* of (sim, theory) at every period boundary from `settle` on.
    pub marks: Vec<(f64, f64)>,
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
}

impl WormTrack {
    /// Starts a track from the state at t = 0.
    pub fn new(setup: TrackSetup, start: &WormMeasurement, theory: &CentralEquation) -> Self {
        let first = (start.centre_of_mass(), theory.centre_of_mass());
        Self {
            next_mark: setup.settle,
            next_period_end: setup.period,
            period_backslip: vec![0.0; setup.spiked.len()],
            previous: LastStep {
                t: 0.0,
                com: first,
                positions: start.positions.clone(),
            },
            marks: Vec::new(),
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
            setup,
        }
    }

    /// Folds in the state after a step ending at `t`; `theory` has been advanced to `t`.
    pub fn record(&mut self, t: f64, m: &WormMeasurement, theory: &CentralEquation) {
        let LastStep {
            t: t0,
            com: (sim0, theory0),
            ..
        } = self.previous;
        let dt = t - t0;
        let com = (m.centre_of_mass(), theory.centre_of_mass());
        while t >= self.next_mark - 1e-9 * self.setup.period {
            let f = ((self.next_mark - t0) / dt).clamp(0.0, 1.0);
            self.marks
                .push((sim0 + f * (com.0 - sim0), theory0 + f * (com.1 - theory0)));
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
        self.compare_resting(t, dt, m, theory);
        self.compare_spike_forces(t, m, theory);
        self.steps += 1;
        self.theory_skid_time += theory.state().skid_fraction * dt;
        self.elapsed += dt;
        self.previous.t = t;
        self.previous.com = com;
        self.previous.positions.clone_from(&m.positions);
    }

    /// Σλ of the step against N λ* of the theory. Rapier integrates
    /// symplectically (v_{k+1} = v_k + dt a, x_{k+1} = x_k + dt v_{k+1}), so
    /// with positions on the gait, the velocities are the gait's at half
    /// steps and the impulse of the step ending at t_{k+1} is the theory's
    /// over [t_k − dt/2, t_k + dt/2]: the comparison uses that interval
    /// (second half of the previous theory step, first half of this one).
    fn compare_spike_forces(&mut self, t: f64, m: &WormMeasurement, theory: &CentralEquation) {
        let force_sum: f64 = m.spike_forces.iter().sum();
        self.max_spike_force_sum = self.max_spike_force_sum.max(force_sum);
        let (first, second) = theory.state().lambda_star_halves;
        if let Some(previous) = self.previous_second_half
            && t > self.setup.settle
        {
            let expected = theory.worm().points() as f64 * 0.5 * (previous + first);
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

    fn compare_resting(&mut self, t: f64, dt: f64, m: &WormMeasurement, theory: &CentralEquation) {
        let resting = |v: &[f64]| -> Vec<bool> {
            v.iter()
                .zip(&self.setup.spiked)
                .map(|(v, k)| *k && v.abs() < self.setup.rest_speed)
                .collect()
        };
        let sim = resting(&m.velocities);
        if !sim.iter().any(|r| *r) {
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
        if sim == resting(&theory.velocities()) {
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

    /// The setup this track compares with.
    pub fn setup(&self) -> &TrackSetup {
        &self.setup
    }
}
