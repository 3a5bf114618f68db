//! Keyboard, restarts, pause and time scale, and the `--screenshot` mode.

use std::path::{Path, PathBuf};

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::time::TimeUpdateStrategy;
use bevy_egui::input::egui_wants_any_keyboard_input;

use super::export::{Export, ExportFolder, export_now};
use super::panel::EditForm;
use super::{AppError, AppState};
use crate::plugin::{BlowUp, Simulation};
use crate::report::plot::write_rgb_png;
use crate::report::write::check_writable;
use crate::scene::ValidScene;

/// Restart the run with this scene (reset, an applied edit, a reloaded file).
#[derive(Message, Clone, Debug)]
pub struct Restart(pub ValidScene);

/// Advance the paused run by one step.
#[derive(Message, Clone, Debug)]
pub struct StepOnce;

/// The keyboard shortcuts, as the panel lists them.
pub const SHORTCUTS: [(&str, &str); 5] = [
    ("Space", "pause / play"),
    ("S", "single step (paused)"),
    ("R", "reset"),
    ("F", "follow camera"),
    ("E", "export PNG, CSV and GIF"),
];

/// `--screenshot FILE --after SECONDS`.
#[derive(Resource)]
struct ScreenshotPlan {
    path: PathBuf,
    after: f64,
    frames: u32,
    requested: bool,
}

/// Frames to render before the shot: egui's fonts are complete after ~60.
const SCREENSHOT_MIN_FRAMES: u32 = 60;

/// Everything that changes the run from outside the panels.
pub struct ControlsPlugin {
    screenshot: Option<(PathBuf, f64)>,
}

impl ControlsPlugin {
    /// The controls; with `Some((file, after))` the app saves a screenshot after `after` simulated seconds and exits.
    pub fn new(screenshot: Option<(PathBuf, f64)>) -> Self {
        Self { screenshot }
    }
}

impl Plugin for ControlsPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<Restart>()
            .add_message::<StepOnce>()
            .add_systems(Startup, |mut commands: Commands, state: Res<AppState>| {
                commands.spawn(Simulation::new(state.scene.clone()));
            })
            .add_systems(
                Update,
                (
                    keyboard.run_if(not(egui_wants_any_keyboard_input)),
                    apply_restarts,
                    step_once,
                    apply_clock,
                    report_failure,
                )
                    .chain(),
            );
        if let Some((path, after)) = &self.screenshot {
            app.insert_resource(ScreenshotPlan {
                path: path.clone(),
                after: *after,
                frames: 0,
                requested: false,
            })
            .add_systems(Update, (take_screenshot, fast_forward).chain());
        }
    }
}

fn keyboard(
    keys: Res<ButtonInput<KeyCode>>,
    mut state: ResMut<AppState>,
    mut step: MessageWriter<StepOnce>,
    mut restart: MessageWriter<Restart>,
    mut export: MessageWriter<Export>,
) {
    if keys.just_pressed(KeyCode::Space) {
        state.paused = !state.paused;
    }
    if keys.just_pressed(KeyCode::KeyS) && state.paused {
        step.write(StepOnce);
    }
    if keys.just_pressed(KeyCode::KeyR) {
        restart.write(Restart(state.scene.clone()));
    }
    if keys.just_pressed(KeyCode::KeyF) {
        state.follow = !state.follow;
    }
    if keys.just_pressed(KeyCode::KeyE) {
        export.write(Export);
    }
}

/// The last restart request of the frame replaces the simulation entity
/// (and with it the worm and point entities).
fn apply_restarts(
    mut commands: Commands,
    mut requests: MessageReader<Restart>,
    sims: Query<Entity, With<Simulation>>,
    mut fixed: ResMut<Time<Fixed>>,
    mut state: ResMut<AppState>,
) {
    if let Some(Restart(scene)) = requests.read().last() {
        sims.iter().for_each(|sim| commands.entity(sim).despawn());
        commands.spawn(Simulation::new(scene.clone()));
        fixed.set_timestep_seconds(scene.physics.dt);
        state.edit = EditForm::from_scene(scene);
        state.scene = scene.clone();
        state.error = None;
    }
}

/// Pause and time scale act on virtual time, which drives `FixedUpdate`.
fn apply_clock(state: Res<AppState>, mut time: ResMut<Time<Virtual>>) {
    if state.paused != time.is_paused() {
        if state.paused {
            time.pause()
        } else {
            time.unpause()
        }
    }
    time.set_relative_speed_f64(state.time_scale);
}

/// A single step while paused: the plugin's schedule, run once.
fn step_once(world: &mut World) {
    let requested = world.resource_mut::<Messages<StepOnce>>().drain().count();
    if requested > 0 && world.resource::<AppState>().paused {
        world.run_schedule(FixedUpdate);
    }
}

/// A blow-up stops the run and says so in the panel.
fn report_failure(mut blow_ups: MessageReader<BlowUp>, mut state: ResMut<AppState>) {
    if let Some(blow_up) = blow_ups.read().last() {
        state.error = Some(blow_up.error.to_string());
        state.paused = true;
    }
}

/// In screenshot mode the simulation runs as fast as frames allow: a fixed
/// number of steps per frame (~90 frames to reach the time), independent of
/// the wall clock, and no more than are left, so that it stops exactly at
/// the time and the picture is the same on every machine.
fn fast_forward(
    mut commands: Commands,
    plan: Res<ScreenshotPlan>,
    state: Res<AppState>,
    sim: Single<&Simulation>,
) {
    let dt = state.scene.physics.dt;
    let per_frame = (plan.after / dt / 90.0).ceil().max(1.0);
    let left = ((plan.after - sim.session().world.time()) / dt)
        .round()
        .max(0.0);
    let steps = per_frame.min(left) as u32;
    commands.insert_resource(TimeUpdateStrategy::FixedTimesteps(steps));
}

fn take_screenshot(
    mut commands: Commands,
    mut plan: ResMut<ScreenshotPlan>,
    sim: Single<&Simulation>,
    folder: Res<ExportFolder>,
    mut state: ResMut<AppState>,
) {
    plan.frames += 1;
    let session = sim.session();
    let reached =
        session.world.time() >= plan.after - 0.5 * session.world.dt() || !session.is_running();
    if reached {
        state.paused = true;
    }
    if reached && plan.frames >= SCREENSHOT_MIN_FRAMES && !plan.requested {
        plan.requested = true;
        // With `--out`, the export is written too (and waited for).
        if folder.0.is_some() {
            let dir = folder.of(&session.scene.name);
            if let Err(e) = export_now(session, &dir) {
                error!("{e}");
                commands.write_message(AppExit::error());
                return;
            }
        }
        let path = plan.path.clone();
        // A window that shows an error is saved (to be looked at), but the
        // run it was asked for did not happen: the app says so and exits 1.
        let shown_error = state.error.clone();
        commands.spawn(Screenshot::primary_window()).observe(
            move |shot: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
                match (save_png(&shot.image, &path), &shown_error) {
                    (Ok(()), None) => exit.write(AppExit::Success),
                    (Ok(()), Some(shown)) => {
                        error!("the window shows an error: {shown}");
                        exit.write(AppExit::error())
                    }
                    (Err(e), _) => {
                        error!("{}: the screenshot was not written: {e}", path.display());
                        exit.write(AppExit::error())
                    }
                };
            },
        );
    }
}

/// The `--screenshot` file, checked before the window opens: a PNG that
/// can be written.
pub fn check_screenshot(path: &Path) -> Result<(), AppError> {
    let extension = path.extension().and_then(|e| e.to_str());
    if !extension.is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(AppError::BadInput(format!(
            "--screenshot {}: the window is saved as a .png",
            path.display()
        )));
    }
    check_writable(path)
        .map_err(|e| AppError::BadInput(format!("--screenshot {}: {e}", path.display())))
}

/// Writes the captured window to `path` as an RGB PNG (the alpha channel
/// dropped, as Bevy's own `save_to_disk` does).
fn save_png(image: &Image, path: &Path) -> Result<(), String> {
    let rgb = (image.clone().try_into_dynamic())
        .map_err(|e| e.to_string())?
        .to_rgb8();
    write_rgb_png(path, rgb.dimensions(), rgb.as_raw()).map_err(|e| e.to_string())
}
