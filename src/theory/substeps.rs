//! The outer loop shared by the fine-stepping integrators
//! ([`super::dynamic`], [`super::kinematic_ground`]): one advance of the
//! simulation's dt in an even number of equal sub-steps, with the ground
//! impulses summed per point and per half (the report compares a step's
//! spike impulses on the staggered grid, see `report::track`).

use super::dynamic::Work;

/// What one advance yields besides the new state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AdvanceTally {
    /// Mean ground force of every point.
    pub ground_forces: Vec<f64>,
    /// Σ of the ground forces averaged over the first and the second half.
    pub ground_sum_halves: (f64, f64),
    /// Fraction of the sub-steps that ended with no point at rest.
    pub skid_fraction: f64,
}

/// Advances by `dt` in an even number of sub-steps of at most `max_substep`:
/// `substep(k, h, impulses)` takes sub-step k of length h, adds each point's
/// ground impulse, and says whether no point rests after it. The tally's
/// buffers are reused (`ground_forces` carries the impulses meanwhile).
pub fn advance_in_substeps(
    dt: f64,
    max_substep: f64,
    tally: &mut AdvanceTally,
    mut substep: impl FnMut(usize, f64, &mut [f64]) -> bool,
) {
    let half = ((0.5 * dt / max_substep).ceil() as usize).max(1);
    let h = dt / (2 * half) as f64;
    let impulses = &mut tally.ground_forces;
    impulses.fill(0.0);
    let mut first_half = 0.0;
    let mut skidding = 0;
    for k in 0..2 * half {
        if substep(k, h, impulses) {
            skidding += 1;
        }
        if k + 1 == half {
            first_half = impulses.iter().sum::<f64>();
        }
    }
    let total: f64 = impulses.iter().sum();
    impulses.iter_mut().for_each(|i| *i /= dt);
    tally.ground_sum_halves = (2.0 * first_half / dt, 2.0 * (total - first_half) / dt);
    tally.skid_fraction = skidding as f64 / (2 * half) as f64;
}

/// The clock of a fine-stepping integrator and what its last advance yielded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FineClock {
    /// The integrator's time.
    pub t: f64,
    /// Longest sub-step.
    pub max_substep: f64,
    /// What the last advance yielded.
    pub tally: AdvanceTally,
    /// Work done during the last advance.
    pub work: Work,
}

impl FineClock {
    /// At t = 0, for `points` points, with sub-steps of at most `max_substep`.
    pub fn new(max_substep: f64, points: usize) -> Self {
        Self {
            max_substep,
            tally: AdvanceTally {
                ground_forces: vec![0.0; points],
                ..AdvanceTally::default()
            },
            ..Self::default()
        }
    }
}

/// An integrator that advances in fine sub-steps: the reference integrator
/// of dynamic drives and the kinematic drive on any ground.
pub trait FineStepper {
    /// The integrator's clock.
    fn clock(&self) -> &FineClock;
    /// The clock, mutably.
    fn clock_mut(&mut self) -> &mut FineClock;
    /// Mass points N.
    fn points(&self) -> usize;
    /// One sub-step [t, t + h]; adds every point's ground impulse and the work done.
    fn substep(&mut self, t: f64, h: f64, impulses: &mut [f64]);
    /// Point `i` is at rest on a law that holds it.
    fn rests(&self, i: usize) -> bool;

    /// Points at rest on a law that holds them.
    fn resting(&self) -> Vec<bool> {
        (0..self.points()).map(|i| self.rests(i)).collect()
    }

    /// Advances by `dt` in an even number of equal sub-steps.
    fn advance(&mut self, dt: f64) {
        let (t, max_substep) = (self.clock().t, self.clock().max_substep);
        self.clock_mut().work = Work::default();
        let mut tally = std::mem::take(&mut self.clock_mut().tally);
        let points = self.points();
        advance_in_substeps(dt, max_substep, &mut tally, |k, h, impulses| {
            self.substep(t + k as f64 * h, h, impulses);
            !(0..points).any(|i| self.rests(i))
        });
        let clock = self.clock_mut();
        clock.t += dt;
        clock.tally = tally;
    }
}
