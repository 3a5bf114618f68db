//! Ground that can give way, solved exactly: the chain solve of a
//! kinematic worm (`physics::chain`) on its own, and the worms it lets
//! walk at the default solver settings.

use crate::support::Edit;
use std::path::Path;

use vermis::physics::chain::{ChainPoint, ChainSolver};
use vermis::report::Report;
use vermis::scene::Scene;
use vermis::theory::ground::{Coulomb, GroundLaw, Slip, StepLaw, Viscous};

use crate::physics::{run, scene};
use crate::support::{assert_abs, assert_rel};

const DT: f64 = 1e-3;

/// A point of unit mass at rest at the step's start, on a straight terrain.
fn point(force: f64, offset: f64, law: StepLaw) -> ChainPoint {
    ChainPoint {
        mass: 1.0,
        velocity: 0.0,
        force,
        offset,
        link_ahead: 1.0,
        link_behind: 1.0,
        drag: 0.0,
        law,
    }
}

/// A resting spike of strength λ̂ (spec 01 §4.3): it holds up to λ̂ backward.
fn spike(strength: f64) -> StepLaw {
    GroundLaw::Coulomb(Coulomb::finite_spike(strength)).step_law(Slip::Resting)
}

fn solve(points: Vec<ChainPoint>) -> ChainSolver {
    let mut solver = ChainSolver::default();
    solver.points = points;
    solver.solve(DT, 1.0);
    solver
}

/// Newton for every point: m (v − u)/dt = F + g + μ_behind·(link ahead) − μ_ahead.
fn assert_newton(solver: &ChainSolver) {
    let s = &solver.solution;
    for (i, p) in solver.points.iter().enumerate() {
        let pulled = if i == 0 { 0.0 } else { s.links[i - 1] };
        let pushed = s.links.get(i).copied().unwrap_or(0.0);
        let net = p.force + s.ground[i] + pulled - pushed;
        assert_abs(
            p.mass * (s.velocities[i] - p.velocity) / DT,
            net,
            1e-9,
            "Newton",
        );
    }
}

#[test]
fn resting_points_share_a_load_equally_each_within_its_own_bound() {
    // 40 backward on four resting spikes, one of them weak (5): it carries
    // its strength, the others the rest equally, 35/3 each.
    let points = [5.0, 20.0, 20.0, 20.0]
        .map(|strength| point(-10.0, 0.0, spike(strength)))
        .to_vec();
    let solver = solve(points);
    let s = &solver.solution;
    assert_eq!(s.speed, 0.0);
    assert!(s.resting.iter().all(|&r| r));
    assert_abs(s.ground[0], 5.0, 1e-12, "the weak spike at its strength");
    for g in &s.ground[1..] {
        assert_abs(*g, 35.0 / 3.0, 1e-12, "an equal share");
    }
    assert_newton(&solver);
}

#[test]
fn a_chain_whose_spikes_together_cannot_hold_it_slides_back_against_all_of_them() {
    // 68 against 5 + 3·20 = 65: every spike gives its strength and the
    // chain loses 3/4 of a unit of speed per second.
    let points = [5.0, 20.0, 20.0, 20.0]
        .map(|strength| point(-17.0, 0.0, spike(strength)))
        .to_vec();
    let solver = solve(points);
    let s = &solver.solution;
    assert_abs(s.speed, -0.75 * DT, 1e-15, "V");
    assert!(s.resting.iter().all(|&r| !r));
    assert_eq!(s.ground, vec![5.0, 20.0, 20.0, 20.0]);
    assert_newton(&solver);
}

#[test]
fn a_point_moving_ahead_slides_on_its_law_while_the_others_rest() {
    // The head strokes forward at 0.2 relative to the resting tail (offset
    // −0.2 for the tail), on Coulomb ground with a forward sliding force of
    // 1; the tail's ratchet carries it: V = 0.2, the tail at rest.
    let coulomb = GroundLaw::Coulomb(Coulomb {
        static_backward: 10.0,
        static_forward: 2.0,
        backward: 3.0,
        forward: 1.0,
    })
    .step_law(Slip::Forward);
    let solver = solve(vec![
        point(0.0, 0.0, coulomb),
        point(0.0, -0.2, GroundLaw::Ratchet.step_law(Slip::Resting)),
    ]);
    let s = &solver.solution;
    assert_abs(s.speed, 0.2, 1e-15, "V");
    assert_eq!(s.resting, vec![false, true]);
    assert_abs(s.ground[0], -1.0, 1e-12, "the head's sliding friction");
    // The tail stops the chain: it takes the head's momentum and friction.
    assert_abs(s.ground[1], 1.0 + 0.2 / DT, 1e-9, "the ratchet's reaction");
    assert_newton(&solver);
}

#[test]
fn viscous_ground_and_drag_act_on_the_velocity_at_the_steps_end() {
    // Backward Euler: (m/dt + k + k0) v = m u/dt + F, with k the law's
    // backward drag as the point slides back.
    let viscous = GroundLaw::Viscous(Viscous {
        backward: 4.0,
        forward: 1.0,
    })
    .step_law(Slip::Resting);
    let mut p = point(-3.0, 0.0, viscous);
    p.velocity = -0.5;
    p.drag = 2.0;
    let solver = solve(vec![p]);
    let expected = (-0.5 / DT - 3.0) / (1.0 / DT + 4.0 + 2.0);
    assert_abs(solver.solution.speed, expected, 1e-15, "v");
    assert_abs(solver.solution.ground[0], -4.0 * expected, 1e-12, "−k v");
}

/// The book's N = 7, a = 4 worm (Example 2.21, load 19.792) on spikes of
/// strength λ̂ instead of ideal ones; it needs λ̂ ≥ 57.73.
fn finite_spike_worm(strength: f64, physics: &str) -> Report {
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron")
        .expect("scene")
        .edit(
            "physics: (dt: 0.001)",
            &format!("physics: (dt: 0.001{physics})"),
        )
        .edit(
            "ground: Spikes",
            &format!("ground: FiniteSpikes(strength: {strength})"),
        );
    assert!(text.contains("FiniteSpikes"), "the edit must apply");
    run(scene(&text))
}

#[test]
fn spikes_just_above_their_bound_hold_the_worm_at_the_default_settings() {
    // Measured: 0.3 to 1.8e-9 at every strength, also at one PGS iteration.
    for (strength, physics) in [
        (58.5, ""),
        (62.0, ""),
        (100.0, ""),
        (58.5, ", solver_iterations: 1"),
    ] {
        let report = finite_spike_worm(strength, physics);
        let w = &report.worms[0];
        assert_rel(
            w.sim.mean_speed,
            0.3,
            1e-7,
            &format!("λ̂ = {strength}{physics}"),
        );
        assert_eq!(
            w.sim.overload_fraction, 0.0,
            "λ̂ = {strength}: no spike gives way"
        );
    }
}

#[test]
fn spikes_well_below_their_bound_give_way_as_the_theory_says() {
    // λ̂ = 40: the worm runs away backwards at −207.265; measured 4.0e-5.
    let w = &finite_spike_worm(40.0, "").worms[0];
    assert!(w.theory.mean_speed < -200.0, "{}", w.theory.mean_speed);
    assert_rel(w.sim.mean_speed, w.theory.mean_speed, 2e-4, "λ̂ = 40");
}

#[test]
fn two_hundred_cells_move_as_their_theory_at_the_default_settings() {
    // Example 2.31's wave through 200 cells: measured 1.3e-6 relative.
    let w = &run(Scene::load(Path::new("scenes/soliton_2_31.ron")).expect("scene")).worms[0];
    assert_eq!(w.points, 200);
    assert_rel(w.sim.mean_speed, w.theory.mean_speed, 1e-5, "200 cells");
}
