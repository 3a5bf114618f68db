//! The desktop app (feature `gui`): the worm on its terrain, the theory's
//! ghost beside it, egui panels to steer the run and live plots of
//! simulation against theory.
//!
//! The app is a shell around the same [`VermisPlugin`] and [`Session`] as
//! headless runs, and uses the plugin as any app would: it spawns one
//! simulation entity (replaced on restart), steps only through the plugin's
//! schedule, draws the worm and point entities the plugin writes back, and
//! hears of blow-ups by message. No physics or theory logic lives here.
//!
//! - [`scene_asset`]: scene files as Bevy assets, hot reloaded; a broken file
//!   shows its error and the last good scene keeps running.
//! - [`view`]: camera (follow, zoom, pan) and the drawing of terrain, worm,
//!   ghost worm and centre of mass.
//! - [`panel`]: the side panel: scene picker, editor (with [`controller_form`]
//!   for an adaptive input), play controls, status.
//! - [`plots`]: the live plots; [`tracking_plots`] those of a λ-tracking worm.
//! - [`controls`]: keyboard, restarts, and the `--screenshot` mode.
//! - [`display`]: whether a window can open here, asked before Bevy starts.
//! - [`export`]: the window, the trajectory and the animation of the run so far.
//!
//! [`Session`]: crate::session::Session

pub mod controller_form;
pub mod controls;
pub mod display;
pub mod export;
pub mod panel;
pub mod plots;
pub mod scene_asset;
pub mod terrain_map;
pub mod tracking_plots;
pub mod view;

use std::path::PathBuf;

use bevy::asset::AssetPlugin;
use bevy::prelude::*;
use bevy::window::WindowResolution;
use bevy_egui::{EguiPlugin, EguiPrimaryContextPass};

use crate::plugin::{VermisDiagnosticsPlugin, VermisPlugin, single_threaded_fixed_schedules};
use crate::scene::{Scene, ValidScene};

/// How the app was asked to start.
#[derive(Clone, Debug)]
pub struct AppOptions {
    /// The scene file to open.
    pub scene: PathBuf,
    /// `--screenshot FILE --after SECONDS`: run that long (simulated), save the window, exit.
    pub screenshot: Option<(PathBuf, f64)>,
    /// `--out DIR`: where the export goes (default `out/<scene name>/`);
    /// with `--screenshot`, the export is written too.
    pub out: Option<PathBuf>,
}

/// The app's state of the run (shared by the panels, the view and the controls).
#[derive(Resource)]
pub struct AppState {
    /// The scene file shown; its directory is the scene picker's.
    pub scene_path: PathBuf,
    /// The scene running now: the last one that loaded and validated.
    pub scene: ValidScene,
    /// The latest error (a broken scene file, an invalid edit, a blow-up).
    pub error: Option<String>,
    /// Whether the run is paused (virtual time stopped).
    pub paused: bool,
    /// Whether the camera follows the first worm.
    pub follow: bool,
    /// Simulated seconds per wall-clock second.
    pub time_scale: f64,
    /// The editor's fields, applied on demand.
    pub edit: panel::EditForm,
}

/// Why the app did not run, or ended badly.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// No window can open here (a server, a container).
    #[error(
        "{0}: for a headless run use `vermis run SCENE`, or give the app a virtual display: `xvfb-run -a vermis app`"
    )]
    NoDisplay(String),
    /// The scene file, or an argument, is refused before a window opens.
    #[error("{0}")]
    BadInput(String),
    /// The app stopped with an error (a failed export in `--screenshot` mode).
    #[error("the app exited with code {0}")]
    Exited(std::num::NonZeroU8),
}

/// Opens the app; returns when its window closes.
pub fn run(options: AppOptions) -> Result<(), AppError> {
    let scene = Scene::load(&options.scene).map_err(|e| AppError::BadInput(e.to_string()))?;
    if let Some((shot, _)) = &options.screenshot {
        controls::check_screenshot(shot)?;
    }
    display::check_display()?;
    // Bevy resolves a relative asset root against the executable's directory.
    let scene_path = std::fs::canonicalize(&options.scene)
        .map_err(|e| AppError::BadInput(format!("{}: {e}", options.scene.display())))?;
    let scene_dir = scene_path
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/"));
    let mut app = App::new();
    display::add_window_plugins(
        &mut app,
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: Some(Window {
                    title: format!("Vermis: {}", scene.name),
                    resolution: WindowResolution::new(1280, 720),
                    ..default()
                }),
                ..default()
            })
            .set(AssetPlugin {
                file_path: scene_dir.to_string_lossy().into_owned(),
                watch_for_changes_override: Some(true),
                ..default()
            }),
    )?;
    app.add_plugins((
        EguiPlugin::default(),
        VermisPlugin::default(),
        VermisDiagnosticsPlugin,
    ))
    // The app owns its clock: one fixed step per scene dt is real time.
    .insert_resource(Time::<Fixed>::from_seconds(scene.physics.dt))
    .insert_resource(ClearColor(view::to_color(crate::picture::BACKGROUND)))
    .insert_resource(AppState {
        edit: panel::EditForm::from_scene(&scene),
        scene_path,
        scene,
        error: None,
        paused: false,
        follow: true,
        time_scale: 1.0,
    })
    .add_plugins((
        scene_asset::SceneAssetPlugin,
        view::ViewPlugin,
        controls::ControlsPlugin::new(options.screenshot),
        export::ExportPlugin,
    ))
    .insert_resource(export::ExportFolder(options.out))
    .add_systems(EguiPrimaryContextPass, panel::panels);
    single_threaded_fixed_schedules(&mut app);
    match app.run() {
        AppExit::Success => Ok(()),
        AppExit::Error(code) => Err(AppError::Exited(code)),
    }
}
