//! Herds: a scene of many worms runs as groups of worms stepped in
//! parallel, and its report and trajectory are those of the one world it
//! describes, in the scene's order.

use std::path::Path;

use vermis::plugin::headless::{WORMS_PER_SIMULATION, run_headless};
use vermis::scene::Scene;

/// `worms` copies of the shipped N = 7 worm at dt = 1/60, spread along the
/// ground, each with its own load so that their speeds differ.
fn herd(worms: usize, one_world: bool) -> Scene {
    Scene::parse(&herd_text(worms, one_world), Path::new("herd.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene()
}

/// The scene text of [`herd`].
fn herd_text(worms: usize, one_world: bool) -> String {
    let worm = |w: usize| {
        format!(
            "(name: \"w{w}\", points: 7, mass: 1.0, rest_length: 1.0, start: {start}, load: {load},
              gait: Constructed(resting: {resting}, wave: HeadToTail, amplitude: 0.1, period: 1.0, smoothness: D2))",
            start = 10.0 * w as f64,
            load = 14.0 + 0.5 * w as f64,
            resting = 2 + w % 3,
        )
    };
    let list: Vec<String> = (0..worms).map(worm).collect();
    format!(
        "(name: \"herd\", duration: 4.0, physics: (dt: 0.016666666666666666, one_world: {one_world}),
          terrain: (shape: Flat, ground: Spikes), worms: [{}], output: (sample_every: 0.1))",
        list.join(",")
    )
}

#[test]
fn a_herd_runs_bit_for_bit_alike_on_one_core_and_on_all() {
    // The plugin steps a herd's simulations in parallel on Bevy's compute
    // pool, one task per simulation, as many threads as the process may
    // use: `vermis run` pinned to one core against the same run on every
    // core (two in CI) writes the same trajectory and report.
    let dir = crate::support::tempdir().expect("temp dir");
    let scene = dir.path().join("herd.ron");
    std::fs::write(&scene, herd_text(3 * WORMS_PER_SIMULATION + 4, false)).expect("scene");
    let run = |cores: Option<&str>, out: &str| {
        let out = dir.path().join(out);
        let mut command = match cores {
            Some(cores) => {
                let mut taskset = std::process::Command::new("taskset");
                taskset.args(["-c", cores, env!("CARGO_BIN_EXE_vermis")]);
                taskset
            }
            None => std::process::Command::new(env!("CARGO_BIN_EXE_vermis")),
        };
        let status = command
            .args([
                "run",
                &scene.display().to_string(),
                "--out",
                &out.display().to_string(),
            ])
            .output()
            .expect("vermis runs");
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let report: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("report.json")).expect("report"),
        )
        .expect("json");
        let mut report = report.as_object().expect("an object").clone();
        report.remove("wall_seconds");
        report.remove("real_time_factor");
        (
            report,
            std::fs::read(out.join("trajectory.csv")).expect("trajectory"),
        )
    };
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    assert!(
        cores >= 2,
        "the comparison needs two cores, the machine has {cores}"
    );
    let (one, all) = (run(Some("0"), "one"), run(None, "all"));
    assert!(
        one.0 == all.0,
        "report.json differs between one core and {cores}"
    );
    assert!(
        one.1 == all.1,
        "trajectory.csv differs between one core and {cores}"
    );
}

#[test]
fn a_herd_runs_in_groups_and_reports_as_one_world() {
    let worms = 3 * WORMS_PER_SIMULATION + 4;
    let mut split =
        run_headless(crate::support::valid(herd(worms, false)), |_, _| {}).expect("no blow-up");
    let mut whole =
        run_headless(crate::support::valid(herd(worms, true)), |_, _| {}).expect("no blow-up");
    assert_eq!(split.sessions.len(), 4, "groups of {WORMS_PER_SIMULATION}");
    assert_eq!(whole.sessions.len(), 1, "one_world keeps one simulation");
    let (a, b) = (split.report("herd"), whole.report("herd"));
    assert_eq!(a.scene, "herd");
    assert_eq!(a.steps, b.steps);
    let names =
        |r: &vermis::report::Report| r.worms.iter().map(|w| w.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "the scene's order");
    // Worms never touch each other: a worm's world is the same physics
    // alone or among the others; only the solver's batching of the
    // independent islands may differ, at round-off.
    for (a, b) in a.worms.iter().zip(&b.worms) {
        let (va, vb) = (a.sim.mean_speed, b.sim.mean_speed);
        assert!(
            (va - vb).abs() <= 1e-12 * vb.abs().max(1.0),
            "{}: {va} vs {vb}",
            a.name
        );
        assert_eq!(a.theory.mean_speed, b.theory.mean_speed, "{}", a.name);
    }
    let (ra, rb) = (split.take_recorder(), whole.take_recorder());
    assert_eq!(ra.names, rb.names);
    assert_eq!(ra.times(), rb.times());
    let header = |r: &vermis::report::Recorder| vermis::report::write::csv_header(r);
    assert_eq!(
        header(&ra),
        header(&rb),
        "trajectory.csv has the same columns"
    );
    for w in 0..worms {
        let last = ra.len() - 1;
        let (pa, pb) = (
            ra.sample(last, w).positions(),
            rb.sample(last, w).positions(),
        );
        for (x, y) in pa.iter().zip(pb) {
            assert!((x - y).abs() < 1e-9, "worm {w}: {x} vs {y}");
        }
    }
}

/// Everything of a report but the wall clock.
fn without_wall_clock(report: &vermis::report::Report) -> String {
    let mut value = serde_json::to_value(report).expect("a report serialises");
    for field in ["wall_seconds", "real_time_factor"] {
        value.as_object_mut().map(|o| o.remove(field));
    }
    value.to_string()
}

#[test]
fn a_herd_run_without_bevy_is_the_plugins_run() {
    let worms = 2 * WORMS_PER_SIMULATION + 3;
    let scene = crate::support::valid(herd(worms, false));
    let mut plugin = run_headless(scene.clone(), |_, _| {}).expect("no blow-up");
    let mut plain = vermis::run::run_scene(scene).expect("no blow-up");
    assert_eq!(plain.sessions.len(), 3, "the same worlds");
    // The same steps in the same order: equal bit for bit.
    assert_eq!(
        without_wall_clock(&plain.report("herd")),
        without_wall_clock(&plugin.report("herd"))
    );
    let (a, b) = (plain.take_recorder(), plugin.take_recorder());
    assert_eq!(a.times(), b.times());
    for w in 0..worms {
        let rows = |r: &vermis::report::Recorder| {
            r.worm(w)
                .flat_map(|(_, s)| s.positions().to_vec())
                .collect::<Vec<f64>>()
        };
        assert_eq!(rows(&a), rows(&b), "worm {w}");
    }
}
