//! One controller instance on one worm's gait: at the start of every cycle
//! it decides the cycle's gear (and stroke) from the centre's arc length at
//! that moment, and keeps the log. The simulation and the theory each run
//! one on their own state (the `control` layer).

use std::sync::Arc;

use super::cycles::{Cycle, CycleLog};
use super::hilly::Hilly;
use super::interface::{Command, Controller, Feedback};
use crate::gait::{Gait, ShiftingGait};
use crate::time::GearSchedule;

/// Γ(s): the load on a point at arc length s (constant loads plus the
/// terrain's m g sin β(s)).
pub type LoadAt = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// What decides the gears.
#[derive(Clone)]
pub enum Rule {
    /// HILLY's forecast on the terrain's loads.
    Hilly(Hilly, LoadAt),
    /// Gears at given times.
    Schedule(GearSchedule),
}

/// A cycle a controller has just decided.
pub struct Decision<'a> {
    /// The gait from now on.
    pub gait: &'a ShiftingGait,
    /// The forward sliding friction F+ on every spike that realises the
    /// cycle's brake B: the N − a sliding spikes then act at the centre
    /// as ((N − a)/N) F+ = B (spec 02 §2.5, the remarks after Prop. 2.22).
    pub brake_friction: f64,
}

/// A controller with the gait it drives and the cycles it chose.
#[derive(Clone)]
pub struct GearController {
    rule: Rule,
    gait: ShiftingGait,
    log: CycleLog,
}

impl GearController {
    /// A controller of `gait` by `rule`; no cycle decided yet.
    pub fn new(rule: Rule, gait: ShiftingGait) -> Self {
        Self {
            rule,
            gait,
            log: CycleLog::default(),
        }
    }

    /// Before the step from `t` to `t + dt`: if the next cycle starts within
    /// it, decides that cycle from the centre at `centre` (its arc length now;
    /// the gait's rates vanish at a cycle's end, so it is the centre at the
    /// cycle start to O(dt³)) and returns the changed gait and brake.
    pub fn before_step(&mut self, t: f64, dt: f64, centre: f64) -> Option<Decision<'_>> {
        let k = self.log.cycles.len();
        let period = self.gait.base().period;
        let start = k as f64 * period;
        if self.log.stopped.is_some() || t + dt <= start + 1e-9 * dt {
            return None;
        }
        let base = *self.gait.base();
        let block = |a: usize| (0..a).collect::<Vec<usize>>();
        let choice = match &mut self.rule {
            Rule::Hilly(hilly, load) => hilly
                .choose(centre, load.as_ref())
                .map(|c| (block(c.resting), c.amplitude, c.brake)),
            Rule::Schedule(schedule) => Ok((
                schedule.mode_at(start, self.gait.first_mode()).to_vec(),
                base.amplitude,
                0.0,
            )),
        };
        let (mode, amplitude, brake) = choice.unwrap_or_else(|reason| {
            self.log.stopped = Some(reason);
            let last = self.log.cycles.last().map_or(base.resting, |c| c.resting);
            (block(last), 0.0, 0.0)
        });
        self.log.cycles.push(Cycle {
            t: start,
            s: centre,
            resting: mode.len(),
            amplitude,
            brake,
            throttle: (amplitude > 0.0 && amplitude < base.amplitude).then_some(amplitude),
        });
        let sliding = (base.points - mode.len()) as f64;
        self.gait = self.gait.with_cycle(k, mode, amplitude);
        Some(Decision {
            gait: &self.gait,
            brake_friction: brake * base.points as f64 / sliding,
        })
    }

    /// The cycles so far (a stopped worm's resting cycle included).
    pub fn log(&self) -> &CycleLog {
        &self.log
    }
}

impl Controller for GearController {
    /// At a cycle start within the coming step: the cycle's gait and the
    /// brake that realises it.
    fn control(&mut self, feedback: &Feedback<'_>, command: &mut Command) {
        if feedback.is_final() {
            return;
        }
        if let Some(cycle) = self.before_step(feedback.t, feedback.dt, feedback.centre) {
            command.gait = Some(Arc::new(Gait::Shifting(cycle.gait.clone())));
            command.brake_friction = Some(cycle.brake_friction);
        }
    }

    fn cycles(&self) -> Option<&CycleLog> {
        Some(self.log())
    }
}
