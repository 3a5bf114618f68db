//! The whole terrain at a glance, for a worm on a curve: the profile, each
//! worm's place on it, and a controller's cycles marked as the book's
//! figures mark them (Figs. 2.37–2.43): a circle where a cycle starts, a
//! cross where the gear shifts, blue where a cycle brakes and orange where
//! it is throttled. The world view follows the worm up close; this shows
//! where on the hill it is.

use bevy_egui::egui;
use egui_plot::{Line, MarkerShape, Plot, PlotPoints, Points};

use crate::control::CycleLog;
use crate::plugin::Simulation;
use crate::terrain::Profile;

/// Most points of the drawn profile: enough for any hill at panel size.
const PROFILE_POINTS: usize = 600;

const BRAKE: egui::Color32 = egui::Color32::from_rgb(120, 180, 255);
const THROTTLE: egui::Color32 = egui::Color32::from_rgb(255, 190, 60);

/// The map, under a heading, if the terrain is curved.
pub fn whole_terrain(ui: &mut egui::Ui, sim: &Simulation) {
    let session = sim.session();
    let terrain = &session.scene.terrain;
    if terrain.shape.straight_inclination().is_some() {
        return;
    }
    let profile = terrain.profile();
    ui.label(egui::RichText::new("The whole terrain").strong());
    ui.label("white: the worm; grey circles: cycle starts, crosses: gear shifts; blue: brakes; orange: throttle");
    Plot::new("terrain-map")
        .height(130.0)
        .data_aspect(1.0)
        .allow_scroll(false)
        .show(ui, |plot| {
            plot.line(
                Line::new("terrain", outline(&profile))
                    .color(egui::Color32::from_rgb(140, 128, 107)),
            );
            for (w, latest) in session.latest.iter().enumerate() {
                if latest.positions.is_empty() {
                    continue;
                }
                if let Some(log) = session.controls[w].cycles() {
                    marks(plot, &profile, log);
                }
                let place = profile.at(latest.centre_of_mass());
                let name = &session.scene.worms[w].name;
                plot.points(
                    Points::new(name.clone(), vec![[place.x, place.y]])
                        .shape(MarkerShape::Diamond)
                        .radius(5.0)
                        .color(egui::Color32::WHITE),
                );
            }
        });
}

/// The profile between its ends (a curve's are finite), at
/// [`PROFILE_POINTS`] + 1 places.
fn outline(profile: &Profile) -> PlotPoints<'static> {
    let (start, end) = profile.ends();
    let step = (end - start) / PROFILE_POINTS as f64;
    (0..=PROFILE_POINTS)
        .map(|k| {
            let place = profile.at(start + k as f64 * step);
            [place.x, place.y]
        })
        .collect()
}

/// A controller's cycles on the profile: starts, gear shifts, brakes and
/// throttling.
fn marks(plot: &mut egui_plot::PlotUi, profile: &Profile, log: &CycleLog) {
    let at = |s: f64| {
        let place = profile.at(s);
        [place.x, place.y]
    };
    let starts: Vec<[f64; 2]> = log.cycles.iter().map(|c| at(c.s)).collect();
    let shifts: Vec<[f64; 2]> = (log.cycles.windows(2))
        .filter(|pair| pair[0].resting != pair[1].resting)
        .map(|pair| at(pair[1].s))
        .collect();
    let braked: Vec<[f64; 2]> = (log.cycles.iter().filter(|c| c.brake > 0.0))
        .map(|c| at(c.s))
        .collect();
    let throttled: Vec<[f64; 2]> = (log.cycles.iter().filter(|c| c.throttle.is_some()))
        .map(|c| at(c.s))
        .collect();
    let gray = egui::Color32::from_gray(200);
    let kinds = [
        ("cycle starts", starts, MarkerShape::Circle, gray),
        ("gear shifts", shifts, MarkerShape::Cross, gray),
        ("brakes", braked, MarkerShape::Down, BRAKE),
        ("throttle", throttled, MarkerShape::Up, THROTTLE),
    ];
    for (name, points, shape, color) in kinds {
        if !points.is_empty() {
            plot.points(
                Points::new(name, points)
                    .shape(shape)
                    .radius(3.5)
                    .color(color),
            );
        }
    }
}
