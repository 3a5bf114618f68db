//! HILLY 2 in the simulation (spec 02 §2.5): the brake as forward sliding
//! friction on the sliding spikes, and the throttle, each run by the
//! simulation's and the theory's own controller on their own worm.

use std::path::Path;

use crate::physics::run;
use vermis::control::{CycleLog, Hilly, HillyWorm, Tools, forecast};
use vermis::report::WormReport;
use vermis::report::summary::ControlSummary;
use vermis::scene::{ControlSpec, Scene};
use vermis::session::Session;
use vermis::terrain::Profile;

/// Example 2.37's worm and ground: N = 4, ε = 0.35, ω = π/2, λ̂ = 12.
const BOOK_2_37: HillyWorm = HillyWorm {
    points: 4,
    mass: 1.0,
    rest_length: 1.0,
    amplitude: 0.35,
    period: 4.0,
    strength: 12.0,
};

fn load(file: &str) -> Scene {
    Scene::load(Path::new(file))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// `scene` with its first worm's HILLY tools set to `tools`.
fn with_tools(mut scene: Scene, tools: Tools) -> Scene {
    let control = scene.worms[0].control.as_mut();
    let Some(ControlSpec::Hilly {
        gear_shift,
        brake,
        throttle,
        throttle_floor,
    }) = control
    else {
        panic!("the scene's worm must be under Hilly");
    };
    (*gear_shift, *brake, *throttle) = (tools.gear_shift, tools.brake, tools.throttle);
    *throttle_floor = tools.throttle_floor;
    scene
}

/// The cycles the simulation's and the theory's controllers chose.
fn cycles(w: &WormReport) -> (&ControlSummary, &ControlSummary) {
    (
        w.sim.control.as_ref().expect("a controlled worm"),
        w.theory.control.as_ref().expect("a controlled worm"),
    )
}

/// The cycles HILLY 1 chooses on `scene` in the simulation.
fn hilly_1(scene: Scene) -> CycleLog {
    let mut session = Session::new(crate::support::valid(with_tools(scene, HILLY_1)));
    let _ = session.run_to_end();
    session.controls[0].cycles().unwrap().clone()
}

const HILLY_1: Tools = Tools {
    gear_shift: true,
    brake: false,
    throttle: false,
    throttle_floor: 0.0,
};

#[test]
fn hilly_2_brakes_down_a_slope_where_hilly_1_finds_no_gear() {
    // Measured: gears 2222222222 in both, B = 6.0529 in every cycle, speed
    // 0.175 with the theory's to 5e-14.
    let scene = load("scenes/hilly_2_descent.ron");
    let report = run(scene.clone());
    let w = &report.worms[0];
    let (sim, theory) = cycles(w);
    assert_eq!(sim.gears(), "2222222222");
    assert_eq!(sim.gears(), theory.gears());
    let brake = 4.5 - 6.0 * (-15f64).to_radians().sin();
    for (a, b) in sim.cycles.iter().zip(&theory.cycles) {
        assert!((a.brake - brake).abs() < 1e-12, "{a:?}: B = {brake}");
        assert!((a.brake - b.brake).abs() < 1e-12 && (a.s - b.s).abs() < 1e-9);
    }
    assert!(w.relative_error < 1e-10, "{w:?}");
    // ε l0 (N − a)/T: every spike held, none skidded.
    assert!((w.sim.mean_speed - 0.35 * 2.0 / 4.0).abs() < 1e-9, "{w:?}");
    assert_eq!(w.sim.overload_fraction, 0.0);

    let log = hilly_1(scene);
    let reason = log.stopped.as_deref().expect("HILLY 1 must stop");
    assert!(reason.contains("the ground falls away"), "{reason}");
    assert_eq!(log.cycles.len(), 1, "HILLY 1 stops at its first cycle");
}

#[test]
fn the_brakes_friction_on_the_sliding_spikes_adds_up_to_n_times_b_at_every_step() {
    // ((N − a)/N) F+ = B: the N − a sliding spikes' forward friction sums
    // to −N B. Measured to round-off at every step of every braked cycle.
    let mut session = Session::new(crate::support::valid(load("scenes/hilly_2_descent.ron")));
    let mut checked = 0;
    while session.is_running() {
        session.advance();
        let log = session.controls[0].cycles().unwrap();
        let cycle = *log.cycles.last().unwrap();
        let m = &session.latest[0];
        let sliding: Vec<usize> = (0..4).filter(|&i| m.velocities[i] > 1e-6).collect();
        if sliding.is_empty() {
            continue; // a cycle's end: every link at rest
        }
        assert_eq!(
            sliding.len(),
            4 - cycle.resting,
            "t = {}",
            session.world.time()
        );
        let friction: f64 = sliding.iter().map(|&i| m.spike_forces[i]).sum();
        let expected = -4.0 * cycle.brake;
        assert!(
            (friction - expected).abs() < 1e-9 * expected.abs(),
            "t = {}: Σ = {friction}, −N B = {expected}",
            session.world.time()
        );
        checked += 1;
    }
    assert!(checked > 30_000, "{checked} steps braked");
}

#[test]
fn the_throttle_lowers_the_stroke_in_a_run_exactly_where_the_forecast_says() {
    // Measured: the run's 40 cycles and the forecast's agree on a, on ε to
    // 1.7e-7 relative and on the centres to 2.2e-7 (the forecast's centre
    // approximation against the worm's own centre of mass).
    let scene = load("scenes/hilly_2_throttle.ron");
    let report = run(scene.clone());
    let sim = report.worms[0].sim.control.clone().unwrap();
    let profile = Profile::function("6*sin(x/15)", -20.0, 120.0).unwrap();
    let terrain = |s: f64| 6.0 * profile.at(s).sin_beta();
    let tools = Tools {
        throttle: true,
        ..HILLY_1
    };
    let mut hilly = Hilly::new(BOOK_2_37, tools, 3);
    let forecast = forecast(&mut hilly, sim.cycles[0].s, sim.cycles.len(), &terrain);
    assert_eq!(forecast.stopped, None);
    let throttled = sim.cycles.iter().filter(|c| c.amplitude < 0.35).count();
    assert!(throttled >= 10, "{throttled} cycles throttled");
    for (run, told) in sim.cycles.iter().zip(&forecast.cycles) {
        assert_eq!(run.resting, told.resting, "{run:?} vs {told:?}");
        assert_eq!(run.throttle.is_some(), told.throttle.is_some(), "{run:?}");
        let stroke = (run.amplitude - told.amplitude).abs() / told.amplitude;
        assert!(stroke < 1e-6, "{run:?} vs {told:?}");
        assert!((run.s - told.s).abs() < 1e-6, "{run:?} vs {told:?}");
    }

    let log = hilly_1(scene);
    let reason = log.stopped.as_deref().expect("HILLY 1 must stop");
    assert!(reason.contains("even a = 3"), "{reason}");
    let last = log.cycles.last().unwrap().s;
    assert!(
        (last - 20.85).abs() < 1e-3,
        "HILLY 1 stopped at s* = {last}"
    );
}

#[test]
fn the_brake_is_remark_2_38s_arithmetic() {
    // C15 / Remark 2.38 at Example 2.37's numbers: B = ½ (N − 1) λ̂ / N −
    // Γ_min = 4.5 − Γ_min; the book's Γ_min = −1.626 gives B = 6.126, and
    // at G sin β = −4.455 the braked load Γ̃ = Γ + B is 1.671.
    let brakes = Tools {
        brake: true,
        ..HILLY_1
    };
    let lowest_ahead = |s: f64| if s > 0.3 { -1.626 } else { 0.5 };
    let choice = Hilly::new(BOOK_2_37, brakes, 3)
        .choose(0.0, &lowest_ahead)
        .expect("braked, a gear holds");
    assert!((choice.brake - 6.126).abs() < 1e-12, "{choice:?}");
    assert!((-4.455 + choice.brake - 1.671).abs() < 1e-12);
    // The brake goes once the forecast's loads are positive again.
    let uphill = Hilly::new(BOOK_2_37, brakes, 3)
        .choose(0.0, &|_| 1.0)
        .expect("a gear holds uphill");
    assert_eq!(uphill.brake, 0.0);
}

#[test]
fn hilly_2_throttles_over_a_crest_and_brakes_down_where_hilly_1_stops() {
    // Measured: the same 100 cycles in both (a = 3, then 2 braked down the
    // far side), 45 throttled before the crest and 23 braked from just
    // before it; centres at the cycle starts to 1.1e-7, B to 5e-9, the
    // throttled ε to 5e-9 relative, speed 0.08896 to 3.2e-9. HILLY 1
    // stops at 69.7.
    let scene = load("scenes/hilly_2_over_a_crest.ron");
    let report = run(scene.clone());
    let w = &report.worms[0];
    let (sim, theory) = cycles(w);
    assert_eq!(sim.stopped, None);
    assert_eq!(sim.gears(), theory.gears());
    for (a, b) in sim.cycles.iter().zip(&theory.cycles) {
        assert!((a.s - b.s).abs() < 1e-6, "{a:?} vs {b:?}");
        assert!((a.brake - b.brake).abs() < 1e-6, "{a:?} vs {b:?}");
        match (a.throttle, b.throttle) {
            (Some(x), Some(y)) => assert!((x - y).abs() < 1e-6 * y, "{a:?} vs {b:?}"),
            (x, y) => assert_eq!(x.is_some(), y.is_some(), "{a:?} vs {b:?}"),
        }
    }
    assert!(w.relative_error < 1e-6, "{w:?}");
    let profile = Profile::function("20*sin(x/50)", -20.0, 200.0).unwrap();
    let crest = profile.arc_length_at(50.0 * std::f64::consts::FRAC_PI_2);
    let throttled = sim.cycles.iter().filter(|c| c.throttle.is_some());
    assert!(throttled.clone().count() >= 10 && throttled.clone().all(|c| c.s < crest));
    let braked: Vec<_> = sim.cycles.iter().filter(|c| c.brake > 0.0).collect();
    assert!(braked.len() >= 10, "{} braked cycles", braked.len());
    assert!(
        braked.last().unwrap().s > crest + 5.0,
        "braked down the far side"
    );
    assert_eq!(w.sim.overload_fraction, 0.0);

    let log = hilly_1(scene);
    assert!(log.stopped.is_some(), "HILLY 1 must stop before the crest");
    assert!((log.cycles.last().unwrap().s - 69.7).abs() < 1e-3);
}
