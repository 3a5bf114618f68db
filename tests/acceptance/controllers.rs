//! Controllers behind their one interface: a user's own controller reads
//! every step's state once, in order, as the plain feedback the scene's
//! controllers read, and what it commands acts on the simulation and (its
//! own instance) on the theory alike.

use std::path::Path;
use std::sync::{Arc, Mutex};

use vermis::control::{Command, Controller, Feedback};
use vermis::scene::Scene;
use vermis::session::Session;

fn session(path: &str) -> Session {
    Session::new(Scene::load(Path::new(path)).unwrap_or_else(|e| panic!("{e}")))
}

/// What a controller was shown: (t, dt, centre, positions).
type Shown = Arc<Mutex<Vec<(f64, f64, f64, Vec<f64>)>>>;

/// Commands nothing; keeps what it was shown.
struct Watcher(Shown);

impl Controller for Watcher {
    fn control(&mut self, feedback: &Feedback<'_>, _: &mut Command) {
        let state = (feedback.t, feedback.dt, feedback.centre);
        let positions = feedback.positions.to_vec();
        self.0
            .lock()
            .unwrap()
            .push((state.0, state.1, state.2, positions));
    }
}

#[test]
fn a_users_controller_reads_every_step_once_and_the_end_with_no_step_to_come() {
    let mut sim = session("scenes/gait_n3_a1.ron");
    let shown = Shown::default();
    sim.add_controller(0, Box::new(Watcher(shown.clone())))
        .expect("worm 0");
    let dt = sim.world.dt();
    let mut states = Vec::new();
    while sim.is_running() {
        states.push((sim.world.time(), sim.latest[0].positions.clone()));
        sim.advance();
    }
    states.push((sim.world.time(), sim.latest[0].positions.clone()));
    let shown = shown.lock().unwrap();
    assert_eq!(shown.len() as u64, sim.total_steps() + 1);
    for (k, ((t, step, centre, positions), (t_state, state))) in
        shown.iter().zip(&states).enumerate()
    {
        assert_eq!(t, t_state, "call {k} at the step's time");
        assert_eq!(positions, state, "call {k} reads the last measurement");
        let mean = state.iter().sum::<f64>() / state.len() as f64;
        assert_eq!(*centre, mean, "call {k}: the centre of those positions");
        let last = k + 1 == shown.len();
        assert_eq!(
            *step,
            if last { 0.0 } else { dt },
            "call {k}: the coming step"
        );
    }
}

/// Brakes every spike with forward sliding friction `friction` from `from` on.
struct BrakeFrom {
    from: f64,
    friction: f64,
}

impl Controller for BrakeFrom {
    fn control(&mut self, feedback: &Feedback<'_>, command: &mut Command) {
        if feedback.t >= self.from {
            command.brake_friction = Some(self.friction);
        }
    }
}

fn braked_run(friction: Option<f64>) -> vermis::report::WormReport {
    let mut sim = session("scenes/finite_spikes_n3_a1.ron");
    if let Some(friction) = friction {
        let brake = || {
            Box::new(BrakeFrom {
                from: 0.0,
                friction,
            })
        };
        sim.add_controller(0, brake()).expect("worm 0");
        sim.controls[0].theory.push(brake());
    }
    sim.run_to_end().expect("no blow-up");
    sim.report(1.0).worms.remove(0)
}

#[test]
fn a_users_brake_loads_the_resting_spike_in_the_simulation_and_its_theory_alike() {
    let free = braked_run(None);
    let braked = braked_run(Some(BRAKE));
    // N = 3, a = 1: two spikes slide forward against F+ each, and the
    // resting one carries both on top of its share of the load; the worm
    // still walks at the gait's speed (the spikes hold, 49.87 < 50.3).
    let added = braked.sim.max_spike_force - free.sim.max_spike_force;
    assert!(
        (added - 2.0 * BRAKE).abs() <= 1e-9,
        "the resting spike carries {added} more, not 2 F+ = {}",
        2.0 * BRAKE
    );
    assert_eq!(
        braked.sim.mean_speed, free.sim.mean_speed,
        "the spikes hold"
    );
    // The theory's spikes, braked by the theory's own instance, match the
    // simulation's as closely as without a brake (1.1e-5 measured both
    // ways; a brake on one side alone would leave 0.3 between them).
    let rms = braked.sim.spike_force_rms_error.expect("spikes compared");
    assert!(
        rms <= 2e-5,
        "spike forces against the theory's: rms {rms:.2e}"
    );
}

/// The brake F+: the resting spike's peak rises by 2 F+ = 0.6 to 49.87,
/// within λ̂ = 50.3 (0.6 and more break it).
const BRAKE: f64 = 0.3;
