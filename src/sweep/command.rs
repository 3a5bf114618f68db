//! `vermis sweep` and `vermis sweep-merge` as library calls, so that the
//! command line and the Python package (`vermis.sweep`, `vermis.sweep_merge`)
//! run the same checks and write the same files: `sweep.csv`, `sweep.json`
//! (sealed with its rows) and, for a whole sweep, `sweep.png`.

use std::path::{Path, PathBuf};

use super::shard::{self, Manifest};
use super::{Shard, SweepParam, SweepRow, check_size, grid, parse_params, plot, run_sweep};
use crate::scene::Scene;
use crate::scene::overrides::set_number;

/// A sweep whose arguments have been checked against its scene.
pub struct Sweep {
    file: PathBuf,
    text: String,
    params: Vec<SweepParam>,
    duration: Option<f64>,
    shard: Shard,
}

/// What a sweep or a merge wrote: its rows, and the files.
pub struct Written {
    /// The rows, in grid order.
    pub rows: Vec<SweepRow>,
    /// The files written (`sweep.csv` first).
    pub files: Vec<PathBuf>,
}

impl Sweep {
    /// The sweep of the scene `file` over the `--param` `specs`, with its
    /// `--duration` and `--shard` I/N; an error names the argument.
    pub fn new(
        file: &Path,
        specs: &[String],
        duration: Option<f64>,
        shard: Option<&str>,
    ) -> Result<Self, String> {
        let scene = Scene::load(file).map_err(|e| e.to_string())?;
        let scene = scene.with_duration(duration)?;
        let text = crate::scene::input::read_bounded(file, crate::scene::input::MAX_SCENE_BYTES)
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let params = parse_params(specs)?;
        let shard = shard.map_or(Ok(Shard::WHOLE), Shard::parse)?;
        check_size(&params, &scene)?;
        // A path that names no number is an error of the command, not of one grid point.
        for p in &params {
            set_number(&text, &p.path, p.values[0])
                .map_err(|e| format!("--param {}: {e}", p.path))?;
        }
        Ok(Self {
            file: file.to_path_buf(),
            text,
            params,
            duration,
            shard,
        })
    }

    /// The grid points this shard runs.
    pub fn runs(&self) -> usize {
        (1..=grid(&self.params).len())
            .filter(|r| self.shard.owns(*r))
            .count()
    }

    /// Runs the grid points (calling `done` after each) and writes the
    /// files into `out`, which must exist.
    pub fn run(&self, out: &Path, done: &(dyn Fn() + Sync)) -> Result<Written, String> {
        let rows = run_sweep(
            &self.text,
            &self.file,
            &self.params,
            self.duration,
            self.shard,
            done,
        );
        let manifest = Manifest::new(
            &self.file,
            &self.text,
            &self.params,
            self.duration,
            self.shard,
        );
        let files = write(out, &manifest, &rows, self.shard == Shard::WHOLE)?;
        Ok(Written { rows, files })
    }
}

/// `vermis sweep-merge`: the shards' rows checked and in grid order, written
/// into `out` (created) with the plot.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<Written, String> {
    shard::check_output(out, shards)?;
    let (manifest, rows) = shard::merge(shards)?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let whole = Manifest {
        shard: Shard::WHOLE,
        ..manifest
    };
    let files = write(out, &whole, &rows, true)?;
    Ok(Written { rows, files })
}

/// Writes `sweep.csv` and `sweep.json` into `out`, and with `plot`
/// `sweep.png`; the files written.
fn write(
    out: &Path,
    manifest: &Manifest,
    rows: &[SweepRow],
    plot_it: bool,
) -> Result<Vec<PathBuf>, String> {
    fn failed(path: &Path) -> impl FnOnce(std::io::Error) -> String + '_ {
        move |e| format!("{}: {e}", path.display())
    }
    let params = manifest.sweep_params();
    let csv_path = out.join(shard::ROWS_FILE);
    let csv = super::csv(&params, rows);
    std::fs::write(&csv_path, &csv).map_err(failed(&csv_path))?;
    // Written after the rows and sealed with them: a merge refuses rows
    // that are not these.
    let json_path = out.join(shard::MANIFEST_FILE);
    let sealed = manifest.clone().sealed(&csv, rows.len());
    std::fs::write(&json_path, shard::manifest_json(&sealed)?).map_err(failed(&json_path))?;
    let mut files = vec![csv_path, json_path];
    if plot_it {
        let png_path = out.join("sweep.png");
        let (text, file) = (&manifest.scene_text, &manifest.scene_file);
        plot(text, file, &params, manifest.duration, rows, &png_path).map_err(failed(&png_path))?;
        files.push(png_path);
    }
    Ok(files)
}
