//! Vermis acceptance tests: one test binary (Bevy links once), one module per layer.

mod adaptive;
mod allocations;
#[cfg(feature = "cli")]
mod animate;
#[cfg(all(feature = "gui", feature = "cli"))]
mod app;
mod book;
mod book_hills;
mod brake;
#[cfg(feature = "cli")]
mod cli;
mod commanded;
mod controllers;
mod docs;
mod dynamic;
mod engine_limits;
mod exact_ground;
#[cfg(all(feature = "gui", feature = "cli"))]
mod exits;
mod friction;
mod gait;
mod golden;
mod herds;
mod hills;
mod hilly;
mod hilly_2;
mod hooks;
mod hostile;
mod names;
mod optimize;
mod payload;
mod physics;
mod plugin;
mod plugin_components;
mod public_api;
#[cfg(feature = "assets")]
mod scene_assets;
mod scene_text;
mod scenes;
mod soliton;
mod support;
mod sweep;
mod terrain;
mod theory;
