//! Scene files as Bevy assets (feature `assets`): add [`VermisScenesPlugin`]
//! and put a [`SceneSource`] on an entity; the entity becomes the
//! [`Simulation`] of that file, and again of every saved version when the
//! app's asset server watches for changes (hot reload). A file that fails
//! to parse or validate loads as its error: it is logged with file, line,
//! column and field, and the last good simulation keeps running.
//!
//! The loader claims `.vermis.ron` files only, so that the other `.ron`
//! files of your app keep their own loaders; load any scene file by type
//! with `asset_server.load::<SceneFile>("my_scene.ron")`.

use std::path::{Path, PathBuf};

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

use super::Simulation;
use crate::scene::{Scene, SceneError, ValidScene, input, profile_file};

/// A scene file: its validated scene, or the error that locates the fault.
#[derive(Asset, TypePath, Debug)]
pub struct SceneFile(pub Result<ValidScene, SceneError>);

/// Parses scene files with the validation of `vermis check`. A CSV
/// terrain profile (`File(path: ..)`) is read through the asset server,
/// relative to the scene and inside its folder, as a dependency of the
/// scene: editing the CSV reloads the scene.
#[derive(Default, TypePath)]
pub struct SceneLoader;

impl AssetLoader for SceneLoader {
    type Asset = SceneFile;
    type Settings = ();
    type Error = std::io::Error;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _: &(),
        context: &mut LoadContext<'_>,
    ) -> Result<SceneFile, Self::Error> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await?;
        let file = context.path().path().to_path_buf();
        if bytes.len() as u64 > input::MAX_SCENE_BYTES {
            let limit = input::MAX_SCENE_BYTES;
            let error = input::ReadError::TooLarge { limit };
            return Ok(SceneFile(Err(crate::scene::error::unreadable(
                &file, &error,
            ))));
        }
        let text = match input::text_of(bytes) {
            Ok(text) => text,
            Err(error) => {
                return Ok(SceneFile(Err(crate::scene::error::unreadable(
                    &file, &error,
                ))));
            }
        };
        Ok(SceneFile(parse_with_assets(&text, &file, context).await))
    }

    fn extensions(&self) -> &[&str] {
        &["vermis.ron"]
    }
}

/// Parses `text`, reading its profile (if it names one) through `context`:
/// a first parse finds the profile's path, the asset server reads it, and
/// the second parse takes its rows.
async fn parse_with_assets(
    text: &str,
    file: &Path,
    context: &mut LoadContext<'_>,
) -> Result<ValidScene, SceneError> {
    let mut wanted: Option<PathBuf> = None;
    let first = Scene::parse_with(text, file, &mut |path, _| {
        wanted = Some(path.to_path_buf());
        Err(String::new())
    });
    let Some(profile) = wanted else {
        return first;
    };
    let rows = read_profile(&profile, file, context).await;
    Scene::parse_with(text, file, &mut |_, _| rows.clone())
}

/// The rows of the profile `path` named by the scene asset `file`.
async fn read_profile(
    path: &Path,
    file: &Path,
    context: &mut LoadContext<'_>,
) -> Result<profile_file::ProfileRows, String> {
    profile_file::inside_folder(path)?;
    let shown = file.parent().unwrap_or(Path::new("")).join(path);
    let cannot =
        |e: &dyn std::fmt::Display| format!("cannot read the profile {}: {e}", shown.display());
    let asset = (path.to_str())
        .ok_or_else(|| cannot(&"not a UTF-8 path"))
        .and_then(|p| context.path().resolve_embed_str(p).map_err(|e| cannot(&e)))?;
    let bytes = context
        .read_asset_bytes(asset)
        .await
        .map_err(|e| cannot(&e))?;
    if bytes.len() as u64 > profile_file::MAX_BYTES {
        let limit = profile_file::MAX_BYTES;
        return Err(cannot(&input::ReadError::TooLarge { limit }));
    }
    let text = input::text_of(bytes).map_err(|e| cannot(&e))?;
    profile_file::parse(&text, shown)
}

/// The scene file an entity simulates: the plugin (re)starts its
/// [`Simulation`] whenever the file (re)loads valid.
#[derive(Component, Clone, Debug)]
pub struct SceneSource(pub Handle<SceneFile>);

/// The scene asset type, its loader, and [`SceneSource`] entities
/// simulated. Needs Bevy's `AssetPlugin` (in `DefaultPlugins`).
pub struct VermisScenesPlugin;

impl Plugin for VermisScenesPlugin {
    fn build(&self, app: &mut App) {
        app.init_asset::<SceneFile>()
            .init_asset_loader::<SceneLoader>()
            .add_systems(Update, start_loaded_scenes);
    }
}

/// A loaded or changed file restarts the simulations of its sources: their
/// old worms go, the new scene's come.
fn start_loaded_scenes(
    mut events: MessageReader<AssetEvent<SceneFile>>,
    files: Res<Assets<SceneFile>>,
    sources: Query<(Entity, &SceneSource)>,
    mut commands: Commands,
) {
    for event in events.read() {
        let (AssetEvent::LoadedWithDependencies { id } | AssetEvent::Modified { id }) = event
        else {
            continue;
        };
        let Some(file) = files.get(*id) else { continue };
        for (entity, _) in sources.iter().filter(|(_, s)| s.0.id() == *id) {
            match &file.0 {
                Ok(scene) => {
                    let mut entity = commands.entity(entity);
                    entity.despawn_related::<Children>().remove::<Simulation>();
                    entity.insert(Simulation::new(scene.clone()));
                }
                Err(error) => warn!("{error} (the last good scene keeps running)"),
            }
        }
    }
}
