//! The analytic prediction for a scene alone (`vermis theory`): thresholds,
//! closed forms and the theory's motion (the central equation, or the
//! reference integrator under dynamic drives), without a simulation.

use std::fmt;
use std::sync::Arc;

use crate::control::{CycleLog, GearController};
use crate::gait::Gait;
use crate::report::steady::{Steady, steady};
use crate::report::summary::{STILL_SPEED, TheorySummary};
use crate::report::track::{PowerTally, TrackSetup, Work};
use crate::scene::control::WormControl;
use crate::scene::{Scene, limits};
use crate::theory::continuum::{Continuum, Medium, RunPrediction, SpikeSet};
use crate::theory::thresholds::{
    Bump, MaximalSpeed, PeriodScan, local_thresholds, maximal_speed, scan_period,
};
use crate::theory::{LinkProgram, WormTheory, stoky};

/// The theory of one worm of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct WormPrediction {
    /// The worm's name.
    pub name: String,
    /// N: mass points.
    pub points: usize,
    /// Γ* including the slope.
    pub mean_load: f64,
    /// σ over one period: thresholds for any gait.
    pub scan: PeriodScan,
    /// Central-equation mean speed over whole periods after the first.
    pub mean_speed: f64,
    /// The averaging window [from, to].
    pub window: (f64, f64),
    /// The steady mean speed over the last whole periods, if the transient
    /// died out ([`crate::report::steady`]).
    pub steady: Option<Steady>,
    /// Closed forms of spec 01 §4.4 for constructed gaits.
    pub closed_form: Option<ClosedForm>,
    /// The theory's name, as in `report.json`.
    pub model: String,
    /// Whether σ and its thresholds describe this worm (a gait to follow, on spikes).
    pub has_gait: bool,
    /// STOKY two-point worms: the asymptotic mean speed (3.21) and mean
    /// actuator power of the periodic state.
    pub stoky: Option<(f64, f64)>,
    /// On a curved terrain, σ's thresholds on the local load Γ(s*) at the
    /// centre ([`local_thresholds`]); Γ* is then the constant loads alone.
    pub local: Option<PeriodScan>,
    /// λ̂ of spikes of finite strength.
    pub spike_strength: Option<f64>,
    /// The centre's displacement over the whole run.
    pub distance: f64,
    /// Fraction of the run with no point at rest.
    pub skid_fraction: f64,
    /// ⟨P_a⟩ over the window, from the theory's power balance.
    pub actuator_power: f64,
    /// Per-point results, where the theory resolves every point (dynamic
    /// drives, and kinematic drive on ground other than ideal spikes).
    pub dynamic: Option<DynamicPrediction>,
    /// Strain-wave gaits: the continuum theory (spec 02 §1).
    pub continuum: Option<ContinuumPrediction>,
    /// Under a controller: the cycles it chose on the theory's state.
    pub control: Option<CycleLog>,
}

/// The continuum theory of a strain-wave worm (spec 02 §1.2–§1.7), per unit
/// reference length: ρ0 = m/r, k0/r and Γ*/r for cells of length r.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuumPrediction {
    /// K = the spiked cell centres.
    pub actual: RunPrediction,
    /// K = [0, l0], the dense limit of §1.6.
    pub dense: RunPrediction,
}

/// Per-point results of a dynamic drive over the averaging window.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicPrediction {
    /// Mean speed of every point.
    pub point_speeds: Vec<f64>,
    /// Largest ground (spike) force on every point.
    pub peak_ground_forces: Vec<f64>,
    /// ⟨P_a⟩ = ⟨−Σ μ_j l̇_j⟩.
    pub actuator_power: f64,
    /// Fraction of the window with no point at rest.
    pub skid_fraction: f64,
}

/// Resolution at which a dynamic prediction samples peaks and power.
const SAMPLES_PER_PERIOD: f64 = 2000.0;

/// (2.49), (2.50), (2.53) and, for D² gaits without drag, (2.54)–(2.56).
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedForm {
    /// The load Γ0 below which the worm skids (2.49).
    pub no_skid_load: f64,
    /// The spike strength λ̂ the gait needs (N σ_max).
    pub spike_strength_bound: f64,
    /// The kinematical mean speed.
    pub mean_speed: f64,
    /// The fastest gait of this kind, where the theory gives it.
    pub maximal: Option<MaximalSpeed>,
}

/// The prediction for every worm of a validated scene over its duration.
pub fn predict(scene: &Scene) -> Vec<WormPrediction> {
    scene
        .worms
        .iter()
        .enumerate()
        .map(|(w, spec)| {
            let model = spec.model(&scene.physics, &scene.terrain);
            let gait = Arc::new(spec.gait());
            let scan = scan_period(gait.as_ref(), &model);
            let mean_load = model.mean_load();
            let closed_form = match gait.as_ref() {
                Gait::Constructed(g) => {
                    let d = *g.data();
                    Some(ClosedForm {
                        no_skid_load: d.no_skid_load(model.mass, model.drag),
                        spike_strength_bound: d
                            .spike_strength_bound(model.mass, model.drag, mean_load),
                        mean_speed: d.mean_speed(),
                        maximal: (d.bump == Bump::D2 && model.drag == 0.0 && mean_load > 0.0).then(
                            || {
                                maximal_speed(
                                    d.points,
                                    d.resting,
                                    d.amplitude,
                                    d.rest_length,
                                    model.mass,
                                    mean_load,
                                )
                            },
                        ),
                    })
                }
                Gait::Harmonic(_) | Gait::Soliton(_) | Gait::Shifting(_) | Gait::Commanded(_) => {
                    None
                }
            };
            let (motion, control) = match WormControl::of(scene, w) {
                Some((control, gait)) => {
                    let (motion, log) = controlled_motion(scene, w, control.theory, gait);
                    (motion, Some(log))
                }
                None => (theory_motion(scene, w, &gait, Some(&scan)), None),
            };
            WormPrediction {
                name: spec.name.clone(),
                points: spec.points,
                mean_load,
                scan,
                mean_speed: motion.mean_speed,
                window: motion.window,
                steady: motion.steady,
                closed_form,
                model: scene.theory_model(w, scan.sigma_min),
                has_gait: spec.gait.is_some() && scene.terrain.spiky(),
                stoky: stoky_asymptotics(scene, spec, &gait),
                local: local_thresholds(gait.as_ref(), &model),
                spike_strength: scene.terrain.ground.strength(),
                distance: motion.distance,
                skid_fraction: motion.skid_fraction,
                actuator_power: motion.actuator_power,
                dynamic: motion.dynamic,
                continuum: continuum_prediction(spec, &gait, mean_load),
                control,
            }
        })
        .collect()
}

/// The theory's mean speed of worm `w` over whole periods after the first,
/// alone: what a sweep's theory curve needs of [`predict`].
pub fn theory_mean_speed(scene: &Scene, w: usize) -> f64 {
    theory_motion(scene, w, &Arc::new(scene.worms[w].gait()), None).mean_speed
}

/// [`theory_mean_speed`] with the gait's thresholds at hand (the period
/// scan, or closed forms of its values): the theory does not scan again.
pub fn theory_mean_speed_scanned(scene: &Scene, w: usize, scan: &PeriodScan) -> f64 {
    theory_motion(scene, w, &Arc::new(scene.worms[w].gait()), Some(scan)).mean_speed
}

/// What the theory of one worm did over the scene's duration, as
/// report.json's `theory` part has it.
#[derive(Clone, Debug, PartialEq)]
pub struct TheoryMotion {
    /// Mean speed of the centre over whole periods after the first.
    pub mean_speed: f64,
    /// The averaging window [from, to].
    pub window: (f64, f64),
    /// The steady mean speed over the last whole periods of the window.
    pub steady: Option<Steady>,
    /// The centre's displacement over the whole run.
    pub distance: f64,
    /// Fraction of the run with no point at rest.
    pub skid_fraction: f64,
    /// ⟨P_a⟩ over the window, from the theory's power balance.
    pub actuator_power: f64,
    /// Per-point results, where the theory resolves every point.
    pub dynamic: Option<DynamicPrediction>,
}

/// The theory of one worm advanced in chunks, tallied as a run's track
/// tallies it: skidding time, peaks of the ground forces, and the power
/// balance over the window (the theory's own work where it computes one,
/// else what the loads, drag and kinetic energy leave for the actuators).
struct Tally<'a> {
    theory: WormTheory,
    setup: &'a TrackSetup,
    skidding: f64,
    peaks: Vec<f64>,
    power: PowerTally,
    before: Vec<f64>,
    after: Vec<f64>,
    positions: Vec<f64>,
}

impl<'a> Tally<'a> {
    fn new(theory: WormTheory, setup: &'a TrackSetup) -> Self {
        let peaks = vec![0.0; theory.points()];
        Self {
            theory,
            setup,
            skidding: 0.0,
            peaks,
            power: PowerTally::default(),
            before: Vec::new(),
            after: Vec::new(),
            positions: Vec::new(),
        }
    }

    /// Advances by `span` in one go (no power tallied).
    fn skip(&mut self, span: f64) {
        if span > 0.0 {
            self.theory.advance(span);
            self.skidding += self.theory.skid_fraction() * span;
        }
    }

    /// Advances by `chunks` chunks of `chunk`, tallying each.
    fn sample(&mut self, t: f64, chunk: f64, chunks: usize) {
        for k in 0..chunks {
            self.theory.velocities_into(&mut self.before);
            self.theory.advance(chunk);
            self.skidding += self.theory.skid_fraction() * chunk;
            for (peak, g) in
                (self.peaks.iter_mut()).zip(self.theory.ground_forces().unwrap_or_default())
            {
                *peak = peak.max(g);
            }
            self.theory.velocities_into(&mut self.after);
            self.theory.positions_into(&mut self.positions);
            let end = t + (k + 1) as f64 * chunk;
            let velocities = (self.before.as_slice(), self.after.as_slice());
            let work = self.theory.last_work().unwrap_or_else(|| {
                Work::closing_step(self.setup, (end, chunk), &self.positions, velocities)
            });
            let kinetic = (
                self.setup.kinetic_energy(velocities.0),
                self.setup.kinetic_energy(velocities.1),
            );
            self.power.add(chunk, work, kinetic);
        }
    }
}

/// Runs worm `w`'s theory over the scene's duration: its mean speed over
/// whole periods after the first, the window, the distance, the time
/// skidding, ⟨P_a⟩ and the per-point results where the theory resolves
/// every point.
fn theory_motion(
    scene: &Scene,
    w: usize,
    gait: &Arc<Gait>,
    scan: Option<&PeriodScan>,
) -> TheoryMotion {
    let spec = &scene.worms[w];
    let period = gait.period();
    let settle = spec.gait_settle_time();
    let periods = limits::whole_periods(scene.duration - settle, period).max(1.0);
    let span = periods * period;
    let window = (settle, settle + span);
    let model = spec.model(&scene.physics, &scene.terrain);
    let setup = TrackSetup::new(gait, &model, spec.rest_length, settle);
    let theory = scene.worm_theory_scanned(w, gait, scan);
    let resolves_points = !matches!(theory, WormTheory::Kinematic(_));
    let mut tally = Tally::new(theory, &setup);
    let start = tally.theory.centre_of_mass();
    tally.skip(settle);
    let (from, skidded) = (tally.theory.positions(), tally.skidding);
    let settled = tally.theory.centre_of_mass() - start;
    let mut moves = Vec::new();
    let (moved, repeats) =
        periodic_distance(&mut tally, period, periods as usize, settle, &mut moves);
    let floor = STILL_SPEED * spec.rest_length / period;
    let points = tally.theory.positions();
    let window_skid = (tally.skidding - skidded) / span;
    // The tail after the window (after a repeated period the theory's
    // state is that of the window's end, shifted).
    let tail_from = tally.theory.centre_of_mass();
    tally.skip(scene.duration - window.1);
    let tail = tally.theory.centre_of_mass() - tail_from;
    let dynamic = resolves_points.then(|| DynamicPrediction {
        point_speeds: points
            .iter()
            .zip(&from)
            .map(|(x, x0)| (x - x0) / span)
            .collect(),
        peak_ground_forces: tally.peaks.clone(),
        actuator_power: tally.power.means()[0],
        skid_fraction: window_skid,
    });
    TheoryMotion {
        mean_speed: moved / span,
        window,
        steady: steady(&moves, repeats, settle, period, floor),
        distance: settled + moved + tail,
        skid_fraction: tally.skidding / scene.duration,
        actuator_power: tally.power.means()[0],
        dynamic,
    }
}

/// How far the centre moves over `periods` periods of the theory from its
/// state at `t`, tallied chunk by chunk. On straight ground the central
/// equation's state at a period's start is w alone (the gait is
/// T-periodic and the head does not enter it; on a curve the loads depend
/// on where the worm is), so once w comes back to what it was a period
/// before, every later period repeats that one's move, time skidding and
/// work: a skidding worm whose w returns to 0 in every period repeats from
/// its second, a worm that skids throughout once w has converged (to
/// rounding). The rest is counted, not integrated, which agrees with
/// integrating every period to the sub-steps' own error (7.5e-8 on the
/// skidding N = 7 worm): `vermis theory` and the optimiser's theory then
/// cost a few periods whatever the duration. Each integrated period's
/// move is pushed to `moves`; returned with the distance is the number of
/// periods counted after them, each moving as the last.
fn periodic_distance(
    tally: &mut Tally<'_>,
    period: f64,
    periods: usize,
    t: f64,
    moves: &mut Vec<f64>,
) -> (f64, usize) {
    let start = tally.theory.centre_of_mass();
    let chunk = period / SAMPLES_PER_PERIOD;
    let chunks = SAMPLES_PER_PERIOD as usize;
    let repeatable = match &tally.theory {
        WormTheory::Kinematic(c) => c.worm().terrain.is_none(),
        _ => false,
    };
    let skid = |tally: &Tally<'_>| match &tally.theory {
        WormTheory::Kinematic(c) => c.state().w,
        _ => f64::NAN,
    };
    let mut before = skid(tally);
    for done in 1..=periods {
        let from = tally.theory.centre_of_mass();
        let (work, skidding) = (tally.power.work, tally.skidding);
        tally.sample(t + (done - 1) as f64 * period, chunk, chunks);
        moves.push(tally.theory.centre_of_mass() - from);
        let w = skid(tally);
        let repeats_itself = (w - before).abs() <= 1e-15 * w.abs().max(before.abs());
        if repeats_itself && repeatable && done < periods {
            let repeats = (periods - done) as f64;
            let mut last = tally.power.work;
            last.add(work.scaled(-1.0));
            tally.power.work.add(last.scaled(repeats));
            tally.power.time += repeats * period;
            tally.skidding += repeats * (tally.skidding - skidding);
            let now = tally.theory.centre_of_mass();
            return (now - start + repeats * (now - from), periods - done);
        }
        before = w;
    }
    (tally.theory.centre_of_mass() - start, 0)
}

/// Runs a controlled worm's theory with its controller, step by step at
/// the scene's dt as a run decides its cycles, over the whole duration:
/// its motion (tallied over whole periods after the first) and the cycles.
fn controlled_motion(
    scene: &Scene,
    w: usize,
    mut control: GearController,
    gait: Gait,
) -> (TheoryMotion, CycleLog) {
    let spec = &scene.worms[w];
    let period = gait.period();
    let settle = spec.gait_settle_time();
    let periods = limits::whole_periods(scene.duration - settle, period).max(1.0);
    let window = (settle, settle + periods * period);
    let model = spec.model(&scene.physics, &scene.terrain);
    let gait = Arc::new(gait);
    let setup = TrackSetup::new(&gait, &model, spec.rest_length, settle);
    let mut tally = Tally::new(scene.worm_theory(w, &gait), &setup);
    let dt = scene.physics.dt;
    let steps = |t: f64| (t / dt).round() as u64;
    let (settle_step, end_step, last) = (steps(window.0), steps(window.1), steps(scene.duration));
    let first = tally.theory.centre_of_mass();
    let mut start = first;
    let mut end = first;
    let per_period = steps(period);
    let mut marks = Vec::new();
    for step in 0..last {
        let t = step as f64 * dt;
        if let Some(cycle) = control.before_step(t, dt, tally.theory.centre_of_mass()) {
            tally
                .theory
                .set_program(Arc::new(Gait::Shifting(cycle.gait.clone())));
            tally.theory.set_brake(cycle.brake_friction);
        }
        match (settle_step..end_step).contains(&step) {
            true => tally.sample(t, dt, 1),
            false => tally.skip(dt),
        }
        if step + 1 == settle_step {
            start = tally.theory.centre_of_mass();
        }
        let boundary = step + 1 >= settle_step && (step + 1 - settle_step) % per_period.max(1) == 0;
        if boundary && step < end_step {
            marks.push(tally.theory.centre_of_mass());
        }
        if step + 1 == end_step {
            end = tally.theory.centre_of_mass();
        }
    }
    let floor = STILL_SPEED * spec.rest_length / period;
    let motion = TheoryMotion {
        mean_speed: (end - start) / (window.1 - window.0),
        window,
        steady: steady(
            &crate::report::steady::moves(marks.into_iter()),
            0,
            window.0,
            period,
            floor,
        ),
        distance: tally.theory.centre_of_mass() - first,
        skid_fraction: tally.skidding / scene.duration,
        actuator_power: tally.power.means()[0],
        dynamic: None,
    };
    (motion, control.log().clone())
}

/// (3.21) for a two-point worm with one harmonic link on uniform viscous ground.
fn stoky_asymptotics(
    scene: &Scene,
    spec: &crate::scene::WormSpec,
    gait: &Gait,
) -> Option<(f64, f64)> {
    let crate::scene::GroundLaw::Viscous { backward, forward } = scene.terrain.ground else {
        return None;
    };
    let Gait::Harmonic(h) = gait else {
        return None;
    };
    if spec.points != 2 || !scene.terrain.patches.is_empty() || spec.drag != 0.0 {
        return None;
    }
    let link = h.links[0];
    let a0 = 0.5 * link.amplitude.abs() * std::f64::consts::TAU / link.period;
    let k = stoky::anisotropy(backward, forward);
    let k0 = 0.5 * (backward + forward);
    Some((
        a0 * stoky::asymptotic_speed(k),
        stoky::asymptotic_actuator_power(k, k0, a0),
    ))
}

/// The continuum theory for a strain-wave gait, on the worm's spike set and on the dense one.
fn continuum_prediction(
    spec: &crate::scene::WormSpec,
    gait: &Gait,
    mean_load: f64,
) -> Option<ContinuumPrediction> {
    let Gait::Soliton(wave) = gait else {
        return None;
    };
    let r = wave.cell_length;
    let medium = Medium {
        density: spec.mass / r,
        drag: spec.drag / r,
        load: mean_load / r,
    };
    let centres = spec
        .spike_mask()
        .iter()
        .enumerate()
        .filter(|(_, k)| **k)
        .map(|(i, _)| wave.centre(i))
        .collect();
    let on = |spikes| Continuum::new(wave, spikes).predict(medium);
    Some(ContinuumPrediction {
        actual: on(SpikeSet::Points(centres)),
        dense: on(SpikeSet::Dense),
    })
}

impl fmt::Display for WormPrediction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.scan;
        let regime = match (&self.dynamic, s.sigma_min >= 0.0) {
            (Some(_), _) if self.model.ends_with("kinematic-drive") => {
                "kinematic drive on friction ground: one degree of freedom, x*, with every point's ground law"
            }
            (Some(_), _) => "dynamic drive: every point its own degree of freedom (spec 01 §5–§6)",
            (None, true) => "kinematic: σ ≥ 0 throughout, the kinematical theory (2.32) holds",
            (None, false) => {
                "skidding: σ < 0 in parts of the period, the central equation (2.33) governs"
            }
        };
        writeln!(
            f,
            "worm `{}` (N = {}), theory `{}`: {regime}",
            self.name, self.points, self.model
        )?;
        let label = match self.local.is_some() {
            true => "Γ* (constant loads)",
            false => "Γ* (loads + slope)",
        };
        writeln!(f, "  {label:<30}{:>12.6}", self.mean_load)?;
        if self.local.is_some() {
            writeln!(
                f,
                "  on this terrain each point adds m g sin β(s); the thresholds below bound the local load Γ(s*) at the centre (Assumption 2.34)"
            )?;
        }
        if self.has_gait {
            self.gait_thresholds(f)?;
        }
        if let Some(log) = &self.control {
            writeln!(f, "  gears (a per cycle)           {}", log.gears())?;
            if let Some(reason) = &log.stopped {
                writeln!(f, "  stopped: {reason}")?;
            }
        }
        writeln!(
            f,
            "  mean speed of the theory      {:>12.6}   (t = {:.4} to {:.4})",
            self.mean_speed, self.window.0, self.window.1
        )?;
        if let Some((speed, power)) = self.stoky {
            writeln!(f, "  STOKY asymptotic speed (3.21) {speed:>12.6}")?;
            writeln!(f, "  STOKY asymptotic ⟨P_a⟩        {power:>12.6}")?;
        }
        if let Some(d) = &self.dynamic {
            let list = |v: &[f64]| {
                v.iter()
                    .map(|x| format!("{x:.5}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            writeln!(
                f,
                "  point mean speeds             [{}]",
                list(&d.point_speeds)
            )?;
            writeln!(
                f,
                "  peak ground forces            [{}]",
                list(&d.peak_ground_forces)
            )?;
            writeln!(
                f,
                "  actuator power ⟨P_a⟩          {:>12.6}",
                d.actuator_power
            )?;
            writeln!(
                f,
                "  fraction with no point at rest{:>12.4}",
                d.skid_fraction
            )?;
        }
        if let Some(c) = &self.continuum {
            continuum_lines(f, "continuum, K = the spikes", &c.actual)?;
            continuum_lines(f, "continuum, K = [0, l0]", &c.dense)?;
        }
        if let Some(c) = &self.closed_form {
            writeln!(
                f,
                "  closed forms{}: Γ0 = {:.6}, λ̂ ≥ {:.6}, v̄ = {:.6}",
                if self.local.is_some() {
                    " (on the local load Γ(s*); λ̂ at Γ(s*) = Γ*)"
                } else {
                    ""
                },
                c.no_skid_load,
                c.spike_strength_bound,
                c.mean_speed
            )?;
            if let Some(m) = &c.maximal {
                writeln!(
                    f,
                    "  at this load (2.54)–(2.56): ω_max = {:.6}, v̄_max = {:.6}, needs λ̂ ≥ {:.6}",
                    m.omega, m.mean_speed, m.spike_strength
                )?;
            }
        }
        Ok(())
    }
}

/// One spike set's continuum prediction (per unit reference length).
fn continuum_lines(f: &mut fmt::Formatter<'_>, title: &str, p: &RunPrediction) -> fmt::Result {
    writeln!(f, "  {title}:")?;
    writeln!(f, "    mean speed per run          {:>12.6}", p.mean_speed)?;
    writeln!(
        f,
        "    peak head speed V0          {:>12.6}",
        p.peak_head_speed
    )?;
    let course: Vec<String> = p.head_speeds.iter().map(|v| format!("{v:.4}")).collect();
    writeln!(f, "    V0 at t = 0, T/8, …, T      [{}]", course.join(", "))?;
    writeln!(
        f,
        "    W0 over a run               [{:.6}, {:.6}]",
        p.com_speed_range.0, p.com_speed_range.1
    )?;
    writeln!(f, "    σ_min (2.80), per length    {:>12.6}", p.sigma_min)?;
    writeln!(f, "    load needed for σ ≥ 0       {:>12.6}", p.load_needed)
}

impl WormPrediction {
    /// σ and the thresholds of the gait's kinematical theory (2.34), (2.49), (2.50), (2.53).
    fn gait_thresholds(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.local.as_ref().unwrap_or(&self.scan);
        let (on, at) = match self.local {
            Some(_) => (" on Γ(s*)", " at Γ(s*) = Γ*"),
            None => ("", ""),
        };
        writeln!(
            f,
            "  {:<30}[{:.6}, {:.6}]",
            format!("σ over a period{at}"),
            s.sigma_min,
            s.sigma_max
        )?;
        writeln!(
            f,
            "  {:<30}{:>12.6}",
            format!("no-skid threshold Γ0 (2.49){on}"),
            s.no_skid_load
        )?;
        writeln!(
            f,
            "  {:<30}{:>12.6}",
            format!("spike strength needed (2.50){at}"),
            s.spike_strength_bound
        )?;
        writeln!(
            f,
            "  kinematic mean speed (2.53)   {:>12.6}",
            s.kinematic_mean_speed
        )
    }
}

/// `vermis theory SCENE --json` (docs/src/cli.md): report.json's shape with only
/// the theory's parts, `worms[].theory` carrying the fields a prediction
/// alone determines.
#[derive(Clone, Debug, serde::Serialize, PartialEq)]
pub struct TheoryReport {
    /// The scene's name.
    pub scene: String,
    /// The time the theory was integrated over.
    pub duration: f64,
    /// One entry per worm, in scene order.
    pub worms: Vec<TheoryWorm>,
}

/// One worm of a [`TheoryReport`].
#[derive(Clone, Debug, serde::Serialize, PartialEq)]
pub struct TheoryWorm {
    /// The worm's name.
    pub name: String,
    /// N.
    pub points: usize,
    /// What the theory says: report.json's `theory` part, the same type
    /// and serializer.
    pub theory: TheorySummary,
}

impl WormPrediction {
    /// report.json's `theory` part of this prediction.
    pub fn summary(&self) -> TheorySummary {
        let point_speeds = match &self.dynamic {
            Some(d) => d.point_speeds.clone(),
            // The central equation: over whole periods every point moves
            // as the centre does (the shape is T-periodic).
            None => vec![self.mean_speed; self.points],
        };
        TheorySummary {
            model: self.model.clone(),
            mean_speed: self.mean_speed,
            steady_speed: self.steady.map(|s| s.speed),
            steady_window: self.steady.map(|s| s.window),
            point_speeds,
            distance: self.distance,
            kinematic_mean_speed: self.scan.kinematic_mean_speed,
            mean_load: self.mean_load,
            sigma_min: self.scan.sigma_min,
            no_skid_load: self.scan.no_skid_load,
            spike_strength_bound: self.scan.spike_strength_bound,
            skid_fraction: self.skid_fraction,
            spike_strength: self.spike_strength,
            spikes_hold: (self.spike_strength).map(|s| s >= self.scan.spike_strength_bound),
            actuator_power: self.actuator_power,
            control: self.control.as_ref().map(Into::into),
            adaptive: None,
        }
    }
}

impl TheoryReport {
    /// The report of `predictions` for `scene`.
    pub fn new(scene: &Scene, predictions: &[WormPrediction]) -> Self {
        let worms = predictions
            .iter()
            .map(|p| TheoryWorm {
                name: p.name.clone(),
                points: p.points,
                theory: p.summary(),
            })
            .collect();
        Self {
            scene: scene.name.clone(),
            duration: scene.duration,
            worms,
        }
    }
}
