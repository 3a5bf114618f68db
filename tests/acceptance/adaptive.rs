//! λ-tracking with adaptive gains (spec 03 §3–§4): the controller's
//! adaptors on hand-made errors, the exact reference of the closed loop
//! against spec 03 §10's V1 and V5–V8 (within the spec's own tolerances:
//! 1 % on k and positions, ±0.002 on error maxima), and the rapier
//! simulation against that reference and the book's V15 statements.

use std::sync::Arc;

use std::path::Path;
use std::sync::OnceLock;

use rayon::prelude::*;
use vermis::control::{AdaptiveGain, AdaptiveLaw, Adaptor};
use vermis::report::WormReport;
use vermis::report::feedback::FeedbackHistory;
use vermis::scene::Scene;
use vermis::session::Session;

use crate::support::{assert_abs, assert_rel};

/// A shipped adaptive scene.
fn adaptive_scene(name: &str) -> Scene {
    let path = format!("scenes/adaptive/{name}.ron");
    Scene::load(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"))
}

/// One shipped adaptive scene, simulated beside its reference.
struct Run {
    name: String,
    report: WormReport,
    /// The simulation's loop, every step.
    sim: FeedbackHistory,
    /// The reference's loop, every step.
    reference: FeedbackHistory,
    /// (t, sim x0, reference x0) every sample.
    heads: Vec<(f64, f64, f64)>,
}

/// Every scene in `scenes/adaptive/`, run once (in parallel) for all the
/// tests below.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut files: Vec<_> = std::fs::read_dir("scenes/adaptive")
            .expect("scenes/adaptive")
            .map(|e| e.expect("entry").path())
            .collect();
        files.sort();
        files.par_iter().map(|file| Run::of(file)).collect()
    })
}

impl Run {
    fn of(file: &Path) -> Self {
        let scene = Scene::load(file).unwrap_or_else(|e| panic!("{e}"));
        let mut session = Session::new(scene);
        session
            .run_to_end()
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let (sim, reference) = session.tracks[0].feedback.clone().expect("a tracking loop");
        let heads = session
            .recorder
            .samples
            .iter()
            .map(|(t, row)| (*t, row[0].sim.positions[0], row[0].theory_positions[0]))
            .collect();
        Self {
            name: file.file_stem().expect("name").to_string_lossy().into(),
            report: session.report(1.0).worms.remove(0),
            sim,
            reference,
            heads,
        }
    }

    fn named(name: &str) -> &'static Run {
        runs()
            .iter()
            .find(|r| r.name == name)
            .unwrap_or_else(|| panic!("no scene {name}"))
    }

    /// The reference's x0 at the sample nearest `t`.
    fn head_at(&self, t: f64) -> f64 {
        let k = self.heads.partition_point(|h| h.0 < t - 1e-9);
        self.heads[k.min(self.heads.len() - 1)].2
    }
}

/// k at the step nearest `t`.
fn gain_at(history: &FeedbackHistory, t: f64) -> f64 {
    let k = history.t.partition_point(|&s| s < t - 1e-9);
    history.gain[k.min(history.t.len() - 1)]
}

/// (max ‖e‖, its time) over [from, to].
fn max_error(history: &FeedbackHistory, from: f64, to: f64) -> (f64, f64) {
    (0..history.t.len())
        .filter(|&k| history.t[k] >= from && history.t[k] <= to)
        .map(|k| (history.error[k], history.t[k]))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// [min, max] of k over [from, to].
fn gain_range(history: &FeedbackHistory, from: f64, to: f64) -> (f64, f64) {
    (0..history.t.len())
        .filter(|&k| history.t[k] >= from && history.t[k] <= to)
        .map(|k| history.gain[k])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), k| {
            (lo.min(k), hi.max(k))
        })
}

#[test]
fn adaptor_1_integrates_a_constant_error_exactly() {
    let law = law(Adaptor::A1, 100.0, 0.0, 0.0, 0.02);
    let mut gain = AdaptiveGain::new(law);
    gain.observe(0.0, 0.12);
    gain.observe(0.5, 0.12);
    gain.observe(2.0, 0.12);
    assert_rel(gain.gain(), 100.0 * 0.1f64.powi(2) * 2.0, 1e-12, "k(2)");
}

#[test]
fn a_crossing_between_two_samples_is_located_and_starts_the_hold() {
    // ‖e‖ falls linearly from 0.03 to 0.01 over [0, 1]: it enters the strip
    // λ = 0.02 at t = 0.5; A4 holds k for t_d = 0.25, then decays at δ = 2.
    let mut gain = AdaptiveGain::new(law(Adaptor::A4, 10.0, 2.0, 0.25, 0.02));
    gain.observe(0.0, 0.03);
    gain.observe(1.0, 0.01);
    assert_abs(gain.entered(), 0.5, 1e-12, "t_e");
    // ∫ γ √d over [0, 0.5] with d linear from 0.01 to 0: γ (2/3) 0.01^1.5 / 0.01 · 0.5.
    let grown = 10.0 * (2.0 / 3.0) * 0.01f64.sqrt() * 0.5;
    assert_rel(gain.gain(), grown * (-2.0f64 * 0.25).exp(), 1e-12, "k(1)");
}

#[test]
fn adaptor_5_decays_by_the_distance_to_the_strip_and_starts_inside() {
    // Inside from the start: t_e = 0; after t_d = 1 the rate is δ (1 − ‖e‖/ε).
    let mut gain = AdaptiveGain::new(AdaptiveLaw {
        initial_gain: 50.0,
        ..law(Adaptor::A5, 500.0, 0.2, 1.0, 0.02)
    });
    gain.observe(0.0, 0.005);
    gain.observe(3.0, 0.005);
    assert_rel(
        gain.gain(),
        50.0 * (-0.2f64 * 0.75 * 2.0).exp(),
        1e-12,
        "k(3)",
    );
}

fn law(adaptor: Adaptor, gamma: f64, delta: f64, hold: f64, tolerance: f64) -> AdaptiveLaw {
    AdaptiveLaw {
        adaptor,
        gamma,
        delta,
        hold,
        tolerance,
        inner: tolerance,
        kappa: 1.0,
        initial_gain: 0.0,
    }
}

#[test]
fn u_mimic_takes_the_v1_values() {
    // Spec 03 §10 V1: m = 1, k0 = 0, c = π², k00 = 2π, Γ = 1.2336.
    let scene = adaptive_scene("inchworm_a5");
    let spec = &scene.worms[0];
    let gait = Arc::new(spec.gait());
    let model = spec.model(&scene.physics, &scene.terrain);
    let mimic = spec.mimic(&gait, &model).expect("an inch-worm");
    for (t, expected) in [
        (0.5, 8.6358),
        (1.5, -3.7010),
        (1e-9, 3.7010),
        (1.0 - 1e-9, 3.7010),
        (1.0 + 1e-9, 1.2338),
    ] {
        assert_abs(mimic.at(0, t), expected, 1e-4, &format!("u_mimic({t})"));
    }
}

#[test]
fn the_reference_reproduces_v5_adaptors_1_and_2_over_ten_units() {
    // Spec 03 §10 V5: k(10), x0(10), max‖e‖ on [0, 10] (at t), on [8, 10].
    for (name, k10, x10, peak, peak_at, late) in [
        ("inchworm_a1_gamma100", 22.37, 1.4872, 0.4589, 0.92, 0.1538),
        ("inchworm_a1_gamma1000", 72.00, 2.0885, 0.3081, 0.71, 0.0566),
        ("inchworm_a2_gamma100", 133.28, 2.1783, 0.2524, 0.75, 0.0338),
        ("inchworm_a2_gamma500", 285.80, 2.3632, 0.1278, 0.59, 0.0153),
    ] {
        let run = Run::named(name);
        let reference = &run.reference;
        assert_rel(
            gain_at(reference, 10.0),
            k10,
            1e-2,
            &format!("{name}: k(10)"),
        );
        assert_rel(run.head_at(10.0), x10, 1e-2, &format!("{name}: x0(10)"));
        let (max, at) = max_error(reference, 0.0, 10.0);
        assert_abs(max, peak, 2e-3, &format!("{name}: max ‖e‖"));
        assert_abs(at, peak_at, 0.01, &format!("{name}: its time"));
        let (max, _) = max_error(reference, 8.0, 10.0);
        assert_abs(max, late, 2e-3, &format!("{name}: max ‖e‖ on [8, 10]"));
    }
    // Continued to t = 50: k(50) and max ‖e‖ on [40, 50].
    for (name, k50, late) in [
        ("inchworm_a1_gamma100", 36.10, 0.107),
        ("inchworm_a1_gamma1000", 83.88, 0.0501),
        ("inchworm_a2_gamma100", 197.94, 0.0226),
        ("inchworm_a2_gamma500", 285.80, 0.0153),
    ] {
        let reference = &Run::named(name).reference;
        assert_rel(
            gain_at(reference, 50.0),
            k50,
            1e-2,
            &format!("{name}: k(50)"),
        );
        let (max, _) = max_error(reference, 40.0, 50.0);
        assert_abs(max, late, 2e-3, &format!("{name}: max ‖e‖ on [40, 50]"));
    }
}

#[test]
fn the_reference_reproduces_v6_adaptors_4_and_5_over_fifty_units() {
    // Spec 03 §10 V6: k(50), k's range and max ‖e‖ on [40, 50], the share
    // of [40, 50] outside λ, x0(50); the share to ±1 percentage point.
    for (name, k50, range, late, share, x50) in [
        (
            "inchworm_a4_hold5",
            216.05,
            (216.0, 216.1),
            0.0200,
            0.006,
            11.992,
        ),
        (
            "inchworm_a4_delta1",
            161.97,
            (131.9, 162.0),
            0.0298,
            0.397,
            11.812,
        ),
        ("inchworm_a4", 183.88, (168.8, 183.9), 0.0247, 0.286, 11.909),
        ("inchworm_a5", 197.78, (189.4, 197.8), 0.0225, 0.214, 11.951),
    ] {
        let run = Run::named(name);
        let reference = &run.reference;
        assert_rel(
            gain_at(reference, 50.0),
            k50,
            1e-2,
            &format!("{name}: k(50)"),
        );
        let (lo, hi) = gain_range(reference, 40.0, 50.0);
        assert_rel(lo, range.0, 1e-2, &format!("{name}: min k on [40, 50]"));
        assert_rel(hi, range.1, 1e-2, &format!("{name}: max k on [40, 50]"));
        let summary = run.report.theory.adaptive.as_ref().expect("summary");
        assert_eq!(summary.window, [40.0, 50.0], "{name}: the judged window");
        assert_abs(summary.max_error, late, 2e-3, &format!("{name}: max ‖e‖"));
        assert_abs(
            summary.outside_share,
            share,
            0.01,
            &format!("{name}: outside λ"),
        );
        assert_rel(run.head_at(50.0), x50, 1e-2, &format!("{name}: x0(50)"));
        // Every run peaks alike before any decay: k = 285.8 near t = 3.3,
        // max ‖e‖ = 0.1278 at t = 0.585.
        let (_, peak) = gain_range(reference, 0.0, 10.0);
        assert_rel(peak, 285.8, 1e-2, &format!("{name}: peak k"));
        assert_abs(
            summary.peak_error,
            0.1278,
            2e-3,
            &format!("{name}: peak ‖e‖"),
        );
    }
    // A5's time series.
    let reference = &Run::named("inchworm_a5").reference;
    for (t, k) in [
        (0.5, 45.69),
        (1.0, 125.12),
        (2.0, 225.27),
        (5.0, 275.57),
        (10.0, 195.73),
        (20.0, 197.71),
    ] {
        assert_rel(gain_at(reference, t), k, 1e-2, &format!("A5: k({t})"));
    }
}

#[test]
fn the_reference_reproduces_v7_the_inner_strip() {
    // Spec 03 §10 V7, A5 with ε = 0.015 in place of λ = 0.02.
    let run = Run::named("inchworm_a5_inner");
    let reference = &run.reference;
    let (_, peak) = gain_range(reference, 0.0, 50.0);
    assert_rel(peak, 310.5, 1e-2, "peak k");
    assert_rel(gain_at(reference, 10.0), 254.67, 1e-2, "k(10)");
    assert_rel(gain_at(reference, 50.0), 256.39, 1e-2, "k(50)");
    let (lo, hi) = gain_range(reference, 40.0, 50.0);
    assert_rel(lo, 247.1, 1e-2, "min k on [40, 50]");
    assert_rel(hi, 256.4, 1e-2, "max k on [40, 50]");
    let (max, at) = max_error(reference, 0.0, 50.0);
    assert_abs(max, 0.1220, 2e-3, "max ‖e‖");
    assert_abs(at, 0.59, 0.01, "its time");
    assert_abs(
        max_error(reference, 10.0, 50.0).0,
        0.0175,
        2e-3,
        "max ‖e‖ on [10, 50]",
    );
    assert_rel(run.head_at(50.0), 12.0556, 1e-2, "x0(50)");
    // u against u_mimic in steady state: RMS ≈ 0.14 away from the switches.
    let summary = run.report.theory.adaptive.as_ref().expect("summary");
    assert_abs(
        summary.mimic_rms.expect("an inch-worm"),
        0.14,
        0.01,
        "RMS(u − u_mimic)",
    );
    // k(0) = 250 ≈ k(∞): no overshoot.
    let run = Run::named("inchworm_a5_inner_gain250");
    let reference = &run.reference;
    assert_abs(
        max_error(reference, 0.0, 50.0).0,
        0.0175,
        2e-3,
        "max ‖e‖, k(0) = 250",
    );
    assert_rel(gain_at(reference, 50.0), 256.38, 1e-2, "k(50), k(0) = 250");
    assert_rel(run.head_at(50.0), 12.1121, 1e-2, "x0(50), k(0) = 250");
}

#[test]
fn the_reference_reproduces_v8_the_failing_actuator() {
    // Spec 03 §10 V8: the spring breaks at t = 10, the damper fades over [20, 30].
    let run = Run::named("inchworm_failing_actuator");
    let reference = &run.reference;
    for (from, to, max, (lo, hi)) in [
        (0.0, 10.0, 0.0175, (245.5, 256.3)),
        (10.0, 20.0, 0.0158, (125.7, 256.0)),
        (20.0, 30.0, 0.0145, (64.5, 130.9)),
        (40.0, 50.0, 0.0162, (53.8, 57.3)),
    ] {
        let window = format!("[{from}, {to}]");
        assert_abs(
            max_error(reference, from, to).0,
            max,
            2e-3,
            &format!("max ‖e‖ on {window}"),
        );
        let (k_lo, k_hi) = gain_range(reference, from, to);
        assert_rel(k_lo, lo, 1e-2, &format!("min k on {window}"));
        assert_rel(k_hi, hi, 1e-2, &format!("max k on {window}"));
    }
    assert_rel(gain_at(reference, 50.0), 57.28, 1e-2, "k(50)");
    assert_rel(run.head_at(50.0), 12.083, 1e-2, "x0(50)");
    let summary = run.report.theory.adaptive.as_ref().expect("summary");
    assert_abs(
        summary.mimic_rms.expect("an inch-worm"),
        0.179,
        0.01,
        "RMS(u − u_mimic) on [40, 50]",
    );
}

#[test]
fn every_adaptive_scene_simulates_its_reference() {
    // The part 4: speeds within 2 %, gain ranges within 3 %, error
    // maxima within ±0.005; measured (the closing note) up to 8e-4, 1.9 %
    // (the failing actuator; 0.3 % elsewhere) and 1e-4, so the limits are
    // 2e-3, the 3 % and 1e-3.
    assert!(runs().len() >= 11, "scenes/adaptive lost files");
    for run in runs() {
        let (name, w) = (&run.name, &run.report);
        assert_rel(
            w.sim.mean_speed,
            w.theory.mean_speed,
            2e-3,
            &format!("{name}: speed"),
        );
        let (sim, reference) = (
            w.sim.adaptive.as_ref().expect("sim loop"),
            w.theory.adaptive.as_ref().expect("reference loop"),
        );
        for (k, end) in ["min", "max"].iter().enumerate() {
            let what = format!("{name}: {end} k over {:?}", sim.window);
            assert_rel(sim.gain_range[k], reference.gain_range[k], 3e-2, &what);
        }
        assert_abs(
            sim.max_error,
            reference.max_error,
            1e-3,
            &format!("{name}: max ‖e‖"),
        );
        assert_abs(
            sim.peak_error,
            reference.peak_error,
            1e-3,
            &format!("{name}: peak ‖e‖"),
        );
    }
}

#[test]
fn the_simulation_shows_v15_on_the_inch_worm() {
    let lambda = 0.02;
    // A1 at γ = 100 stays far outside the tube: per-period max ‖e‖ ≈ 0.154
    // at t = 10 and 0.107 at t = 50, 5λ and more.
    let sim = &Run::named("inchworm_a1_gamma100").sim;
    for (from, to) in [(8.0, 10.0), (48.0, 50.0)] {
        let (max, _) = max_error(sim, from, to);
        assert!(
            max > 5.0 * lambda,
            "A1, γ = 100: max ‖e‖ on [{from}, {to}] = {max}"
        );
    }
    // A2 at γ = 500 keeps k exactly constant once inside the strip.
    let sim = &Run::named("inchworm_a2_gamma500").sim;
    let last_out = (0..sim.t.len())
        .rev()
        .find(|&k| sim.error[k] >= lambda)
        .map_or(0.0, |k| sim.t[k]);
    assert!(
        last_out < 4.0,
        "A2, γ = 500: outside the strip until t = {last_out}"
    );
    let (lo, hi) = gain_range(sim, last_out + 1e-3, 50.0);
    assert_eq!(lo, hi, "A2, γ = 500: k after t = {last_out}");
    // Time outside the tube: t_d = 5 < A5 < A4 (δ = 0.2) < A4 (δ = 1).
    let shares: Vec<f64> = [
        "inchworm_a4_hold5",
        "inchworm_a5",
        "inchworm_a4",
        "inchworm_a4_delta1",
    ]
    .iter()
    .map(|name| {
        let run = Run::named(name);
        run.report
            .sim
            .adaptive
            .as_ref()
            .expect("loop")
            .outside_share
    })
    .collect();
    assert!(
        shares.windows(2).all(|p| p[0] < p[1]),
        "shares outside λ: {shares:?}"
    );
    // The ε trick: no time outside λ after t = 10, with either k(0).
    for name in ["inchworm_a5_inner", "inchworm_a5_inner_gain250"] {
        let (max, at) = max_error(&Run::named(name).sim, 10.0, 50.0);
        assert!(max < lambda, "{name}: ‖e‖ = {max} at t = {at}");
    }
}
