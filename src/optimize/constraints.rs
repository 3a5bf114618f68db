//! Feasibility (`--require`), read from the run like the objective: each
//! constraint is a measured value that must not exceed its limit, so an
//! infeasible point is ranked by how far it is over (its violation).
//!
//! | constraint | simulation (report.json) | theory |
//! |---|---|---|
//! | `holds` | `sim.overload_fraction` ≤ 0: no spike of finite strength gave way | `theory.spike_strength_bound` − λ̂ ≤ 0, spec 01 (2.50) |
//! | `no-skid[<=S]` | the larger of `sim.skid_fraction` (steps with no spike at rest) and `sim.unloaded_fraction` (steps with no spike pushed) ≤ S, default 0 | −`theory.sigma_min` ≤ 0: σ ≥ 0 throughout, (2.49) |
//! | `max-force<=X` | `sim.max_spike_force` ≤ X | `theory.spike_strength_bound` ≤ X: the largest spike force when the resting spikes share Nσ (2.39) |
//! | `no-failure` | the run did not blow up | always met |
//!
//! A run that fails has no report and is infeasible whatever is required:
//! `no-failure` is always in force and may be named for clarity.

use serde_json::Value;

use super::evaluate::Model;
use super::objective::number;
use crate::scene::Scene;

/// One `--require` item.
#[derive(Clone, Debug, PartialEq)]
pub enum Constraint {
    /// The spikes hold.
    Holds,
    /// Skid share at most the limit.
    NoSkid(f64),
    /// Largest spike force at most the limit.
    MaxForce(f64),
    /// The run does not fail.
    NoFailure,
}

impl Constraint {
    /// Parses `holds,no-skid,max-force<=X,no-failure` (also `no-skid<=S`).
    pub fn parse_list(spec: &str) -> Result<Vec<Self>, String> {
        spec.split(',')
            .map(|item| Self::parse(item.trim()).map_err(|e| format!("--require `{item}`: {e}")))
            .collect()
    }

    fn parse(item: &str) -> Result<Self, String> {
        let (name, limit) = match item.split_once("<=") {
            Some((n, l)) => {
                let l = l.trim().parse::<f64>().ok().filter(|v| v.is_finite());
                (
                    n.trim(),
                    Some(l.ok_or("the limit after <= must be a finite number")?),
                )
            }
            None => (item, None),
        };
        match (name, limit) {
            ("holds", None) => Ok(Self::Holds),
            ("no-failure", None) => Ok(Self::NoFailure),
            ("no-skid", None) => Ok(Self::NoSkid(0.0)),
            ("no-skid", Some(s)) if (0.0..=1.0).contains(&s) => Ok(Self::NoSkid(s)),
            ("no-skid", Some(_)) => Err("a skid share is between 0 and 1".into()),
            ("max-force", Some(x)) => Ok(Self::MaxForce(x)),
            ("max-force", None) => Err("give the bound, e.g. max-force<=50".into()),
            _ => Err("expected holds, no-skid, no-skid<=S, max-force<=X or no-failure".into()),
        }
    }

    /// The CSV column of its value.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::NoSkid(_) => "no_skid",
            Self::MaxForce(_) => "max_force",
            Self::NoFailure => "no_failure",
        }
    }

    /// Where the model cannot judge this constraint, why.
    pub fn check_model(&self, model: Model) -> Result<(), String> {
        match (self, model) {
            (Self::NoSkid(s), Model::Theory) if *s > 0.0 => Err(
                "--require no-skid<=S: the theory decides skidding by σ ≥ 0 (2.49), not by a share; use no-skid, or --model sim".into(),
            ),
            _ => Ok(()),
        }
    }

    /// The value measured on worm 0 of the run's `report` and the limit it
    /// must not exceed.
    pub fn measure(
        &self,
        report: &Value,
        model: Model,
        scene: &Scene,
    ) -> Result<(f64, f64), String> {
        let field = |path: &str| number(report, path).map(|v| v.unwrap_or(f64::NAN));
        let bound = || field("worms[0].theory.spike_strength_bound");
        Ok(match (self, model) {
            (Self::NoFailure, _) => (0.0, 0.0),
            (Self::Holds, Model::Sim) => (field("worms[0].sim.overload_fraction")?, 0.0),
            (Self::Holds, Model::Theory) => match scene.terrain.ground.strength() {
                Some(strength) => (bound()? - strength, 0.0),
                None => (0.0, 0.0),
            },
            (Self::NoSkid(s), Model::Sim) => {
                let by_force = field("worms[0].sim.unloaded_fraction")?;
                (field("worms[0].sim.skid_fraction")?.max(by_force), *s)
            }
            (Self::NoSkid(_), Model::Theory) => (-field("worms[0].theory.sigma_min")?, 0.0),
            (Self::MaxForce(x), Model::Sim) => (field("worms[0].sim.max_spike_force")?, *x),
            (Self::MaxForce(x), Model::Theory) => (bound()?, *x),
        })
    }
}
