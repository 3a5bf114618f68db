//! The README's plugin snippet as a program: your own Bevy app with
//! `MinimalPlugins` and [`VermisPlugin`], a worm spawned from a scene file
//! as an entity, your own system reading the worm's components after the
//! plugin's writeback, and the app ending on the plugin's [`RunFinished`]
//! message. It prints the worm's centre of mass against the theory's every
//! half second of simulated time.
//!
//! The app sets `Time<Fixed>` to the scene's dt itself (the plugin never
//! touches it), and time advances by exactly 100 fixed steps per update
//! (not by the wall clock), so the run is the same on every machine.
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
    app.add_plugins((MinimalPlugins, VermisPlugin::default()))
        .insert_resource(Time::<Fixed>::from_seconds(scene.physics.dt))
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(100))
        .add_systems(FixedUpdate, report.after(VermisSystems::Writeback))
        .add_systems(Update, exit_when_finished);
    // Virtual time is clamped to 250 ms per update by default, which would
    // drop fixed steps from a batch of 100 at dt = 1/60.
    app.world_mut()
        .resource_mut::<Time<Virtual>>()
        .set_max_delta(std::time::Duration::MAX);
    single_threaded_fixed_schedules(&mut app);
    app.world_mut().spawn(Simulation::new(scene));
    app.run();
    Ok(())
}

/// Your system: the worm entities' components after each step.
fn report(time: Res<Time>, worms: Query<(&Worm, &WormMotion, &TheoryMotion)>) {
    let t = time.elapsed_secs_f64();
    let every = 0.5;
    if ((t / every).round() * every - t).abs() > 0.5 * time.delta_secs_f64() {
        return;
    }
    for (worm, sim, theory) in &worms {
        println!(
            "t = {t:5.2}  {}: x* = {:9.5} ({:?})  theory {:9.5}",
            worm.name(),
            sim.centre_of_mass,
            sim.mode,
            theory.centre_of_mass
        );
    }
}

fn exit_when_finished(mut finished: MessageReader<RunFinished>, mut exit: MessageWriter<AppExit>) {
    for run in finished.read() {
        println!("finished at t = {}", run.time);
        exit.write(AppExit::Success);
    }
}
