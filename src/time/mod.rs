//! Plain functions of time (the `time` layer, the bottom one): data
//! that change at given instants, read alike by the gait's drives, the
//! theory's integrators, the controllers and the simulation. They are data,
//! not controllers, so they sit below every layer that reads them. Plain
//! f64, no engine types.
//!
//! - [`schedule`]: a worm datum (stiffness, damping, a load) as a step or
//!   linear function of t (spec 03 §4.2, §4.4), spike failure windows
//!   (spec 03 §4.3) and gear changes at given times (spec 02 §2.3).

pub mod schedule;

pub use schedule::{GearSchedule, Interpolate, Scheduled, SpikeFailure, SpikeFailures};
