//! Scene files through the plugin's asset loader (`VermisScenesPlugin`):
//! every shipped scene loads as `Scene::load` reads it, a CSV profile is
//! read relative to its scene and is a dependency of it, so that editing
//! the CSV reloads the scene.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bevy::asset::{AssetMetaCheck, AssetPlugin, LoadState};
use bevy::prelude::*;

use vermis::plugin::scenes::{SceneFile, VermisScenesPlugin};
use vermis::scene::{Scene, Shape, ValidScene};

/// An app that loads assets from `root`, watching it if `watch`.
fn asset_app(root: &Path, watch: bool) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin {
            file_path: root.display().to_string(),
            watch_for_changes_override: Some(watch),
            meta_check: AssetMetaCheck::Never,
            ..default()
        },
    ));
    app
}

/// An app with the plugin's scene assets from `root`.
fn scene_app(root: &Path, watch: bool) -> App {
    let mut app = asset_app(root, watch);
    app.add_plugins(VermisScenesPlugin);
    app
}

/// Updates `app` until `done` holds, for at most 20 s of wall time (loads
/// run on the IO threads).
fn update_until(app: &mut App, mut done: impl FnMut(&mut App) -> bool) {
    let start = Instant::now();
    while !done(app) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "the assets did not load"
        );
        app.update();
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// The scene with its profile's file name cleared: the loader names the
/// CSV by its asset path, `Scene::load` by its path on disk.
fn without_profile_name(scene: ValidScene) -> Scene {
    let mut scene = scene.into_scene();
    if let Shape::File { rows, .. } = &mut scene.terrain.shape {
        rows.file = PathBuf::new();
    }
    scene
}

#[test]
fn every_shipped_scene_loads_through_the_plugin_as_from_its_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut app = scene_app(&root, false);
    let files = crate::support::shipped_scenes();
    let handles: Vec<Handle<SceneFile>> = (files.iter())
        .map(|f| {
            f.strip_prefix("scenes")
                .expect("under scenes/")
                .to_path_buf()
        })
        .map(|relative| app.world().resource::<AssetServer>().load(relative))
        .collect();
    update_until(&mut app, |app| {
        let server = app.world().resource::<AssetServer>();
        (handles.iter()).all(|h| {
            matches!(
                server.load_state(h),
                LoadState::Loaded | LoadState::Failed(_)
            )
        })
    });
    let assets = app.world().resource::<Assets<SceneFile>>();
    for (file, handle) in files.iter().zip(&handles) {
        let loaded = assets
            .get(handle)
            .unwrap_or_else(|| panic!("{}: not loaded", file.display()));
        let loaded = loaded
            .0
            .as_ref()
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let read = Scene::load(file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            without_profile_name(loaded.clone()),
            without_profile_name(read),
            "{}",
            file.display()
        );
    }
}

/// A scene on the CSV `profiles/ground.csv` in `dir`, with that CSV's
/// second vertex at height `y`.
fn write_scene_on_csv(dir: &Path, y: f64) {
    std::fs::create_dir_all(dir.join("profiles")).expect("mkdir");
    std::fs::write(
        dir.join("profiles/ground.csv"),
        format!("x,y\n-5,0\n0,{y}\n20,0\n"),
    )
    .expect("csv");
    let scene =
        "(name: \"csv\", duration: 3.0, terrain: (shape: File(path: \"profiles/ground.csv\")),
        worms: [(name: \"w\", points: 3, mass: 1.0, rest_length: 1.0, start: 5.0,
        gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0))])";
    std::fs::write(dir.join("csv.vermis.ron"), scene).expect("scene");
}

/// The height of the loaded scene's profile's second vertex.
fn second_height(app: &App, handle: &Handle<SceneFile>) -> Option<f64> {
    let file = app.world().resource::<Assets<SceneFile>>().get(handle)?;
    match &file.0.as_ref().ok()?.terrain.shape {
        Shape::File { rows, .. } => Some(rows.points[1].1),
        _ => None,
    }
}

#[test]
fn editing_a_scenes_csv_profile_reloads_the_scene() {
    let dir = crate::support::tempdir().expect("temp dir");
    write_scene_on_csv(dir.path(), 0.5);
    let mut app = scene_app(dir.path(), true);
    let handle: Handle<SceneFile> = app.world().resource::<AssetServer>().load("csv.vermis.ron");
    update_until(&mut app, |app| second_height(app, &handle).is_some());
    assert_eq!(second_height(&app, &handle), Some(0.5));
    std::fs::write(
        dir.path().join("profiles/ground.csv"),
        "x,y\n-5,0\n0,0.25\n20,0\n",
    )
    .expect("csv");
    update_until(&mut app, |app| second_height(app, &handle) == Some(0.25));
}

/// The app's scene watcher on `dir/scene.ron`, without a window.
#[cfg(feature = "gui")]
fn watching_app(dir: &Path, text: &str) -> App {
    let file = dir.join("scene.ron");
    std::fs::write(&file, text).expect("scene");
    app_on(&file, true)
}

/// The app's scene watcher (its asset root the scene's folder, as the app
/// sets it) on the scene `file`, without a window.
#[cfg(feature = "gui")]
fn app_on(file: &Path, watch: bool) -> App {
    use vermis::app::{
        AppState, controls::Restart, panel::EditForm, scene_asset::SceneAssetPlugin,
    };
    let file = file.to_path_buf();
    let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let mut app = asset_app(file.parent().expect("a folder"), watch);
    app.add_plugins(SceneAssetPlugin)
        .add_message::<Restart>()
        .insert_resource(AppState {
            edit: EditForm::from_scene(&scene),
            scene_path: file,
            scene,
            error: None,
            paused: false,
            follow: true,
            time_scale: 1.0,
        });
    app
}

#[cfg(feature = "gui")]
#[test]
fn the_apps_hot_reload_shows_a_non_ascii_error_in_the_panel() {
    use vermis::app::AppState;
    let dir = crate::support::tempdir().expect("temp dir");
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("scene");
    let mut app = watching_app(dir.path(), &text);
    update_until(&mut app, watched_loaded);
    let broken = text.replacen("mass: 1.0", "mass: \u{2212}1.0", 1);
    std::fs::write(dir.path().join("scene.ron"), &broken).expect("edit");
    update_until(&mut app, |app| {
        app.world().resource::<AppState>().error.is_some()
    });
    let error = app
        .world()
        .resource::<AppState>()
        .error
        .clone()
        .unwrap_or_default();
    let line = broken
        .lines()
        .position(|l| l.contains('\u{2212}'))
        .expect("edited line")
        + 1;
    assert!(error.contains(&format!("scene.ron:{line}:")), "{error}");
    assert!(
        error.contains("worms[0].mass") && error.contains("U+2212"),
        "{error}"
    );
}

/// Whether the app's watched scene has loaded, with its dependencies.
#[cfg(feature = "gui")]
fn watched_loaded(app: &mut App) -> bool {
    use vermis::app::scene_asset::WatchedScene;
    let watched = app.world().get_resource::<WatchedScene>().map(|w| w.0.id());
    let server = app.world().resource::<AssetServer>();
    watched.is_some_and(|id| server.is_loaded_with_dependencies(id))
}

#[cfg(feature = "gui")]
#[test]
fn the_apps_scene_watcher_opens_every_shipped_scene_without_an_error() {
    use vermis::app::AppState;
    for file in crate::support::shipped_scenes() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(&file);
        let mut app = app_on(&root, false);
        update_until(&mut app, watched_loaded);
        app.update();
        let error = &app.world().resource::<AppState>().error;
        assert!(error.is_none(), "{}: {error:?}", file.display());
    }
}
