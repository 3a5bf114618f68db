//! Parameter sweeps: grid construction, rows equal to single runs, failing
//! grid points as error rows, determinism, and the CLI.

use std::path::Path;

use vermis::session::Session;
use vermis::sweep::{Shard, SweepParam, grid, run_sweep, scene_at};

const SCENE: &str = "scenes/two_point.ron";

fn params(specs: &[&str]) -> Vec<SweepParam> {
    specs
        .iter()
        .map(|s| SweepParam::parse(s).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

#[test]
fn parameters_are_evenly_spaced_and_the_grid_is_their_product() {
    assert_eq!(
        SweepParam::parse("a=0.05:0.4:8").map(|p| p.values.len()),
        Ok(8)
    );
    assert_eq!(
        SweepParam::parse("a=1:2:3").map(|p| p.values),
        Ok(vec![1.0, 1.5, 2.0])
    );
    assert_eq!(
        SweepParam::parse("a=4:9:1").map(|p| p.values),
        Ok(vec![4.0])
    );
    for bad in ["a", "a=1:2", "a=1:2:0", "a=x:2:3", "=1:2:3", "a=1:2:3:4"] {
        assert!(SweepParam::parse(bad).is_err(), "`{bad}` must be refused");
    }
    let g = grid(&params(&["a=1:2:2", "b=10:30:3"]));
    assert_eq!(
        g,
        vec![
            vec![1.0, 10.0],
            vec![1.0, 20.0],
            vec![1.0, 30.0],
            vec![2.0, 10.0],
            vec![2.0, 20.0],
            vec![2.0, 30.0]
        ]
    );
}

#[test]
fn every_row_equals_a_single_run_and_bad_points_become_error_rows() {
    let text = std::fs::read_to_string(SCENE).expect("scene");
    let file = Path::new(SCENE);
    // Amplitude 1.5 makes the link as short as −0.25: that grid point must fail alone.
    let p = params(&[
        "worms[0].gait[0].amplitude=0.15:1.5:3",
        "worms[0].load=3:6:2",
    ]);
    let rows = run_sweep(&text, file, &p, Some(3.0), Shard::WHOLE, &|| {});
    assert_eq!(rows.len(), 6);
    for row in &rows {
        if row.values[0] > 1.0 {
            let error = row.result.as_ref().expect_err("link length ≤ 0");
            assert!(error.contains("as short as"), "{error}");
            continue;
        }
        let mut scene = (scene_at(&text, file, &p, &row.values, None))
            .expect("valid point")
            .into_scene();
        scene.duration = 3.0;
        let mut single = Session::new(crate::support::valid(scene));
        single.run_to_end().expect("no blow-up");
        let expected = &single.report(1.0).worms[0];
        let got = row.result.as_ref().expect("run");
        assert_eq!(
            (got.sim_mean_speed, got.theory_mean_speed),
            (expected.sim.mean_speed, expected.theory.mean_speed)
        );
        assert_eq!(got.max_backslip, expected.sim.max_backslip);
    }
    // Amplitude 0.15 has Γ0 = m ε l0 ω²/2 = 2.96 < 6: kinematic, speed ε l0 ω/π = 0.3.
    let speed = rows[1]
        .result
        .as_ref()
        .map(|r| r.sim_mean_speed)
        .unwrap_or(f64::NAN);
    assert!((speed - 0.3).abs() < 1e-3, "ε = 0.15, Γ = 6: {speed}");
}

#[test]
fn the_same_sweep_gives_the_same_rows_but_for_wall_time() {
    let text = std::fs::read_to_string(SCENE).expect("scene");
    let p = params(&["worms[0].load=2:6:3"]);
    let strip = |rows: Vec<vermis::sweep::SweepRow>| {
        rows.into_iter()
            .map(|mut r| {
                if let Ok(s) = &mut r.result {
                    s.real_time_factor = 0.0;
                }
                r
            })
            .collect::<Vec<_>>()
    };
    let sweep = || run_sweep(&text, Path::new(SCENE), &p, Some(2.0), Shard::WHOLE, &|| {});
    assert_eq!(strip(sweep()), strip(sweep()));
}

#[cfg(feature = "cli")]
#[test]
fn cli_sweep_writes_csv_and_png() {
    use std::process::Command;
    let out = crate::support::tempdir().expect("temp dir");
    let dir = out.path().to_str().expect("utf-8");
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_vermis"))
            .args(args)
            .output()
            .expect("runs")
    };
    let ok = run(&[
        "sweep",
        SCENE,
        "--param",
        "worms[0].load=3:6:3",
        "--duration",
        "2",
        "--out",
        dir,
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let csv = std::fs::read_to_string(out.path().join("sweep.csv")).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(
        lines[0].starts_with("worms[0].load,worm,sim_mean_speed,theory_mean_speed,relative_error")
    );
    assert!(
        lines[1].starts_with("3,duo,") && lines[3].starts_with("6,duo,"),
        "{csv}"
    );
    let png = std::fs::read(out.path().join("sweep.png")).expect("png");
    assert_eq!(&png[1..4], b"PNG");
    let bad = run(&[
        "sweep",
        SCENE,
        "--param",
        "worms[0].masss=1:2:2",
        "--out",
        dir,
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("`worms[0].masss` is not written out"));
}

#[test]
fn a_swept_path_changes_exactly_the_value_it_names() {
    use vermis::scene::overrides::set_number;
    use vermis::scene::{Load, Scene, Spikes};
    let file = Path::new("scenes/harmonic_n5_spikes_134.ron");
    let text = std::fs::read_to_string(file).expect("scene");
    let base = Scene::parse(&text, file).expect("valid");
    let changed = |path: &str, value: f64| {
        let text = set_number(&text, path, value).unwrap_or_else(|e| panic!("{path}: {e}"));
        Scene::parse(&text, file).unwrap_or_else(|e| panic!("{path}: {e}"))
    };
    // A list element: the second spike, nothing else (it used to rewrite `load`).
    let mut expected = base.clone().into_scene();
    expected.worms[0].spikes = Spikes::Points(vec![1, 2, 4]);
    assert_eq!(changed("worms[0].spikes[1]", 2.0).into_scene(), expected);
    // A field of one list element of a `Links` gait.
    let swept = changed("worms[0].gait[2].amplitude", 0.125);
    let link = |s: &Scene, j| match &s.worms[0].gait {
        Some(vermis::scene::GaitSpec::Links(links)) => links[j],
        other => panic!("{other:?}"),
    };
    assert_eq!(link(&swept, 2).amplitude, 0.125);
    for j in [0, 1, 3] {
        assert_eq!(link(&swept, j), link(&base, j), "link {j} untouched");
    }
    assert_eq!(swept.worms[0].load, Load::Uniform(11.9764));
    // A whole program is not a number: refused with what it holds.
    let refused = set_number(&text, "worms[0].gait[0]", 1.0).expect_err("not a number");
    assert!(refused.contains("holds `Sine(mean"), "{refused}");
    // A patch bound.
    let patches = std::fs::read_to_string("scenes/patches.ron").expect("scene");
    let moved = set_number(&patches, "terrain.patches[1].from", 8.5).expect("a number");
    let moved = Scene::parse(&moved, Path::new("patches.ron")).expect("valid");
    assert_eq!(moved.terrain.patches[1].from, 8.5);
    assert_eq!(moved.terrain.patches[0].from, 2.0);
}

#[test]
fn hostile_grids_are_refused_before_they_run() {
    assert!(SweepParam::parse("a=1:2:18446744073709551615").is_err());
    let scene = vermis::scene::Scene::load(Path::new(SCENE)).expect("scene");
    let wide = params(&["a=1:2:200", "b=1:2:200"]);
    let error = vermis::sweep::check_size(&wide, &scene).expect_err("40000 runs");
    assert!(error.contains("more than 10000 points"), "{error}");
    let long = params(&["a=1:2:5000"]);
    let long_scene = scene
        .clone()
        .with_duration(Some(2e4))
        .expect("a valid duration");
    let error = vermis::sweep::check_size(&long, &long_scene).expect_err("1e11 steps");
    assert!(error.contains("more than the 2e9"), "{error}");
}

#[test]
fn the_theory_curve_honours_the_sweeps_duration() {
    use vermis::report::prediction::predict;
    use vermis::sweep::theory_curve;
    // STOKY starts from rest: its mean speed over 3 s is below that over 40 s.
    let file = Path::new("scenes/stoky_n1.ron");
    let text = std::fs::read_to_string(file).expect("scene");
    let p = params(&["worms[0].mass=0.5:1.5:2"]);
    let curve = |duration| theory_curve(&text, file, &p, &[], 3, duration);
    let short = curve(Some(3.0));
    let whole = curve(None);
    for (k, (x, v)) in short.iter().enumerate() {
        let scene = scene_at(&text, file, &p, &[*x], Some(3.0)).expect("valid");
        assert_eq!(*v, predict(&scene)[0].mean_speed, "mass {x}");
        assert!(
            *v < whole[k].1 - 1e-3,
            "mass {x}: 3 s {v} vs 40 s {}",
            whole[k].1
        );
    }
}

#[test]
fn the_spike_strength_sweep_agrees_with_its_theory_at_every_point() {
    // README's sweep figure: λ̂ from 25 to 60 on Example 2.19's gait 1.
    let file = Path::new("scenes/finite_spikes_n3_a1.ron");
    let text = std::fs::read_to_string(file).expect("scene");
    let p = params(&["terrain.ground.strength=25:60:15"]);
    for row in run_sweep(&text, file, &p, Some(6.0), Shard::WHOLE, &|| {}) {
        let strength = row.values[0];
        let r = row.result.expect("every point runs");
        // Limits 3× the README's: above the bound (2.50) = 49.27, at or
        // below 30 (two spikes must share the load), and between.
        let limit = match strength {
            s if s > 49.27 => 2.6e-6,
            s if s <= 30.0 => 3.9e-4,
            _ => 6.4e-2,
        };
        assert!(
            r.relative_error <= limit,
            "λ̂ = {strength}: {:.2e}",
            r.relative_error
        );
    }
}

#[test]
fn a_run_that_panics_becomes_an_error_not_the_end_of_the_sweep() {
    let caught = vermis::sweep::isolated(|| -> f64 { panic!("a bug in one run") });
    assert_eq!(
        caught,
        Err("internal error: the run panicked: a bug in one run".to_string())
    );
    assert_eq!(vermis::sweep::isolated(|| 4.0), Ok(4.0));
}

/// `sweep.csv` without its wall-clock column, the one that differs between
/// identical sweeps.
#[cfg(feature = "cli")]
fn without_wall_time(csv: &str) -> Vec<String> {
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let wall = header
        .iter()
        .position(|h| *h == "real_time_factor")
        .expect("a real_time_factor column");
    csv.lines()
        .map(|line| {
            let mut fields: Vec<&str> = line.split(',').collect();
            fields[wall] = "";
            fields.join(",")
        })
        .collect()
}

#[cfg(feature = "cli")]
#[test]
fn three_shards_merged_equal_the_unsharded_sweep_and_other_sweeps_are_refused() {
    use std::process::Command;
    let root = crate::support::tempdir().expect("temp dir");
    let dir = |name: &str| root.path().join(name).to_str().expect("utf-8").to_string();
    let vermis = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_vermis"))
            .args(args)
            .output()
            .expect("runs")
    };
    let sweep = |out: &str, param: &str, shard: Option<&str>| {
        let mut args = vec!["sweep", SCENE, "--param", param, "--param"];
        args.extend(["worms[0].mass=1:2:2", "--duration", "2", "--out", out]);
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let done = vermis(&args);
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
    };
    let param = "worms[0].load=3:6:4";
    sweep(&dir("whole"), param, None);
    for i in 1..=3 {
        sweep(&dir(&format!("s{i}")), param, Some(&format!("{i}/3")));
    }
    let merge = |out: &str, shards: &[String]| {
        let mut args = vec!["sweep-merge".to_string(), "--out".into(), out.into()];
        args.extend(shards.iter().cloned());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        vermis(&args)
    };
    // Shards given out of order still merge in grid order.
    let merged = merge(&dir("merged"), &[dir("s3"), dir("s1"), dir("s2")]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let read = |d: &str| std::fs::read_to_string(format!("{d}/sweep.csv")).expect("csv");
    let whole = read(&dir("whole"));
    assert_eq!(
        whole.lines().count(),
        9,
        "8 grid points and a header: {whole}"
    );
    assert_eq!(
        without_wall_time(&read(&dir("merged"))),
        without_wall_time(&whole)
    );
    assert!(root.path().join("merged/sweep.png").exists());
    // Shard 2 of 3 runs grid points 2, 5, 8 and nothing else.
    let runs: Vec<String> = read(&dir("s2"))
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().expect("run").to_string())
        .collect();
    assert_eq!(runs, ["2", "5", "8"]);
    sweep(&dir("other"), "worms[0].load=3:7:4", Some("2/3"));
    let refused = merge(&dir("bad"), &[dir("s1"), dir("other"), dir("s3")]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("of another sweep"));
    let missing = merge(&dir("bad"), &[dir("s1"), dir("s3")]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("shards missing: 2/3"));
    let twice = merge(&dir("bad"), &[dir("s1"), dir("s1"), dir("s2"), dir("s3")]);
    assert!(String::from_utf8_lossy(&twice.stderr).contains("given twice"));
}

#[test]
fn a_shard_is_i_of_n_with_one_at_least_and_n_at_most() {
    assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
    for bad in ["0/3", "4/3", "1/0", "a/3", "3", "1/99999999", "-1/3"] {
        assert!(Shard::parse(bad).is_err(), "{bad} accepted");
    }
}

/// `vermis sweep-merge --out OUT SHARDS...`.
#[cfg(feature = "cli")]
fn sweep_merge(out: &Path, shards: &[&Path]) -> std::process::Output {
    let mut args = vec!["sweep-merge", "--out", out.to_str().expect("utf-8")];
    args.extend(shards.iter().map(|s| s.to_str().expect("utf-8")));
    crate::support::vermis(&args)
}

/// Two shards of a 4-point sweep of the two-point worm, in `root/s1` and `root/s2`.
#[cfg(feature = "cli")]
fn two_shards(root: &Path) -> [std::path::PathBuf; 2] {
    [1, 2].map(|i| {
        let dir = root.join(format!("s{i}"));
        let shard = format!("{i}/2");
        let args = [
            "sweep",
            SCENE,
            "--param",
            "worms[0].load=3:6:4",
            "--duration",
            "2",
        ];
        let out = dir.to_str().expect("utf-8");
        let done =
            crate::support::vermis(&[&args[..], &["--shard", &shard, "--out", out]].concat());
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
        dir
    })
}

/// A copy of shard directory `from` as `to`, its sweep.csv passed through `change`.
#[cfg(feature = "cli")]
fn changed_copy(from: &Path, to: &Path, change: impl Fn(String) -> String) -> std::path::PathBuf {
    std::fs::create_dir_all(to).expect("dir");
    for file in ["sweep.json", "sweep.csv"] {
        std::fs::copy(from.join(file), to.join(file)).expect("copy");
    }
    let csv = std::fs::read_to_string(to.join("sweep.csv")).expect("csv");
    std::fs::write(to.join("sweep.csv"), change(csv)).expect("write");
    to.to_path_buf()
}

#[cfg(feature = "cli")]
#[test]
fn a_merge_refuses_to_overwrite_an_input_and_truncated_swapped_or_edited_shards() {
    let root = crate::support::tempdir().expect("temp dir");
    let [s1, s2] = two_shards(root.path());
    let refused = |out: &Path, shards: &[&Path], expected: &[&str]| {
        let merged = sweep_merge(out, shards);
        let stderr = String::from_utf8_lossy(&merged.stderr);
        assert_eq!(merged.status.code(), Some(1), "{expected:?}: {stderr}");
        for part in expected {
            assert!(stderr.contains(part), "`{stderr}` lacks `{part}`");
        }
    };
    // The output may not be an input, however it is spelt.
    let before = std::fs::read(s1.join("sweep.csv")).expect("csv");
    refused(&s1, &[&s1, &s2], &["would overwrite"]);
    refused(&s2.join("../s1/."), &[&s1, &s2], &["would overwrite"]);
    assert_eq!(std::fs::read(s1.join("sweep.csv")).expect("csv"), before);
    // A job killed before its last row: grid point 3 is missing.
    let cut = changed_copy(&s1, &root.path().join("cut"), |csv| {
        let keep = csv.lines().count() - 1;
        csv.lines()
            .take(keep)
            .map(|l| l.to_string() + "\n")
            .collect()
    });
    refused(
        root.path().join("m").as_path(),
        &[&cut, &s2],
        &["cut/sweep.csv", "grid point 3 has no rows"],
    );
    // Shard 2's rows copied into shard 1's directory.
    let s2_rows = std::fs::read_to_string(s2.join("sweep.csv")).expect("csv");
    let swapped = changed_copy(&s1, &root.path().join("swapped"), |_| s2_rows.clone());
    refused(
        &root.path().join("m"),
        &[&swapped, &s2],
        &[
            "swapped/sweep.csv",
            "line 2: grid point 2 belongs to shard 2/2, not to this shard 1/2",
        ],
    );
    // One number edited: caught by the checksum alone.
    let edited = changed_copy(&s1, &root.path().join("edited"), |csv| {
        let line = csv.lines().nth(1).expect("a row").to_string();
        let fields: Vec<&str> = line.split(',').collect();
        let faster = format!("{}", fields[2].parse::<f64>().expect("speed") * 1.01);
        let changed = [&fields[..2], &[faster.as_str()], &fields[3..]]
            .concat()
            .join(",");
        csv.replacen(&line, &changed, 1)
    });
    refused(
        &root.path().join("m"),
        &[&edited, &s2],
        &["edited/sweep.csv", "not the ones the shard wrote"],
    );
    // A shard of an older vermis, without the seal, cannot be checked.
    let old = changed_copy(&s1, &root.path().join("old"), |csv| csv);
    let json = std::fs::read_to_string(old.join("sweep.json")).expect("json");
    let mut manifest: serde_json::Value = serde_json::from_str(&json).expect("json");
    manifest.as_object_mut().expect("object").remove("rows");
    std::fs::write(old.join("sweep.json"), manifest.to_string()).expect("write");
    refused(
        &root.path().join("m"),
        &[&old, &s2],
        &[
            "old/sweep.json",
            "older vermis",
            "run shard 1/2 of the sweep again",
        ],
    );
    // A header alone, and a manifest naming a shard that cannot be.
    let empty = changed_copy(&s1, &root.path().join("empty"), |csv| {
        csv.lines().next().expect("header").to_string() + "\n"
    });
    refused(
        &root.path().join("m"),
        &[&empty, &s2],
        &["empty/sweep.csv", "holds no rows"],
    );
    let zero = changed_copy(&s1, &root.path().join("zero"), |csv| csv);
    let mut manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(zero.join("sweep.json")).expect("json"))
            .expect("json");
    manifest["shard"]["index"] = 0.into();
    std::fs::write(zero.join("sweep.json"), manifest.to_string()).expect("write");
    refused(
        &root.path().join("m"),
        &[&zero, &s2],
        &["zero/sweep.json", "not a sweep manifest: shard 0/2"],
    );
    // The untouched shards still merge, and the merge is sealed in turn.
    let merged = sweep_merge(&root.path().join("m"), &[&s2, &s1]);
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let again = sweep_merge(&root.path().join("m2"), &[&root.path().join("m")]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
}

#[cfg(feature = "cli")]
#[test]
fn the_same_param_path_twice_is_refused() {
    let out = crate::support::tempdir().expect("temp dir");
    let args = ["sweep", SCENE, "--param", "worms[0].load=3:6:2", "--param"];
    let twice = [
        &args[..],
        &[
            "worms[0].load=1:2:2",
            "--out",
            out.path().to_str().expect("utf-8"),
        ],
    ]
    .concat();
    let done = crate::support::vermis(&twice);
    assert_eq!(done.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(
        stderr.contains("`worms[0].load` is given twice"),
        "{stderr}"
    );
    assert!(!out.path().join("sweep.csv").exists(), "nothing run");
}
