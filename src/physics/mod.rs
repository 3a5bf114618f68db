//! Plain rapier: the worm as rigid bodies, motorised link joints and contact hooks.
//!
//! No Bevy here. [`world::PhysicsWorld`] owns a rapier pipeline built from a
//! scene and steps it; [`worm`] builds one worm (a dynamic body per mass
//! point, a motorised joint per link); [`ground`] holds the ground laws as a
//! [`rapier2d::pipeline::PhysicsHooks`] contact modifier; [`drive`] turns link
//! programs into joint-motor targets and applies loads and drag; [`measure`]
//! reads back positions, velocities, spike and link forces.
//!
//! Frame ([`terrain`]): on a straight terrain the simulation's x axis runs
//! along the ground in the worms' forward direction and y is the ground
//! normal; a slope is the same flat ground with gravity tilted by the
//! inclination, which adds exactly m g sin β to every point's backward
//! load, as spec 01 §7 has it. On a curved terrain the worms ride on the
//! profile in the plane under real gravity, and every point is measured at
//! its foot on the terrain (arc length, tangential velocity).

pub mod chain;
pub mod drive;
pub mod ground;
pub mod hooks;
pub mod measure;
pub mod point;
pub mod terrain;
pub mod timing;
pub mod work;
pub mod world;
pub mod worm;

pub use measure::WormMeasurement;
pub use world::{BrakeError, PhysicsError, PhysicsWorld};
