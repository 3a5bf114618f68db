//! The `vermis` command end to end: the contract of docs/src/cli.md.

use std::path::Path;
use std::process::Command;

use crate::support::vermis;

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn run_writes_report_and_trajectory_per_the_contract() {
    let out = crate::support::tempdir().expect("temp dir");
    let dir = out.path().to_str().expect("utf-8 path");
    let result = vermis(&[
        "run",
        "scenes/two_point.ron",
        "--duration",
        "3",
        "--out",
        dir,
    ]);
    assert!(result.status.success(), "{}", text(&result.stderr));
    let stdout = text(&result.stdout);
    assert!(
        stdout.contains("sim speed") && stdout.contains("duo") && stdout.contains("real time"),
        "{stdout}"
    );

    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("report.json")).expect("report"),
    )
    .expect("json");
    for key in [
        "scene",
        "duration",
        "dt",
        "steps",
        "wall_seconds",
        "real_time_factor",
        "worms",
    ] {
        assert!(report.get(key).is_some(), "report.json lacks `{key}`");
    }
    assert_eq!(report["duration"], 3.0);
    assert_eq!(report["steps"], 3000);
    let worm = &report["worms"][0];
    assert_eq!(worm["name"], "duo");
    assert_eq!(worm["points"], 2);
    for key in ["mean_speed", "distance", "max_backslip"] {
        assert!(worm["sim"][key].is_f64(), "sim.{key}");
    }
    for key in ["model", "mean_speed", "distance"] {
        assert!(!worm["theory"][key].is_null(), "theory.{key}");
    }
    assert_eq!(worm["theory"]["model"], "spiky-kinematic");
    let (sim, theory) = (
        worm["sim"]["mean_speed"].as_f64().unwrap_or_default(),
        worm["theory"]["mean_speed"].as_f64().unwrap_or_default(),
    );
    assert!(
        (worm["relative_error"].as_f64().unwrap_or(1.0) - ((sim - theory) / theory).abs()).abs()
            < 1e-12
    );

    let csv = std::fs::read_to_string(out.path().join("trajectory.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(&header[..3], ["t", "duo.x0", "duo.x1"]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 301, "one row per 0.01 from 0 to 3");
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[300][0] - 3.0).abs() < 1e-12);
    // Head ahead of the tail by the link length l(t) = 1.25 − 0.25 cos 2πt.
    let l = rows[150][1] - rows[150][2];
    assert!(
        (l - (1.25 - 0.25 * (std::f64::consts::TAU * 1.5).cos())).abs() < 1e-5,
        "l(1.5) = {l}"
    );
}

#[test]
fn run_uses_out_scene_name_by_default() {
    let work = crate::support::tempdir().expect("temp dir");
    let scene = std::fs::canonicalize("scenes/two_point.ron").expect("scene");
    let result = Command::new(env!("CARGO_BIN_EXE_vermis"))
        .args(["run", scene.to_str().expect("utf-8"), "--duration", "2"])
        .current_dir(work.path())
        .output()
        .expect("runs");
    assert!(result.status.success(), "{}", text(&result.stderr));
    assert!(work.path().join("out/two-point-worm/report.json").exists());
    assert!(
        work.path()
            .join("out/two-point-worm/trajectory.csv")
            .exists()
    );
}

#[test]
fn check_accepts_good_scenes_and_refuses_bad_ones_with_exit_1() {
    let good = vermis(&["check", "scenes/gait_n7_a4.ron", "scenes/two_point.ron"]);
    assert!(good.status.success());
    assert!(text(&good.stdout).contains("ok: scenes/gait_n7_a4.ron"));
    let bad = vermis(&[
        "check",
        "scenes/two_point.ron",
        "tests/scenes/malformed/negative_mass.ron",
    ]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = text(&bad.stderr);
    assert!(
        stderr.contains(
            "tests/scenes/malformed/negative_mass.ron:8:9: worms[0].mass: must be positive"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("1 of 2 scene files are invalid"),
        "{stderr}"
    );
}

#[test]
fn theory_prints_the_prediction_alone() {
    let result = vermis(&["theory", "scenes/gait_n7_a4.ron"]);
    assert!(result.status.success());
    let stdout = text(&result.stdout);
    for expected in ["kinematic", "13.194689", "0.300000", "ω_max"] {
        assert!(
            stdout.contains(expected),
            "`{expected}` missing from:\n{stdout}"
        );
    }
    let skidding = text(&vermis(&["theory", "scenes/gait_n7_a4_skidding.ron"]).stdout);
    assert!(skidding.contains("skidding"), "{skidding}");
}

#[test]
fn bad_input_exits_1_with_a_reason() {
    for (args, reason) in [
        (
            vec!["run", "scenes/none.ron"],
            "scenes/none.ron: cannot read",
        ),
        (
            vec!["run", "scenes/two_point.ron", "--duration", "1.5"],
            "--duration 1.5: duration: must cover at least 2",
        ),
        (
            vec!["run", "scenes/two_point.ron", "--duration", "abc"],
            "invalid value 'abc'",
        ),
        (vec!["frobnicate"], "unrecognized subcommand"),
        (
            vec!["theory", "tests/scenes/malformed/unknown_field.ron"],
            "masss",
        ),
    ] {
        let result = vermis(&args);
        assert_eq!(result.status.code(), Some(1), "{args:?}");
        assert!(
            text(&result.stderr).contains(reason),
            "{args:?}: {}",
            text(&result.stderr)
        );
    }
    assert!(vermis(&["--help"]).status.success(), "help is not an error");
    assert!(!Path::new("out/none").exists());
}

/// A searchable field of scenes/gait_n7_a4.ron.
const AMPLITUDE: &str = "worms[0].gait.amplitude=0.02..0.2";

#[test]
fn hostile_arguments_end_in_a_located_error_not_a_panic() {
    let sweep = |param: &'static str| -> Vec<&'static str> {
        vec!["sweep", "scenes/two_point.ron", "--param", param]
    };
    // On the theory (fast): what is wrong is the command, never a point.
    let optimize = |param: &'static str, more: &[&'static str]| -> Vec<&'static str> {
        let scene = "scenes/gait_n7_a4.ron";
        let default = |flag: &'static str, value: &'static str| {
            if more.contains(&flag) {
                vec![]
            } else {
                vec![flag, value]
            }
        };
        let base = ["optimize", scene, "--param", param];
        let (objective, model) = (
            default("--objective", "speed"),
            default("--model", "theory"),
        );
        [
            &base[..],
            &objective,
            &model,
            more,
            &["--out", "/tmp/vermis-hostile-optimize"],
        ]
        .concat()
    };
    let cases: Vec<Vec<&str>> = vec![
        vec!["run", "scenes/two_point.ron", "--duration", "1e300"],
        vec!["run", "scenes/two_point.ron", "--duration", "NaN"],
        vec!["run", "scenes/two_point.ron", "--duration", "inf"],
        vec!["theory", "scenes/two_point.ron", "--duration", "-1"],
        sweep("worms[0].load=1:2:18446744073709551615"),
        sweep("worms[0].gait[0]=1:2:3"),
        sweep("worms[9].load=1:2:3"),
        sweep("worms[0].load=NaN:2:3"),
        [
            sweep("worms[0].load=1:2:3"),
            vec!["--param", "worms[0].mass=1:2:10000"],
        ]
        .concat(),
        vec!["check", "scenes/no_such_file.ron"],
        [sweep("worms[0].load=1:2:3"), vec!["--shard", "0/2"]].concat(),
        [
            sweep("worms[0].load=1:2:3"),
            vec!["--shard", "18446744073709551616/2"],
        ]
        .concat(),
        vec!["sweep-merge", "--out", "/tmp", "scenes"],
        vec!["sweep-merge", "--out", "/tmp", "no/such/shard"],
        optimize("worms[0].nope=0..1", &[]),
        optimize("worms[0].gait.amplitude=0.4..0.1", &[]),
        optimize("worms[0].gait.amplitude=0.1..NaN", &[]),
        optimize("worms[0].gait.amplitude", &[]),
        optimize("worms[0].gait=0..1", &[]),
        optimize("worms[0].gait.resting=1.5..1.9", &[]),
        optimize("worms[0].gait.wave=Sideways,HeadToTail", &[]),
        optimize(AMPLITUDE, &["--objective", "worms[0].theory.model"]),
        optimize(AMPLITUDE, &["--objective", "worms[0].sim.nothing"]),
        optimize(AMPLITUDE, &["--objective", "efficiency"]),
        optimize(AMPLITUDE, &["--objective", "distance"]),
        optimize(AMPLITUDE, &["--budget", "0"]),
        optimize(AMPLITUDE, &["--budget", "-1"]),
        optimize(AMPLITUDE, &["--require", "holds,fast"]),
        optimize(AMPLITUDE, &["--require", "max-force<=inf"]),
        optimize(AMPLITUDE, &["--require", "no-skid<=0.1"]),
        optimize(AMPLITUDE, &["--model", "exact"]),
        optimize(AMPLITUDE, &["--restarts", "0"]),
        optimize(AMPLITUDE, &["--restarts", "2", "--shard", "3/3"]),
        optimize(AMPLITUDE, &["--over", "worms[0].load=1..2"]),
        optimize("worms[0].gait.resting=1..6", &["--budget", "5"]),
        optimize(AMPLITUDE, &["--param", "worms[0].gait.amplitude=0.1..0.2"]),
        optimize(AMPLITUDE, &["--over", "worms[0].gait.amplitude=0.1,0.2"]),
        vec!["optimize-merge", "--out", "/tmp", "scenes"],
        vec!["optimize-merge", "--out", "/tmp", "no/such/shard"],
    ];
    for args in cases {
        let result = vermis(&args);
        let stderr = text(&result.stderr);
        assert_eq!(result.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.lines().any(|l| l.starts_with("error: ")) && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_herd_gets_sixteen_plots_and_every_worm_in_the_csv() {
    let out = crate::support::tempdir().expect("temp dir");
    let worm = |w: usize| {
        format!(
            "(name: \"w{w}\", points: 2, mass: 1.0, rest_length: 1.0, load: 5.0,
              gait: Links([Sine(mean: 1.25, amplitude: 0.25, period: 1.0, phase: -1.5707963267948966)]))"
        )
    };
    let worms: Vec<String> = (0..17).map(worm).collect();
    let scene = out.path().join("herd.ron");
    std::fs::write(
        &scene,
        format!(
            "(name: \"herd\", duration: 2.0, worms: [{}])",
            worms.join(",")
        ),
    )
    .expect("scene written");
    let dir = out.path().join("run");
    let result = vermis(&[
        "run",
        scene.to_str().expect("utf-8"),
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(result.status.success(), "{}", text(&result.stderr));
    assert!(text(&result.stdout).contains("plotted the first 16 of 17 worms"));
    let pngs = std::fs::read_dir(&dir)
        .expect("out dir")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "png"))
        })
        .count();
    assert_eq!(pngs, 16);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).expect("csv");
    assert!(csv.lines().next().is_some_and(|h| h.contains("w16.x0")));
}

#[test]
fn theory_json_is_report_json_with_only_the_theory() {
    // docs/src/cli.md: `vermis theory SCENE --json` is shaped like report.json with
    // only `worms[].theory`; its fields equal the run's (the closed forms
    // exactly, the integrated mean speed to the theories' 1e-8 difference in
    // sub-step alignment).
    let out = crate::support::tempdir().expect("temp dir");
    let dir = out.path().to_str().expect("utf-8 path");
    let scene = "scenes/gait_n7_a4.ron";
    let run = vermis(&["run", scene, "--duration", "3", "--out", dir]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let theory = vermis(&["theory", scene, "--duration", "3", "--json"]);
    assert!(theory.status.success(), "{}", text(&theory.stderr));
    let predicted: serde_json::Value =
        serde_json::from_slice(&theory.stdout).expect("theory --json prints JSON");
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.path().join("report.json")).expect("report.json"),
    )
    .expect("report.json is JSON");
    assert_eq!(predicted["scene"], report["scene"]);
    let (ours, run) = (&predicted["worms"][0], &report["worms"][0]);
    assert_eq!(ours["name"], run["name"]);
    assert!(ours.get("sim").is_none(), "no simulation in a prediction");
    for key in [
        "model",
        "kinematic_mean_speed",
        "mean_load",
        "sigma_min",
        "no_skid_load",
        "spike_strength_bound",
    ] {
        assert_eq!(ours["theory"][key], run["theory"][key], "theory.{key}");
    }
    let speed = |v: &serde_json::Value| v["theory"]["mean_speed"].as_f64().unwrap_or(f64::NAN);
    assert!(
        (speed(ours) - speed(run)).abs() < 1e-6,
        "{} vs {}",
        speed(ours),
        speed(run)
    );
}
