//! What an optimisation writes (the CLI's contract): `optimize.csv` with every
//! evaluation, `optimize.json` with the best point, `best.ron` (the scene
//! with the best values written in) and `convergence.png` ([`super::plot`]).
//! The CSV reads back exactly ([`parse_csv`]): numbers are printed as the
//! shortest text that parses to the same f64, so a merge of shards rewrites
//! the rows byte for byte.

use std::path::Path;

use serde_json::{Map, Value, json};

use super::constraints::Constraint;
use super::evaluate::{Evaluation, Problem};
use super::params::{Param, Setting, write_point};
use super::search::Row;
use crate::scene::overrides::{set_number, set_string};
use crate::sweep::seal::Seal;
use crate::sweep::shard::{quote_csv, split_csv};

/// The columns before the parameters.
const LEAD: [&str; 3] = ["restart", "eval", "generation"];

/// `optimize.csv`'s header: restart, eval, generation, the parameters by
/// path, objective, theory_objective, each constraint's value, feasible, reason.
pub fn csv_header(params: &[Param], constraints: &[Constraint]) -> String {
    let columns: Vec<&str> = (LEAD.iter().copied())
        .chain(params.iter().map(|p| p.path.as_str()))
        .chain(["objective", "theory_objective"])
        .chain(constraints.iter().map(|c| c.name()))
        .chain(["feasible", "reason"])
        .collect();
    columns.join(",")
}

/// `optimize.csv`: the header and one line per row.
pub fn csv(problem: &Problem, rows: &[Row]) -> String {
    let mut out = csv_header(&problem.params, &problem.constraints) + "\n";
    for row in rows {
        out += &csv_line(row);
        out.push('\n');
    }
    out
}

fn csv_line(row: &Row) -> String {
    let number = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    let e = &row.evaluation;
    let fields: Vec<String> = [row.restart, row.eval, row.generation]
        .iter()
        .map(|n| n.to_string())
        .chain(row.point.iter().map(|s| s.to_string()))
        .chain([number(e.objective), number(e.theory_objective)])
        .chain(e.constraints.iter().map(|v| number(*v)))
        .chain([e.feasible.to_string()])
        .chain([if e.reason.is_empty() {
            String::new()
        } else {
            quote_csv(&e.reason)
        }])
        .collect();
    fields.join(",")
}

/// The rows of an `optimize.csv` written for `params` and `constraints`;
/// errors name the 1-based line.
pub fn parse_csv(
    text: &str,
    params: &[Param],
    constraints: &[Constraint],
) -> Result<Vec<Row>, String> {
    let mut lines = text.lines().enumerate();
    let header = csv_header(params, constraints);
    if lines.next().map(|(_, l)| l) != Some(header.as_str()) {
        return Err(format!("line 1: expected the header `{header}`"));
    }
    lines
        .map(|(k, line)| {
            parse_row(&split_csv(line), params.len(), constraints.len())
                .map_err(|e| format!("line {}: {e}", k + 1))
        })
        .collect()
}

fn parse_row(fields: &[String], params: usize, constraints: usize) -> Result<Row, String> {
    let width = LEAD.len() + params + 2 + constraints + 2;
    if fields.len() != width {
        return Err(format!("{} fields, expected {width}", fields.len()));
    }
    let whole = |s: &str| {
        s.parse::<usize>()
            .map_err(|_| format!("`{s}` is not a whole number"))
    };
    let number = |s: &str| match s {
        "" => Ok(None),
        s => s
            .parse::<f64>()
            .map(Some)
            .map_err(|_| format!("`{s}` is not a number")),
    };
    let (lead, rest) = fields.split_at(LEAD.len());
    let (point, rest) = rest.split_at(params);
    let (values, tail) = rest.split_at(2 + constraints);
    let values: Vec<Option<f64>> = values.iter().map(|s| number(s)).collect::<Result<_, _>>()?;
    let feasible = tail[0] == "true";
    Ok(Row {
        restart: whole(&lead[0])?,
        eval: whole(&lead[1])?,
        generation: whole(&lead[2])?,
        point: point.iter().map(|s| Setting::parse(s)).collect(),
        evaluation: Evaluation {
            objective: values[0],
            theory_objective: values[1],
            constraints: values[2..].to_vec(),
            feasible,
            violation: if feasible { 0.0 } else { f64::INFINITY },
            reason: tail[1].clone(),
        },
    })
}

/// The best feasible row: highest objective (lowest with `minimize`), the
/// earliest of equals.
pub fn best(rows: &[Row], minimize: bool) -> Option<&Row> {
    let signed = |r: &Row| {
        r.evaluation
            .objective
            .map(|v| if minimize { -v } else { v })
    };
    rows.iter()
        .filter(|r| r.evaluation.feasible)
        .fold(None, |best: Option<&Row>, r| match (best, signed(r)) {
            (Some(b), Some(v)) if signed(b).is_some_and(|bv| bv >= v) => Some(b),
            (_, Some(_)) => Some(r),
            (b, None) => b,
        })
}

/// Why there is no best point: the reason of the point closest to feasible.
pub fn infeasible_reason(rows: &[Row]) -> String {
    let closest = rows
        .iter()
        .min_by(|a, b| a.evaluation.violation.total_cmp(&b.evaluation.violation));
    match closest {
        Some(r) => format!(
            "infeasible everywhere: none of {} points met the requirements; the closest: {}",
            rows.len(),
            r.evaluation.reason
        ),
        None => "infeasible everywhere: no point was evaluated".to_string(),
    }
}

/// `optimize.json`'s `best`: the point by path, its objective, feasible.
pub fn best_json(params: &[Param], row: &Row) -> Value {
    let values: Map<String, Value> = params
        .iter()
        .zip(&row.point)
        .map(|(p, s)| {
            let v = match s {
                Setting::Number(x) => json!(x),
                Setting::Word(w) => json!(w),
            };
            (p.path.clone(), v)
        })
        .collect();
    json!({
        "params": values,
        "objective": row.evaluation.objective,
        "theory_objective": row.evaluation.theory_objective,
        "feasible": true,
        "restart": row.restart,
        "eval": row.eval,
    })
}

/// `best.ron`: the scene text with the best values (and a `--duration`)
/// written in, so that `vermis run best.ron` repeats the evaluation.
pub fn best_scene(problem: &Problem, row: &Row) -> Result<String, String> {
    let text = write_point(&problem.text, &problem.params, &row.point)?;
    match problem.duration {
        Some(d) => set_number(&text, "duration", d),
        None => Ok(text),
    }
}

/// `best.ron` runs where it is written: the CSV profile its scene reads
/// (`File(path: ..)`) is copied into `dir/`[`PROFILE_DIR`], and `best.ron`
/// names the copy.
fn with_profile_beside(dir: &Path, problem: &Problem, text: String) -> Result<String, String> {
    let source_text = crate::scene::input::without_bom(&problem.text);
    let Ok(scene) = ron::from_str::<crate::scene::Scene>(source_text) else {
        return Ok(text);
    };
    let crate::scene::Shape::File { path, .. } = &scene.terrain.shape else {
        return Ok(text);
    };
    let name = (path.file_name())
        .ok_or_else(|| format!("the profile {} has no file name", path.display()))?;
    let source = problem.file.parent().unwrap_or(Path::new("")).join(path);
    let copy = Path::new(PROFILE_DIR).join(name);
    let target = dir.join(&copy);
    std::fs::create_dir_all(dir.join(PROFILE_DIR))
        .and_then(|()| std::fs::copy(&source, &target))
        .map_err(|e| format!("{}: {e}", target.display()))?;
    set_string(&text, "terrain.shape.path", &copy.to_string_lossy())
}

/// The folder inside an optimisation's directory that holds the copy of a
/// CSV profile that `best.ron` reads.
pub const PROFILE_DIR: &str = "profile";

/// The file names inside an optimisation's directory.
pub const CSV_FILE: &str = "optimize.csv";
/// `optimize.json`.
pub const JSON_FILE: &str = "optimize.json";
/// `best.ron`.
pub const BEST_FILE: &str = "best.ron";
/// `convergence.png`.
pub const PLOT_FILE: &str = "convergence.png";

/// How the optimiser searches, for `optimize.json`.
pub const METHOD: &str = "CMA-ES (Hansen's tutorial, positive weights) with IPOP restarts (population doubling, independent shares of the budget); box bounds by a reflecting transform; integer and enumerated parameters enumerated";

/// `optimize.json`: the contract's `best` (null with a `reason` when no
/// point is feasible), evaluations, seed, method, model, wall time, then
/// the objective, the manifest (`run`) and `--verify`'s result.
pub fn summary(
    manifest: &super::Manifest,
    problem: &Problem,
    rows: &[Row],
    wall_seconds: f64,
    verify: Option<Value>,
) -> Value {
    let mut out = Map::new();
    let best = best(rows, problem.minimize);
    out.insert(
        "best".into(),
        best.map_or(Value::Null, |r| best_json(&problem.params, r)),
    );
    if best.is_none() {
        out.insert("reason".into(), json!(infeasible_reason(rows)));
    }
    out.insert("evaluations".into(), json!(rows.len()));
    out.insert("seed".into(), json!(manifest.seed));
    out.insert("method".into(), json!(METHOD));
    out.insert("model".into(), json!(manifest.model));
    out.insert("wall_seconds".into(), json!(wall_seconds));
    out.insert("objective".into(), json!(problem.objective.name()));
    out.insert("minimize".into(), json!(problem.minimize));
    if let Some(v) = verify {
        out.insert("verify".into(), v);
    }
    out.insert("run".into(), json!(manifest));
    Value::Object(out)
}

/// Writes the four files into `dir`; returns their paths for the message.
/// `plot` is false for a shard (the merge plots all restarts together).
/// `optimize.json` is written after `optimize.csv`, with its [`Seal`]
/// (`"rows"`), so that a merge refuses rows that are not these.
pub fn write_all(
    dir: &std::path::Path,
    manifest: &super::Manifest,
    problem: &Problem,
    rows: &[Row],
    (wall_seconds, verify): (f64, Option<Value>),
    plot: bool,
) -> Result<Vec<String>, String> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok::<String, String>(path.display().to_string())
    };
    let table = csv(problem, rows);
    let mut json = summary(manifest, problem, rows, wall_seconds, verify);
    json["rows"] = json!(Seal::of(&table, rows.len()));
    let json = serde_json::to_string_pretty(&json).map_err(|e| format!("{JSON_FILE}: {e}"))?;
    let mut written = vec![
        write(CSV_FILE, table.as_bytes())?,
        write(JSON_FILE, (json + "\n").as_bytes())?,
    ];
    if let Some(row) = best(rows, problem.minimize) {
        let best = with_profile_beside(dir, problem, best_scene(problem, row)?)?;
        written.push(write(BEST_FILE, best.as_bytes())?);
    }
    if plot {
        let path = dir.join(PLOT_FILE);
        super::plot::convergence(
            rows,
            &problem.params,
            problem.objective.name(),
            problem.minimize,
            &path,
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path.display().to_string());
    }
    Ok(written)
}
