//! The optimisation: IPOP restarts of CMA-ES (Auger and Hansen, "A restart
//! CMA evolution strategy with increasing population size", CEC 2005),
//! each over the continuous parameters once per combination of the
//! enumerated ones, every generation sampled whole, evaluated in parallel
//! (rayon) and ranked by index order, so a seed gives the same evaluations
//! at any thread count.
//!
//! Restart r (1-based) has population λ·2^(r−1), its own seed stream and
//! an equal share of the budget, and starts at the centre of the box (r = 1)
//! or at a uniform random point of it: restarts do not depend on one
//! another, so `--shard I/N` can run them on different machines and the
//! merge equals the whole. (IPOP proper restarts when a run stalls and
//! hands on the budget left; independent shares trade that for the
//! cluster.)

use nalgebra::DVector;
use rayon::prelude::*;

use super::bounds::to_box;
use super::cmaes::{Cmaes, default_population};
use super::evaluate::{Evaluation, Problem};
use super::params::{Setting, combinations, point};
use super::rng::{Rng, stream_seed};
use crate::sweep::Shard;

/// Initial step size in units of the box (Hansen: a quarter to a third of the domain).
const SIGMA0: f64 = 0.3;

/// A run stops when its largest coordinate spread is below this, in units
/// of the box: far below any resolution a scene field needs, and above
/// the rounding of the search coordinates.
const TOL_X: f64 = 1e-10;

/// `--budget`, `--seed`, `--population`, `--restarts`, `--shard`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Evaluations of all restarts together.
    pub budget: usize,
    /// The seed.
    pub seed: u64,
    /// λ of the first restart (default 4 + ⌊3 ln d⌋).
    pub population: Option<usize>,
    /// Restarts K.
    pub restarts: usize,
    /// Which restarts this process runs.
    pub shard: Shard,
}

/// One evaluated point.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Its restart, from 1.
    pub restart: usize,
    /// Its number within the restart, from 1.
    pub eval: usize,
    /// Its generation within its run, from 1.
    pub generation: usize,
    /// The values, in `--param` order.
    pub point: Vec<Setting>,
    /// What it gave.
    pub evaluation: Evaluation,
}

/// Evaluations of each restart: an equal share of the budget, the
/// remainder to the first ones.
pub fn restart_budget(settings: &Settings, restart: usize) -> usize {
    let k = settings.restarts.max(1);
    settings.budget / k + usize::from(restart <= settings.budget % k)
}

/// Refuses a budget that leaves a restart less than one evaluation per
/// combination of the enumerated parameters.
pub fn check_budget(problem: &Problem, settings: &Settings) -> Result<(), String> {
    let combos = combinations(&problem.params)?.len();
    let least = restart_budget(settings, settings.restarts.max(1));
    if settings.budget == 0 || least < combos {
        return Err(format!(
            "--budget {}: each of the {} restarts needs at least one evaluation for each of the {combos} combinations of integer and enumerated values",
            settings.budget, settings.restarts
        ));
    }
    Ok(())
}

/// Runs the restarts this shard owns; `done(n)` after each generation of n
/// evaluations. Rows come in restart order, then evaluation order.
pub fn optimize(problem: &Problem, settings: &Settings, done: &(dyn Fn(usize) + Sync)) -> Vec<Row> {
    (1..=settings.restarts)
        .filter(|r| settings.shard.owns(*r))
        .flat_map(|r| restart(problem, settings, r, done))
        .collect()
}

/// Restart `r`: one CMA-ES run per combination, the budget shared.
fn restart(
    problem: &Problem,
    settings: &Settings,
    r: usize,
    done: &(dyn Fn(usize) + Sync),
) -> Vec<Row> {
    let combos = combinations(&problem.params).unwrap_or_else(|_| vec![vec![]]);
    let budget = restart_budget(settings, r);
    let mut rows = Vec::new();
    for (c, combo) in combos.iter().enumerate() {
        let share = budget / combos.len() + usize::from(c < budget % combos.len());
        let seed = stream_seed(stream_seed(settings.seed, r as u64), c as u64);
        let run = Run {
            problem,
            combo,
            restart: r,
            first_eval: rows.len(),
        };
        rows.extend(run.search(settings, seed, share, done));
    }
    rows
}

/// One CMA-ES run over the continuous parameters at one combination.
struct Run<'a> {
    problem: &'a Problem,
    combo: &'a [Setting],
    restart: usize,
    first_eval: usize,
}

impl Run<'_> {
    fn search(
        &self,
        settings: &Settings,
        seed: u64,
        budget: usize,
        done: &(dyn Fn(usize) + Sync),
    ) -> Vec<Row> {
        let bounds: Vec<(f64, f64)> = self
            .problem
            .params
            .iter()
            .filter_map(|p| p.bounds())
            .collect();
        let mut rng = Rng::new(seed);
        let start = DVector::from_fn(bounds.len(), |_, _| {
            if self.restart == 1 {
                0.5
            } else {
                rng.uniform()
            }
        });
        let lambda = settings
            .population
            .unwrap_or_else(|| default_population(bounds.len()));
        // IPOP's doubling, but never a generation larger than the budget.
        let population = (lambda << (self.restart - 1)).min(budget.max(2));
        let mut cma = Cmaes::new(start, SIGMA0, population);
        let mut rows: Vec<Row> = Vec::new();
        let mut generation = 0;
        while rows.len() < budget {
            generation += 1;
            let mut samples = cma.ask(&mut rng);
            if bounds.is_empty() {
                samples.truncate(1);
            }
            samples.truncate(budget - rows.len());
            let points: Vec<Vec<Setting>> =
                samples.iter().map(|y| self.point(y, &bounds)).collect();
            let evaluations: Vec<Evaluation> = points
                .par_iter()
                .map(|p| self.problem.evaluate(p))
                .collect();
            done(evaluations.len());
            let full = evaluations.len() == cma.population();
            let order = rank(&evaluations, self.problem.minimize);
            for (point, evaluation) in points.into_iter().zip(evaluations) {
                rows.push(Row {
                    restart: self.restart,
                    eval: self.first_eval + rows.len() + 1,
                    generation,
                    point,
                    evaluation,
                });
            }
            if bounds.is_empty() || !full {
                break;
            }
            cma.tell(&samples, &order);
            if cma.spread() < TOL_X {
                break;
            }
        }
        rows
    }

    /// The point of search coordinates `y`: each mapped into its box.
    fn point(&self, y: &DVector<f64>, bounds: &[(f64, f64)]) -> Vec<Setting> {
        let x: Vec<f64> = y
            .iter()
            .zip(bounds)
            .map(|(y, (lo, hi))| to_box(*y, *lo, *hi))
            .collect();
        point(&self.problem.params, &x, self.combo)
    }
}

/// Indices best first: feasible points by objective, then infeasible ones
/// by violation (so the search is drawn to the feasible region and along
/// its edge, where constrained optima lie), ties by index.
pub fn rank(evaluations: &[Evaluation], minimize: bool) -> Vec<usize> {
    let key = |e: &Evaluation| match (e.feasible, e.objective) {
        (true, Some(v)) => (0, if minimize { v } else { -v }),
        _ => (1, e.violation),
    };
    let mut order: Vec<usize> = (0..evaluations.len()).collect();
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(&evaluations[a]), key(&evaluations[b]));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(&b))
    });
    order
}
