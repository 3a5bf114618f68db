//! The book item by item (docs/src/book.md): the steady speed that is the
//! book's v∞, the items whose scenes were missing, the loose items pinned
//! at their measured values, the printed numbers Vermis disagrees with,
//! and the page itself (every scene and test it names exists).

use std::collections::BTreeSet;
use std::path::Path;

use vermis::report::WormReport;
use vermis::report::steady::steady;
use vermis::scene::Scene;
use vermis::session::Session;

use crate::physics::{run, scene};
use crate::support::{Edit, assert_abs, assert_rel};

/// The first worm's report of a shipped scene, its text edited by `edits`.
fn shipped(file: &str, edits: &[(&str, &str)]) -> WormReport {
    let text = std::fs::read_to_string(file).expect("a shipped scene");
    let text = edits.iter().fold(text, |t, (from, to)| t.edit(from, to));
    run(scene(&text)).worms.remove(0)
}

/// The steady speeds (sim, theory) of a report, both required.
fn steady_speeds(w: &WormReport) -> (f64, f64) {
    let sim = w.sim.steady_speed.expect("the simulation is steady");
    let theory = w.theory.steady_speed.expect("the theory is steady");
    (sim, theory)
}

#[test]
fn the_steady_window_leaves_a_decaying_transient_out() {
    // v_k = 1 − e^{−k}, k = 0..11: only k = 10, 11 lie within 1e-4 of the
    // last (e^{−9} − e^{−11} = 1.07e-4 does not).
    let moves: Vec<f64> = (0..12).map(|k| 1.0 - (-(k as f64)).exp()).collect();
    let s = steady(&moves, 0, 1.0, 1.0, 1e-6).expect("steady");
    assert_eq!(s.window, [11.0, 13.0]);
    let expected = 1.0 - ((-10.0f64).exp() + (-11.0f64).exp()) / 2.0;
    assert!((s.speed - expected).abs() < 1e-15, "{}", s.speed);
    // One agreeing period is no steady state; counted repeats are periods.
    assert_eq!(steady(&[1.0, 2.0], 0, 0.0, 1.0, 1e-6), None);
    let s = steady(&[1.0, 2.0], 3, 0.0, 0.5, 1e-6).expect("steady");
    assert_eq!((s.window, s.speed), ([0.5, 2.5], 4.0));
}

#[test]
fn example_3_17_steady_speed_is_the_books_0_816() {
    // Measured: steady 0.816505 (sim) and 0.816540 (theory) over [16, 24];
    // the mean over all periods after the first is 0.7888, the transient's.
    let w = shipped("scenes/stoky_example_3_17.ron", &[]);
    let (sim, theory) = steady_speeds(&w);
    let [t0, t1] = w.sim.steady_window.expect("a window");
    assert!(t0 >= 10.0 && t1 == 24.0, "window [{t0}, {t1}]");
    assert_abs(theory, 0.81654, 2e-5, "Vermis's theory");
    assert_rel(sim, theory, 1.5e-4, "simulation against theory");
    // The book's ≈ 0.816 to its printed digits (one unit of the last).
    assert_abs(sim, 0.816, 1e-3, "the book's v∞");
    assert!(w.sim.mean_speed < 0.8, "mean_speed keeps the transient");
}

#[test]
fn examples_3_15_and_3_16_steady_speeds_are_the_books() {
    // Measured over 24 s (sim / theory): 0.492325 / 0.492351 (n = 1),
    // 0.867365 / 0.867397 (n = 2); the book prints ≈ 0.492 and ≈ 0.867.
    for (file, book, theory_measured) in [
        ("scenes/stoky_n1.ron", 0.492, 0.492351),
        ("scenes/stoky_n2.ron", 0.867, 0.867397),
    ] {
        let w = shipped(file, &[("duration: 40.0", "duration: 24.0")]);
        let (sim, theory) = steady_speeds(&w);
        eprintln!("{file}: steady {sim} (sim), {theory} (theory)");
        assert_abs(theory, theory_measured, 2e-5, file);
        assert_rel(sim, theory, 1.5e-4, file);
        assert_abs(sim, book, 1e-3, file);
    }
}

#[test]
fn fig_3_20_steady_speed_falls_monotonically_with_k_plus_over_k_minus() {
    // Example 3.15's worm, k− = 2, dt = 2e-3, 14 s. Measured theory steady
    // speeds for k+/k− = 0.1 … 1: 0.492316, 0.371119, 0.287308, 0.170548,
    // 0.088786, 0.026330, 0; the simulation within 1.2e-4 of them.
    let measured = [
        (0.1, 0.492316),
        (0.2, 0.371119),
        (0.3, 0.287308),
        (0.5, 0.170548),
        (0.7, 0.088786),
        (0.9, 0.026330),
        (1.0, 0.0),
    ];
    let at = |ratio: f64| {
        let forward = format!("forward: {}", 2.0 * ratio);
        let edits = [
            ("forward: 0.2", forward.as_str()),
            (
                "duration: 40.0,",
                "duration: 14.0, physics: (dt: 0.002), output: (record: Summary),",
            ),
        ];
        shipped("scenes/stoky_n1.ron", &edits)
    };
    let mut previous = f64::INFINITY;
    for (ratio, theory_measured) in measured {
        let w = at(ratio);
        let (sim, theory) = steady_speeds(&w);
        let what = format!("k+/k− = {ratio}");
        assert_abs(theory, theory_measured, 1e-5, &what);
        assert!(
            (sim - theory).abs() <= 4e-4 * theory + 1e-12,
            "{what}: {sim}"
        );
        assert!(sim < previous, "{what}: {sim} after {previous}");
        previous = sim;
    }
    // k+ = 0 approaches its limit slowly (0.7769 in the 29th period): by
    // the rule it is not steady after 14 s, its mean already above 0.1's.
    let w = at(0.0);
    assert_eq!(w.sim.steady_speed, None);
    assert!(
        w.sim.mean_speed > measured[0].1 + 0.1,
        "{}",
        w.sim.mean_speed
    );
}

/// Each interval of `session`'s head speed above `tol` (skids, mode a):
/// (start, end, largest speed).
fn skids(session: &Session, tol: f64) -> Vec<(f64, f64, f64)> {
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    let mut skidding = false;
    for (t, s) in session.recorder.worm(0) {
        let v = s.velocities()[0];
        match (skidding, v > tol) {
            (false, true) => out.push((t, t, v)),
            (true, true) => {
                let last = out.last_mut().expect("a skid");
                last.2 = last.2.max(v);
                last.1 = t;
            }
            _ => {}
        }
        skidding = v > tol;
    }
    out
}

#[test]
fn example_2_7_skids_and_rests_as_the_event_driven_solution() {
    // Reference (an event-driven solution of the book's equation): skids on
    // (4.3416, 4.9162) and (5.0133, 5.5219) with largest w 0.1887, 0.1681;
    // rests from 4.2230 after a largest w of 0.2204. Measured skids
    // (1 ms samples): …, (4.343, 4.917, 0.1886), (5.014, 5.522, 0.1680).
    let text = std::fs::read_to_string("scenes/example_2_7.ron").expect("scene");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    let skids = skids(&session, 1e-6);
    assert_eq!(skids.len(), 6, "{skids:?}");
    // The first skid outlasts σ̃'s sign change at √π; the second starts at √(2π).
    assert!(skids[0].1 > std::f64::consts::PI.sqrt() + 0.4, "{skids:?}");
    assert_abs(
        skids[1].0,
        (2.0 * std::f64::consts::PI).sqrt(),
        3e-3,
        "√(2π)",
    );
    let reference = [
        (3.5449, 4.2230, 0.2204),
        (4.3416, 4.9162, 0.1887),
        (5.0133, 5.5219, 0.1681),
    ];
    for (&(from, to, top), reference) in skids[2..5].iter().zip(reference) {
        assert_abs(from, reference.0, 3e-3, "skid start");
        assert_abs(to, reference.1, 3e-3, "skid end");
        assert_abs(top, reference.2, 3e-4, "largest w");
    }
    assert!(session.report(1.0).worms[0].relative_error < 1.3e-3);
}

#[test]
fn fig_2_16_drag_slows_the_skid_towards_the_kinematic_speed_and_fig_2_17_skids_on() {
    // Measured steady speeds (sim / theory): k0 = 0: 0.785393 / 0.785399,
    // 1: 0.674103 / 0.674068, π: 0.579023 / 0.578898, 2π: 0.533165 /
    // 0.533012, 10: 0.515675 / 0.515541. Every one skids in every period.
    let series = [
        ("scenes/two_point_skidding.ron", 0.785399),
        ("scenes/fig_2_16_drag_1.ron", 0.674068),
        ("scenes/fig_2_16_drag_pi.ron", 0.578898),
        ("scenes/fig_2_16_drag_2pi.ron", 0.533012),
        ("scenes/fig_2_16_drag_10.ron", 0.515541),
    ];
    let mut previous = f64::INFINITY;
    for (file, theory_measured) in series {
        let w = shipped(file, &[]);
        let (sim, theory) = steady_speeds(&w);
        assert_abs(theory, theory_measured, 1e-5, file);
        assert_rel(sim, theory, 8.5e-4, file);
        assert!(sim < previous && sim > 0.5, "{file}: {sim}");
        assert!(w.theory.sigma_min < 0.0 && w.sim.skid_fraction > 0.2);
        previous = sim;
    }
    // Fig. 2.17: pushed downhill by Γ* = −4 with k0 = π, the worm skids for
    // good at −Γ*/k0 = 4/π (measured 1.273227, 1.3e-5 below it).
    let w = shipped("scenes/fig_2_17_downhill.ron", &[]);
    let (sim, theory) = steady_speeds(&w);
    assert_rel(sim, 4.0 / std::f64::consts::PI, 3e-5, "terminal speed");
    assert_rel(sim, theory, 3e-5, "against theory");
    assert!(w.sim.skid_fraction > 0.95, "{}", w.sim.skid_fraction);
}

#[test]
fn appendix_e_programs_1_and_2_reproduce_their_listings() {
    // Program 1: k0 = 5, Γ = Γ0/3 skids; the listing's 0.82264. Measured
    // 0.822802 (sim), 0.822643 (theory); Γ0 of (2.49) 7.8947, the
    // listing's 201 samples 7.84634.
    let w = shipped("scenes/appendix_e_program_1.ron", &[]);
    assert_abs(w.theory.mean_speed, 0.82264, 1e-5, "Program 1 theory");
    assert_rel(w.sim.mean_speed, w.theory.mean_speed, 5.8e-4, "Program 1");
    assert_abs(
        w.theory.no_skid_load,
        0.8 * std::f64::consts::PI.powi(2),
        1e-3,
        "Γ0",
    );
    assert!(w.sim.skid_fraction > 0.1);
    // Program 2: X(3.5) of its listing, from x_i(0) = −i.
    let text = std::fs::read_to_string("scenes/appendix_e_program_2.ron").expect("scene");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    let (_, at) = (session.recorder.worm(0))
        .find(|(t, _)| (t - 3.5).abs() < 1e-9)
        .expect("a sample at 3.5");
    let listing = [5.0, 2.0, -0.5, -3.5, -6.5, -10.0].map(|x| x / 3.0);
    for (x, expected) in at.positions().iter().zip(listing) {
        assert_abs(*x, expected, 1e-9, "X(3.5)");
    }
    assert_abs(
        session.report(1.0).worms[0].sim.mean_speed,
        0.5,
        1e-9,
        "0.5",
    );
}

#[test]
fn example_2_19_no_skid_maximal_speeds_are_the_printed_ones_over_sqrt_2() {
    // Γ = 2, ε = 0.2, k0 = 0: skid-free iff ω² ≤ 4Γ/(3 m l0 ε) (gait 1) or
    // 8Γ/(3 m l0 ε) (gait 2), so v̄max = (2/π)√(Γ l0 ε/(3m)) = 0.232465 and
    // (1/π)√(2Γ l0 ε/(3m)) = 0.164375; the book prints √2 times these,
    // 0.3287 and 0.2325. Measured at 0.999 of the largest ω: no skid,
    // speeds 0.232232 and 0.164211; at the printed speeds' ω: σ_min = −2,
    // skidding 37 % and 36 % of the time, speeds 0.3569 and 0.2525.
    let derived = |a: usize| {
        let (gamma, eps): (f64, f64) = (2.0, 0.2);
        let (k, n) = if a == 1 { (2.0, 3.0) } else { (1.0, 1.5) };
        k / std::f64::consts::PI * (gamma * eps / n).sqrt()
    };
    for (a, printed) in [(1, 0.3287), (2, 0.2325)] {
        let file = format!("scenes/gait_n3_a{a}.ron");
        let load = if a == 1 {
            "load: 8.8827"
        } else {
            "load: 4.4413"
        };
        // The period that makes `speed` the kinematic one: a stroke of ε l0
        // per point and period for gait 2, two for gait 1.
        let strokes = if a == 1 { 2.0 } else { 1.0 };
        for (speed, skid_free) in [(derived(a) * 0.999, true), (printed, false)] {
            let period = format!("period: {}", strokes * 0.2 / speed);
            let w = shipped(&file, &[(load, "load: 2.0"), ("period: 1.0", &period)]);
            let what = format!("gait {a} at v̄ = {speed}");
            assert_rel(w.theory.kinematic_mean_speed, speed, 1e-8, &what);
            if skid_free {
                assert!(
                    w.theory.sigma_min >= 0.0,
                    "{what}: σ_min {}",
                    w.theory.sigma_min
                );
                assert_eq!(w.sim.skid_fraction, 0.0, "{what}");
                assert_rel(w.sim.mean_speed, speed, 1e-5, &what);
            } else {
                assert_abs(w.theory.sigma_min, -2.0, 1e-2, &what);
                assert!(w.sim.skid_fraction > 0.3, "{what}: {}", w.sim.skid_fraction);
                assert!(
                    w.sim.mean_speed > speed * 1.05,
                    "{what}: {}",
                    w.sim.mean_speed
                );
            }
        }
        assert_rel(printed / derived(a), 2f64.sqrt(), 5e-4, "the printed √2");
    }
}

#[test]
fn examples_2_15_and_2_32_move_at_their_measured_speeds() {
    // Example 2.15: the book's 1.06; measured 1.0590170 (sim), 1.0590172
    // (theory). Example 2.32: the book reads 0.09 off its figure; measured
    // 0.0850134 (sim), 0.0850135 (theory).
    let w = shipped("scenes/harmonic_n5_spikes_134.ron", &[]);
    assert_abs(w.theory.mean_speed, 1.0590172, 1e-6, "Example 2.15 theory");
    assert_rel(w.sim.mean_speed, w.theory.mean_speed, 6e-7, "Example 2.15");
    assert_abs(w.theory.mean_speed, 1.06, 1e-3, "the book's 1.06");
    let w = shipped("scenes/soliton_2_32.ron", &[]);
    assert_abs(w.theory.mean_speed, 0.0850135, 1e-6, "Example 2.32 theory");
    assert_rel(
        w.sim.mean_speed,
        w.theory.mean_speed,
        4.5e-6,
        "Example 2.32",
    );
    assert_abs(
        w.theory.mean_speed,
        0.09,
        5e-3,
        "the book's 0.09, one digit",
    );
}

#[test]
fn the_rest_band_2_66_at_l1_other_than_l0_has_the_sign_of_the_spike_forces() {
    // A tension u_1 = 1.5 Γ pulls the tail forward until the spring's
    // c (l1 − l0) < 0 brings μ_1 = u_1 + c (l1 − l0) back into |μ_1| ≤ Γ:
    // the worm then rests at l1 < l0 with λ_0 = Γ + μ_1, λ_1 = Γ − μ_1.
    // The printed band |u_1 − c (l1 − l0)| ≤ Γ would have it move on.
    // A weak damper (0.5) lets the tail overshoot into the band; it rests
    // from t ≈ 1.2 at l1 = 0.9101, μ_1 = 0.6128 (measured). Inside the
    // band the head creeps back 4e-7 per unit time, the ratchet's round-off.
    let (gamma, u1, c) = (1.0, 1.5, 9.87);
    let text = format!(
        "(name: \"hold\", duration: 3.0, worms: [(name: \"hold\", points: 2, mass: 1.0,
          rest_length: 1.0, load: {gamma},
          drive: ViscoElastic(stiffness: {c}, damping: 0.5,
            input: Links([Sine(mean: {u1}, amplitude: 0.0, period: 1.0)])))])"
    );
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    let samples: Vec<_> = session
        .recorder
        .worm(0)
        .filter(|(t, _)| *t >= 2.0)
        .collect();
    let (_, first) = samples[0];
    let (_, last) = samples[samples.len() - 1];
    let l1 = last.positions()[0] - last.positions()[1];
    let stretch = c * (l1 - 1.0);
    assert!(l1 < 1.0 - 0.05, "the tail moved up: l1 = {l1}");
    for (p, q) in first.positions().iter().zip(last.positions()) {
        assert_abs(*q, *p, 1e-6, "at rest from t = 2");
    }
    assert!(
        (u1 + stretch).abs() <= gamma + 1e-9,
        "derived band: {}",
        u1 + stretch
    );
    assert!(
        (u1 - stretch).abs() > gamma,
        "the printed band would not hold"
    );
    let [lambda0, lambda1] = [last.spike_forces()[0], last.spike_forces()[1]];
    assert_abs(lambda0, gamma + u1 + stretch, 1e-6, "λ_0");
    assert_abs(lambda1, gamma - u1 - stretch, 1e-6, "λ_1");
    assert!(lambda1 > 0.3, "both spikes hold: λ_1 = {lambda1}");
}

#[test]
fn example_3_8s_printed_peaks_are_the_exact_ones_plus_half_the_sliding_friction() {
    // The book smooths the forward sliding friction F+ = 2.5 as
    // −F+ · ½ (1 + tanh(A v)): −F+/2 on a resting point, which its spike
    // holds too. Measured peaks (1 ms samples): λ_0 6.4791, λ_1 6.1756;
    // plus 1.25: 7.7291 and 7.4256 against the printed 7.7341 and 7.4276.
    let text = std::fs::read_to_string("scenes/inchworm_spikes_sliding.ron")
        .expect("scene")
        .edit(
            "duration: 8.0,",
            "duration: 8.0, output: (sample_every: 0.001),",
        );
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    let peak = |i: usize| {
        (session.recorder.worm(0))
            .map(|(_, s)| s.spike_forces()[i])
            .fold(0.0, f64::max)
    };
    for (i, printed) in [(0, 7.7341), (1, 7.4276)] {
        eprintln!("λ_{i}: peak {}", peak(i));
        assert_rel(peak(i) + 2.5 / 2.0, printed, 2e-3, &format!("λ_{i} + F+/2"));
    }
}

#[test]
fn the_stoky_power_is_not_the_books_one_half_minus_k() {
    // Example 3.15: k0 = 1.1, a0 = π/4, k = 0.40909. The book's p̄a = ½ − k
    // gives 2 k0 a0² (½ − k) = 0.12337; averaging with w̄∞ < 1 gives 0.26631,
    // which the simulation's periodic state delivers (measured 0.26617).
    use vermis::theory::stoky;
    let k = stoky::anisotropy(2.0, 0.2);
    let a0 = std::f64::consts::FRAC_PI_4;
    let books = 2.0 * 1.1 * a0 * a0 * (0.5 - k);
    assert_abs(books, 0.12337, 5e-6, "the book's formula");
    let derived = stoky::asymptotic_actuator_power(k, 1.1, a0);
    assert_abs(derived, 0.26631, 5e-6, "the consistent average");
    // The report's ⟨P_a⟩ is over [1, D]: the work over [20, 30] is the
    // difference of two runs' (the periodic state starts by t ≈ 13).
    let work = |duration: f64| {
        let text = std::fs::read_to_string("scenes/stoky_n1.ron")
            .expect("scene")
            .edit(
                "duration: 40.0,",
                &format!("duration: {duration}, output: (record: Summary),"),
            );
        let w = run(scene(&text)).worms.remove(0);
        w.sim.power.actuator * (duration - 1.0)
    };
    let periodic = (work(30.0) - work(20.0)) / 10.0;
    eprintln!("⟨P_a⟩ over [20, 30]: {periodic}");
    assert_rel(periodic, derived, 1.6e-3, "the simulation's periodic state");
    assert!(periodic > 2.0 * books);
}

/// Every `` `name` `` in a markdown text that looks like a scene file or a
/// test, `module::function`.
fn named(markdown: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let (mut scenes, mut tests) = (BTreeSet::new(), BTreeSet::new());
    for code in markdown.split('`').skip(1).step_by(2) {
        for word in code.split_whitespace() {
            let word = word.trim_matches(|c: char| !(c.is_alphanumeric() || "_/.:".contains(c)));
            if word.ends_with(".ron") {
                scenes.insert(word.trim_start_matches("scenes/").to_string());
            } else if let Some((module, function)) = word.split_once("::")
                && !module.is_empty()
                && module
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit())
                && function
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit())
            {
                tests.insert(word.to_string());
            }
        }
    }
    (scenes, tests)
}

#[test]
fn the_book_page_names_only_scenes_and_tests_that_exist() {
    let page = std::fs::read_to_string("docs/src/book.md").expect("the page");
    let (scenes, tests) = named(&page);
    assert!(
        scenes.len() >= 40 && tests.len() >= 40,
        "{scenes:?} {tests:?}"
    );
    for file in &scenes {
        assert!(Path::new("scenes").join(file).is_file(), "no scene {file}");
        Scene::load(&Path::new("scenes").join(file)).unwrap_or_else(|e| panic!("{e}"));
    }
    for test in &tests {
        let (module, function) = test.split_once("::").expect("module::function");
        let source = std::fs::read_to_string(format!("tests/acceptance/{module}.rs"))
            .unwrap_or_else(|_| panic!("{test}: no module tests/acceptance/{module}.rs"));
        let defined = source
            .split("#[test]")
            .skip(1)
            .any(|after| after.trim_start().starts_with(&format!("fn {function}()")));
        assert!(defined, "{test}: no #[test] fn {function} in {module}.rs");
    }
}
