//! Runs a whole scene to its end without Bevy: what the plugin's headless
//! runs do, on plain [`Session`]s.
//!
//! Worms of one scene never touch each other (their points collide only
//! with the ground), so a herd runs as its rapier worlds
//! ([`ValidScene::worlds`]), stepped in parallel on every core; the worlds'
//! reports and trajectories are joined into the scene's, in its order. A
//! world steps exactly as in the plugin (control, drive, step, measure), so
//! both give the same trajectory bit for bit.

use std::time::Instant;

use rayon::prelude::*;

use crate::physics::PhysicsError;
use crate::report::{Recorder, Report};
use crate::scene::ValidScene;
use crate::session::{Session, Status};

/// A finished run of a scene: its worlds' sessions at their end.
pub struct FinishedRun {
    /// The sessions at their end: one, or a herd's worlds in scene order.
    pub sessions: Vec<Session>,
    /// Wall-clock time of the stepping (of the whole run under
    /// [`run_scene`], the worlds' setup included).
    pub wall_seconds: f64,
}

impl FinishedRun {
    /// The sessions, or the first blow-up among them.
    pub fn checked(sessions: Vec<Session>, wall_seconds: f64) -> Result<Self, PhysicsError> {
        let failed = sessions.iter().find_map(|s| match &s.status {
            Status::Failed(error) => Some(error.clone()),
            _ => None,
        });
        match failed {
            Some(error) => Err(error),
            None => Ok(Self {
                sessions,
                wall_seconds,
            }),
        }
    }

    /// The report of the whole scene: its worlds' worms in scene order.
    pub fn report(&self, scene_name: &str) -> Report {
        let mut reports = self.sessions.iter().map(|s| s.report(self.wall_seconds));
        let mut report = reports.next().expect("a run has a session");
        report.scene = scene_name.to_string();
        reports.for_each(|part| {
            report.worms.extend(part.worms);
            report.local_thresholds.extend(part.local_thresholds);
        });
        report
    }

    /// The whole scene's trajectory: the worlds' recorders, taken out of
    /// the sessions (no copy), side by side.
    pub fn take_recorder(&mut self) -> Recorder {
        let taken = self.sessions.iter_mut().map(|s| s.recorder.take());
        Recorder::side_by_side(taken.collect())
    }
}

/// Runs `scene` to its end, its worlds in parallel; the first blow-up if
/// any world blew up.
pub fn run_scene(scene: ValidScene) -> Result<FinishedRun, PhysicsError> {
    // Each world's setup (bodies, theories, period scans) runs in parallel
    // with its stepping.
    let started = Instant::now();
    let sessions: Vec<Session> = (scene.worlds().into_par_iter())
        .map(|part| {
            let mut session = Session::new(part);
            // A blow-up is kept in the session's status.
            let _ = session.run_to_end();
            session
        })
        .collect();
    FinishedRun::checked(sessions, started.elapsed().as_secs_f64())
}
