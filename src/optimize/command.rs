//! `vermis optimize` and `vermis optimize-merge` as library calls, so that
//! the command line and the Python package (`vermis.optimize`,
//! `vermis.optimize_merge`) run the same checks and write the same files.

use std::path::{Path, PathBuf};

use super::search::{Row, Settings, check_budget, restart_budget};
use super::{Manifest, Problem, output, verify};
use crate::sweep::Shard;

/// Why an optimisation did not finish: its input, or `--verify`'s run.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// A scene, an argument or an output file (exit code 1).
    #[error("{0}")]
    BadInput(String),
    /// The verification run of the best point blew up (exit code 2).
    #[error("{0}")]
    Verification(String),
}

/// An optimisation whose arguments have been checked against its scene.
pub struct Optimization {
    manifest: Manifest,
    problem: Problem,
    settings: Settings,
}

/// What an optimisation or a merge wrote: its rows (every evaluation) and
/// the files.
pub struct Written {
    /// The problem (parameters, objective), to read the rows by.
    pub problem: Problem,
    /// Every evaluation, in restart and evaluation order.
    pub rows: Vec<Row>,
    /// The files written (`optimize.csv` first).
    pub files: Vec<String>,
}

impl Optimization {
    /// The optimisation `manifest` names, checked: the scene, every
    /// argument, the budget, and one probe evaluation's feasibility of form.
    pub fn new(manifest: Manifest) -> Result<Self, OptimizeError> {
        let bad = OptimizeError::BadInput;
        let scene =
            crate::scene::Scene::load(&manifest.scene_file).map_err(|e| bad(e.to_string()))?;
        scene.with_duration(manifest.duration).map_err(bad)?;
        let problem = manifest.problem().map_err(bad)?;
        let settings = manifest.settings().map_err(bad)?;
        check_budget(&problem, &settings).map_err(bad)?;
        problem.probe().map_err(bad)?;
        Ok(Self {
            manifest,
            problem,
            settings,
        })
    }

    /// The evaluations this shard's restarts make.
    pub fn evaluations(&self) -> usize {
        (1..=self.settings.restarts)
            .filter(|r| self.settings.shard.owns(*r))
            .map(|r| restart_budget(&self.settings, r))
            .sum()
    }

    /// Runs the restarts (calling `done` with each batch of evaluations),
    /// with `verify` the best point again on the simulation, and writes the
    /// files into `out`, which must exist.
    pub fn run(
        self,
        out: &Path,
        verify_best: bool,
        done: &(dyn Fn(usize) + Sync),
    ) -> Result<Written, OptimizeError> {
        let started = std::time::Instant::now();
        let rows = super::optimize(&self.problem, &self.settings, done);
        let best = output::best(&rows, self.problem.minimize);
        let verified = match (verify_best, best) {
            (true, Some(row)) => {
                Some(verify(&self.problem, row).map_err(OptimizeError::Verification)?)
            }
            _ => None,
        };
        let whole = self.settings.shard == Shard::WHOLE;
        let timing = (started.elapsed().as_secs_f64(), verified);
        let files = output::write_all(out, &self.manifest, &self.problem, &rows, timing, whole)
            .map_err(OptimizeError::BadInput)?;
        Ok(Written {
            problem: self.problem,
            rows,
            files,
        })
    }
}

/// `vermis optimize-merge`: the shards' restarts checked and joined, written
/// into `out` (created) with the plot.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<Written, OptimizeError> {
    let bad = OptimizeError::BadInput;
    crate::sweep::shard::check_output(out, shards).map_err(bad)?;
    let (manifest, rows, wall_seconds) = super::shard::merge(shards).map_err(bad)?;
    std::fs::create_dir_all(out).map_err(|e| bad(format!("{}: {e}", out.display())))?;
    let problem = manifest.problem().map_err(bad)?;
    let files = output::write_all(out, &manifest, &problem, &rows, (wall_seconds, None), true)
        .map_err(bad)?;
    Ok(Written {
        problem,
        rows,
        files,
    })
}
