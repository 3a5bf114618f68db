//! Scene files (RON): the schema of DESIGN.md's "Scene file" contract, its
//! defaults, and validation with errors that name file, line, column and field.
//!
//! Loading is two passes. [`schema`] deserialises with unknown fields refused
//! (serde/ron report syntax and type errors with their position); then
//! [`validate`] checks the values against the model's limits (N ≥ 2,
//! 1 ≤ a ≤ N − 1, positive masses and periods, link lengths that stay > 0, …)
//! and [`locate`] finds the offending field in the source text, so a
//! semantic error points at the same line a syntax error would.

pub mod builder;
pub mod control;
pub mod error;
pub mod events;
pub mod limits;
pub mod locate;
pub mod model;
pub mod overrides;
pub mod profile_file;
pub mod schema;
pub mod validate;

pub use error::SceneError;
pub use schema::*;

use std::path::Path;

impl Scene {
    /// Reads, parses and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
        let index = locate::FieldIndex::new(text);
        let mut scene: Scene =
            ron::from_str(text).map_err(|e| error::from_ron(e, text, &index, file))?;
        (scene.terrain.shape.read_file(file))
            .map_err(|reason| error::Issue::new("terrain.shape.path", reason))
            .map_err(|issue| error::from_issue(issue, text, &index, file))?;
        scene.fill_defaults();
        validate::validate(&scene).map_err(|issue| error::from_issue(issue, text, &index, file))?;
        Ok(scene)
    }

    /// The scene with its duration replaced if `duration` is given (the
    /// `--duration` of `run`, `theory` and `sweep`), validated like the file.
    pub fn with_duration(mut self, duration: Option<f64>) -> Result<Scene, String> {
        let Some(duration) = duration else {
            return Ok(self);
        };
        self.duration = duration;
        validate::validate(&self)
            .map_err(|issue| format!("--duration {duration}: {}: {}", issue.field, issue.reason))?;
        Ok(self)
    }
}
