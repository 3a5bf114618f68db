//! The Bevy plugin under `MinimalPlugins`, driven by `app.update()`.

use bevy::prelude::*;

use vermis::plugin::headless::{headless_app, run_headless};
use vermis::plugin::{Simulation, VermisSet};
use vermis::session::Session;

use crate::physics::constructed_scene;

fn scene() -> vermis::scene::Scene {
    constructed_scene(4, 2, "TailToHead", 0.1, "D2", 4.0, 1.0, 1e-3, 2.0)
}

#[test]
fn each_update_runs_the_requested_fixed_steps_in_order() {
    #[derive(Resource, Default)]
    struct Seen(Vec<u64>);
    let mut app = headless_app(scene(), 25);
    app.init_resource::<Seen>().add_systems(
        FixedUpdate,
        (|sim: Res<Simulation>, mut seen: ResMut<Seen>| seen.0.push(sim.0.world.steps()))
            .after(VermisSet::Measure),
    );
    // Bevy's first update only starts the clock; every later one runs 25 steps.
    for _ in 0..5 {
        app.update();
    }
    let seen = &app.world().resource::<Seen>().0;
    assert_eq!(seen.len(), 100, "4 timed updates × 25 fixed steps");
    assert_eq!(
        *seen,
        (1..=100).collect::<Vec<u64>>(),
        "a system after Measure sees every step once, in order"
    );
}

#[test]
fn a_headless_bevy_run_equals_the_plain_session_bit_for_bit() {
    // A kinematic drive on spikes, and a dynamic drive on stiction, whose
    // ground joints carry a slip state from step to step.
    let sticky = vermis::scene::Scene::load("scenes/inchworm_sticky.ron".as_ref())
        .unwrap_or_else(|e| panic!("{e}"));
    for (scene, steps) in [(scene(), 2000), (sticky, 8000)] {
        let bevy_run = run_headless(scene.clone(), |_, _| {}).expect("no blow-up");
        let mut plain = Session::new(scene);
        plain.run_to_end().expect("no blow-up");
        assert_eq!(bevy_run.session.world.steps(), steps);
        assert_eq!(bevy_run.session.recorder.samples, plain.recorder.samples);
        let (a, b) = (bevy_run.session.report(1.0), plain.report(1.0));
        assert_eq!(a.worms, b.worms);
    }
}

#[test]
fn progress_reaches_the_total() {
    let mut last = (0, 1);
    run_headless(scene(), |done, total| last = (done, total)).expect("no blow-up");
    assert_eq!(last, (2000, 2000));
}
