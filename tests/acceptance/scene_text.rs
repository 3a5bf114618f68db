//! The text of a scene as careless and hostile users write it: characters
//! outside ASCII, a byte-order mark, streams and devices, brackets nested
//! without end, formulas and runs too large to finish, profiles outside the
//! scene's folder, and misspelt fields in every variant. Each ends in a run
//! or a located error, at once.

use std::path::{Path, PathBuf};

use vermis::scene::Scene;
use vermis::scene::locate::line_column;

const WORM: &str = "(name: \"w\", points: 3, mass: 1.0, rest_length: 1.0, gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0))";

/// A valid scene with `worm_start` as the head's start and `shape` as the terrain.
fn scene_text(start: &str, shape: &str) -> String {
    format!(
        "(\n    name: \"text\",\n    duration: 3.0,\n    terrain: (shape: {shape}),\n    worms: [(name: \"w\", points: 3, mass: 1.0, rest_length: 1.0, start: {start},\n        gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0))],\n)\n"
    )
}

use crate::support::refusal;

/// 1-based line and column (in characters) of the first `needle` in `text`.
fn place(text: &str, needle: &str) -> (usize, usize) {
    line_column(text, text.find(needle).expect("needle in text"))
}

#[test]
fn a_byte_order_mark_is_read_past() {
    let text = scene_text("0.0", "Flat");
    let file = Path::new("bom.ron");
    let plain = Scene::parse(&text, file).unwrap_or_else(|e| panic!("{e}"));
    let marked = Scene::parse(&format!("\u{feff}{text}"), file).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(plain, marked, "a BOM changes nothing");
}

#[test]
fn non_ascii_outside_strings_is_a_located_error_with_a_hint() {
    let file = Path::new("typography.ron");
    let cases = [
        ("\u{2212}1.0", "\u{2212}", "use the ASCII -"),
        ("\u{2013}1.0", "\u{2013}", "use the ASCII -"),
        ("\u{a0}1.0", "\u{a0}", "use a plain space"),
        ("1.0\u{200b}", "\u{200b}", "invisible character"),
    ];
    for (start, culprit, hint) in cases {
        let text = scene_text(start, "Flat");
        let (line, column, field, reason) = refusal(&text, file);
        assert_eq!((line, column), place(&text, culprit), "{start:?}: {reason}");
        assert_eq!(field, "worms[0].start", "{start:?}");
        assert!(reason.contains(hint), "{start:?}: {reason}");
        assert!(
            reason.contains("U+"),
            "{start:?} names its code point: {reason}"
        );
    }
    let quoted = "(name: \u{201c}text\u{201d}, duration: 3.0, worms: [])";
    let (line, column, field, reason) = refusal(quoted, file);
    assert_eq!((line, column, field.as_str()), (1, 8, "name"), "{reason}");
    assert!(reason.contains("typographic quote"), "{reason}");
    let greek = format!("(name: \"g\", duration: 3.0, worms: [{WORM}], \u{3b5}: 1.0)");
    let (_, column, _, reason) = refusal(&greek, file);
    assert_eq!(column, place(&greek, "\u{3b5}").1, "{reason}");
    assert!(reason.contains("names are ASCII"), "{reason}");
}

#[test]
fn columns_count_characters_after_non_ascii_strings() {
    let text = "(name: \"wöä ε\", duration: -3.0, worms: [])";
    let (line, column, field, _) = refusal(text, Path::new("chars.ron"));
    assert_eq!((line, column, field.as_str()), (1, 17, "duration"));
    let accepted = format!("(name: \"wö\", duration: 3.0, worms: [{WORM}]) // ε −1 ☃");
    Scene::parse(&accepted, Path::new("chars.ron")).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn brackets_nested_without_end_are_refused_where_they_pass_the_limit() {
    let limit = vermis::scene::input::MAX_NESTING;
    let text = format!(
        "(name: \"deep\", duration: 3.0, worms: {})",
        "[".repeat(100_000)
    );
    let (line, column, _, reason) = refusal(&text, Path::new("deep.ron"));
    assert_eq!((line, column), (1, 38 + limit - 1), "{reason}");
    assert!(reason.contains("nest more than 32"), "{reason}");
}

#[test]
fn streams_and_huge_files_are_refused_while_read() {
    for device in ["/dev/zero", "/dev/urandom"] {
        let error = Scene::load(Path::new(device))
            .expect_err(device)
            .to_string();
        assert!(
            error.contains("more than 8388608 bytes") || error.contains("not UTF-8"),
            "{device}: {error}"
        );
    }
    let dir = crate::support::tempdir().expect("temp dir");
    let latin1 = dir.path().join("latin1.ron");
    std::fs::write(&latin1, b"(name: \"w\xf6rm\", duration: 3.0)").expect("write");
    let error = Scene::load(&latin1).expect_err("Latin-1 bytes");
    assert!(
        error.to_string().ends_with(":1:10: (scene): cannot read the scene file: it is not UTF-8 text: the byte at line 1, column 10 is not"),
        "{error}"
    );
}

#[test]
fn a_formula_too_long_to_sample_is_refused() {
    let terms: Vec<String> = (0..4000).map(|k| format!("sin(x/{k}.5)")).collect();
    let shape = format!(
        "Function(expr: \"{}\", from: 0.0, to: 10.0)",
        terms.join("+")
    );
    let text = scene_text("0.0", &shape);
    let (_, _, field, reason) = refusal(&text, Path::new("formula.ron"));
    assert_eq!(field, "terrain.shape.expr");
    assert!(reason.contains("at most 256 characters"), "{reason}");
}

#[test]
fn runs_that_cannot_finish_in_an_hour_are_refused_with_the_estimate() {
    let worms: Vec<String> = (0..200)
        .map(|k| format!("(name: \"w{k}\", points: 1000, mass: 1.0, rest_length: 1.0, gait: Constructed(resting: 1, amplitude: 0.1, period: 2000.0))"))
        .collect();
    let text = format!(
        "(name: \"big\", duration: 1e5, physics: (dt: 0.001), output: (record: Summary), worms: [{}])",
        worms.join(",")
    );
    let (_, _, field, reason) = refusal(&text, Path::new("big.ron"));
    assert_eq!(field, "duration", "{reason}");
    assert!(
        reason.contains("hours") && reason.contains("raise dt"),
        "{reason}"
    );
    let patches: Vec<String> = (0..100_000)
        .map(|k| format!("(from: {k}.0, to: {k}.5, ground: Frictionless)"))
        .collect();
    let text = format!(
        "(name: \"patchy\", duration: 3.0, terrain: (patches: [{}]), worms: [{WORM}])",
        patches.join(",")
    );
    let (_, _, field, reason) = refusal(&text, Path::new("patchy.ron"));
    assert_eq!(field, "terrain.patches", "{reason}");
    assert!(reason.contains("at most 1000 patches"), "{reason}");
}

/// A scene in `dir` whose terrain is the CSV `path`.
fn scene_with_profile(dir: &Path, path: &str) -> PathBuf {
    let file = dir.join("scene.ron");
    let shape = format!("File(path: \"{path}\")");
    std::fs::write(&file, scene_text("1.0", &shape)).expect("write scene");
    file
}

#[test]
fn a_profile_outside_the_scenes_folder_is_refused_without_quoting_it() {
    let dir = crate::support::tempdir().expect("temp dir");
    let inner = dir.path().join("scenes");
    std::fs::create_dir(&inner).expect("mkdir");
    let secret = dir.path().join("secret.csv");
    std::fs::write(&secret, "0,0\nroot:x:0:0:root:/root:/bin/bash\n").expect("write");
    std::os::unix::fs::symlink(&secret, inner.join("link.csv")).expect("symlink");
    let outside = [
        "../../../../etc/passwd".to_string(),
        "../secret.csv".to_string(),
        secret.display().to_string(),
        "link.csv".to_string(),
    ];
    for path in &outside {
        let error = Scene::load(&scene_with_profile(&inner, path))
            .expect_err(path)
            .to_string();
        assert!(
            error.contains("outside the scene's folder") || error.contains("symbolic link out"),
            "{path}: {error}"
        );
        assert!(
            error.contains(vermis::scene::profile_file::ALLOW_OUTSIDE),
            "{path}: {error}"
        );
        assert!(!error.contains("root:x"), "{path} quotes the file: {error}");
    }
    for device in ["/dev/zero", "/proc/self/environ"] {
        let error = Scene::load(&scene_with_profile(&inner, device))
            .expect_err(device)
            .to_string();
        assert!(
            error.contains("outside the scene's folder"),
            "{device}: {error}"
        );
    }
}

#[test]
fn a_profile_error_shows_a_short_escaped_excerpt_only() {
    let dir = crate::support::tempdir().expect("temp dir");
    let long = "y".repeat(200);
    std::fs::write(dir.path().join("p.csv"), format!("x,y\n0,0\n1,{long}\n")).expect("write");
    let error = Scene::load(&scene_with_profile(dir.path(), "p.csv"))
        .expect_err("bad row")
        .to_string();
    assert!(
        error.contains(&format!("`{}…` is not a number", "y".repeat(24))),
        "{error}"
    );
    assert!(!error.contains(&"y".repeat(25)), "{error}");
    std::fs::write(
        dir.path().join("p.csv"),
        "0,0\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n",
    )
    .expect("write");
    let error = Scene::load(&scene_with_profile(dir.path(), "p.csv"))
        .expect_err("passwd row")
        .to_string();
    assert!(
        error.contains("got 1 fields") && !error.contains("daemon"),
        "{error}"
    );
}

/// The scene and the field path at which a misspelt field is inserted, and
/// the names the error must offer.
struct Misspelt {
    /// The scene, `@` where `bogus_field: 1.0` goes.
    text: String,
    /// The path of the misspelt field.
    field: &'static str,
    /// Names the reason must list.
    expected: &'static [&'static str],
}

fn in_scene(inner: &str, field: &'static str, expected: &'static [&'static str]) -> Misspelt {
    Misspelt {
        text: inner.to_string(),
        field,
        expected,
    }
}

/// A worm with `entries` added, in a scene.
fn in_worm(entries: &str, field: &'static str, expected: &'static [&'static str]) -> Misspelt {
    let text = format!(
        "(name: \"m\", duration: 3.0, worms: [(name: \"w\", points: 3, mass: 1.0, rest_length: 1.0, {entries})])"
    );
    Misspelt {
        text,
        field,
        expected,
    }
}

/// Every struct and every struct variant of the scene schema.
fn misspelt_cases() -> Vec<Misspelt> {
    let sine = "Sine(mean: 1.0, amplitude: 0.1, period: 1.0, @)";
    let terrain =
        |inner: &str| format!("(name: \"m\", duration: 3.0, worms: [], terrain: ({inner}))");
    vec![
        in_scene(
            "(name: \"m\", duration: 3.0, worms: [], @)",
            "bogus_field",
            &["name", "duration", "worms", "output"],
        ),
        in_scene(
            "(name: \"m\", duration: 3.0, worms: [], physics: (dt: 0.001, @))",
            "physics.bogus_field",
            &["dt", "solver_iterations", "gravity", "one_world"],
        ),
        in_scene(
            "(name: \"m\", duration: 3.0, worms: [], output: (sample_every: 0.1, @))",
            "output.bogus_field",
            &["sample_every", "record"],
        ),
        in_scene(
            &terrain("@"),
            "terrain.bogus_field",
            &["shape", "ground", "patches"],
        ),
        in_scene(
            &terrain("shape: Slope(degrees: 5.0, @)"),
            "terrain.shape.bogus_field",
            &["degrees"],
        ),
        in_scene(
            &terrain("shape: Polyline(points: [(0.0, 0.0), (1.0, 0.0)], @)"),
            "terrain.shape.bogus_field",
            &["points"],
        ),
        in_scene(
            &terrain("shape: Function(expr: \"x\", from: 0.0, to: 1.0, @)"),
            "terrain.shape.bogus_field",
            &["expr", "from", "to"],
        ),
        in_scene(
            &terrain("shape: File(path: \"p.csv\", @)"),
            "terrain.shape.bogus_field",
            &["path"],
        ),
        in_scene(
            &terrain("ground: FiniteSpikes(strength: 50.3, @)"),
            "terrain.ground.bogus_field",
            &["strength"],
        ),
        in_scene(
            &terrain(
                "ground: Coulomb(static_backward: 1.0, static_forward: 1.0, backward: 1.0, forward: 1.0, @)",
            ),
            "terrain.ground.bogus_field",
            &["static_backward", "static_forward", "backward", "forward"],
        ),
        in_scene(
            &terrain("ground: Sticky(static_backward: 1.0, static_forward: 1.0, @)"),
            "terrain.ground.bogus_field",
            &["static_backward", "static_forward"],
        ),
        in_scene(
            &terrain("ground: Slidy(backward: 1.0, forward: 1.0, @)"),
            "terrain.ground.bogus_field",
            &["backward", "forward"],
        ),
        in_scene(
            &terrain("ground: Viscous(backward: 2.0, forward: 0.2, @)"),
            "terrain.ground.bogus_field",
            &["backward", "forward"],
        ),
        in_scene(
            &terrain("patches: [(from: 0.0, to: 1.0, ground: Spikes, @)]"),
            "terrain.patches[0].bogus_field",
            &["from", "to", "ground", "during"],
        ),
        in_scene(
            &terrain(
                "patches: [(from: 0.0, to: 1.0, ground: Slidy(backward: 1.0, forward: 1.0, @))]",
            ),
            "terrain.patches[0].ground.bogus_field",
            &["backward", "forward"],
        ),
        in_scene(
            &terrain(
                "patches: [(from: 0.0, to: 1.0, ground: Spikes, during: (from: 0.0, to: 1.0, @))]",
            ),
            "terrain.patches[0].during.bogus_field",
            &["from", "to"],
        ),
        in_worm(
            "@",
            "worms[0].bogus_field",
            &["name", "points", "spikes", "gait", "drive", "control"],
        ),
        in_worm(
            "spike_failures: [(point: 0, from: 0.0, to: 1.0, @)]",
            "worms[0].spike_failures[0].bogus_field",
            &["point", "from", "to"],
        ),
        in_worm(
            "load: Schedule(points: [(0.0, 1.0)], @)",
            "worms[0].load.bogus_field",
            &["points", "interpolate"],
        ),
        in_worm(
            "gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0, @)",
            "worms[0].gait.bogus_field",
            &[
                "resting",
                "first_mode",
                "wave",
                "amplitude",
                "period",
                "smoothness",
            ],
        ),
        in_worm(
            &format!("gait: Links([{sine}])"),
            "worms[0].gait[0].bogus_field",
            &["mean", "amplitude", "period", "delay", "phase", "power"],
        ),
        in_worm(
            "gait: Inchworm(amplitude: 0.1, omega: 1.0, @)",
            "worms[0].gait.bogus_field",
            &["amplitude", "omega"],
        ),
        in_worm(
            "gait: Soliton(amplitude: -0.1, wave_number: 1.0, omega: 1.0, @)",
            "worms[0].gait.bogus_field",
            &[
                "amplitude",
                "wave_number",
                "omega",
                "direction",
                "reflect",
                "profile",
            ],
        ),
        in_worm(
            "drive: Force(links: [Sine(mean: 1.0, amplitude: 0.1, period: 1.0)], @)",
            "worms[0].drive.bogus_field",
            &["links"],
        ),
        in_worm(
            &format!("drive: Force(links: [{sine}])"),
            "worms[0].drive.links[0].bogus_field",
            &["mean", "power"],
        ),
        in_worm(
            "drive: ViscoElastic(stiffness: 1.0, damping: 1.0, input: Mimic, @)",
            "worms[0].drive.bogus_field",
            &["stiffness", "damping", "input"],
        ),
        in_worm(
            "drive: ViscoElastic(stiffness: Schedule(points: [(0.0, 1.0)], @), damping: 1.0, input: Mimic)",
            "worms[0].drive.stiffness.bogus_field",
            &["points", "interpolate"],
        ),
        in_worm(
            "drive: ViscoElastic(stiffness: 1.0, damping: 1.0, input: Adaptive(adaptor: A1, gamma: 1.0, tolerance: 0.1, @))",
            "worms[0].drive.input.bogus_field",
            &[
                "adaptor",
                "gamma",
                "delta",
                "hold",
                "tolerance",
                "inner",
                "kappa",
                "gain",
            ],
        ),
        in_worm(
            &format!("drive: ViscoElastic(stiffness: 1.0, damping: 1.0, input: Links([{sine}]))"),
            "worms[0].drive.input[0].bogus_field",
            &["mean", "phase"],
        ),
        in_worm(
            "control: Hilly(gear_shift: true, brake: true, throttle: true, @)",
            "worms[0].control.bogus_field",
            &["gear_shift", "brake", "throttle", "throttle_floor"],
        ),
        in_worm(
            "control: GearSchedule([(at: 1.0, resting: 1, @)])",
            "worms[0].control[0].bogus_field",
            &["at", "resting", "first_mode"],
        ),
    ]
}

#[test]
fn a_misspelt_field_is_refused_in_every_struct_and_variant() {
    for case in misspelt_cases() {
        let text = case.text.replace('@', "bogus_field: 1.0");
        let (line, column, field, reason) = refusal(&text, Path::new("misspelt.ron"));
        assert_eq!(
            (line, column, field.as_str()),
            (
                place(&text, "bogus_field").0,
                place(&text, "bogus_field").1,
                case.field
            ),
            "{text}\n{reason}"
        );
        assert!(reason.contains("`bogus_field`"), "{text}\n{reason}");
        for name in case.expected {
            assert!(
                reason.contains(&format!("`{name}`")),
                "{text}: `{name}` not offered in: {reason}"
            );
        }
    }
}

#[test]
fn the_issues_misspellings_are_refused() {
    let cases = [
        (
            "control: Hilly(gear_shift: true, brake: true, throttle: true, throttle_flor: 0.25)",
            "throttle_flor",
        ),
        (
            "drag: 0.0, load: 0.0, spikes: All, gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0, smoothnes: D1)",
            "smoothnes",
        ),
    ];
    for (entries, misspelt) in cases {
        let case = in_worm(entries, "", &[]);
        let (_, _, field, reason) = refusal(&case.text, Path::new("misspelt.ron"));
        assert!(field.ends_with(misspelt), "{field}: {reason}");
    }
    for law in [
        "Viscous(backward: 2.0, forward: 0.2, bogus: 1.0)",
        "FiniteSpikes(strength: 50.3, strenght: 9.0)",
    ] {
        let text =
            format!("(name: \"m\", duration: 3.0, worms: [{WORM}], terrain: (ground: {law}))");
        let (_, _, field, reason) = refusal(&text, Path::new("misspelt.ron"));
        assert!(
            field.starts_with("terrain.ground."),
            "{law}: {field}: {reason}"
        );
    }
}

#[cfg(feature = "cli")]
#[test]
fn the_user_may_allow_profiles_outside_but_never_devices() {
    let dir = crate::support::tempdir().expect("temp dir");
    let inner = dir.path().join("scenes");
    std::fs::create_dir(&inner).expect("mkdir");
    std::fs::write(dir.path().join("shared.csv"), "x,y\n-10,0\n10,0\n").expect("write");
    let check = |path: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_vermis"))
            .arg("check")
            .arg(scene_with_profile(&inner, path))
            .env(vermis::scene::profile_file::ALLOW_OUTSIDE, "1")
            .output()
            .expect("vermis runs")
    };
    let allowed = check("../shared.csv");
    assert!(
        allowed.status.success(),
        "{}",
        String::from_utf8_lossy(&allowed.stderr)
    );
    let device = check("/dev/zero");
    assert_eq!(device.status.code(), Some(1));
    let error = String::from_utf8_lossy(&device.stderr);
    assert!(error.contains("not a regular file"), "{error}");
}
