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

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

use super::Simulation;
use crate::scene::{Scene, ValidScene};

/// A scene file: its validated scene, or the error that locates the fault.
#[derive(Asset, TypePath, Debug)]
pub struct SceneFile(pub Result<ValidScene, String>);

/// Parses scene files with the validation of `vermis check`.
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
        let text = String::from_utf8_lossy(&bytes);
        let path = context.path().path().to_path_buf();
        Ok(SceneFile(
            Scene::parse(&text, &path).map_err(|e| e.to_string()),
        ))
    }

    fn extensions(&self) -> &[&str] {
        &["vermis.ron"]
    }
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
