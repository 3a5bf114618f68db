//! Restarts run as shards (`--restarts K --shard I/N`: restarts I, I+N, …,
//! the sweep's convention) and `optimize-merge`, which joins the shards'
//! rows in restart order, refusing shards of different optimisations, a
//! shard given twice and missing shards. Restarts are independent
//! ([`super::search`]), so the merge equals the optimisation run whole.

use std::path::{Path, PathBuf};

use super::Manifest;
use super::output::{CSV_FILE, JSON_FILE, parse_csv};
use super::search::Row;
use crate::sweep::shard::check_coverage;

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

fn read_shard(dir: &Path) -> Result<ShardRun, String> {
    let read = |name: &str| {
        let path = dir.join(name);
        std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
    };
    let not_ours = |e: String| {
        format!(
            "{}: not an optimisation's summary: {e}",
            dir.join(JSON_FILE).display()
        )
    };
    let json: serde_json::Value =
        serde_json::from_str(&read(JSON_FILE)?).map_err(|e| not_ours(e.to_string()))?;
    let manifest: Manifest =
        serde_json::from_value(json["run"].clone()).map_err(|e| not_ours(e.to_string()))?;
    let shard = manifest.shard;
    if shard.index == 0 || shard.index > shard.count || shard.count > super::MAX_RESTARTS {
        return Err(not_ours(format!(
            "shard {}/{}",
            manifest.shard.index, manifest.shard.count
        )));
    }
    let problem = manifest.problem().map_err(not_ours)?;
    let rows = parse_csv(&read(CSV_FILE)?, &problem.params, &problem.constraints)
        .map_err(|e| format!("{}: {e}", dir.join(CSV_FILE).display()))?;
    let wall_seconds = json["wall_seconds"].as_f64().unwrap_or(0.0);
    Ok(ShardRun {
        manifest,
        rows,
        wall_seconds,
    })
}
