//! The opened scene file, watched through the plugin's scene assets, so
//! the asset server's file watcher reloads it on every save (hot reload).
//! A file that fails to parse or validate still loads, as its error: the
//! app shows it and keeps the last good scene.

use bevy::prelude::*;

use super::AppState;
use super::controls::Restart;
use crate::plugin::scenes::{SceneFile, VermisScenesPlugin};

/// The scene file the app watches.
#[derive(Resource)]
pub struct WatchedScene(pub Handle<SceneFile>);

/// Registers the loader, watches the opened file, restarts on changes.
pub struct SceneAssetPlugin;

impl Plugin for SceneAssetPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(VermisScenesPlugin)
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
    commands.insert_resource(WatchedScene(assets.load::<SceneFile>(name)));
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
