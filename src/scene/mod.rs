//! Scene files (RON): the schema of the scene reference
//! (docs/src/scenes.md), its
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
pub mod input;
pub mod limits;
pub mod locate;
pub mod model;
pub mod names;
pub mod overrides;
pub mod profile_file;
pub mod schema;
pub mod validate;

pub use error::SceneError;
pub use schema::*;

use std::path::Path;

/// A scene that passed validation: what a [`crate::session::Session`] and
/// the plugin's `Simulation` take, so that nothing unvalidated (a
/// short `Loads` list, an impossible gait) reaches the engine. Only
/// validation makes one: [`Scene::load`], [`Scene::parse`], the builder
/// and [`Scene::validated`]. It reads as the scene it holds; to change
/// it, take the scene out ([`ValidScene::into_scene`]) and validate again.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidScene(Scene);

impl ValidScene {
    /// The scene, to edit (validate it again to run it).
    pub fn into_scene(self) -> Scene {
        self.0
    }

    /// The rapier worlds the scene runs as: itself, or a herd's groups of
    /// [`limits::WORMS_PER_WORLD`] worms (valid as parts of a valid scene:
    /// the rules are per worm, and a part has fewer points and names).
    pub fn worlds(self) -> Vec<ValidScene> {
        if limits::one_world(&self) {
            return vec![self];
        }
        let scene = self.0;
        let group = |worms: &[WormSpec]| {
            ValidScene(Scene {
                worms: worms.to_vec(),
                ..scene.clone()
            })
        };
        scene
            .worms
            .chunks(limits::WORMS_PER_WORLD)
            .map(group)
            .collect()
    }
}

impl std::ops::Deref for ValidScene {
    type Target = Scene;

    fn deref(&self) -> &Scene {
        &self.0
    }
}

impl Scene {
    /// The scene if it is valid, or the first rule it breaks (a scene
    /// built or changed in code; a file's errors are located by
    /// [`Scene::parse`]).
    pub fn validated(mut self) -> Result<ValidScene, error::Issue> {
        self.fill_defaults();
        validate::validate(&self)?;
        Ok(ValidScene(self))
    }

    /// Reads, parses and validates a scene file (at most
    /// [`input::MAX_SCENE_BYTES`], read as UTF-8).
    pub fn load(path: &Path) -> Result<ValidScene, SceneError> {
        let text = input::read_bounded(path, input::MAX_SCENE_BYTES).map_err(|e| match e {
            input::ReadError::Io(source) => SceneError::Io {
                file: path.to_path_buf(),
                source,
            },
            other => error::unreadable(path, &other),
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene `text`; `file` names it in errors, and a
    /// terrain profile (`File`) is read relative to its folder.
    pub fn parse(text: &str, file: &Path) -> Result<ValidScene, SceneError> {
        Scene::parse_with(text, file, &mut profile_file::read)
    }

    /// [`Scene::parse`] with the terrain profile read by `read_profile`
    /// (path in the scene, scene file), as the plugin's asset loader reads
    /// it through the asset server.
    pub fn parse_with(
        text: &str,
        file: &Path,
        read_profile: &mut profile_file::Reader<'_>,
    ) -> Result<ValidScene, SceneError> {
        let text = input::without_bom(text);
        input::check(text).map_err(|refusal| {
            let before = locate::FieldIndex::new(&text[..refusal.offset]);
            error::at_offset(refusal.reason, text, &before, refusal.offset, file)
        })?;
        let index = locate::FieldIndex::new(text);
        let mut scene: Scene =
            ron::from_str(text).map_err(|e| error::from_ron(e, text, &index, file))?;
        (scene.terrain.shape.read_file_with(file, read_profile))
            .map_err(|reason| error::Issue::new("terrain.shape.path", reason))
            .map_err(|issue| error::from_issue(issue, text, &index, file))?;
        scene.fill_defaults();
        validate::validate(&scene).map_err(|issue| error::from_issue(issue, text, &index, file))?;
        Ok(ValidScene(scene))
    }
}

impl ValidScene {
    /// The scene with its duration replaced if `duration` is given (the
    /// `--duration` of `run`, `theory` and `sweep`), validated like the file.
    pub fn with_duration(self, duration: Option<f64>) -> Result<ValidScene, String> {
        let Some(duration) = duration else {
            return Ok(self);
        };
        let mut scene = self.0;
        scene.duration = duration;
        (scene.validated())
            .map_err(|issue| format!("--duration {duration}: {}: {}", issue.field, issue.reason))
    }
}
