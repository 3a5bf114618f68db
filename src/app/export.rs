//! Export (E): the window as a PNG, the trajectory so far as CSV and the
//! run so far as an animated GIF, under the export folder (`--out`, by
//! default `out/<scene name>/`). The animation is the one
//! `vermis run --animate` writes for the same run: the same frames from the
//! same samples. It is drawn on a thread of its own, so the window never
//! waits for it; the `--screenshot` mode, which exits at once, waits.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;

use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, save_to_disk};

use super::AppState;
use crate::animate::{self, Cast};
use crate::plugin::Simulation;
use crate::report::write::{slug, write_trajectory};
use crate::session::Session;

/// The animation's file in the export folder.
const ANIMATION: &str = "app-animation.gif";

/// Save the window, the trajectory and the animation of the run so far.
#[derive(Message, Clone, Debug)]
pub struct Export;

/// Where exports go: `--out`, or `out/<scene name>/` of the scene shown.
#[derive(Resource, Clone, Debug, Default)]
pub struct ExportFolder(pub Option<PathBuf>);

impl ExportFolder {
    /// The folder for a run of the scene `name`.
    pub fn of(&self, name: &str) -> PathBuf {
        self.0
            .clone()
            .unwrap_or_else(|| Path::new("out").join(slug(name)))
    }
}

/// Animations being drawn, and their files.
#[derive(Resource, Default)]
struct Drawing(Vec<(PathBuf, JoinHandle<Result<(), String>>)>);

/// The export systems.
pub struct ExportPlugin;

impl Plugin for ExportPlugin {
    fn build(&self, app: &mut App) {
        app.add_message::<Export>()
            .init_resource::<ExportFolder>()
            .init_resource::<Drawing>()
            .add_systems(Update, (export, report_drawn).chain());
    }
}

fn export(
    mut requests: MessageReader<Export>,
    mut commands: Commands,
    sim: Single<&Simulation>,
    folder: Res<ExportFolder>,
    mut drawing: ResMut<Drawing>,
    mut state: ResMut<AppState>,
) {
    if requests.read().last().is_none() {
        return;
    }
    let session = sim.session();
    let dir = folder.of(&session.scene.name);
    match write_run(session, &dir) {
        Ok(()) => {
            commands
                .spawn(Screenshot::primary_window())
                .observe(save_to_disk(dir.join("app-screenshot.png")));
            let path = dir.join(ANIMATION);
            let cast = Cast::of(std::slice::from_ref(session));
            let recorder = session.recorder.clone();
            let task = std::thread::spawn(move || draw(&path, &cast, &recorder));
            drawing.0.push((dir.join(ANIMATION), task));
            state.error = None;
        }
        Err(e) => state.error = Some(e),
    }
}

/// Writes the trajectory so far into `dir` (created).
fn write_run(session: &Session, dir: &Path) -> Result<(), String> {
    let csv = dir.join("app-trajectory.csv");
    std::fs::create_dir_all(dir)
        .and_then(|_| write_trajectory(&session.recorder, &csv))
        .map_err(|e| format!("{}: {e}", dir.display()))
}

/// The animation of the run so far, as `vermis run --animate` draws it.
fn draw(path: &Path, cast: &Cast, recorder: &crate::report::Recorder) -> Result<(), String> {
    let options = animate::Options::default();
    match animate::write(path, cast, recorder, &options) {
        Ok(_) => Ok(()),
        // The error names the file.
        Err(e @ animate::AnimateError::Io { .. }) => Err(e.to_string()),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

/// Writes the export of `session` into `dir` and waits for its animation
/// (the `--screenshot` mode).
pub fn export_now(session: &Session, dir: &Path) -> Result<(), String> {
    write_run(session, dir)?;
    let cast = Cast::of(std::slice::from_ref(session));
    draw(&dir.join(ANIMATION), &cast, &session.recorder)
}

/// A finished animation that failed says so in the panel.
fn report_drawn(mut drawing: ResMut<Drawing>, mut state: ResMut<AppState>) {
    let (done, running): (Vec<_>, Vec<_>) = std::mem::take(&mut drawing.0)
        .into_iter()
        .partition(|(_, task)| task.is_finished());
    drawing.0 = running;
    for (path, task) in done {
        let failed = |_| Err(format!("{}: the drawing stopped", path.display()));
        if let Err(e) = task.join().unwrap_or_else(failed) {
            state.error = Some(e);
        }
    }
}
