//! A constant brake, `control: Brake(friction: F)` and
//! `Session::set_brake`: every spike's forward sliding friction F+ grows by
//! F for the whole run, in the simulation (the chain solve, or the ground
//! joints of a dynamic drive) and in its theory alike, each with its own
//! law.

use std::path::Path;

use vermis::physics::BrakeError;
use vermis::report::WormReport;
use vermis::scene::Scene;
use vermis::session::Session;

use crate::support::{Edit, assert_rel};

const FINITE: &str = "scenes/finite_spikes_n3_a1.ron";
const COULY: &str = "scenes/inchworm_couly.ron";

fn text(file: &str) -> String {
    std::fs::read_to_string(file).expect("scene file")
}

/// The scene `text` with `edits` applied, run at `dt` (None: the scene's
/// own), its one worm's report.
fn run(text: &str, dt: Option<f64>) -> WormReport {
    let mut scene = Scene::parse(text, Path::new("brake.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    if let Some(dt) = dt {
        scene.physics.dt = dt;
    }
    let mut session = Session::new(scene.validated().expect("valid"));
    session.run_to_end().expect("no blow-up");
    session.report(1.0).worms.remove(0)
}

/// finite_spikes_n3_a1.ron under `Brake(friction: friction)`.
fn braked_finite(friction: f64) -> String {
    text(FINITE).edit(
        "load: 8.8827,",
        &format!("load: 8.8827, control: Brake(friction: {friction}),"),
    )
}

#[test]
fn a_brake_the_spikes_can_carry_adds_twice_f_to_the_resting_spike_and_keeps_the_gait() {
    // N = 3, a = 1: two spikes slide forward against F+ = 0.5 each, the
    // resting one carries both on top of the load's σ (49.27 + 1 < 50.3).
    let free = run(&text(FINITE), None);
    let braked = run(&braked_finite(0.5), None);
    assert_rel(
        braked.sim.max_spike_force,
        free.sim.max_spike_force + 1.0,
        1e-9,
        "peak spike force",
    );
    assert_eq!(braked.sim.overload_fraction, 0.0);
    assert_eq!(braked.theory.model, "finite-spikes-braked-kinematic-drive");
    // Measured 6.6e-9 (the kinematic regime: the chain solve is exact).
    assert!(
        braked.relative_error <= 3e-8,
        "sim {} vs theory {}",
        braked.sim.mean_speed,
        braked.theory.mean_speed
    );
    assert_rel(braked.theory.mean_speed, 0.4, 1e-6, "the gait's speed");
}

#[test]
fn breaking_braked_spikes_follow_their_theory_to_first_order_in_dt() {
    // F+ = 1.5 and 2.5 overload the resting spike (49.27 + 2 F+ > 50.3): it
    // gives way and slides back freely until it catches again, and the
    // brake makes the worm walk backwards. Each break lands on a step
    // boundary in the simulation and on a sub-step's in the theory, so
    // both are first order in their step: measured at dt = 1e-3 and
    // 2.5e-4, 2.09e-2 → 4.04e-3 (F+ = 1.5) and 1.14e-2 → 2.76e-3 (2.5).
    for (friction, coarse_bound, fine_bound) in [(1.5, 2.5e-2, 5e-3), (2.5, 1.4e-2, 3.5e-3)] {
        let scene = braked_finite(friction);
        let coarse = run(&scene, Some(1e-3));
        let fine = run(&scene, Some(2.5e-4));
        assert!(
            coarse.theory.mean_speed < -0.14 && fine.sim.overload_fraction > 0.8,
            "F+ = {friction}: theory {}, overload {}",
            coarse.theory.mean_speed,
            fine.sim.overload_fraction
        );
        let (c, f) = (coarse.relative_error, fine.relative_error);
        assert!(
            c <= coarse_bound && f <= fine_bound && c / f >= 3.5,
            "F+ = {friction}: relative error {c:.2e} at dt = 1e-3, {f:.2e} at 2.5e-4"
        );
    }
}

#[test]
fn braked_ideal_spikes_are_a_ratchet_with_forward_friction() {
    // The central equation knows no brake: the theory becomes the ground
    // theory of Coulomb(∞, F, 0, F), and the resting spike carries 2 F+ more.
    let spikes = text(FINITE).edit("FiniteSpikes(strength: 50.3)", "Spikes");
    let free = run(&spikes, None);
    let braked = run(
        &spikes.edit(
            "load: 8.8827,",
            "load: 8.8827, control: Brake(friction: 1.5),",
        ),
        None,
    );
    assert_eq!(braked.theory.model, "spiky-braked-kinematic-drive");
    assert_rel(
        braked.sim.max_spike_force,
        free.sim.max_spike_force + 3.0,
        1e-9,
        "peak spike force",
    );
    assert!(braked.relative_error <= 3e-8, "{}", braked.relative_error);
}

#[test]
fn a_braked_coulomb_worm_slows_down_as_its_theory_says() {
    // COULY's inch-worm, kinematic: F+ grows from 1.234 to 1.734, the
    // forward slides cost more and the worm is 29 % slower. Sliding is first
    // order in dt (unbraked 2.4e-3 at dt = 1e-3): measured 4.97e-3 at
    // 1e-3 and 1.20e-3 at 2.5e-4.
    let kinematic = text(COULY).edit(
        "drive: ViscoElastic(stiffness: 9.869604401089358, damping: 6.283185307179586, input: Mimic),",
        "",
    );
    let free = run(&kinematic, Some(2.5e-4));
    let braked_text = kinematic.edit("load: 0.0,", "load: 0.0, control: Brake(friction: 0.5),");
    let coarse = run(&braked_text, None);
    let braked = run(&braked_text, Some(2.5e-4));
    let slowed = braked.theory.mean_speed / free.theory.mean_speed;
    assert!((0.69..0.73).contains(&slowed), "theory slowed to {slowed}");
    assert!(
        coarse.relative_error <= 6e-3 && braked.relative_error <= 1.5e-3,
        "relative error {:.2e} at dt = 1e-3, {:.2e} at 2.5e-4",
        coarse.relative_error,
        braked.relative_error
    );
    // The visco-elastic worm's ground joints and its reference integrator
    // take the same brake: measured 2.08e-3 at dt = 1e-3.
    let dynamic = run(
        &text(COULY).edit(
            "drive: ViscoElastic",
            "control: Brake(friction: 0.5), drive: ViscoElastic",
        ),
        None,
    );
    let free_dynamic = run(&text(COULY), None);
    assert!(
        dynamic.relative_error <= 3e-3
            && dynamic.theory.mean_speed < 0.85 * free_dynamic.theory.mean_speed,
        "visco-elastic: {:.2e}, theory {} vs unbraked {}",
        dynamic.relative_error,
        dynamic.theory.mean_speed,
        free_dynamic.theory.mean_speed
    );
}

#[test]
fn set_brake_is_the_scenes_brake_and_refuses_what_cannot_brake() {
    let run_set = |scene: &str, friction: f64| {
        let valid = Scene::parse(scene, Path::new("brake.ron")).expect("valid");
        let mut session = Session::new(valid);
        session.set_brake(0, friction).expect("brakes");
        session.run_to_end().expect("no blow-up");
        session.report(1.0).worms.remove(0)
    };
    // Finite spikes (the ground theory), and ideal spikes, whose central
    // equation hands over to the ground theory: the same run as the scene's.
    let spikes = text(FINITE).edit("FiniteSpikes(strength: 50.3)", "Spikes");
    for scene in [text(FINITE), spikes] {
        let by_scene = run(
            &scene.edit(
                "load: 8.8827,",
                "load: 8.8827, control: Brake(friction: 1.5),",
            ),
            None,
        );
        let by_call = run_set(&scene, 1.5);
        assert_eq!(by_call.sim.mean_speed, by_scene.sim.mean_speed);
        assert_eq!(by_call.theory.mean_speed, by_scene.theory.mean_speed);
    }
    let mut session = Session::new(Scene::load(Path::new(FINITE)).expect("valid"));
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(session.set_brake(0, bad), Err(BrakeError::Friction(_))),
            "F+ = {bad} accepted"
        );
    }
    let stoky = Scene::load(Path::new("scenes/stoky_n1.ron")).expect("valid");
    let error = Session::new(stoky)
        .set_brake(0, 1.0)
        .expect_err("viscous ground");
    assert!(matches!(error, BrakeError::NoDryFriction(_)), "{error}");
}

#[test]
fn a_brake_with_a_bad_friction_or_on_ground_without_dry_friction_is_refused_where_written() {
    let refused = |scene: &str| crate::support::refusal(scene, Path::new("brake.ron"));
    for (friction, reason) in [("-0.5", "must not be negative"), ("inf", "finite")] {
        let (line, column, field, why) =
            refused(&braked_finite(0.0).edit("friction: 0)", &format!("friction: {friction})")));
        assert_eq!(field, "worms[0].control.friction", "{why}");
        assert!(why.contains(reason), "{why}");
        let at = braked_finite(0.0);
        let expected_line = at.lines().position(|l| l.contains("Brake(")).unwrap() + 1;
        assert_eq!(line, expected_line, "{why}");
        assert!(column > 1, "{why}");
    }
    let viscous = braked_finite(1.0).edit(
        "FiniteSpikes(strength: 50.3)",
        "Viscous(backward: 2.0, forward: 0.2)",
    );
    let (_, _, field, why) = refused(&viscous);
    assert_eq!(field, "worms[0].control");
    assert!(why.contains("the brake would act nowhere"), "{why}");
}
