//! Sharded sweeps (docs/src/cli.md, docs/src/cluster.md): `--shard I/N` runs grid points I, I+N,
//! I+2N, … of a sweep, and `sweep-merge` joins the shards' rows in grid
//! order. Each shard directory holds its `sweep.csv` and a `sweep.json`
//! manifest naming the sweep (the scene's text, the parameters, the
//! duration, N); shards merge only if their manifests name the same sweep
//! and together cover every shard index once, and if each shard's rows are
//! the ones it wrote: its grid points, in order, under the [`Seal`] its
//! manifest holds. So a cluster's job array runs a sweep with no scheduler
//! of ours, and a merge loses no row without a word.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::seal::{Seal, rerun, unsealed};
use super::{CSV_COLUMNS, RunSummary, SweepParam, SweepRow, grid, grid_size};

/// Shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// I, from 1.
    pub index: usize,
    /// N, the number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N` with 1 ≤ I ≤ N.
    pub fn parse(spec: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("--shard `{spec}`: {why}");
        let (i, n) = spec
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 3/8"))?;
        let number = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad("I and N must be whole numbers"))
        };
        let (index, count) = (number(i)?, number(n)?);
        if count == 0 || index == 0 || index > count {
            return Err(bad("needs 1 ≤ I ≤ N"));
        }
        if count > super::MAX_RUNS {
            return Err(bad(&format!(
                "N may be at most {} (a sweep's grid points)",
                super::MAX_RUNS
            )));
        }
        Ok(Self { index, count })
    }

    /// Whether grid point `run` (1-based) belongs to this shard.
    pub fn owns(&self, run: usize) -> bool {
        (run - 1) % self.count == self.index - 1
    }

    /// Whether 1 ≤ I ≤ N ≤ `max`: what a manifest read back must hold
    /// before its shard is used.
    pub fn is_valid(&self, max: usize) -> bool {
        (1..=self.count).contains(&self.index) && self.count <= max
    }
}

/// What names a sweep, written beside each shard's rows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The scene file as given (for messages; the text is what counts).
    pub scene_file: PathBuf,
    /// The scene file's text: what the merge plots the theory from.
    pub scene_text: String,
    /// Each `--param`'s path and values.
    pub params: Vec<(String, Vec<f64>)>,
    /// `--duration`, if given.
    pub duration: Option<f64>,
    /// Which shard these rows are (1/1 for a whole or merged sweep).
    pub shard: Shard,
    /// The rows written beside it; `None` only in a manifest read back from
    /// an older vermis, which a merge refuses.
    #[serde(default)]
    pub rows: Option<Seal>,
}

impl Manifest {
    /// The manifest of shard `shard` of the sweep of `params` over a scene.
    pub fn new(
        scene_file: &Path,
        scene_text: &str,
        params: &[SweepParam],
        duration: Option<f64>,
        shard: Shard,
    ) -> Self {
        Self {
            scene_file: scene_file.to_path_buf(),
            scene_text: scene_text.to_string(),
            params: params
                .iter()
                .map(|p| (p.path.clone(), p.values.clone()))
                .collect(),
            duration,
            shard,
            rows: None,
        }
    }

    /// This manifest with the seal of `csv`, the `rows` rows written beside it.
    pub fn sealed(self, csv: &str, rows: usize) -> Self {
        Self {
            rows: Some(Seal::of(csv, rows)),
            ..self
        }
    }

    /// The sweep's parameters.
    pub fn sweep_params(&self) -> Vec<SweepParam> {
        self.params
            .iter()
            .map(|(path, values)| SweepParam {
                path: path.clone(),
                values: values.clone(),
            })
            .collect()
    }

    /// Whether `other` is a shard of the same sweep (only the index may differ).
    fn same_sweep(&self, other: &Manifest) -> bool {
        self.scene_text == other.scene_text
            && self.params == other.params
            && self.duration == other.duration
            && self.shard.count == other.shard.count
    }
}

/// The manifest's file name inside a shard's directory.
pub const MANIFEST_FILE: &str = "sweep.json";
/// The rows' file name inside a shard's (or any sweep's) directory.
pub const ROWS_FILE: &str = "sweep.csv";

/// The manifest as `sweep.json`.
pub fn manifest_json(manifest: &Manifest) -> Result<String, String> {
    serde_json::to_string_pretty(manifest).map_err(|e| format!("the sweep manifest: {e}"))
}

/// Refuses an output directory that is one of the inputs `dirs` (compared
/// as canonical paths, so `shards/1/` and `./shards/1` are the same): the
/// merge would overwrite the shard it reads.
pub fn check_output(out: &Path, dirs: &[PathBuf]) -> Result<(), String> {
    // An output directory that does not exist yet is none of the inputs.
    let Ok(target) = out.canonicalize() else {
        return Ok(());
    };
    match dirs
        .iter()
        .find(|d| d.canonicalize().is_ok_and(|d| d == target))
    {
        Some(dir) => Err(format!(
            "--out {}: is the shard directory {} given as an input; the merge would overwrite it, so write it elsewhere",
            out.display(),
            dir.display()
        )),
        None => Ok(()),
    }
}

/// Reads the shards in `dirs` and joins their rows in grid order, refusing
/// shards of different sweeps, a shard given twice, missing shards and a
/// shard whose rows are not the ones it wrote.
pub fn merge(dirs: &[PathBuf]) -> Result<(Manifest, Vec<SweepRow>), String> {
    let mut shards: Vec<(Manifest, Vec<SweepRow>)> = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<_, _>>()?;
    let Some((first, _)) = shards.first() else {
        return Err("sweep-merge needs at least one shard directory".into());
    };
    let first = first.clone();
    for (dir, (m, _)) in dirs.iter().zip(&shards) {
        if !first.same_sweep(m) {
            return Err(format!(
                "{}: shard {}/{} of another sweep than {} (scene text, parameters, duration or shard count differ)",
                dir.display(),
                m.shard.index,
                m.shard.count,
                dirs[0].display()
            ));
        }
    }
    check_coverage(dirs, shards.iter().map(|(m, _)| m.shard), first.shard.count)?;
    let mut rows: Vec<SweepRow> = shards.drain(..).flat_map(|(_, r)| r).collect();
    // Stable: a grid point's worms keep their scene order.
    rows.sort_by_key(|r| r.run);
    Ok((first, rows))
}

/// Refuses a shard given twice and missing shards: `shards` (read from
/// `dirs`, in order) must hold each index of `count` shards once.
pub fn check_coverage(
    dirs: &[PathBuf],
    shards: impl Iterator<Item = Shard>,
    count: usize,
) -> Result<(), String> {
    let mut seen = vec![false; count];
    for (dir, shard) in dirs.iter().zip(shards) {
        if std::mem::replace(&mut seen[shard.index - 1], true) {
            return Err(format!(
                "{}: shard {}/{} is given twice",
                dir.display(),
                shard.index,
                shard.count
            ));
        }
    }
    let missing: Vec<String> = (1..=count)
        .filter(|i| !seen[i - 1])
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(format!("shards missing: {}", missing.join(", ")));
    }
    Ok(())
}

/// One shard directory's manifest and rows, the rows checked against the
/// manifest: its grid points, in order, under its seal.
fn read_shard(dir: &Path) -> Result<(Manifest, Vec<SweepRow>), String> {
    let read =
        |path: &Path| std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()));
    let (json_path, csv_path) = (dir.join(MANIFEST_FILE), dir.join(ROWS_FILE));
    let not_ours = |e: String| format!("{}: not a sweep manifest: {e}", json_path.display());
    let manifest: Manifest =
        serde_json::from_str(&read(&json_path)?).map_err(|e| not_ours(e.to_string()))?;
    let shard = manifest.shard;
    if !shard.is_valid(super::MAX_RUNS) {
        return Err(not_ours(format!("shard {}/{}", shard.index, shard.count)));
    }
    let points = grid_size(&manifest.sweep_params()).map_err(not_ours)?;
    let again = rerun(shard, "sweep");
    let seal = (manifest.rows.clone())
        .ok_or_else(|| format!("{}: {}", json_path.display(), unsealed(&again)))?;
    let in_csv = |why: String| format!("{}: {why}", csv_path.display());
    let text = read(&csv_path)?;
    let rows = parse_rows(&text, manifest.params.len())
        .map_err(|(line, why)| in_csv(format!("line {line}: {why}")))?;
    check_owned(shard, points, rows.iter().map(|r| r.run), "grid point").map_err(in_csv)?;
    check_values(&manifest, &rows).map_err(in_csv)?;
    seal.check(&text, rows.len(), &again).map_err(in_csv)?;
    Ok((manifest, rows))
}

/// Refuses rows whose ids (grid points or restarts, from 1, of `total`) are
/// not the ones `shard` owns, in order, each in one block of rows, none
/// missing: a CSV cut short, copied from another shard or reordered.
/// Row k (from 0) is on line k + 2, below the header.
pub fn check_owned(
    shard: Shard,
    total: usize,
    ids: impl IntoIterator<Item = usize>,
    what: &str,
) -> Result<(), String> {
    let (i, n) = (shard.index, shard.count);
    let mut owned = (1..=total).filter(|id| shard.owns(*id));
    let mut last = 0;
    for (k, id) in ids.into_iter().enumerate() {
        if id == last {
            continue;
        }
        let line = k + 2;
        let expected = owned.next();
        if Some(id) == expected {
            last = id;
            continue;
        }
        return Err(match expected {
            _ if id == 0 || id > total => {
                format!("line {line}: there is no {what} {id}, the run has {total}")
            }
            _ if !shard.owns(id) => format!(
                "line {line}: {what} {id} belongs to shard {}/{n}, not to this shard {i}/{n} (a file copied from another shard?)",
                (id - 1) % n + 1
            ),
            Some(e) if id > e => {
                format!("line {line}: {what} {e} has no rows ({what} {id} follows {what} {last})")
            }
            _ => {
                format!("line {line}: {what} {id} follows {what} {last}: the rows are out of order")
            }
        });
    }
    match (owned.next(), last) {
        (None, _) => Ok(()),
        (Some(_), 0) => Err("holds no rows: cut short?".into()),
        (Some(missing), _) => Err(format!(
            "{what} {missing} has no rows (the file ends after {what} {last}): cut short?"
        )),
    }
}

/// Refuses a row whose parameter values are not its grid point's.
fn check_values(manifest: &Manifest, rows: &[SweepRow]) -> Result<(), String> {
    let points = grid(&manifest.sweep_params());
    match (rows.iter().enumerate()).find(|(_, r)| r.values != points[r.run - 1]) {
        Some((k, row)) => Err(format!(
            "line {}: the values {:?} are not those of grid point {} ({:?})",
            k + 2,
            row.values,
            row.run,
            points[row.run - 1]
        )),
        None => Ok(()),
    }
}

/// The rows of a `sweep.csv` with `params` parameter columns; errors carry
/// the 1-based line.
fn parse_rows(text: &str, params: usize) -> Result<Vec<SweepRow>, (usize, String)> {
    let width = params + CSV_COLUMNS.len();
    text.lines()
        .enumerate()
        .skip(1)
        .map(|(k, line)| {
            let fields = split_csv(line);
            if fields.len() != width {
                return Err((k + 1, format!("{} fields, expected {width}", fields.len())));
            }
            row_of(&fields, params).map_err(|why| (k + 1, why))
        })
        .collect()
}

/// One row from its fields: values, worm, six numbers, error, run.
fn row_of(fields: &[String], params: usize) -> Result<SweepRow, String> {
    let number = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| format!("`{s}` is not a number"))
    };
    let values = fields[..params]
        .iter()
        .map(|s| number(s))
        .collect::<Result<_, _>>()?;
    let rest = &fields[params..];
    let run = rest[8]
        .parse::<usize>()
        .map_err(|_| format!("run `{}` is not a grid point number", rest[8]))?;
    let result = if rest[7].is_empty() {
        let n: Vec<f64> = rest[1..7]
            .iter()
            .map(|s| number(s))
            .collect::<Result<_, _>>()?;
        Ok(RunSummary {
            sim_mean_speed: n[0],
            theory_mean_speed: n[1],
            relative_error: n[2],
            max_backslip: n[3],
            skid_fraction: n[4],
            real_time_factor: n[5],
        })
    } else {
        Err(rest[7].clone())
    };
    Ok(SweepRow {
        run,
        values,
        worm: rest[0].clone(),
        result,
    })
}

/// A CSV field that may hold commas, quotes or line breaks: quoted, with
/// "" for a quote and line breaks as spaces.
pub fn quote_csv(field: &str) -> String {
    format!("\"{}\"", field.replace('"', "\"\"").replace('\n', " "))
}

/// Splits a CSV line into fields, honouring double quotes ("" inside is ").
pub fn split_csv(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().expect("one field").push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            (c, _) => fields.last_mut().expect("one field").push(c),
        }
    }
    fields
}
