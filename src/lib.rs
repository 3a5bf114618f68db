//! Vermis: worm-like locomotion robots simulated on rapier inside Bevy, and
//! checked against the analytic theory of worm locomotion (Steigenberger &
//! Behn, *Worm-like Locomotion Systems*, 2012; see the repository's spec).
//!
//! Layers, each depending only on those above it:
//! [`theory`] → [`gait`] → [`scene`] → [`physics`] → [`plugin`] → [`report`].

#[cfg(feature = "gui")]
pub mod app;
pub mod gait;
pub mod physics;
pub mod plugin;
pub mod report;
pub mod scene;
pub mod session;
pub mod sweep;
pub mod theory;
