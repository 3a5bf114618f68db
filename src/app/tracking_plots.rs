//! The plots of a λ-tracking worm, as the book's Figs. 4.2–4.45 show it:
//! ‖e‖(t) with the λ-tube (and the inner ε-tube of Remark 4.2), the gain
//! k(t), and the inputs u_j(t) against the gait-mimicking u_mimic(t) where
//! that exists (the inch-worm); simulation solid, reference dashed, and the
//! scene's scheduled changes (broken spikes, failing actuators, gear
//! shifts, ground patches) marked on the time axis.

use bevy_egui::egui;
use egui_plot::{HLine, Legend, Line, LineStyle, Plot, PlotPoints, PlotUi, VLine};

use super::plots::Shown;
use crate::control::{AdaptiveLaw, error_norm};
use crate::gait::MimicInput;
use crate::report::recorder::{FeedbackView, WormSample};
use crate::scene::events::Event;

/// What the plots need besides the samples.
pub struct TrackingContext {
    /// The controller's data (λ, ε).
    pub law: AdaptiveLaw,
    /// u_mimic(t), for an inch-worm.
    pub mimic: Option<MimicInput>,
    /// The scene's scheduled changes.
    pub events: Vec<Event>,
}

/// One side's loop in a sample.
fn side<'a>(sample: &WormSample<'a>, reference: bool) -> Option<FeedbackView<'a>> {
    if reference {
        sample.theory_feedback()
    } else {
        sample.feedback()
    }
}

/// (t, value) of one side's loop over the shown samples.
fn series(
    shown: &Shown,
    reference: bool,
    value: impl Fn(&FeedbackView) -> f64,
) -> PlotPoints<'static> {
    shown
        .iter()
        .filter_map(|(t, sample)| side(sample, reference).map(|f| [*t, value(&f)]))
        .collect::<Vec<[f64; 2]>>()
        .into()
}

/// Both sides of one quantity: simulation solid, reference dashed.
fn both(plot: &mut PlotUi, shown: &Shown, name: &str, value: impl Fn(&FeedbackView) -> f64) {
    plot.line(Line::new(name.to_string(), series(shown, false, &value)));
    plot.line(
        Line::new(format!("reference {name}"), series(shown, true, &value))
            .style(LineStyle::dashed_loose()),
    );
}

/// The scheduled changes inside the shown window, as vertical lines.
fn mark_events(plot: &mut PlotUi, shown: &Shown, events: &[Event]) {
    let (Some(first), Some(last)) = (shown.first(), shown.last()) else {
        return;
    };
    for event in events.iter().filter(|e| (first.0..=last.0).contains(&e.t)) {
        plot.vline(
            VLine::new(event.what.clone(), event.t)
                .color(egui::Color32::from_rgb(255, 120, 90))
                .style(LineStyle::dotted_dense()),
        );
    }
}

/// ‖e‖ with its tubes.
pub fn error_plot(ui: &mut egui::Ui, shown: &Shown, context: &TrackingContext) {
    // egui's font has no ‖: the norm is written |e|.
    ui.label("|e(t)| with the λ-tube (ε dotted): simulation solid, reference dashed");
    Plot::new("tracking-error")
        .allow_scroll(false)
        .show(ui, |plot| {
            both(plot, shown, "|e|", |f| error_norm(f.errors));
            plot.hline(HLine::new("λ", context.law.tolerance).color(egui::Color32::LIGHT_GREEN));
            if context.law.inner < context.law.tolerance {
                plot.hline(
                    HLine::new("ε", context.law.inner)
                        .color(egui::Color32::LIGHT_GREEN)
                        .style(LineStyle::dotted_dense()),
                );
            }
            mark_events(plot, shown, &context.events);
        });
}

/// The gain.
pub fn gain_plot(ui: &mut egui::Ui, shown: &Shown, context: &TrackingContext) {
    ui.label("gain k(t): simulation solid, reference dashed");
    Plot::new("tracking-gain")
        .allow_scroll(false)
        .show(ui, |plot| {
            both(plot, shown, "k", |f| f.gain);
            mark_events(plot, shown, &context.events);
        });
}

/// The inputs, and u_mimic where it exists.
pub fn input_plot(ui: &mut egui::Ui, shown: &Shown, context: &TrackingContext) {
    ui.label("inputs u_j(t), u_mimic wide grey (inch-worm)");
    let links = shown
        .first()
        .and_then(|(_, sample)| side(sample, false))
        .map_or(0, |f| f.inputs.len());
    Plot::new("tracking-inputs")
        .allow_scroll(false)
        .legend(Legend::default())
        .show(ui, |plot| {
            if let Some(mimic) = &context.mimic {
                let points: Vec<[f64; 2]> =
                    shown.iter().map(|(t, _)| [*t, mimic.at(0, *t)]).collect();
                plot.line(
                    Line::new("u_mimic", PlotPoints::from(points))
                        .color(egui::Color32::GRAY)
                        .width(3.0),
                );
            }
            for j in 0..links {
                both(plot, shown, &format!("u{}", j + 1), |f| f.inputs[j]);
            }
            mark_events(plot, shown, &context.events);
        });
}
