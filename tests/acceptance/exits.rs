//! Failures the command and the windowed example must report with a clear
//! line and a non-zero exit, checked before the work: no display, a
//! screenshot that cannot be written as a PNG, an animation into a missing
//! folder, the example without its scene.

use std::path::Path;
use std::process::{Command, Output};

/// The variables a window system is found by.
const DISPLAY_VARIABLES: [&str; 3] = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"];

/// `vermis` with `args` on a machine without a display (a backtrace asked
/// for, so that a panic would show it).
fn without_display(args: &[&str], display: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_vermis"));
    command.args(args).env("RUST_BACKTRACE", "1");
    for name in DISPLAY_VARIABLES {
        command.env_remove(name);
    }
    if let Some(display) = display {
        command.env("DISPLAY", display);
    }
    command.output().expect("vermis runs")
}

/// Asserts exit code 1 and one line on stderr that contains every `part`;
/// the line.
fn one_line_error(output: &Output, parts: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for part in parts {
        assert!(stderr.contains(part), "`{part}` in: {stderr}");
    }
    stderr
}

#[test]
fn without_a_display_the_app_says_what_to_do_in_one_line_and_exits_1() {
    for args in [&[][..], &["app"], &["app", "scenes/gait_n3_a1.ron"]] {
        let output = without_display(args, None);
        one_line_error(
            &output,
            &["no display", "vermis run SCENE", "xvfb-run -a vermis app"],
        );
    }
    // With only a Wayland display, this X11 build says what it lacks.
    let mut wayland = Command::new(env!("CARGO_BIN_EXE_vermis"));
    for name in DISPLAY_VARIABLES {
        wayland.env_remove(name);
    }
    let output = wayland
        .arg("app")
        .env("WAYLAND_DISPLAY", "wayland-0")
        .output()
        .expect("vermis runs");
    one_line_error(&output, &["DISPLAY is not set", "X11", "vermis run SCENE"]);
}

#[test]
fn a_display_that_does_not_answer_is_the_same_one_line_error() {
    // No X server listens on display 987 (its socket /tmp/.X11-unix/X987).
    assert!(!Path::new("/tmp/.X11-unix/X987").exists());
    let output = without_display(&["app"], Some(":987"));
    one_line_error(&output, &["`:987` did not open", "xvfb-run -a vermis app"]);
}

#[test]
fn a_bad_input_is_reported_before_the_missing_display() {
    let output = without_display(&["app", "scenes/no_such_scene.ron"], None);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no_such_scene.ron"), "{stderr}");
    assert!(!stderr.contains("display"), "the scene first: {stderr}");
}

#[test]
fn a_screenshot_that_is_no_png_or_cannot_be_written_is_refused_before_the_window() {
    let dir = crate::support::tempdir().expect("temp dir");
    let jpg = dir.path().join("shot.jpg");
    let missing = dir.path().join("missing/shot.png");
    let folder = dir.path().join("a_folder.png");
    std::fs::create_dir(&folder).expect("a folder");
    let cases = [
        (jpg.as_path(), "is saved as a .png"),
        (missing.as_path(), "does not exist"),
        (folder.as_path(), "a_folder.png"),
    ];
    for (shot, why) in cases {
        let path = shot.to_str().expect("utf-8");
        // Without a display: the file is checked first.
        let output = without_display(&["app", "--screenshot", path], None);
        one_line_error(&output, &["--screenshot", why]);
    }
    assert!(!jpg.exists(), "no empty file left behind");
    assert!(folder.is_dir() && !missing.exists());
}

#[test]
fn an_animation_into_a_missing_folder_is_refused_before_the_run() {
    let dir = crate::support::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let gif = dir.path().join("missing/worm.gif");
    let output = crate::support::vermis(&[
        "run",
        "scenes/gait_n7_a4.ron",
        "--out",
        out.to_str().expect("utf-8"),
        "--animate",
        gif.to_str().expect("utf-8"),
    ]);
    let line = one_line_error(&output, &["worm.gif", "missing", "does not exist"]);
    assert!(
        !out.join("report.json").exists(),
        "refused before the run: {line}"
    );
}

#[test]
fn the_debug_draw_example_without_its_scene_exits_with_an_error() {
    // `cargo test` builds the examples beside the test binary's directory;
    // run as a binary, Bevy's asset root is the executable's folder.
    let exe = std::env::current_exe().expect("test binary");
    let example = (exe.parent().and_then(Path::parent))
        .expect("target directory")
        .join("examples/debug_draw");
    let output = Command::new(&example)
        .env_remove("BEVY_ASSET_ROOT")
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .expect("the debug_draw example");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    assert!(
        stderr.contains("scenes/gait_n7_a4.ron not found") && stderr.contains("BEVY_ASSET_ROOT"),
        "{stderr}"
    );
}
