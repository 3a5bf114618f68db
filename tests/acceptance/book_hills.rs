//! The book's HILLY examples: 2.36 on the book's own hill, 2.35, 2.37 and
//! 2.39 on reconstructed hills (the book gives no vertices or
//! coefficients): the simulation's and the theory's own controllers choose
//! the same cycles, and each example does what the book's does.

use std::path::Path;

use crate::physics::run;
use vermis::report::WormReport;
use vermis::scene::Scene;

/// The one worm of a shipped scene's run, its two controllers' cycles
/// checked equal: gears, centres and brakes (to 1e-4; measured at most
/// 5e-5, from the polyline's vertices) and which cycles are throttled.
fn agreeing(file: &str) -> WormReport {
    let scene = Scene::load(Path::new(file)).unwrap_or_else(|e| panic!("{e}"));
    let w = run(scene).worms.remove(0);
    let (sim, theory) = (
        w.sim.control.clone().unwrap(),
        w.theory.control.clone().unwrap(),
    );
    assert_eq!(sim.gears(), theory.gears(), "{file}");
    assert_eq!(sim.stopped.is_some(), theory.stopped.is_some(), "{file}");
    for (a, b) in sim.cycles.iter().zip(&theory.cycles) {
        assert!((a.s - b.s).abs() < 1e-4, "{file}: {a:?} vs {b:?}");
        assert!((a.brake - b.brake).abs() < 1e-4, "{file}: {a:?} vs {b:?}");
        assert_eq!(a.throttle.is_some(), b.throttle.is_some(), "{file}: {a:?}");
    }
    assert_eq!(w.sim.overload_fraction, 0.0, "{file}: no spike gives way");
    w
}

#[test]
fn example_2_36_on_the_books_own_hill_shifts_the_books_gears() {
    // y = x + 0.95 sin x, s*_0 = −0.15: the book's 19 gears in the
    // simulation and the theory alike (centres to 1e-4), speed to 3.4e-6.
    let w = agreeing("scenes/example_2_36.ron");
    assert!(w.relative_error < 1e-5, "{w:?}");
    assert_eq!(w.sim.control.unwrap().gears(), "6666555566645566666");
}

#[test]
fn example_2_35_climbs_a_piecewise_linear_hill_and_stops_at_its_top() {
    // Measured: 27 cycles 2…2 11111 2 33 in both (centres to 5e-5), speed
    // to 2.7e-6, stopped at s* = 19.11, just before the crest (s ≈ 19.98).
    let w = agreeing("scenes/example_2_35.ron");
    assert!(w.relative_error < 1e-5, "{w:?}");
    let log = w.sim.control.unwrap();
    let reason = log.stopped.as_deref().expect("it stops at the top");
    assert!(reason.contains("even a = 3"), "{reason}");
    assert!(log.gears().contains('1') && log.gears().ends_with('3'));
    let last = log.cycles.last().unwrap().s;
    assert!((18.0..19.98).contains(&last), "stopped at s* = {last}");
}

#[test]
fn example_2_37_shifts_throttles_and_brakes_over_its_waves() {
    // Measured: the same 120 cycles (a = 1, 2, 3; centres to 4.5e-5, B to
    // 2.5e-5), 52 braked and 35 throttled, speed 0.1258 to 6.9e-7.
    let w = agreeing("scenes/example_2_37.ron");
    assert!(w.relative_error < 1e-5, "{w:?}");
    let log = w.sim.control.unwrap();
    assert_eq!(log.stopped, None);
    let braked = log.cycles.iter().filter(|c| c.brake > 0.0).count();
    let throttled = log.cycles.iter().filter(|c| c.throttle.is_some()).count();
    assert!(
        braked >= 20 && throttled >= 20,
        "{braked} braked, {throttled} throttled"
    );
    for gear in ['1', '2', '3'] {
        assert!(log.gears().contains(gear), "{}", log.gears());
    }
}

#[test]
fn example_2_39_runs_ten_points_on_the_same_hill() {
    // Measured: the same 60 cycles, a from 5 to 9 (5 and 6 throttled;
    // centres to 8.4e-6), speed to 4.3e-8.
    let w = agreeing("scenes/example_2_39.ron");
    assert!(w.relative_error < 1e-5, "{w:?}");
    let log = w.sim.control.unwrap();
    assert_eq!(log.stopped, None);
    for cycle in log.cycles.iter().filter(|c| c.resting <= 6) {
        assert!(
            cycle.throttle.is_some(),
            "a ≤ 6 holds only throttled: {cycle:?}"
        );
    }
}
