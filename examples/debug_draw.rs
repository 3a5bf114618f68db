//! Vermis in your own windowed Bevy app: the plugin, scene files as assets
//! (hot reloaded: edit `scenes/gait_n7_a4.ron` while it runs) and the
//! debug drawing, one line each. Points are green while they rest, orange
//! while they slide; the white ghost above is the theory's worm.
//!
//! ```sh
//! cargo run --release --example debug_draw
//! ```
//!
//! With `VERMIS_SCREENSHOT=FILE.png` it runs 2.5 simulated seconds as fast
//! as frames allow, saves the window and exits (the windowed test does).
//!
//! The scene is an asset under `scenes/` of Bevy's asset root: the crate's
//! folder under `cargo run`, `BEVY_ASSET_ROOT` if set, otherwise the
//! executable's folder. Without it there, the example says where it looked
//! and exits with an error, as it does when the file fails to load.

use bevy::asset::io::file::FileAssetReader;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy::time::TimeUpdateStrategy;
use vermis::plugin::debug::VermisDebugPlugin;
use vermis::plugin::scenes::{SceneFile, SceneSource, VermisScenesPlugin};
use vermis::prelude::*;

/// The scene's dt: one fixed step per dt is real time.
const DT: f64 = 1e-3;

/// The scene file, under the asset folder.
const SCENE: &str = "gait_n7_a4.ron";

/// The asset folder, under Bevy's asset root.
const SCENES: &str = "scenes";

fn main() -> AppExit {
    let scene = FileAssetReader::get_base_path().join(SCENES).join(SCENE);
    if !scene.is_file() {
        eprintln!(
            "error: {} not found: run the example from the repository \
             (`cargo run --release --example debug_draw`) or set BEVY_ASSET_ROOT to it",
            scene.display()
        );
        return AppExit::error();
    }
    let mut app = App::new();
    app.add_plugins(DefaultPlugins.set(AssetPlugin {
        file_path: SCENES.into(),
        watch_for_changes_override: Some(true),
        ..default()
    }))
    .add_plugins((
        VermisPlugin::default(),
        VermisScenesPlugin,
        VermisDebugPlugin,
    ))
    .insert_resource(Time::<Fixed>::from_seconds(DT))
    .add_systems(Startup, setup)
    .add_systems(Update, (exit_if_the_scene_failed, follow_the_worm));
    single_threaded_fixed_schedules(&mut app);
    if let Ok(file) = std::env::var("VERMIS_SCREENSHOT") {
        app.insert_resource(TimeUpdateStrategy::FixedTimesteps(25))
            .insert_resource(ScreenshotAt(file))
            .add_systems(Update, screenshot_at_2_5_s);
    }
    app.run()
}

fn setup(mut commands: Commands, assets: Res<AssetServer>) {
    commands.spawn((
        Camera2d,
        Projection::Orthographic(OrthographicProjection {
            scale: 0.01,
            ..OrthographicProjection::default_2d()
        }),
    ));
    commands.spawn(SceneSource(assets.load::<SceneFile>(SCENE)));
}

/// A scene file that cannot be read ends the app with an error (a file
/// that reads but is invalid is logged, and the last good scene runs on).
fn exit_if_the_scene_failed(
    sources: Query<&SceneSource>,
    assets: Res<AssetServer>,
    mut exit: MessageWriter<AppExit>,
) {
    if sources.iter().any(|s| assets.load_state(&s.0).is_failed()) {
        error!("the scene {SCENE} did not load");
        exit.write(AppExit::error());
    }
}

fn follow_the_worm(
    points: Query<&GlobalTransform, With<Point>>,
    mut camera: Single<&mut Transform, With<Camera2d>>,
) {
    let (sum, n) = points.iter().fold((Vec2::ZERO, 0.0), |(sum, n), p| {
        (sum + p.translation().truncate(), n + 1.0)
    });
    if n > 0.0 {
        let centre = sum / n;
        camera.translation = centre.extend(camera.translation.z) + Vec3::Y * 0.5;
    }
}

#[derive(Resource)]
struct ScreenshotAt(String);

fn screenshot_at_2_5_s(
    mut commands: Commands,
    file: Res<ScreenshotAt>,
    sims: Query<&Simulation>,
    mut taken: Local<bool>,
) {
    let reached = sims
        .iter()
        .any(|s| s.session().world.time() >= 2.5 - 0.5 * DT);
    if reached && !*taken {
        *taken = true;
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(file.0.clone()))
            .observe(
                |_: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
                    exit.write(AppExit::Success);
                },
            );
    }
}
