//! λ-tracking with adaptive gains (spec 03 §3–§4): the controller's
//! adaptors on hand-made errors, the exact reference of the closed loop
//! against spec 03 §10's V1 and V5–V8 (within the spec's own tolerances:
//! 1 % on k and positions, ±0.002 on error maxima), and the rapier
//! simulation against that reference and the book's V15 statements.

use std::sync::Arc;

use std::path::Path;
use std::sync::OnceLock;

use rayon::prelude::*;
use vermis::control::{AdaptiveGain, AdaptiveLaw, Adaptor, error_norm};
use vermis::report::WormReport;
use vermis::report::recorder::FeedbackView;
use vermis::scene::Scene;
use vermis::session::Session;
use vermis::time::Scheduled;

use crate::support::{assert_abs, assert_rel};

/// A shipped adaptive scene.
fn adaptive_scene(name: &str) -> Scene {
    let path = format!("scenes/adaptive/{name}.ron");
    Scene::load(std::path::Path::new(&path))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// One shipped adaptive scene, simulated beside its reference.
struct Run {
    name: String,
    report: WormReport,
    /// The simulation's loop at every sample (every 0.01).
    sim: LoopSamples,
    /// The reference's loop at every sample.
    reference: LoopSamples,
    /// Every sample (every 0.01).
    samples: Vec<Sample>,
    /// The hashes of its `report.json` and `trajectory.csv`
    /// ([`crate::golden`]).
    fingerprint: (u64, u64),
}

/// One side's loop at every sample: t, k, ‖e‖.
#[derive(Default)]
struct LoopSamples {
    t: Vec<f64>,
    gain: Vec<f64>,
    error: Vec<f64>,
}

impl LoopSamples {
    fn push(&mut self, t: f64, sample: Option<FeedbackView>) {
        let sample = sample.expect("a tracking loop");
        self.t.push(t);
        self.gain.push(sample.gain);
        self.error.push(error_norm(sample.errors));
    }
}

/// The points of both sides at one sample.
struct Sample {
    t: f64,
    /// The simulation's x_i.
    sim: Vec<f64>,
    /// The simulation's ẋ_i.
    sim_velocities: Vec<f64>,
    /// The reference's x_i.
    reference: Vec<f64>,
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
        let mut session = Session::new(crate::support::valid(scene));
        session
            .run_to_end()
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let (mut sim, mut reference) = (LoopSamples::default(), LoopSamples::default());
        for (t, sample) in session.recorder.worm(0) {
            sim.push(t, sample.feedback());
            reference.push(t, sample.theory_feedback());
        }
        let samples = session
            .recorder
            .worm(0)
            .map(|(t, s)| Sample {
                t,
                sim: s.positions().to_vec(),
                sim_velocities: s.velocities().to_vec(),
                reference: s.theory_positions().to_vec(),
            })
            .collect();
        Self {
            name: file.file_stem().expect("name").to_string_lossy().into(),
            report: session.report(1.0).worms.remove(0),
            sim,
            reference,
            samples,
            fingerprint: crate::golden::fingerprint(&session),
        }
    }

    fn named(name: &str) -> &'static Run {
        runs()
            .iter()
            .find(|r| r.name == name)
            .unwrap_or_else(|| panic!("no scene {name}"))
    }

    /// The sample at `t` (the first at or after it).
    fn at(&self, t: f64) -> &Sample {
        let k = self.samples.partition_point(|s| s.t < t - 1e-9);
        &self.samples[k.min(self.samples.len() - 1)]
    }

    /// The reference's x0 at `t`.
    fn head_at(&self, t: f64) -> f64 {
        self.at(t).reference[0]
    }

    /// Point i's mean speed over [from, to]: (sim, reference).
    fn speed(&self, i: usize, from: f64, to: f64) -> (f64, f64) {
        let (a, b) = (self.at(from), self.at(to));
        let span = b.t - a.t;
        (
            (b.sim[i] - a.sim[i]) / span,
            (b.reference[i] - a.reference[i]) / span,
        )
    }

    /// The simulation's lowest ẋ_i over [from, to).
    fn min_velocity(&self, i: usize, from: f64, to: f64) -> f64 {
        self.samples
            .iter()
            .filter(|s| s.t >= from && s.t < to)
            .map(|s| s.sim_velocities[i])
            .fold(f64::INFINITY, f64::min)
    }
}

/// k at the step nearest `t`.
fn gain_at(history: &LoopSamples, t: f64) -> f64 {
    let k = history.t.partition_point(|&s| s < t - 1e-9);
    history.gain[k.min(history.t.len() - 1)]
}

/// (max ‖e‖, its time) over [from, to].
fn max_error(history: &LoopSamples, from: f64, to: f64) -> (f64, f64) {
    (0..history.t.len())
        .filter(|&k| history.t[k] >= from && history.t[k] <= to)
        .map(|k| (history.error[k], history.t[k]))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// [min, max] of k over [from, to].
fn gain_range(history: &LoopSamples, from: f64, to: f64) -> (f64, f64) {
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
    // Without the spring (and the damper): −m l̈ − Γ sign(l̇) (Exercise
    // 4.3) spans ±3.7010; without the spring alone ±6.7509.
    for (damping, extreme) in [(0.0, 3.7010), (2.0 * std::f64::consts::PI, 6.7509)] {
        let failed = vermis::gait::MimicInput {
            stiffness: Scheduled::Constant(0.0),
            damping: Scheduled::Constant(damping),
            ..spec.mimic(&gait, &model).expect("an inch-worm")
        };
        let values: Vec<f64> = (1..2000).map(|k| failed.at(0, k as f64 * 1e-3)).collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), u| {
                (lo.min(*u), hi.max(*u))
            });
        assert_abs(lo, -extreme, 1e-3, &format!("min u_mimic, k00 = {damping}"));
        assert_abs(hi, extreme, 1e-3, &format!("max u_mimic, k00 = {damping}"));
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
        // The run's peak (folded in every step) lies in [0, 10].
        let summary = run.report.theory.adaptive.as_ref().expect("summary");
        let (max, at) = (summary.peak_error, summary.peak_error_at);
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
fn every_adaptive_scene_writes_its_golden_outputs() {
    let fingerprints = runs()
        .iter()
        .map(|r| (format!("scenes/adaptive/{}.ron", r.name), r.fingerprint));
    crate::golden::check("adaptive", fingerprints.collect());
}

#[test]
fn every_adaptive_scene_simulates_its_reference() {
    // Measured over the 26 scenes: speeds within 7.7e-4; gain ranges within
    // 1.9 % (the failing actuator, whose gain climbs steeply) and 0.76 %
    // elsewhere; max ‖e‖ within 1.5e-4 and its peak within 7.5e-4. The
    // limits are at most 3× those: 2e-3, 3 % and 2.2 %, 4.5e-4 and 1e-3.
    // Speeds are compared against the larger of the reference's and the
    // gait's kinematic speed: SLIDY's is near zero (−0.0052), where a
    // relative error means nothing.
    assert!(runs().len() >= 26, "scenes/adaptive lost files");
    for run in runs() {
        let (name, w) = (&run.name, &run.report);
        let scale = w.theory.mean_speed.abs().max(w.theory.kinematic_mean_speed);
        let speed_error = (w.sim.mean_speed - w.theory.mean_speed).abs() / scale;
        let (sim_speed, theory_speed) = (w.sim.mean_speed, w.theory.mean_speed);
        assert!(
            speed_error <= 2e-3,
            "{name}: speed {sim_speed} vs {theory_speed}"
        );
        let (sim, reference) = (
            w.sim.adaptive.as_ref().expect("sim loop"),
            w.theory.adaptive.as_ref().expect("reference loop"),
        );
        let gain_tolerance = match name.as_str() {
            "inchworm_failing_actuator" => 3e-2,
            _ => 2.2e-2,
        };
        for (k, end) in ["min", "max"].iter().enumerate() {
            let what = format!("{name}: {end} k over {:?}", sim.window);
            assert_rel(
                sim.gain_range[k],
                reference.gain_range[k],
                gain_tolerance,
                &what,
            );
        }
        assert_abs(
            sim.max_error,
            reference.max_error,
            4.5e-4,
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
    // (Samples every 0.01 from t = 10 on; every step over [40, 50].)
    for name in ["inchworm_a5_inner", "inchworm_a5_inner_gain250"] {
        let run = Run::named(name);
        let (max, at) = max_error(&run.sim, 10.0, 50.0);
        assert!(max < lambda, "{name}: ‖e‖ = {max} at t = {at}");
        let summary = run.report.sim.adaptive.as_ref().expect("summary");
        assert_eq!(summary.outside_share, 0.0, "{name}: outside λ on [40, 50]");
    }
}

#[test]
fn the_reference_reproduces_v9_the_three_point_worm() {
    // Spec 03 §10 V9: gait (4.15), ideal spikes, A5 from k(0) = 10.
    let run = Run::named("worm3_spikes");
    let reference = &run.reference;
    let (_, peak) = gain_range(reference, 0.0, 10.0);
    assert_rel(peak, 247.70, 1e-2, "peak k");
    for (t, k) in [(3.0, 247.7), (6.0, 183.6), (15.0, 122.6), (50.0, 135.39)] {
        assert_rel(gain_at(reference, t), k, 1e-2, &format!("k({t})"));
    }
    let (lo, hi) = gain_range(reference, 36.0, 50.0);
    assert_rel(lo, 114.0, 1e-2, "steady min k");
    assert_rel(hi, 135.4, 1e-2, "steady max k");
    let (max, at) = max_error(reference, 0.0, 50.0);
    assert_abs(max, 0.1674, 2e-3, "max ‖e‖");
    assert_abs(at, 0.64, 0.01, "its time");
    assert_abs(
        max_error(reference, 36.0, 50.0).0,
        0.0590,
        2e-3,
        "steady max ‖e‖",
    );
    for i in 0..3 {
        assert_rel(
            run.speed(i, 36.0, 48.0).1,
            0.2973,
            1e-2,
            &format!("speed of x{i}"),
        );
    }
    for (i, x) in [14.767, 13.758, 13.212].into_iter().enumerate() {
        assert_rel(run.at(50.0).reference[i], x, 1e-2, &format!("x{i}(50)"));
    }
    for (t, x) in [
        (3.0, 0.854),
        (6.0, 1.796),
        (9.0, 2.708),
        (30.0, 8.952),
        (48.0, 14.304),
    ] {
        assert_rel(run.head_at(t), x, 1e-2, &format!("x0({t})"));
    }
}

/// One V11 row: k at `times`, the head's speed over [5, 10], [15, 20],
/// [25, 30] and x0(30), from the reference, to the spec's 1 %.
fn check_v11_row(
    name: &str,
    times: &[f64],
    gains: &[f64],
    speeds: [f64; 3],
    x30: f64,
) -> &'static Run {
    let run = Run::named(name);
    for (t, k) in times.iter().zip(gains) {
        assert_rel(
            gain_at(&run.reference, *t),
            *k,
            1e-2,
            &format!("{name}: k({t})"),
        );
    }
    let windows = [(5.0, 10.0), (15.0, 20.0), (25.0, 30.0)];
    for ((from, to), v) in windows.into_iter().zip(speeds) {
        let what = format!("{name}: head speed over [{from}, {to}]");
        assert_rel(run.speed(0, from, to).1, v, 1e-2, &what);
    }
    assert_rel(run.head_at(30.0), x30, 1e-2, &format!("{name}: x0(30)"));
    run
}

#[test]
fn the_reference_reproduces_v11_the_four_point_worm() {
    // Spec 03 §10 V11 (T = 5, ε = 0.25 assumed, A5 with t_d = 2).
    let times = [1.0, 2.0, 5.0, 10.0, 20.0, 30.0];
    let gaits = [
        (
            "worm4_gait1",
            [86.6, 233.8, 287.7, 190.3, 163.1, 163.2],
            [0.1166, 0.1073, 0.1074],
            3.221,
        ),
        (
            "worm4_gait2",
            [96.6, 199.8, 174.8, 104.7, 114.6, 117.8],
            [0.0864, 0.0849, 0.0851],
            2.552,
        ),
        (
            "worm4_gait3",
            [75.6, 178.0, 222.7, 134.0, 139.3, 129.6],
            [0.0459, 0.0425, 0.0431],
            1.315,
        ),
    ];
    for (name, gains, speeds, x30) in gaits {
        check_v11_row(name, &times, &gains, speeds, x30);
    }
    let shifts = [
        (
            "worm4_gear_shift1",
            [190.3, 115.3, 122.9],
            [0.1166, 0.0865, 0.0445],
            2.420,
        ),
        (
            "worm4_gear_shift2",
            [190.3, 147.9, 191.7],
            [0.1166, 0.0861, 0.0460],
            2.415,
        ),
    ];
    for (name, gains, speeds, x30) in shifts {
        let run = check_v11_row(name, &times[3..], &gains, speeds, x30);
        let gears = run
            .report
            .theory
            .control
            .as_ref()
            .expect("a schedule")
            .gears();
        assert_eq!(gears, "112233", "{name}: gears");
    }
}

#[test]
fn the_exact_coulomb_law_reproduces_v12_where_the_smoothing_does_not_decide() {
    // Spec 03 §10 V12 (tanh smoothing, A ε_v = 10) against the exact law.
    // 4.8, 4.9 and 4.13 agree within the spec's 1 %; 4.7 (F0+ = 0) does not:
    // the smoothed stiction lets the worm slip back until t ≈ 15, the exact
    // one only at the start, so the head is 0.47 further at t = 15 (the
    // README gives both).
    let head = |name: &str, t: f64| Run::named(name).head_at(t);
    for (name, x) in [
        ("worm3_sticky_4_8", [4.042, 8.507, 14.329]),
        ("worm3_slidy_4_9", [-0.107, -0.180, -0.405]),
    ] {
        for (t, x) in [15.0, 30.0, 50.0].into_iter().zip(x) {
            assert_rel(head(name, t), x, 1e-2, &format!("{name}: x0({t})"));
        }
    }
    let run = Run::named("worm3_couly_4_13");
    assert_rel(
        run.speed(0, 15.0, 30.0).1,
        -0.158,
        1e-2,
        "4.13: speed on the weak ground",
    );
    assert_rel(
        run.speed(0, 30.0, 42.0).1,
        0.2951,
        1e-2,
        "4.13: speed after it",
    );
    assert_rel(run.head_at(30.0), 1.653, 1e-2, "4.13: x0(30)");
    assert_rel(run.head_at(50.0), 7.419, 1e-2, "4.13: x0(50)");
    let (lo, hi) = gain_range(&run.reference, 36.0, 50.0);
    assert_rel(lo, 121.2, 1e-2, "4.13: min k on [36, 50]");
    assert_rel(hi, 147.3, 1e-2, "4.13: max k on [36, 50]");
    // 4.7: the same steady state, a smaller early slip than the spec's.
    let run = Run::named("worm3_sticky_4_7");
    assert_rel(
        run.speed(0, 36.0, 48.0).1,
        0.2978,
        1e-2,
        "4.7: steady speed",
    );
    let (lo, hi) = gain_range(&run.reference, 36.0, 50.0);
    assert_rel(lo, 114.0, 1e-2, "4.7: min k on [36, 50]");
    assert_rel(hi, 135.4, 1e-2, "4.7: max k on [36, 50]");
    assert_abs(
        head("worm3_sticky_4_7", 15.0) - 3.604,
        0.48,
        0.02,
        "4.7: x0(15) beyond the spec's",
    );
}

#[test]
fn the_simulation_shows_v15_on_broken_spikes_ground_and_gears() {
    // A broken middle spike slows the worm and gives negative v1; it
    // recovers after the repair (speed 0.297 before and after).
    let run = Run::named("worm3_accident1");
    let intact = Run::named("worm3_spikes").speed(0, 15.0, 24.0).0;
    let broken = run.speed(0, 15.0, 24.0).0;
    assert!(
        broken < 0.6 * intact,
        "speed with a broken spike {broken} vs {intact}"
    );
    let v1 = run.min_velocity(1, 15.0, 25.0);
    assert!(v1 < -0.5, "v1 while broken: {v1}");
    assert_rel(
        run.speed(0, 27.0, 48.0).0,
        0.2972,
        1e-2,
        "speed after the repair",
    );
    // Two broken spikes stop the head, and every point over [36, 48].
    let run = Run::named("worm3_accident2");
    assert!(
        run.speed(0, 27.0, 48.0).0.abs() < 1e-3,
        "the head after t = 25"
    );
    for i in 0..3 {
        let v = run.speed(i, 36.0, 48.0).0;
        assert!(v.abs() < 1e-3, "point {i} over [36, 48]: {v}");
    }
    // SLIDY does not locomote; COULY (14, 3, 0, 1) runs backward; COULY
    // (16, 3, 5, 1) behaves like SPIKY (within 2 % of its speed).
    let speed = |name: &str| Run::named(name).report.sim.mean_speed;
    let spiky = speed("worm3_spikes");
    assert!(speed("worm3_slidy_4_9").abs() < 0.02 * spiky, "SLIDY");
    assert!(speed("worm3_couly_4_10") < -0.1, "COULY (14, 3, 0, 1)");
    assert_rel(
        speed("worm3_couly_4_12"),
        spiky,
        2e-2,
        "COULY (16, 3, 5, 1) vs SPIKY",
    );
    // The 4-point worm's speed falls as a grows.
    let speeds: Vec<f64> = ["worm4_gait1", "worm4_gait2", "worm4_gait3"]
        .iter()
        .map(|name| speed(name))
        .collect();
    assert!(
        speeds.windows(2).all(|p| p[0] > p[1]),
        "speeds by a: {speeds:?}"
    );
    // On the hill gear shift the speeds stay (3.5 %) and k grows.
    let (flat, hill) = (
        Run::named("worm4_gear_shift1"),
        Run::named("worm4_gear_shift2"),
    );
    for (from, to) in [(15.0, 20.0), (25.0, 30.0)] {
        let what = format!("hill speed over [{from}, {to}]");
        assert_rel(
            hill.speed(0, from, to).0,
            flat.speed(0, from, to).0,
            3.5e-2,
            &what,
        );
        let (flat_k, hill_k) = (
            gain_range(&flat.sim, from, to),
            gain_range(&hill.sim, from, to),
        );
        assert!(
            hill_k.1 > flat_k.1 * 1.2,
            "k over [{from}, {to}]: {hill_k:?} vs {flat_k:?}"
        );
    }
}
