//! Strain-wave worms (spec 02 §1): the continuum theory against the book's
//! closed forms and examples, the discrete theory against the continuum, and
//! the rapier earthworm against both.

use std::f64::consts::PI;
use std::sync::Arc;

use vermis::gait::{Profile, Soliton, Wave};
use vermis::theory::CentralEquation;
use vermis::theory::continuum::{Continuum, SpikeSet};

use crate::physics::{run, scene};
use crate::support::{assert_abs, assert_rel, worm};

/// A body of length 1 in `cells` cells with the wave of spec 02 §1.7 (κ = 1.5π, ω = π).
fn wave(amplitude: f64, direction: Wave, profile: Profile, cells: usize) -> Soliton {
    Soliton {
        profile,
        amplitude,
        wave_number: 1.5 * PI,
        omega: PI,
        direction,
        reflect: false,
        cells,
        cell_length: 1.0 / cells as f64,
    }
}

/// The book's head speeds for the sin² soliton on K = [0, l0] (spec 02 §1.6),
/// written out case by case, with h(a, b, φ) = 1 on (a, b].
fn closed_form_head_speed(w: &Soliton, t: f64) -> f64 {
    let (eps, c, kl) = (
        w.amplitude,
        w.phase_speed(),
        w.wave_number * w.body_length(),
    );
    let phi = w.omega * t;
    let h = |a: f64, b: f64| if phi > a && phi <= b { 1.0 } else { 0.0 };
    let (s2, c2) = (|x: f64| x.sin().powi(2), |x: f64| x.cos().powi(2));
    match (w.direction, eps > 0.0) {
        (Wave::HeadToTail, true) => eps * c * s2(phi) * h(0.0, PI),
        (Wave::HeadToTail, false) => {
            -eps * c
                * (c2(phi) * h(PI / 2.0, PI)
                    + h(PI, kl + PI / 2.0)
                    + s2(kl - phi) * h(kl + PI / 2.0, kl + PI))
        }
        (Wave::TailToHead, true) => {
            eps * c
                * (s2(phi) * h(0.0, PI / 2.0)
                    + h(PI / 2.0, kl)
                    + c2(kl - phi) * h(kl, kl + PI / 2.0))
        }
        (Wave::TailToHead, false) => -eps * c * s2(kl - phi) * h(kl, kl + PI),
    }
}

/// The book's mean speeds per run for the same four cases.
fn closed_form_mean_speed(w: &Soliton) -> f64 {
    let (eps, c, kl) = (
        w.amplitude.abs(),
        w.phase_speed(),
        w.wave_number * w.body_length(),
    );
    match (w.direction, w.amplitude > 0.0) {
        (Wave::HeadToTail, true) | (Wave::TailToHead, false) => 0.5 * eps * c * PI / (kl + PI),
        _ => eps * c * kl / (kl + PI),
    }
}

#[test]
fn the_four_sin_squared_cases_match_the_book_on_the_dense_spike_set() {
    for direction in [Wave::HeadToTail, Wave::TailToHead] {
        for amplitude in [0.25, -0.25] {
            for wave_number in [1.5 * PI, 2.5 * PI] {
                let w = Soliton {
                    wave_number,
                    ..wave(amplitude, direction, Profile::SinSquared, 8)
                };
                let theory = Continuum::new(&w, SpikeSet::Dense);
                let case = format!("{direction:?}, ε̂ = {amplitude}, κ = {wave_number:.4}");
                for k in 0..500 {
                    let t = w.run_time() * (k as f64 + 0.37) / 500.0;
                    let expected = closed_form_head_speed(&w, t);
                    assert_abs(
                        theory.head_speed(t),
                        expected,
                        1e-12,
                        &format!("V0 {case} t = {t}"),
                    );
                }
                assert_rel(theory.mean_speed(), closed_form_mean_speed(&w), 1e-6, &case);
            }
        }
    }
}

#[test]
fn example_2_31_moves_at_the_closed_form_tenth() {
    let w = wave(-0.25, Wave::HeadToTail, Profile::SinSquared, 8);
    let p = Continuum::new(&w, SpikeSet::Dense).predict(vermis::theory::continuum::Medium {
        density: 1.0,
        drag: 0.0,
        load: 0.0,
    });
    assert_rel(p.mean_speed, 0.1, 1e-6, "v̄ of Example 2.31");
    // Spec 02 §1.7 [D]: max V0 = |ε̂| c, W0 ∈ [0, 0.1408], σ ≥ 0 iff Γ ≥ 0.471.
    assert_rel(p.peak_head_speed, 0.25 * 2.0 / 3.0, 1e-9, "max V0");
    assert_abs(p.com_speed_range.0, 0.0, 1e-9, "min W0");
    assert_abs(p.com_speed_range.1, 0.1408, 5e-5, "max W0");
    assert_abs(p.load_needed, 0.471, 5e-4, "load needed for σ ≥ 0");
}

#[test]
fn example_2_33_three_spikes_and_a_reflected_wave() {
    let w = Soliton {
        reflect: true,
        ..wave(-0.25, Wave::HeadToTail, Profile::SinSquared, 4)
    };
    assert_rel(
        w.run_time(),
        4.0,
        1e-12,
        "the run lasts T = 4 (spec 02 §1.7)",
    );
    let spikes = SpikeSet::Points(vec![0.0, 0.25, 0.75]);
    let speed = Continuum::new(&w, spikes.clone()).mean_speed();
    assert_abs(speed, 0.06851, 1e-4, "v̄ of Example 2.33");
    // Without the reflection, over its own run of 2.5: 0.0548 (spec 02 §1.7).
    let incident = wave(-0.25, Wave::HeadToTail, Profile::SinSquared, 4);
    assert_abs(
        Continuum::new(&incident, spikes).mean_speed(),
        0.0548,
        1e-4,
        "incident only",
    );
}

/// Mean speed of the dense spike set for each direction and sign.
fn dense_speed(profile: Profile, direction: Wave, amplitude: f64) -> f64 {
    let w = wave(amplitude, direction, profile, 8);
    Continuum::new(&w, SpikeSet::Dense).mean_speed()
}

#[test]
fn theorem_4_and_the_observation_hold_for_two_profiles() {
    for profile in [Profile::SinSquared, Profile::Quartic] {
        let (h2t, t2h) = (Wave::HeadToTail, Wave::TailToHead);
        // Theorem 4: ±Π in opposite directions give the same mean speed.
        let contraction_down = dense_speed(profile, h2t, -0.25);
        assert_rel(
            contraction_down,
            dense_speed(profile, t2h, 0.25),
            1e-12,
            "Theorem 4 (a)",
        );
        let extension_down = dense_speed(profile, h2t, 0.25);
        assert_rel(
            extension_down,
            dense_speed(profile, t2h, -0.25),
            1e-12,
            "Theorem 4 (b)",
        );
        // The Observation: head → tail, contraction beats extension.
        assert!(
            contraction_down > 1.5 * extension_down,
            "{profile:?}: contraction {contraction_down} against extension {extension_down}"
        );
    }
}

/// The mean speed of a run by the discrete central equation of the worm of
/// cell centres (all spiked, the second run) and by the continuum on the
/// same spikes.
fn discrete_and_continuum(w: Soliton) -> (f64, f64) {
    let cells = w.cells;
    let centres = (0..cells).map(|i| w.centre(i)).collect();
    let continuum = Continuum::new(&w, SpikeSet::Points(centres)).mean_speed();
    let run = w.run_time();
    let mut discrete = CentralEquation::new(worm(cells, 0.125, 0.0, 1.0), Arc::new(w), 0.0);
    discrete.advance(run);
    let start = discrete.centre_of_mass();
    discrete.advance(run);
    ((discrete.centre_of_mass() - start) / run, continuum)
}

#[test]
fn the_discrete_theory_of_the_cell_centres_agrees_with_the_continuum() {
    for (cells, profile) in [(8, Profile::SinSquared), (50, Profile::Quartic)] {
        let w = wave(-0.25, Wave::HeadToTail, profile, cells);
        let (speed, continuum) = discrete_and_continuum(w);
        // The central equation's sub-steps (1/500 of a quarter crest passage):
        // 2.0e-7 measured.
        assert_rel(
            speed,
            continuum,
            5e-7,
            &format!("{cells} cells, {profile:?}"),
        );
    }
}

#[test]
fn more_cells_approach_the_continuum() {
    let mut previous = f64::INFINITY;
    for cells in [8, 16, 50, 200, 1000] {
        let w = wave(-0.25, Wave::HeadToTail, Profile::SinSquared, cells);
        let centres = (0..cells).map(|i| w.centre(i)).collect();
        let gap = 0.1 - Continuum::new(&w, SpikeSet::Points(centres)).mean_speed();
        assert!(gap > 0.0 && gap < previous, "{cells} cells: gap {gap}");
        previous = gap;
    }
    assert!(
        previous < 1e-3,
        "1000 cells are within 1e-3 of 0.1: {previous}"
    );
}

#[test]
fn example_2_32_cells_shrink_to_0_0946() {
    let w = wave(-0.25, Wave::HeadToTail, Profile::SinSquared, 8);
    let samples = 20_000;
    let shortest = (0..samples)
        .flat_map(|k| w.cell_lengths(w.run_time() * k as f64 / samples as f64))
        .fold(f64::INFINITY, f64::min);
    assert!(shortest >= 0.0946, "shortest cell {shortest}");
    assert_abs(shortest, 0.0946, 1e-4, "the cells' shortest length");
    assert_abs(
        w.length_range().0,
        shortest,
        1e-7,
        "length_range's bound is reached",
    );
}

/// The earthworm of Example 2.32 with `cells` cells, M = 1, Γ = 0.6 per length.
fn earthworm(cells: usize) -> String {
    let n = cells as f64;
    format!(
        r#"(name: "earthworm", duration: 7.5,
            worms: [(name: "w", points: {cells}, mass: {m}, rest_length: {m}, load: {load},
                     gait: Soliton(amplitude: -0.25, wave_number: 4.71238898038469,
                                   omega: 3.14159265358979))])"#,
        m = 1.0 / n,
        load = 0.6 / n
    )
}

#[test]
fn the_rapier_earthworm_moves_at_the_theorys_speed() {
    // Measured (dt = 1e-3): speed error 1.4e-6 / 1.3e-7 / 1.3e-6, resting set
    // 100 % for 8 / 50 / 200 cells: the chain solve makes length no matter.
    for (cells, speed_tol, rest_min) in [(8, 1e-5, 0.999), (50, 1e-5, 0.999), (200, 1e-5, 0.999)] {
        let report = run(scene(&earthworm(cells)));
        let w = &report.worms[0];
        let case = format!("{cells} cells");
        assert_rel(w.sim.mean_speed, w.theory.mean_speed, speed_tol, &case);
        assert!(
            w.sim.resting_set_agreement >= rest_min,
            "{case}: resting set agrees in {:.3}",
            w.sim.resting_set_agreement
        );
    }
}

fn test_wave(profile: Profile, direction: Wave, reflect: bool) -> Soliton {
    Soliton {
        reflect,
        ..wave(-0.25, direction, profile, 8)
    }
}

/// The antiderivative differentiates to the profile (central differences).
#[test]
fn antiderivative_matches_the_profile() {
    for profile in [Profile::SinSquared, Profile::Quartic] {
        for k in 1..40 {
            let u = -vermis::gait::soliton::WIDTH * k as f64 / 40.0;
            let h = 1e-5;
            let numeric =
                (profile.antiderivative(u + h) - profile.antiderivative(u - h)) / (2.0 * h);
            let (p, dp) = profile.value(u);
            let numeric_dp = (profile.value(u + h).0 - profile.value(u - h).0) / (2.0 * h);
            assert!((numeric - p).abs() < 1e-9, "{profile:?} F′ at {u}");
            assert!((numeric_dp - dp).abs() < 1e-8, "{profile:?} p′ at {u}");
        }
    }
}

/// Segment lengths, rates and accelerations agree with integrating the
/// strain numerically and differentiating in time, in both directions and
/// with the reflected wave.
#[test]
fn segments_integrate_the_strain() {
    for (direction, reflect) in [
        (Wave::HeadToTail, false),
        (Wave::TailToHead, false),
        (Wave::HeadToTail, true),
    ] {
        let w = test_wave(Profile::Quartic, direction, reflect);
        for t in [0.3, 0.9, 1.6, 2.2, 3.1] {
            let (a, b) = (0.2, 0.61);
            let steps = 4000;
            let h = (b - a) / steps as f64;
            let numeric: f64 = (0..steps)
                .map(|k| 1.0 + w.strain(a + (k as f64 + 0.5) * h, t))
                .sum::<f64>()
                * h;
            let s = w.segment(a, b, t);
            assert!((s.length - numeric).abs() < 1e-8, "{direction:?} t = {t}");
            let dt = 1e-5;
            let rate =
                (w.segment(a, b, t + dt).length - w.segment(a, b, t - dt).length) / (2.0 * dt);
            let accel = (w.segment(a, b, t + dt).rate - w.segment(a, b, t - dt).rate) / (2.0 * dt);
            assert!((s.rate - rate).abs() < 1e-7, "rate {direction:?} t = {t}");
            assert!(
                // 1e-4: the central difference straddles the edge of the support,
                // where p″ jumps, at some of these times.
                (s.accel - accel).abs() < 1e-4,
                "accel {direction:?} t = {t}: {} against {accel}",
                s.accel
            );
        }
    }
}

/// The cells add up to the body, and the body is relaxed between runs.
#[test]
fn cells_tile_the_body_and_relax_between_runs() {
    let w = test_wave(Profile::SinSquared, Wave::HeadToTail, true);
    let total: f64 = w.cell_lengths(1.7).iter().sum();
    let whole = w.segment(0.0, 1.0, 1.7).length;
    assert!((total - whole).abs() < 1e-14);
    for t in [0.0, w.run_time(), 3.0 * w.run_time()] {
        for l in w.cell_lengths(t) {
            assert!((l - 0.125).abs() < 1e-12, "t = {t}: {l}");
        }
    }
}

#[test]
fn a_wave_longer_than_the_body_runs_under_the_general_formulas() {
    // κ l0 = 0.8π < π: the crest never lies wholly inside the body, and the
    // closed forms of §1.6 do not apply. V0 on the dense body against a
    // brute-force maximum of s_t over 20 001 material points, and the
    // discrete theory of the cell centres against the continuum on them.
    let w = Soliton {
        wave_number: 0.8 * PI,
        ..wave(-0.25, Wave::HeadToTail, Profile::SinSquared, 8)
    };
    let dense = Continuum::new(&w, SpikeSet::Dense);
    for k in 0..40 {
        let t = w.run_time() * (k as f64 + 0.5) / 40.0;
        let brute = (0..=20_000)
            .map(|i| w.segment(0.0, i as f64 / 20_000.0, t).rate)
            .fold(0.0_f64, f64::max);
        // The grid's maximum lies below the true one, by its spacing squared.
        let exact = dense.head_speed(t);
        assert!(
            exact >= brute - 1e-15,
            "t = {t}: {exact} below the grid's {brute}"
        );
        assert_abs(exact, brute, 1e-8, &format!("V0 at t = {t}"));
    }
    let (speed, continuum) = discrete_and_continuum(w);
    assert_rel(speed, continuum, 5e-7, "a long wave, 8 cells");
}
