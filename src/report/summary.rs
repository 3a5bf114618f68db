//! The `report.json` contract (docs/src/cli.md) and the summary table.

use serde::Serialize;

use super::feedback::FeedbackSummary;
use super::steady::{Steady, moves, steady};
use super::track::{PowerTally, WormTrack};
use crate::theory::thresholds::PeriodScan;

/// The whole run.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Report {
    /// The scene's name.
    pub scene: String,
    /// Simulated time.
    pub duration: f64,
    /// The fixed step.
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds of the stepping loop.
    pub wall_seconds: f64,
    /// Simulated time per wall-clock time.
    pub real_time_factor: f64,
    /// One report per worm, in scene order.
    pub worms: Vec<WormReport>,
    /// On a curved terrain, every worm's σ thresholds on the local load
    /// Γ(s*) at the centre, which the table prints; not part of report.json.
    #[serde(skip)]
    pub local_thresholds: Vec<Option<PeriodScan>>,
}

/// One worm: simulation, theory and their difference.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WormReport {
    /// The worm's name.
    pub name: String,
    /// N: mass points.
    pub points: usize,
    /// What the simulation did.
    pub sim: SimSummary,
    /// What the theory says.
    pub theory: TheorySummary,
    /// |sim.mean_speed − theory.mean_speed| / |theory.mean_speed|, or over
    /// [`STILL_SPEED`] · l0/T where the theory's speed is smaller (a worm
    /// the theory holds still): never inf or NaN for a finished run.
    pub relative_error: f64,
}

/// What the rapier simulation did.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SimSummary {
    /// Centre-of-mass speed averaged over whole gait periods after the first.
    pub mean_speed: f64,
    /// The steady mean speed (the book's v∞): the mean over the last whole
    /// periods once the transient has died out ([`super::steady`]); null
    /// if it has not.
    pub steady_speed: Option<f64>,
    /// [t0, t1] of `steady_speed`.
    pub steady_window: Option<[f64; 2]>,
    /// Every point's mean speed over the same periods (they differ under
    /// prescribed forces, where the points drift apart).
    pub point_speeds: Vec<f64>,
    /// Centre-of-mass displacement over the run.
    pub distance: f64,
    /// Largest per-period sum of backward displacements of one spiked point.
    pub max_backslip: f64,
    /// Largest |l_j − L_j(t)| over the run, relative to l0.
    pub link_tracking_error: f64,
    /// Fraction of steps whose resting set equals the theory's.
    pub resting_set_agreement: f64,
    /// RMS of Σλ − N λ* over the RMS of N λ* after the first period; only for
    /// worms on a gait in the kinematic regime (null when the theory predicts
    /// skidding, where N λ* vanishes on whole intervals, or under prescribed
    /// forces, whose spike forces are impacts: a relative error means nothing).
    pub spike_force_rms_error: Option<f64>,
    /// Largest Σλ.
    pub max_spike_force_sum: f64,
    /// Fraction of steps with no resting spiked point.
    pub skid_fraction: f64,
    /// Fraction of steps in which the ground pushed no spike (Σλ = 0):
    /// skidding judged by force. It sees skids near the no-skid threshold
    /// (2.49) that are too short and slow for the velocity rule of
    /// `skid_fraction` (a skid 0.1 % above the threshold lasts ~3 ms at
    /// ~1e-5 l0/T, under the resting threshold 1e-2 ε l0/T).
    pub unloaded_fraction: f64,
    /// Largest single spike (ground) force λ_i.
    pub max_spike_force: f64,
    /// Fraction of steps in which a spike of finite strength gave way (a
    /// point slid backward on it); 0 for ideal spikes.
    pub overload_fraction: f64,
    /// The power balance over whole periods after the first.
    pub power: PowerSummary,
    /// Under a controller: the cycles it chose on the simulation's state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSummary>,
    /// Under an adaptive input: the simulation's λ-tracking loop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<FeedbackSummary>,
}

/// The cycles a controller chose (`report.json`'s `control`, docs/src/cli.md).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ControlSummary {
    /// Every cycle: start time, centre's arc length, a, ε, B.
    pub cycles: Vec<CycleSummary>,
    /// Why no gear was feasible, if the worm had to stop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
}

/// One cycle of [`ControlSummary`].
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct CycleSummary {
    /// Start time.
    pub t: f64,
    /// Centre-of-mass arc length at the start.
    pub s: f64,
    /// a.
    pub resting: usize,
    /// ε.
    pub amplitude: f64,
    /// B.
    pub brake: f64,
    /// ε' where HILLY 2's throttle acts (absent at the gait's own ε).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub throttle: Option<f64>,
}

impl From<&crate::control::CycleLog> for ControlSummary {
    fn from(log: &crate::control::CycleLog) -> Self {
        Self {
            cycles: log
                .cycles
                .iter()
                .map(|c| CycleSummary {
                    t: c.t,
                    s: c.s,
                    resting: c.resting,
                    amplitude: c.amplitude,
                    brake: c.brake,
                    throttle: c.throttle,
                })
                .collect(),
            stopped: log.stopped.clone(),
        }
    }
}

impl ControlSummary {
    /// The gears as the book prints them (`6666555566645566666`).
    pub fn gears(&self) -> String {
        crate::control::cycles::gear_string(self.cycles.iter().map(|c| c.resting))
    }

    /// HILLY 2's brake and throttle over the cycles, in words (empty if
    /// neither acted): how many cycles braked, with the largest B, and how
    /// many were throttled, with the smallest ε.
    pub fn brakes_and_throttle(&self) -> String {
        let braked: Vec<f64> = self
            .cycles
            .iter()
            .map(|c| c.brake)
            .filter(|&b| b > 0.0)
            .collect();
        let throttled: Vec<f64> = self.cycles.iter().filter_map(|c| c.throttle).collect();
        let mut parts = Vec::new();
        if !braked.is_empty() {
            let largest = braked.iter().copied().fold(0.0, f64::max);
            parts.push(format!(
                "braked in {} cycles (B up to {largest:.4})",
                braked.len()
            ));
        }
        if !throttled.is_empty() {
            let smallest = throttled.iter().copied().fold(f64::INFINITY, f64::min);
            parts.push(format!(
                "throttled in {} cycles (ε down to {smallest:.4})",
                throttled.len()
            ));
        }
        parts.join(", ")
    }
}

/// Period means of the power balance (spec 01 §3.4, (2.26)–(2.30), V16):
/// ⟨P_a⟩ = ⟨k0 Σẋ²⟩ + ⟨Σ Γ_i ẋ_i⟩ + ⟨ground dissipation⟩ + ΔE_kin / T.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PowerSummary {
    /// ⟨P_a⟩ = ⟨−Σ μ_j l̇_j⟩, the actuator power.
    pub actuator: f64,
    /// ⟨k0 Σ ẋ_i²⟩, dissipated by the Stokes drag.
    pub drag: f64,
    /// ⟨Σ Γ_i ẋ_i⟩, spent against the loads (slope included).
    pub load: f64,
    /// ⟨−Σ g_i ẋ_i⟩, dissipated by the ground law (0 for ideal spikes).
    pub ground: f64,
    /// Lost to the terrain's normal reaction: 0 on straight ground; on a
    /// curve the share a discrete path gives it, of first order in dt.
    pub support: f64,
    /// Change of kinetic energy over the window, per time.
    pub kinetic: f64,
    /// |actuator − drag − load − ground − support − kinetic| over the
    /// largest of these and the mean absolute actuator power.
    pub imbalance: f64,
}

impl From<&PowerTally> for PowerSummary {
    fn from(tally: &PowerTally) -> Self {
        let [actuator, drag, load, ground, support, kinetic] = tally.means();
        Self {
            actuator,
            drag,
            load,
            ground,
            support,
            kinetic,
            imbalance: tally.imbalance(),
        }
    }
}

/// What the theory predicts for the same worm and gait.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TheorySummary {
    /// `spiky-kinematic` when σ ≥ 0 throughout (the kinematical theory holds),
    /// `spiky-skidding` when the central equation predicts skidding phases.
    pub model: String,
    /// Mean speed of the centre of mass over whole periods.
    pub mean_speed: f64,
    /// The theory's steady mean speed, as `sim.steady_speed`.
    pub steady_speed: Option<f64>,
    /// [t0, t1] of `steady_speed`.
    pub steady_window: Option<[f64; 2]>,
    /// Every point's mean speed over the same periods.
    pub point_speeds: Vec<f64>,
    /// Distance travelled by the centre of mass.
    pub distance: f64,
    /// Mean speed of the kinematical theory (w ≡ 0), the speed without skidding.
    pub kinematic_mean_speed: f64,
    /// Γ* including the slope.
    pub mean_load: f64,
    /// min σ over a period (2.34); < 0 means skidding.
    pub sigma_min: f64,
    /// Γ* at which σ_min = 0 (2.49).
    pub no_skid_load: f64,
    /// Smallest spike strength that holds every mode (2.39)/(2.50).
    pub spike_strength_bound: f64,
    /// Fraction of the run spent skidding.
    pub skid_fraction: f64,
    /// λ̂ of spikes of finite strength (null for ideal spikes).
    pub spike_strength: Option<f64>,
    /// Whether λ̂ covers the strength the gait needs (2.50); null for ideal spikes.
    pub spikes_hold: Option<bool>,
    /// The theory's ⟨P_a⟩ over the same window (from its power balance).
    pub actuator_power: f64,
    /// Under a controller: the cycles its theory instance chose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSummary>,
    /// Under an adaptive input: the reference's λ-tracking loop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<FeedbackSummary>,
}

/// Speeds below this share of a worm's speed scale l0/T count as still
/// when dividing by the theory's speed: a theory that holds the worm still
/// has a speed of 0 or round-off, and dividing by it gave inf or NaN. The
/// error is taken against this floor instead; the inch-worm held inside
/// its band (|μ_1| ≤ Γ) drifts 2.5e-7 l0/T in the simulation, 0.25 of it.
pub const STILL_SPEED: f64 = 1e-6;

/// |sim − theory| relative to |theory|, or to `floor` where |theory| is
/// smaller.
fn relative_error(sim: f64, theory: f64, floor: f64) -> f64 {
    (sim - theory).abs() / theory.abs().max(floor)
}

/// What the report needs to know about a worm besides its track.
pub struct WormContext<'a> {
    /// The worm's name.
    pub name: &'a str,
    /// Γ* including the slope.
    pub mean_load: f64,
    /// The theory's name (`theory.model`).
    pub model: String,
    /// λ̂ of spikes of finite strength.
    pub spike_strength: Option<f64>,
    /// Whether Σλ is compared with the theory's: the worm follows a gait on
    /// spikes in its kinematic regime (the theory's spike forces are smooth
    /// there; stiction forces jump at every rest phase).
    pub compare_spike_forces: bool,
}

impl WormReport {
    /// Summarises a finished track; `scan` is σ over one period at load Γ* = `mean_load`.
    pub fn new(context: WormContext, track: &WormTrack, scan: &PeriodScan) -> Self {
        let WormContext {
            name,
            mean_load,
            model,
            spike_strength,
            compare_spike_forces,
        } = context;
        let (sim_power, theory_power) = &track.power_at_mark;
        let (sim_points, theory_points) = track.point_speeds().unwrap_or_default();
        let (sim_speed, theory_speed) = track.mean_speeds().unwrap_or((f64::NAN, f64::NAN));
        let (sim_skid, theory_skid) = track.skid_fractions();
        let l0 = track.setup().rest_length;
        let (sim_steady, theory_steady) = steady_speeds(track);
        Self {
            name: name.to_string(),
            points: track.setup().spiked.len(),
            sim: SimSummary {
                mean_speed: sim_speed,
                steady_speed: sim_steady.map(|s| s.speed),
                steady_window: sim_steady.map(|s| s.window),
                point_speeds: sim_points,
                distance: track.last().0 - track.first.0,
                max_backslip: track.max_backslip,
                link_tracking_error: track.max_tracking_error / l0,
                resting_set_agreement: track.resting_agreement(),
                spike_force_rms_error: track
                    .spike_force_rms_error()
                    .filter(|_| compare_spike_forces),
                max_spike_force_sum: track.max_spike_force_sum,
                skid_fraction: sim_skid,
                unloaded_fraction: track.unloaded_steps as f64 / track.steps().max(1) as f64,
                max_spike_force: track.max_spike_force,
                overload_fraction: track.overload_steps as f64 / track.steps().max(1) as f64,
                power: sim_power.into(),
                control: None,
                adaptive: None,
            },
            theory: TheorySummary {
                model,
                mean_speed: theory_speed,
                steady_speed: theory_steady.map(|s| s.speed),
                steady_window: theory_steady.map(|s| s.window),
                point_speeds: theory_points,
                distance: track.last().1 - track.first.1,
                kinematic_mean_speed: scan.kinematic_mean_speed,
                mean_load,
                sigma_min: scan.sigma_min,
                no_skid_load: scan.no_skid_load,
                spike_strength_bound: scan.spike_strength_bound,
                skid_fraction: theory_skid,
                spike_strength,
                spikes_hold: spike_strength.map(|s| s >= scan.spike_strength_bound),
                actuator_power: theory_power.means()[0],
                control: None,
                adaptive: None,
            },
            relative_error: relative_error(
                sim_speed,
                theory_speed,
                STILL_SPEED * l0 / track.setup().period,
            ),
        }
    }
}

/// The steady states (sim, theory) of a finished track, from the centre's
/// positions at its period marks.
fn steady_speeds(track: &WormTrack) -> (Option<Steady>, Option<Steady>) {
    let setup = track.setup();
    let floor = STILL_SPEED * setup.rest_length / setup.period;
    let of = |x: fn(&(f64, f64)) -> f64| {
        let moves = moves(track.marks.iter().map(x));
        steady(&moves, 0, setup.settle, setup.period, floor)
    };
    (of(|m| m.0), of(|m| m.1))
}

/// The summary's line on a worm's steady state.
fn steady_line(w: &WormReport) -> String {
    match (
        w.sim.steady_speed,
        w.sim.steady_window,
        w.theory.steady_speed,
    ) {
        (Some(sim), Some([t0, t1]), theory) => format!(
            "{}: steady speed (v∞) {sim:.6}, theory {}, over t ∈ [{t0}, {t1}]\n",
            w.name,
            theory.map_or("not steady".to_string(), |v| format!("{v:.6}")),
        ),
        _ => format!(
            "{}: no steady speed: the last whole periods' means still differ by more than {:.0e}\n",
            w.name,
            super::steady::STEADY_TOLERANCE
        ),
    }
}

impl Report {
    /// The summary table printed after a run.
    pub fn table(&self) -> String {
        let mut out = format!(
            "scene `{}`: {} steps of dt = {} ({} s simulated) in {:.2} s wall, {:.1}× real time\n",
            self.scene,
            self.steps,
            self.dt,
            // steps · dt, shown without its last-bit rounding (5.1, not 5.1000000000000005).
            (self.duration * 1e9).round() / 1e9,
            self.wall_seconds,
            self.real_time_factor
        );
        out += &format!(
            "{:<12} {:>12} {:>12} {:>10} {:>11} {:>10} {:>9} {:>10} {:>10}\n",
            "worm",
            "sim speed",
            "theory",
            "rel err",
            "backslip",
            "tracking",
            "rest set",
            "Σλ rms",
            "regime"
        );
        for w in &self.worms {
            out += &format!(
                "{:<12} {:>12.6} {:>12.6} {:>10.2e} {:>11.2e} {:>10.2e} {:>8.1}% {:>10} {:>10}\n",
                w.name,
                w.sim.mean_speed,
                w.theory.mean_speed,
                w.relative_error,
                w.sim.max_backslip,
                w.sim.link_tracking_error,
                100.0 * w.sim.resting_set_agreement,
                w.sim
                    .spike_force_rms_error
                    .map_or("-".to_string(), |e| format!("{:.2}%", 100.0 * e)),
                w.theory.model.trim_start_matches("spiky-"),
            );
        }
        for w in &self.worms {
            if let (Some(sim), Some(theory)) = (&w.sim.control, &w.theory.control) {
                out += &format!(
                    "{}: gears (a per cycle) sim {} / theory {}{}\n",
                    w.name,
                    sim.gears(),
                    theory.gears(),
                    sim.stopped
                        .as_ref()
                        .map_or(String::new(), |r| format!("; stopped: {r}"))
                );
                let tools = sim.brakes_and_throttle();
                if !tools.is_empty() {
                    out += &format!("{}: the simulation's HILLY 2 {tools}\n", w.name);
                }
            }
        }
        for w in &self.worms {
            if let (Some(sim), Some(theory)) = (&w.sim.adaptive, &w.theory.adaptive) {
                out += &format!(
                    "{}: λ-tracking over t ∈ [{}, {}]: {}\n{}  reference:  {}\n",
                    w.name,
                    sim.window[0],
                    sim.window[1],
                    sim.line(),
                    " ".repeat(w.name.len()),
                    theory.line()
                );
            }
        }
        for (k, w) in self.worms.iter().enumerate() {
            let spiky =
                w.theory.model.starts_with("spiky") || w.theory.model.starts_with("finite-spikes");
            let local = self.local_thresholds.get(k).copied().flatten();
            if spiky && let Some(local) = local {
                out += &format!(
                    "{}: Γ* = {:.4} (constant loads; the terrain adds m g sin β(s)), on the local load Γ(s*): no-skid threshold Γ0 = {:.4}, spike strength needed λ̂ ≥ {:.4} at Γ(s*) = Γ*, max Σλ = {:.4}\n",
                    w.name,
                    w.theory.mean_load,
                    local.no_skid_load,
                    local.spike_strength_bound,
                    w.sim.max_spike_force_sum,
                );
            } else if spiky {
                out += &format!(
                    "{}: Γ* = {:.4}, no-skid threshold Γ0 = {:.4} ({}), spike strength needed λ̂ ≥ {:.4}, max Σλ = {:.4}\n",
                    w.name,
                    w.theory.mean_load,
                    w.theory.no_skid_load,
                    if w.theory.sigma_min >= 0.0 {
                        "σ ≥ 0: no skidding"
                    } else {
                        "σ < 0: skids"
                    },
                    w.theory.spike_strength_bound,
                    w.sim.max_spike_force_sum,
                );
            }
            out += &steady_line(w);
            let p = &w.sim.power;
            // The support works only on a curve's discrete path.
            let support = if p.support == 0.0 {
                String::new()
            } else {
                format!(" + support {:.5}", p.support)
            };
            out += &format!(
                "{}: power ⟨P_a⟩ = {:.5} = drag {:.5} + loads {:.5} + ground {:.5}{support} + ΔE/T {:.5} (imbalance {:.2e}); theory ⟨P_a⟩ = {:.5}\n",
                w.name,
                p.actuator,
                p.drag,
                p.load,
                p.ground,
                p.kinetic,
                p.imbalance,
                w.theory.actuator_power,
            );
            if let Some(strength) = w.theory.spike_strength {
                out += &format!(
                    "{}: spikes of strength λ̂ = {strength:.4} {} (largest spike force {:.4}); they gave way in {:.1}% of the steps{}\n",
                    w.name,
                    if w.theory.spikes_hold == Some(true) {
                        "hold the gait by (2.50)"
                    } else {
                        "are too weak for the gait by (2.50)"
                    },
                    w.sim.max_spike_force,
                    100.0 * w.sim.overload_fraction,
                    if w.sim.overload_fraction > 0.0 {
                        ": OVERLOADED, the worm slips back"
                    } else {
                        ""
                    },
                );
            }
        }
        out
    }
}
