//! Parameter sweeps (`vermis sweep`): the Cartesian product of evenly spaced
//! values of scene fields, one simulation per grid point, run in parallel on
//! all cores (rayon), each a plain [`Session`] (bit-for-bit the same as a
//! headless Bevy run). A grid point whose scene is invalid or whose run blows
//! up becomes a row with its error; the sweep goes on. A sweep can be split
//! into shards that run anywhere and are merged later ([`shard`]).

pub mod command;
pub mod seal;
pub mod shard;

pub use shard::Shard;

use std::panic::AssertUnwindSafe;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use crate::report::prediction::theory_mean_speed;
use crate::scene::overrides::set_number;
use crate::scene::{Scene, ValidScene};
use crate::session::Session;

/// Grid points of one sweep: each keeps its row in memory and its run in a
/// rayon task.
pub const MAX_RUNS: usize = 10_000;

/// Fixed steps of all runs of a sweep together: ~10 µs each for a 7-point
/// worm, so about three hours on two cores.
pub const MAX_TOTAL_STEPS: f64 = 2e9;

/// Refuses a grid of more than [`MAX_RUNS`] points or more than
/// [`MAX_TOTAL_STEPS`] steps of runs as long as `scene`'s.
pub fn check_size(params: &[SweepParam], scene: &Scene) -> Result<(), String> {
    let runs = grid_size(params)?;
    let per_run = (scene.duration / scene.physics.dt).round();
    let steps = runs as f64 * per_run;
    if steps > MAX_TOTAL_STEPS {
        return Err(format!(
            "{runs} runs of {per_run} steps are {steps:.3e} steps, more than the {MAX_TOTAL_STEPS:.0e} a sweep may take; sweep fewer values or shorten --duration"
        ));
    }
    Ok(())
}

/// The number of grid points of `params`, refused above [`MAX_RUNS`].
pub fn grid_size(params: &[SweepParam]) -> Result<usize, String> {
    params
        .iter()
        .try_fold(1usize, |n, p| n.checked_mul(p.values.len()))
        .filter(|&n| n <= MAX_RUNS)
        .ok_or_else(|| format!("the grid has more than {MAX_RUNS} points; sweep fewer values"))
}

/// Parses each `--param`, refusing a path given twice: its values would
/// silently replace the first's at every grid point.
pub fn parse_params(specs: &[String]) -> Result<Vec<SweepParam>, String> {
    let params: Vec<SweepParam> = specs
        .iter()
        .map(|s| SweepParam::parse(s))
        .collect::<Result<_, _>>()?;
    for (k, p) in params.iter().enumerate() {
        if params[..k].iter().any(|q| q.path == p.path) {
            return Err(format!(
                "--param `{}` is given twice; sweep each field once (give all its values in one FROM:TO:COUNT)",
                p.path
            ));
        }
    }
    Ok(params)
}

/// One swept field: `PATH=FROM:TO:COUNT`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepParam {
    /// Dotted path of the scene field, e.g. `worms[0].load`.
    pub path: String,
    /// The values it takes.
    pub values: Vec<f64>,
}

impl SweepParam {
    /// Parses `worms[0].gait.amplitude=0.05:0.4:8` (COUNT evenly spaced values, ends included).
    pub fn parse(spec: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "`{spec}`: expected PATH=FROM:TO:COUNT, e.g. worms[0].gait.amplitude=0.05:0.4:8"
            )
        };
        let (path, range) = spec.split_once('=').ok_or_else(bad)?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, count] = parts[..] else {
            return Err(bad());
        };
        let (from, to): (f64, f64) = (
            from.parse().map_err(|_| bad())?,
            to.parse().map_err(|_| bad())?,
        );
        let count: usize = count.parse().map_err(|_| bad())?;
        if count == 0 || !from.is_finite() || !to.is_finite() || path.is_empty() {
            return Err(bad());
        }
        if count > MAX_RUNS {
            return Err(format!(
                "`{spec}`: at most {MAX_RUNS} values per sweep, got {count}"
            ));
        }
        let step = if count > 1 {
            (to - from) / (count - 1) as f64
        } else {
            0.0
        };
        // The last value is `to` exactly, not `from` plus rounded steps.
        let values = (0..count)
            .map(|i| {
                if i > 0 && i + 1 == count {
                    to
                } else {
                    from + step * i as f64
                }
            })
            .collect();
        Ok(Self {
            path: path.to_string(),
            values,
        })
    }
}

/// The outcome of one grid point for one worm.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// The grid point's number, 1-based, in grid order (the `run` column).
    pub run: usize,
    /// The swept values, in `--param` order.
    pub values: Vec<f64>,
    /// The worm's name.
    pub worm: String,
    /// The run's summary, or why it failed.
    pub result: Result<RunSummary, String>,
}

/// What a sweep keeps of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Simulated mean speed.
    pub sim_mean_speed: f64,
    /// The theory's mean speed.
    pub theory_mean_speed: f64,
    /// sim / theory − 1.
    pub relative_error: f64,
    /// Largest backward slip of a spiked point per period.
    pub max_backslip: f64,
    /// Fraction of the steps without a resting point.
    pub skid_fraction: f64,
    /// Wall-clock dependent: the one column that differs between identical sweeps.
    pub real_time_factor: f64,
}

/// Every combination of the parameters' values, first parameter slowest.
pub fn grid(params: &[SweepParam]) -> Vec<Vec<f64>> {
    params.iter().fold(vec![vec![]], |acc, p| {
        acc.iter()
            .flat_map(|prefix| {
                p.values
                    .iter()
                    .map(move |v| [prefix.clone(), vec![*v]].concat())
            })
            .collect()
    })
}

/// The scene of one grid point: the text with the values set, parsed and
/// validated, with the sweep's `--duration` if it has one.
pub fn scene_at(
    text: &str,
    file: &Path,
    params: &[SweepParam],
    values: &[f64],
    duration: Option<f64>,
) -> Result<ValidScene, String> {
    let mut text = text.to_string();
    for (p, v) in params.iter().zip(values) {
        text = set_number(&text, &p.path, *v)?;
    }
    Scene::parse(&text, file)
        .map_err(|e| e.to_string())?
        .with_duration(duration)
}

/// Runs `run`, turning a panic into an error that names it, so that one
/// grid point's bug cannot take the sweep's other points down.
pub fn isolated<T>(run: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(AssertUnwindSafe(run)).map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        format!("internal error: the run panicked: {message}")
    })
}

/// Runs the shard's grid points in parallel ([`Shard::WHOLE`]: all of
/// them); `done()` is called after each run. Rows come in grid order
/// whatever order the runs finish in.
pub fn run_sweep(
    text: &str,
    file: &Path,
    params: &[SweepParam],
    duration: Option<f64>,
    shard: Shard,
    done: &(dyn Fn() + Sync),
) -> Vec<SweepRow> {
    let points: Vec<(usize, Vec<f64>)> = (1..)
        .zip(grid(params))
        .filter(|(run, _)| shard.owns(*run))
        .collect();
    let per_point: Vec<Vec<SweepRow>> = points
        .par_iter()
        .map(|(run, values)| {
            let rows = run_point(text, file, params, (*run, values), duration);
            done();
            rows
        })
        .collect();
    per_point.into_iter().flatten().collect()
}

fn run_point(
    text: &str,
    file: &Path,
    params: &[SweepParam],
    (run, values): (usize, &[f64]),
    duration: Option<f64>,
) -> Vec<SweepRow> {
    let failed = |worm: &str, error: String| SweepRow {
        run,
        values: values.to_vec(),
        worm: worm.to_string(),
        result: Err(error),
    };
    let scene = match scene_at(text, file, params, values, duration) {
        Ok(scene) => scene,
        Err(error) => return vec![failed("", error)],
    };
    let names: Vec<String> = scene.worms.iter().map(|w| w.name.clone()).collect();
    let all_failed = |error: String| names.iter().map(|w| failed(w, error.clone())).collect();
    // A panic in one run (a bug, not bad input: that is refused above) must
    // not take the other grid points down: it becomes this point's error.
    let started = Instant::now();
    let outcome = isolated(|| {
        let mut session = Session::new(scene);
        session
            .run_to_end()
            .map(|()| session.report(started.elapsed().as_secs_f64()))
    });
    let report = match outcome {
        Ok(Ok(report)) => report,
        Ok(Err(error)) => return all_failed(error.to_string()),
        Err(panic) => return all_failed(panic),
    };
    report
        .worms
        .iter()
        .map(|w| SweepRow {
            run,
            values: values.to_vec(),
            worm: w.name.clone(),
            result: Ok(RunSummary {
                sim_mean_speed: w.sim.mean_speed,
                theory_mean_speed: w.theory.mean_speed,
                relative_error: w.relative_error,
                max_backslip: w.sim.max_backslip,
                skid_fraction: w.sim.skid_fraction,
                real_time_factor: report.real_time_factor,
            }),
        })
        .collect()
}

/// The columns of `sweep.csv` after the parameters: the worm, the run's
/// numbers, its error (empty if none) and its grid point's number (last, so
/// that scripts reading columns by position before it still work).
pub const CSV_COLUMNS: [&str; 9] = [
    "worm",
    "sim_mean_speed",
    "theory_mean_speed",
    "relative_error",
    "max_backslip",
    "skid_fraction",
    "real_time_factor",
    "error",
    "run",
];

/// `sweep.csv`: the parameters, then [`CSV_COLUMNS`].
pub fn csv(params: &[SweepParam], rows: &[SweepRow]) -> String {
    let header: Vec<&str> = params.iter().map(|p| p.path.as_str()).collect();
    let mut out = format!("{},{}\n", header.join(","), CSV_COLUMNS.join(","));
    for row in rows {
        let values: Vec<String> = row.values.iter().map(|v| v.to_string()).collect();
        out += &format!("{},{},", values.join(","), row.worm);
        match &row.result {
            Ok(r) => {
                out += &format!(
                    "{},{},{},{},{},{},",
                    r.sim_mean_speed,
                    r.theory_mean_speed,
                    r.relative_error,
                    r.max_backslip,
                    r.skid_fraction,
                    r.real_time_factor
                )
            }
            // Errors may hold commas and quotes: quote them the CSV way.
            Err(e) => out += &format!(",,,,,,{}", shard::quote_csv(e)),
        }
        out += &format!(",{}\n", row.run);
    }
    out
}

/// The theory's mean speed of the first worm on a fine grid of the first
/// parameter, the other parameters at `rest`: the curve of `sweep.png`.
pub fn theory_curve(
    text: &str,
    file: &Path,
    params: &[SweepParam],
    rest: &[f64],
    samples: usize,
    duration: Option<f64>,
) -> Vec<(f64, f64)> {
    let first = &params[0];
    let (lo, hi) = first
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    (0..samples)
        .filter_map(|i| {
            let x = if samples > 1 {
                lo + (hi - lo) * i as f64 / (samples - 1) as f64
            } else {
                lo
            };
            let values: Vec<f64> = std::iter::once(x).chain(rest.iter().copied()).collect();
            let scene = scene_at(text, file, params, &values, duration).ok()?;
            Some((x, theory_mean_speed(&scene, 0)))
        })
        .collect()
}

/// `sweep.png`: simulated mean speed (points) and the theory (curve) against
/// the first parameter, one series per combination of the other parameters.
pub fn plot(
    text: &str,
    file: &Path,
    params: &[SweepParam],
    duration: Option<f64>,
    rows: &[SweepRow],
    path: &Path,
) -> std::io::Result<()> {
    use crate::report::plot::{ensure_font, io_error, labelled_chart, padded_range, render_png};
    use plotters::prelude::*;

    ensure_font();
    let first_worm = rows.first().map(|r| r.worm.clone()).unwrap_or_default();
    let ok: Vec<(&[f64], &RunSummary)> = rows
        .iter()
        .filter(|r| r.worm == first_worm || r.worm.is_empty())
        .filter_map(|r| r.result.as_ref().ok().map(|s| (r.values.as_slice(), s)))
        .collect();
    let rests = grid(&params[1..]);
    let curves: Vec<Vec<(f64, f64)>> = rests
        .iter()
        .map(|rest| theory_curve(text, file, params, rest, 100, duration))
        .collect();
    let xs = padded_range(params[0].values.iter().copied());
    let ys = padded_range(
        ok.iter()
            .flat_map(|(_, s)| [s.sim_mean_speed, s.theory_mean_speed])
            .chain(curves.iter().flatten().map(|p| p.1)),
    );

    render_png(path, (1000, 650), |root| {
        let caption = format!(
            "mean speed against {}: simulation (points), theory (lines)",
            params[0].path
        );
        let axes = (params[0].path.as_str(), "mean speed");
        let mut chart = labelled_chart(root, &caption, (xs, ys), axes)?;
        for (series, (rest, curve)) in rests.iter().zip(&curves).enumerate() {
            let color = Palette99::pick(series).to_rgba();
            let label = params[1..]
                .iter()
                .zip(rest)
                .map(|(p, v)| format!("{} = {v}", p.path))
                .collect::<Vec<_>>()
                .join(", ");
            let drawn = chart
                .draw_series(LineSeries::new(
                    curve.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(io_error)?;
            if !label.is_empty() {
                drawn.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
            }
            let points = ok
                .iter()
                .filter(|(v, _)| &v[1..] == rest.as_slice())
                .map(|(v, s)| (v[0], s.sim_mean_speed));
            chart
                .draw_series(points.map(|p| Circle::new(p, 5, color.filled())))
                .map_err(io_error)?;
        }
        if rests.len() > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(io_error)?;
        }
        Ok(())
    })
}
