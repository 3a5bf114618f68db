//! A run of cycles as the forecast sees it: the centre at the start of each
//! cycle, the gait chosen for it, and where the chain stops. This is the
//! book's own computation of Figs. 2.37–2.43 (spec 02 §2.4: "the hill
//! profile is fully known, so the next cycle can be forecast"), the centre
//! moving by d* = ε l0 (N − a) per cycle.

use super::hilly::{Choice, Hilly};

/// One gait cycle (`report.json`'s `control.cycles` entries).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Start time.
    pub t: f64,
    /// Arc length of the centre of mass at the start.
    pub s: f64,
    /// a.
    pub resting: usize,
    /// ε.
    pub amplitude: f64,
    /// B.
    pub brake: f64,
    /// ε' where HILLY 2's throttle holds the stroke below the gait's ε
    /// (`None` at the gait's own stroke).
    pub throttle: Option<f64>,
}

/// The cycles of a run and, if the controller had to stop, why.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CycleLog {
    /// Every cycle, in order.
    pub cycles: Vec<Cycle>,
    /// Why no gear was feasible, if that ended the run.
    pub stopped: Option<String>,
}

impl CycleLog {
    /// The mean speed of the cycles, ε l0 Σ (N − a)/(L T) in general form:
    /// Σ d*_k / (L T), d*_k = ε_k l0 (N − a_k).
    pub fn mean_speed(&self, points: usize, rest_length: f64, period: f64) -> f64 {
        let distance: f64 = self
            .cycles
            .iter()
            .map(|c| c.amplitude * rest_length * (points - c.resting) as f64)
            .sum();
        distance / (self.cycles.len() as f64 * period)
    }

    /// The gears as the book prints them, e.g. `6666555566645566666`.
    pub fn gears(&self) -> String {
        gear_string(self.cycles.iter().map(|c| c.resting))
    }
}

/// Gears as the book prints them, one digit per cycle (a ≥ 10 in brackets).
pub fn gear_string(gears: impl Iterator<Item = usize>) -> String {
    gears
        .map(|a| match a {
            0..=9 => a.to_string(),
            _ => format!("({a})"),
        })
        .collect()
}

/// Chains `cycles` forecasts of `hilly` from the centre at `s0` and t = 0,
/// with `load(s)` = Γ at arc length s; stops early where no gear is feasible.
pub fn forecast(hilly: &mut Hilly, s0: f64, cycles: usize, load: &dyn Fn(f64) -> f64) -> CycleLog {
    let worm = *hilly.worm();
    let mut log = CycleLog::default();
    let mut s = s0;
    for k in 0..cycles {
        match hilly.choose(s, load) {
            Ok(Choice {
                resting,
                amplitude,
                brake,
            }) => {
                log.cycles.push(Cycle {
                    t: k as f64 * worm.period,
                    s,
                    resting,
                    amplitude,
                    brake,
                    throttle: (amplitude < worm.amplitude).then_some(amplitude),
                });
                s += amplitude * worm.rest_length * (worm.points - resting) as f64;
            }
            Err(reason) => {
                log.stopped = Some(reason);
                break;
            }
        }
    }
    log
}
