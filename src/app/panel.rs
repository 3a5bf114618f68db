//! The side panel: scene picker, the worm and gait editor, play controls,
//! and the theory's feasibility at a glance (σ, thresholds, warnings).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use bevy::diagnostic::DiagnosticsStore;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, egui};

use super::AppState;
use super::controller_form;
use super::controls::{Restart, SHORTCUTS, StepOnce};
use super::export::Export;
use super::scene_asset::WatchedScene;
use crate::control::AdaptiveLaw;
use crate::plugin::{Simulation, VermisDiagnosticsPlugin};
use crate::scene::ValidScene;
use crate::scene::{Drive, GaitSpec, GroundLaw, Input, Load, Scene, WaveSpec, WormSpec};

/// The editable fields of the first worm.
#[derive(Clone, Debug, PartialEq)]
pub struct EditForm {
    /// N: mass points.
    pub points: usize,
    /// m: mass of every point.
    pub mass: f64,
    /// k0: Stokes drag.
    pub drag: f64,
    /// Γ: load on every point.
    pub load: f64,
    /// The ground law of the terrain.
    pub ground: GroundLaw,
    /// Constructed gaits only: a, wave, ε, T.
    pub constructed: Option<(usize, bool, f64, f64)>,
    /// An adaptive input's controller data.
    pub adaptive: Option<AdaptiveLaw>,
}

/// The worm's Γ at t = 0, averaged over its points: what the form shows.
fn mean_load(worm: &WormSpec) -> f64 {
    let loads = worm.loads();
    loads.iter().sum::<f64>() / loads.len().max(1) as f64
}

impl EditForm {
    /// The form for a scene's first worm.
    pub fn from_scene(scene: &Scene) -> Self {
        let worm = &scene.worms[0];
        let load = mean_load(worm);
        let constructed = match &worm.gait {
            Some(GaitSpec::Constructed {
                resting,
                wave,
                amplitude,
                period,
                ..
            }) => Some((*resting, *wave == WaveSpec::TailToHead, *amplitude, *period)),
            _ => None,
        };
        Self {
            points: worm.points,
            mass: worm.mass,
            drag: worm.drag,
            load,
            ground: scene.terrain.ground,
            constructed,
            adaptive: worm.adaptive_law(),
        }
    }

    /// `scene` with the form's values, validated like a scene file.
    pub fn apply_to(&self, scene: &Scene) -> Result<ValidScene, String> {
        let mut scene = scene.clone();
        scene.terrain.ground = self.ground;
        let worm = &mut scene.worms[0];
        worm.mass = self.mass;
        worm.drag = self.drag;
        // A list or a schedule of loads stays as it is unless Γ was edited.
        if self.load != mean_load(worm) {
            worm.load = Load::Uniform(self.load);
        }
        if let (
            Some((a, reversed, amplitude, period)),
            Some(GaitSpec::Constructed {
                resting,
                wave,
                amplitude: eps,
                period: t,
                ..
            }),
        ) = (self.constructed, &mut worm.gait)
        {
            worm.points = self.points;
            *resting = a;
            *wave = if reversed {
                WaveSpec::TailToHead
            } else {
                WaveSpec::HeadToTail
            };
            *eps = amplitude;
            *t = period;
        }
        if let (Some(law), Drive::ViscoElastic { input, .. }) =
            (self.adaptive, &mut scene.worms[0].drive)
        {
            *input = Input::from(law);
        }
        (scene.validated()).map_err(|issue| format!("{}: {}", issue.field, issue.reason))
    }
}

/// The scene files beside the opened one, re-read every two seconds.
#[derive(Default)]
pub struct SceneList {
    read: Option<Instant>,
    files: Vec<PathBuf>,
}

impl SceneList {
    fn refresh(&mut self, dir: &std::path::Path) -> &[PathBuf] {
        if self
            .read
            .is_none_or(|t| t.elapsed() > Duration::from_secs(2))
        {
            let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
                .map(|entries| {
                    entries
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
                        .collect()
                })
                .unwrap_or_default();
            files.sort();
            self.files = files;
            self.read = Some(Instant::now());
        }
        &self.files
    }
}

/// What the panel's buttons ask of the run.
#[derive(SystemParam)]
pub struct Requests<'w> {
    restart: MessageWriter<'w, Restart>,
    export: MessageWriter<'w, Export>,
    step: MessageWriter<'w, StepOnce>,
}

/// The scene files the panel picks from and watches.
#[derive(SystemParam)]
pub struct SceneFiles<'w> {
    assets: Res<'w, AssetServer>,
    watched: ResMut<'w, WatchedScene>,
}

/// The app's egui layout: plots at the bottom, the panel on the right.
pub fn panels(
    mut contexts: EguiContexts,
    mut state: ResMut<AppState>,
    sim: Single<&Simulation>,
    mut files: SceneFiles,
    mut requests: Requests,
    mut list: Local<SceneList>,
    diagnostics: Option<Res<DiagnosticsStore>>,
) -> Result {
    let ctx = contexts.ctx_mut()?;
    let mut viewport = egui::Ui::new(
        ctx.clone(),
        "vermis-viewport".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    // The plots span the whole width at the bottom; the panel sits above them.
    super::plots::bottom_panel(&mut viewport, &sim);
    egui::Panel::right("vermis-panel")
        .exact_size(super::view::SIDE_PANEL)
        .show(&mut viewport, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading("Vermis");
                // Errors first, where they cannot be missed.
                if let Some(error) = &state.error {
                    ui.colored_label(egui::Color32::from_rgb(255, 110, 90), error);
                    ui.separator();
                }
                scene_picker(ui, &mut state, &files.assets, &mut files.watched, &mut list);
                ui.separator();
                run_controls(ui, &mut state, &sim, &mut requests);
                if let Some(store) = &diagnostics {
                    step_costs(ui, store);
                }
                ui.separator();
                status(ui, &sim);
                super::terrain_map::whole_terrain(ui, &sim);
                ui.separator();
                editor(ui, &mut state, &mut requests.restart);
                ui.separator();
                ui.label(egui::RichText::new("Keys").strong());
                for (key, what) in SHORTCUTS {
                    ui.label(format!("{key}: {what}"));
                }
                ui.label("Mouse: wheel zooms, right drag pans");
            });
        });
    Ok(())
}

fn scene_picker(
    ui: &mut egui::Ui,
    state: &mut AppState,
    assets: &AssetServer,
    watched: &mut WatchedScene,
    list: &mut SceneList,
) {
    let dir = state
        .scene_path
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    let current = state
        .scene_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut chosen = None;
    egui::ComboBox::from_label("scene")
        .selected_text(&current)
        .show_ui(ui, |ui| {
            for file in list.refresh(&dir) {
                let name = file
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                if ui.selectable_label(name == current, &name).clicked() {
                    chosen = Some((file.clone(), name));
                }
            }
        });
    if let Some((file, name)) = chosen {
        state.scene_path = file;
        watched.0 = assets.load(name);
    }
    ui.label(egui::RichText::new(&state.scene.name).italics());
}

fn run_controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    sim: &Simulation,
    requests: &mut Requests,
) {
    ui.horizontal(|ui| {
        if ui
            .button(if state.paused { "play" } else { "pause" })
            .clicked()
        {
            state.paused = !state.paused;
        }
        if ui
            .add_enabled(state.paused, egui::Button::new("step"))
            .clicked()
        {
            requests.step.write(StepOnce);
        }
        if ui.button("reset").clicked() {
            requests.restart.write(Restart(state.scene.clone()));
        }
        if ui.button("export").clicked() {
            requests.export.write(Export);
        }
    });
    ui.add(
        egui::Slider::new(&mut state.time_scale, 0.05..=20.0)
            .logarithmic(true)
            .text("time scale"),
    );
    ui.checkbox(&mut state.follow, "follow the worm");
    let session = sim.session();
    ui.label(format!(
        "t = {:.3} of {} (dt = {})",
        session.world.time(),
        session.scene.duration,
        session.world.dt()
    ));
}

/// What a step costs and where its time goes, from the diagnostics plugin
/// (averages over its history).
fn step_costs(ui: &mut egui::Ui, store: &DiagnosticsStore) {
    let ms = |path| {
        store
            .get(path)
            .and_then(|d| d.average())
            .unwrap_or(f64::NAN)
    };
    ui.label(format!(
        "step {:.4} ms: chain solve {:.4}, rapier {:.4}, theory {:.4}, recorder {:.4}",
        ms(&VermisDiagnosticsPlugin::STEP_TIME),
        ms(&VermisDiagnosticsPlugin::CHAIN_SOLVE_TIME),
        ms(&VermisDiagnosticsPlugin::ENGINE_TIME),
        ms(&VermisDiagnosticsPlugin::THEORY_TIME),
        ms(&VermisDiagnosticsPlugin::RECORDER_TIME),
    ));
}

fn status(ui: &mut egui::Ui, sim: &Simulation) {
    let session = sim.session();
    for (w, worm) in session.scene.worms.iter().enumerate() {
        // On a curve the thresholds are on the local Γ* (the constant
        // loads' scan, Assumption 2.34), compared with the Γ* here.
        let scan = session.local_scans[w].as_ref().unwrap_or(&session.scans[w]);
        ui.label(egui::RichText::new(format!("worm `{}`", worm.name)).strong());
        ui.label(format!(
            "theory: {}",
            session.scene.theory_model(w, session.scans[w].sigma_min)
        ));
        if let Some((sigma, skid)) = session.theories[w].central() {
            ui.label(format!("σ(t) = {sigma:.4}   w = {skid:.4}"));
        }
        let local_load = terrain_under(ui, session, w);
        if let Some(log) = session.controls[w].cycles() {
            // Its gait changes every cycle: the scene's gait's σ and
            // thresholds below would describe a gait it is not running.
            cycle(ui, log, worm);
            continue;
        }
        if !session.scene.terrain.spiky() {
            // σ and the spike thresholds are the theory of spikes only.
            continue;
        }
        // σ here is Γ* − Γ0 on a curve.
        let (sigma_min, on) = match local_load {
            Some(load) => (load - scan.no_skid_load, "on the local Γ* here"),
            None => (scan.sigma_min, "for the scene's constant loads"),
        };
        ui.label(format!(
            "no-skid threshold Γ0 = {:.4} ({on})",
            scan.no_skid_load
        ));
        ui.label(format!(
            "spike strength needed λ̂ ≥ {:.4}",
            scan.spike_strength_bound
        ));
        ui.label(format!(
            "kinematic mean speed {:.5}",
            scan.kinematic_mean_speed
        ));
        if sigma_min < 0.0 {
            ui.colored_label(
                egui::Color32::from_rgb(255, 190, 60),
                format!("Infeasible: σ_min = {:.3} < 0: the gait is infeasible without skidding; raise Γ* above {:.3} or throttle down", sigma_min, scan.no_skid_load),
            );
        } else {
            ui.colored_label(
                egui::Color32::from_rgb(120, 220, 140),
                "σ ≥ 0: the kinematical theory holds",
            );
        }
    }
}

/// The terrain under worm `w` now: the inclination under its centre and
/// Γ*, the mean load on its points where they are (its constant loads
/// plus, on a hill, m g sin β(s_i) of every point), which it returns on a
/// curved terrain.
fn terrain_under(ui: &mut egui::Ui, session: &crate::session::Session, w: usize) -> Option<f64> {
    let scene = &session.scene;
    let latest = &session.latest[w];
    if latest.positions.is_empty() {
        return None;
    }
    let model = scene.worms[w].model(&scene.physics, &scene.terrain);
    let loads = model.loads_at(&latest.positions);
    let mean_load = loads.iter().sum::<f64>() / loads.len() as f64;
    let centre = latest.centre_of_mass();
    let beta = scene.terrain.profile().at(centre).beta().to_degrees();
    ui.label(format!(
        "at s* = {centre:.3}: inclination {beta:.2}°, Γ* = {mean_load:.4}"
    ));
    scene
        .terrain
        .shape
        .straight_inclination()
        .is_none()
        .then_some(mean_load)
}

/// The cycle a controller runs now: its gear, stroke (throttled or not)
/// and brake.
fn cycle(ui: &mut egui::Ui, log: &crate::control::CycleLog, worm: &WormSpec) {
    let Some(now) = log.cycles.last() else {
        return;
    };
    let nominal = match &worm.gait {
        Some(GaitSpec::Constructed { amplitude, .. }) => *amplitude,
        _ => now.amplitude,
    };
    ui.label(format!(
        "cycle {} from t = {:.2}: gear a = {}",
        log.cycles.len(),
        now.t,
        now.resting
    ));
    if now.amplitude < nominal && log.stopped.is_none() {
        ui.colored_label(
            egui::Color32::from_rgb(255, 190, 60),
            format!("throttled: ε = {:.4} (nominal {nominal})", now.amplitude),
        );
    }
    if now.brake > 0.0 {
        let n = worm.points as f64;
        let friction = now.brake * n / (n - now.resting as f64);
        ui.colored_label(
            egui::Color32::from_rgb(120, 180, 255),
            format!(
                "braking: B = {:.4}, F+ = {friction:.4} on each sliding spike",
                now.brake
            ),
        );
    }
    if let Some(reason) = &log.stopped {
        ui.colored_label(egui::Color32::from_rgb(255, 120, 120), reason);
    }
}

fn editor(ui: &mut egui::Ui, state: &mut AppState, restart: &mut MessageWriter<Restart>) {
    ui.label(egui::RichText::new("Worm and gait").strong());
    let form = &mut state.edit;
    egui::Grid::new("editor").num_columns(2).show(ui, |ui| {
        if let Some((a, reversed, amplitude, period)) = &mut form.constructed {
            ui.label("points N");
            ui.add(egui::DragValue::new(&mut form.points).range(2..=64));
            ui.end_row();
            ui.label("resting a");
            ui.add(egui::DragValue::new(a).range(1..=63));
            ui.end_row();
            ui.label("wave");
            ui.checkbox(reversed, "tail to head");
            ui.end_row();
            ui.label("amplitude ε");
            ui.add(
                egui::DragValue::new(amplitude)
                    .speed(0.005)
                    .range(0.001..=0.95),
            );
            ui.end_row();
            ui.label("period T");
            ui.add(egui::DragValue::new(period).speed(0.01).range(0.01..=100.0));
            ui.end_row();
        }
        ui.label("mass m");
        ui.add(
            egui::DragValue::new(&mut form.mass)
                .speed(0.01)
                .range(1e-3..=1e3),
        );
        ui.end_row();
        ui.label("drag k0");
        ui.add(
            egui::DragValue::new(&mut form.drag)
                .speed(0.05)
                .range(0.0..=1e3),
        );
        ui.end_row();
        ui.label("load Γ");
        ui.add(egui::DragValue::new(&mut form.load).speed(0.1));
        ui.end_row();
        ui.label("ground");
        ground_picker(ui, &mut form.ground);
        ui.end_row();
        if let Some(law) = &mut form.adaptive {
            controller_form::rows(law, ui);
        }
    });
    if ui.button("apply and restart").clicked() {
        match state.edit.apply_to(&state.scene) {
            Ok(scene) => {
                restart.write(Restart(scene));
            }
            Err(error) => state.error = Some(format!("edit refused: {error}")),
        }
    }
}

/// Spikes, spikes of finite strength (with their λ̂) or frictionless ground.
fn ground_picker(ui: &mut egui::Ui, ground: &mut GroundLaw) {
    ui.horizontal(|ui| {
        let strength = match ground {
            GroundLaw::FiniteSpikes { strength } => *strength,
            _ => 10.0,
        };
        ui.radio_value(ground, GroundLaw::Spikes, "spikes");
        ui.radio_value(ground, GroundLaw::FiniteSpikes { strength }, "finite λ̂");
        ui.radio_value(ground, GroundLaw::Frictionless, "none");
        match ground {
            GroundLaw::FiniteSpikes { strength } => {
                ui.add(egui::DragValue::new(strength).range(0.01..=1e4).speed(0.1));
            }
            GroundLaw::Spikes | GroundLaw::Frictionless => {}
            // Friction laws are kept as the scene file has them.
            other => {
                let name = format!("{other:?}");
                ui.label(name.split_whitespace().next().unwrap_or("").to_string() + " (scene)");
            }
        }
    });
}
