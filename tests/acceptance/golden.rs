//! Golden outputs: what every shipped scene writes, its `report.json`
//! (without the wall time) and its `trajectory.csv`, bit for bit, as
//! FNV-1a hashes in `tests/golden/`. A refactoring must leave them as they
//! are; a change that means to change a result says so by blessing them
//! anew (`VERMIS_BLESS=1 cargo test --release`), and the diff of the
//! golden file shows which scenes it changed.

use std::collections::BTreeMap;
use std::path::Path;

use vermis::checksum::Fnv1a64;
use vermis::report::write::write_trajectory_to;
use vermis::session::Session;

/// The hashes of a finished session's `report.json` and `trajectory.csv`.
pub fn fingerprint(session: &Session) -> (u64, u64) {
    let mut report = session.report(0.0);
    report.scene = session.scene.name.clone();
    (report.wall_seconds, report.real_time_factor) = (0.0, 0.0);
    let json = serde_json::to_string_pretty(&report).expect("a report serialises") + "\n";
    let mut csv = Fnv1a64::default();
    write_trajectory_to(&session.recorder, &mut csv).expect("hashing cannot fail");
    (
        Fnv1a64::default().update(json.as_bytes()).finish(),
        csv.finish(),
    )
}

/// Compares the fingerprints of the scenes in `runs` (file → hashes) with
/// `tests/golden/<set>.txt`, or writes that file under `VERMIS_BLESS=1`.
pub fn check(set: &str, runs: BTreeMap<String, (u64, u64)>) {
    let path = Path::new("tests/golden").join(format!("{set}.txt"));
    let lines: Vec<String> = (runs.iter())
        .map(|(file, (report, csv))| format!("{file} report {report:016x} trajectory {csv:016x}"))
        .collect();
    let text = lines.join("\n") + "\n";
    if std::env::var_os("VERMIS_BLESS").is_some() {
        std::fs::create_dir_all("tests/golden").expect("tests/golden");
        std::fs::write(&path, text).expect("golden file written");
        return;
    }
    let golden = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless with VERMIS_BLESS=1)", path.display()));
    let changed: Vec<&str> = (text.lines())
        .filter(|line| !golden.lines().any(|g| g == *line))
        .collect();
    let lost: Vec<&str> = (golden.lines())
        .filter(|g| !text.lines().any(|line| line == *g))
        .collect();
    assert!(
        changed.is_empty() && lost.is_empty(),
        "{}: outputs changed\nnow:\n{}\nwas:\n{}",
        path.display(),
        changed.join("\n"),
        lost.join("\n")
    );
}
