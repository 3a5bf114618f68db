//! The rapier worm against the theory (issue acceptance numbers).

use std::path::Path;

use vermis::report::Report;
use vermis::scene::Scene;
use vermis::session::Session;

/// Parses a scene written inline.
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("inline.ron")).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs a scene to the end outside Bevy and reports it.
pub fn run(scene: Scene) -> Report {
    let mut session = Session::new(scene);
    session.run_to_end().unwrap_or_else(|e| panic!("{e}"));
    session.report(1.0)
}

/// A constructed-gait worm with the data of the spec's cases (m = 1, l0 = 1, T = 1).
pub fn constructed_scene(
    points: usize,
    resting: usize,
    wave: &str,
    amplitude: f64,
    smoothness: &str,
    load: f64,
    drag: f64,
    dt: f64,
    duration: f64,
) -> Scene {
    scene(&format!(
        "(name: \"N{points} a{resting}\", duration: {duration}, physics: (dt: {dt}),
          worms: [(name: \"w\", points: {points}, mass: 1.0, rest_length: 1.0, drag: {drag}, load: {load},
                   gait: Constructed(resting: {resting}, wave: {wave}, amplitude: {amplitude}, period: 1.0, smoothness: {smoothness}))])"
    ))
}

#[test]
fn explore() {
    use vermis::theory::thresholds::scan_period;
    for dt in [1e-3, 1.0 / 60.0] {
        for (n, a) in [(2, 1), (3, 1), (3, 2), (4, 1), (4, 2), (4, 3), (7, 4)] {
            for wave in ["HeadToTail", "TailToHead"] {
                let probe = constructed_scene(n, a, wave, 0.1, "D2", 0.0, 0.0, dt, 5.0);
                let spec = &probe.worms[0];
                let g0 = scan_period(
                    &spec.gait(),
                    &spec.model(&probe.physics, probe.terrain.shape),
                )
                .no_skid_load;
                let r = run(constructed_scene(
                    n,
                    a,
                    wave,
                    0.1,
                    "D2",
                    1.5 * g0,
                    0.0,
                    dt,
                    8.0,
                ));
                let w = &r.worms[0];
                println!(
                    "dt={dt:.4} N={n} a={a} {wave:10} err={:.2e} slip={:.2e} track={:.2e} rest={:.3} force={:?}",
                    w.relative_error,
                    w.sim.max_backslip,
                    w.sim.link_tracking_error,
                    w.sim.resting_set_agreement,
                    w.sim.spike_force_rms_error
                );
            }
        }
        for (k0, load) in [(5.0, 0.0), (10.0, 0.0), (5.0, 2.0), (0.0, 0.0)] {
            let r = run(constructed_scene(
                3,
                1,
                "TailToHead",
                0.2,
                "D1",
                load,
                k0,
                dt,
                20.0,
            ));
            let w = &r.worms[0];
            println!(
                "dt={dt:.4} V8 k0={k0} G={load} sim={:.5} theory={:.5} err={:.2e} skid sim={:.3} th={:.3}",
                w.sim.mean_speed,
                w.theory.mean_speed,
                w.relative_error,
                w.sim.skid_fraction,
                w.theory.skid_fraction
            );
        }
        for (k0, load) in [(0.0, 0.0), (0.0, 5.0), (5.0, 0.0), (5.0, 5.0)] {
            let r = run(constructed_scene(
                7,
                4,
                "HeadToTail",
                0.1,
                "D2",
                load,
                k0,
                dt,
                20.0,
            ));
            let w = &r.worms[0];
            println!(
                "dt={dt:.4} V10 k0={k0} G={load} sim={:.5} theory={:.5} err={:.2e}",
                w.sim.mean_speed, w.theory.mean_speed, w.relative_error
            );
        }
    }
}

#[test]
fn profile_split() {
    use std::time::Instant;
    let s = constructed_scene(7, 4, "HeadToTail", 0.1, "D2", 19.8, 0.0, 1e-3, 5.0);
    let mut session = Session::new(s.clone());
    let t = Instant::now();
    for _ in 0..5000 {
        session.world.apply_drives();
        session.world.step();
    }
    println!(
        "physics only: {:.1} us/step",
        t.elapsed().as_secs_f64() / 5000.0 * 1e6
    );
    let mut theory = vermis::theory::CentralEquation::new(
        s.worms[0].model(&s.physics, s.terrain.shape),
        std::sync::Arc::new(s.worms[0].gait()),
        0.0,
    );
    let t = Instant::now();
    for _ in 0..5000 {
        theory.advance(1e-3);
    }
    println!(
        "theory only: {:.1} us/step",
        t.elapsed().as_secs_f64() / 5000.0 * 1e6
    );
    let mut session = Session::new(s);
    let t = Instant::now();
    session.run_to_end().unwrap();
    println!(
        "session: {:.1} us/step",
        t.elapsed().as_secs_f64() / 5000.0 * 1e6
    );
}
