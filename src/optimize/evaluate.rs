//! One evaluation: the scene with a point's values written in, validated,
//! run on the simulation or predicted by the theory, and judged by the
//! objective and the constraints. A scene that validation refuses, a run
//! that blows up or panics, an objective the run leaves undefined: each is
//! an infeasible point with its reason, never the end of the optimisation.

use std::path::PathBuf;
use std::time::Instant;

use serde_json::Value;

use super::constraints::Constraint;
use super::objective::Objective;
use super::params::{Param, Setting, combinations, write_point};
use super::surrogate::Required;
use crate::scene::{Recording, Scene, ValidScene};
use crate::session::Session;
use crate::sweep::isolated;

/// What evaluates a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The rapier simulation (`vermis run`).
    Sim,
    /// The analytic prediction (`vermis theory`): the fast surrogate.
    Theory,
}

impl Model {
    /// `sim` or `theory`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "sim" => Ok(Self::Sim),
            "theory" => Ok(Self::Theory),
            _ => Err(format!("--model `{s}`: expected sim or theory")),
        }
    }
}

/// The optimisation problem: a scene, what to vary, what to reach.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The scene file's text, into which points are written.
    pub text: String,
    /// The scene file (relative paths in it, messages).
    pub file: PathBuf,
    /// `--param`s.
    pub params: Vec<Param>,
    /// `--objective`.
    pub objective: Objective,
    /// `--minimize`.
    pub minimize: bool,
    /// `--require`.
    pub constraints: Vec<Constraint>,
    /// `--model`.
    pub model: Model,
    /// `--over`: every point is evaluated on each combination of these.
    pub over: Vec<Param>,
    /// `--worst`: the worst case over `--over` instead of the mean.
    pub worst: bool,
    /// `--duration`.
    pub duration: Option<f64>,
}

/// What one point gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// The objective (None where undefined).
    pub objective: Option<f64>,
    /// The same objective from the theory inside a simulation's report.
    pub theory_objective: Option<f64>,
    /// Each constraint's measured value.
    pub constraints: Vec<Option<f64>>,
    /// All constraints met and an objective.
    pub feasible: bool,
    /// How far over its limits an infeasible point is (∞ without a run).
    pub violation: f64,
    /// Why the point is infeasible (empty if it is feasible).
    pub reason: String,
}

impl Evaluation {
    /// An infeasible point without a run.
    pub fn failed(reason: String, constraints: usize) -> Self {
        Self {
            objective: None,
            theory_objective: None,
            constraints: vec![None; constraints],
            feasible: false,
            violation: f64::INFINITY,
            reason,
        }
    }
}

impl Problem {
    /// The scene of `point` (and of `--over` case `case`), validated, with
    /// `--duration` and summary-only recording (the report is all an
    /// evaluation reads; the trajectory would only cost memory).
    pub fn scene(&self, point: &[Setting], case: &[Setting]) -> Result<ValidScene, String> {
        let text = write_point(&self.text, &self.params, point)?;
        let text = write_point(&text, &self.over, case)?;
        let mut scene = Scene::parse(&text, &self.file)
            .map_err(|e| e.to_string())?
            .with_duration(self.duration)?
            .into_scene();
        scene.output.record = Recording::Summary;
        scene.validated().map_err(|e| e.to_string())
    }

    /// Checks on the scene as given (its first two periods, on the
    /// simulation) that the objective and the constraints name numbers of
    /// the model's report: a misspelt path is an error of the command, not
    /// an infeasible point. A scene that cannot run is left to the points.
    pub fn probe(&self) -> Result<(), String> {
        let scene = Scene::parse(&self.text, &self.file)
            .map_err(|e| e.to_string())?
            .with_duration(self.duration)?;
        let scene = match self.model {
            Model::Sim => shortened(scene),
            Model::Theory => scene,
        };
        let Ok(Ok(report)) = isolated(|| run_model(&scene, self.model, Required::default())) else {
            return Ok(());
        };
        (self.objective.value(&report, self.part()))
            .map_err(|e| format!("--objective {}: {e}", self.objective.name()))?;
        for c in &self.constraints {
            c.measure(&report, self.model, &scene)
                .map_err(|e| format!("--require {}: {e}", c.name()))?;
        }
        Ok(())
    }

    /// The required constraints the theory's scan decides alone.
    fn required(&self) -> Required {
        let has = |c: &Constraint| self.constraints.contains(c);
        Required {
            no_skid: has(&Constraint::NoSkid(0.0)),
            holds: has(&Constraint::Holds),
        }
    }

    /// The report's part the model fills: `sim` or `theory`.
    fn part(&self) -> &'static str {
        match self.model {
            Model::Sim => "sim",
            Model::Theory => "theory",
        }
    }

    /// Evaluates `point` on every `--over` case and combines them.
    pub fn evaluate(&self, point: &[Setting]) -> Evaluation {
        let cases = combinations(&self.over).unwrap_or_default();
        let mut all: Vec<Evaluation> = cases.iter().map(|c| self.evaluate_case(point, c)).collect();
        if all.len() == 1 {
            return all.remove(0);
        }
        self.combine(&cases, all)
    }

    /// The robust value over `--over`: mean (or worst) objective, the
    /// largest value of each constraint, feasible only if every case is.
    fn combine(&self, cases: &[Vec<Setting>], all: Vec<Evaluation>) -> Evaluation {
        let objectives: Option<Vec<f64>> = all.iter().map(|e| e.objective).collect();
        let objective = objectives.map(|v| {
            let n = v.len() as f64;
            match (self.worst, self.minimize) {
                (false, _) => v.iter().sum::<f64>() / n,
                (true, false) => v.iter().copied().fold(f64::INFINITY, f64::min),
                (true, true) => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            }
        });
        let theory_objective = all.iter().map(|e| e.theory_objective).sum::<Option<f64>>();
        let constraints = (0..self.constraints.len())
            .map(|k| largest(all.iter().map(|e| e.constraints[k])))
            .collect();
        let reason = all
            .iter()
            .zip(cases)
            .find(|(e, _)| !e.reason.is_empty())
            .map(|(e, case)| format!("over {}: {}", describe(&self.over, case), e.reason))
            .unwrap_or_default();
        Evaluation {
            feasible: all.iter().all(|e| e.feasible) && objective.is_some(),
            objective,
            theory_objective: theory_objective.map(|s| s / all.len() as f64),
            constraints,
            violation: all.iter().map(|e| e.violation).sum(),
            reason,
        }
    }

    fn evaluate_case(&self, point: &[Setting], case: &[Setting]) -> Evaluation {
        let failed = |reason: String| Evaluation::failed(reason, self.constraints.len());
        let scene = match self.scene(point, case) {
            Ok(scene) => scene,
            Err(e) => return failed(format!("invalid scene: {e}")),
        };
        let report = match isolated(|| run_model(&scene, self.model, self.required())) {
            Ok(Ok(report)) => report,
            Ok(Err(e)) => return failed(e),
            Err(panic) => return failed(panic),
        };
        self.judge(&report, &scene)
    }

    /// Why the measured constraints are not met, and by how much in all
    /// (∞ where a value could not be measured).
    fn violations(&self, measured: &[Result<(f64, f64), String>]) -> (Vec<String>, f64) {
        let mut reasons = Vec::new();
        let mut violation = 0.0;
        for (c, m) in self.constraints.iter().zip(measured) {
            match m {
                Ok((value, _)) if value.is_nan() => {
                    reasons.push(format!("{} not measured", c.name()));
                    violation = f64::INFINITY;
                }
                Ok((value, limit)) if value > limit => {
                    reasons.push(format!("{} = {value} > {limit}", c.name()));
                    violation += value - limit;
                }
                Ok(_) => {}
                Err(e) => {
                    reasons.push(e.clone());
                    violation = f64::INFINITY;
                }
            }
        }
        (reasons, violation)
    }

    /// Objective and constraints from a run's report.
    pub fn judge(&self, report: &Value, scene: &Scene) -> Evaluation {
        let objective = self.objective.value(report, self.part());
        let theory_objective = match self.model {
            Model::Sim => self.objective.value(report, "theory").ok().flatten(),
            Model::Theory => None,
        };
        let measured: Vec<Result<(f64, f64), String>> = (self.constraints.iter())
            .map(|c| c.measure(report, self.model, scene))
            .collect();
        let (mut reasons, mut violation) = self.violations(&measured);
        let objective = match objective {
            Ok(Some(v)) if v.is_finite() => Some(v),
            Ok(_) if violation > 0.0 => None,
            Ok(_) => {
                reasons.push(format!(
                    "{} is undefined for this run",
                    self.objective.name()
                ));
                None
            }
            Err(e) => {
                reasons.push(e);
                None
            }
        };
        if objective.is_none() && violation == 0.0 {
            violation = f64::INFINITY;
        }
        Evaluation {
            feasible: reasons.is_empty(),
            objective,
            theory_objective,
            constraints: measured
                .iter()
                .map(|m| m.as_ref().ok().map(|v| v.0))
                .collect(),
            violation,
            reason: reasons.join("; "),
        }
    }
}

/// The report of one run as JSON: report.json for the simulation, the
/// `vermis theory --json` report for the theory (its motion left out where
/// the scan shows a `required` constraint broken).
pub fn run_model(scene: &ValidScene, model: Model, required: Required) -> Result<Value, String> {
    let json = |v: Result<Value, serde_json::Error>| v.map_err(|e| format!("the report: {e}"));
    match model {
        Model::Theory => json(super::surrogate::theory_report(scene, required)),
        Model::Sim => {
            let started = Instant::now();
            let mut session = Session::new(scene.clone());
            session
                .run_to_end()
                .map_err(|e| format!("the simulation failed: {e}"))?;
            json(serde_json::to_value(
                session.report(started.elapsed().as_secs_f64()),
            ))
        }
    }
}

/// The largest of values that all exist.
fn largest(mut values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values.try_fold(f64::NEG_INFINITY, |acc, v| v.map(|v| acc.max(v)))
}

/// The scene cut to two periods of its first worm's gait, if that is shorter.
fn shortened(scene: ValidScene) -> ValidScene {
    use crate::theory::LinkProgram;
    let two_periods = scene.worms.first().map(|w| 2.0 * w.gait().period());
    match two_periods.filter(|d| *d < scene.duration) {
        Some(d) => scene.clone().with_duration(Some(d)).unwrap_or(scene),
        None => scene,
    }
}

/// `path = value, …` of a case, for a reason.
fn describe(params: &[Param], values: &[Setting]) -> String {
    let parts: Vec<String> = params
        .iter()
        .zip(values)
        .map(|(p, v)| format!("{} = {v}", p.path))
        .collect();
    parts.join(", ")
}
