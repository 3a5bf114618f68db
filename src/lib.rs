//! Vermis: worm-like locomotion robots simulated on rapier inside Bevy, and
//! checked against the analytic theory of worm locomotion (Steigenberger &
//! Behn, *Worm-like Locomotion Systems*, 2012; see the repository's spec).
//!
//! Layers (the guide's source map, docs/src/introduction.md), each depending only on those before it:
//! [`time`], [`terrain`] → [`theory`] → [`gait`] → [`control`] → [`scene`]
//! → [`picture`] → [`physics`] → [`report`] → [`session`] → [`run`],
//! [`animate`], `plugin` (feature `plugin`), [`sweep`], [`optimize`] → the
//! `app` (feature `gui`) and the `vermis` command. [`picture`] is what a
//! worm looks like (the app's view and the animations draw it). The layers up to [`control`] are plain f64 and never
//! see Bevy or rapier; nothing below the plugin sees Bevy, so without the
//! `plugin` feature the library builds without it. [`buffers`] is a helper
//! any layer may use.

// Every public item is documented; an undocumented one fails the build.
#![deny(missing_docs)]

pub mod animate;
#[cfg(feature = "gui")]
pub mod app;
pub mod buffers;
pub mod checksum;
pub mod control;
pub mod gait;
pub mod optimize;
pub mod physics;
pub mod picture;
#[cfg(feature = "plugin")]
pub mod plugin;
pub mod report;
pub mod run;
pub mod scene;
pub mod session;
pub mod sweep;
pub mod terrain;
pub mod theory;
pub mod time;

/// The rapier build Vermis runs on (`rapier2d-f64`, f64 throughout): add
/// your own bodies, colliders and joints with `vermis::rapier2d::prelude::*`
/// and they are the world's types, whatever rapier version your own
/// manifest would have picked. Rapier's speed cap is off in Vermis's
/// world: a body faster than one length unit per step stops the run
/// instead ([`physics::PhysicsWorld::speed_bound`]).
pub use rapier2d;

/// What an app embedding Vermis needs most: `use vermis::prelude::*;`.
pub mod prelude {
    pub use crate::physics::PhysicsError;
    #[cfg(feature = "plugin")]
    pub use crate::plugin::headless::{headless_app, run_headless};
    #[cfg(feature = "plugin")]
    pub use crate::plugin::{
        AlongGround, BlowUp, BrakeChanged, Gear, GearShifted, Point, PointForce, PointMode,
        PointPosition, PointVelocity, RunFinished, Simulation, SpikeFailed, SpikeFailure,
        TheoryMotion, TheoryPoint, VermisPlugin, VermisSystems, Worm, WormMode, WormMotion,
        single_threaded_fixed_schedules,
    };
    pub use crate::run::{FinishedRun, run_scene};
    pub use crate::scene::{Scene, SceneError};
    pub use crate::session::{Session, SessionError, Status};
}
