//! Gear changes at given times (`GearSchedule` in the scene): the gait's a
//! from each listed time on, taking effect at the first cycle that starts
//! at or after it, so link lengths stay continuous (spec 02 §2.3: every
//! link is back at l0 at a cycle's end).

/// A sorted list of (time, a).
#[derive(Clone, Debug, PartialEq)]
pub struct GearSchedule {
    changes: Vec<(f64, usize)>,
}

impl GearSchedule {
    /// The schedule of `changes`, times increasing (the scene validates it).
    pub fn new(changes: Vec<(f64, usize)>) -> Self {
        Self { changes }
    }

    /// The a of a cycle starting at `t`: the last change at or before it,
    /// else `initial`.
    pub fn resting_at(&self, t: f64, initial: usize) -> usize {
        self.changes
            .iter()
            .take_while(|(at, _)| *at <= t)
            .last()
            .map_or(initial, |&(_, a)| a)
    }
}
