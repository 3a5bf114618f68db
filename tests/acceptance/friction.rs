//! Worms on friction instead of spikes (spec 02 §3): the anisotropic Coulomb
//! and viscous ground laws on a lone rapier body (C8, C9, Filippov
//! sticking), the friction inch-worms (C3–C6), STOKY (C10, C11), the ideal
//! spike as a Coulomb limit, and friction patches.

use crate::support::Edit;
use std::f64::consts::PI;

use rapier2d::prelude::*;

use crate::physics::{run, scene};
use crate::support::{assert_abs, assert_rel};
use vermis::physics::ground::GroundJoint;
use vermis::session::Session;
use vermis::theory::ground::{Coulomb, GroundLaw, Slip};
use vermis::theory::{coulomb_block, stoky};

/// A lone block of mass 1 on the ground law `law`, pushed by `force(t, x)`
/// (evaluated at the step's midpoint), through the public [`GroundJoint`]
/// as any rapier user would attach it. Returns (t, x, v, slip) per step.
fn block(
    law: GroundLaw,
    duration: f64,
    force: impl Fn(f64, f64) -> f64,
) -> Vec<(f64, f64, f64, Slip)> {
    let dt = 1e-3;
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut joints = ImpulseJointSet::new();
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let body = bodies.insert(
        RigidBodyBuilder::dynamic()
            .lock_rotations()
            .additional_mass(1.0)
            .can_sleep(false),
    );
    let mut friction = GroundJoint::attach(ground, body, &mut joints);
    let params = IntegrationParameters {
        dt,
        ..IntegrationParameters::default()
    };
    let (mut pipeline, mut islands, mut broad_phase, mut narrow_phase) = (
        PhysicsPipeline::new(),
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut multibody, mut soft, mut ccd) = (
        MultibodyJointSet::new(),
        SoftBodySet::new(),
        CCDSolver::new(),
    );
    let mut out = Vec::new();
    for k in 0..(duration / dt).round() as usize {
        let t = k as f64 * dt;
        let b = &mut bodies[body];
        let x = b.translation().x;
        b.reset_forces(false);
        b.add_force(Vector::new(force(t + 0.5 * dt, x), 0.0), false);
        friction.prepare(law, &mut bodies, &mut joints);
        pipeline.step(
            Vector::ZERO,
            &params,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut joints,
            &mut multibody,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        );
        friction.finish(&bodies, &joints, &params);
        let b = &bodies[body];
        out.push((t + dt, b.translation().x, b.linvel().x, friction.slip));
    }
    out
}

fn coulomb(static_backward: f64, static_forward: f64, backward: f64, forward: f64) -> GroundLaw {
    GroundLaw::Coulomb(Coulomb {
        static_backward,
        static_forward,
        backward,
        forward,
    })
}

/// The velocity of a block run at time `t`.
fn velocity_at(run: &[(f64, f64, f64, Slip)], t: f64) -> f64 {
    run.iter()
        .find(|s| s.0 >= t - 1e-9)
        .expect("inside the run")
        .2
}

#[test]
fn a_coulomb_block_follows_the_closed_forms_of_c8() {
    // f(t) = 2 (e^{−2t} − 1) ≤ 0; (F0−, F0+, F−, F+) and v(1), v(2) from
    // spec 02 §3.2, and the limits of the rapier block at t = 1, 2 (3× the
    // README's errors: the O(dt) of the stiction break-away).
    let cases = [
        (
            coulomb(1.0, 1.5, 0.5, 0.5),
            -0.61547,
            -1.99846,
            "COULY",
            (6e-3, 1.9e-3),
        ),
        (
            coulomb(1.0, 1.5, 0.0, 0.0),
            -0.94219,
            -2.82517,
            "STICKY",
            (7.8e-3, 2.6e-3),
        ),
        (
            coulomb(0.0, 0.0, 0.5, 0.5),
            -0.66957,
            -2.05255,
            "SLIDY (Filippov start)",
            (1.8e-5, 6e-6),
        ),
    ];
    let f = |t: f64| 2.0 * ((-2.0 * t).exp() - 1.0);
    for (law, v1, v2, what, (tol1, tol2)) in cases {
        // The theory's exact non-smooth stepping reproduces the closed forms …
        for (t, expected) in [(1.0, v1), (2.0, v2)] {
            let theory = coulomb_block::block_velocity(law, 1.0, f, t, 1e-5);
            assert_rel(theory, expected, 3e-5, &format!("{what}: theory v({t})"));
        }
        // … and the rapier block follows them.
        let run = block(law, 2.0, |t, _| f(t));
        assert_rel(velocity_at(&run, 1.0), v1, tol1, what);
        assert_rel(velocity_at(&run, 2.0), v2, tol2, what);
    }
    // Stuck until |f| exceeds the hold: t* = ln 2 / 2 (F0− = 1) and ½ ln(4/3) (F− = 0.5).
    for (law, onset) in [
        (coulomb(1.0, 1.5, 0.5, 0.5), 0.5 * 2f64.ln()),
        (coulomb(0.0, 0.0, 0.5, 0.5), 0.5 * (4.0f64 / 3.0).ln()),
    ] {
        let run = block(law, 1.0, |t, _| 2.0 * ((-2.0 * t).exp() - 1.0));
        let start = run
            .iter()
            .find(|s| s.3 != Slip::Resting)
            .expect("breaks loose")
            .0;
        assert!((start - onset).abs() < 3e-3, "onset {start} vs {onset}");
    }
}

#[test]
fn stick_slip_starts_and_repeats_on_time_c9() {
    // m = c = 1, v0 = 0.1, F0 = 1, F = 0.5: slips at 10, 23.536, 37.073, …
    let law = coulomb(1.0, 1.0, 0.5, 0.5);
    let run = block(law, 40.0, |t, x| 0.1 * t - x);
    let mut onsets = Vec::new();
    for pair in run.windows(2) {
        if pair[0].3 == Slip::Resting && pair[1].3 != Slip::Resting {
            onsets.push(pair[1].0);
        }
    }
    let theory = coulomb_block::StickSlip {
        mass: 1.0,
        stiffness: 1.0,
        speed: 0.1,
        static_friction: 1.0,
        sliding_friction: 0.5,
    };
    assert_rel(theory.slip_duration(), 3.5364, 1e-4, "slip duration");
    assert_eq!(onsets.len(), 3, "slip onsets {onsets:?}");
    for (k, (onset, expected)) in onsets.iter().zip([10.0, 23.5364, 37.0728]).enumerate() {
        assert_rel(theory.slip_onset(k), expected, 1e-4, "theory slip onset");
        // One step late per break-away, and the slips accumulate it: ≤ 1.4e-3.
        assert_rel(*onset, theory.slip_onset(k), 4.3e-3, "slip onset");
    }
    assert_rel(onsets[2] - onsets[1], 13.5364, 4.8e-3, "stick-slip period");
}

#[test]
fn sliding_friction_holds_a_point_at_rest_without_drift() {
    // SLIDY (F0± = 0, F± = 1) under |f| < F: Filippov sticking, exactly at rest.
    for f in [-0.9, 0.5, 0.99] {
        let run = block(coulomb(0.0, 0.0, 1.0, 1.0), 10.0, |_, _| f);
        let x = run.last().expect("steps").1;
        // Sliding it would travel |f| − F … 5 m; it does not move at all.
        assert!(x.abs() < 3e-8, "f = {f}: drifted to {x}");
    }
    // Beyond the bound it slides with acceleration f − F.
    let run = block(coulomb(0.0, 0.0, 1.0, 1.0), 1.0, |_, _| 1.5);
    assert_rel(velocity_at(&run, 1.0), 0.5, 1e-2, "sliding");
}

#[test]
fn a_viscous_block_decays_at_its_directional_rate() {
    // k+ = 2 forward, k− = 8 backward, constant push: terminal speeds f/k.
    let law = GroundLaw::Viscous(vermis::theory::ground::Viscous {
        backward: 8.0,
        forward: 2.0,
    });
    let terminal = |law, push: f64| block(law, 10.0, move |_, _| push).last().expect("steps").2;
    assert_rel(terminal(law, 1.0), 0.5, 1e-3, "forward terminal speed");
    assert_rel(terminal(law, -1.0), -0.125, 1e-3, "backward terminal speed");
    // Stable far beyond the explicit limit k dt / m = 2.
    let stiff = GroundLaw::Viscous(vermis::theory::ground::Viscous {
        backward: 1e5,
        forward: 1e5,
    });
    assert_rel(terminal(stiff, 1.0), 1e-5, 1e-3, "stiff viscous law");
}

/// The gait-mimicking inch-worm of spec 02 §3.4 on `ground`.
fn inchworm(ground: &str, load: f64, drag: f64, dt: f64) -> Session {
    let text = format!(
        "(name: \"inchworm\", duration: 8.0, physics: (dt: {dt}), terrain: (ground: {ground}),
          worms: [(name: \"inchworm\", points: 2, mass: 1.0, rest_length: 1.0, start: 1.0,
            load: {load}, drag: {drag}, gait: Inchworm(amplitude: 0.25, omega: {PI}),
            drive: ViscoElastic(stiffness: {}, damping: {}, input: Mimic))])",
        PI * PI,
        2.0 * PI
    );
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    session
}

/// x*(8)/8 of (sim, theory).
fn book_speeds(session: &Session) -> (f64, f64) {
    let recorder = &session.recorder;
    let (first, last) = (
        recorder.sample(0, 0),
        recorder.sample(recorder.len() - 1, 0),
    );
    (
        (last.centre_of_mass() - first.centre_of_mass()) / 8.0,
        (last.theory_centre_of_mass() - first.theory_centre_of_mass()) / 8.0,
    )
}

const GAMMA0: f64 = PI * PI / 8.0;

#[test]
fn the_friction_inchworms_of_c3_to_c6_move_as_the_book_says() {
    // (ground, k0, the spec's x*(8)/8 (the book's five digits for C3, the
    // [D] value for C5), one unit of its last digit, the limit of the
    // simulation against the exact reference: 3× the README's error).
    let cases = [
        (
            "Coulomb(static_backward: inf, static_forward: 0.0, backward: 0.0, forward: 2.5)",
            0.0,
            0.09105,
            1e-5,
            5.1e-3,
        ),
        (
            "Sticky(static_backward: 4.962, static_forward: 0.0)",
            0.0,
            0.2500,
            1e-4,
            4e-3,
        ),
        (
            "Sticky(static_backward: 5.631, static_forward: 0.0)",
            2.5,
            0.2500,
            1e-4,
            2.8e-3,
        ),
        (
            "Coulomb(static_backward: 7.735, static_forward: 0.0, backward: 0.0, forward: 2.5)",
            0.0,
            0.0910,
            1e-4,
            5.1e-3,
        ),
        (
            "Sticky(static_backward: 9.962, static_forward: 5.0)",
            0.0,
            0.21926,
            1e-5,
            9.6e-3,
        ),
        (
            "Slidy(backward: 3.5, forward: 0.0)",
            0.0,
            0.1705,
            1e-4,
            2.2e-3,
        ),
        (
            "Slidy(backward: 5.962, forward: 1.0)",
            0.0,
            0.183,
            1e-3,
            4.4e-3,
        ),
        (
            "Slidy(backward: 9.962, forward: 5.0)",
            0.0,
            0.012,
            1e-3,
            1.7e-3,
        ),
    ];
    for (ground, drag, expected, digit, limit) in cases {
        let (sim, theory) = book_speeds(&inchworm(ground, GAMMA0, drag, 1e-3));
        let what = format!("{ground}, k0 = {drag}");
        assert_rel(sim, theory, limit, &what);
        // The reference agrees with every digit the spec prints, to one unit
        // of the last (`digit`).
        assert_abs(theory, expected, digit, &format!("{what}: theory"));
    }
}

#[test]
fn too_little_stiction_makes_the_inchworm_run_backwards_c4() {
    // k0 = 0.5 needs 4.9659 > F0− = 4.962: the catastrophe (x*(8) ≈ −11.4).
    // The margin is 0.08 % of the force; dt = 5e-4 resolves it.
    let session = inchworm(
        "Sticky(static_backward: 4.962, static_forward: 0.0)",
        GAMMA0,
        0.5,
        5e-4,
    );
    let (sim, theory) = book_speeds(&session);
    assert!(
        sim < 0.0 && theory < 0.0,
        "runs backward: sim {sim}, theory {theory}"
    );
    assert_rel(sim, theory, 9.5e-3, "catastrophe speed");
    assert_rel(8.0 * theory, -11.4, 9.5e-3, "x*(8)");
    // And it keeps accelerating backwards: the last period is faster than the first.
    assert!(window_speed(&session, 6.0, 8.0) < window_speed(&session, 0.0, 2.0));
}

#[test]
fn the_ideal_spike_is_the_limit_of_coulomb_friction() {
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("scene file");
    let with = |ground: &str| {
        let s = text.edit("ground: Spikes", &format!("ground: {ground}"));
        run(scene(&s)).worms[0].sim.mean_speed
    };
    let spikes = with("Spikes");
    assert_rel(
        with("Coulomb(static_backward: inf, static_forward: 0.0, backward: 0.0, forward: 0.0)"),
        spikes,
        1e-6,
        "F0− = ∞",
    );
    assert_rel(
        with("FiniteSpikes(strength: 1000.0)"),
        spikes,
        1e-4,
        "λ̂ = 1000",
    );
}

/// The simulated state of the first worm at the first sample at or after `t`.
fn sample_at(session: &Session, t: f64) -> vermis::report::recorder::WormSample<'_> {
    let (_, sample) = session
        .recorder
        .worm(0)
        .find(|(s, _)| *s >= t - 1e-9)
        .expect("a sample at t");
    sample
}

/// Mean of v* over [from, to] from the recorder (c.o.m. displacement).
fn window_speed(session: &Session, from: f64, to: f64) -> f64 {
    let com = |t| sample_at(session, t).centre_of_mass();
    (com(to) - com(from)) / (to - from)
}

#[test]
fn stoky_worms_reach_the_speeds_of_c10() {
    let run_file = |file: &str, replace: Option<(&str, &str)>| {
        let text = std::fs::read_to_string(file).expect("scene file");
        let text = match replace {
            Some((from, to)) => text.edit(from, to),
            None => text,
        };
        let mut session = Session::new(crate::support::valid(scene(&text)));
        session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
        session
    };
    let n1 = run_file("scenes/stoky_n1.ron", None);
    assert_rel(
        window_speed(&n1, 39.0, 40.0),
        0.4924,
        4.6e-4,
        "n = 1 steady speed",
    );
    // Transient from rest: v*(1) = 0.282, v*(5) = 0.481 (means over the period ending there).
    assert_rel(window_speed(&n1, 0.0, 1.0), 0.1646, 1.8e-3, "x*(1)");
    let v_star = |t| sample_at(&n1, t).velocities().iter().sum::<f64>() / 2.0;
    assert_rel(v_star(1.0), 0.282, 1.8e-3, "v*(1)");
    assert_rel(v_star(5.0), 0.481, 3.2e-4, "v*(5)");
    let n2 = run_file("scenes/stoky_n2.ron", None);
    assert_rel(
        window_speed(&n2, 39.0, 40.0),
        0.8674,
        1.3e-4,
        "n = 2 steady speed",
    );
    // Isotropic viscosity, k+ = k−: no net motion at all.
    let iso = run_file(
        "scenes/stoky_n1.ron",
        Some(("forward: 0.2", "forward: 2.0")),
    );
    let speed = window_speed(&iso, 1.0, 40.0);
    assert!(speed.abs() < 1e-4, "k+ = k−: net speed {speed}");
}

#[test]
fn the_stoky_asymptotic_formula_matches_its_ode_c11() {
    assert_rel(
        stoky::asymptotic_speed(0.3),
        0.4154,
        2.5e-4,
        "(3.21), k = 0.3",
    );
    assert_rel(
        stoky::asymptotic_speed(0.409),
        0.6271,
        8.1e-4,
        "(3.21), k = 0.409",
    );
    // The README's five digits of (3.21) and of Ex. 3.15's power.
    assert_abs(
        stoky::asymptotic_speed(0.3),
        0.41543,
        5e-6,
        "(3.21), k = 0.3, README",
    );
    assert_abs(
        stoky::asymptotic_speed(0.409),
        0.62693,
        5e-6,
        "(3.21), k = 0.409, README",
    );
    for (m, k) in [(5.0, 0.3), (2.5, 0.3), (5.712, 0.40909)] {
        let ode = stoky::normalised_mean(m, k, 60, 2000);
        assert_rel(
            ode,
            stoky::asymptotic_speed(k),
            1e-2,
            &format!("(3.20) mean, M = {m}, k = {k}"),
        );
    }
    // Ex. 3.15: k0 = 1.1, a0 = π/4: v̄∞ = 0.49256, mean actuator power 0.266.
    let k = stoky::anisotropy(2.0, 0.2);
    assert_rel(
        PI / 4.0 * stoky::asymptotic_speed(k),
        0.49256,
        1e-4,
        "Ex. 3.15 speed",
    );
    assert_rel(
        stoky::asymptotic_actuator_power(k, 1.1, PI / 4.0),
        0.266,
        2e-3,
        "Ex. 3.15 power",
    );
    assert_abs(
        stoky::asymptotic_actuator_power(k, 1.1, PI / 4.0),
        0.26631,
        5e-6,
        "Ex. 3.15 power, README",
    );
}

#[test]
fn friction_patches_switch_the_law_along_the_path() {
    let text = std::fs::read_to_string("scenes/patches.ron").expect("scene file");
    let report = run(scene(&text));
    let w = &report.worms[0];
    assert_eq!(w.theory.model, "patches-kinematic-drive");
    // Measured: 1.9e-10 (0.197436 both).
    assert!(
        w.relative_error < 6e-10,
        "sim {} vs theory {}",
        w.sim.mean_speed,
        w.theory.mean_speed
    );
    // On ice the resting points slide back: slower than on spikes alone.
    assert!(w.sim.max_backslip > 1e-2);
    assert!(w.sim.mean_speed < 0.9 * 0.3, "speed {}", w.sim.mean_speed);
}

#[test]
fn on_level_ground_spikes_beat_stiction_beat_coulomb_beat_sliding_c7() {
    // Γ = 0, k0 = 0 (Ex. 3.13): SPIKY > STICKY > COULY > SLIDY, sim and theory.
    let g = GAMMA0;
    let grounds = [
        "Spikes".to_string(),
        format!("Sticky(static_backward: {}, static_forward: {g})", 2.0 * g),
        format!(
            "Coulomb(static_backward: {}, static_forward: {}, backward: {}, forward: {g})",
            2.0 * g + 1.0,
            g + 1.0,
            2.0 * g
        ),
        format!("Slidy(backward: {}, forward: {g})", 2.0 * g),
    ];
    let speeds: Vec<(f64, f64)> = grounds
        .iter()
        .map(|ground| book_speeds(&inchworm(ground, 0.0, 0.0, 1e-3)))
        .collect();
    for pair in speeds.windows(2) {
        assert!(pair[0].0 > pair[1].0, "sim ordering {speeds:?}");
        assert!(pair[0].1 > pair[1].1, "theory ordering {speeds:?}");
    }
    // Sim against theory over whole periods after the first. (STICKY's first
    // period is a knife edge: at t = 0+ the head needs exactly F0− = 2Γ0, and
    // whether it holds is decided by the discretisation: the simulation
    // holds, the theory slips 0.33 back, so x*(8)/8 differ by 15 %.)
    for ground in &grounds {
        let session = inchworm(ground, 0.0, 0.0, 1e-3);
        let w = &session.report(1.0).worms[0];
        // README: "agree to 0.2 %".
        assert!(
            w.relative_error <= 6e-3,
            "{ground}: {} vs {}",
            w.sim.mean_speed,
            w.theory.mean_speed
        );
    }
}

#[test]
fn c3_peaks_at_6_48_and_c6_dips_to_minus_0_18() {
    // C3: spikes plus F+ = 2.5, peak spike force 6.48 ("exact" in the spec).
    let c3 = inchworm(
        "Coulomb(static_backward: inf, static_forward: 0.0, backward: 0.0, forward: 2.5)",
        GAMMA0,
        0.0,
        1e-3,
    );
    let peak = c3.report(1.0).worms[0].sim.max_spike_force;
    assert_rel(peak, 6.48, 4e-4, "C3 peak spike force");
    // C6: SLIDY F− = 3.5 has intervals of backward motion down to about −0.18.
    let c6 = inchworm("Slidy(backward: 3.5, forward: 0.0)", GAMMA0, 0.0, 1e-3);
    let slowest = c6
        .recorder
        .worm(0)
        .flat_map(|(_, s)| s.velocities().to_vec())
        .fold(f64::INFINITY, f64::min);
    assert_abs(slowest, -0.18, 5e-3, "C6 minimum point speed");
}

#[test]
fn a_thousand_seconds_of_stoky_keep_the_accuracy_of_forty() {
    // The worm travels ~490 l0: far from the origin, where f32 rapier lost
    // the motion; the last period's speed is the steady 0.4924 as at t = 40.
    let text = std::fs::read_to_string("scenes/stoky_n1.ron")
        .expect("scene file")
        .edit("duration: 40.0", "duration: 1000.0");
    let mut session = Session::new(crate::support::valid(scene(&text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    assert!(sample_at(&session, 1000.0).centre_of_mass() > 480.0);
    assert_rel(
        window_speed(&session, 999.0, 1000.0),
        0.4924,
        4.6e-4,
        "steady speed at t = 1000",
    );
    let w = &session.report(1.0).worms[0];
    assert!(
        w.relative_error < 3e-4,
        "sim vs theory over 1000 s: {:.2e}",
        w.relative_error
    );
}

#[test]
fn ordinary_backward_sliding_is_no_overload() {
    // SLIDY slides back by design (C6): overload counts only laws meant to
    // hold a point (spikes, stiction without sliding friction).
    let mut slidy = Session::new(crate::support::valid(scene(
        &std::fs::read_to_string("scenes/inchworm_slidy.ron").expect("scene"),
    )));
    slidy.run_to_end().expect("no blow-up");
    let w = &slidy.report(1.0).worms[0];
    assert!(
        w.sim.max_backslip > 1e-2,
        "SLIDY slides back: {}",
        w.sim.max_backslip
    );
    assert_eq!(w.sim.overload_fraction, 0.0);
    // The STICKY catastrophe breaks its stiction: that is overload.
    let mut sticky = Session::new(crate::support::valid(scene(
        &std::fs::read_to_string("scenes/inchworm_sticky_catastrophe.ron").expect("scene"),
    )));
    sticky.run_to_end().expect("no blow-up");
    assert!(sticky.report(1.0).worms[0].sim.overload_fraction > 0.0);
}
