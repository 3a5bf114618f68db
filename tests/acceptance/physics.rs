//! The rapier worm against the theory.
//!
//! Tolerances are the product's targets (the physics mapping
//! of docs/src/model.md); the measured values sit 10–1000× inside them (see the
//! closing note / README table), so a regression in the contact law, the
//! motor model or the solver set-up fails these tests long before users see it.

use crate::support::Edit;
use std::path::Path;

use crate::support::{assert_abs, assert_rel};
use vermis::report::Report;
use vermis::scene::Scene;
use vermis::session::Session;
use vermis::theory::thresholds::scan_period;

/// Parses a scene written inline.
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("inline.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// Runs a scene to the end outside Bevy and reports it.
pub fn run(scene: impl crate::support::IntoValid) -> Report {
    let mut session = Session::new(crate::support::valid(scene));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    session.report(1.0)
}

/// A constructed-gait worm with the data of the spec's cases (m = 1, l0 = 1, T = 1).
#[allow(clippy::too_many_arguments)]
pub fn constructed_scene(
    points: usize,
    resting: usize,
    wave: &str,
    amplitude: f64,
    smoothness: &str,
    load: f64,
    drag: f64,
    dt: f64,
    duration: f64,
) -> Scene {
    scene(&format!(
        "(name: \"N{points} a{resting}\", duration: {duration}, physics: (dt: {dt}),
          worms: [(name: \"w\", points: {points}, mass: 1.0, rest_length: 1.0, drag: {drag}, load: {load},
                   gait: Constructed(resting: {resting}, wave: {wave}, amplitude: {amplitude}, period: 1.0, smoothness: {smoothness}))])"
    ))
}

/// Load 1.5 × the no-skid threshold of a scene's first worm (from the theory's scan).
fn kinematic_load(
    points: usize,
    resting: usize,
    wave: &str,
    amplitude: f64,
    smoothness: &str,
) -> f64 {
    let probe = constructed_scene(
        points, resting, wave, amplitude, smoothness, 0.0, 0.0, 1e-3, 5.0,
    );
    let spec = &probe.worms[0];
    1.5 * scan_period(&spec.gait(), &spec.model(&probe.physics, &probe.terrain)).no_skid_load
}

/// Worst-case statistics of a kinematic-regime run (README "Accuracy").
#[derive(Clone, Copy, Debug)]
struct Kinematic {
    speed: f64,
    backslip: f64,
    tracking: f64,
    /// The resting-set agreement's shortfall, 1 − agreement.
    rest_miss: f64,
    force: f64,
}

impl Kinematic {
    const ZERO: Self = Self {
        speed: 0.0,
        backslip: 0.0,
        tracking: 0.0,
        rest_miss: 0.0,
        force: 0.0,
    };

    fn of(w: &vermis::report::WormReport) -> Self {
        Self {
            speed: w.relative_error,
            backslip: w.sim.max_backslip,
            tracking: w.sim.link_tracking_error,
            rest_miss: 1.0 - w.sim.resting_set_agreement,
            force: w.sim.spike_force_rms_error.expect("kinematic regime"),
        }
    }

    fn worst(self, o: Self) -> Self {
        Self {
            speed: self.speed.max(o.speed),
            backslip: self.backslip.max(o.backslip),
            tracking: self.tracking.max(o.tracking),
            rest_miss: self.rest_miss.max(o.rest_miss),
            force: self.force.max(o.force),
        }
    }

    /// Fails on the first statistic above its limit.
    #[track_caller]
    fn within(self, limit: Self, case: &str) {
        let pairs = [
            ("speed error", self.speed, limit.speed),
            ("backslip", self.backslip, limit.backslip),
            ("tracking", self.tracking, limit.tracking),
            ("rest-set miss", self.rest_miss, limit.rest_miss),
            ("Σλ RMS", self.force, limit.force),
        ];
        for (what, value, max) in pairs {
            assert!(value <= max, "{case}: {what} {value:.2e} > {max:.1e}");
        }
    }
}

/// The worst case over both wave directions of the README's kinematic worms at `dt`.
fn kinematic_worst(n: usize, a: usize, dt: f64) -> Kinematic {
    ["HeadToTail", "TailToHead"]
        .iter()
        .fold(Kinematic::ZERO, |worst, wave| {
            let load = kinematic_load(n, a, wave, 0.1, "D2");
            let report = run(constructed_scene(n, a, wave, 0.1, "D2", load, 0.0, dt, 8.0));
            let w = &report.worms[0];
            assert_eq!(w.theory.model, "spiky-kinematic", "N={n} a={a} {wave}");
            worst.worst(Kinematic::of(w))
        })
}

const fn limits(speed: f64, backslip: f64, tracking: f64, rest_miss: f64, force: f64) -> Kinematic {
    Kinematic {
        speed,
        backslip,
        tracking,
        rest_miss,
        force,
    }
}

/// (N, a) and the limits at dt = 1e-3: about 3× the README's measured
/// values (its "Accuracy" table), far inside the targets (speed 1e-3,
/// backslip 1e-5, tracking 1e-4, rest set 95 %, Σλ 2 %).
const KINEMATIC_1MS: [(usize, usize, Kinematic); 7] = [
    (2, 1, limits(3e-5, 1.5e-6, 5e-7, 0.006, 0.009)),
    (3, 1, limits(8e-5, 4e-6, 4e-6, 0.009, 0.02)),
    (3, 2, limits(2.5e-5, 2.6e-6, 1.2e-6, 0.009, 0.011)),
    (4, 1, limits(1.5e-4, 8e-6, 8e-6, 0.036, 0.02)),
    (4, 2, limits(4.5e-5, 7e-6, 5e-6, 0.015, 0.02)),
    (4, 3, limits(1.6e-5, 3e-6, 1e-6, 0.006, 0.0075)),
    (7, 4, limits(4.3e-5, 1e-5, 2.8e-5, 0.05, 0.02)),
];

/// The same worms at dt = 1/60 (README: "At dt = 1/60 the kinematic cases
/// stay within 1.2e-3 in speed, 5.8e-7 backslip, 6.8e-4 tracking, 91 % rest
/// set and 2.2 % Σλ"), worst case over all of them.
const KINEMATIC_60HZ: Kinematic = limits(3.6e-3, 1.8e-6, 2e-3, 0.1, 0.03);

#[test]
fn kinematic_regime_matches_theory_for_small_worms_in_both_wave_directions() {
    for (n, a, limit) in KINEMATIC_1MS {
        let worst = kinematic_worst(n, a, 1e-3);
        eprintln!("kinematic 1e-3 N={n} a={a}: {worst:?}");
        worst.within(limit, &format!("N={n} a={a}"));
    }
}

#[test]
fn kinematic_regime_at_60_hz_stays_within_the_readme_line() {
    for (n, a, _) in KINEMATIC_1MS {
        let worst = kinematic_worst(n, a, 1.0 / 60.0);
        eprintln!("kinematic 1/60 N={n} a={a}: {worst:?}");
        worst.within(KINEMATIC_60HZ, &format!("N={n} a={a} at 60 Hz"));
    }
}

/// A skidding case: its name, its scene at a dt, the spec's steady speed
/// (or, where the spec withholds it, the theory's as the README prints it),
/// and the limits of the simulation's error against the central equation at
/// dt = 1e-3 and 1/60 (about 3× the README's measured values).
struct Skidding {
    name: &'static str,
    scene: fn(f64) -> Scene,
    expected: f64,
    limit_1ms: f64,
    limit_60hz: f64,
}

fn v8(dt: f64, k0: f64, load: f64) -> Scene {
    constructed_scene(3, 1, "TailToHead", 0.2, "D1", load, k0, dt, 20.0)
}

fn v10(dt: f64, k0: f64, load: f64) -> Scene {
    constructed_scene(7, 4, "HeadToTail", 0.1, "D2", load, k0, dt, 20.0)
}

const SKIDDING: [Skidding; 9] = [
    Skidding {
        name: "V5 two-point, k0 = Γ = 0",
        scene: |dt| {
            scene(&format!(
                "(name: \"V5\", duration: 6.0, physics: (dt: {dt}), worms: [(name: \"duo\", points: 2, mass: 1.0, rest_length: 1.0,
                  gait: Links([Sine(mean: 1.25, amplitude: 0.25, period: 1.0, phase: -1.5707963267948966)]))])"
            ))
        },
        expected: std::f64::consts::FRAC_PI_4, // ε l0 ω / 2 = 0.785398
        limit_1ms: 2.5e-5,
        limit_60hz: 5.5e-3,
    },
    Skidding {
        name: "V8 gait 1, k0 = 5, Γ = 0",
        scene: |dt| v8(dt, 5.0, 0.0),
        expected: 0.45935,
        limit_1ms: 0.001,
        limit_60hz: 0.0086,
    },
    Skidding {
        name: "V8 gait 1, k0 = 10, Γ = 0",
        scene: |dt| v8(dt, 10.0, 0.0),
        expected: 0.42414,
        limit_1ms: 0.0013,
        limit_60hz: 0.014,
    },
    Skidding {
        name: "V8 gait 1, k0 = 5, Γ = 2",
        scene: |dt| v8(dt, 5.0, 2.0),
        expected: 0.41831,
        limit_1ms: 0.0008,
        limit_60hz: 0.01,
    },
    Skidding {
        name: "V8 gait 1, k0 = Γ = 0",
        scene: |dt| v8(dt, 0.0, 0.0),
        expected: 0.62832,
        limit_1ms: 2.2e-05,
        limit_60hz: 0.0125,
    },
    Skidding {
        name: "V10 N = 7, Γ = 0",
        scene: |dt| v10(dt, 0.0, 0.0),
        expected: 0.6,
        limit_1ms: 0.0017,
        limit_60hz: 0.0185,
    },
    Skidding {
        name: "V10 N = 7, Γ = 5",
        scene: |dt| v10(dt, 0.0, 5.0),
        expected: 0.39672,
        limit_1ms: 0.00076,
        limit_60hz: 0.05,
    },
    Skidding {
        name: "V10 N = 7, k0 = 5, Γ = 0",
        scene: |dt| v10(dt, 5.0, 0.0),
        expected: 0.47629,
        limit_1ms: 0.002,
        limit_60hz: 0.032,
    },
    Skidding {
        name: "V10 N = 7, k0 = Γ = 5",
        scene: |dt| v10(dt, 5.0, 5.0),
        expected: 0.35490,
        limit_1ms: 0.003,
        limit_60hz: 0.0117,
    },
];

#[test]
fn skidding_regime_matches_the_central_equation_at_1ms() {
    for case in &SKIDDING {
        let w = &run((case.scene)(1e-3)).worms[0];
        let name = case.name;
        eprintln!(
            "skidding 1e-3 {name}: error {:.2e}, theory {:.6}",
            w.relative_error, w.theory.mean_speed
        );
        assert_eq!(w.theory.model, "spiky-skidding", "{name}");
        assert!(
            w.relative_error <= case.limit_1ms,
            "{name}: sim {} vs theory {}: {:.2e}",
            w.sim.mean_speed,
            w.theory.mean_speed,
            w.relative_error
        );
        // Five printed digits (±5e-6) plus the first periods' transient: the
        // theory's window starts at T, the spec's [D] values are steady states.
        assert_abs(w.theory.mean_speed, case.expected, 2e-5, name);
    }
}

#[test]
fn skidding_regime_at_60_hz_stays_within_its_readme_column() {
    for case in &SKIDDING {
        let w = &run((case.scene)(1.0 / 60.0)).worms[0];
        eprintln!(
            "skidding 1/60 {}: error {:.2e}",
            case.name, w.relative_error
        );
        assert!(
            w.relative_error <= case.limit_60hz,
            "{}: {:.2e}",
            case.name,
            w.relative_error
        );
    }
}

#[test]
fn two_point_worm_rests_alternately_and_its_link_force_is_the_reaction() {
    // V4 with Γ = 5: tail rests on (0, T/2). There the head moves with the
    // link, m ẍ_0 = −Γ − μ_1, so μ_1 = −Γ − m l̈ = −5 − 9.8696 cos ωt.
    let mut session = Session::new(crate::support::valid(scene(
        &std::fs::read_to_string("scenes/two_point.ron").expect("scene file"),
    )));
    session.run_to_end().expect("no blow-up");
    let mut checked = 0;
    for (t, sample) in session.recorder.worm(0) {
        let phase = t.fract();
        if (0.05..0.45).contains(&phase) {
            assert!(
                sample.velocities()[1].abs() < 1e-4 && sample.velocities()[0] > 1e-2,
                "tail rests at t = {t}"
            );
            // The impulse of a step ending at t is the reaction at t − dt (see report::track).
            let expected = -5.0 - 9.8696 * (std::f64::consts::TAU * (t - 1e-3)).cos();
            // f32 positions quantise a step's velocity to ulp(x)/dt, so forces carry
            // noise up to m ulp(x)/dt² (0.12 at x ≈ 1): allow three times that.
            let floor = 0.0;
            let error = (sample.link_forces()[0] - expected).abs();
            assert!(
                error < 0.02 + floor,
                "μ_1({t}) = {} vs {expected}",
                sample.link_forces()[0]
            );
            checked += 1;
        }
        if (0.55..0.95).contains(&phase) {
            assert!(
                sample.velocities()[0].abs() < 1e-4 && sample.velocities()[1] > 1e-2,
                "head rests at t = {t}"
            );
        }
    }
    assert!(checked > 100);
    let w = &session.report(1.0).worms[0];
    assert!(
        (w.sim.mean_speed - 0.5).abs() < 5e-4,
        "V4 mean speed {}",
        w.sim.mean_speed
    );
}

#[test]
fn points_without_spikes_behave_as_the_theory_says_example_2_15() {
    let mut session = Session::new(crate::support::valid(
        Scene::load(Path::new("scenes/harmonic_n5_spikes_134.ron")).expect("scene"),
    ));
    session.run_to_end().expect("no blow-up");
    let min_head_speed = session
        .recorder
        .worm(0)
        .map(|(_, s)| s.velocities()[0])
        .fold(f64::INFINITY, f64::min);
    assert!(
        min_head_speed < -0.1,
        "the unspiked head must move backward at times: min ẋ_0 = {min_head_speed}"
    );
    let w = &session.report(1.0).worms[0];
    assert!(
        w.relative_error <= 1e-3,
        "mean speed {} vs {}",
        w.sim.mean_speed,
        w.theory.mean_speed
    );
    assert!(
        w.sim.mean_speed < 1.2,
        "fewer spikes, lower speed than Example 2.13's 1.25"
    );
    assert!(w.sim.resting_set_agreement >= 0.95);
}

#[test]
fn a_slope_adds_m_g_sin_beta_to_the_load() {
    let w = &run(Scene::load(Path::new("scenes/slope_n7_a4.ron")).expect("scene")).worms[0];
    assert!((w.theory.mean_load - (15.0 + 9.81 * 0.5)).abs() < 1e-9);
    assert!(
        w.relative_error <= 1e-3 && w.sim.max_backslip <= 1e-5,
        "{w:?}"
    );
    // Without the payload gravity alone (4.9) is below Γ0 = 13.19: the worm skids.
    let text = std::fs::read_to_string("scenes/slope_n7_a4.ron")
        .expect("scene")
        .edit("load: 15.0", "load: 0.0");
    let w = &run(scene(&text)).worms[0];
    assert_eq!(w.theory.model, "spiky-skidding");
    assert!(w.relative_error <= 5e-3);
}

#[test]
fn same_scene_gives_the_same_trajectory_bit_for_bit() {
    let make = || constructed_scene(4, 2, "HeadToTail", 0.1, "D2", 3.0, 1.0, 1e-3, 3.0);
    let (mut a, mut b) = (
        Session::new(crate::support::valid(make())),
        Session::new(crate::support::valid(make())),
    );
    a.run_to_end().expect("run a");
    b.run_to_end().expect("run b");
    assert_eq!(a.recorder, b.recorder);
}

#[test]
fn an_exploding_simulation_stops_and_says_why() {
    // Validated scenes do not blow up (the ratchet holds any load, the drag is
    // implicit), so corrupt the state the way a numerical failure would.
    let mut session = Session::new(crate::support::valid(constructed_scene(
        3,
        1,
        "HeadToTail",
        0.1,
        "D2",
        9.0,
        0.0,
        1e-3,
        3.0,
    )));
    for _ in 0..100 {
        session.advance();
    }
    let body = session.world.worms[0].bodies.points[1];
    session
        .world
        .bodies
        .get_mut(body)
        .expect("body")
        .set_linvel(rapier2d::prelude::Vector::new(f64::NAN, 0.0), true);
    let error = session
        .run_to_end()
        .expect_err("a NaN velocity must stop the run");
    let message = error.to_string();
    assert!(
        message.contains("blew up")
            && message.contains("worm `w`")
            && message.contains("non-finite"),
        "{message}"
    );
    assert!(
        (session.world.time() - 0.101).abs() < 1e-9,
        "stopped at the failing step, not at the end"
    );
}

/// Final velocity of a two-point worm of rigid links on frictionless ground,
/// pushed by `force` per point against Stokes drag `k0`, at 60 Hz.
fn terminal_velocity(force: f64, k0: f64, duration: f64) -> f64 {
    let mut session = Session::new(crate::support::valid(scene(&format!(
        "(name: \"drag\", duration: {duration}, physics: (dt: 0.016666666666666666),
          terrain: (ground: Frictionless),
          worms: [(name: \"w\", points: 2, mass: 1.0, rest_length: 1.0, drag: {k0}, load: {},
                   gait: Links([Sine(mean: 1.0, amplitude: 0.0, period: 1.0)]))])",
        -force
    ))));
    session.run_to_end().expect("no blow-up");
    session.world.measure(0).velocities[0]
}

#[test]
fn drag_reaches_the_terminal_speed_for_any_k0_dt_over_m() {
    // The drag is an implicit damper inside the solve: v → F/k0 exactly,
    // whatever k0 dt/m (the explicit-force form reached 0.5833 for 0.5).
    let dt = 1.0 / 60.0;
    for ratio in [0.01, 1.0, 10.0, 100.0] {
        let k0: f64 = ratio / dt;
        // 30 time constants m/k0 (at least 2 s, the shortest valid run).
        let duration = (30.0 / k0).max(2.0);
        let v = terminal_velocity(5.0, k0, duration);
        // Asked: 1e-3. Measured: ≤ 2.2e-12 (the decay e^{-30} at k0 dt/m = 0.01).
        assert_rel(v, 5.0 / k0, 1e-11, &format!("k0 dt/m = {ratio}"));
    }
}

/// The shipped N = 7 scene with its head started at `start`.
fn n7_started_at(start: f64) -> Report {
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("scene file");
    run(scene(&text.edit("start: 0.0", &format!("start: {start}"))))
}

#[test]
fn far_from_the_origin_the_worm_is_as_exact_as_at_it() {
    // f32 rapier lost the motion here (start 1e3: speed 2 %, Σλ 32 %); the
    // f64 build keeps every statistic of start 0 up to the limit on starts
    // (1e6 l0). Measured: speed error 8.0e-10 at 0, 8.0e-10, 8.2e-10,
    // 4.1e-9 and 5.8e-9 at 1e3 … 1e6 (ulp(1e6) = 1.2e-10); rest set 100 %;
    // Σλ RMS below 5e-5 throughout.
    let at_origin = n7_started_at(0.0).worms[0].clone();
    for start in [1e2, 1e3, 1e4, 1e5, vermis::scene::limits::MAX_DISTANCE] {
        let w = &n7_started_at(start).worms[0];
        let case = format!("start {start}");
        assert!(
            w.relative_error <= 1.2e-8,
            "{case}: speed error {:.2e}",
            w.relative_error
        );
        assert!(
            w.sim.resting_set_agreement >= 0.999,
            "{case}: rest set {}",
            w.sim.resting_set_agreement
        );
        let force = w.sim.spike_force_rms_error.expect("kinematic regime");
        assert!(force <= 1.5e-4, "{case}: Σλ RMS {force}");
        let drift = (w.sim.mean_speed - at_origin.sim.mean_speed).abs();
        assert!(
            drift <= 1.2e-8 * at_origin.sim.mean_speed,
            "{case}: speed differs from start 0 by {drift:.2e}"
        );
    }
}
