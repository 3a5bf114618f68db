//! Restarts run as shards (`--restarts K --shard I/N`: restarts I, I+N, …,
//! the sweep's convention) and `optimize-merge`, which joins the shards'
//! rows in restart order, refusing shards of different optimisations, a
//! shard given twice, missing shards and a shard whose rows are not the
//! ones it wrote (its restarts in order, evaluations numbered from 1, under
//! the [`Seal`] in its `optimize.json`). Restarts are independent
//! ([`super::search`]), so the merge equals the optimisation run whole.

use std::path::{Path, PathBuf};

use super::Manifest;
use super::output::{CSV_FILE, JSON_FILE, parse_csv};
use super::search::Row;
use crate::sweep::seal::{Seal, rerun, unsealed};
use crate::sweep::shard::{check_coverage, check_owned};

/// One shard directory: its manifest, rows and wall time.
struct ShardRun {
    manifest: Manifest,
    rows: Vec<Row>,
    wall_seconds: f64,
}

/// The merged optimisation of the shards in `dirs`: its manifest (shard
/// 1/1), rows in restart order and the shards' wall time together.
pub fn merge(dirs: &[PathBuf]) -> Result<(Manifest, Vec<Row>, f64), String> {
    let shards: Vec<ShardRun> = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<_, _>>()?;
    let Some(first) = shards.first().map(|s| s.manifest.clone()) else {
        return Err("optimize-merge needs at least one shard directory".into());
    };
    for (dir, s) in dirs.iter().zip(&shards) {
        if !first.same_run(&s.manifest) {
            let shard = s.manifest.shard;
            return Err(format!(
                "{}: shard {}/{} of another optimisation than {} (scene, arguments or shard count differ)",
                dir.display(),
                shard.index,
                shard.count,
                dirs[0].display()
            ));
        }
    }
    check_coverage(
        dirs,
        shards.iter().map(|s| s.manifest.shard),
        first.shard.count,
    )?;
    let wall = shards.iter().map(|s| s.wall_seconds).sum();
    let mut rows: Vec<Row> = shards.into_iter().flat_map(|s| s.rows).collect();
    // Stable: a restart's rows keep their order.
    rows.sort_by_key(|r| r.restart);
    let whole = Manifest {
        shard: crate::sweep::Shard::WHOLE,
        ..first
    };
    Ok((whole, rows, wall))
}

/// One shard directory, its rows checked against its `optimize.json`.
fn read_shard(dir: &Path) -> Result<ShardRun, String> {
    let read =
        |path: &Path| std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()));
    let (json_path, csv_path) = (dir.join(JSON_FILE), dir.join(CSV_FILE));
    let not_ours = |e: String| {
        format!(
            "{}: not an optimisation's summary: {e}",
            json_path.display()
        )
    };
    let json: serde_json::Value =
        serde_json::from_str(&read(&json_path)?).map_err(|e| not_ours(e.to_string()))?;
    let manifest: Manifest =
        serde_json::from_value(json["run"].clone()).map_err(|e| not_ours(e.to_string()))?;
    let shard = manifest.shard;
    if !shard.is_valid(super::MAX_RESTARTS) {
        return Err(not_ours(format!("shard {}/{}", shard.index, shard.count)));
    }
    manifest.settings().map_err(not_ours)?;
    let again = rerun(shard, "optimisation");
    let seal: Seal = match json.get("rows") {
        None => return Err(format!("{}: {}", json_path.display(), unsealed(&again))),
        Some(seal) => serde_json::from_value(seal.clone()).map_err(|e| not_ours(e.to_string()))?,
    };
    let problem = manifest.problem().map_err(not_ours)?;
    let in_csv = |why: String| format!("{}: {why}", csv_path.display());
    let text = read(&csv_path)?;
    let rows = parse_csv(&text, &problem.params, &problem.constraints).map_err(in_csv)?;
    check_owned(
        shard,
        manifest.restarts,
        rows.iter().map(|r| r.restart),
        "restart",
    )
    .map_err(in_csv)?;
    check_evals(&rows).map_err(in_csv)?;
    seal.check(&text, rows.len(), &again).map_err(in_csv)?;
    let wall_seconds = json["wall_seconds"].as_f64().unwrap_or(0.0);
    Ok(ShardRun {
        manifest,
        rows,
        wall_seconds,
    })
}

/// Refuses a restart whose evaluations are not numbered 1, 2, … in order
/// (row k, from 0, is on line k + 2).
fn check_evals(rows: &[Row]) -> Result<(), String> {
    let (mut restart, mut expected) = (0, 0);
    for (k, row) in rows.iter().enumerate() {
        expected = if row.restart == restart {
            expected + 1
        } else {
            1
        };
        restart = row.restart;
        if row.eval != expected {
            return Err(format!(
                "line {}: evaluation {} of restart {}, expected {expected}",
                k + 2,
                row.eval,
                row.restart
            ));
        }
    }
    Ok(())
}
