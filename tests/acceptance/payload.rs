//! Your own rapier bodies in Vermis's world: a payload dragged by the tail
//! on sliding friction F is the end force F1 = F of spec 02 Remark 2.30,
//! i.e. an extra backward load F on the tail point of the theory.

use rapier2d::prelude::*;
use vermis::physics::ground::GroundJoint;
use vermis::scene::builder::{SceneBuilder, WormBuilder};
use vermis::scene::{GaitSpec, Scene};
use vermis::session::Session;
use vermis::theory::ground::{Coulomb, GroundLaw};

/// The book's N = 7, a = 4 gait (Example 2.21) with 8 on every point, a
/// third below its no-skid load of 13.19: alone it skids.
const LOAD: f64 = 8.0;
const POINTS: usize = 7;
/// Payload mass against the worm's 1 per point: its inertia is negligible.
const PAYLOAD_MASS: f64 = 1e-2;

fn scene(tail_extra: f64) -> Scene {
    let mut loads = vec![LOAD; POINTS];
    loads[POINTS - 1] += tail_extra;
    SceneBuilder::new("payload", 3.0)
        .solver_iterations(64)
        .worm(
            WormBuilder::new("w", POINTS)
                .loads(loads)
                .gait(GaitSpec::constructed(4, 0.1, 1.0)),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// A box half a rest length behind the tail, on Coulomb friction F both
/// ways, joined rigidly to the tail.
fn attach_payload(session: &mut Session, friction: f64) -> GroundJoint {
    let tail = session.point_body(0, POINTS - 1).expect("the tail");
    let world = &mut session.world;
    let at = world.bodies[tail].translation() - Vector::new(0.5, 0.0);
    let payload = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(at)
            .locked_axes(LockedAxes::ROTATION_LOCKED | LockedAxes::TRANSLATION_LOCKED_Y)
            .additional_mass(PAYLOAD_MASS)
            .can_sleep(false),
    );
    let rod = FixedJointBuilder::new().local_anchor1(Vector::new(-0.5, 0.0));
    world.joints.insert(tail, payload, rod, true);
    let mut ground = GroundJoint::attach(world.ground_body, payload, &mut world.joints);
    let law = GroundLaw::Coulomb(Coulomb {
        static_backward: friction,
        static_forward: friction,
        backward: friction,
        forward: friction,
    });
    ground.prepare(law, &mut world.bodies, &mut world.joints);
    ground
}

struct Comparison {
    sim_speed: f64,
    theory_speed: f64,
    /// RMS of Σλ (sim − theory) over the steps the payload slid, relative to
    /// the theory's RMS Σλ.
    spike_sum_error: f64,
    /// Largest |payload friction + F| / F over those steps.
    friction_error: f64,
    sliding_steps: usize,
    /// Fractions of the steps after t = 1 in which no point rests.
    sim_skidding: f64,
    theory_skidding: f64,
}

/// The worm with its payload against the theory with the end force F.
fn compare(friction: f64) -> Comparison {
    let mut sim = Session::new(crate::support::valid(scene(0.0)));
    let mut ground = attach_payload(&mut sim, friction);
    let mut theory = Session::new(crate::support::valid(scene(friction)))
        .theories
        .remove(0);
    let dt = sim.world.dt();
    let (mut squared, mut reference, mut worst, mut sliding) = (0.0, 0.0, 0.0_f64, 0);
    let mut centres = Vec::new();
    let (mut sim_skids, mut theory_skids, mut steps) = (0.0, 0.0, 0.0);
    let rest_speed = sim.tracks[0].setup().rest_speed;
    while sim.is_running() {
        sim.control();
        sim.drive();
        ground.prepare(ground.law, &mut sim.world.bodies, &mut sim.world.joints);
        sim.step();
        ground.finish(&sim.world.bodies, &sim.world.joints, &sim.world.params);
        sim.measure();
        theory.advance(dt);
        let t = sim.world.time();
        centres.push((t, sim.latest[0].centre_of_mass(), theory.centre_of_mass()));
        if t > 1.0 {
            steps += 1.0;
            theory_skids += theory.skid_fraction();
            if sim.latest[0]
                .velocities
                .iter()
                .all(|v| v.abs() >= rest_speed)
            {
                sim_skids += 1.0;
            }
        }
        let slides = ground.slip == vermis::theory::ground::Slip::Forward;
        if t > 1.0 && slides {
            let spikes: f64 = sim.latest[0].spike_forces.iter().sum();
            squared += (spikes - theory.ground_sum()).powi(2);
            reference += theory.ground_sum().powi(2);
            let pull = ground.force(&sim.world.joints, &sim.world.params);
            worst = worst.max((pull + friction).abs() / friction);
            sliding += 1;
        }
    }
    let speed = |pick: fn(&(f64, f64, f64)) -> f64| {
        let from = centres.iter().find(|c| c.0 >= 1.0 - 1e-9).expect("t = 1");
        let to = centres.last().expect("t = 3");
        (pick(to) - pick(from)) / (to.0 - from.0)
    };
    Comparison {
        sim_speed: speed(|c| c.1),
        theory_speed: speed(|c| c.2),
        spike_sum_error: (squared / reference.max(f64::MIN_POSITIVE)).sqrt(),
        friction_error: worst,
        sliding_steps: sliding,
        sim_skidding: sim_skids / steps,
        theory_skidding: theory_skids / steps,
    }
}

/// Theory: with F = 60 the total load 116 is above the no-skid load 92.4
/// of this gait, so the worm holds on (kinematic regime, v̄ = 3 ε l0 / T =
/// 0.3); with F = 10 it skids 38 % of the time and gains 6 % on that. The
/// worm alone (F = 0) runs at 0.3366. Measured: F = 60: speed 7e-5, Σλ RMS
/// 1.3 %, the payload's friction exactly F while it slides; F = 10: speed
/// 2e-3, skidding 36.9 % against 37.8 %. Per-step Σλ is not compared while
/// skidding: a skid that starts one step apart moves the whole resultant,
/// which gives the worm without a payload 6 % under the same measure.
#[test]
fn a_payload_on_sliding_friction_is_the_end_force_of_remark_2_30() {
    let holding = compare(60.0);
    assert!((holding.sim_speed / holding.theory_speed - 1.0).abs() < 2e-4);
    assert!((holding.theory_speed - 0.3).abs() < 1e-6, "kinematic");
    assert!(
        holding.spike_sum_error < 0.02,
        "Σλ {:.3e}",
        holding.spike_sum_error
    );
    assert!(holding.friction_error < 1e-9 && holding.sliding_steps > 500);

    let skidding = compare(10.0);
    assert!((skidding.sim_speed / skidding.theory_speed - 1.0).abs() < 5e-3);
    assert!((skidding.sim_skidding - skidding.theory_skidding).abs() < 0.02);
    assert!(skidding.theory_skidding > 0.3 && skidding.friction_error < 1e-9);
    let alone = compare(1e-9);
    assert!(
        alone.sim_speed / skidding.theory_speed - 1.0 > 0.05,
        "the payload's force matters: {} alone",
        alone.sim_speed
    );
}
