//! The README's plugin snippet as a program: your own Bevy app with
//! `MinimalPlugins`, [`VermisPlugin`] simulating a scene in `FixedUpdate`,
//! and your own system ordered after [`VermisSet::Measure`], where it sees
//! each step's measurement (a controller would set what the next step's
//! `Drive` uses). Here it reports the worm's centre of mass against the
//! theory's every half second of simulated time.
//!
//! Time advances by exactly 100 fixed steps per update (not by the wall
//! clock), so the run is the same on every machine and ends with the scene.
//!
//! Run with `cargo run --release --example plugin_app [SCENE]`.

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use vermis::prelude::*;

fn main() -> Result<(), SceneError> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or("scenes/gait_n7_a4.ron".into());
    let scene = Scene::load(path.as_ref())?;
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, VermisPlugin::new(scene)))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(100))
        .add_systems(FixedUpdate, report.after(VermisSet::Measure));
    // Virtual time is clamped to 250 ms per update by default, which would
    // drop fixed steps from a batch of 100 at dt = 1/60.
    app.world_mut()
        .resource_mut::<Time<Virtual>>()
        .set_max_delta(std::time::Duration::MAX);
    single_threaded_fixed_schedules(&mut app);
    app.finish();
    app.cleanup();
    loop {
        app.update();
        let session = &app.world().resource::<Simulation>().0;
        if !session.is_running() {
            println!("finished: {:?}", session.status);
            return Ok(());
        }
    }
}

/// Your system: reads the simulation after each step's measurement.
fn report(sim: Res<Simulation>) {
    let session = &sim.0;
    let steps = session.world.steps();
    let every = (0.5 / session.world.dt()).round() as u64;
    if !steps.is_multiple_of(every) {
        return;
    }
    let sim_com = session.world.measure(0).centre_of_mass();
    let theory_com = session.theories[0].centre_of_mass();
    println!(
        "t = {:5.2}  x* = {sim_com:9.5}  theory {theory_com:9.5}",
        session.world.time()
    );
}
