//! Controllers that close a loop (the `control` layer): they read a
//! worm's state and choose what its drive does next, the next cycle's gait
//! (gear shift) or the links' input forces (λ-tracking). The simulation and
//! the theory each run their own instance on their own state, so the
//! comparison stays honest. This layer sits above `theory` and `gait` and
//! reads both; the theory's reference integrator drives a λ-tracking loop
//! through its own `ClosedLoop` trait, which [`Tracking`] implements, and
//! the schedules controllers read are plain functions of time in `time`.
//!
//! - [`interface`]: the one interface all of them have ([`Controller`]).
//! - [`hilly`]: HILLY's gear shift, brake and throttle (spec 02 §2.4–§2.5).
//! - [`adaptive`]: λ-tracking with an adaptive gain, Adaptors 1–5 (spec 03 §3).
//! - [`cycles`]: the cycles a controller chose, and the book's forecast chain.
//! - [`gears`]: one controller instance on one worm's gait in a run.

pub mod adaptive;
pub mod cycles;
pub mod gears;
pub mod hilly;
pub mod interface;

pub use adaptive::{AdaptiveGain, AdaptiveLaw, Adaptor, Tracking, error_norm};
pub use cycles::{Cycle, CycleLog, forecast};
pub use gears::{Decision, GearController, LoadAt, Rule};
pub use hilly::{Choice, Hilly, HillyWorm, Tools};
pub use interface::{Command, Controller, Feedback, LinkFeedback};
