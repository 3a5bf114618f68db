//! The instants at which a worm's world changes by the scene's own
//! schedule (spec 03 §4.2–§4.4): spikes that break and are repaired,
//! actuators and loads that change, gears shifted at given times, ground
//! patches that come and go. The app marks them on its time axes.

use super::{ControlSpec, Drive, Load, Terrain, Value, WormSpec};

/// One scheduled change.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When.
    pub t: f64,
    /// What changes, in a few words.
    pub what: String,
}

impl WormSpec {
    /// The worm's scheduled changes on `terrain`, in time order (t > 0 and
    /// finite only: the start and "never" are not events).
    pub fn events(&self, terrain: &Terrain) -> Vec<Event> {
        let mut events = Vec::new();
        let mut add = |t: f64, what: String| {
            if t > 0.0 && t.is_finite() {
                events.push(Event { t, what });
            }
        };
        for failure in &self.spike_failures {
            add(failure.from, format!("spike {} off", failure.point));
            add(failure.to, format!("spike {} on", failure.point));
        }
        if let Drive::ViscoElastic {
            stiffness, damping, ..
        } = &self.drive
        {
            for (name, value) in [("c", stiffness), ("k00", damping)] {
                if let Value::Schedule(schedule) = value {
                    for &(t, v) in &schedule.points {
                        add(t, format!("{name} = {v}"));
                    }
                }
            }
        }
        if let Load::Schedule(schedule) = &self.load {
            for &(t, v) in &schedule.points {
                add(t, format!("Γ = {v}"));
            }
        }
        if let Some(ControlSpec::GearSchedule(changes)) = &self.control {
            for change in changes {
                add(change.at, format!("gear a = {}", change.resting));
            }
        }
        for (k, patch) in terrain.patches.iter().enumerate() {
            if let Some(window) = patch.during {
                add(window.from, format!("patch {k} on"));
                add(window.to, format!("patch {k} off"));
            }
        }
        events.sort_by(|a, b| a.t.total_cmp(&b.t));
        events
    }
}
