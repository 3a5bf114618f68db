//! The sizes a scene may ask for, each with the reason it exists: past these
//! the program would run out of memory, run for hours, or hand the solver
//! numbers it cannot represent. They are checked before anything is built
//! from the scene (a gait table grows as N², the recorder with every sample),
//! so a hostile file is refused in microseconds instead of aborting.

use super::error::Issue;
use super::schema::*;
use super::validate::shown;

/// Points of one worm. The constructed gait's rate tables are N × (N − 1)
/// and the theory's sub-steps cost O(N) each; the many-cell worms of
/// spec 02 §1.4 need a few hundred.
pub const MAX_POINTS_PER_WORM: usize = 1000;

/// Points of all worms in one rapier world: every point is a rapier body
/// with two colliders and up to three joints, and a column group in
/// `trajectory.csv`.
pub const MAX_POINTS_PER_SCENE: usize = 20_000;

/// Worms per world of a herd: a scene of more worms runs as worlds of this
/// many, stepped in parallel (unless `physics.one_world`).
pub const WORMS_PER_WORLD: usize = 10;

/// Points of all worms of a herd run as many worlds (10 000 worms of 7
/// points take ~1 GB; see the README).
pub const MAX_POINTS_PER_HERD: usize = 200_000;

/// Whether `scene` runs as one rapier world (else as a herd's groups).
pub fn one_world(scene: &Scene) -> bool {
    scene.physics.one_world || scene.worms.len() <= WORMS_PER_WORLD
}

/// Fixed steps of one run: ~10 µs each for a 7-point worm, so this is about
/// a quarter of an hour of wall time per worm.
pub const MAX_STEPS: f64 = 1e8;

/// Recorded values (samples × points of all worms). The recorder keeps every
/// sample for `trajectory.csv` (~100 bytes per point and sample): 1e7 is
/// about 1 GB.
pub const MAX_RECORDED_VALUES: f64 = 1e7;

/// Gait periods of one run: the reference integrators take up to 1e5
/// sub-steps per period.
pub const MAX_PERIODS: f64 = 1e5;

/// Fixed steps per shortest time scale of a program (a period, or a gait
/// step T/N of a constructed gait): below this the motors sample the program
/// too coarsely to follow it, and the fine-stepping theory takes ever more
/// sub-steps per fixed step.
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;
/// Fixed steps per gait step T/N of a constructed gait (see above).
pub const MIN_STEPS_PER_GAIT_STEP: f64 = 2.0;

/// Exponent of a `Sine` program: sin^p with p > 64 is a train of spikes
/// narrower than 1/8 of the period whose rates exceed 8 ω · amplitude.
pub const MAX_POWER: u32 = 64;

/// PGS iterations per step: the solver's cost grows linearly with them, and
/// the accuracy tables show no gain past 32.
pub const MAX_SOLVER_ITERATIONS: usize = 256;

/// Magnitude of any number in a scene. Vermis works in units where the
/// worm's rest length, mass and period are of order one; 1e12 leaves room
/// for stiff springs and far starts, and squares (energies, stiffness ×
/// length²) stay far from f64 overflow.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// Largest distance from the origin, in rest lengths, of a worm's start
/// and of a terrain's vertices and ends (in the scene's shortest rest
/// length). Positions are f64 in the world's frame: at a distance |x| one
/// position rounds by |x| · 1.1e-16, and a step's motion (1e-4 l0 and
/// less) loses its digits to that round-off. Measured on Example 2.21
/// started 10^k l0 away (docs/src/accuracy.md): up to 1e6 its speed error
/// stays below 6e-9 (8e-10 at the origin), its rest set at 100 % and Σλ
/// at 3.4e-5 RMS; at 1e7 the speed error is 8.6e-8, at 1e9 Σλ 2.7e-4, at
/// 1e12 the speed 1.4 %, the rest set 7.8 % and Σλ 27 %.
pub const MAX_DISTANCE: f64 = 1e6;

/// Smallest positive mass, rest length, period or dt: below it the ratios
/// the solver forms (k dt/m, length/dt) leave f64's comfortable range.
pub const MIN_POSITIVE: f64 = 1e-9;

/// The first size in `scene` that breaks a limit.
pub fn check(scene: &Scene) -> Result<(), Issue> {
    let mut total = 0;
    for (w, worm) in scene.worms.iter().enumerate() {
        if worm.points > MAX_POINTS_PER_WORM {
            return Err(Issue::new(
                format!("worms[{w}].points"),
                format!(
                    "at most {MAX_POINTS_PER_WORM} points per worm (the gait tables grow as N²), got {}",
                    worm.points
                ),
            ));
        }
        total += worm.points;
    }
    if one_world(scene) && total > MAX_POINTS_PER_SCENE {
        return Err(Issue::new(
            "worms",
            format!(
                "at most {MAX_POINTS_PER_SCENE} points in all worms of one world together (each is a rapier body), got {total}"
            ),
        ));
    }
    if total > MAX_POINTS_PER_HERD {
        return Err(Issue::new(
            "worms",
            format!(
                "at most {MAX_POINTS_PER_HERD} points in all worms of a herd together, got {total}"
            ),
        ));
    }
    check_run_length(scene, total)
}

/// Patches of a terrain: every point looks through them every step (the
/// first that holds wins), so each costs about as much as a point's own
/// step; a terrain that changes more often is a profile of its own.
pub const MAX_PATCHES: usize = 1000;

/// Characters of a `Function`'s formula: it is evaluated seven times at
/// each of up to 262 144 nodes when the scene is loaded (height, slope,
/// curvature), so its length is its load time: 256 characters, about 20
/// terms, take under 2 s; the book's hills need under 50.
pub const MAX_FORMULA_CHARS: usize = 256;

/// Wall time of one run, in seconds, beyond which a scene is refused: an
/// hour, estimated before anything is built (see [`estimated_seconds`]).
pub const MAX_RUN_SECONDS: f64 = 3600.0;

/// Seconds of one point's fixed step, simulation and theory together,
/// on one core of the 2-core reference machine (the step benchmark's 7-point
/// worm, rounded up).
pub const SECONDS_PER_POINT_STEP: f64 = 2e-6;

/// Seconds of one point looking through one patch in one step (measured
/// with 100 000 patches, rounded up).
pub const SECONDS_PER_PATCH_LOOKUP: f64 = 4e-8;

/// The wall time a run of `scene` with `points` points in all is expected
/// to take on one core: every point pays its step and its patch look-ups.
pub fn estimated_seconds(scene: &Scene, points: usize) -> f64 {
    let steps = scene.duration / scene.physics.dt;
    let per_point =
        SECONDS_PER_POINT_STEP + SECONDS_PER_PATCH_LOOKUP * scene.terrain.patches.len() as f64;
    steps * points as f64 * per_point
}

/// The patch count, the formula's length and the run's estimated cost.
fn check_cost(scene: &Scene, points: usize) -> Result<(), Issue> {
    let patches = scene.terrain.patches.len();
    if patches > MAX_PATCHES {
        return Err(Issue::new(
            "terrain.patches",
            format!(
                "at most {MAX_PATCHES} patches (every point looks through them every step), got {patches}"
            ),
        ));
    }
    if let Shape::Function { expr, .. } = &scene.terrain.shape
        && expr.chars().count() > MAX_FORMULA_CHARS
    {
        return Err(Issue::new(
            "terrain.shape.expr",
            format!(
                "at most {MAX_FORMULA_CHARS} characters (the formula is evaluated seven times at each of up to 262 144 nodes when the scene loads), got {}",
                expr.chars().count()
            ),
        ));
    }
    let seconds = estimated_seconds(scene, points);
    if seconds > MAX_RUN_SECONDS {
        return Err(Issue::new(
            "duration",
            format!(
                "this run would take about {:.1} hours ({points} points × {:.3e} steps{}, at ~{SECONDS_PER_POINT_STEP:.0e} s a point and step), more than the {:.0} hour a run may take; shorten the run, raise dt, or use fewer points or patches",
                seconds / 3600.0,
                scene.duration / scene.physics.dt,
                if patches > 0 {
                    format!(" over {patches} patches")
                } else {
                    String::new()
                },
                MAX_RUN_SECONDS / 3600.0
            ),
        ));
    }
    Ok(())
}

/// Steps and recorded values of a run of `scene` with `points` points in all.
fn check_run_length(scene: &Scene, points: usize) -> Result<(), Issue> {
    let dt = scene.physics.dt;
    let steps = scene.duration / dt;
    if steps > MAX_STEPS {
        return Err(Issue::new(
            "duration",
            format!(
                "{} / dt = {steps:.3e} steps, more than the {MAX_STEPS:.0e} one run may take (~10 µs each per worm); shorten the run or raise dt",
                scene.duration
            ),
        ));
    }
    let samples = scene.duration / scene.output.sample_every.max(dt);
    let values = samples * points as f64;
    if scene.output.record == Recording::Samples && values > MAX_RECORDED_VALUES {
        return Err(Issue::new(
            "output.sample_every",
            format!(
                "{samples:.3e} samples of {points} points exceed the {MAX_RECORDED_VALUES:.0e} values the recorder keeps in memory; sample less often, or keep only the summary with `record: Summary`"
            ),
        ));
    }
    check_cost(scene, points)
}

/// A program's time scale `scale` (its period, or a gait step) against dt:
/// at least `min_steps` fixed steps of `dt`.
pub fn resolved(field: &str, what: &str, scale: f64, dt: f64, min_steps: f64) -> Result<(), Issue> {
    if scale >= min_steps * dt {
        Ok(())
    } else {
        Err(Issue::new(
            field,
            format!(
                "{what} {} is shorter than {min_steps} steps of dt = {}: the simulation cannot follow it",
                shown(scale),
                shown(dt)
            ),
        ))
    }
}

/// A program's period `period` against dt: at least
/// [`MIN_STEPS_PER_PERIOD`] fixed steps.
pub fn period_resolved(field: &str, what: &str, period: f64, dt: f64) -> Result<(), Issue> {
    resolved(field, what, period, dt, MIN_STEPS_PER_PERIOD)
}

/// Relative slack when counting whole periods in a duration: a period
/// computed from decimals (a wave's run (κ l0 + π)/ω) can come out 1e-15
/// longer than the duration's multiple the user wrote.
pub const PERIOD_SLACK: f64 = 1e-9;

/// The number of whole periods of `period` in `span`, up to [`PERIOD_SLACK`].
pub fn whole_periods(span: f64, period: f64) -> f64 {
    (span / period + PERIOD_SLACK).floor()
}

/// The number of gait periods of `period` in the run.
pub fn periods(field: &str, duration: f64, period: f64) -> Result<(), Issue> {
    let count = duration / period;
    if count <= MAX_PERIODS {
        Ok(())
    } else {
        Err(Issue::new(
            field,
            format!(
                "the run lasts {count:.3e} periods, more than the {MAX_PERIODS:.0e} the theory's integrators resolve (1e5 sub-steps each)"
            ),
        ))
    }
}

/// A position `value` (a start, a vertex's coordinate, a profile's end)
/// within [`MAX_DISTANCE`] rest lengths `length` of the origin.
pub fn position(field: &str, value: f64, length: f64) -> Result<(), Issue> {
    if value.abs() <= MAX_DISTANCE * length {
        Ok(())
    } else {
        Err(Issue::new(field, far_away(value, length)))
    }
}

/// Why a position `value` is refused in a scene of rest length `length`.
pub fn far_away(value: f64, length: f64) -> String {
    format!(
        "{} is more than {MAX_DISTANCE:.0e} rest lengths ({}) from the origin, where f64 positions no longer resolve a step's motion to Vermis's accuracy; move the scene towards x = 0",
        shown(value),
        shown(length)
    )
}
