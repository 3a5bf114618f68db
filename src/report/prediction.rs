//! The analytic prediction for a scene alone (`vermis theory`): thresholds,
//! closed forms and the central equation's motion, without a simulation.

use std::fmt;
use std::sync::Arc;

use crate::gait::Gait;
use crate::scene::Scene;
use crate::theory::thresholds::{Bump, MaximalSpeed, PeriodScan, maximal_speed, scan_period};
use crate::theory::{CentralEquation, LinkProgram};

/// The theory of one worm of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct WormPrediction {
    pub name: String,
    pub points: usize,
    /// Γ* including the slope.
    pub mean_load: f64,
    /// σ over one period: thresholds for any gait.
    pub scan: PeriodScan,
    /// Central-equation mean speed over whole periods after the first.
    pub mean_speed: f64,
    /// The averaging window [from, to].
    pub window: (f64, f64),
    /// Closed forms of spec 01 §4.4 for constructed gaits.
    pub closed_form: Option<ClosedForm>,
}

/// (2.49), (2.50), (2.53) and, for D² gaits without drag, (2.54)–(2.56).
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedForm {
    pub no_skid_load: f64,
    pub spike_strength_bound: f64,
    pub mean_speed: f64,
    pub maximal: Option<MaximalSpeed>,
}

/// The prediction for every worm of a validated scene over its duration.
pub fn predict(scene: &Scene) -> Vec<WormPrediction> {
    scene
        .worms
        .iter()
        .map(|spec| {
            let model = spec.model(&scene.physics, scene.terrain.shape);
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
                Gait::Harmonic(_) => None,
            };
            let period = gait.period();
            let settle = spec.gait_settle_time();
            let periods = ((scene.duration - settle) / period).floor().max(1.0);
            let program: Arc<dyn LinkProgram> = gait;
            let mut theory = CentralEquation::new(model, program, spec.start);
            theory.advance(settle);
            let start = theory.centre_of_mass();
            for _ in 0..periods as usize {
                theory.advance(period);
            }
            let span = periods * period;
            WormPrediction {
                name: spec.name.clone(),
                points: spec.points,
                mean_load,
                scan,
                mean_speed: (theory.centre_of_mass() - start) / span,
                window: (settle, settle + span),
                closed_form,
            }
        })
        .collect()
}

impl fmt::Display for WormPrediction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.scan;
        let regime = if s.sigma_min >= 0.0 {
            "kinematic: σ ≥ 0 throughout, the kinematical theory (2.32) holds"
        } else {
            "skidding: σ < 0 in parts of the period, the central equation (2.33) governs"
        };
        writeln!(f, "worm `{}` (N = {}): {regime}", self.name, self.points)?;
        writeln!(
            f,
            "  Γ* (loads + slope)            {:>12.6}",
            self.mean_load
        )?;
        writeln!(
            f,
            "  σ over a period               [{:.6}, {:.6}]",
            s.sigma_min, s.sigma_max
        )?;
        writeln!(
            f,
            "  no-skid threshold Γ0 (2.49)   {:>12.6}",
            s.no_skid_load
        )?;
        writeln!(
            f,
            "  spike strength needed (2.50)  {:>12.6}",
            s.spike_strength_bound
        )?;
        writeln!(
            f,
            "  kinematic mean speed (2.53)   {:>12.6}",
            s.kinematic_mean_speed
        )?;
        writeln!(
            f,
            "  mean speed, central equation  {:>12.6}   (t = {} to {})",
            self.mean_speed, self.window.0, self.window.1
        )?;
        if let Some(c) = &self.closed_form {
            writeln!(
                f,
                "  closed forms: Γ0 = {:.6}, λ̂ ≥ {:.6}, v̄ = {:.6}",
                c.no_skid_load, c.spike_strength_bound, c.mean_speed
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
