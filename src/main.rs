//! The `vermis` command (docs/src/cli.md).
//!
//! Exit codes: 0 ok, 1 bad input (scene file, arguments, output directory),
//! 2 simulation failure (blow-up detected).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use vermis::animate::{self, Cast};
use vermis::optimize;
use vermis::optimize::command::{Optimization, OptimizeError};
use vermis::plugin::headless::run_headless;
use vermis::report::plot::plot_worm;
use vermis::report::prediction::{TheoryReport, predict};
use vermis::report::write::{check_writable, slug, write_report, write_trajectory};
use vermis::report::{Recorder, Report};
use vermis::scene::{Scene, ValidScene};
use vermis::sweep::Shard;
use vermis::sweep::command::Sweep;

#[derive(Parser)]
#[command(
    name = "vermis",
    version,
    about = "Worm-like locomotion on rapier, checked against the theory"
)]
struct Cli {
    /// Without a command: the desktop app on the default scene.
    #[command(subcommand)]
    command: Option<Command>,
}

/// Trajectory plots `run` writes at most: a herd of 1000 worms wrote 100 MB
/// of PNGs in 24 s after a 23 s run.
const MAX_PLOTS: usize = 16;

/// The scene the app opens when none is given.
const DEFAULT_SCENE: &str = "scenes/gait_n7_a4.ron";

/// `run --animate` and the animation's options.
#[derive(clap::Args)]
struct AnimateArgs {
    /// Also write an animation of the run: the worm on its terrain, the
    /// theory's ghost, the modes coloured (.gif, or .apng / .png).
    #[arg(long, value_name = "FILE.gif|FILE.apng")]
    animate: Option<PathBuf>,
    /// Frames per second of the animation (1 to 100).
    #[arg(long, requires = "animate", default_value_t = 25)]
    fps: u32,
    /// Width and height of the animation, pixels.
    #[arg(long, requires = "animate", value_name = "WxH", default_value = "640x360", value_parser = parse_size)]
    size: (u32, u32),
    /// Simulated seconds per second of the animation (1: real time).
    #[arg(long, requires = "animate", default_value_t = 1.0)]
    speed: f64,
}

impl AnimateArgs {
    /// The animation to write, checked against the scene before it runs.
    fn plan(&self, scene: &Scene) -> Result<Option<(PathBuf, animate::Options)>, Failure> {
        let Some(path) = &self.animate else {
            return Ok(None);
        };
        let bad = |e: animate::AnimateError| Failure::BadInput(e.to_string());
        animate::Format::of(path).map_err(bad)?;
        let options = animate::Options::new(self.fps, self.size, self.speed).map_err(bad)?;
        options.check_scene(scene).map_err(bad)?;
        Ok(Some((path.clone(), options)))
    }
}

/// `WxH` in pixels.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let size = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse().ok()?, h.trim().parse().ok()?)));
    size.ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT in pixels, as 640x360"))
}

#[derive(Subcommand)]
enum Command {
    /// The desktop app: watch, steer and compare a worm live.
    App {
        /// The scene to open (default: scenes/gait_n7_a4.ron).
        scene: Option<PathBuf>,
        /// Run `--after` simulated seconds, save the window to this PNG and exit.
        #[arg(long, value_name = "FILE.png")]
        screenshot: Option<PathBuf>,
        /// Simulated seconds before `--screenshot`.
        #[arg(long, requires = "screenshot", default_value_t = 2.0)]
        after: f64,
        /// Where export (E) writes (default: out/<scene name>); with
        /// --screenshot, the export is written there too.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run a scene headless: summary table, report.json and trajectory.csv.
    Run {
        scene: PathBuf,
        /// Simulated time, overriding the scene's `duration`.
        #[arg(long)]
        duration: Option<f64>,
        /// Output directory (default: out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        animate: AnimateArgs,
    },
    /// Validate scene files; exit 1 with the errors.
    Check {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Run a scene over a grid of parameter values in parallel: sweep.csv and sweep.png.
    Sweep {
        scene: PathBuf,
        /// A swept field, PATH=FROM:TO:COUNT (evenly spaced, ends included); repeat for a grid.
        #[arg(long = "param", required = true, value_name = "PATH=FROM:TO:COUNT")]
        params: Vec<String>,
        /// Simulated time of every run, overriding the scene's `duration`.
        #[arg(long)]
        duration: Option<f64>,
        /// Output directory (default: out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Run only grid points I, I+N, I+2N, … (1 ≤ I ≤ N), for a cluster's
        /// job array; join the shards with `vermis sweep-merge`.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
    },
    /// Join the shards of one sweep into DIR/sweep.csv and DIR/sweep.png.
    SweepMerge {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// The shards' output directories (each with sweep.csv and sweep.json).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Search scene fields for the best objective under constraints (CMA-ES):
    /// optimize.csv, optimize.json, best.ron and convergence.png.
    Optimize(OptimizeArgs),
    /// Join restarts run as shards into DIR (the best of all, every row, the plot).
    OptimizeMerge {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// The shards' output directories (each with optimize.csv and optimize.json).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Print the analytic prediction for a scene, without simulating it.
    Theory {
        scene: PathBuf,
        /// Time over which to integrate the central equation (default: the scene's duration).
        #[arg(long)]
        duration: Option<f64>,
        /// Print the prediction as JSON, shaped like report.json with only
        /// the theory's parts (`worms[].theory`).
        #[arg(long)]
        json: bool,
    },
}

#[derive(clap::Args)]
struct OptimizeArgs {
    scene: PathBuf,
    /// A searched field: PATH=LO..HI (integer fields take every whole number
    /// in the range), or PATH=V1,V2,… to enumerate values or variants; repeat.
    #[arg(long = "param", required = true, value_name = "PATH=LO..HI")]
    params: Vec<String>,
    /// speed, efficiency, distance, power (its negative is maximised) or a report.json path.
    #[arg(long)]
    objective: String,
    /// Minimise the objective instead of maximising it.
    #[arg(long)]
    minimize: bool,
    /// Constraints: holds, no-skid[<=S], max-force<=X, no-failure (comma-separated).
    #[arg(long)]
    require: Vec<String>,
    /// Evaluations of all restarts together.
    #[arg(long, default_value_t = 200)]
    budget: usize,
    /// The seed: the same seed gives the same optimize.csv on any number of threads.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Population λ of the first restart (default 4 + ⌊3 ln d⌋ for d continuous fields).
    #[arg(long)]
    population: Option<usize>,
    /// sim (the simulation) or theory (the analytic prediction, a fast surrogate).
    #[arg(long, default_value = "sim")]
    model: String,
    /// Re-run the best point on the simulation and report the gap.
    #[arg(long)]
    verify: bool,
    /// Evaluate every point on each of these values too, PATH=V1,V2,… (the mean objective).
    #[arg(long, value_name = "PATH=V1,V2,...")]
    over: Vec<String>,
    /// With --over: the worst case instead of the mean.
    #[arg(long, requires = "over")]
    worst: bool,
    /// Independent restarts, the population doubling each time (IPOP).
    #[arg(long, default_value_t = 1)]
    restarts: usize,
    /// Run only restarts I, I+N, … (1 ≤ I ≤ N); join them with `vermis optimize-merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Simulated time of every evaluation, overriding the scene's `duration`.
    #[arg(long)]
    duration: Option<f64>,
    /// Output directory (default: out/<scene name>).
    #[arg(long)]
    out: Option<PathBuf>,
}

impl From<OptimizeError> for Failure {
    fn from(error: OptimizeError) -> Self {
        match error {
            OptimizeError::BadInput(e) => Failure::BadInput(e),
            OptimizeError::Verification(e) => Failure::Simulation(e),
        }
    }
}

/// A failure and the exit code it maps to.
enum Failure {
    BadInput(String),
    Simulation(String),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let command = cli.command.unwrap_or(Command::App {
        scene: None,
        screenshot: None,
        after: 2.0,
        out: None,
    });
    let result = match command {
        Command::App {
            scene,
            screenshot,
            after,
            out,
        } => app(scene, screenshot.map(|file| (file, after)), out),
        Command::Run {
            scene,
            duration,
            out,
            animate,
        } => run(&scene, duration, out, &animate),
        Command::Check { scenes } => check(&scenes),
        Command::Sweep {
            scene,
            params,
            duration,
            out,
            shard,
        } => sweep(&scene, &params, duration, out, shard.as_deref()),
        Command::SweepMerge { out, shards } => sweep_merge(&out, &shards),
        Command::Optimize(args) => optimize(&args),
        Command::OptimizeMerge { out, shards } => optimize_merge(&out, &shards),
        Command::Theory {
            scene,
            duration,
            json,
        } => load(&scene, duration).map(|scene| {
            let predictions = predict(&scene);
            let text = if json {
                let report = TheoryReport::new(&scene, &predictions);
                serde_json::to_string_pretty(&report).unwrap_or_default() + "\n"
            } else {
                predictions.iter().map(|w| w.to_string()).collect()
            };
            emit(&text)
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::BadInput(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Simulation(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

/// Loads a scene, with the `--duration` override validated like the file.
fn load(path: &Path, duration: Option<f64>) -> Result<ValidScene, Failure> {
    Scene::load(path)
        .map_err(|e| Failure::BadInput(e.to_string()))?
        .with_duration(duration)
        .map_err(Failure::BadInput)
}

fn run(
    path: &Path,
    duration: Option<f64>,
    out: Option<PathBuf>,
    animate: &AnimateArgs,
) -> Result<(), Failure> {
    let scene = load(path, duration)?;
    let animation = animate.plan(&scene)?;
    let out = output_dir(&scene, out)?;
    // Its file may go into the output directory, which exists from here on.
    if let Some((path, _)) = &animation {
        check_writable(path).map_err(write_error(path))?;
    }
    let name = scene.name.clone();
    let bar = progress_bar(0, "{bar:40} {pos}/{len} steps {per_sec} ETA {eta}");
    let run = run_headless(scene, |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    let mut run = run.map_err(|e| Failure::Simulation(e.to_string()))?;
    let writing = std::time::Instant::now();
    let report = run.report(&name);
    let report_path = out.join("report.json");
    write_report(&report, &report_path).map_err(write_error(&report_path))?;
    let cast = Cast::of(&run.sessions);
    let recorder = &run.take_recorder();
    // The animation is drawn while the table and the plots are written.
    let (written, animated) = rayon::join(
        || write_samples(recorder, &report, &out),
        || animation.map(|(path, options)| write_animation(&path, (&cast, recorder), &options)),
    );
    let written = match written? {
        Some(csv) => format!("{} and {}", report_path.display(), csv.display()),
        // `record: Summary`: the report is all there is.
        None => format!(
            "{} (no trajectory: `record: Summary`)",
            report_path.display()
        ),
    };
    emit(&report.table());
    let worms = recorder.names.len();
    if worms > MAX_PLOTS && !recorder.is_empty() {
        emit(&format!(
            "plotted the first {MAX_PLOTS} of {worms} worms; trajectory.csv holds them all\n"
        ));
    }
    emit(&format!(
        "wrote {written} in {:.2} s (the run took {:.2} s)\n",
        writing.elapsed().as_secs_f64(),
        run.wall_seconds
    ));
    if let Some(animated) = animated {
        emit(&animated?);
    }
    Ok(())
}

/// Writes trajectory.csv and the plots into `out`, drawn while the table
/// is written; the table's path, or `None` for a run without samples.
fn write_samples(
    recorder: &Recorder,
    report: &Report,
    out: &Path,
) -> Result<Option<PathBuf>, Failure> {
    if recorder.is_empty() {
        return Ok(None);
    }
    let csv_path = out.join("trajectory.csv");
    let plot = |(w, name): (usize, &String)| {
        let png = out.join(vermis::scene::names::plot_file(name));
        let peak = (report.worms.iter().find(|r| r.name == *name))
            .map_or(f64::NEG_INFINITY, |r| r.sim.max_spike_force_sum);
        plot_worm(recorder, w, peak, &png).map_err(write_error(&png))
    };
    let plots = recorder.names.iter().enumerate().take(MAX_PLOTS);
    let (csv, plotted) = rayon::join(
        || write_trajectory(recorder, &csv_path).map_err(write_error(&csv_path)),
        || plots.par_bridge().try_for_each(plot),
    );
    csv.and(plotted)?;
    Ok(Some(csv_path))
}

/// Writes the run's animation; what to say of it.
fn write_animation(
    path: &Path,
    (cast, recorder): (&Cast, &Recorder),
    options: &animate::Options,
) -> Result<String, Failure> {
    let started = std::time::Instant::now();
    let written = animate::write(path, cast, recorder, options)
        .map_err(|e| Failure::BadInput(e.to_string()))?;
    let shown = match cast.worms {
        n if n > cast.actors().len() => format!(", the first {} of {n} worms", cast.actors().len()),
        _ => String::new(),
    };
    Ok(format!(
        "wrote {} ({} frames, {:.0} kB{shown}) in {:.2} s\n",
        path.display(),
        written.frames,
        written.bytes as f64 / 1e3,
        started.elapsed().as_secs_f64()
    ))
}

#[cfg(feature = "gui")]
fn app(
    scene: Option<PathBuf>,
    screenshot: Option<(PathBuf, f64)>,
    out: Option<PathBuf>,
) -> Result<(), Failure> {
    if let Some((_, after)) = screenshot
        && !(after.is_finite() && after >= 0.0)
    {
        return Err(Failure::BadInput(format!(
            "--after {after}: must be a time ≥ 0"
        )));
    }
    let options = vermis::app::AppOptions {
        scene: scene.unwrap_or_else(|| PathBuf::from(DEFAULT_SCENE)),
        screenshot,
        out,
    };
    // The scene, the screenshot's file and the display are checked before
    // a window opens; whatever fails is the input's or the machine's.
    vermis::app::run(options).map_err(|e| Failure::BadInput(e.to_string()))
}

#[cfg(not(feature = "gui"))]
fn app(_: Option<PathBuf>, _: Option<(PathBuf, f64)>, _: Option<PathBuf>) -> Result<(), Failure> {
    Err(Failure::BadInput(format!(
        "this vermis was built without the `gui` feature; use `vermis run {DEFAULT_SCENE}` or rebuild with the default features"
    )))
}

fn sweep(
    path: &Path,
    specs: &[String],
    duration: Option<f64>,
    out: Option<PathBuf>,
    shard: Option<&str>,
) -> Result<(), Failure> {
    let scene = load(path, duration)?;
    let sweep = Sweep::new(path, specs, duration, shard).map_err(Failure::BadInput)?;
    let out = output_dir(&scene, out)?;
    let runs = sweep.runs();
    let bar = progress_bar(runs as u64, "{bar:40} {pos}/{len} runs, ETA {eta}");
    let written = sweep.run(&out, &|| bar.inc(1)).map_err(Failure::BadInput)?;
    bar.finish_and_clear();
    let failed = written.rows.iter().filter(|r| r.result.is_err()).count();
    emit(&format!(
        "{runs} runs ({failed} rows with errors) on {} threads; wrote {}\n",
        rayon::current_num_threads(),
        shown(&written.files),
    ));
    Ok(())
}

/// `vermis sweep-merge`: the shards' rows in grid order, and the plot.
fn sweep_merge(out: &Path, shards: &[PathBuf]) -> Result<(), Failure> {
    let written = vermis::sweep::command::merge(out, shards).map_err(Failure::BadInput)?;
    emit(&format!(
        "merged {} shards, {} rows; wrote {}\n",
        shards.len(),
        written.rows.len(),
        shown(&written.files)
    ));
    Ok(())
}

/// Files written, for a message.
fn shown(files: &[PathBuf]) -> String {
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    names.join(", ")
}

/// `vermis optimize`: the arguments checked, the restarts run, the files written.
fn optimize(args: &OptimizeArgs) -> Result<(), Failure> {
    let scene = load(&args.scene, args.duration)?;
    let search = Optimization::new(optimize_manifest(args)?).map_err(Failure::from)?;
    let out = output_dir(&scene, args.out.clone())?;
    let bar = progress_bar(
        search.evaluations() as u64,
        "{bar:40} {pos}/{len} evaluations, ETA {eta}",
    );
    let written = search
        .run(&out, args.verify, &|n| bar.inc(n as u64))
        .map_err(Failure::from)?;
    bar.finish_and_clear();
    emit(&optimize_message(
        &written.problem,
        &written.rows,
        &written.files,
    ));
    Ok(())
}

/// The manifest of `vermis optimize`'s arguments.
fn optimize_manifest(args: &OptimizeArgs) -> Result<optimize::Manifest, Failure> {
    let text = std::fs::read_to_string(&args.scene)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", args.scene.display())))?;
    let shard = (args.shard.as_deref())
        .map_or(Ok(Shard::WHOLE), Shard::parse)
        .map_err(Failure::BadInput)?;
    Ok(optimize::Manifest {
        scene_file: args.scene.clone(),
        scene_text: text,
        params: args.params.clone(),
        objective: args.objective.clone(),
        minimize: args.minimize,
        require: args.require.clone(),
        model: optimize::Model::parse(&args.model).map_err(Failure::BadInput)?,
        over: args.over.clone(),
        worst: args.worst,
        duration: args.duration,
        budget: args.budget,
        seed: args.seed,
        population: args.population,
        restarts: args.restarts,
        shard,
    })
}

/// `vermis optimize-merge`: the shards' rows in restart order, the best of all.
fn optimize_merge(out: &Path, shards: &[PathBuf]) -> Result<(), Failure> {
    let written = vermis::optimize::command::merge(out, shards).map_err(Failure::from)?;
    emit(&format!("merged {} shards; ", shards.len()));
    emit(&optimize_message(
        &written.problem,
        &written.rows,
        &written.files,
    ));
    Ok(())
}

/// The best point in one line, and the files written.
fn optimize_message(
    problem: &optimize::Problem,
    rows: &[optimize::Row],
    written: &[String],
) -> String {
    let best = match optimize::output::best(rows, problem.minimize) {
        Some(row) => {
            let values: Vec<String> = (problem.params.iter().zip(&row.point))
                .map(|(p, v)| format!("{} = {v}", p.path))
                .collect();
            let objective = row.evaluation.objective.unwrap_or(f64::NAN);
            format!(
                "best {} = {objective} at {}",
                problem.objective.name(),
                values.join(", ")
            )
        }
        None => optimize::output::infeasible_reason(rows),
    };
    format!(
        "{} evaluations: {best}\nwrote {}\n",
        rows.len(),
        written.join(", ")
    )
}

/// An I/O failure on an output file, naming the file.
fn write_error(file: &Path) -> impl FnOnce(std::io::Error) -> Failure + '_ {
    move |e| Failure::BadInput(format!("{}: {e}", file.display()))
}

/// The output directory (default `out/<scene name>`), created.
fn output_dir(scene: &Scene, out: Option<PathBuf>) -> Result<PathBuf, Failure> {
    let out = out.unwrap_or_else(|| Path::new("out").join(slug(&scene.name)));
    std::fs::create_dir_all(&out).map_err(|e| {
        Failure::BadInput(format!(
            "{}: cannot create the output directory: {e}",
            out.display()
        ))
    })?;
    Ok(out)
}

/// A progress bar on a terminal, hidden otherwise.
fn progress_bar(length: u64, template: &str) -> ProgressBar {
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(length)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

fn check(paths: &[PathBuf]) -> Result<(), Failure> {
    let mut failed = 0;
    for path in paths {
        match Scene::load(path) {
            Ok(_) => emit(&format!("ok: {}\n", path.display())),
            Err(e) => {
                eprintln!("{e}");
                failed += 1;
            }
        }
    }
    match failed {
        0 => Ok(()),
        n => Err(Failure::BadInput(format!(
            "{n} of {} scene files are invalid",
            paths.len()
        ))),
    }
}

/// Writes to stdout; a closed pipe (`vermis run … | head`) is not an error.
fn emit(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}
