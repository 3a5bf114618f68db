//! Helpers shared by the acceptance tests.

use std::sync::Arc;

use vermis::gait::{ConstructedGait, HarmonicGait, Sine, Wave};
use vermis::theory::thresholds::{Bump, ConstructedGaitData};
use vermis::theory::{CentralEquation, LinkProgram, WormModel};

pub const TAU: f64 = 2.0 * std::f64::consts::PI;

/// A worm of `points` equal masses, all spiked unless `spiked` says otherwise.
pub fn worm(points: usize, mass: f64, drag: f64, load: f64) -> WormModel {
    WormModel {
        terrain: None,
        mass,
        drag,
        loads: vec![load; points],
        spiked: vec![true; points],
    }
}

/// The constructed gait of spec 01 §4.4 with l0 = 1.
pub fn constructed(
    points: usize,
    resting: usize,
    amplitude: f64,
    period: f64,
    bump: Bump,
    wave: Wave,
) -> ConstructedGait {
    let data = ConstructedGaitData {
        points,
        resting,
        amplitude,
        rest_length: 1.0,
        period,
        bump,
    };
    ConstructedGait::new(data, wave)
}

/// Example 2.13 (power 1) / 2.14 (power 3): five points, delays 0.2 (j − 1).
pub fn example_2_13(power: u32) -> HarmonicGait {
    let links = (0..4)
        .map(|j| Sine {
            mean: 1.0,
            amplitude: 0.25,
            period: 1.0,
            delay: 0.2 * j as f64,
            phase: 0.0,
            power,
        })
        .collect();
    HarmonicGait { links }
}

/// The two-point worm of spec 01 §4.5: l = l0 [1 + ε (1 − cos ωt)], l0 = 1, T = 1.
pub fn two_point(amplitude: f64) -> HarmonicGait {
    let link = Sine {
        mean: 1.0 + amplitude,
        amplitude,
        period: 1.0,
        delay: 0.0,
        phase: -std::f64::consts::FRAC_PI_2,
        power: 1,
    };
    HarmonicGait { links: vec![link] }
}

/// Runs the central equation to `until` in steps of `dt`, returning the integrator.
pub fn run_theory(
    worm: WormModel,
    program: impl LinkProgram + 'static,
    until: f64,
    dt: f64,
) -> CentralEquation {
    let mut theory = CentralEquation::new(worm, Arc::new(program), 0.0);
    let steps = (until / dt).round() as usize;
    for _ in 0..steps {
        theory.advance(dt);
    }
    theory
}

/// Mean centre-of-mass speed of the theory over [from, to].
pub fn theory_mean_speed(
    worm: WormModel,
    program: impl LinkProgram + 'static,
    from: f64,
    to: f64,
) -> f64 {
    let dt = 1e-3;
    let mut theory = CentralEquation::new(worm, Arc::new(program), 0.0);
    let mut start = None;
    let steps = (to / dt).round() as usize;
    for k in 1..=steps {
        theory.advance(dt);
        if start.is_none() && (k as f64 * dt - from).abs() < 0.5 * dt {
            start = Some(theory.centre_of_mass());
        }
    }
    (theory.centre_of_mass() - start.expect("window start inside the run")) / (to - from)
}

/// Relative speed tolerance of a kinematic-drive worm on straight ground,
/// whatever its length: the chain solve makes a 200-cell worm as exact as
/// a 3-point one (measured ≤ 3.4e-6 on every shipped scene of that kind).
pub const KINEMATIC_TOLERANCE: f64 = 1e-4;

/// The back-slip a ratchet may give in one period, as a share of the
/// period's travel, whatever the worm's length.
pub const BACKSLIP_ALLOWANCE: f64 = 1e-4;

/// The scene files in `scenes/`, sorted.
pub fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir("scenes")
        .expect("scenes/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    files
}

/// |a − b| ≤ tol·|b|, with a readable failure.
#[track_caller]
pub fn assert_rel(actual: f64, expected: f64, tol: f64, what: &str) {
    let err = ((actual - expected) / expected).abs();
    assert!(
        err <= tol,
        "{what}: {actual} vs {expected}, relative error {err:.2e} > {tol:.0e}"
    );
}

/// |a − b| ≤ tol.
#[track_caller]
pub fn assert_abs(actual: f64, expected: f64, tol: f64, what: &str) {
    let err = (actual - expected).abs();
    assert!(
        err <= tol,
        "{what}: {actual} vs {expected}, error {err:.2e} > {tol:.0e}"
    );
}

/// A scene to run, whether it came validated (a file, the builder) or was
/// changed in code since (validated again here).
pub trait IntoValid {
    /// The validated scene; panics with the rule it breaks.
    fn into_valid(self) -> vermis::scene::ValidScene;
}

impl IntoValid for vermis::scene::Scene {
    fn into_valid(self) -> vermis::scene::ValidScene {
        self.validated().unwrap_or_else(|issue| panic!("{issue}"))
    }
}

impl IntoValid for vermis::scene::ValidScene {
    fn into_valid(self) -> vermis::scene::ValidScene {
        self
    }
}

/// [`IntoValid::into_valid`] as a function.
pub fn valid(scene: impl IntoValid) -> vermis::scene::ValidScene {
    scene.into_valid()
}

/// Edits of a scene's text that fail loudly: a test whose pattern has gone
/// from the scene file would otherwise run the unedited scene.
pub trait Edit {
    /// The text with every `from` replaced by `to`.
    ///
    /// # Panics
    /// If the text holds no `from`.
    fn edit(&self, from: &str, to: &str) -> String;
}

impl Edit for str {
    fn edit(&self, from: &str, to: &str) -> String {
        assert!(
            self.contains(from),
            "the scene text holds no `{from}` to edit"
        );
        self.replace(from, to)
    }
}

/// ∫ f from 0 to `x` by composite Simpson on `n` (even) intervals: the
/// tests' own arc lengths, independent of the profiles' chords.
pub fn simpson(f: impl Fn(f64) -> f64, x: f64, n: usize) -> f64 {
    let h = x / n as f64;
    let inner: f64 = (1..n)
        .map(|k| f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    h / 3.0 * (f(0.0) + inner + f(x))
}

/// The `vermis` command run with `args`, its output kept.
#[cfg(feature = "cli")]
pub fn vermis(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_vermis"))
        .args(args)
        .output()
        .expect("vermis runs")
}

/// A fresh, empty folder under the system's temporary folder, removed with
/// its content when dropped. (Not the `tempfile` crate: as a dev-dependency
/// it turned on rustix's `default` feature, and `cargo run --release` after
/// `cargo test --release` then rebuilt 14 Bevy crates.)
pub struct TempDir(std::path::PathBuf);

impl TempDir {
    pub fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A new [`TempDir`], named by the process and a counter.
pub fn tempdir() -> std::io::Result<TempDir> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    loop {
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let name = format!("vermis-test-{}-{n}", std::process::id());
        let path = std::env::temp_dir().join(name);
        match std::fs::create_dir(&path) {
            // A folder left by an earlier process of the same id.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            created => return created.map(|()| TempDir(path)),
        }
    }
}

/// The located error of scene `text` named `file`, as (line, column,
/// field, reason); panics if the text parses or fails in another way.
pub fn refusal(text: &str, file: &std::path::Path) -> (usize, usize, String, String) {
    match vermis::scene::Scene::parse(text, file) {
        Err(vermis::scene::SceneError::Invalid {
            line,
            column,
            field,
            reason,
            ..
        }) => (line, column, field, reason),
        other => panic!("expected a located error, got {other:?}\n{text}"),
    }
}
