//! The bending worm on curved terrains (issue 11): points in the plane on
//! the terrain's collider under real gravity, links as one-row motors along their chords,
//! against the same worm on a tilted flat ground and against HILLY's
//! theory with Γ_i = m g sin β(s_i) per point (spec 02 §2.1).

use crate::support::Edit;
use std::path::Path;

use crate::physics::{run, scene};
use vermis::report::WormReport;
use vermis::scene::Scene;
use vermis::terrain::Profile;

fn worm_of(file: &str, load: Option<f64>) -> WormReport {
    let text = std::fs::read_to_string(file).expect("scene");
    let text = match load {
        Some(load) => text.edit("load: 15.0", &format!("load: {load:.1}")),
        None => text,
    };
    run(scene(&text)).worms.remove(0)
}

#[test]
fn a_straight_polyline_incline_moves_the_worm_as_the_slope_does() {
    // Kinematic (Γ* = 19.9 > Γ0 = 13.19) and skidding (gravity alone, 4.9).
    // Measured: speeds 3e-6 and 1.6e-4 apart, each against its theory 1.2e-5
    // and 4.4e-4 (the slope: 1.1e-5 and 2.8e-4). The issue asks 0.2 % apart.
    for load in [15.0, 0.0] {
        let slope = worm_of("scenes/slope_n7_a4.ron", Some(load));
        let polyline = worm_of("scenes/incline_polyline_n7_a4.ron", Some(load));
        let apart = (polyline.sim.mean_speed / slope.sim.mean_speed - 1.0).abs();
        assert!(
            // Measured 3e-6 and 1.6e-4; the issue allows 2e-3.
            apart < if load > 0.0 { 3e-5 } else { 5e-4 },
            "load {load}: {} vs {}",
            polyline.sim.mean_speed,
            slope.sim.mean_speed
        );
        assert_eq!(polyline.theory.model, slope.theory.model);
        // The slope's theory moves in closed form where it never skids, the
        // polyline's (its load read off the terrain) in sub-steps, second
        // order: 7.4e-9 apart measured (1e-16 when both sub-step).
        let theories = (polyline.theory.mean_speed / slope.theory.mean_speed - 1.0).abs();
        assert!(
            theories < 5e-8,
            "load {load}: theories {theories:.1e} apart"
        );
        let limit = if load > 0.0 { 5e-5 } else { 1.5e-3 };
        assert!(polyline.relative_error < limit, "load {load}: {polyline:?}");
        assert!(
            polyline.sim.max_backslip < 1e-4,
            "load {load}: {polyline:?}"
        );
    }
}

#[test]
fn a_worm_bends_over_a_gentle_hill_as_hillys_theory_says() {
    // Radius of curvature ≥ 10.5 l0, inclinations 3°–63°. Measured, the
    // points held on the profile by their ground joints: speed 3.1e-7
    // relative (a = 6) and 2.8e-7 (a = 4), Σλ against N λ* 5e-6 and 1.4e-5
    // RMS, backslip < 1e-10, no step skidding, power imbalance 9e-15 with
    // the support's share (1.7e-6 of ⟨P_a⟩). (Resting on the terrain's
    // polyline collider, a = 6 measured 6.1e-6 and 0.04 % RMS.)
    for resting in [6, 4] {
        let text = std::fs::read_to_string("scenes/hill_2_36_gentle.ron")
            .expect("scene")
            .edit("resting: 6", &format!("resting: {resting}"));
        let w = &run(scene(&text)).worms[0];
        let nominal = 0.35 * (7 - resting) as f64 / 8.0;
        assert!(
            (w.theory.mean_speed - nominal).abs() < 1e-9,
            "a = {resting}: {w:?}"
        );
        assert!(w.relative_error < 1e-6, "a = {resting}: {w:?}");
        let rms = w.sim.spike_force_rms_error.expect("kinematic regime");
        assert!(rms < 1e-4, "a = {resting}: Σλ RMS {rms}");
        assert_eq!(w.theory.model, "spiky-kinematic");
        // No skidding, not even where the resting set hands over.
        assert!(
            w.sim.max_backslip < 1e-8 && w.sim.skid_fraction < 1e-4,
            "a = {resting}: {w:?}"
        );
        // Gravity's work in the plane is the load's, and the support's
        // first-order share closes the balance.
        assert!(
            w.sim.power.imbalance < 4e-12,
            "a = {resting}: {:?}",
            w.sim.power
        );
    }
}

#[test]
fn a_worm_sliding_down_a_curve_moves_as_its_bead_on_a_wire_theory() {
    // Finite spikes hold nothing forward: on y = −0.005 x² the worm walks
    // and slides ahead faster and faster. Measured 1.9e-5 relative (the
    // same worm on a straight 5° slope: 1.4e-5, the steps' own error).
    // Resting on the terrain's polyline collider its points lost energy at
    // every vertex and ran 3.4e-3 behind.
    let text = r#"(
        name: "slide", duration: 8.0, physics: (gravity: 6.0),
        terrain: (shape: Function(expr: "-0.005*x*x", from: -20.0, to: 80.0),
                  ground: FiniteSpikes(strength: 12.0)),
        worms: [(name: "w", points: 4, mass: 1.0, rest_length: 1.0, start: 10.0,
                 gait: Constructed(resting: 2, amplitude: 0.35, period: 4.0))],
    )"#;
    let w = &run(scene(text)).worms[0];
    assert!(w.sim.mean_speed > 4.0, "it slides: {w:?}");
    assert!(w.relative_error < 1e-4, "{w:?}");
}

#[test]
fn a_visco_elastic_inch_worm_on_a_hill_moves_as_its_reference() {
    // inchworm_mimic.ron's worm on a gentle hill under gravity 1: the
    // reference integrator takes each point's Γ = m g sin β(s) where it
    // is. Measured 1.4e-3 relative, the same worm's error on flat ground
    // (1.38e-3, the steps' own); the hill slows it from 0.25 to 0.2376.
    let text = r#"(
        name: "inch-worm on a hill", duration: 8.0, physics: (gravity: 1.0),
        terrain: (shape: Function(expr: "0.1*x + 0.5*sin(x/6)", from: -10.0, to: 30.0)),
        worms: [(name: "inchworm", points: 2, mass: 1.0, rest_length: 1.0, start: 1.0,
                 load: 1.2337005501361697,
                 gait: Inchworm(amplitude: 0.25, omega: 3.141592653589793),
                 drive: ViscoElastic(stiffness: 9.869604401089358,
                                     damping: 6.283185307179586, input: Mimic))],
    )"#;
    let w = &run(scene(text)).worms[0];
    assert!(w.relative_error < 5e-3, "{w:?}");
    assert!(
        (w.theory.mean_speed - 0.25).abs() > 0.005,
        "the hill acts: {w:?}"
    );
    assert_eq!(w.theory.model, "spiky-viscoelastic");
}

#[test]
fn patches_on_a_curve_act_where_their_x_positions_are() {
    // A frictionless patch over x ∈ [5, 9] of a hill without gravity, where
    // the worm stalls against its load, against the same patch at its arc
    // lengths on a straight polyline: the bead-on-a-wire worm cannot tell
    // them apart. Measured: speeds 0.05379 (0.1 without the patch) equal
    // to 1.9e-7, each within 1.9e-7 and 7e-10 of its theory.
    let hill = "Function(expr: \"1.5*sin(x/4)\", from: -10.0, to: 40.0)";
    let profile = Profile::function("1.5*sin(x/4)", -10.0, 40.0).unwrap();
    let (from, to) = (profile.arc_length_at(5.0), profile.arc_length_at(9.0));
    let text = |shape: &str, from: f64, to: f64| {
        format!(
            r#"(name: "patch", duration: 60.0,
                terrain: (shape: {shape}, patches: [(from: {from}, to: {to}, ground: Frictionless)]),
                worms: [(name: "w", points: 4, mass: 1.0, rest_length: 1.0, start: 4.0, load: 1.0,
                         gait: Constructed(resting: 2, amplitude: 0.2, period: 4.0))])"#
        )
    };
    let curved = &run(scene(&text(hill, 5.0, 9.0))).worms[0];
    let straight = "Polyline(points: [(-20.0, 0.0), (60.0, 0.0)])";
    let flat = &run(scene(&text(straight, from, to))).worms[0];
    assert_eq!(curved.theory.model, "patches-kinematic-drive");
    let plain = 0.2 * 2.0 / 4.0;
    assert!(
        curved.sim.mean_speed < 0.99 * plain,
        "the patch slows it: {curved:?}"
    );
    assert!(
        (curved.sim.mean_speed - flat.sim.mean_speed).abs() < 2e-3 * flat.sim.mean_speed,
        "{curved:?} vs {flat:?}"
    );
    assert!(curved.relative_error < 1e-5 && flat.relative_error < 1e-5);
}

#[test]
fn a_worm_that_runs_off_the_terrain_stops_and_says_where() {
    let text = std::fs::read_to_string("scenes/hill_2_36_gentle.ron")
        .expect("scene")
        .edit("to: 120.0", "to: 21.5")
        .edit("resting: 6", "resting: 2");
    let mut session = vermis::session::Session::new(crate::support::valid(scene(&text)));
    let error = session
        .run_to_end()
        .expect_err("the head must run off the end");
    let message = error.to_string();
    assert!(
        message.contains("point 0 ran off the end of the terrain"),
        "{message}"
    );
    let _ = Scene::load(Path::new("scenes/hill_2_36_gentle.ron")).expect("shipped scene loads");
}

#[test]
fn finite_spikes_on_a_hill_act_along_its_tangent() {
    // The friction joint's axis follows the tangent under each point. λ̂ = 30
    // holds a = 6 (N σ/a ≤ 6.5 here); measured at the default settings:
    // speed 8e-10 relative, Σλ 0.01 % RMS.
    let text = std::fs::read_to_string("scenes/hill_2_36_gentle.ron")
        .expect("scene")
        .edit("ground: Spikes", "ground: FiniteSpikes(strength: 30.0)")
        .edit("duration: 80.0", "duration: 32.0");
    assert!(text.contains("strength: 30.0") && text.contains("duration: 32.0"));
    let w = &run(scene(&text)).worms[0];
    assert_eq!(w.theory.model, "finite-spikes-kinematic");
    assert!(w.relative_error < 1e-8, "{w:?}");
    let rms = w.sim.spike_force_rms_error.expect("kinematic regime");
    assert!(rms < 1e-3 && w.sim.overload_fraction == 0.0, "{w:?}");
}

#[test]
fn hilly_runs_on_the_books_spikes_with_the_theorys_gears_and_speed() {
    // λ̂ = 8: five resting spikes share the load close to their strength all
    // the way. Measured: gears 5555555555555555 in both, speed 8.8e-8
    // relative, the largest spike force 8.0000, none giving way.
    let report = run(Scene::load(Path::new("scenes/hilly_gear_shift_gentle.ron")).expect("scene"));
    let w = &report.worms[0];
    let (sim, theory) = (
        w.sim.control.as_ref().unwrap(),
        w.theory.control.as_ref().unwrap(),
    );
    assert_eq!(sim.gears(), theory.gears());
    assert_eq!(sim.gears(), "5555555555555555");
    assert!(w.relative_error < 1e-6, "{w:?}");
    assert_eq!(w.sim.overload_fraction, 0.0, "{w:?}");
    assert!(w.sim.max_backslip < 1e-5, "{w:?}");
}

/// The hill y = x + 9.5 sin(x/10) of the gear-shift scenes, worked out
/// here on its own: Γ = G sin β at arc length s from x = 0, the arc length
/// integrated by Simpson's rule and inverted by bisection.
fn stretched_hill_load(s: f64) -> f64 {
    let slope = |x: f64| 1.0 + 0.95 * (x / 10.0).cos();
    let speed = |x: f64| (1.0 + slope(x).powi(2)).sqrt();
    let arc = |x: f64| crate::support::simpson(speed, x, 2000);
    let (mut low, mut high) = (-20.0, 120.0);
    for _ in 0..60 {
        let mid = 0.5 * (low + high);
        if arc(mid) < s { low = mid } else { high = mid }
    }
    let x = 0.5 * (low + high);
    6.0 * slope(x) / speed(x)
}

/// HILLY 1's rule (2.93) from the spec's formulas, for N = 7, m = l0 = 1,
/// ε = 0.35, ω = π/4 and spikes of strength `strength`: the smallest gear
/// a whose coming cycle from `s0` keeps (N − a) F ≤ min(N Γ, a λ̂ − N Γ) at
/// its N step ends, and the least margin any gear's decision had.
fn hilly_1_gear(s0: f64, strength: f64) -> (Option<usize>, f64) {
    let (n, epsilon, omega) = (7.0, 0.35, std::f64::consts::FRAC_PI_4);
    let f = epsilon * (n * omega).powi(2) / (2.0 * std::f64::consts::PI);
    let mut closest = f64::INFINITY;
    let mut chosen = None;
    for a in 1..7 {
        let a_f = a as f64;
        let margins = (1..=7).map(|k| {
            let s = s0 + k as f64 * epsilon * (n - a_f) / n;
            let load = n * stretched_hill_load(s);
            load.min(a_f * strength - load) - (n - a_f) * f
        });
        let worst = margins.fold(f64::INFINITY, f64::min);
        closest = closest.min(worst.abs());
        if worst >= 0.0 && chosen.is_none() {
            chosen = Some(a);
        }
    }
    (chosen, closest)
}

#[test]
fn hillys_gear_shift_chooses_the_gears_its_rule_gives_on_the_hill() {
    // Each of the simulation and the theory runs its own controller on its
    // own centre of mass; every gear is checked against (2.93) computed
    // here from the hill's formula. Measured: gears 1111111111134555, speed
    // 1.2e-8 relative, Σλ 0.45 % RMS.
    let file = "scenes/hilly_gear_shift_strong_spikes.ron";
    let report = run(Scene::load(Path::new(file)).expect("scene"));
    let w = &report.worms[0];
    let (sim, theory) = (
        w.sim.control.as_ref().unwrap(),
        w.theory.control.as_ref().unwrap(),
    );
    assert_eq!(sim.cycles.len(), 16);
    for (a, b) in sim.cycles.iter().zip(&theory.cycles) {
        assert!((a.s - b.s).abs() < 1e-3 && a.t == b.t, "{a:?} vs {b:?}");
        let (gear, margin) = hilly_1_gear(a.s, 1000.0);
        // A decision within 1e-3 of its bound could go either way on the
        // profile's chords; none is that close (measured: 0.018 at least).
        assert!(margin > 1e-3, "{a:?}: a tie");
        assert_eq!(Some(a.resting), gear, "{a:?}");
        assert_eq!(b.resting, a.resting, "{b:?}");
    }
    let gears = sim.gears();
    assert!(
        gears.starts_with("111") && gears.ends_with('5'),
        "{gears}: the hill flattens ahead"
    );
    assert!(w.relative_error < 1e-7, "{w:?}");
    assert!(w.sim.spike_force_rms_error.expect("kinematic") < 0.01);
    // The mean speed is ε l0 Σ (N − a)/(L T) over the cycles it averages (all but the first).
    let strokes: f64 = sim.cycles[1..]
        .iter()
        .map(|c| 0.35 * (7 - c.resting) as f64)
        .sum();
    let expected = strokes / (15.0 * 8.0);
    assert!(
        (w.theory.mean_speed / expected - 1.0).abs() < 1e-6,
        "{} vs {expected}",
        w.theory.mean_speed
    );
    assert!(
        report
            .table()
            .contains(&format!("gears (a per cycle) sim {gears}"))
    );
    // `vermis theory` runs the same controller on the same theory.
    let scene = Scene::load(Path::new(file)).expect("scene");
    let prediction = &vermis::report::prediction::predict(&scene)[0];
    assert_eq!(prediction.control.as_ref().unwrap().gears(), theory.gears());
    assert!((prediction.mean_speed - w.theory.mean_speed).abs() < 1e-9 * w.theory.mean_speed);
}

#[test]
fn a_gear_schedule_changes_gears_at_the_first_cycle_end_after_its_times() {
    let text = std::fs::read_to_string("scenes/hill_2_36_gentle.ron")
        .expect("scene")
        .edit(
            "period: 8.0),",
            "period: 8.0),\n        control: GearSchedule([(at: 12.0, resting: 4), (at: 40.0, resting: 5)]),",
        )
        .edit("duration: 80.0", "duration: 64.0");
    let w = &run(scene(&text)).worms[0];
    let sim = w.sim.control.as_ref().unwrap();
    assert_eq!(sim.gears(), "66444555");
    assert_eq!(w.theory.control.as_ref().unwrap().gears(), "66444555");
    assert!(w.relative_error < 5e-3, "{w:?}");
}

#[test]
fn on_a_curve_the_printed_thresholds_bound_the_local_load_and_say_so() {
    // Example 2.36 stretched, a = 6: (2.49) gives Γ0 = 0.240528 as a bound
    // on the local load Γ(s*), which is ≥ 0.3 along the hill. The period
    // scan puts the head at s = 0 (−5.090062 on this hill, −0.8001 on
    // Example 2.39), which was printed beside Γ* = 0 of the constant loads.
    use vermis::gait::Gait;
    use vermis::theory::thresholds::local_thresholds;
    for file in ["scenes/hill_2_36_gentle.ron", "scenes/example_2_39.ron"] {
        let scene = Scene::load(Path::new(file)).expect("shipped scene loads");
        let spec = &scene.worms[0];
        let model = spec.model(&scene.physics, &scene.terrain);
        let Gait::Constructed(gait) = spec.gait() else {
            panic!("{file}: a constructed gait");
        };
        let closed = gait.data().no_skid_load(model.mass, model.drag);
        let scanned = local_thresholds(&spec.gait(), &model)
            .expect("a curved terrain")
            .no_skid_load;
        assert!(
            (scanned - closed).abs() <= 1e-5,
            "{file}: scanned Γ0 {scanned} vs (2.49) {closed}"
        );
    }
    let scene = Scene::load(Path::new("scenes/hill_2_36_gentle.ron")).expect("loads");
    let printed = vermis::report::prediction::predict(&scene)[0].to_string();
    let line = |label: &str| {
        printed
            .lines()
            .find(|l| l.contains(label))
            .map(str::to_string)
    };
    for (label, value) in [
        ("Γ* (constant loads)", "0.000000"),
        ("no-skid threshold Γ0 (2.49) on Γ(s*)", "0.240528"),
        ("closed forms (on the local load Γ(s*)", "Γ0 = 0.240528"),
    ] {
        let found = line(label).unwrap_or_else(|| panic!("no `{label}` in\n{printed}"));
        assert!(found.contains(value), "{found}");
    }
    assert!(!printed.contains("(loads + slope)"), "{printed}");
}
