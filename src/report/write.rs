//! `report.json` and `trajectory.csv` (the contracts of docs/src/cli.md).

use std::io::Write as _;
use std::path::Path;

use rayon::prelude::*;

use super::recorder::{Recorder, TerrainColumns};
use super::summary::Report;

/// Whether the file `path` can be written, asked before the work that
/// makes it: a missing folder or one without write permission is found at
/// once, not after a whole run. A file that was not there is removed again.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(folder) = folder.filter(|f| !f.is_dir()) {
        let missing = format!("the folder {} does not exist", folder.display());
        return Err(std::io::Error::new(std::io::ErrorKind::NotFound, missing));
    }
    let existed = path.exists();
    std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)?;
    if !existed {
        std::fs::remove_file(path)?;
    }
    Ok(())
}

/// Writes `report.json`.
pub fn write_report(report: &Report, path: &Path) -> std::io::Result<()> {
    let json = serde_json::to_string_pretty(report).map_err(std::io::Error::other)?;
    std::fs::write(path, json + "\n")
}

/// The CSV header: `t`, every worm's positions `<worm>.x<i>`, then per worm
/// velocities `v<i>`, spike forces `lambda<i>`, link forces `mu<j>` (j = 1..n),
/// theory positions `theory_x<i>`, `sigma` and the theory's skid speed `w`,
/// on a terrain other than Flat arc lengths `s<i>` and heights `y<i>`
/// (see [`TerrainColumns`]), and under an adaptive input the gain `k`, the
/// errors `e<j>` and inputs `u<j>`, and the reference's `theory_k`,
/// `theory_e<j>`, `theory_u<j>`.
pub fn csv_header(recorder: &Recorder) -> String {
    let mut cols = vec!["t".to_string()];
    let first = |w: usize| (!recorder.is_empty()).then(|| recorder.sample(0, w));
    let worms = || {
        recorder
            .names
            .iter()
            .enumerate()
            .filter_map(|(w, name)| Some((name, first(w)?)))
    };
    for (name, s) in worms() {
        cols.extend((0..s.positions().len()).map(|i| format!("{name}.x{i}")));
    }
    for (name, s) in worms() {
        let n = s.positions().len();
        cols.extend((0..n).map(|i| format!("{name}.v{i}")));
        cols.extend((0..n).map(|i| format!("{name}.lambda{i}")));
        cols.extend((1..n).map(|j| format!("{name}.mu{j}")));
        cols.extend((0..n).map(|i| format!("{name}.theory_x{i}")));
        cols.push(format!("{name}.sigma"));
        cols.push(format!("{name}.w"));
        if recorder.terrain != TerrainColumns::Flat {
            cols.extend((0..n).map(|i| format!("{name}.s{i}")));
            cols.extend((0..n).map(|i| format!("{name}.y{i}")));
        }
        if s.feedback().is_some() {
            for side in ["", "theory_"] {
                cols.push(format!("{name}.{side}k"));
                cols.extend((1..n).map(|j| format!("{name}.{side}e{j}")));
                cols.extend((1..n).map(|j| format!("{name}.{side}u{j}")));
            }
        }
    }
    cols.join(",")
}

/// Writes `trajectory.csv`, one row per sample.
pub fn write_trajectory(recorder: &Recorder, path: &Path) -> std::io::Result<()> {
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    write_trajectory_to(recorder, &mut file)?;
    file.flush()
}

/// The bytes of `trajectory.csv` into `out`.
pub fn write_trajectory_to(
    recorder: &Recorder,
    file: &mut (impl std::io::Write + Send),
) -> std::io::Result<()> {
    writeln!(file, "{}", csv_header(recorder))?;
    // Formatting the numbers is most of the cost (a 1000-worm herd writes
    // 360 MB): rows are formatted in parallel, a block at a time, and
    // written in order.
    // The next block is formatted while the last one is written.
    let rows: Vec<usize> = (0..recorder.len()).collect();
    let format = |block: &[usize]| -> Vec<String> {
        block.par_iter().map(|&k| csv_line(recorder, k)).collect()
    };
    let mut blocks = rows.chunks(ROWS_PER_BLOCK);
    let mut formatted = blocks.next().map(format).unwrap_or_default();
    loop {
        let next = blocks.next();
        let (written, following) =
            rayon::join(|| write_lines(file, &formatted), || next.map(format));
        written?;
        match following {
            Some(lines) => formatted = lines,
            None => return Ok(()),
        }
    }
}

/// Writes `lines`, each ended by a newline.
fn write_lines(file: &mut impl std::io::Write, lines: &[String]) -> std::io::Result<()> {
    for line in lines {
        file.write_all(line.as_bytes())?;
        file.write_all(b"\n")?;
    }
    Ok(())
}

/// Rows formatted together: enough to keep both cores busy, few enough
/// that a herd's block stays a few MB.
const ROWS_PER_BLOCK: usize = 16;

/// CSV row `k`: t, then every worm's x_i, then per worm its velocities,
/// forces, theory positions, σ and w.
fn csv_line(recorder: &Recorder, k: usize) -> String {
    // Shortest round-trip digits by zmij (serde_json's formatter): a
    // herd's 20 million numbers took std's formatting 1.9 s with its plots.
    let mut digits = zmij::Buffer::new();
    let mut line = String::from(digits.format(recorder.times()[k]));
    // Empty where a value is undefined (σ and w under dynamic drives).
    let mut put = |v: Option<f64>| {
        line.push(',');
        if let Some(v) = v {
            line.push_str(digits.format(v));
        }
    };
    let row = || (0..recorder.names.len()).map(|w| recorder.sample(k, w));
    for s in row() {
        match s.feet() {
            Some((x, _)) => x.iter().for_each(|v| put(Some(*v))),
            None => s.positions().iter().for_each(|v| put(Some(*v))),
        }
    }
    for s in row() {
        for column in [
            s.velocities(),
            s.spike_forces(),
            s.link_forces(),
            s.theory_positions(),
        ] {
            column.iter().for_each(|v| put(Some(*v)));
        }
        put(s.sigma());
        put(s.w());
        match (recorder.terrain, s.feet()) {
            (TerrainColumns::Slope(beta), _) => {
                s.positions().iter().for_each(|v| put(Some(*v)));
                s.positions().iter().for_each(|v| put(Some(v * beta.sin())));
            }
            (TerrainColumns::Curve, Some((_, y))) => {
                s.positions().iter().for_each(|v| put(Some(*v)));
                y.iter().for_each(|v| put(Some(*v)));
            }
            _ => {}
        }
        if s.feedback().is_some() {
            let links = s.positions().len() - 1;
            for feedback in [s.feedback(), s.theory_feedback()] {
                match feedback {
                    Some(f) => {
                        put(Some(f.gain));
                        f.errors.iter().chain(f.inputs).for_each(|v| put(Some(*v)));
                    }
                    None => (0..1 + 2 * links).for_each(|_| put(None)),
                }
            }
        }
    }
    line
}

/// The file-name form of a scene's or a worm's name (moved beside the
/// names' rules, which keep it collision-free within a run).
pub use crate::scene::names::slug;
