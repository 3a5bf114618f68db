//! HILLY's controllers (spec 02 §2.4–§2.5) against the book's numbers, on
//! Vermis's terrain profiles.

use vermis::control::{CycleLog, Hilly, HillyWorm, Tools, forecast};
use vermis::terrain::Profile;

/// The book's data (n, m, l0, ε, ω, G, λ̂) with T = 2π/ω.
fn worm(points: usize, omega: f64, strength: f64) -> HillyWorm {
    HillyWorm {
        points,
        mass: 1.0,
        rest_length: 1.0,
        amplitude: 0.35,
        period: std::f64::consts::TAU / omega,
        strength,
    }
}

const QUARTER_PI: f64 = std::f64::consts::FRAC_PI_4;
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// Example 2.36's hill y = x + 0.95 sin x with G = 6 per point: Γ(s) = G sin β(s).
fn example_2_36(cycles: usize, s0: f64, tools: Tools) -> CycleLog {
    let profile = Profile::function("x + 0.95*sin(x)", -10.0, 60.0).unwrap();
    let load = |s: f64| 6.0 * profile.at(s).sin_beta();
    let mut hilly = Hilly::new(worm(7, QUARTER_PI, 8.0), tools, 6);
    forecast(&mut hilly, s0, cycles, &load)
}

const GEAR_SHIFT: Tools = Tools {
    gear_shift: true,
    brake: false,
    throttle: false,
    throttle_floor: 0.0,
};

#[test]
fn example_2_36_reproduces_the_books_gears() {
    // spec 02 §2.4 [B]: 6666 5555 666 4 55 66666 …, from s*0 = −0.15.
    let log = example_2_36(19, -0.15, GEAR_SHIFT);
    assert_eq!(log.gears(), "6666555566645566666");
    // [D] 40 cycles repeat the pattern.
    let long = example_2_36(40, -0.15, GEAR_SHIFT);
    assert_eq!(long.gears(), "6666555566645566666666655556664556666666");
    assert_eq!(long.stopped, None);
    // [D] The sequence is sensitive to the start: s*0 = 0 gives 6666 5555 66 5555.
    assert!(
        example_2_36(14, 0.0, GEAR_SHIFT)
            .gears()
            .starts_with("66665555665555")
    );
}

#[test]
fn the_feasible_windows_of_each_gear_follow_from_2_93() {
    // F and the Γ window of each a by (2.93), as a reference evaluation
    // tabulated them (the book prints no such table; its three decimals
    // allow 5e-4).
    type Windows = &'static [(usize, Option<(f64, f64)>)];
    let cases: [(HillyWorm, f64, Windows); 4] = [
        (
            worm(4, QUARTER_PI, 8.0),
            0.5498,
            &[
                (1, Some((0.412, 1.588))),
                (2, Some((0.275, 3.725))),
                (3, Some((0.137, 5.863))),
            ],
        ),
        (
            worm(7, QUARTER_PI, 8.0),
            1.6837,
            &[
                (2, None),
                (3, Some((0.962, 2.466))),
                (4, Some((0.722, 3.850))),
                (6, Some((0.241, 6.617))),
            ],
        ),
        (
            worm(4, HALF_PI, 12.0),
            2.1991,
            &[
                (1, None),
                (2, Some((1.100, 4.900))),
                (3, Some((0.550, 8.450))),
            ],
        ),
        (
            worm(10, HALF_PI, 12.0),
            13.7445,
            &[
                (6, None),
                (7, Some((4.123, 4.277))),
                (9, Some((1.374, 9.426))),
            ],
        ),
    ];
    for (worm, force, windows) in cases {
        let f = worm.dynamic_force(worm.amplitude);
        assert!((f - force).abs() < 5e-5, "N = {}: F = {f}", worm.points);
        for &(a, window) in windows {
            let got = worm.window(a, worm.amplitude);
            match (got, window) {
                (Some((lo, hi)), Some((l, h))) => assert!(
                    (lo - l).abs() < 5e-4 && (hi - h).abs() < 5e-4,
                    "N = {}, a = {a}: [{lo}, {hi}]",
                    worm.points
                ),
                (None, None) => {}
                _ => panic!(
                    "N = {}, a = {a}: window {got:?}, expected {window:?}",
                    worm.points
                ),
            }
        }
    }
}

#[test]
fn the_mean_speed_of_a_cycle_sequence_is_the_sum_of_its_strokes() {
    // ε l0 Σ (N − a)/(L T) at the nominal ε (throttling only lowers it).
    let speed_of = |gears: &str, points: usize, period: f64| {
        let log = CycleLog {
            cycles: gears
                .chars()
                .enumerate()
                .map(|(k, a)| vermis::control::Cycle {
                    t: period * k as f64,
                    s: 0.0,
                    resting: a.to_digit(10).unwrap() as usize,
                    amplitude: 0.35,
                    brake: 0.0,
                    throttle: None,
                })
                .collect(),
            stopped: None,
        };
        log.mean_speed(points, 1.0, period)
    };
    // Example 2.39's printed sequence: 0.35 · 56/(27 · 4) = 0.181481; the
    // book prints 0.182.
    let speed = speed_of("999999777997788879887777788", 10, 4.0);
    assert!((speed - 0.35 * 56.0 / 108.0).abs() < 1e-15, "{speed}");
    assert!((speed - 0.182).abs() < 6e-4, "{speed}");
    // Example 2.37's printed sequence gives at most 0.35 · 49/(30 · 4) =
    // 0.142917, below the book's 0.147: sequence and speed cannot both hold.
    let speed = speed_of("233223333323322322232223313211", 4, 4.0);
    assert!((speed - 0.35 * 49.0 / 120.0).abs() < 1e-15, "{speed}");
    assert!(speed < 0.147 - 4e-3, "{speed}");
    // And a forecast's chain moves its centre by exactly that.
    let run = example_2_36(19, -0.15, GEAR_SHIFT);
    let (first, last) = (run.cycles[0], run.cycles[18]);
    let travelled = last.s + 0.35 * (7 - last.resting) as f64 - first.s;
    assert!((run.mean_speed(7, 1.0, 8.0) - travelled / (19.0 * 8.0)).abs() < 1e-14);
}

#[test]
fn hilly_1_stops_at_the_hilltop_and_hilly_2_brakes_over_it() {
    // A hill that rises at 20° and falls at 20° after its crest at x = 10.
    let profile = Profile::polyline(&[
        (-5.0, 0.0),
        (0.0, 0.0),
        (10.0, 3.64),
        (20.0, 0.0),
        (40.0, 0.0),
    ])
    .unwrap();
    let load = |s: f64| 6.0 * profile.at(s).sin_beta();
    let n4 = worm(4, HALF_PI, 12.0);
    let mut hilly_1 = Hilly::new(n4, GEAR_SHIFT, 3);
    let stuck = forecast(&mut hilly_1, 1.0, 30, &load);
    let reason = stuck
        .stopped
        .expect("HILLY 1 must stop where the ground falls away");
    assert!(reason.contains("≤ 0 ahead"), "{reason}");
    let crest = profile.arc_length_at(10.0);
    let last = stuck.cycles.last().unwrap();
    assert!(
        last.s < crest && last.s > crest - 2.0,
        "stopped at s* = {} before the crest {crest}",
        last.s
    );
    let all = Tools {
        gear_shift: true,
        brake: true,
        throttle: true,
        throttle_floor: 0.0,
    };
    let mut hilly_2 = Hilly::new(n4, all, 3);
    let over = forecast(&mut hilly_2, 1.0, 30, &load);
    assert_eq!(over.stopped, None, "{}", over.gears());
    assert_eq!(
        &over.cycles[..stuck.cycles.len()],
        &stuck.cycles[..],
        "the two agree up to the stop"
    );
    let downhill: Vec<_> = over
        .cycles
        .iter()
        .filter(|c| load(c.s + 0.35) < 0.0)
        .collect();
    assert!(!downhill.is_empty() && downhill.iter().all(|c| c.brake > 0.0));
    // Braked, the load at the centre is ½ (N − 1) λ̂ / N = 4.5 where the slope is uniform.
    let mid = downhill[downhill.len() / 2];
    assert!(
        (load(mid.s + 1.0) + mid.brake - 4.5).abs() < 1e-9,
        "B = {}",
        mid.brake
    );
}
