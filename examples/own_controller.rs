//! Your own controller as a Bevy system in [`VermisSystems::Control`]: it reads
//! the worm's components from the last step and sets [`PointForce`]s that
//! act in this one.
//!
//! The worm (Example 2.21's gait on a load of 8 per point, a third below its
//! no-skid load) skids part of every period and runs at 0.336 instead of
//! the kinematic 0.3. The controller is a pacemaker: a virtual leader moves
//! at the target speed 0.31, and whenever the worm's centre of mass is
//! ahead of it, a brake B = k (x* − x_pace) pulls every point back with
//! B / N. A backward force raises the spikes' hold (σ in (2.80)) and so
//! cuts the skidding: the mean speed over the run drops to 0.317 (0.336
//! without; the proportional brake leaves the worm a little ahead).
//!
//! Run with `cargo run --release --example own_controller`.

use bevy::math::DVec2;
use bevy::prelude::*;
use vermis::plugin::headless::headless_app_with_dt;
use vermis::prelude::*;
use vermis::scene::GaitSpec;
use vermis::scene::builder::{SceneBuilder, WormBuilder};

/// The pacemaker's speed and the brake's gain (force per length ahead).
const TARGET: f64 = 0.31;
const GAIN: f64 = 200.0;
/// The most the brake pulls, in total.
const MAX_BRAKE: f64 = 60.0;

fn main() -> Result<(), vermis::scene::error::Issue> {
    let scene = SceneBuilder::new("paced", 10.0)
        .worm(
            WormBuilder::new("paced", 7)
                .load(8.0)
                .gait(GaitSpec::constructed(4, 0.1, 1.0)),
        )
        .build()?;
    // MinimalPlugins, the plugin, Time<Fixed> at dt, 100 fixed steps per update.
    let mut app = headless_app_with_dt(scene.physics.dt, 100);
    app.add_systems(Startup, fit_brakes)
        .add_systems(FixedUpdate, pacemaker.in_set(VermisSystems::Control))
        .add_systems(Update, report_at_the_end);
    app.world_mut().spawn(Simulation::new(scene));
    app.run();
    Ok(())
}

/// Every point gets a force of its own, zero to begin with.
fn fit_brakes(points: Query<Entity, With<Point>>, mut commands: Commands) {
    for point in &points {
        commands.entity(point).insert(PointForce::default());
    }
}

/// The controller: brake in proportion to the lead over the pacemaker.
fn pacemaker(
    time: Res<Time>,
    worms: Query<(&WormMotion, &Children), With<Worm>>,
    mut brakes: Query<&mut PointForce>,
    mut start: Local<Option<f64>>,
) {
    for (motion, points) in &worms {
        let start = *start.get_or_insert(motion.centre_of_mass);
        let pace = start + TARGET * time.elapsed_secs_f64();
        let brake = (GAIN * (motion.centre_of_mass - pace)).clamp(0.0, MAX_BRAKE);
        let mut each = brakes.iter_many_mut(points);
        while let Some(mut force) = each.fetch_next() {
            *force = PointForce::AlongGround(DVec2::new(-brake / points.len() as f64, 0.0));
        }
    }
}

fn report_at_the_end(
    mut finished: MessageReader<RunFinished>,
    worms: Query<(&WormMotion, &TheoryMotion)>,
    mut exit: MessageWriter<AppExit>,
) {
    for run in finished.read() {
        for (sim, theory) in &worms {
            println!(
                "mean speed {:.4} with the pacemaker at {TARGET} (the worm's theory without it: {:.4})",
                sim.average_speed, theory.average_speed
            );
        }
        println!("finished at t = {}", run.time);
        exit.write(AppExit::Success);
    }
}
