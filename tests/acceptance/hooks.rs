//! A user's rapier hooks beside Vermis's ground hooks: in a plain world
//! (`PhysicsWorld::set_hooks`) and in every simulation of the plugin
//! (`VermisPlugin::with_hooks`).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use bevy::prelude::*;
use rapier2d::prelude::*;
use vermis::plugin::{Simulation, VermisPlugin};
use vermis::scene::Scene;
use vermis::session::Session;

/// The tag of the user's ball's collider.
const BALL: u128 = 7;

/// Lets nothing touch the user's ball, and counts the spike contacts it
/// is handed after Vermis's hooks made them ratchets (no friction, no
/// restitution).
#[derive(Default)]
struct PassThrough {
    ratchets_seen: AtomicUsize,
}

impl PhysicsHooks for PassThrough {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let tag = |h: ColliderHandle| context.colliders.get(h).map(|c| c.user_data);
        let ball = [context.collider1, context.collider2]
            .map(tag)
            .contains(&Some(BALL));
        (!ball).then_some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        if let Some(manifold) = context.rigid_mut()
            && *manifold.friction == 0.0
            && *manifold.restitution == 0.0
        {
            self.ratchets_seen.fetch_add(1, Ordering::Relaxed);
        }
    }
}

/// The shipped N = 3 worm for two of its periods, at dt = 1e-3.
fn scene() -> Scene {
    let mut scene = Scene::load(std::path::Path::new("scenes/gait_n3_a1.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    scene.duration = 2.0;
    scene
}

/// A ball dropped onto the ground from a height of 1 at x = −5, its
/// collider tagged [`BALL`] and asking for the contact filter.
fn drop_ball(session: &mut Session) -> RigidBodyHandle {
    let world = &mut session.world;
    let ball = world
        .bodies
        .insert(RigidBodyBuilder::dynamic().translation(Vector::new(-5.0, 1.0)));
    let collider = ColliderBuilder::ball(0.1)
        .user_data(BALL)
        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
        .collision_groups(InteractionGroups::all());
    world
        .colliders
        .insert_with_parent(collider, ball, &mut world.bodies);
    ball
}

#[test]
fn a_users_hooks_run_after_the_ground_hooks_in_a_plain_world() {
    let valid = crate::support::valid(scene());
    let mut plain = Session::new(valid.clone());
    let mut hooked = Session::new(valid);
    let hooks = Arc::new(PassThrough::default());
    hooked.world.set_hooks(hooks.clone());
    let (resting, falling) = (drop_ball(&mut plain), drop_ball(&mut hooked));
    plain.run_to_end().expect("no blow-up");
    hooked.run_to_end().expect("no blow-up");
    // Without the hook the ball lands on the ground; with it, it falls
    // through, 19.6 in two seconds.
    let height = |s: &Session, ball: RigidBodyHandle| s.world.bodies[ball].translation().y;
    assert!(height(&plain, resting) > 0.0, "{}", height(&plain, resting));
    assert!(
        height(&hooked, falling) < -3.0,
        "{}",
        height(&hooked, falling)
    );
    // The worm's spikes reach the user's hook as ratchets, and the worm's
    // motion is the same bit for bit.
    assert!(hooks.ratchets_seen.load(Ordering::Relaxed) > 0);
    let (a, b) = (plain.report(1.0), hooked.report(1.0));
    assert_eq!(a.worms[0].sim.mean_speed, b.worms[0].sim.mean_speed);
}

#[test]
fn the_plugin_installs_a_users_hooks_in_every_simulation() {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        VermisPlugin::default().with_hooks(PassThrough::default()),
    ));
    let valid = crate::support::valid(scene());
    let mut plain = Session::new(valid.clone());
    plain.run_to_end().expect("no blow-up");
    let [first, second] =
        [(); 2].map(|_| app.world_mut().spawn(Simulation::new(valid.clone())).id());
    let balls = [first, second].map(|entity| {
        let mut sim = app
            .world_mut()
            .get_mut::<Simulation>(entity)
            .expect("spawned");
        drop_ball(sim.session_mut())
    });
    // One step per run of the plugin's schedule: two seconds of dt = 1e-3.
    for _ in 0..2000 {
        app.world_mut().run_schedule(FixedUpdate);
    }
    for (entity, ball) in [first, second].into_iter().zip(balls) {
        let sim = app.world().get::<Simulation>(entity).expect("spawned");
        let session = sim.session();
        let y = session.world.bodies[ball].translation().y;
        assert!(y < -3.0, "the ball fell to {y}");
        let report = session.report(1.0);
        assert_eq!(
            report.worms[0].sim.mean_speed,
            plain.report(1.0).worms[0].sim.mean_speed
        );
    }
}
