//! The theory as a fast surrogate: the `vermis theory --json` report, with
//! the motion's mean speed read off the scan of σ over one period where
//! the theory itself says the motion is kinematic.
//!
//! By spec 01 Theorem 2 a worm on spikes with σ ≥ 0 throughout never skids
//! (w ≡ 0), so its mean speed over whole periods is ⟨W_0⟩ over one period
//! (2.53), which the scan already gives; and by (2.39)/(2.50) spikes of
//! finite strength that hold N σ ≤ a λ̂ never give way, so they move the
//! worm as ideal ones. Where both hold, integrating the central equation
//! (or the exact breakable-spike integrator) over the whole duration only
//! recomputes that number, at 10 to 100 times the cost of the scan. For a
//! constructed gait with every point spiked the scan itself is replaced by
//! its closed forms (2.49), (2.50), (2.53), exact where the scan resolves
//! the extremes to ~1e-6 (20 000 samples, 93 % of a scanned evaluation's
//! time). Anything
//! else (skidding, spikes too weak, friction ground, hills, controllers,
//! dynamic drives, schedules) takes the full prediction, but for a point
//! that the scan already shows to break a required constraint: its motion
//! would only be thrown away, so its mean speed is left out (null).

use serde_json::Value;

use crate::gait::Gait;
use crate::report::prediction::{TheoryReport, TheoryWorm, predict, theory_mean_speed_scanned};
use crate::report::summary::TheorySummary;
use crate::scene::{Drive, GaitSpec, Load, Scene, Spikes, WormSpec};
use crate::theory::kinematics::WormModel;
use crate::theory::thresholds::{PeriodScan, scan_period};

/// Which required constraints a scan alone decides (`--require`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Required {
    /// `no-skid`: σ ≥ 0 throughout (2.49).
    pub no_skid: bool,
    /// `holds`: N σ ≤ a λ̂ throughout (2.50).
    pub holds: bool,
}

/// The theory report of `scene`, by the scan where it suffices.
pub fn theory_report(scene: &Scene, required: Required) -> Result<Value, serde_json::Error> {
    let Some(scans) = plain_scans(scene) else {
        return serde_json::to_value(TheoryReport::new(scene, &predict(scene)));
    };
    let strength = scene.terrain.ground.strength().unwrap_or(f64::INFINITY);
    let skids = |s: &PeriodScan| s.sigma_min < 0.0;
    let breaks = |s: &PeriodScan| s.spike_strength_bound > strength;
    let refused = |s: &PeriodScan| (required.no_skid && skids(s)) || (required.holds && breaks(s));
    if scans.iter().any(|(s, _)| refused(s)) {
        return serde_json::to_value(from_scans(scene, &scans, |_, _| f64::NAN));
    }
    if scans.iter().all(|(s, _)| !skids(s) && !breaks(s)) {
        return serde_json::to_value(from_scans(scene, &scans, |_, s| s.kinematic_mean_speed));
    }
    if scene.terrain.all_spikes() {
        // Ideal spikes: a skidding worm's central equation, with the
        // thresholds above instead of a second scan.
        let speed = |w: usize, s: &PeriodScan| match skids(s) {
            true => theory_mean_speed_scanned(scene, w, s),
            false => s.kinematic_mean_speed,
        };
        return serde_json::to_value(from_scans(scene, &scans, speed));
    }
    serde_json::to_value(TheoryReport::new(scene, &predict(scene)))
}

/// Each worm's scan and Γ*, if every worm is a plain kinematic gait on
/// straight spiked ground (what σ and its scan describe completely).
fn plain_scans(scene: &Scene) -> Option<Vec<(PeriodScan, f64)>> {
    let terrain = &scene.terrain;
    if !terrain.spiky() || terrain.shape.straight_inclination().is_none() {
        return None;
    }
    let plain = |w: &WormSpec| {
        w.drive == Drive::Kinematic
            && w.control.is_none()
            && w.spike_failures.is_empty()
            && !matches!(w.load, Load::Schedule(_))
            && matches!(
                w.gait,
                Some(GaitSpec::Constructed { .. } | GaitSpec::Links(_) | GaitSpec::Inchworm { .. })
            )
    };
    (scene.worms.iter())
        .map(|w| {
            let model = w.model(&scene.physics, terrain);
            plain(w).then(|| (thresholds(w, &model), model.mean_load()))
        })
        .collect()
}

/// σ's bounds over a period: closed forms for a constructed gait on K = N
/// with its default first mode, the scan otherwise.
fn thresholds(w: &WormSpec, model: &WormModel) -> PeriodScan {
    let gait = w.gait();
    let closed = match (&gait, &w.gait, &w.spikes) {
        (
            Gait::Constructed(g),
            Some(GaitSpec::Constructed {
                first_mode: None, ..
            }),
            Spikes::All,
        ) => Some(*g.data()),
        _ => None,
    };
    let Some(d) = closed else {
        return scan_period(&gait, model);
    };
    let load = model.mean_load();
    let bound = d.spike_strength_bound(model.mass, model.drag, load);
    let no_skid_load = d.no_skid_load(model.mass, model.drag);
    PeriodScan {
        sigma_min: load - no_skid_load,
        sigma_max: bound * d.resting as f64 / d.points as f64,
        no_skid_load,
        spike_strength_bound: bound,
        kinematic_mean_speed: d.mean_speed(),
    }
}

/// The report `predict` would give, with the mean speeds `speed` gives
/// each worm (NaN, written as null, where it is not computed).
fn from_scans(
    scene: &Scene,
    scans: &[(PeriodScan, f64)],
    speed: impl Fn(usize, &PeriodScan) -> f64,
) -> TheoryReport {
    let worms = (scene.worms.iter().zip(scans).enumerate())
        .map(|(w, (spec, (scan, mean_load)))| TheoryWorm {
            name: spec.name.clone(),
            points: spec.points,
            theory: TheorySummary {
                model: scene.theory_model(w, scan.sigma_min),
                mean_speed: speed(w, scan),
                // Not computed by the scan: null.
                steady_speed: None,
                steady_window: None,
                point_speeds: vec![speed(w, scan); spec.points],
                // Not computed by the scan: written as null.
                distance: f64::NAN,
                kinematic_mean_speed: scan.kinematic_mean_speed,
                mean_load: *mean_load,
                sigma_min: scan.sigma_min,
                no_skid_load: scan.no_skid_load,
                spike_strength_bound: scan.spike_strength_bound,
                skid_fraction: f64::NAN,
                spike_strength: scene.terrain.ground.strength(),
                spikes_hold: (scene.terrain.ground.strength())
                    .map(|s| s >= scan.spike_strength_bound),
                actuator_power: f64::NAN,
                control: None,
                adaptive: None,
            },
        })
        .collect();
    TheoryReport {
        scene: scene.name.clone(),
        duration: scene.duration,
        worms,
    }
}
