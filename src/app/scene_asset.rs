//! Scene files as Bevy assets, so the asset server's file watcher reloads
//! them on every save (hot reload). A file that fails to parse or validate
//! still loads, as its error: the app shows it and keeps the last good scene.

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

use super::AppState;
use super::controls::Restart;
use crate::scene::Scene;

/// A scene file: the validated scene, or the error that names file, line and field.
#[derive(Asset, TypePath, Debug)]
pub struct SceneFile(pub Result<Scene, String>);

/// Parses `.ron` scene files with the same validation as the CLI.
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
        &["ron"]
    }
}

/// The scene file the app watches.
#[derive(Resource)]
pub struct WatchedScene(pub Handle<SceneFile>);

/// Registers the loader, watches the opened file, restarts on changes.
pub struct SceneAssetPlugin;

impl Plugin for SceneAssetPlugin {
    fn build(&self, app: &mut App) {
        app.init_asset::<SceneFile>()
            .init_asset_loader::<SceneLoader>()
            .add_systems(Startup, watch_opened_scene)
            .add_systems(Update, apply_scene_file_changes);
    }
}

fn watch_opened_scene(mut commands: Commands, assets: Res<AssetServer>, state: Res<AppState>) {
    let name = state
        .scene_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    commands.insert_resource(WatchedScene(assets.load(name)));
}

/// A (re)loaded watched file restarts the run with its scene, unless it is
/// the scene already running; a broken one only reports its error.
fn apply_scene_file_changes(
    mut events: MessageReader<AssetEvent<SceneFile>>,
    files: Res<Assets<SceneFile>>,
    watched: Option<Res<WatchedScene>>,
    mut state: ResMut<AppState>,
    mut restart: MessageWriter<Restart>,
) {
    let Some(watched) = watched else { return };
    for event in events.read() {
        let (AssetEvent::LoadedWithDependencies { id } | AssetEvent::Modified { id }) = event
        else {
            continue;
        };
        if *id != watched.0.id() {
            continue;
        }
        match files.get(*id).map(|f| &f.0) {
            Some(Ok(scene)) if *scene != state.scene => {
                restart.write(Restart(scene.clone()));
            }
            Some(Err(error)) => {
                state.error = Some(format!("{error}\n(the last good scene keeps running)"))
            }
            _ => {}
        }
    }
}
