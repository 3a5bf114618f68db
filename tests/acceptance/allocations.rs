//! The hot path allocates nothing: after warm-up, 1000 steps (drive, the
//! rapier step with the chain solve and the hooks, measurement, blow-up
//! check, theory, statistics, recorder) and the plugin's writeback make no
//! heap allocation of Vermis's own, for a shipped scene of every drive
//! kind.
//!
//! A counting global allocator records a backtrace of every allocation of
//! the current thread while a test watches (tests beside it run on other
//! threads). Each allocation belongs to the innermost frame that is
//! Vermis's source or an engine's (rapier, parry, Bevy): rapier keeps a
//! few per-step lists of what was touched (its joint set's island events,
//! its modified-bodies list) and allocates them afresh each step, which no
//! caller can avoid; those are counted and shown, not failed.

use std::alloc::{GlobalAlloc, Layout, System};
use std::backtrace::Backtrace;
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::path::Path;

use vermis::plugin::headless::{headless_app, single_session};
use vermis::scene::Scene;
use vermis::session::Session;

struct Watching;

thread_local! {
    static WATCHED: Cell<bool> = const { Cell::new(false) };
    static SEEN: RefCell<Vec<Backtrace>> = const { RefCell::new(Vec::new()) };
}

/// Records a backtrace if this thread is watched (not while recording one).
fn note() {
    if WATCHED.with(Cell::get) {
        WATCHED.with(|w| w.set(false));
        let trace = Backtrace::force_capture();
        SEEN.with(|seen| seen.borrow_mut().push(trace));
        WATCHED.with(|w| w.set(true));
    }
}

// SAFETY: every call is forwarded to the system allocator unchanged; the
// thread locals are const-initialised and the recording allocates only
// while the flag that led to it is off.
unsafe impl GlobalAlloc for Watching {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Watching = Watching;

/// The allocations made by `f`, by owner: "engine", or Vermis's
/// innermost source line (with its two callers).
fn allocations(f: impl FnOnce()) -> BTreeMap<String, usize> {
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    let seen = SEEN.with(|seen| std::mem::take(&mut *seen.borrow_mut()));
    let mut owners = BTreeMap::new();
    for trace in seen {
        *owners.entry(owner(&trace.to_string())).or_default() += 1;
    }
    owners
}

const ENGINE: &str = "engine";

/// Who made an allocation, from its backtrace: the innermost frame that is
/// Vermis's (a source line under `./src/`) or an engine's (rapier, parry
/// or Bevy, by its file or, since the dependencies are built without line
/// tables, by its symbol).
fn owner(trace: &str) -> String {
    // Each frame is its symbol, then with line tables `at file:line`.
    let mut frames: Vec<(&str, Option<&str>)> = Vec::new();
    for line in trace.lines().map(str::trim) {
        match (line.strip_prefix("at "), frames.last_mut()) {
            (Some(file), Some(frame)) => frame.1 = Some(file),
            (Some(_), None) => {}
            (None, _) => frames.push((line, None)),
        }
    }
    let ours = |&(_, file): &(&str, Option<&str>)| file.is_some_and(|f| f.starts_with("./src/"));
    let engine = |&(symbol, file): &(&str, Option<&str>)| {
        let by_file = ["/rapier2d-f64-", "/parry2d-f64-", "/bevy_"];
        let by_symbol = ["rapier2d_f64::", "parry2d_f64::", "bevy_"];
        let name = symbol.split_once(": ").map_or(symbol, |(_, name)| name);
        let name = name.trim_start_matches('<');
        file.is_some_and(|f| by_file.iter().any(|e| f.contains(e)))
            || (file.is_none() && by_symbol.iter().any(|e| name.starts_with(e)))
    };
    match frames.iter().position(|f| ours(f) || engine(f)) {
        Some(i) if ours(&frames[i]) => {
            let lines = frames[i..].iter().filter(|f| ours(f)).take(3);
            let lines: Vec<&str> = lines.filter_map(|&(_, file)| file).collect();
            lines.join(" < ")
        }
        Some(_) => ENGINE.to_string(),
        // Without source locations the test could not tell; it says so.
        None => "unattributed (no source locations in the backtrace)".to_string(),
    }
}

/// Vermis's own allocations in `owners`, as a readable list.
fn ours(owners: &BTreeMap<String, usize>) -> Vec<(&str, usize)> {
    (owners.iter())
        .filter(|(owner, _)| *owner != ENGINE)
        .map(|(owner, n)| (owner.as_str(), *n))
        .collect()
}

/// A shipped scene of each drive kind (and the controller, the curved
/// terrain and the strain wave), long enough for warm-up and the test.
const SCENES: [&str; 7] = [
    "scenes/gait_n7_a4.ron",
    "scenes/force_n3.ron",
    "scenes/inchworm_mimic.ron",
    "scenes/adaptive/inchworm_a4.ron",
    "scenes/hilly_gear_shift_gentle.ron",
    "scenes/soliton_2_31.ron",
    "scenes/hill_2_36_gentle.ron",
];

/// Warm-up steps: past the first period marks of every scene above.
const WARM_UP: usize = 3000;
const WATCHED_STEPS: usize = 1000;

fn scene(path: &str) -> Scene {
    let mut scene = Scene::load(Path::new(path))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    scene.duration = scene.duration.max(10.0);
    scene
}

#[test]
fn the_hot_path_allocates_nothing_after_warm_up() {
    for path in SCENES {
        let mut session = Session::new(crate::support::valid(scene(path)));
        (0..WARM_UP).for_each(|_| session.advance());
        let owners = allocations(|| (0..WATCHED_STEPS).for_each(|_| session.advance()));
        assert!(session.is_running(), "{path}: the run ended in the test");
        assert_eq!(ours(&owners), [], "{path}: Vermis allocates per step");
        // Rapier's own per-step lists: measured 3 to 16 a step over these
        // scenes (16 001 in 1000 steps of the strain wave: one list grew
        // once); more would be a new allocation inside the engine's step.
        let engine = owners.get(ENGINE).copied().unwrap_or(0);
        assert!(
            engine <= 16 * WATCHED_STEPS + 10,
            "{path}: rapier's own {engine} allocations in {WATCHED_STEPS} steps"
        );
    }
}

#[test]
fn a_sample_costs_eight_bytes_a_value_and_a_summary_none() {
    // The N = 7 kinematic worm records x, ẋ, λ (7 each), μ (6), the
    // theory's x (7), Σλ, σ and w: 37 values, 296 bytes, plus the time.
    let scene = scene("scenes/gait_n7_a4.ron");
    let samples = (scene.duration / scene.output.sample_every).round() as usize + 1;
    let mut session = Session::new(crate::support::valid(scene.clone()));
    // The first sample (t = 0, read before the first step) reserves the run.
    session.advance();
    let per_sample = (37 + 1) * size_of::<f64>();
    assert_eq!(
        session.recorder.bytes(),
        samples * per_sample,
        "reserved for the run"
    );
    let mut summary = scene;
    summary.output.record = vermis::scene::Recording::Summary;
    let mut session = Session::new(crate::support::valid(summary));
    (0..WARM_UP).for_each(|_| session.advance());
    assert_eq!(session.recorder.bytes(), 0, "a summary keeps no samples");
    assert!(session.recorder.is_empty());
}

#[test]
fn the_plugins_writeback_allocates_nothing_either() {
    for path in ["scenes/gait_n7_a4.ron", "scenes/hill_2_36_gentle.ron"] {
        let mut app = headless_app(crate::support::valid(scene(path)), 100);
        (0..WARM_UP / 100).for_each(|_| app.update());
        let owners = allocations(|| (0..WATCHED_STEPS / 100).for_each(|_| app.update()));
        assert!(
            single_session(&mut app).is_running(),
            "{path}: the run ended"
        );
        assert_eq!(ours(&owners), [], "{path}: the plugin allocates per step");
    }
}

#[test]
fn the_watch_sees_vermis_allocations() {
    // The report is built when asked for, and allocates in Vermis's code:
    // the attribution above must see it (or the test above proves nothing).
    let mut session = Session::new(crate::support::valid(scene("scenes/gait_n7_a4.ron")));
    session.advance();
    let owners = allocations(|| drop(session.report(1.0)));
    let found = ours(&owners);
    assert!(
        found.iter().any(|(owner, _)| owner.contains("session.rs")),
        "allocations of Session::report not attributed to Vermis: {owners:?}"
    );
}
