//! `vermis optimize`: the best values of scene fields for an objective under
//! constraints, by CMA-ES over the sweep's field paths.
//!
//! A run is described by a [`Manifest`] (the command line and the scene's
//! text) and becomes a [`Problem`] (what to vary, what to reach) and
//! [`Settings`] (budget, seed, restarts, shard):
//!
//! - [`params`]: `--param PATH=LO..HI` (integers enumerated) and `PATH=V1,V2,…`;
//! - [`evaluate`]: one point on the simulation or the theory (`--model`),
//!   robust over `--over` cases; every failure an infeasible point;
//!   [`surrogate`]: the theory's fast path;
//! - [`objective`], [`constraints`]: read from the run's report;
//! - [`cmaes`], [`bounds`], [`rng`]: the strategy, its box transform and
//!   its deterministic random numbers;
//! - [`search`]: IPOP restarts, generations evaluated in parallel;
//! - [`output`], [`plot`], [`shard`]: the files, and the merge of restarts
//!   run as a cluster's job array.

pub mod bounds;
pub mod cmaes;
pub mod command;
pub mod constraints;
pub mod evaluate;
pub mod objective;
pub mod output;
pub mod params;
pub mod plot;
pub mod rng;
pub mod search;
pub mod shard;
pub mod surrogate;

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

pub use evaluate::{Evaluation, Model, Problem};
pub use search::{Row, Settings, optimize};

use crate::sweep::Shard;
use constraints::Constraint;
use objective::Objective;
use params::{Domain, Param};

/// Restarts one optimisation may have: restart K's population is λ·2^(K−1).
pub const MAX_RESTARTS: usize = 16;

/// Evaluations one optimisation may take (each holds a row in memory).
pub const MAX_BUDGET: usize = 1_000_000;

/// Everything that names an optimisation: written into `optimize.json`, so
/// that shards can be checked to belong together and merged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The scene file as given.
    pub scene_file: PathBuf,
    /// Its text: what every point is written into.
    pub scene_text: String,
    /// `--param`s as given.
    pub params: Vec<String>,
    /// `--objective`.
    pub objective: String,
    /// `--minimize`.
    pub minimize: bool,
    /// `--require` items.
    pub require: Vec<String>,
    /// `--model`.
    pub model: Model,
    /// `--over`s as given.
    pub over: Vec<String>,
    /// `--worst`.
    pub worst: bool,
    /// `--duration`.
    pub duration: Option<f64>,
    /// `--budget`.
    pub budget: usize,
    /// `--seed`.
    pub seed: u64,
    /// `--population`.
    pub population: Option<usize>,
    /// `--restarts`.
    pub restarts: usize,
    /// `--shard` (1/1 for a whole or merged optimisation).
    pub shard: Shard,
}

impl Manifest {
    /// The problem, every argument checked against the scene.
    pub fn problem(&self) -> Result<Problem, String> {
        let text = &self.scene_text;
        let params = (self.params.iter())
            .map(|s| Param::parse(s, text))
            .collect::<Result<Vec<_>, _>>()?;
        let over = self
            .over
            .iter()
            .map(|s| over_param(s, text))
            .collect::<Result<Vec<_>, _>>()?;
        let objective = Objective::parse(&self.objective)?;
        objective.check_model(self.model)?;
        let constraints: Vec<Constraint> = (self.require.iter())
            .map(|s| Constraint::parse_list(s))
            .collect::<Result<Vec<_>, _>>()?
            .concat();
        for c in &constraints {
            c.check_model(self.model)?;
        }
        if params.is_empty() {
            return Err("give at least one --param".into());
        }
        let mut paths: Vec<&str> = params
            .iter()
            .chain(&over)
            .map(|p| p.path.as_str())
            .collect();
        paths.sort_unstable();
        if let Some(twice) = paths.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!(
                "`{}` is given twice (--param and --over name different fields)",
                twice[0]
            ));
        }
        params::combinations(&params)?;
        params::combinations(&over).map_err(|e| format!("--over: {e}"))?;
        Ok(Problem {
            text: text.clone(),
            file: self.scene_file.clone(),
            params,
            objective,
            minimize: self.minimize,
            constraints,
            model: self.model,
            over,
            worst: self.worst,
            duration: self.duration,
        })
    }

    /// Budget, seed, population, restarts and shard, checked.
    pub fn settings(&self) -> Result<Settings, String> {
        if self.budget == 0 || self.budget > MAX_BUDGET {
            return Err(format!(
                "--budget {}: give 1 to {MAX_BUDGET} evaluations",
                self.budget
            ));
        }
        if self.restarts == 0 || self.restarts > MAX_RESTARTS {
            return Err(format!(
                "--restarts {}: give 1 to {MAX_RESTARTS}",
                self.restarts
            ));
        }
        if self.population.is_some_and(|p| !(2..=10_000).contains(&p)) {
            return Err("--population: give 2 to 10000".into());
        }
        if self.shard.count > self.restarts {
            return Err(format!(
                "--shard {}/{}: shards split the {} restarts (--restarts), so N may be at most {}",
                self.shard.index, self.shard.count, self.restarts, self.restarts
            ));
        }
        Ok(Settings {
            budget: self.budget,
            seed: self.seed,
            population: self.population,
            restarts: self.restarts,
            shard: self.shard,
        })
    }

    /// Whether `other` is a shard of the same optimisation (only the index may differ).
    pub fn same_run(&self, other: &Manifest) -> bool {
        let index = |m: &Manifest| Manifest {
            shard: Shard {
                index: 1,
                ..m.shard
            },
            ..m.clone()
        };
        index(self) == index(other)
    }
}

/// An `--over PATH=V1,V2,…`: a list of values, each writable at PATH.
fn over_param(spec: &str, text: &str) -> Result<Param, String> {
    let p = Param::parse(spec, text).map_err(|e| e.replacen("--param", "--over", 1))?;
    match p.domain {
        Domain::Enumerated(_) => Ok(p),
        Domain::Continuous { .. } => Err(format!(
            "--over `{spec}`: give a list of values, PATH=V1,V2,…"
        )),
    }
}

/// `--verify`: the best point re-run on the simulation, and its gap to the
/// optimiser's objective. Err if that simulation fails (exit 2).
pub fn verify(problem: &Problem, best: &Row) -> Result<serde_json::Value, String> {
    let sim = Problem {
        model: Model::Sim,
        ..problem.clone()
    };
    let e = sim.evaluate(&best.point);
    if e.objective.is_none() && e.reason.contains("simulation failed") {
        return Err(format!("--verify: {}", e.reason));
    }
    let found = best.evaluation.objective;
    let gap = e.objective.zip(found).map(|(s, f)| s - f);
    Ok(serde_json::json!({
        "sim_objective": e.objective,
        "gap": gap,
        "relative_gap": gap.zip(found).map(|(g, f)| g / f.abs()),
        "sim_feasible": e.feasible,
        "sim_reason": e.reason,
    }))
}
