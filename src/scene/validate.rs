//! The model's limits on scene values (spec 01 §0, §4.4): everything a scene
//! can say that the theory or the physics cannot honour is refused here.

use super::error::Issue;
use super::limits::{self, MAX_MAGNITUDE, MAX_POWER, MIN_POSITIVE};
use super::names;
use super::schema::*;
use crate::control::AdaptiveLaw;
use crate::theory::LinkProgram;

/// The first value in `scene` that breaks a rule, with its field path.
pub fn validate(scene: &Scene) -> Result<(), Issue> {
    positive("duration", scene.duration)?;
    let physics = &scene.physics;
    positive("physics.dt", physics.dt)?;
    positive("output.sample_every", scene.output.sample_every)?;
    limits::check(scene)?;
    if physics.dt >= scene.duration {
        return Err(Issue::new(
            "physics.dt",
            format!("must be smaller than the duration {}", scene.duration),
        ));
    }
    if let Some(n) = physics.solver_iterations
        && !(1..=limits::MAX_SOLVER_ITERATIONS).contains(&n)
    {
        return Err(Issue::new(
            "physics.solver_iterations",
            format!(
                "must be between 1 and {} (rapier's PGS iterations per step; 32 already converge), got {n}",
                limits::MAX_SOLVER_ITERATIONS
            ),
        ));
    }
    non_negative("physics.gravity", physics.gravity)?;
    validate_shape(&scene.terrain.shape)?;
    validate_ground("terrain.ground", scene.terrain.ground)?;
    for (k, patch) in scene.terrain.patches.iter().enumerate() {
        let at = format!("terrain.patches[{k}]");
        interval(&at, patch.from, patch.to)?;
        if let Some(window) = patch.during {
            interval(&format!("{at}.during"), window.from, window.to)?;
        }
        validate_ground(&format!("{at}.ground"), patch.ground)?;
    }
    if scene.worms.is_empty() {
        return Err(Issue::new("worms", "a scene needs at least one worm"));
    }
    names::check(scene)?;
    for (w, worm) in scene.worms.iter().enumerate() {
        validate_worm(&format!("worms[{w}]"), worm, scene)?;
    }
    let shortest = (scene.worms.iter().map(|w| w.rest_length)).fold(f64::INFINITY, f64::min);
    validate_extent(&scene.terrain.shape, shortest)
}

/// A profile's vertices and ends within [`limits::MAX_DISTANCE`] rest
/// lengths `length` of the origin.
fn validate_extent(shape: &Shape, length: f64) -> Result<(), Issue> {
    // The first vertex too far away, and its farther coordinate.
    let vertex = |points: &[(f64, f64)]| {
        points.iter().enumerate().find_map(|(k, &(x, y))| {
            let value = if x.abs() >= y.abs() { x } else { y };
            (value.abs() > limits::MAX_DISTANCE * length).then_some((k, value))
        })
    };
    match shape {
        Shape::Polyline { points } => match vertex(points) {
            Some((k, value)) => {
                limits::position(&format!("terrain.shape.points[{k}]"), value, length)
            }
            None => Ok(()),
        },
        Shape::File { rows, .. } => match vertex(&rows.points) {
            Some((k, value)) => Err(Issue::new(
                "terrain.shape.path",
                format!("{}: {}", rows.locate(k), limits::far_away(value, length)),
            )),
            None => Ok(()),
        },
        Shape::Function { from, to, .. } => limits::position("terrain.shape.from", *from, length)
            .and_then(|()| limits::position("terrain.shape.to", *to, length)),
        Shape::Flat | Shape::Slope { .. } => Ok(()),
    }
}

/// The terrain's shape: a Slope's angle, a profile the worm can live on
/// (builds it, so that [`Terrain::profile`] finds it built).
fn validate_shape(shape: &Shape) -> Result<(), Issue> {
    use crate::terrain::ProfileError as E;
    if let Shape::Slope { degrees } = shape
        && !(degrees.is_finite() && degrees.abs() < 90.0)
    {
        return Err(Issue::new(
            "terrain.shape.degrees",
            format!("must lie strictly between -90 and 90, got {degrees}"),
        ));
    }
    shape.profile().map(drop).map_err(|error| {
        if let Shape::File { rows, .. } = shape {
            return Issue::new("terrain.shape.path", file_reason(rows, &error));
        }
        let field = match &error {
            E::TooFewPoints(_) => "terrain.shape.points".to_string(),
            E::NotFinite { index, .. }
            | E::Overhang { index, .. }
            | E::Vertical { index, .. }
            | E::TooSteep {
                index: Some(index), ..
            } => format!("terrain.shape.points[{index}]"),
            E::EmptyRange { .. } | E::TooLong { .. } => "terrain.shape.to".to_string(),
            E::Formula(_) | E::FormulaNotFinite { .. } | E::TooSteep { index: None, .. } => {
                "terrain.shape.expr".to_string()
            }
        };
        Issue::new(field, error.to_string())
    })
}

/// A refused CSV profile's reason, at the line of the vertex it names.
fn file_reason(
    rows: &super::profile_file::ProfileRows,
    error: &crate::terrain::ProfileError,
) -> String {
    use crate::terrain::ProfileError as E;
    match error {
        E::NotFinite { index, .. }
        | E::Overhang { index, .. }
        | E::Vertical { index, .. }
        | E::TooSteep {
            index: Some(index), ..
        } => format!("{}: {error}", rows.locate(*index)),
        _ => format!("{}: {error}", rows.file.display()),
    }
}

/// A controller needs a constructed gait; HILLY also the kinematic drive,
/// block modes and spikes of finite strength on every point (λ̂ enters
/// (2.93); K = N, spec 02 §2.1); a schedule increasing times and gears
/// 1..N − 1 (any drive that follows the gait: the kinematic one, or a
/// visco-elastic actuator that tracks it).
fn validate_control(
    at: &str,
    worm: &WormSpec,
    control: &ControlSpec,
    terrain: &Terrain,
) -> Result<(), Issue> {
    if let ControlSpec::Brake { friction } = control {
        return validate_brake(at, *friction, terrain);
    }
    let Some(GaitSpec::Constructed { first_mode, .. }) = &worm.gait else {
        return Err(Issue::new(
            at,
            "a controller changes a constructed gait's gear at cycle ends: the worm needs `gait: Constructed(..)`",
        ));
    };
    match control {
        ControlSpec::Hilly { .. } => {
            if first_mode.is_some() {
                return Err(Issue::new(
                    at,
                    "Hilly's gears are block modes {0, …, a − 1}: leave out the gait's first_mode",
                ));
            }
            if worm.drive != Drive::Kinematic {
                return Err(Issue::new(
                    at,
                    "Hilly drives the gait's lengths: the worm needs `drive: Kinematic`",
                ));
            }
            let finite = terrain.ground.strength().is_some() && terrain.patches.is_empty();
            if !finite {
                return Err(Issue::new(
                    at,
                    "Hilly needs spikes of finite strength everywhere, `ground: FiniteSpikes(strength: λ̂)` and no patches: λ̂ enters its inequality (2.93)",
                ));
            }
            if let ControlSpec::Hilly { throttle_floor, .. } = control
                && !(0.0..0.8).contains(throttle_floor)
            {
                return Err(Issue::new(
                    format!("{at}.throttle_floor"),
                    format!(
                        "a share of the gait's ε in [0, 0.8) (the throttle itself sets 0.8 of what holds), got {throttle_floor}"
                    ),
                ));
            }
            if worm.spikes != Spikes::All {
                return Err(Issue::new(
                    at,
                    "Hilly's worm has a spike on every point (spec 02 §2.1, K = N): leave `spikes` at All",
                ));
            }
        }
        ControlSpec::Brake { .. } => {}
        ControlSpec::GearSchedule(changes) => {
            for (k, change) in changes.iter().enumerate() {
                let here = format!("{at}[{k}]");
                non_negative(&format!("{here}.at"), change.at)?;
                if k > 0 && change.at <= changes[k - 1].at {
                    return Err(Issue::new(
                        format!("{here}.at"),
                        format!(
                            "times must increase: {} follows {}",
                            change.at,
                            changes[k - 1].at
                        ),
                    ));
                }
                if !(1..worm.points).contains(&change.resting) {
                    return Err(Issue::new(
                        format!("{here}.resting"),
                        format!(
                            "must be between 1 and points − 1 = {}, got {}",
                            worm.points - 1,
                            change.resting
                        ),
                    ));
                }
                if let Some(first) = &change.first_mode {
                    let field = format!("{here}.first_mode");
                    validate_first_mode(&field, first, change.resting, worm.points)?;
                }
            }
        }
    }
    Ok(())
}

/// A worm on a finite profile must lie on it, head to tail, at the start.
fn validate_placement(at: &str, worm: &WormSpec, terrain: &Terrain) -> Result<(), Issue> {
    let profile = terrain.profile();
    let (first, last) = profile.ends();
    let tail = worm.initial_positions(&worm.gait())[worm.points - 1];
    if worm.start > last || tail < first {
        return Err(Issue::new(
            format!("{at}.start"),
            format!(
                "puts the worm off the terrain: head at s = {}, tail at s = {tail:.4}, but the profile runs from s = {first:.4} to {last:.4} (s is the arc length from x = 0)",
                worm.start
            ),
        ));
    }
    Ok(())
}

fn validate_worm(at: &str, worm: &WormSpec, scene: &Scene) -> Result<(), Issue> {
    let duration = scene.duration;
    let dt = scene.physics.dt;
    let field = |name: &str| format!("{at}.{name}");
    if worm.points < 2 {
        return Err(Issue::new(
            field("points"),
            format!("a worm needs at least 2 points, got {}", worm.points),
        ));
    }
    positive(&field("mass"), worm.mass)?;
    positive(&field("rest_length"), worm.rest_length)?;
    finite(&field("start"), worm.start)?;
    limits::position(&field("start"), worm.start, worm.rest_length)?;
    non_negative(&field("drag"), worm.drag)?;
    match &worm.load {
        Load::Uniform(load) => finite(&field("load"), *load)?,
        Load::Loads(loads) => {
            if loads.len() != worm.points {
                return Err(Issue::new(
                    field("load"),
                    format!(
                        "Loads needs one value per point ({}), got {}",
                        worm.points,
                        loads.len()
                    ),
                ));
            }
            for (i, load) in loads.iter().enumerate() {
                finite(&format!("{at}.load[{i}]"), *load)?;
            }
        }
        Load::Schedule(schedule) => {
            validate_schedule(&field("load"), schedule, finite)?;
            if worm.drive == Drive::Kinematic {
                return Err(Issue::new(
                    field("load"),
                    "a load Schedule needs a dynamic drive (ViscoElastic or Force): the kinematic drive's theories take constant loads",
                ));
            }
        }
    }
    if let Spikes::Points(points) = &worm.spikes {
        if points.is_empty() {
            return Err(Issue::new(
                field("spikes"),
                "at least one point must carry a spike",
            ));
        }
        for (k, &p) in points.iter().enumerate() {
            if p >= worm.points {
                return Err(Issue::new(
                    format!("{at}.spikes[{k}]"),
                    format!(
                        "point {p} does not exist: points are 0..{}",
                        worm.points - 1
                    ),
                ));
            }
            if points[..k].contains(&p) {
                return Err(Issue::new(
                    format!("{at}.spikes[{k}]"),
                    format!("point {p} is listed twice"),
                ));
            }
        }
    }
    validate_drive(&field("drive"), worm, dt)?;
    validate_failures(&field("spike_failures"), worm)?;
    if let Some(gait) = &worm.gait {
        validate_gait(&field("gait"), worm, gait, dt)?;
    }
    validate_placement(at, worm, &scene.terrain)?;
    if let Some(control) = &worm.control {
        validate_control(&field("control"), worm, control, &scene.terrain)?;
    }
    let settle = worm.gait_settle_time();
    let period = worm.gait().period();
    limits::periods("duration", duration, period)?;
    // Relative slack: a period computed from rounded decimals (κ l0/ω of
    // 4.71238898038469/3.14159265358979) may exceed the one the user meant.
    if duration < (settle + period) * (1.0 - limits::PERIOD_SLACK) {
        return Err(Issue::new(
            "duration",
            format!(
                "must cover at least {} (the first gait period, discarded as transient, and one more) for worm `{}`",
                settle + period,
                worm.name
            ),
        ));
    }
    Ok(())
}

/// Spike failures: on points that have a spike, intervals that end after
/// they start, under a dynamic drive (the kinematic drive's theories take
/// the spike set as fixed).
fn validate_failures(at: &str, worm: &WormSpec) -> Result<(), Issue> {
    let spiked = worm.spike_mask();
    for (k, failure) in worm.spike_failures.iter().enumerate() {
        let here = |name: &str| format!("{at}[{k}].{name}");
        if failure.point >= worm.points || !spiked[failure.point] {
            let why = if failure.point >= worm.points {
                format!("points are 0..{}", worm.points - 1)
            } else {
                "only points with a spike (see `spikes`) can lose it".to_string()
            };
            return Err(Issue::new(
                here("point"),
                format!("point {} has no spike to break: {why}", failure.point),
            ));
        }
        interval(&format!("{at}[{k}]"), failure.from, failure.to)?;
        if worm.drive == Drive::Kinematic {
            return Err(Issue::new(
                format!("{at}[{k}]"),
                "spike failures need a dynamic drive (ViscoElastic or Force): under a Kinematic drive the theory's spike set is fixed",
            ));
        }
    }
    Ok(())
}

/// Which drives need a gait, and the actuator data.
fn validate_drive(at: &str, worm: &WormSpec, dt: f64) -> Result<(), Issue> {
    let field = |name: &str| format!("{at}.{name}");
    let gait_field = at.replace(".drive", ".gait");
    let no_gait = |what: &str| {
        if worm.gait.is_some() {
            Err(Issue::new(
                gait_field.clone(),
                format!(
                    "a drive with {what} takes no gait: the forces decide the motion, and the links start at rest_length"
                ),
            ))
        } else {
            Ok(())
        }
    };
    match &worm.drive {
        Drive::Kinematic => {
            if worm.gait.is_none() {
                return Err(Issue::new(
                    gait_field,
                    "a Kinematic drive needs a gait: the lengths its motors track",
                ));
            }
        }
        Drive::Force { links } => {
            no_gait("prescribed forces")?;
            validate_force_links(&field("links"), worm, links, dt)?;
        }
        Drive::ViscoElastic {
            stiffness,
            damping,
            input,
        } => {
            validate_value(&field("stiffness"), stiffness)?;
            validate_value(&field("damping"), damping)?;
            match input {
                Input::Mimic => {
                    if worm.points != 2 {
                        return Err(Issue::new(
                            field("input"),
                            format!(
                                "Mimic is the inch-worm's input (spec 01 §6.2) and needs points: 2, got {}; for n > 1 there is no such formula",
                                worm.points
                            ),
                        ));
                    }
                    if worm.gait.is_none() {
                        return Err(Issue::new(
                            gait_field,
                            "a Mimic input needs the gait it realises",
                        ));
                    }
                }
                Input::Links(links) => {
                    no_gait("prescribed input forces")?;
                    validate_force_links(&field("input"), worm, links, dt)?;
                }
                Input::Adaptive { .. } => {
                    if worm.gait.is_none() {
                        return Err(Issue::new(
                            gait_field,
                            "an Adaptive input needs a gait: the reference its links must track",
                        ));
                    }
                    if let Some(law) = input.adaptive_law() {
                        validate_adaptive(&field("input"), &law)?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// A worm datum that may change in time: finite and not negative, a
/// schedule's times strictly increasing.
fn validate_value(at: &str, value: &Value) -> Result<(), Issue> {
    match value {
        Value::Constant(value) => non_negative(at, *value),
        Value::Schedule(schedule) => validate_schedule(at, schedule, non_negative),
    }
}

/// A schedule: at least one point, times finite and strictly increasing,
/// each value passing `value_rule`.
fn validate_schedule(
    at: &str,
    schedule: &ScheduleSpec,
    value_rule: fn(&str, f64) -> Result<(), Issue>,
) -> Result<(), Issue> {
    if schedule.points.is_empty() {
        return Err(Issue::new(
            format!("{at}.points"),
            "a Schedule needs at least one (t, value) point",
        ));
    }
    for (k, &(t, value)) in schedule.points.iter().enumerate() {
        finite(&format!("{at}.points[{k}].t"), t)?;
        value_rule(&format!("{at}.points[{k}].value"), value)?;
        if k > 0 && t <= schedule.points[k - 1].0 {
            return Err(Issue::new(
                format!("{at}.points[{k}].t"),
                format!(
                    "a Schedule's times must increase: {} follows {}",
                    shown(t),
                    shown(schedule.points[k - 1].0)
                ),
            ));
        }
    }
    Ok(())
}

/// A constant brake: a force F+ ≥ 0 on ground that has spikes or dry
/// friction somewhere (a brake is sliding friction; on frictionless or
/// viscous ground it would act nowhere).
fn validate_brake(at: &str, friction: f64, terrain: &Terrain) -> Result<(), Issue> {
    non_negative(&format!("{at}.friction"), friction)?;
    let laws = std::iter::once(terrain.ground).chain(terrain.patches.iter().map(|p| p.ground));
    let dry = |law: GroundLaw| !matches!(law, GroundLaw::Frictionless | GroundLaw::Viscous { .. });
    if !laws.into_iter().any(dry) {
        return Err(Issue::new(
            at,
            "a brake is forward sliding friction on spikes or dry-friction ground: this terrain has neither (frictionless or viscous everywhere), so the brake would act nowhere",
        ));
    }
    Ok(())
}

/// The adaptive controller's data (spec 03 §3).
fn validate_adaptive(at: &str, law: &AdaptiveLaw) -> Result<(), Issue> {
    let field = |name: &str| format!("{at}.{name}");
    positive(&field("gamma"), law.gamma)?;
    non_negative(&field("delta"), law.delta)?;
    non_negative(&field("hold"), law.hold)?;
    positive(&field("tolerance"), law.tolerance)?;
    finite(&field("kappa"), law.kappa)?;
    finite(&field("gain"), law.initial_gain)?;
    positive(&field("inner"), law.inner)?;
    if law.inner > law.tolerance {
        return Err(Issue::new(
            field("inner"),
            format!(
                "the inner strip ε = {} must not be wider than the tolerance λ = {} (Remark 4.2: ε < λ keeps the error inside λ)",
                shown(law.inner),
                shown(law.tolerance)
            ),
        ));
    }
    Ok(())
}

/// One force program per link, each finite with a positive period.
fn validate_force_links(
    at: &str,
    worm: &WormSpec,
    links: &[SineSpec],
    dt: f64,
) -> Result<(), Issue> {
    if links.len() != worm.points - 1 {
        return Err(Issue::new(
            at,
            format!(
                "needs one force program per link ({}), got {}",
                worm.points - 1,
                links.len()
            ),
        ));
    }
    for (j, link) in links.iter().enumerate() {
        validate_sine(&format!("{at}[{j}]"), link, dt)?;
    }
    Ok(())
}

/// The values of one `Sine` program.
fn validate_sine(at: &str, link: &SineSpec, dt: f64) -> Result<(), Issue> {
    let f = |name: &str| format!("{at}.{name}");
    positive(&f("period"), link.period)?;
    limits::period_resolved(&f("period"), "the period", link.period, dt)?;
    finite(&f("mean"), link.mean)?;
    finite(&f("amplitude"), link.amplitude)?;
    finite(&f("phase"), link.phase)?;
    non_negative(&f("delay"), link.delay)?;
    if !(1..=MAX_POWER).contains(&link.power) {
        return Err(Issue::new(
            f("power"),
            format!(
                "must be between 1 and {MAX_POWER} (sin^p beyond is a train of ever narrower spikes), got {}",
                link.power
            ),
        ));
    }
    Ok(())
}

/// A_1: a distinct points of the worm, a = `resting`.
fn validate_first_mode(
    at: &str,
    first: &[usize],
    resting: usize,
    points: usize,
) -> Result<(), Issue> {
    if let Some((k, z)) = first.iter().enumerate().find(|(_, z)| **z >= points) {
        return Err(Issue::new(
            format!("{at}[{k}]"),
            format!(
                "point {z} does not exist: the worm has points 0 to {}",
                points - 1
            ),
        ));
    }
    if let Some((k, z)) = first
        .iter()
        .enumerate()
        .find(|(k, z)| first[..*k].contains(z))
    {
        return Err(Issue::new(
            format!("{at}[{k}]"),
            format!("point {z} is listed twice"),
        ));
    }
    if first.len() != resting {
        return Err(Issue::new(
            at,
            format!(
                "has {} entries but resting is {resting}: A_1 holds a points (leave resting out to take its size)",
                first.len()
            ),
        ));
    }
    Ok(())
}

fn validate_gait(at: &str, worm: &WormSpec, gait: &GaitSpec, dt: f64) -> Result<(), Issue> {
    let field = |name: &str| format!("{at}.{name}");
    match gait {
        GaitSpec::Constructed {
            resting,
            first_mode,
            amplitude,
            period,
            ..
        } => {
            if *resting < 1 || *resting >= worm.points {
                return Err(Issue::new(
                    field("resting"),
                    format!(
                        "must be between 1 and points − 1 = {} (a = N would mean no motion), got {resting}{}",
                        worm.points - 1,
                        if first_mode.is_none() {
                            "; it may be left out only when first_mode is given"
                        } else {
                            ""
                        }
                    ),
                ));
            }
            if let Some(first) = first_mode {
                validate_first_mode(&field("first_mode"), first, *resting, worm.points)?;
            }
            if !(amplitude.is_finite() && *amplitude > 0.0 && *amplitude < 1.0) {
                return Err(Issue::new(
                    field("amplitude"),
                    format!(
                        "must lie strictly between 0 and 1: links sweep l0 (1 ± ε) and must stay longer than 0, got {amplitude}"
                    ),
                ));
            }
            positive(&field("period"), *period)?;
            let gait_step = period / worm.points as f64;
            limits::resolved(
                &field("period"),
                "the gait step T/N",
                gait_step,
                dt,
                limits::MIN_STEPS_PER_GAIT_STEP,
            )?;
            limits::period_resolved(&field("period"), "the period", *period, dt)?;
        }
        GaitSpec::Links(links) => {
            if links.len() != worm.points - 1 {
                return Err(Issue::new(
                    at,
                    format!(
                        "Links needs one program per link ({}), got {}",
                        worm.points - 1,
                        links.len()
                    ),
                ));
            }
            for (j, link) in links.iter().enumerate() {
                validate_sine(&format!("{at}[{j}]"), link, dt)?;
                let spec = crate::gait::Sine::from(*link);
                let (shortest, _) = spec.range();
                if shortest <= 0.0 || spec.state(0.0).length <= 0.0 {
                    return Err(Issue::new(
                        format!("{at}[{j}].amplitude"),
                        format!(
                            "makes link {} as short as {shortest}: lengths must stay > 0",
                            j + 1
                        ),
                    ));
                }
            }
        }
        GaitSpec::Inchworm { amplitude, omega } => {
            if worm.points != 2 {
                return Err(Issue::new(
                    at,
                    format!(
                        "Inchworm is the gait of a two-point worm (spec 01 §6.2), this worm has {} points",
                        worm.points
                    ),
                ));
            }
            if !(amplitude.is_finite() && *amplitude != 0.0 && *amplitude < 0.5) {
                return Err(Issue::new(
                    field("amplitude"),
                    format!(
                        "must be non-zero and below 0.5: l(t) = l0 [1 − a (1 − cos ωt)] reaches l0 (1 − 2a), which must stay > 0, got {amplitude}"
                    ),
                ));
            }
            positive(&field("omega"), *omega)?;
            let period = std::f64::consts::TAU / omega;
            limits::period_resolved(&field("omega"), "the period 2π/ω", period, dt)?;
        }
        GaitSpec::Soliton {
            amplitude,
            wave_number,
            omega,
            ..
        } => validate_soliton(at, *amplitude, *wave_number, *omega, dt)?,
    }
    Ok(())
}

/// A strain wave needs |ε̂| < 1 (a material segment keeps a positive
/// length, spec 02 §1.1: ε ∈ (−1, 1); the reflected wave has the opposite
/// sign and cannot add to it), κ > 0 and ω > 0, and a crest passage π/ω
/// that the time step resolves. A wave longer than the body (κ l0 ≤ π) is
/// allowed: the gait and both theories take the general formulas, not the
/// short-soliton closed forms.
fn validate_soliton(
    at: &str,
    amplitude: f64,
    wave_number: f64,
    omega: f64,
    dt: f64,
) -> Result<(), Issue> {
    let field = |name: &str| format!("{at}.{name}");
    if !(amplitude.is_finite() && amplitude != 0.0 && amplitude.abs() < 1.0) {
        return Err(Issue::new(
            field("amplitude"),
            format!(
                "must be non-zero with |ε̂| < 1: the strain ε must stay in (−1, 1) so that every piece of the body keeps a positive length, got {}",
                shown(amplitude)
            ),
        ));
    }
    positive(&field("wave_number"), wave_number)?;
    positive(&field("omega"), omega)?;
    let passage = crate::gait::soliton::WIDTH / omega;
    limits::period_resolved(&field("omega"), "the crest's passage π/ω", passage, dt)
}

/// Ground-law values: forces and drag coefficients are ≥ 0 and finite; only
/// the backward stiction bound may be infinite (the ideal spike).
fn validate_ground(at: &str, law: GroundLaw) -> Result<(), Issue> {
    let field = |name: &str| format!("{at}.{name}");
    let bound = |name: &str, value: f64| {
        if value >= 0.0 && (value <= MAX_MAGNITUDE || value == f64::INFINITY) {
            Ok(())
        } else {
            Err(Issue::new(
                field(name),
                format!(
                    "must be ≥ 0 and at most {MAX_MAGNITUDE:.0e} (inf for a bound that never gives way), got {}",
                    shown(value)
                ),
            ))
        }
    };
    match law {
        GroundLaw::Spikes | GroundLaw::Frictionless => Ok(()),
        GroundLaw::FiniteSpikes { strength } => positive(&field("strength"), strength),
        GroundLaw::Coulomb {
            static_backward,
            static_forward,
            backward,
            forward,
        } => {
            bound("static_backward", static_backward)?;
            non_negative(&field("static_forward"), static_forward)?;
            non_negative(&field("backward"), backward)?;
            non_negative(&field("forward"), forward)
        }
        GroundLaw::Sticky {
            static_backward,
            static_forward,
        } => {
            bound("static_backward", static_backward)?;
            non_negative(&field("static_forward"), static_forward)
        }
        GroundLaw::Slidy { backward, forward } | GroundLaw::Viscous { backward, forward } => {
            non_negative(&field("backward"), backward)?;
            non_negative(&field("forward"), forward)
        }
    }
}

/// An interval [from, to) at `at` (`from`, `to` its fields): either end
/// may be infinite on its own side, and it must not be empty.
fn interval(at: &str, from: f64, to: f64) -> Result<(), Issue> {
    if from != f64::NEG_INFINITY {
        finite(&format!("{at}.from"), from)?;
    }
    if to != f64::INFINITY {
        finite(&format!("{at}.to"), to)?;
    }
    if to <= from {
        return Err(Issue::new(
            format!("{at}.to"),
            format!(
                "must be greater than from = {}, got {}",
                shown(from),
                shown(to)
            ),
        ));
    }
    Ok(())
}

/// A finite number of at most [`MAX_MAGNITUDE`].
fn finite(field: &str, value: f64) -> Result<(), Issue> {
    if value.is_finite() && value.abs() <= MAX_MAGNITUDE {
        Ok(())
    } else {
        Err(Issue::new(
            field,
            format!(
                "must be a finite number of magnitude at most {MAX_MAGNITUDE:.0e}, got {}",
                shown(value)
            ),
        ))
    }
}

/// A finite number in [[`MIN_POSITIVE`], [`MAX_MAGNITUDE`]].
fn positive(field: &str, value: f64) -> Result<(), Issue> {
    if (MIN_POSITIVE..=MAX_MAGNITUDE).contains(&value) {
        Ok(())
    } else {
        Err(Issue::new(
            field,
            format!(
                "must be positive, between {MIN_POSITIVE:.0e} and {MAX_MAGNITUDE:.0e}, got {}",
                shown(value)
            ),
        ))
    }
}

fn non_negative(field: &str, value: f64) -> Result<(), Issue> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(Issue::new(
            field,
            format!("must not be negative, got {value}"),
        ))
    }
}

/// A number as a reader wants it in a message: plain where that is short,
/// in exponent form where it is not (1e300 has 301 digits).
pub fn shown(value: f64) -> String {
    if value == 0.0 || !value.is_finite() || (1e-4..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}
