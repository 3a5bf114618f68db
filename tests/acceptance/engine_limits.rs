//! What the engine cannot resolve is reported, never clamped: rapier's
//! speed cap is off, and a body faster than the world's bound (one length
//! unit per step), a force too large to represent, a link too steep for
//! the chain solve stop the run as a blow-up with the reason, the body and
//! the time.

use rapier2d::prelude::*;
use vermis::physics::PhysicsError;
use vermis::scene::Scene;
use vermis::session::{Session, Status};

use crate::physics::scene;
use crate::support::{Edit, vermis};

/// The shipped N = 7 worm (Example 2.21: m = 1, l0 = 1, dt = 1e-3, load
/// Γ = 19.792 on every point).
fn book_worm() -> String {
    std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("scene file")
}

const LOAD: f64 = 19.792;

/// Runs the N = 7 worm with a forward force `push` on every point, along
/// the ground, until it stops; the centre's speed at every step.
fn pushed(push: f64) -> (Vec<(f64, f64)>, Status) {
    let mut session = Session::new(crate::support::valid(scene(&book_worm())));
    let mut speeds = Vec::new();
    while session.is_running() {
        session.control();
        session.drive();
        for i in 0..7 {
            session
                .world
                .add_point_force_along_ground(0, i, (push, 0.0))
                .expect("a point of the worm");
        }
        session.step();
        session.measure();
        let m = &session.latest[0];
        let centre = m.velocities.iter().sum::<f64>() / 7.0;
        speeds.push((session.world.time(), centre));
    }
    (speeds, session.status)
}

/// The blow-up's time and reason, or a panic naming what the run did.
fn blow_up(status: &Status) -> (f64, &str) {
    match status {
        Status::Failed(PhysicsError::BlowUp { t, what, .. }) => (*t, what.as_str()),
        other => panic!("expected a blow-up, got {other:?}"),
    }
}

#[test]
fn a_pushed_worm_accelerates_as_newton_says_until_the_speed_bound_stops_it() {
    // rapier clamped every speed to 400 l0/s; now v = (F − Γ) t / m up to
    // the bound l0/dt = 1000, reached at t = 1000 / (1e4 − Γ) = 0.1002.
    let push = 1e4;
    let (speeds, status) = pushed(push);
    let newton = |t: f64| (push - LOAD) * t;
    for &(t, v) in speeds.iter().filter(|(t, _)| *t <= 0.099) {
        assert!(
            (v - newton(t)).abs() <= 1e-6 * newton(t),
            "t = {t}: v = {v} against {}",
            newton(t)
        );
    }
    let (t, what) = blow_up(&status);
    assert!((t - 0.1002).abs() <= 1.5e-3, "stopped at t = {t}");
    assert!(what.contains("faster than the bound 1.0000e3"), "{what}");
    // Past rapier's old cap.
    assert!(speeds.iter().any(|(_, v)| *v > 900.0));
}

#[test]
fn a_push_of_a_billion_newtons_stops_the_run_in_its_first_step() {
    // 1e9 N on a point of mass 1 gives 1e6 l0/s after one step.
    let (_, status) = pushed(1e9);
    let (t, what) = blow_up(&status);
    assert_eq!(t, 1e-3);
    assert!(what.contains("moves at 1.0000e6"), "{what}");
}

#[test]
fn a_force_of_1e300_is_reported_not_dropped() {
    // rapier's clamp turned the 1e297 l0/s of its first step into 0, and
    // the worm stood still for the whole run.
    let (speeds, status) = pushed(1e300);
    let (t, what) = blow_up(&status);
    assert_eq!((t, speeds.len()), (1e-3, 1), "{what}");
    assert!(what.starts_with("point "), "{what}");
}

#[test]
fn a_forward_load_of_a_million_is_a_blow_up_not_a_capped_speed() {
    // Theory 1999999.999998; rapier capped the simulation at 400 and the
    // run exited 0.
    let dir = crate::support::tempdir().expect("temporary directory");
    let file = dir.path().join("pushed.ron");
    std::fs::write(&file, book_worm().edit("load: 19.792", "load: -1e6")).expect("scene");
    let out = vermis(&[
        "run",
        file.to_str().expect("path"),
        "--out",
        dir.path().to_str().expect("path"),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("worm `spiky`: point"), "{stderr}");
    assert!(
        stderr.contains("faster than the bound 1.0000e3"),
        "{stderr}"
    );
}

#[test]
fn a_users_body_is_not_capped_and_stops_the_run_past_the_bound() {
    // A 1 cm worm: rapier capped every body at 400 · 0.01 = 4 m/s; the
    // bound is l0/dt = 10 m/s. A body of yours pushed at 10 m/s² passes
    // 4 m/s at t = 0.4 and stops the run at t = 1.
    let text = book_worm()
        .edit("rest_length: 1.0", "rest_length: 0.01")
        .edit("load: 19.792", "load: 0.2");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    let world = &mut session.world;
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 5.0))
            .gravity_scale(0.0)
            .additional_mass(1.0)
            .can_sleep(false),
    );
    world.bodies[body].add_force(Vector::new(10.0, 0.0), true);
    let mut at_0_8 = None;
    while session.is_running() {
        session.advance();
        if (session.world.time() - 0.8).abs() < 1e-9 {
            at_0_8 = Some(session.world.bodies[body].linvel().x);
        }
    }
    let v = at_0_8.expect("ran to t = 0.8");
    assert!((v - 8.0).abs() <= 1e-9, "v(0.8) = {v}");
    match &session.status {
        Status::Failed(PhysicsError::BodyBlowUp { t, body: b, what }) => {
            assert_eq!(*b, body);
            assert!((t - 1.0).abs() <= 1.5e-3, "t = {t}");
            assert!(what.contains("faster than the bound 1.0000e1"), "{what}");
        }
        other => panic!("expected the body's blow-up, got {other:?}"),
    }
}

#[test]
fn a_force_along_the_ground_before_the_first_step_follows_the_ground() {
    // On a 30° polyline incline the ground's tangent is (cos 30°, sin 30°)
    // from the start; before the first drive the force went along x.
    let text = std::fs::read_to_string("scenes/incline_polyline_n7_a4.ron").expect("scene file");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    let world = &mut session.world;
    world
        .add_point_force_along_ground(0, 0, (2.0, 0.0))
        .expect("the head");
    let force = world.bodies[world.point_body(0, 0).expect("the head")].user_force();
    let beta = 30f64.to_radians();
    assert!(
        (force - 2.0 * Vector::new(beta.cos(), beta.sin())).length() <= 1e-12,
        "force {force:?}"
    );
}

#[test]
fn the_relative_error_of_a_worm_the_theory_holds_still_is_a_number() {
    // μ_1 = 0 inside |μ_1| ≤ Γ: the theory's speed is 0, and the error was
    // 0/0 = NaN (null in report.json).
    let text = "(name: \"hold\", duration: 2.0, worms: [(name: \"hold\", points: 2, mass: 1.0,
        rest_length: 1.0, load: 1.0,
        drive: ViscoElastic(stiffness: 9.87, damping: 6.28,
          input: Links([Sine(mean: 0.0, amplitude: 0.0, period: 1.0)])))])";
    // Now the error is taken against 1e-6 l0/T: the simulation's drift of
    // 2.5e-7 l0/T gives 0.245.
    let report = crate::physics::run(scene(text));
    let w = &report.worms[0];
    assert_eq!(w.theory.mean_speed, 0.0);
    assert!(w.sim.mean_speed.abs() <= 1e-6, "{}", w.sim.mean_speed);
    let error = w.relative_error;
    assert!(error.is_finite() && error <= 0.75, "{error}");
    let json = serde_json::to_value(&report).expect("report.json");
    assert!(json["worms"][0]["relative_error"].is_f64(), "{json}");
}

/// A scene's first validation error, as `field: reason`.
fn refusal(text: &str) -> String {
    match Scene::parse(text, std::path::Path::new("inline.ron")) {
        Err(vermis::scene::SceneError::Invalid { field, reason, .. }) => {
            format!("{field}: {reason}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn a_formula_too_long_to_sample_densely_is_refused() {
    // 200 intervals per unit in at most 2^18: 1310.72 long at most; a
    // longer range was sampled more coarsely without a word.
    let text = book_worm().edit(
        "shape: Flat",
        "shape: Function(expr: \"0.1*sin(x)\", from: -10.0, to: 1300.0)",
    );
    if let Err(e) = Scene::parse(&text, std::path::Path::new("inline.ron")) {
        panic!("{e}");
    }
    let text = book_worm().edit(
        "shape: Flat",
        "shape: Function(expr: \"0.1*sin(x)\", from: -10.0, to: 1301.0)",
    );
    let why = refusal(&text);
    assert!(
        why.starts_with("terrain.shape.to: [from, to] = [-10, 1301] is 1311.000000 long"),
        "{why}"
    );
    assert!(why.contains("at most 1310.72 long"), "{why}");
}

#[test]
fn a_link_too_steep_for_the_chain_solve_is_found_before_it_is_divided_by() {
    // The solve divides each link's force along the ground by the link's
    // cosine to it; near 90° that cosine is 0 and the tension infinite.
    use vermis::physics::chain::{ChainPoint, ChainSolver, MIN_LINK_COSINE};
    use vermis::theory::ground::{GroundLaw, Slip};
    let chain = |cosines: [f64; 3]| {
        let mut solver = ChainSolver::default();
        solver.points = cosines
            .iter()
            .map(|&link_behind| ChainPoint {
                mass: 1.0,
                velocity: 0.0,
                force: -1.0,
                offset: 0.0,
                link_ahead: 1.0,
                link_behind,
                drag: 0.0,
                law: GroundLaw::Ratchet.step_law(Slip::Resting),
            })
            .collect();
        solver
    };
    assert_eq!(
        chain([1.0, MIN_LINK_COSINE, 0.0]).skewed_link(),
        None,
        "the tail has no link behind it"
    );
    assert_eq!(chain([1.0, 0.049, 1.0]).skewed_link(), Some((1, 0.049)));
    let skewed = chain([f64::NAN, 1.0, 1.0])
        .skewed_link()
        .expect("NaN is skewed");
    assert_eq!(skewed.0, 0);
}

#[test]
fn the_force_plots_axis_reaches_the_largest_force_of_any_step() {
    // A 1000-point worm skids in impacts between the samples: Σλ peaks at
    // 5.0e7 in single steps, and its samples stay at N Γ = 19 792; the
    // axis was 0 to 20 000.
    let text = book_worm()
        .edit("points: 7", "points: 1000")
        .edit("period: 1.0", "period: 2.0")
        .edit("duration: 20.0", "duration: 4.1");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    let peak = session.report(1.0).worms[0].sim.max_spike_force_sum;
    let recorder = &session.recorder;
    let sampled = (recorder
        .worm(0)
        .map(|(_, s)| s.spike_forces().iter().sum::<f64>()))
    .fold(0.0, f64::max);
    assert!(sampled < 1e-3 * peak, "sampled {sampled}, peak {peak}");
    let axis = vermis::report::plot::force_axis(recorder, 0, peak);
    assert!(
        axis.contains(&peak) && axis.contains(&0.0),
        "{axis:?} against {peak}"
    );
}
