//! The worms of a run as a film shows them: what the samples do not say
//! (gait, rest length, the points' height, which points rest, the
//! controller's cycles) and the terrain they move on.

use crate::control::Cycle;
use crate::gait::Gait;
use crate::picture::{Foot, WormLook};
use crate::report::recorder::WormSample;
use crate::report::track::TrackSetup;
use crate::scene::Terrain;
use crate::session::Session;

/// Worms a film shows at most, one lane each: a herd's first ones.
pub const MAX_LANES: usize = 8;

/// One worm of the film.
#[derive(Clone, Debug)]
pub struct Actor {
    gait: Gait,
    rest_length: f64,
    /// Height of its points' centres above the ground.
    height: f64,
    /// Which points rest: the report's and the app's one rule.
    setup: TrackSetup,
    /// Its controller's cycles over the whole run (none without one).
    cycles: Vec<Cycle>,
}

/// The worms of a run (the first [`MAX_LANES`]) and their terrain.
#[derive(Clone, Debug)]
pub struct Cast {
    /// The ground they move on.
    pub terrain: Terrain,
    actors: Vec<Actor>,
    /// Worms in the run, shown or not.
    pub worms: usize,
}

impl Cast {
    /// The cast of a run's sessions (one, or a herd's worlds in scene order).
    pub fn of(sessions: &[Session]) -> Self {
        let mut actors = Vec::new();
        let mut worms = 0;
        for session in sessions {
            for (w, spec) in session.scene.worms.iter().enumerate() {
                worms += 1;
                if actors.len() == MAX_LANES {
                    continue;
                }
                let cycles = session.controls.get(w).and_then(|c| c.cycles());
                actors.push(Actor {
                    gait: spec.gait(),
                    rest_length: spec.rest_length,
                    height: session.latest[w].heights.first().copied().unwrap_or(0.0),
                    setup: session.tracks[w].setup().clone(),
                    cycles: cycles.map(|log| log.cycles.clone()).unwrap_or_default(),
                });
            }
        }
        let terrain = sessions
            .first()
            .map(|s| s.scene.terrain.clone())
            .unwrap_or_default();
        Self {
            terrain,
            actors,
            worms,
        }
    }

    /// The worms shown, in lanes from the first down.
    pub fn actors(&self) -> &[Actor] {
        &self.actors
    }
}

impl Actor {
    /// The drawing's length unit for this worm.
    pub fn unit(&self) -> f32 {
        crate::picture::view_unit(&self.gait, self.rest_length)
    }

    /// How each point of `sample` meets the ground, into `feet`.
    pub fn feet_into(&self, sample: &WormSample, feet: &mut Vec<Foot>) {
        feet.clear();
        let velocities = sample.velocities().iter().enumerate();
        feet.extend(velocities.map(|(i, &v)| self.setup.foot(i, v)));
    }

    /// Worm `index` at time `t` of `sample`, its feet in `feet`.
    pub fn look<'a>(
        &'a self,
        index: usize,
        t: f64,
        sample: &WormSample<'a>,
        feet: &'a [Foot],
    ) -> WormLook<'a> {
        let begun = self.cycles.partition_point(|c| c.t <= t);
        WormLook {
            index,
            gait: &self.gait,
            rest_length: self.rest_length,
            positions: sample.positions(),
            feet,
            height: self.height,
            theory: sample.theory_positions(),
            cycles: &self.cycles[..begun],
        }
    }
}
