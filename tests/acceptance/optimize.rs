//! `vermis optimize`: CMA-ES finds the optima the theory gives in closed
//! form (a constrained one on the no-skid threshold, one inside the box on
//! the spike strength bound, an integer and a continuous parameter
//! together), deterministically for a seed, shards merging to the whole;
//! and the command's files, errors and infeasible results.
//!
//! The reference optima are computed here from spec 01 (2.48)–(2.50)
//! written out in the test, not with the crate's threshold functions: the
//! optimiser's model and its reference must not share the code that decides
//! the physics.

use crate::support::Edit;
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use vermis::optimize::output::best;
use vermis::optimize::{Manifest, Model, Row, optimize};
use vermis::sweep::Shard;

const SCENE: &str = "tests/scenes/optimize/n7_a4_finite_spikes.ron";

/// N, a, T of the scene's gait; m = l0 = 1.
const N: f64 = 7.0;
const PERIOD: f64 = 1.0;

/// The swing of σ − Γ* of a D² constructed gait, spec 01 (2.48):
/// m ε l0 ω² N (N − a) / (2π).
fn swing(amplitude: f64, resting: f64) -> f64 {
    let omega = TAU / PERIOD;
    amplitude * omega * omega * N * (N - resting) / TAU
}

/// No skidding (2.49) and spikes that hold (2.50).
fn feasible(amplitude: f64, resting: f64, load: f64, strength: f64) -> bool {
    let s = swing(amplitude, resting);
    s <= load && s <= resting / N * strength - load
}

/// The largest ε in [lo, hi] that `ok` accepts, by bisection (ok(lo) holds).
fn bisect(mut lo: f64, mut hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    assert!(ok(lo));
    if ok(hi) {
        return hi;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// The scene with `load`, `strength` and `resting` written in.
fn scene(load: f64, strength: f64, resting: usize) -> String {
    std::fs::read_to_string(SCENE)
        .expect("scene")
        .edit("load: 19.792", &format!("load: {load}"))
        .edit("strength: 100.0", &format!("strength: {strength:?}"))
        .edit("resting: 4", &format!("resting: {resting}"))
}

/// An optimisation of the speed of `text` over `params` on `model`.
fn manifest(
    text: &str,
    params: &[&str],
    require: &[&str],
    model: Model,
    budget: usize,
) -> Manifest {
    Manifest {
        scene_file: PathBuf::from(SCENE),
        scene_text: text.to_string(),
        params: params.iter().map(|s| s.to_string()).collect(),
        objective: "speed".into(),
        minimize: false,
        require: require.iter().map(|s| s.to_string()).collect(),
        model,
        over: vec![],
        worst: false,
        duration: None,
        budget,
        seed: 7,
        population: None,
        restarts: 1,
        shard: Shard::WHOLE,
    }
}

/// The amplitude searched in [0.02, 0.45] on the theory, 300 evaluations.
fn amplitude_search(text: &str, require: &[&str]) -> Manifest {
    let param = ["worms[0].gait.amplitude=0.02..0.45"];
    manifest(text, &param, require, Model::Theory, 300)
}

/// Every row of the optimisation, its best point's numbers and objective.
fn run(m: &Manifest) -> (Vec<Row>, Vec<f64>, f64) {
    let problem = m.problem().unwrap_or_else(|e| panic!("{e}"));
    let settings = m.settings().unwrap_or_else(|e| panic!("{e}"));
    problem.probe().unwrap_or_else(|e| panic!("{e}"));
    let rows = optimize(&problem, &settings, &|_| {});
    let row = best(&rows, false).expect("a feasible point").clone();
    let values = row
        .point
        .iter()
        // A variant name is no number: NaN in its place.
        .map(|s| s.to_string().parse().unwrap_or(f64::NAN))
        .collect();
    let objective = row.evaluation.objective.expect("an objective");
    (rows, values, objective)
}

#[track_caller]
fn assert_rel(actual: f64, expected: f64, tol: f64, what: &str) {
    let err = ((actual - expected) / expected).abs();
    assert!(
        err <= tol,
        "{what}: {actual} vs {expected}, relative {err:.2e} > {tol:.0e}"
    );
}

#[test]
fn the_fastest_gait_that_neither_skids_nor_breaks_a_spike_sits_on_the_no_skid_threshold() {
    let (load, strength) = (19.792, 100.0);
    let expected = bisect(0.02, 0.45, |e| feasible(e, 4.0, load, strength));
    // (2.49) binds first: ε* = Γ* / (42π) = 0.1499997; (2.50) would allow 0.283.
    assert_rel(expected, load / (21.0 * TAU), 1e-12, "ε* by bisection");
    let text = scene(load, strength, 4);
    let (_, eps, speed) = run(&amplitude_search(&text, &["holds,no-skid"]));
    assert_rel(eps[0], expected, 1e-3, "theory: ε of the best point");
    assert_rel(
        speed,
        3.0 * eps[0],
        1e-4,
        "theory: its speed is the kinematic 3 ε l0 / T",
    );
}

/// Interior optimum (spec 01 (2.50) and §4.3): with no constraint at all,
/// on spikes of strength λ̂ = 100 under Γ* = 40, the speed 3 ε l0 / T grows
/// with ε while the resting spikes hold; once N σ_max exceeds a λ̂ they give
/// way, the worm slides back under its load, and the speed collapses. The
/// fastest amplitude is therefore where (2.50) binds, inside the box:
/// ε = 2π ((a/N) λ̂ − Γ*) / (m l0 ω² N (N − a)) = 17.142857 / (42π) = 0.129922
/// (the no-skid threshold (2.49), Γ*/(42π) = 0.303, lies beyond it).
#[test]
fn with_no_constraint_the_fastest_amplitude_is_where_the_spikes_start_to_give_way() {
    let (load, strength) = (40.0, 100.0);
    let expected = bisect(0.02, 0.45, |e| swing(e, 4.0) <= 4.0 / N * strength - load);
    assert!(swing(expected, 4.0) < load, "no-skid must not bind first");
    let text = scene(load, strength, 4);
    // Past the bound the theory integrates the runaway: 4 s (three periods) suffice.
    let m = Manifest {
        duration: Some(4.0),
        ..amplitude_search(&text, &[])
    };
    let (_, eps, _) = run(&m);
    assert_rel(eps[0], expected, 1e-3, "ε of the fastest gait");
}

/// Integer and continuous together: a ∈ 1..6 and ε ∈ [0.02, 0.45] for N = 7
/// under Γ* = 80 on spikes of λ̂ = 350, requiring holds and no-skid. By
/// (2.49)/(2.50) the best speed (N − a) ε at a is min(0.45 (N − a),
/// Γ*/(14π), ((a/N) λ̂ − Γ*)/(14π)): a = 1 never holds, a = 2 reaches 0.455,
/// a = 3 1.5915 (the strength bound at ε = 0.39789), a = 4 1.35 (the box).
#[test]
fn resting_count_and_amplitude_match_an_exhaustive_search_of_the_theory() {
    let (load, strength) = (80.0, 350.0);
    let text = scene(load, strength, 4);
    let params = [
        "worms[0].gait.resting=1..6",
        "worms[0].gait.amplitude=0.02..0.45",
    ];
    let m = manifest(&text, &params, &["holds,no-skid"], Model::Theory, 6 * 200);
    let (_, best_point, best_speed) = run(&m);
    // The exhaustive search: every a, ε on a grid of 0.005, through the crate's theory.
    let problem = m.problem().expect("problem");
    let grid: Vec<(f64, f64)> = (1..=6)
        .flat_map(|a| (0..=86).map(move |k| (a as f64, 0.02 + 0.005 * k as f64)))
        .collect();
    let speeds: Vec<Option<f64>> = {
        use rayon::prelude::*;
        use vermis::optimize::params::Setting;
        grid.par_iter()
            .map(|&(a, e)| {
                let ev = problem.evaluate(&[Setting::Number(a), Setting::Number(e)]);
                ev.objective.filter(|_| ev.feasible)
            })
            .collect()
    };
    let (k, grid_speed) = (speeds.iter().enumerate())
        .filter_map(|(k, s)| s.map(|s| (k, s)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a feasible grid point");
    let (grid_a, grid_eps) = grid[k];
    assert_eq!(
        best_point[0], grid_a,
        "a: optimiser against the exhaustive search"
    );
    assert!(
        (best_point[1] - grid_eps).abs() <= 0.005,
        "ε {} vs grid {grid_eps}",
        best_point[1]
    );
    assert!(
        best_speed >= grid_speed,
        "{best_speed} < the grid's {grid_speed}"
    );
    // And against (2.50) written out here.
    let expected = bisect(0.02, 0.45, |e| feasible(e, 3.0, load, strength));
    assert_eq!(grid_a, 3.0);
    assert_rel(best_point[1], expected, 1e-3, "ε at a = 3");
}

/// A two-parameter problem with three restarts on the theory.
fn restarts_problem() -> Manifest {
    let text = scene(19.792, 100.0, 4);
    let params = ["worms[0].gait.amplitude=0.02..0.45", "worms[0].load=10..40"];
    Manifest {
        restarts: 3,
        ..manifest(&text, &params, &["holds,no-skid"], Model::Theory, 150)
    }
}

#[test]
fn a_seed_gives_the_same_csv_on_any_thread_count_and_shards_merge_to_the_whole() {
    use vermis::optimize::output::{csv, write_all};
    let m = restarts_problem();
    let problem = m.problem().expect("problem");
    let settings = m.settings().expect("settings");
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| csv(&problem, &optimize(&problem, &settings, &|_| {})))
    };
    let whole = on(2);
    assert_eq!(whole, on(1), "one thread against two");
    assert_eq!(whole.lines().count(), 151, "header and 150 evaluations");
    let dirs: Vec<crate::support::TempDir> = (0..2)
        .map(|_| crate::support::tempdir().expect("dir"))
        .collect();
    for (i, dir) in dirs.iter().enumerate() {
        let shard = Shard {
            index: i + 1,
            count: 2,
        };
        let sm = Manifest { shard, ..m.clone() };
        let rows = optimize(&problem, &sm.settings().expect("settings"), &|_| {});
        write_all(dir.path(), &sm, &problem, &rows, (0.0, None), false).expect("written");
    }
    // Given in reverse: the merge orders by restart.
    let paths: Vec<PathBuf> = dirs.iter().rev().map(|d| d.path().to_path_buf()).collect();
    let (merged, rows, _) = vermis::optimize::shard::merge(&paths).expect("merged");
    assert_eq!(merged, m);
    assert_eq!(
        csv(&problem, &rows),
        whole,
        "merged shards against the whole"
    );
    let other = Manifest {
        seed: 8,
        ..m.clone()
    };
    assert_ne!(on_seed(&other), whole, "another seed searches elsewhere");
}

fn on_seed(m: &Manifest) -> String {
    let problem = m.problem().expect("problem");
    let rows = optimize(&problem, &m.settings().expect("settings"), &|_| {});
    vermis::optimize::output::csv(&problem, &rows)
}

fn vermis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vermis"))
        .args(args)
        .output()
        .expect("vermis runs")
}

/// `vermis optimize SCENE --param PARAM --objective speed MORE --out DIR`,
/// which must succeed: DIR and its optimize.json.
fn optimize_cli(param: &str, more: &[&str]) -> (crate::support::TempDir, serde_json::Value) {
    let out = crate::support::tempdir().expect("dir");
    let dir = out.path().to_str().expect("utf-8");
    let args = [
        "optimize",
        SCENE,
        "--param",
        param,
        "--objective",
        "speed",
        "--out",
        dir,
    ];
    let result = vermis(&[&args[..], more].concat());
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    let summary = json(&out.path().join("optimize.json"));
    (out, summary)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file")).expect("json")
}

/// The constrained optimum on the simulation, through the command: the
/// exact chain solve makes finite spikes and the no-skid threshold sharp
/// (skids are judged by force, `sim.unloaded_fraction`), so the best
/// amplitude is ε* of (2.49) again. Four simulated seconds (three periods
/// averaged, 28 minima of σ sampled at dt = 1e-3) resolve it: with this
/// seed the best point is within 1e-3 after 109 evaluations and ends at
/// 0.149987, 8.5e-5 below ε* (at 200 evaluations 1.5e-4 above it: a skid
/// that short, ~1 ms at 1e-6 l0/T, can fall between the sampled steps).
#[test]
fn optimize_finds_the_no_skid_threshold_on_the_simulation_and_best_ron_reproduces_it() {
    let amplitude = "worms[0].gait.amplitude=0.02..0.45";
    let more = [
        "--require",
        "holds,no-skid",
        "--duration",
        "4",
        "--budget",
        "150",
        "--seed",
        "3",
    ];
    let (out, summary) = optimize_cli(amplitude, &more);
    let best = &summary["best"];
    let eps = best["params"]["worms[0].gait.amplitude"]
        .as_f64()
        .expect("ε");
    let expected = bisect(0.02, 0.45, |e| feasible(e, 4.0, 19.792, 100.0));
    assert_rel(eps, expected, 1e-3, "simulation: ε of the best point");
    assert_eq!(best["feasible"], true);
    for key in ["evaluations", "seed", "method", "model", "wall_seconds"] {
        assert!(!summary[key].is_null(), "optimize.json lacks {key}");
    }
    assert_eq!(summary["evaluations"], 150);
    assert_eq!(summary["model"], "sim");
    let csv = std::fs::read_to_string(out.path().join("optimize.csv")).expect("csv");
    assert!(csv.starts_with(
        "restart,eval,generation,worms[0].gait.amplitude,objective,theory_objective,holds,no_skid,feasible,reason\n"
    ));
    assert_eq!(csv.lines().count(), 151);
    assert!(out.path().join("convergence.png").exists());
    // best.ron is a scene like any other, and its run repeats the evaluation.
    let best_ron = out.path().join("best.ron");
    let ron = best_ron.to_str().expect("utf-8");
    assert!(vermis(&["check", ron]).status.success());
    let rerun = out.path().join("rerun");
    let ran = vermis(&["run", ron, "--out", rerun.to_str().expect("utf-8")]);
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    let report = json(&rerun.join("report.json"));
    assert_eq!(
        report["worms"][0]["sim"]["mean_speed"], best["objective"],
        "exactly"
    );
}

#[test]
fn a_requirement_no_point_meets_is_an_infeasible_result_not_an_error() {
    let amplitude = "worms[0].gait.amplitude=0.02..0.45";
    let more = [
        "--require",
        "max-force<=1",
        "--model",
        "theory",
        "--budget",
        "12",
    ];
    let (out, summary) = optimize_cli(amplitude, &more);
    assert!(summary["best"].is_null());
    let reason = summary["reason"].as_str().expect("a reason");
    assert!(reason.starts_with("infeasible everywhere"), "{reason}");
    assert!(reason.contains("max_force"), "{reason}");
    assert!(!out.path().join("best.ron").exists());
}

/// `--over`: a gait that must hold on two loads is bounded by the lighter
/// one's no-skid threshold (2.49), whether the speeds are averaged or the
/// worse one is taken.
#[test]
fn a_robust_optimum_over_two_loads_is_bounded_by_the_lighter_load() {
    let text = scene(19.792, 100.0, 4);
    let expected = bisect(0.02, 0.45, |e| feasible(e, 4.0, 19.792, 100.0));
    for worst in [false, true] {
        let m = Manifest {
            over: vec!["worms[0].load=30,19.792".into()],
            worst,
            ..amplitude_search(&text, &["no-skid"])
        };
        let (_, eps, _) = run(&m);
        assert_rel(eps[0], expected, 1e-3, "ε over both loads");
    }
}

#[test]
fn verify_reruns_the_theory_best_on_the_simulation() {
    let amplitude = "worms[0].gait.amplitude=0.02..0.1";
    let more = [
        "--require",
        "holds,no-skid",
        "--model",
        "theory",
        "--budget",
        "24",
        "--duration",
        "4",
        "--verify",
    ];
    let (_out, summary) = optimize_cli(amplitude, &more);
    let verify = &summary["verify"];
    let gap = verify["relative_gap"].as_f64().expect("a gap");
    // Well inside the no-skid region the simulation is kinematic to ~1e-8.
    assert!(gap.abs() < 1e-5, "{verify}");
    assert_eq!(verify["sim_feasible"], true);
}

/// A variant is enumerated: each wave direction gets its own search, and
/// both find (2.49)'s ε*, which does not depend on the direction (spec 01
/// Exercise 2.24 (a): the reversed cycle has the same W_0 in every step).
#[test]
fn each_wave_direction_is_searched_and_written_back_as_a_name() {
    let text = scene(19.792, 100.0, 4);
    let params = [
        "worms[0].gait.wave=TailToHead,HeadToTail",
        "worms[0].gait.amplitude=0.02..0.45",
    ];
    let m = manifest(&text, &params, &["holds,no-skid"], Model::Theory, 600);
    let (rows, _, _) = run(&m);
    let expected = bisect(0.02, 0.45, |e| feasible(e, 4.0, 19.792, 100.0));
    for wave in ["TailToHead", "HeadToTail"] {
        let mine: Vec<Row> = (rows.iter())
            .filter(|r| r.point[0].to_string() == wave)
            .cloned()
            .collect();
        assert_eq!(mine.len(), 300, "{wave}");
        let eps = best(&mine, false).expect("feasible").point[1].to_string();
        assert_rel(eps.parse().expect("ε"), expected, 1e-3, wave);
    }
    let problem = m.problem().expect("problem");
    let row = best(&rows, false).expect("feasible");
    let ron = vermis::optimize::output::best_scene(&problem, row).expect("best.ron");
    let wave = row.point[0].to_string();
    assert!(ron.contains(&format!("wave: {wave},")), "{ron}");
}

#[test]
fn best_ron_on_a_csv_profile_runs_where_it_is_written() {
    let out = crate::support::tempdir().expect("dir");
    let dir = out.path().join("search");
    let result = vermis(&[
        "optimize",
        "scenes/surveyed_bump.ron",
        "--param",
        "worms[0].gait.amplitude=0.2..0.3",
        "--objective",
        "speed",
        "--model",
        "theory",
        "--budget",
        "4",
        "--duration",
        "20",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let copy = dir.join("profile/surveyed_bump.csv");
    assert_eq!(
        std::fs::read(&copy).expect("the profile beside best.ron"),
        std::fs::read("scenes/profiles/surveyed_bump.csv").expect("the shipped profile")
    );
    let best = std::fs::read_to_string(dir.join("best.ron")).expect("best.ron");
    assert!(
        best.contains("File(path: \"profile/surveyed_bump.csv\")"),
        "{best}"
    );
    let check = vermis(&["check", dir.join("best.ron").to_str().expect("utf-8")]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}

/// [`restarts_problem`] run as shards 1/2 (restarts 1 and 3) and 2/2
/// (restart 2), written into `root/o1` and `root/o2`.
fn restart_shards(root: &Path) -> [PathBuf; 2] {
    use vermis::optimize::output::write_all;
    let m = restarts_problem();
    let problem = m.problem().expect("problem");
    [1, 2].map(|index| {
        let dir = root.join(format!("o{index}"));
        std::fs::create_dir_all(&dir).expect("dir");
        let sm = Manifest {
            shard: Shard { index, count: 2 },
            ..m.clone()
        };
        let rows = optimize(&problem, &sm.settings().expect("settings"), &|_| {});
        write_all(&dir, &sm, &problem, &rows, (0.0, None), false).expect("written");
        dir
    })
}

/// A copy of shard directory `from` as `to`, its optimize.csv passed
/// through `change`.
fn changed_shard(from: &Path, to: &Path, change: impl Fn(&str) -> String) -> PathBuf {
    std::fs::create_dir_all(to).expect("dir");
    for file in ["optimize.json", "optimize.csv"] {
        std::fs::copy(from.join(file), to.join(file)).expect("copy");
    }
    let csv = std::fs::read_to_string(to.join("optimize.csv")).expect("csv");
    std::fs::write(to.join("optimize.csv"), change(&csv)).expect("write");
    to.to_path_buf()
}

/// `csv` without its line `k` (from 0, the header being 0).
fn without_line(csv: &str, k: usize) -> String {
    (csv.lines().enumerate())
        .filter(|(i, _)| *i != k)
        .map(|(_, l)| format!("{l}\n"))
        .collect()
}

#[test]
fn optimize_merge_refuses_truncated_swapped_edited_and_unsealed_shards() {
    let root = crate::support::tempdir().expect("dir");
    let [o1, o2] = restart_shards(root.path());
    let refused = |shard: &Path, expected: &[&str]| {
        let error = vermis::optimize::shard::merge(&[shard.to_path_buf(), o2.clone()])
            .expect_err("refused");
        for part in expected {
            assert!(error.contains(part), "`{error}` lacks `{part}`");
        }
    };
    let csv = std::fs::read_to_string(o1.join("optimize.csv")).expect("csv");
    let rows = csv.lines().count() - 1;
    assert_eq!(rows, 100, "restarts 1 and 3, 50 evaluations each");
    // The last evaluation lost: only the count tells.
    let cut = changed_shard(&o1, &root.path().join("cut"), |csv| without_line(csv, rows));
    refused(
        &cut,
        &[
            "cut/optimize.csv",
            "holds 99 rows, but its manifest says the shard wrote 100",
        ],
    );
    // An evaluation lost in the middle.
    let gap = changed_shard(&o1, &root.path().join("gap"), |csv| without_line(csv, 10));
    refused(
        &gap,
        &[
            "gap/optimize.csv",
            "line 11: evaluation 11 of restart 1, expected 10",
        ],
    );
    // Shard 2's rows in shard 1's directory.
    let theirs = std::fs::read_to_string(o2.join("optimize.csv")).expect("csv");
    let swapped = changed_shard(&o1, &root.path().join("swapped"), |_| theirs.clone());
    refused(
        &swapped,
        &[
            "swapped/optimize.csv",
            "line 2: restart 2 belongs to shard 2/2, not to this shard 1/2",
        ],
    );
    // A point's objective edited.
    let edited = changed_shard(&o1, &root.path().join("edited"), |csv| {
        let row: Vec<&str> = csv.lines().nth(5).expect("a row").split(',').collect();
        let objective = 3 + 2;
        let better = row[objective].parse::<f64>().unwrap_or(0.0) + 1.0;
        let line = [
            &row[..objective],
            &[better.to_string().as_str()],
            &row[objective + 1..],
        ]
        .concat()
        .join(",");
        csv.replacen(&row.join(","), &line, 1)
    });
    refused(
        &edited,
        &["edited/optimize.csv", "not the ones the shard wrote"],
    );
    // An older vermis's shard, without the seal.
    let old = changed_shard(&o1, &root.path().join("old"), str::to_string);
    let mut json = json(&old.join("optimize.json"));
    json.as_object_mut().expect("object").remove("rows");
    std::fs::write(old.join("optimize.json"), json.to_string()).expect("write");
    refused(
        &old,
        &[
            "old/optimize.json",
            "older vermis",
            "run shard 1/2 of the optimisation again",
        ],
    );
    // The shards as written merge.
    assert!(vermis::optimize::shard::merge(&[o1, o2]).is_ok());
}

#[test]
fn optimize_merge_refuses_to_overwrite_one_of_its_shards() {
    let root = crate::support::tempdir().expect("dir");
    let [o1, o2] = restart_shards(root.path());
    let before = std::fs::read(o1.join("optimize.csv")).expect("csv");
    let path = |p: &Path| p.to_str().expect("utf-8").to_string();
    let spelt = path(&o2.join("../o1"));
    let done = vermis(&["optimize-merge", "--out", &spelt, &path(&o1), &path(&o2)]);
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("would overwrite"), "{stderr}");
    assert_eq!(std::fs::read(o1.join("optimize.csv")).expect("csv"), before);
}

#[test]
fn the_same_path_twice_in_param_or_over_is_refused() {
    let text = scene(19.792, 100.0, 4);
    let amplitude = "worms[0].gait.amplitude=0.02..0.45";
    let twice = manifest(
        &text,
        &[amplitude, "worms[0].gait.amplitude=0.1..0.2"],
        &[],
        Model::Theory,
        10,
    );
    let over = Manifest {
        over: vec![
            "worms[0].load=30,19.792".into(),
            "worms[0].load=10,20".into(),
        ],
        ..manifest(&text, &[amplitude], &[], Model::Theory, 10)
    };
    for (m, path) in [(twice, "worms[0].gait.amplitude"), (over, "worms[0].load")] {
        let error = m.problem().expect_err("refused");
        assert!(
            error.contains(&format!("`{path}` is given twice")),
            "{error}"
        );
    }
}
