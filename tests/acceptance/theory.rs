//! The analytic theory against the spec's reference numbers (spec 01 §9).
//!
//! Tolerances: the spec's [D] numbers carry 5–6 significant digits, and the
//! central-equation integrator is first order in a sub-step of T/(N·2000)
//! (~1e-5 relative), so 1e-4 relative (or 2e-5 absolute on positions of
//! order 1) separates a correct theory from any formula slip.

use crate::support::*;
use vermis::gait::Wave;
use vermis::theory::KinematicState;
use vermis::theory::thresholds::{self, Bump, ConstructedGaitData, TwoPointWorm};

/// Load large enough that no example below skids: the kinematical theory.
/// Where a link starts (Example 2.13's onsets) W_0 can jump down, and v*
/// cannot: the worm skids for ΔW_0/(Γ/m) and gains ΔW_0²/(2Γ/m), 4.5e-5 at
/// Γ = 1e3; the spec's numbers are the w ≡ 0 limit, so Γ = 1e6.
const HEAVY: f64 = 1e6;

/// Checks x_0(t) of Example 2.13 with sin^`power` links against the spec's table.
fn assert_head_positions(power: u32, table: [(f64, f64); 4]) {
    for (t, x0) in table {
        let theory = run_theory(worm(5, 1.0, 0.0, HEAVY), example_2_13(power), t, 1e-3);
        assert_abs(
            theory.state().head,
            x0,
            2e-5,
            &format!("sin^{power}: x_0({t})"),
        );
    }
}

#[test]
fn v1_example_2_13_head_positions_and_mean_speed() {
    assert_head_positions(
        1,
        [
            (0.6, 0.42432),
            (1.0, 0.68655),
            (1.6, 1.67432),
            (2.6, 2.92432),
        ],
    );
    let theory = |until| run_theory(worm(5, 1.0, 0.0, HEAVY), example_2_13(1), until, 1e-3);
    let speed = theory(2.6).state().head - theory(1.6).state().head;
    assert_rel(speed, 1.25, 1e-4, "mean head speed per period");
}

#[test]
fn v1_some_spike_rests_at_every_instant_theorem_1() {
    // Theorem 1 on the rapier worm, not on the theory's construction (which
    // rests a point by definition): in Example 2.13 every sample has a point
    // that stands still.
    let scene =
        vermis::scene::Scene::load(std::path::Path::new("scenes/harmonic_n5.ron")).expect("scene");
    let mut session = vermis::session::Session::new(crate::support::valid(scene));
    session.run_to_end().expect("no blow-up");
    let slowest: Vec<(f64, f64)> = session
        .recorder
        .worm(0)
        // From the first period on: before t = 0.6 the links start one by
        // one, and at each onset the rates jump (the theorem needs a gait).
        .filter(|(t, _)| *t >= 1.0)
        .map(|(t, s)| {
            let v = s.velocities().iter().map(|v| v.abs());
            (t, v.fold(f64::INFINITY, f64::min))
        })
        .collect();
    // A resting ratcheted point stands still to round-off: the motors'
    // feedback on the lengths reads positions of x ≈ 10 to their last bit
    // (2e-15) over dt = 1e-3, and the resting point takes its share of
    // that (measured ≤ 2.3e-12).
    let resting = slowest.iter().filter(|(_, v)| *v < 1e-11).count();
    let worst = slowest
        .iter()
        .fold((0.0, 0.0), |w, s| if s.1 > w.1 { *s } else { w });
    assert_eq!(
        resting,
        slowest.len(),
        "worst (t, slowest point speed) {worst:?}"
    );
}

#[test]
fn v3_example_2_14_sin_cubed() {
    assert_head_positions(
        3,
        [
            (0.6, 0.26798),
            (1.0, 0.55292),
            (1.6, 1.51798),
            (2.6, 2.76798),
        ],
    );
}

#[test]
fn v4_two_point_worm_kinematic_regime() {
    let closed = TwoPointWorm {
        amplitude: 0.25,
        rest_length: 1.0,
        omega: TAU,
    };
    assert_rel(closed.no_skid_load(1.0), 4.9348, 1e-4, "Γ0");
    assert_rel(closed.mean_speed(), 0.5, 1e-12, "closed-form speed");
    let speed = theory_mean_speed(worm(2, 1.0, 0.0, 5.0), two_point(0.25), 1.0, 4.0);
    assert_rel(speed, 0.5, 1e-4, "mean speed");
    // Tail rests on (0, T/2) and carries λ_1 = 2Γ + m l̈ = 10 + 9.8696 cos ωt.
    let mut theory = vermis::theory::CentralEquation::new(
        worm(2, 1.0, 0.0, 5.0),
        std::sync::Arc::new(two_point(0.25)),
        0.0,
    );
    for k in 1..1000 {
        theory.advance(1e-3);
        let t = k as f64 * 1e-3;
        let (s, total) = (theory.state(), 2.0 * theory.state().lambda_star);
        // λ* is the mean over the last step, so compare at its midpoint.
        let swing = 9.8696 * (TAU * (t - 0.5e-3)).cos();
        let expected = if t < 0.5 { 10.0 + swing } else { 10.0 - swing };
        if (t - 0.5).abs() > 2e-3 && t > 2e-3 {
            assert_eq!(
                s.kinematics.resting,
                vec![t >= 0.5, t < 0.5],
                "mode at t = {t}"
            );
            assert_abs(total, expected, 2e-3, &format!("Σλ at t = {t}"));
        }
    }
}

#[test]
fn v4_just_below_the_threshold_the_two_point_worm_skids() {
    let mut theory = vermis::theory::CentralEquation::new(
        worm(2, 1.0, 0.0, 4.9),
        std::sync::Arc::new(two_point(0.25)),
        0.0,
    );
    // The resting point's spike force 2Γ + m ε l0 ω² cos ωt (V4) would turn
    // negative from t* = (π − acos(2Γ / m ε l0 ω²)) / ω = 0.4811 on: the worm
    // skids from there to the mode change at T/2 (and likewise before T),
    // in every period, and at no other time.
    let swing = 0.25 * TAU * TAU;
    let onset = (std::f64::consts::PI - (2.0 * 4.9 / swing).acos()) / TAU;
    let dt = 1e-3;
    for k in 1..=2000 {
        theory.advance(dt);
        let t = k as f64 * dt;
        let in_half = t % 0.5;
        let in_half = if in_half < 1e-9 { 0.5 } else { in_half };
        let expected = in_half > onset + dt;
        let clear = in_half < onset - dt || expected;
        if clear {
            let skids = theory.state().w > 0.0;
            assert_eq!(
                skids, expected,
                "skidding at t = {t} (onset {onset:.4} in each half)"
            );
        }
    }
}

#[test]
fn v5_two_point_worm_skids_uniformly_without_load() {
    let theory = |until| run_theory(worm(2, 1.0, 0.0, 0.0), two_point(0.25), until, 1e-3);
    assert_abs(
        theory(1.0).centre_of_mass() - theory(0.0).centre_of_mass(),
        0.71405,
        2e-5,
        "x*(T) − x*(0)",
    );
    let late = theory(3.0);
    let v_star = late.velocities().iter().sum::<f64>() / 2.0;
    assert_rel(
        v_star,
        std::f64::consts::FRAC_PI_4,
        1e-4,
        "uniform skid speed ε l0 ω / 2 = 0.785398",
    );
    assert!(late.state().w > 0.0, "mode ∅ after T/4");
}

/// Example 2.19 gait 1: cycle {1} → {0} → {2}, the reversed wave for N = 3, a = 1.
fn gait_1() -> vermis::gait::ConstructedGait {
    constructed(3, 1, 0.2, 1.0, Bump::D1, Wave::TailToHead)
}

#[test]
fn v8_gait_1_thresholds_and_kinematic_speed() {
    let data = *gait_1().data();
    assert_rel(data.no_skid_load(1.0, 0.0), 5.9218, 1e-4, "Γ0, k0 = 0");
    assert_rel(
        data.no_skid_load(1.0, 10.0),
        5.9218,
        1e-4,
        "Γ0 independent of k0",
    );
    let scan = thresholds::scan_period(&gait_1(), &worm(3, 1.0, 5.0, 0.0));
    assert_rel(scan.no_skid_load, 5.9218, 1e-4, "numerical Γ0");
    assert_rel(
        theory_mean_speed(worm(3, 1.0, 0.0, 6.0), gait_1(), 1.0, 5.0),
        0.4,
        1e-4,
        "mean speed",
    );
    // One point rests in each third; the single active spike carries λ = 3σ.
    for k in 0..3 {
        let state = KinematicState::at(&gait_1(), &[true; 3], (k as f64 + 0.5) / 3.0);
        assert_eq!(state.resting.iter().filter(|r| **r).count(), 1);
    }
    let rho: f64 = 10.0 / TAU;
    let sigma_max = 2.0 + 0.25 * 0.2 * TAU * TAU * (9.0 + 4.0 * rho * rho).sqrt();
    let scan = thresholds::scan_period(&gait_1(), &worm(3, 1.0, 10.0, 2.0));
    assert_rel(scan.sigma_max, sigma_max, 1e-5, "σ_max");
}

#[test]
fn v8_gait_1_skidding_runs() {
    for (k0, load, expected) in [
        (5.0, 0.0, 0.45935),
        (10.0, 0.0, 0.42414),
        (5.0, 2.0, 0.41831),
        (0.0, 0.0, 0.62832),
    ] {
        let speed = theory_mean_speed(worm(3, 1.0, k0, load), gait_1(), 10.0, 20.0);
        assert_rel(speed, expected, 1e-4, &format!("k0 = {k0}, Γ = {load}"));
    }
}

#[test]
fn v9_gait_2_two_points_rest_and_threshold() {
    let gait = constructed(3, 2, 0.2, 1.0, Bump::D1, Wave::HeadToTail);
    assert_rel(gait.data().no_skid_load(1.0, 0.0), 2.9609, 1e-4, "Γ0");
    assert_rel(
        theory_mean_speed(worm(3, 1.0, 0.0, 3.0), gait.clone(), 1.0, 5.0),
        0.2,
        1e-4,
        "mean speed",
    );
    for k in 0..3 {
        let state = KinematicState::at(&gait, &[true; 3], (k as f64 + 0.5) / 3.0);
        assert_eq!(state.resting.iter().filter(|r| **r).count(), 2);
    }
}

fn example_2_21() -> ConstructedGaitData {
    ConstructedGaitData {
        points: 7,
        resting: 4,
        amplitude: 0.1,
        rest_length: 1.0,
        period: 1.0,
        bump: Bump::D2,
    }
}

#[test]
fn v10_n7_a4_thresholds_and_speeds() {
    let data = example_2_21();
    assert_rel(data.no_skid_load(1.0, 0.0), 13.1947, 1e-5, "Γ0 (2.49)");
    assert_rel(
        data.spike_strength_bound(1.0, 0.0, 13.1947),
        46.18,
        1e-4,
        "λ̂ (2.50)",
    );
    assert_rel(data.mean_speed(), 0.3, 1e-12, "(2.53)");
    assert_rel(
        data.no_skid_load(1.0, 3.0),
        12.3253,
        1e-5,
        "σ_min with k0 = 3",
    );
    let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::HeadToTail);
    let scan = thresholds::scan_period(&gait, &worm(7, 1.0, 0.0, 13.1947));
    assert_rel(scan.no_skid_load, 13.1947, 1e-5, "numerical Γ0");
    assert_rel(scan.spike_strength_bound, 46.18, 1e-4, "numerical λ̂");
    for (load, expected) in [(0.0, 0.6), (13.2, 0.3)] {
        let speed = theory_mean_speed(worm(7, 1.0, 0.0, load), gait.clone(), 1.0, 6.0);
        assert_rel(speed, expected, 1e-4, &format!("mean speed at Γ* = {load}"));
    }
}

#[test]
fn v11_maximal_no_skid_speed() {
    let max = thresholds::maximal_speed(7, 4, 0.1, 1.0, 1.0, 5.0);
    assert_rel(max.omega, 3.86781, 1e-5, "ω_max");
    assert_rel(max.mean_speed, 0.184674, 1e-5, "v*");
    assert_rel(max.spike_strength, 17.5, 1e-12, "λ̂");
    let at = |omega: f64| constructed(7, 4, 0.1, TAU / omega, Bump::D2, Wave::HeadToTail);
    let below = thresholds::scan_period(&at(0.999 * max.omega), &worm(7, 1.0, 0.0, 5.0));
    let above = thresholds::scan_period(&at(1.001 * max.omega), &worm(7, 1.0, 0.0, 5.0));
    assert!(
        below.sigma_min > 0.0 && above.sigma_min < 0.0,
        "σ_min changes sign at ω_max"
    );
    let v = theory_mean_speed(
        worm(7, 1.0, 0.0, 5.0),
        at(0.999 * max.omega),
        2.0 * TAU / max.omega,
        6.0 * TAU / max.omega,
    );
    assert_rel(v, max.mean_speed, 2e-3, "speed just below ω_max");
}

#[test]
fn points_without_spikes_do_not_enter_v0_example_2_15() {
    let gait = example_2_13(1);
    let spiked = [false, true, false, true, true];
    let mut min_v0 = f64::INFINITY;
    for i in 0..1000 {
        let state = KinematicState::at(&gait, &spiked, 0.6 + i as f64 * 1e-3);
        let expected = [1, 3, 4]
            .iter()
            .map(|&k| state.s_rate[k])
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(state.v0, expected);
        assert!(!state.resting[0] && !state.resting[2]);
        min_v0 = min_v0.min(state.v0);
    }
    assert!(min_v0 < 0.0, "the unspiked head moves backward at times");
    let mut model = worm(5, 1.0, 0.0, HEAVY);
    model.spiked = spiked.to_vec();
    let fewer = theory_mean_speed(model, gait, 1.0, 5.0);
    assert!(
        fewer < 1.25 && fewer > 0.9,
        "fewer spikes, lower speed: {fewer}"
    );
}

#[test]
fn central_equation_balances_momentum_in_every_mode() {
    // (2.33): m ẇ + k0 w + σ = λ* over any interval, integrated: Δ(m w) + ∫(k0 w + σ − λ*) = 0.
    let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::HeadToTail);
    let mut theory = vermis::theory::CentralEquation::new(
        worm(7, 1.0, 2.0, 5.0),
        std::sync::Arc::new(gait),
        0.0,
    );
    let dt = 1e-4;
    let (mut residual, mut skid_steps) = (0.0, 0);
    for _ in 0..20_000 {
        let w0 = theory.state().w;
        let sigma0 = theory.state().sigma;
        theory.advance(dt);
        let s = theory.state();
        residual +=
            (s.w - w0) + dt * (2.0 * 0.5 * (w0 + s.w) + 0.5 * (sigma0 + s.sigma) - s.lambda_star);
        assert!(s.w >= 0.0 && s.lambda_star >= -1e-9, "w ≥ 0, λ* ≥ 0");
        skid_steps += usize::from(s.w > 0.0);
    }
    assert!(
        skid_steps > 0,
        "this load must skid for the test to cover mode ∅"
    );
    assert!(residual.abs() < 1e-3, "momentum residual {residual}");
}

/// Example 2.21 (N = 7, a = 4, ε = 0.1, D² bumps) at its shipped load, 1.5×
/// the no-skid threshold, advanced in steps of `dt` for 20 periods: the
/// sub-stepped central equation, and the closed form that a worm which
/// provably never skids is integrated with.
fn example_2_21_advanced(dt: f64, closed_form: bool) -> vermis::theory::CentralEquation {
    let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::HeadToTail);
    let worm = worm(7, 1.0, 0.0, 19.792);
    let mut theory =
        vermis::theory::CentralEquation::new(worm.clone(), std::sync::Arc::new(gait.clone()), 0.0);
    if closed_form {
        let scan = thresholds::scan_period(&gait, &worm);
        theory = theory.closed_form_without_skidding(&scan);
    }
    for _ in 0..(20.0 / dt).round() as usize {
        theory.advance(dt);
    }
    theory
}

#[test]
fn a_worm_that_never_skids_moves_in_closed_form_as_the_sub_steps_converge_to() {
    for dt in [1e-3, 1.0 / 60.0] {
        let closed = example_2_21_advanced(dt, true);
        let stepped = example_2_21_advanced(dt, false);
        // 20 periods of ε l0 (N − a) / T = 0.3 from x_0 = 0, to rounding
        // (1.2e-14 measured).
        assert_abs(closed.state().head, 6.0, 1e-12, "closed form: x_0(20)");
        // Sub-steps of T/N/500 are second order: 5e-8 off at t = 20.
        assert_abs(stepped.state().head, 6.0, 5e-7, "sub-steps: x_0(20)");
        let (a, b) = (closed.state(), stepped.state());
        assert_eq!(a.w, 0.0, "the closed form never skids");
        // The sub-steps' midpoint rule on σ: 7.5e-8 (dt = 1e-3) and 2.0e-6
        // (dt = 1/60, 59 sub-steps) off the exact impulse of the last step.
        assert_rel(a.lambda_star, b.lambda_star, 1e-5, "λ* of the last step");
        if dt == 1e-3 {
            // Four sub-steps split the step at its middle as the closed form
            // does (1.1e-7 and 3.7e-8 measured); an odd count splits it
            // elsewhere.
            let halves = [
                (a.lambda_star_halves.0, b.lambda_star_halves.0),
                (a.lambda_star_halves.1, b.lambda_star_halves.1),
            ];
            for (exact, stepped) in halves {
                assert_rel(exact, stepped, 1e-6, "λ* over a half step");
            }
        }
    }
}

#[test]
fn the_prediction_counts_the_periods_that_repeat_instead_of_integrating_them() {
    // Skidding (Γ* = 5 < Γ0 = 13.19): the prediction integrates until w
    // comes back at a period's start and counts the rest; integrating every
    // period gives the same mean speed to the sub-steps' own error (the
    // later periods' grids fall a little differently on the breaks): 7.5e-8
    // measured.
    for path in ["scenes/gait_n7_a4_skidding.ron", "scenes/gait_n3_a1.ron"] {
        let scene = vermis::scene::Scene::load(std::path::Path::new(path))
            .unwrap_or_else(|e| panic!("{e}"))
            .into_scene();
        let counted = vermis::report::prediction::theory_mean_speed(&scene, 0);
        let gait = std::sync::Arc::new(scene.worms[0].gait());
        let vermis::theory::WormTheory::Kinematic(mut theory) = scene.worm_theory(0, &gait) else {
            panic!("{path}: the central equation");
        };
        let period = vermis::theory::LinkProgram::period(gait.as_ref());
        let settle = scene.worms[0].gait_settle_time();
        let periods = vermis::scene::limits::whole_periods(scene.duration - settle, period);
        theory.advance(settle);
        let start = theory.centre_of_mass();
        // On the prediction's grid: it advances in chunks of T/2000 (to
        // tally ⟨P_a⟩); whole-period advances fall differently on the
        // breaks (1.4e-6 apart on gait_n3_a1).
        for _ in 0..periods as usize * 2000 {
            theory.advance(period / 2000.0);
        }
        let integrated = (theory.centre_of_mass() - start) / (periods * period);
        assert_rel(counted, integrated, 5e-7, path);
    }
}

#[test]
fn the_theorys_json_has_exactly_the_reports_theory_fields_and_their_values() {
    // `vermis theory --json` serializes report.json's own `theory` type:
    // the same fields, and the prediction's values are the run's theory's
    // (measured: distance and ⟨P_a⟩ to ≤ 5.2e-6, on the hill's ⟨P_a⟩; the
    // prediction samples the theory at T/2000, a run at its dt).
    use vermis::report::prediction::{TheoryReport, predict};
    use vermis::session::Session;
    for file in [
        "scenes/gait_n7_a4.ron",
        "scenes/finite_spikes_n3_a1.ron",
        "scenes/inchworm_couly.ron",
        "scenes/hill_2_36_gentle.ron",
    ] {
        let scene = vermis::scene::Scene::load(std::path::Path::new(file)).expect("valid");
        let theory = |v: serde_json::Value| v["worms"][0]["theory"].clone();
        let json = |report| serde_json::to_value(report).expect("serializes");
        let predicted = theory(json(&TheoryReport::new(&scene, &predict(&scene))));
        let mut session = Session::new(scene);
        session.run_to_end().expect("no blow-up");
        let run = theory(serde_json::to_value(session.report(1.0)).expect("serializes"));
        let keys = |v: &serde_json::Value| {
            let mut k: Vec<String> = v.as_object().expect("an object").keys().cloned().collect();
            k.sort();
            k
        };
        assert_eq!(keys(&predicted), keys(&run), "{file}");
        for field in [
            "mean_speed",
            "distance",
            "actuator_power",
            "mean_load",
            "sigma_min",
        ] {
            let (p, r) = (predicted[field].as_f64(), run[field].as_f64());
            let (p, r) = (p.expect(field), r.expect(field));
            assert!(
                (p - r).abs() <= 2e-5 * r.abs().max(1e-9),
                "{file}: {field} predicted {p}, run {r}"
            );
        }
        let skid = |v: &serde_json::Value| v["skid_fraction"].as_f64().expect("skid");
        assert!(
            (skid(&predicted) - skid(&run)).abs() <= 1e-3,
            "{file}: skid"
        );
    }
}
