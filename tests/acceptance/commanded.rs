//! Link rates commanded step by step (`Gait::Commanded` through
//! `Session::set_gait`): the simulation and its theory follow them, rate
//! jumps included.

use crate::support::Edit;
use std::path::Path;
use std::sync::Arc;

use vermis::gait::{CommandedLinks, Gait};
use vermis::scene::Scene;
use vermis::session::Session;
use vermis::theory::LinkProgram;

/// The shipped N = 7 worm (ideal spikes, no drag) for `duration` at `dt`.
fn book_worm(duration: f64, dt: f64) -> Session {
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("the shipped scene");
    let edited = text
        .edit("duration: 20.0", &format!("duration: {duration}"))
        .edit("physics: (dt: 0.001)", &format!("physics: (dt: {dt})"));
    let scene = Scene::parse(&edited, Path::new("book.ron")).unwrap_or_else(|e| panic!("{e}"));
    Session::new(scene)
}

/// Runs `session` to its end, commanding every link the rates `cycle[k]`
/// (the same for all links) in turn for `hold` seconds each; the largest
/// |x_i − theory| on the way.
fn command(session: &mut Session, cycle: &[f64], hold: f64) -> f64 {
    let steps = (hold / session.world.dt()).round() as u64;
    let mut worst = 0.0_f64;
    let mut theory = Vec::new();
    for k in 0.. {
        if !session.is_running() {
            break;
        }
        let now = session.world.time();
        let gait = Arc::clone(&session.world.worms[0].gait);
        let start = (0..6).map(|j| gait.link(j, now).length).collect();
        let rates = [cycle[k % cycle.len()]; 6];
        let strokes = (0..6).map(|_| (0.9, 1.0)).collect();
        let commanded = CommandedLinks::new(now, start, &rates, strokes, 1.0 / 7.0);
        session
            .set_gait(0, Arc::new(Gait::Commanded(commanded)))
            .expect("six links, as the worm");
        for _ in 0..steps {
            session.advance();
        }
        session.theories[0].positions_into(&mut theory);
        let measured = &session.latest[0].positions;
        let off = measured.iter().zip(&theory).map(|(x, y)| (x - y).abs());
        worst = off.fold(worst, f64::max);
    }
    worst
}

#[test]
fn contracting_and_extending_in_phase_moves_the_head_by_the_extensions() {
    // Contracting, the head rests and the rest close up on it; extending,
    // the tail rests and the head moves on by the six links' 0.04 each: in
    // 3 s of 0.2 s halves, seven extensions put the head at 7 · 0.24.
    let mut session = book_worm(3.0, 1e-3);
    let worst = command(&mut session, &[-0.2, 0.2], 0.2);
    let head = session.latest[0].positions[0];
    // Measured 7e-15 off; no skidding here, so the theory's points sit at
    // the same places (measured 3e-13 apart).
    assert!((head - 1.68).abs() < 1e-12, "x_0(3) = {head}");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn stopping_a_stroke_short_skids_the_worm_and_both_sides_agree() {
    // Rates that drop to 0 mid-stroke leave the moving points' momentum:
    // the worm skids on, and the theory crosses each command's jump as it
    // crosses a break. The simulation converges to it in first order
    // (measured 4.3e-3 at dt = 1e-3 and 4.3e-4 at 1e-4).
    let cycle = [-0.2, 0.0, 0.2, 0.0];
    let coarse = command(&mut book_worm(3.0, 1e-3), &cycle, 0.1);
    let fine = command(&mut book_worm(3.0, 1e-4), &cycle, 0.1);
    assert!(fine < 1.3e-3, "{fine}");
    assert!(fine < coarse / 5.0, "{coarse} -> {fine}");
}
