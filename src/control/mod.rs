//! Controllers that close a loop (DESIGN.md layer `control`): they read a
//! worm's state at the end of each gait cycle and choose the next cycle's
//! gait. The simulation and the theory each run their own instance on
//! their own state, so the comparison stays honest.
//!
//! - [`hilly`]: HILLY's gear shift, brake and throttle (spec 02 §2.4–§2.5).
//! - [`schedule`]: gear changes at given times (`GearSchedule`).
//! - [`cycles`]: the cycles a controller chose, and the book's forecast chain.
//! - [`gears`]: one controller instance on one worm's gait in a run.

pub mod cycles;
pub mod gears;
pub mod hilly;
pub mod schedule;

pub use cycles::{Cycle, CycleLog, forecast};
pub use gears::{GearController, LoadAt, Rule};
pub use hilly::{Choice, Hilly, HillyWorm, Tools};
pub use schedule::GearSchedule;
