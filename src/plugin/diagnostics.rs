//! Vermis's numbers in Bevy's `DiagnosticsStore`, as bevy_rapier's and
//! avian's physics diagnostics plugins put theirs: what a step costs and
//! where its time goes, how many worms are running and how many
//! simulations blew up. Any diagnostics display reads them (Bevy's
//! `LogDiagnosticsPlugin`, the desktop app's panel).
//!
//! Add [`VermisDiagnosticsPlugin`] after [`super::VermisPlugin`]: it times
//! every simulation spawned from then on, and after every step's `Measure`
//! adds one measurement per path, summed over the simulations (the times
//! in milliseconds per step).

use bevy::diagnostic::{Diagnostic, DiagnosticPath, Diagnostics, RegisterDiagnostic};
use bevy::prelude::*;

use super::entities::PluginSchedule;
use super::{Simulation, VermisSystems};
use crate::physics::timing::StepTimes;
use crate::session::Status;

/// How one of the times is read off [`StepTimes`].
type ReadTime = fn(&StepTimes) -> std::time::Duration;

/// Puts Vermis's step times and counts into Bevy's `DiagnosticsStore`.
#[derive(Default)]
pub struct VermisDiagnosticsPlugin;

impl VermisDiagnosticsPlugin {
    /// Wall time of a step of every simulation (control, drive, rapier's
    /// step with the chain solve, measurement, theory, recorder), ms.
    pub const STEP_TIME: DiagnosticPath = DiagnosticPath::const_new("vermis/step_time");
    /// Of that, the kinematic worms' exact chain solves, ms.
    pub const CHAIN_SOLVE_TIME: DiagnosticPath =
        DiagnosticPath::const_new("vermis/chain_solve_time");
    /// Of that, rapier's pipeline step, ms.
    pub const ENGINE_TIME: DiagnosticPath = DiagnosticPath::const_new("vermis/engine_time");
    /// Of that, the theories advanced beside the worms, ms.
    pub const THEORY_TIME: DiagnosticPath = DiagnosticPath::const_new("vermis/theory_time");
    /// Of that, the recorder's samples, ms.
    pub const RECORDER_TIME: DiagnosticPath = DiagnosticPath::const_new("vermis/recorder_time");
    /// Worms of the simulations still running.
    pub const WORMS: DiagnosticPath = DiagnosticPath::const_new("vermis/worms");
    /// Simulations that blew up.
    pub const BLOW_UPS: DiagnosticPath = DiagnosticPath::const_new("vermis/blow_ups");

    /// The times' paths, with how each is read off [`StepTimes`].
    const TIMES: [(DiagnosticPath, ReadTime); 5] = [
        (Self::STEP_TIME, |t| t.total),
        (Self::CHAIN_SOLVE_TIME, |t| t.chain_solve),
        (Self::ENGINE_TIME, |t| t.engine),
        (Self::THEORY_TIME, |t| t.theory),
        (Self::RECORDER_TIME, |t| t.recorder),
    ];
}

impl Plugin for VermisDiagnosticsPlugin {
    fn build(&self, app: &mut App) {
        for (path, _) in Self::TIMES {
            app.register_diagnostic(Diagnostic::new(path).with_suffix("ms"));
        }
        app.register_diagnostic(Diagnostic::new(Self::WORMS))
            .register_diagnostic(Diagnostic::new(Self::BLOW_UPS))
            .add_observer(time_new_simulation);
    }

    /// In the schedule [`super::VermisPlugin`] runs in, after its `Measure`.
    fn finish(&self, app: &mut App) {
        let Some(schedule) = app.world().get_resource::<PluginSchedule>().map(|s| s.0) else {
            warn!("VermisDiagnosticsPlugin needs VermisPlugin: no diagnostics");
            return;
        };
        app.add_systems(
            schedule,
            measure_diagnostics
                .after(VermisSystems::Measure)
                .before(VermisSystems::Writeback),
        );
    }
}

/// Times every phase of a new simulation.
fn time_new_simulation(add: On<Add, Simulation>, mut sims: Query<&mut Simulation>) {
    if let Ok(mut sim) = sims.get_mut(add.entity) {
        sim.session_mut().time_steps(true);
    }
}

/// The step's times and counts of every simulation, as measurements.
fn measure_diagnostics(mut sims: Query<&mut Simulation>, mut diagnostics: Diagnostics) {
    let (mut times, mut worms, mut blow_ups) = (StepTimes::default(), 0, 0);
    for mut sim in &mut sims {
        let session = sim.session_mut();
        times.add(session.take_step_times().unwrap_or_default());
        if session.is_running() {
            worms += session.scene.worms.len();
        }
        if matches!(session.status, Status::Failed(_)) {
            blow_ups += 1;
        }
    }
    // Per step: a simulation that did not step this time adds nothing.
    let steps = times.steps.max(1) as f64 / sims.iter().count().max(1) as f64;
    for (path, read) in VermisDiagnosticsPlugin::TIMES {
        diagnostics.add_measurement(&path, || read(&times).as_secs_f64() * 1e3 / steps);
    }
    diagnostics.add_measurement(&VermisDiagnosticsPlugin::WORMS, || worms as f64);
    diagnostics.add_measurement(&VermisDiagnosticsPlugin::BLOW_UPS, || blow_ups as f64);
}
