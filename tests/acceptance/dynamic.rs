//! Dynamic drives (spec 01 §5–§6), spikes of finite strength (§4.3) and the
//! power balance (V16): the reference integrator against the spec's closed
//! forms (tight, it is the theory), and the rapier simulation against the
//! spec at the 2 % (measured: ≤ 0.3 %, see the closing note).

use crate::support::Edit;
use std::f64::consts::PI;
use std::sync::Arc;

use crate::physics::{run, scene};
use crate::support::assert_rel;
use vermis::gait::{Sine, SineForces};
use vermis::report::Report;
use vermis::session::Session;
use vermis::theory::dynamic::{ActuatorInput, Actuators, DynamicModel, DynamicTheory};
use vermis::theory::ground::{GroundLaw, GroundMap};
use vermis::theory::substeps::FineStepper;
use vermis::time::Scheduled;

/// Γ0 = m a l0 Ω²/2 of the inch-worm gait with a = 0.25, Ω = π (spec 02 §3.4).
const INCHWORM_GAMMA0: f64 = PI * PI / 8.0;

/// The 3-point worm of Example 2.27 under μ_1 = a1 sin Ωt, μ_2 = a2 sin Ωt.
fn force_scene(a1: f64, a2: f64, period: f64, drag: f64, load: f64, duration: f64) -> String {
    format!(
        "(name: \"forced\", duration: {duration}, worms: [(name: \"forced\", points: 3, mass: 1.0,
          rest_length: 1.0, drag: {drag}, load: {load},
          drive: Force(links: [Sine(mean: 0.0, amplitude: {a1}, period: {period}),
                               Sine(mean: 0.0, amplitude: {a2}, period: {period})]))])"
    )
}

/// The inch-worm of spec 01 §6.2 / spec 02 §3.4 with the gait-mimicking input.
fn inchworm_scene(load: f64, drag: f64, omega0: f64, damping_ratio: f64, duration: f64) -> String {
    let stiffness = omega0 * omega0;
    let damping = 2.0 * omega0 * damping_ratio;
    format!(
        "(name: \"inchworm\", duration: {duration}, worms: [(name: \"inchworm\", points: 2,
          mass: 1.0, rest_length: 1.0, start: 1.0, load: {load}, drag: {drag},
          gait: Inchworm(amplitude: 0.25, omega: {PI}),
          drive: ViscoElastic(stiffness: {stiffness}, damping: {damping}, input: Mimic))])"
    )
}

/// Runs a scene text and keeps the session (recorder samples included).
fn session(text: &str) -> Session {
    let mut session = Session::new(crate::support::valid(scene(text)));
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    session
}

/// x*(t_end) − x*(0) over t_end: the book's Chapter 3 mean speed.
fn book_mean_speed(session: &Session) -> f64 {
    let recorder = &session.recorder;
    let com = |k: usize| recorder.sample(k, 0).centre_of_mass();
    let t = recorder.times().last().expect("samples");
    (com(recorder.len() - 1) - com(0)) / t
}

#[test]
fn the_reference_integrator_reproduces_the_v13_closed_forms() {
    // Data 2 (k0 = Γ = 0): v_i = (P_i − min P_i)/m, mean |A_i|/(mΩ) exactly.
    let omega = 4.0 * PI;
    let sine = |amplitude: f64| Sine {
        mean: 0.0,
        amplitude,
        period: 0.5,
        delay: 0.0,
        phase: 0.0,
        power: 1,
    };
    let model = DynamicModel {
        mass: 1.0,
        drag: 0.0,
        loads: vec![0.0; 3],
        terrain: None,
        ground: GroundMap::uniform(GroundLaw::Ratchet),
        contact: vec![true; 3],
        failures: Default::default(),
        load_change: Scheduled::Constant(0.0),
        changes: Vec::new(),
        actuators: Actuators {
            stiffness: Scheduled::Constant(0.0),
            damping: Scheduled::Constant(0.0),
            rest_length: 1.0,
            input: ActuatorInput::Open(Arc::new(SineForces(vec![sine(20.0), sine(-60.0)]))),
        },
    };
    let mut theory = DynamicTheory::new(model, vec![0.0, -1.0, -2.0], 0.5, None);
    theory.advance(0.5);
    let start = theory.positions().to_vec();
    theory.advance(4.0);
    for (i, amplitude) in [20.0, 80.0, 60.0].into_iter().enumerate() {
        let speed = (theory.positions()[i] - start[i]) / 4.0;
        assert_rel(
            speed,
            amplitude / omega,
            1e-4,
            &format!("V13 data 2, point {i}"),
        );
    }
}

#[test]
fn force_driven_worms_move_as_v13_says() {
    // Data 2: closed form; data 1 (k0 = 0.5, Γ = 0.1): the spec's [D] values.
    // Limits (theory, rapier): 3× the README's errors (6 digits of the spec).
    let cases = [
        (
            force_scene(20.0, -60.0, 0.5, 0.0, 0.0, 5.0),
            [1.59155, 6.36620, 4.77465],
            (1.1e-6, 2e-5),
        ),
        (
            force_scene(50.0, -25.0, 0.2, 0.5, 0.1, 4.0),
            [1.51290, 2.27352, 0.75232],
            (1.3e-5, 6.5e-4),
        ),
    ];
    for (text, expected, (theory_tol, sim_tol)) in cases {
        let report = run(scene(&text));
        let w = &report.worms[0];
        assert_eq!(w.theory.model, "spiky-force");
        for (i, expected) in expected.into_iter().enumerate() {
            assert_rel(w.theory.point_speeds[i], expected, theory_tol, "theory");
            assert_rel(w.sim.point_speeds[i], expected, sim_tol, "rapier");
        }
        // A ratcheted point never slides back.
        assert!(w.sim.max_backslip < 1e-5, "backslip {}", w.sim.max_backslip);
    }
}

#[test]
fn the_inchworm_mimic_drive_realises_its_gait_for_all_four_actuators_v14() {
    // k0 = 1, Γ = 1.2337; (ω0/Ω, damping ratio) as in Figs. 2.25–2.27.
    for (ratio, k) in [(1.0, 1.0), (1.0, 0.1), (1.5, 0.1), (0.75, 0.1)] {
        let s = session(&inchworm_scene(1.2337, 1.0, ratio * PI, k, 10.0));
        let w = &s.report(1.0).worms[0];
        let what = format!("ω0 = {ratio} Ω, k = {k}");
        // Limits: 3× the worst case over the four actuators (README "V14").
        assert_rel(w.sim.mean_speed, 0.25, 1.7e-2, &what);
        assert_rel(w.theory.mean_speed, 0.25, 3.3e-5, &what);
        // The link follows l(t) = 1 − 0.25 (1 − cos πt).
        assert!(
            w.sim.link_tracking_error < 5e-3,
            "{what}: l off by {}",
            w.sim.link_tracking_error
        );
        let last = s.recorder.worm(0).last().expect("samples").1;
        assert_rel(
            last.positions()[1],
            2.5,
            1.5e-2,
            &format!("{what}: x_1(10)"),
        );
        // Head rests on (0, 1) mod 2, tail on (1, 2): checked away from the switches.
        let mut peak: (f64, f64) = (0.0, 0.0);
        for (t, sim) in s.recorder.worm(0) {
            let phase = t % 2.0;
            if (0.05..0.95).contains(&phase) {
                assert!(
                    sim.velocities()[0].abs() < 1e-3,
                    "{what}: head moves at t = {t}"
                );
            }
            if (1.05..1.95).contains(&phase) {
                assert!(
                    sim.velocities()[1].abs() < 1e-3,
                    "{what}: tail moves at t = {t}"
                );
            }
            if sim.spike_forces()[0] > peak.0 {
                peak = (sim.spike_forces()[0], t);
            }
        }
        // λ_0 peaks at 5.0566 at t ≈ 0.098 (mod 2); the samples are 0.01 apart.
        assert_rel(peak.0, 5.0566, 3.3e-3, &format!("{what}: peak λ_0"));
        assert!(
            (peak.1 % 2.0 - 0.098).abs() < 0.03,
            "{what}: peak at {}",
            peak.1
        );
        // ⟨P_a⟩ = k0 ⟨l̇²⟩ + Γ ⟨|l̇|⟩ = 0.92523.
        assert_rel(
            w.sim.power.actuator,
            0.92523,
            2e-2,
            &format!("{what}: ⟨P_a⟩"),
        );
        assert_rel(
            w.theory.actuator_power,
            0.92523,
            1.7e-4,
            &format!("{what}: theory ⟨P_a⟩"),
        );
    }
}

#[test]
fn the_inchworm_mimic_cases_of_spec_02_c2() {
    // (Γ, k0, x*(8)/8, peak spike force or None, limits: 3× the README's errors).
    let cases = [
        (INCHWORM_GAMMA0, 0.0, 0.25, Some(4.935), (4e-3, 4.8e-3)),
        (INCHWORM_GAMMA0, 2.5, 0.25, Some(5.621), (2.8e-3, 1.3e-3)),
        (INCHWORM_GAMMA0 / 4.0, 0.0, 0.2955, None, (4.2e-3, 0.0)),
    ];
    for (load, drag, speed, peak, (speed_tol, peak_tol)) in cases {
        let s = session(&inchworm_scene(load, drag, PI, 1.0, 8.0));
        let what = format!("Γ = {load:.4}, k0 = {drag}");
        assert_rel(book_mean_speed(&s), speed, speed_tol, &what);
        let w = &s.report(1.0).worms[0];
        if let Some(peak) = peak {
            assert_rel(
                w.sim.max_spike_force,
                peak,
                peak_tol,
                &format!("{what}: peak λ"),
            );
            assert_eq!(w.theory.model, "spiky-viscoelastic");
        } else {
            // Both points slide together about 0.51 s of every second.
            assert!(
                (0.4..0.6).contains(&w.sim.skid_fraction),
                "{what}: skidding {}",
                w.sim.skid_fraction
            );
            assert!((0.4..0.6).contains(&w.theory.skid_fraction));
        }
    }
}

#[test]
fn the_inchworm_holds_still_exactly_inside_the_v15_band() {
    // l = l0, so the tension is the constant input: μ_1 = u_1. Rest iff |u_1| ≤ Γ.
    let gamma = 1.0;
    let hold = |u1: f64| {
        let text = format!(
            "(name: \"hold\", duration: 2.0, worms: [(name: \"hold\", points: 2, mass: 1.0,
              rest_length: 1.0, load: {gamma},
              drive: ViscoElastic(stiffness: 9.87, damping: 6.28,
                input: Links([Sine(mean: {u1}, amplitude: 0.0, period: 1.0)])))])"
        );
        let s = session(&text);
        let last = s.recorder.worm(0).last().expect("samples").1;
        (last.positions()[0], last.positions()[1] + 1.0)
    };
    for u1 in [-0.9 * gamma, 0.0, 0.9 * gamma] {
        let (head, tail) = hold(u1);
        assert!(
            head.abs() < 1e-6 && tail.abs() < 1e-6,
            "u_1 = {u1}: moved ({head}, {tail})"
        );
    }
    // Tension beyond Γ pulls the tail forward, the head stays.
    let (head, tail) = hold(1.2 * gamma);
    assert!(
        head.abs() < 1e-6 && tail > 1e-3,
        "u_1 = 1.2 Γ: ({head}, {tail})"
    );
    // Compression beyond Γ pushes the head forward, the tail stays.
    let (head, tail) = hold(-1.2 * gamma);
    assert!(
        head > 1e-3 && tail.abs() < 1e-6,
        "u_1 = −1.2 Γ: ({head}, {tail})"
    );
}

fn finite_spikes(file: &str) -> Report {
    run(scene(&std::fs::read_to_string(file).expect("scene file")))
}

#[test]
fn spikes_slightly_above_the_strength_bound_hold_and_clearly_below_give_way() {
    // Bound (2.50) for this gait: λ̂ ≥ N σ_max / a = 49.268.
    let strong = finite_spikes("scenes/finite_spikes_n3_a1.ron");
    let w = &strong.worms[0];
    assert_rel(w.theory.spike_strength_bound, 49.268, 1e-4, "bound");
    assert_eq!(w.theory.spikes_hold, Some(true));
    assert!(
        w.sim.max_backslip < 1e-8,
        "strong spikes slipped {}",
        w.sim.max_backslip
    );
    assert_eq!(w.sim.overload_fraction, 0.0);
    assert_rel(w.sim.mean_speed, 0.4, 2.6e-6, "strong spikes, speed");

    let weak = finite_spikes("scenes/finite_spikes_n3_a1_weak.ron");
    let w = &weak.worms[0];
    assert_eq!(w.theory.spikes_hold, Some(false));
    assert!(
        w.sim.max_backslip > 1e-3,
        "weak spikes held: {}",
        w.sim.max_backslip
    );
    assert!(w.sim.overload_fraction > 0.05, "overload not flagged");
    // A spike never carries more than its strength, and the worm is slower.
    assert!(
        w.sim.max_spike_force <= 40.0 * (1.0 + 1e-4),
        "λ = {}",
        w.sim.max_spike_force
    );
    // Spec 02 M5: a broken spike slides back freely, and at λ̂ = 40 the
    // loads win: the worm walks backwards, as the theory on the same law says.
    assert_rel(
        w.sim.mean_speed,
        w.theory.mean_speed,
        1.2e-2,
        "λ̂ = 40 vs its theory",
    );
    assert_rel(w.theory.mean_speed, -0.19286, 3e-5, "λ̂ = 40, theory");
    assert!(weak.table().contains("OVERLOADED"));
    // The ideal spike is the limit λ̂ → ∞: the same motion as the ratchet.
    let ideal = run(scene(
        &std::fs::read_to_string("scenes/finite_spikes_n3_a1.ron")
            .expect("scene file")
            .edit("FiniteSpikes(strength: 50.3)", "Spikes"),
    ));
    assert_rel(
        strong.worms[0].sim.mean_speed,
        ideal.worms[0].sim.mean_speed,
        // Both are the chain solve's: the same motion.
        1e-9,
        "λ̂ vs ratchet",
    );
}

/// The share of ⟨P_a⟩ the terrain's support takes on each curved shipped
/// scene, at most 3× what it measured (the comment): first order in dt on
/// a smooth profile, the plastic turns at the vertices on a polyline.
const SUPPORT_SHARES: [(&str, f64); 11] = [
    ("example_2_35", 1.1e-5),                   // 3.65e-6
    ("example_2_36", 3.9e-5),                   // 1.31e-5
    ("example_2_37", 1.8e-6),                   // -5.86e-7
    ("example_2_39", 1.5e-6),                   // -4.95e-7
    ("hill_2_36_gentle", 5.1e-6),               // -1.71e-6
    ("hilly_2_over_a_crest", 7.2e-6),           // -2.39e-6
    ("hilly_2_throttle", 6.5e-5),               // -2.17e-5
    ("hilly_gear_shift_gentle", 9.3e-6),        // -3.10e-6
    ("hilly_gear_shift_strong_spikes", 3.6e-5), // -1.19e-5
    ("incline_polyline_n7_a4", 9.2e-10),        // 3.06e-10
    ("surveyed_bump", 2.6e-4),                  // 8.65e-5
];

/// The power balance of a shipped scene's first worm `w` (the scene
/// `file`, on straight ground or not, its drive kinematic or not), checked
/// in the shipped-scene test's own run of every scene
/// (`scenes::every_shipped_scene_loads_and_matches_its_theory`).
///
/// ⟨P_a⟩ = ⟨k0 Σẋ²⟩ + ⟨Σ Γ ẋ⟩ + ⟨ground⟩ + ⟨support⟩ + ΔE/T. Over the
/// solver's own impulses, each force times its point's mean velocity in
/// the plane, the discrete balance is an identity, so its imbalance
/// (≤ 1.4e-12 measured) checks the bookkeeping: that no force is left out
/// of the tally. The physics is checked below, where the actuators' power
/// meets the theory's, which knows nothing of rapier's impulses.
pub fn assert_the_power_balance_closes(
    file: &std::path::Path,
    (straight, kinematic): (bool, bool),
    w: &vermis::report::WormReport,
) {
    let name = file.display().to_string();
    let power = &w.sim.power;
    assert!(
        power.imbalance < 4e-12,
        "{name}: imbalance {:.2e}",
        power.imbalance
    );
    // A lock holds the points on straight ground: no force, no work.
    let share = (power.support / power.actuator).abs();
    let bound = SUPPORT_SHARES
        .iter()
        .find(|(stem, _)| file.file_stem().is_some_and(|f| f == *stem))
        .map(|&(_, bound)| bound);
    match bound {
        _ if straight => assert_eq!(power.support, 0.0, "{name}"),
        Some(bound) => assert!(share <= bound, "{name}: support {share:.2e} of ⟨P_a⟩"),
        None => panic!("{name}: curved, with no support share in SUPPORT_SHARES"),
    }
    // Where the spikes give way the loads drag the worm back and the
    // actuators absorb power; elsewhere they deliver the theory's: to
    // 2.2e-4 under kinematic drive, 200 cells included, 3.4e-3 under
    // dynamic drives and on friction ground (the O(dt) of their speeds),
    // limits 3× that.
    if w.sim.overload_fraction == 0.0 && w.theory.actuator_power.abs() > 1e-9 {
        let limit = if kinematic { 7e-4 } else { 1.1e-2 };
        assert!(
            w.sim.power.actuator > 0.0,
            "{name}: the actuators must deliver power"
        );
        assert_rel(w.sim.power.actuator, w.theory.actuator_power, limit, &name);
    }
}

#[test]
fn breakable_spikes_share_a_load_at_any_number_of_solver_iterations() {
    // λ̂ = 25 < 26.6 = N Γ*: no spike holds the worm alone, two together
    // do. The chain solve shares the load as the rigid model allows, so
    // the default settings and a single PGS iteration agree with the
    // theory alike (measured 1.1e-13; rapier's PGS alone needed 96
    // iterations and ran away backwards at −26.7 with 16).
    let text = std::fs::read_to_string("scenes/finite_spikes_n3_a1.ron")
        .expect("scene file")
        .edit("strength: 50.3", "strength: 25.0")
        .edit("duration: 10.0", "duration: 6.0");
    for physics in ["", "physics: (solver_iterations: 1),"] {
        let edited = text.edit("duration: 6.0,", &format!("duration: 6.0, {physics}"));
        assert!(edited.contains("strength: 25.0") && edited.contains(physics));
        let w = &run(scene(&edited)).worms[0];
        assert_rel(w.theory.mean_speed, -0.2, 1e-6, "theory");
        assert_rel(w.sim.mean_speed, w.theory.mean_speed, 1e-9, physics);
    }
}

#[test]
fn reference_and_simulation_change_their_data_at_the_exact_instant() {
    // Two free points on frictionless ground, pushed apart and together by
    // a link force; a load of 1 on each switched on at τ, off the sub-step
    // grid (sub-steps of T/10⁵ = 1e-5). The internal force cancels, so the
    // centre's speed at t = 1 is −(1 − τ)/m: exact only if the change is
    // taken at τ itself: a change at the middle of the sub-step [0.5,
    // 0.50001] would add the load over all of it, 3.7e-6 too much; the
    // rounding of 10⁵ sub-steps is 2e-12.
    let tau = 0.500_003_7;
    let text = format!(
        "(name: \"switch\", duration: 2.0, terrain: (ground: Frictionless),
          worms: [(name: \"w\", points: 2, mass: 1.0, rest_length: 1.0,
            load: Schedule(points: [(0.0, 0.0), ({tau}, 1.0)], interpolate: Step),
            drive: Force(links: [Sine(mean: 0.0, amplitude: 1.0, period: 1.0)]))])"
    );
    let scene = scene(&text);
    let gait = Arc::new(scene.worms[0].gait());
    let mut theory = scene.worm_theory(0, &gait);
    for _ in 0..1000 {
        theory.advance(1e-3);
    }
    let v = theory.velocities();
    let centre = 0.5 * (v[0] + v[1]);
    assert!(
        (centre + (1.0 - tau)).abs() < 1e-10,
        "centre speed {centre} vs {}",
        -(1.0 - tau)
    );
    // Rapier's fixed step cannot be cut: the step that holds τ applies the
    // load averaged over it, which gives the same impulse.
    let mut session = Session::new(crate::support::valid(scene));
    for _ in 0..1000 {
        session.advance();
    }
    let v = &session.latest[0].velocities;
    let centre = 0.5 * (v[0] + v[1]);
    assert!(
        (centre + (1.0 - tau)).abs() < 1e-10,
        "simulated centre speed {centre} vs {}",
        -(1.0 - tau)
    );
}
