//! Vermis acceptance tests: one test binary (Bevy links once), one module per layer.

mod gait;
mod physics;
mod support;
mod theory;
