//! The gait construction algorithm (spec 01 §4.4) and harmonic programs.

use crate::support::*;
use vermis::gait::Wave;
use vermis::theory::thresholds::Bump;
use vermis::theory::{KinematicState, LinkProgram};

/// Table (2.40) of Example 2.21, columns [l̇1 .. l̇6] per step (the book lists them reversed).
const TABLE_2_40: [[i8; 6]; 7] = [
    [0, 0, 0, -1, 0, 0],
    [1, 0, 0, 0, -1, 0],
    [0, 1, 0, 0, 0, -1],
    [0, 0, 1, 0, 0, 0],
    [-1, 0, 0, 1, 0, 0],
    [0, -1, 0, 0, 1, 0],
    [0, 0, -1, 0, 0, 1],
];

#[test]
fn construction_reproduces_table_2_40_exactly() {
    let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::HeadToTail);
    for (k, row) in TABLE_2_40.iter().enumerate() {
        assert_eq!(gait.rates()[k], row.to_vec(), "step {}", k + 1);
    }
}

#[test]
fn construction_matches_the_closed_form_and_sums_to_zero_for_all_small_worms() {
    for n in 2..=10 {
        for a in 1..n {
            let gait = constructed(n, a, 0.1, 1.0, Bump::D2, Wave::HeadToTail);
            for j in 1..n {
                let mut sum = 0;
                for k in 1..=n {
                    let expected = if k % n == (j + n + 1 - a) % n {
                        -1
                    } else if k % n == (j + 1) % n {
                        1
                    } else {
                        0
                    };
                    let r = gait.rates()[k - 1][j - 1];
                    assert_eq!(r, expected, "N={n} a={a} link {j} step {k}");
                    sum += r;
                }
                assert_eq!(sum, 0, "Σ_k r_j(k) for N={n} a={a} link {j}");
            }
        }
    }
}

#[test]
fn schedule_rests_the_wave_block_in_the_middle_of_every_step() {
    for wave in [Wave::HeadToTail, Wave::TailToHead] {
        let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, wave);
        for k in 0..7 {
            let t = (k as f64 + 0.5) / 7.0;
            let state = KinematicState::at(&gait, &[true; 7], t);
            assert_eq!(state.resting, gait.mode(k), "{wave:?} step {}", k + 1);
        }
    }
}

#[test]
fn centre_of_mass_speed_is_2_47_for_d2_and_2_46_for_d1() {
    let omega = TAU;
    for (n, a) in [(7, 4), (3, 1), (3, 2), (2, 1), (10, 3), (10, 7)] {
        for bump in [Bump::D2, Bump::D1] {
            let gait = constructed(n, a, 0.1, 1.0, bump, Wave::HeadToTail);
            for i in 0..50 {
                let t = 0.0137 + i as f64 * 0.0731;
                let w0 = KinematicState::at(&gait, &vec![true; n], t).w0;
                let x = n as f64 * omega * t / 2.0;
                let expected = match bump {
                    Bump::D2 => {
                        0.1 * omega * (n - a) as f64 / std::f64::consts::PI * x.sin().powi(2)
                    }
                    Bump::D1 => 0.1 * omega * (n - a) as f64 / 4.0 * x.sin().abs(),
                };
                assert_abs(
                    w0,
                    expected,
                    1e-12,
                    &format!("W_0 N={n} a={a} {bump:?} t={t}"),
                );
            }
        }
    }
}

#[test]
fn reversed_wave_keeps_the_centre_of_mass_speed_3_over_7() {
    let gait = constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::TailToHead);
    for k in 0..7 {
        let t = (k as f64 + 0.5) / 7.0;
        let w0 = KinematicState::at(&gait, &[true; 7], t).w0;
        // Mid-step the D² bump rate is 2 ε l0 N / T; W_0 = (3/7) of it (Exercise 2.24(a)).
        assert_abs(w0, 3.0 / 7.0 * 2.0 * 0.1 * 7.0, 1e-12, "W_0 mid-step");
    }
}

#[test]
fn links_of_example_2_21_sweep_the_stated_ranges() {
    let gait =
        vermis::gait::Gait::Constructed(constructed(7, 4, 0.1, 1.0, Bump::D2, Wave::HeadToTail));
    for j in 0..3 {
        assert_eq!(gait.length_range(j), (1.0, 1.1), "link {}", j + 1);
    }
    for j in 3..6 {
        assert_eq!(gait.length_range(j), (0.9, 1.0), "link {}", j + 1);
    }
}

#[test]
fn rates_and_accelerations_are_the_derivatives_of_the_lengths() {
    let programs: Vec<Box<dyn LinkProgram>> = vec![
        Box::new(constructed(7, 4, 0.1, 1.3, Bump::D2, Wave::HeadToTail)),
        Box::new(constructed(5, 2, 0.2, 0.7, Bump::D1, Wave::TailToHead)),
        Box::new(example_2_13(1)),
        Box::new(example_2_13(3)),
    ];
    let h = 1e-6;
    for program in &programs {
        for j in 0..program.link_count() {
            for i in 0..40 {
                let t = 0.061 + 0.0537 * i as f64;
                let (a, b) = (program.link(j, t - h), program.link(j, t + h));
                let mid = program.link(j, t);
                assert_abs(mid.rate, (b.length - a.length) / (2.0 * h), 1e-6, "rate");
                assert_abs(mid.accel, (b.rate - a.rate) / (2.0 * h), 1e-4, "accel");
            }
        }
    }
}

#[test]
fn a_first_mode_with_gaps_reproduces_program_2() {
    // Spec 03 §6.2: n = 5, a = 3, A_1 = [0, 1, 3], rear → head, T = 1, the
    // symbolic unit speed (stroke 1/N per step): the modes [0,1,3] → [5,0,2]
    // → [4,5,1] → …, and X(3.5) = (1.6667, 0.6667, −0.1667, −1.1667,
    // −2.1667, −3.3333) from X_i(0) = −i. The D2 bumps move each point by
    // exactly its symbolic step over a gait step, so at 3.5 T (a step end)
    // the positions are the step functions'.
    let text = "(name: \"program 2\", duration: 3.5, worms: [(name: \"w\", points: 6, mass: 1.0,
        rest_length: 1.0, load: 1000.0, gait: Constructed(first_mode: [0, 1, 3],
        wave: TailToHead, amplitude: 0.16666666666666666, period: 1.0))])";
    let scene = vermis::scene::Scene::parse(text, std::path::Path::new("program2.ron"))
        .unwrap_or_else(|e| panic!("{e}"));
    let gait = std::sync::Arc::new(scene.worms[0].gait());
    let vermis::gait::Gait::Constructed(constructed) = gait.as_ref() else {
        panic!("a constructed gait");
    };
    let modes: Vec<Vec<usize>> = (0..3)
        .map(|k| {
            let mode = constructed.mode(k);
            (0..6).filter(|&i| mode[i]).collect()
        })
        .collect();
    assert_eq!(modes, [vec![0, 1, 3], vec![0, 2, 5], vec![1, 4, 5]]);
    let mut theory = scene.worm_theory(0, &gait);
    for _ in 0..3500 {
        theory.advance(1e-3);
    }
    let expected = [
        5.0 / 3.0,
        2.0 / 3.0,
        -1.0 / 6.0,
        -7.0 / 6.0,
        -13.0 / 6.0,
        -10.0 / 3.0,
    ];
    for (i, (x, want)) in theory.positions().iter().zip(expected).enumerate() {
        assert_abs(*x, want, 1e-6, &format!("X{i}(3.5)"));
    }
}
