//! Plain rapier: the worm as rigid bodies, prismatic joints and contact hooks.
//!
//! No Bevy here. [`world::PhysicsWorld`] owns a rapier pipeline built from a
//! scene and steps it; [`worm`] builds one worm (a dynamic body per mass
//! point, a prismatic joint per link); [`ground`] holds the ground laws as a
//! [`rapier2d::pipeline::PhysicsHooks`] contact modifier; [`drive`] turns link
//! programs into joint-motor targets and applies loads and drag; [`measure`]
//! reads back positions, velocities, spike and link forces.
//!
//! Frame: the simulation's x axis runs along the ground in the worms' forward
//! direction and y is the ground normal. A slope is the same flat ground with
//! gravity tilted by the inclination, which adds exactly m g sin β to every
//! point's backward load, as spec 01 §7 has it.

pub mod drive;
pub mod ground;
pub mod measure;
pub mod world;
pub mod worm;

pub use measure::WormMeasurement;
pub use world::{PhysicsError, PhysicsWorld};
