//! Live plots (egui_plot) of simulation against theory, in the manner of the
//! book's figures: x_i(t) solid and dashed (Fig. 2.14), or for a strain-wave
//! worm the space–time picture of material points and spikes (Figs.
//! 2.32–2.35), the centre-of-mass speed against the theory's mean, σ(t) with
//! its zero line and skidding intervals shaded (Fig. 2.10), and the spike
//! resultant.

use bevy_egui::egui;
use egui_plot::{FilledArea, HLine, Legend, Line, LineStyle, Plot, PlotPoints, VLine};

use super::tracking_plots::{self, TrackingContext};
use crate::control::CycleLog;
use crate::plugin::Simulation;
use crate::report::recorder::WormSample;

/// The shown samples of the first worm, with their times.
pub type Shown<'a> = [(f64, WormSample<'a>)];

/// Simulated seconds shown in the plots.
const WINDOW: f64 = 8.0;

/// The plot panel along the bottom of `viewport`.
pub fn bottom_panel(viewport: &mut egui::Ui, sim: &Simulation) {
    let session = sim.session();
    let recorder = &session.recorder;
    let t_end = recorder.times().last().copied().unwrap_or(0.0);
    let shown: Vec<(f64, WormSample)> = (recorder.worm(0).rev())
        .take_while(|(t, _)| *t >= t_end - WINDOW)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let mean_speed = session
        .scans
        .first()
        .map_or(0.0, |s| s.kinematic_mean_speed);
    egui::Panel::bottom("vermis-plots")
        .exact_size(super::view::BOTTOM_PANEL)
        .show(viewport, |ui| {
            let strain_wave = matches!(
                session.world.worms.first().map(|w| w.gait.as_ref()),
                Some(crate::gait::Gait::Soliton(_))
            );
            let tracking = tracking_context(sim);
            ui.columns(4, |columns| {
                if let Some(context) = &tracking {
                    positions(&mut columns[0], &shown);
                    tracking_plots::error_plot(&mut columns[1], &shown, context);
                    tracking_plots::gain_plot(&mut columns[2], &shown, context);
                    tracking_plots::input_plot(&mut columns[3], &shown, context);
                    return;
                }
                if strain_wave {
                    let spiked = &session.tracks[0].setup().spiked;
                    space_time(&mut columns[0], &shown, spiked);
                } else {
                    positions(&mut columns[0], &shown);
                }
                let cycles = session.controls.first().and_then(|c| c.cycles());
                speed(&mut columns[1], &shown, mean_speed, cycles);
                sigma(&mut columns[2], &shown);
                spike_forces(&mut columns[3], &shown);
            });
        });
}

/// The first worm's λ-tracking data, if it has an adaptive input.
fn tracking_context(sim: &Simulation) -> Option<TrackingContext> {
    let session = sim.session();
    let spec = session.scene.worms.first()?;
    let model = spec.model(&session.scene.physics, &session.scene.terrain);
    Some(TrackingContext {
        law: spec.adaptive_law()?,
        mimic: spec.mimic(&session.world.worms[0].gait, &model),
        events: spec.events(&session.scene.terrain),
    })
}

fn series(shown: &Shown, value: impl Fn(&WormSample) -> f64) -> PlotPoints<'static> {
    shown
        .iter()
        .map(|(t, sample)| [*t, value(sample)])
        .collect::<Vec<[f64; 2]>>()
        .into()
}

fn positions(ui: &mut egui::Ui, shown: &Shown) {
    ui.label("x_i(t): simulation solid, theory dashed");
    let points = shown.first().map_or(0, |(_, s)| s.positions().len());
    Plot::new("positions").allow_scroll(false).show(ui, |plot| {
        for i in 0..points {
            let color =
                egui::Color32::from_rgb(90 + (i * 37 % 160) as u8, 140, 255 - (i * 29 % 140) as u8);
            plot.line(Line::new(format!("x{i}"), series(shown, |s| s.positions()[i])).color(color));
            plot.line(
                Line::new(
                    format!("theory x{i}"),
                    series(shown, |s| s.theory_positions()[i]),
                )
                .color(egui::Color32::WHITE)
                .style(LineStyle::dashed_loose())
                .width(1.0),
            );
        }
    });
}

/// Material points traced per space–time plot: a dozen, head and tail included.
const TRACED: usize = 12;
/// Body outlines drawn per space–time plot (one per run of the wave roughly).
const OUTLINES: usize = 16;

/// The book's space–time picture (Figs. 2.32–2.35): time upward, a dozen
/// material points as solid lines, the spiked points dashed (all of them
/// when there are a few; the traced ones when every point is spiked), and
/// the body from tail to head at regular times.
fn space_time(ui: &mut egui::Ui, shown: &Shown, spiked: &[bool]) {
    ui.label("space–time: material points solid, spikes dashed");
    let points = spiked.len();
    let step = points.div_ceil(TRACED).max(1);
    let traced: Vec<usize> = (0..points).step_by(step).chain([points - 1]).collect();
    let few_spikes = spiked.iter().filter(|k| **k).count() <= TRACED;
    let path = |i: usize| -> PlotPoints<'static> {
        shown
            .iter()
            .map(|(t, s)| [s.positions()[i], *t])
            .collect::<Vec<[f64; 2]>>()
            .into()
    };
    Plot::new("space-time")
        .allow_scroll(false)
        .show(ui, |plot| {
            for &i in &traced {
                plot.line(Line::new(format!("ξ{i}"), path(i)).color(egui::Color32::LIGHT_BLUE));
            }
            for i in (0..points).filter(|&i| spiked[i] && (few_spikes || traced.contains(&i))) {
                plot.line(
                    Line::new(format!("spike {i}"), path(i))
                        .color(egui::Color32::from_rgb(120, 230, 140))
                        .style(LineStyle::dashed_loose()),
                );
            }
            let every = (shown.len() / OUTLINES).max(1);
            for (t, s) in shown.iter().step_by(every) {
                let x = s.positions();
                let outline = vec![[x[points - 1], *t], [x[0], *t]];
                plot.line(Line::new("body", PlotPoints::from(outline)).color(egui::Color32::GRAY));
            }
        });
}

/// The centre's speed against the theory's; a controlled worm's cycle
/// starts as vertical lines (blue where the cycle brakes, orange where it
/// is throttled) instead of the scene gait's kinematic mean, which its
/// changing gait does not keep.
fn speed(ui: &mut egui::Ui, shown: &Shown, kinematic_mean: f64, cycles: Option<&CycleLog>) {
    ui.label("centre-of-mass speed v*(t)");
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    // The theory's v* = W_0 + w, differenced from its centre-of-mass samples.
    let theory: Vec<[f64; 2]> = shown
        .windows(2)
        .map(|p| {
            let (t0, t1) = (p[0].0, p[1].0);
            let dx = p[1].1.theory_centre_of_mass() - p[0].1.theory_centre_of_mass();
            [0.5 * (t0 + t1), dx / (t1 - t0).max(f64::MIN_POSITIVE)]
        })
        .collect();
    Plot::new("speed")
        .allow_scroll(false)
        .legend(Legend::default())
        .show(ui, |plot| {
            plot.line(Line::new(
                "simulation",
                series(shown, |s| mean(s.velocities())),
            ));
            plot.line(
                Line::new("theory", PlotPoints::from(theory)).style(LineStyle::dashed_loose()),
            );
            let Some(log) = cycles else {
                plot.hline(
                    HLine::new("kinematic mean (2.53)", kinematic_mean)
                        .style(LineStyle::dashed_loose()),
                );
                return;
            };
            let from = shown.first().map_or(0.0, |(t, _)| *t);
            for cycle in log.cycles.iter().filter(|c| c.t >= from) {
                let (name, color) = if cycle.brake > 0.0 {
                    ("braked cycle", egui::Color32::from_rgb(120, 180, 255))
                } else if cycle.throttle.is_some() {
                    ("throttled cycle", egui::Color32::from_rgb(255, 190, 60))
                } else {
                    ("cycle start", egui::Color32::from_gray(110))
                };
                plot.vline(VLine::new(name, cycle.t).color(color));
            }
        });
}

fn sigma(ui: &mut egui::Ui, shown: &Shown) {
    if shown.first().is_some_and(|(_, s)| s.sigma().is_none()) {
        return link_lengths(ui, shown);
    }
    ui.label("σ(t), skidding shaded");
    let sigma = series(shown, |s| s.sigma().unwrap_or(f64::NAN));
    let (lo, hi) = sigma
        .points()
        .iter()
        .fold((0.0_f64, 0.0_f64), |(lo, hi), p| (lo.min(p.y), hi.max(p.y)));
    let times: Vec<f64> = shown.iter().map(|(t, _)| *t).collect();
    let skid_top: Vec<f64> = shown
        .iter()
        .map(|(_, s)| if s.w() > Some(0.0) { hi } else { lo })
        .collect();
    let bottom = vec![lo; times.len()];
    Plot::new("sigma").allow_scroll(false).show(ui, |plot| {
        plot.add(
            FilledArea::new("skidding (w > 0)", &times, &bottom, &skid_top)
                .fill_color(egui::Color32::from_rgba_unmultiplied(255, 120, 40, 110)),
        );
        plot.hline(HLine::new("σ = 0", 0.0).color(egui::Color32::GRAY));
        plot.line(Line::new("σ", sigma).color(egui::Color32::from_rgb(255, 200, 80)));
    });
}

/// Under dynamic drives: the link lengths, simulation solid, theory dashed.
fn link_lengths(ui: &mut egui::Ui, shown: &Shown) {
    ui.label("link lengths l_j(t): simulation solid, theory dashed");
    let links = shown.first().map_or(0, |(_, s)| s.positions().len() - 1);
    Plot::new("lengths").allow_scroll(false).show(ui, |plot| {
        for j in 0..links {
            plot.line(Line::new(
                format!("l{}", j + 1),
                series(shown, |s| s.positions()[j] - s.positions()[j + 1]),
            ));
            plot.line(
                Line::new(
                    format!("theory l{}", j + 1),
                    series(shown, |s| {
                        s.theory_positions()[j] - s.theory_positions()[j + 1]
                    }),
                )
                .style(LineStyle::dashed_loose()),
            );
        }
    });
}

fn spike_forces(ui: &mut egui::Ui, shown: &Shown) {
    ui.label("ground force resultant Σλ (spikes: vs N λ*)");
    Plot::new("forces")
        .allow_scroll(false)
        .legend(Legend::default())
        .show(ui, |plot| {
            plot.line(Line::new(
                "simulation Σλ",
                series(shown, |s| s.spike_forces().iter().sum()),
            ));
            plot.line(
                Line::new("theory", series(shown, |s| s.theory_spike_sum()))
                    .style(LineStyle::dashed_loose()),
            );
        });
}
