//! The panel's fields for an adaptive input (spec 03 §3): adaptor, γ, δ,
//! t_d, λ, ε, κ and k(0) of the worm's [`AdaptiveLaw`], edited like the
//! gait's and applied on restart.

use bevy_egui::egui;

use crate::control::{AdaptiveLaw, Adaptor};

/// The adaptors, as the picker lists them.
const ADAPTORS: [(Adaptor, &str); 5] = [
    (Adaptor::A1, "A1"),
    (Adaptor::A2, "A2"),
    (Adaptor::A3, "A3"),
    (Adaptor::A4, "A4"),
    (Adaptor::A5, "A5"),
];

/// The law's rows of the editor grid.
pub fn rows(law: &mut AdaptiveLaw, ui: &mut egui::Ui) {
    ui.label("adaptor");
    ui.horizontal(|ui| {
        for (adaptor, name) in ADAPTORS {
            ui.radio_value(&mut law.adaptor, adaptor, name);
        }
    });
    ui.end_row();
    let fields = [
        ("gain factor γ", &mut law.gamma, 1.0),
        ("decay δ", &mut law.delta, 0.01),
        ("hold t_d", &mut law.hold, 0.05),
        ("tolerance λ", &mut law.tolerance, 0.001),
        ("inner strip ε", &mut law.inner, 0.001),
        ("weight κ of ė", &mut law.kappa, 0.01),
        ("gain k(0)", &mut law.initial_gain, 1.0),
    ];
    for (label, value, speed) in fields {
        ui.label(label);
        ui.add(egui::DragValue::new(value).speed(speed));
        ui.end_row();
    }
}
