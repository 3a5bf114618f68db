//! The real desktop app under Xvfb (software Vulkan, mesa's lavapipe): it runs
//! the N = 7 scene for 2.5 simulated seconds, saves the window through its own
//! `--screenshot` path, and the picture must show the worm, the panel and the
//! plots. `.ci/run` installs xvfb, xauth, mesa-vulkan-drivers and libvulkan1.

use std::path::Path;
use std::process::Command;

/// The 1280 × 720 screenshot as RGB rows.
struct Picture {
    width: usize,
    rgb: Vec<u8>,
}

impl Picture {
    fn load(path: &Path) -> Self {
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(path).expect("screenshot exists"),
        ));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut rgb = vec![0; reader.output_buffer_size().expect("size")];
        let info = reader.next_frame(&mut rgb).expect("pixels");
        assert_eq!(info.color_type, png::ColorType::Rgb, "RGB screenshot");
        rgb.truncate(info.buffer_size());
        Self {
            width: info.width as usize,
            rgb,
        }
    }

    /// Pixels in the rectangle [x0, x1) × [y0, y1) that satisfy `test`.
    fn count(
        &self,
        (x0, x1): (usize, usize),
        (y0, y1): (usize, usize),
        test: impl Fn([u8; 3]) -> bool,
    ) -> usize {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                let i = 3 * (y * self.width + x);
                n += usize::from(test([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]));
            }
        }
        n
    }
}

/// The app's window on `scene` after `after` simulated seconds.
fn screenshot(scene: &str, after: &str) -> Picture {
    let out = crate::support::tempdir().expect("temp dir");
    let shot = out.path().join("app.png");
    run_app(scene, after, &shot, &[]);
    Picture::load(&shot)
}

/// Runs the app on `scene` until `after`, saves its window to `shot`, with
/// more arguments `more`.
fn run_app(scene: &str, after: &str, shot: &Path, more: &[&str]) {
    let runtime = crate::support::tempdir().expect("runtime dir");
    let result = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", env!("CARGO_BIN_EXE_vermis"), "app", scene])
        .args(["--screenshot", shot.to_str().expect("utf-8"), "--after", after])
        .args(more)
        .env("XDG_RUNTIME_DIR", runtime.path())
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("xvfb-run must be installed (apt-get install xvfb xauth mesa-vulkan-drivers libvulkan1, as .ci/run does)");
    let log = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "the app failed:\n{log}");
}

#[test]
fn the_apps_export_writes_the_animation_vermis_run_writes() {
    let out = crate::support::tempdir().expect("temp dir");
    let (app, run) = (out.path().join("app"), out.path().join("run"));
    let folder = app.to_str().expect("utf-8");
    run_app(
        "scenes/gait_n7_a4.ron",
        "2.5",
        &out.path().join("shot.png"),
        &["--out", folder],
    );
    let gif = run.join("worm.gif");
    let result = Command::new(env!("CARGO_BIN_EXE_vermis"))
        .args(["run", "scenes/gait_n7_a4.ron", "--duration", "2.5"])
        .args(["--out", run.to_str().expect("utf-8")])
        .args(["--animate", gif.to_str().expect("utf-8")])
        .output()
        .expect("vermis runs");
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let exported = std::fs::read(app.join("app-animation.gif")).expect("the app's export");
    assert!(
        exported == std::fs::read(&gif).expect("the run's"),
        "the same file"
    );
    // The app stopped at 2.5 s exactly: its trajectory is the run's but
    // for the sample at 2.5, which a session records before its next step
    // (with the controllers' reading) or when the run ends.
    let csv = |dir: &Path, name: &str| std::fs::read_to_string(dir.join(name)).expect("csv");
    let (exported, ran) = (csv(&app, "app-trajectory.csv"), csv(&run, "trajectory.csv"));
    assert!(
        ran.starts_with(&exported),
        "the app's samples are the run's"
    );
    let last = &ran[exported.len()..];
    assert!(
        last.starts_with("2.5,") && last.lines().count() == 1,
        "{last}"
    );
}

#[test]
fn the_app_shows_worm_panel_and_plots_under_xvfb() {
    // t = 2.5 is mid-step (17.5 steps of T/7): resting and sliding points both show.
    let picture = screenshot("scenes/gait_n7_a4.ron", "2.5");
    assert_eq!(
        (picture.width, picture.rgb.len() / 3 / picture.width),
        (1280, 720)
    );
    let world = ((0, 950), (0, 470));
    let panel = ((950, 1280), (0, 470));
    let plots = ((0, 1280), (470, 720));
    // Resting points are green, sliding ones orange: both must be on screen.
    let green = picture.count(world.0, world.1, |[r, g, b]| g > 170 && r < 140 && b < 170);
    let orange = picture.count(world.0, world.1, |[r, g, b]| {
        r > 220 && (110..200).contains(&g) && b < 100
    });
    assert!(
        green > 40 && orange > 40,
        "worm points: {green} green, {orange} orange pixels"
    );
    // The panel's text and the plots' lines are light on dark backgrounds
    // (measured: ~3700 text pixels, ~20 000 plot pixels; the thresholds are half).
    let text = picture.count(panel.0, panel.1, |[r, g, b]| r.min(g).min(b) > 120);
    assert!(text > 1800, "panel text: {text} light pixels");
    let lines = picture.count(plots.0, plots.1, |[r, g, b]| r.max(g).max(b) > 150);
    assert!(
        lines > 10_000,
        "plot lines and labels: {lines} bright pixels"
    );
    // And the sky above the worm is empty: the counts above are not noise.
    let sky = picture.count((0, 950), (0, 120), |[r, g, b]| r.max(g).max(b) > 100);
    assert!(sky < 100, "the empty world view has {sky} bright pixels");
}

#[test]
fn the_panel_edits_the_adaptive_controller_and_refuses_what_a_file_would() {
    use vermis::app::panel::EditForm;
    let scene = vermis::scene::Scene::load(Path::new("scenes/adaptive/inchworm_a5.ron"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut form = EditForm::from_scene(&scene);
    let adaptive = form.adaptive.as_mut().expect("the controller's fields");
    assert_eq!(
        (adaptive.gamma, adaptive.tolerance, adaptive.inner),
        (500.0, 0.02, 0.02)
    );
    adaptive.gamma = 100.0;
    adaptive.inner = 0.015;
    let edited = form.apply_to(&scene).expect("a valid edit");
    let law = edited.worms[0].adaptive_law().expect("still adaptive");
    assert_eq!((law.gamma, law.inner, law.delta), (100.0, 0.015, 0.2));
    form.adaptive.as_mut().expect("fields").inner = 0.03;
    let refused = form.apply_to(&scene).expect_err("ε > λ");
    assert!(refused.contains("drive.input.inner"), "{refused}");
}

#[test]
fn the_app_plots_a_tracking_worm_with_its_tube_and_its_failures() {
    // The failing actuator at t = 34: the error plot (second column) shows
    // the λ line (light green) and the inner ε line, and the gain and
    // input plots mark the damper's end at t = 30 (orange-red).
    let picture = screenshot("scenes/adaptive/inchworm_failing_actuator.ron", "34");
    let column = |k: usize| (320 * k, 320 * (k + 1));
    let plots = (490, 720);
    let tube = picture.count(column(1), plots, |[r, g, b]| {
        g > 200 && (110..180).contains(&r) && (110..180).contains(&b)
    });
    // Measured: 167 tube pixels, 79–122 mark pixels per column; the
    // thresholds are half.
    assert!(tube > 80, "λ and ε lines: {tube} light-green pixels");
    for k in 1..4 {
        let marks = picture.count(column(k), plots, |[r, g, b]| {
            r > 230 && (90..150).contains(&g) && (60..120).contains(&b)
        });
        assert!(marks > 40, "column {k}: the t = 30 mark has {marks} pixels");
    }
}

/// Pixels of the panel's braking line (its colour, 120/180/255).
fn braking_text(picture: &Picture) -> usize {
    picture.count((950, 1280), (0, 470), |[r, g, b]| {
        b > 200 && (80..=170).contains(&r) && (140..=215).contains(&g)
    })
}

/// Pixels of the world view's brake ticks under the ground (120/179/255).
fn brake_ticks(picture: &Picture) -> usize {
    picture.count((0, 950), (0, 470), |[r, g, b]| {
        (105..=135).contains(&r) && (165..=195).contains(&g) && b > 235
    })
}

#[test]
fn the_panel_and_the_ground_show_hillys_gear_and_brake_under_xvfb() {
    // HILLY 2 braking down the slope in gear 2: the panel's braking line
    // (measured ~600 pixels) and the braked cycles' ticks on the ground
    // (~150) are there; on the HILLY 1 hill neither is.
    let braking = screenshot("scenes/hilly_2_descent.ron", "10");
    let (line, ticks) = (braking_text(&braking), brake_ticks(&braking));
    assert!(
        line > 300 && ticks > 70,
        "braking line {line}, ticks {ticks} pixels"
    );
    let climbing = screenshot("scenes/hilly_gear_shift_strong_spikes.ron", "20");
    assert_eq!((braking_text(&climbing), brake_ticks(&climbing)), (0, 0));
}

/// The windowed example of a user's own app (DefaultPlugins, the plugin,
/// scene assets and the debug drawing) after 2.5 simulated seconds.
fn debug_draw_screenshot() -> Picture {
    let out = crate::support::tempdir().expect("temp dir");
    let shot = out.path().join("debug_draw.png");
    let runtime = crate::support::tempdir().expect("runtime dir");
    // `cargo test` builds the examples beside the test binary's directory.
    let exe = std::env::current_exe().expect("test binary");
    let example = exe
        .parent()
        .and_then(Path::parent)
        .expect("target directory")
        .join("examples/debug_draw");
    let result = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(&example)
        .env("VERMIS_SCREENSHOT", &shot)
        .env("BEVY_ASSET_ROOT", env!("CARGO_MANIFEST_DIR"))
        .env("XDG_RUNTIME_DIR", runtime.path())
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("xvfb-run and the debug_draw example");
    let log = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "the example failed:\n{log}");
    Picture::load(&shot)
}

#[test]
fn the_debug_plugin_draws_modes_theory_and_terrain_in_a_users_window() {
    let picture = debug_draw_screenshot();
    let all = ((0, 1280), (0, 720));
    // t = 2.5: four points rest (green), three slide (orange).
    let green = picture.count(all.0, all.1, |[r, g, b]| g > 170 && r < 140 && b < 150);
    let orange = picture.count(all.0, all.1, |[r, g, b]| {
        r > 220 && (110..200).contains(&g) && b < 100
    });
    assert!(
        green > 100 && orange > 80,
        "resting {green} and sliding {orange} pixels"
    );
    // The terrain line runs across the whole window.
    let terrain = |[r, g, b]: [u8; 3]| {
        (120..175).contains(&r) && (110..165).contains(&g) && b < 130 && r > b + 20
    };
    let left = picture.count((0, 200), all.1, terrain);
    let right = picture.count((1080, 1280), all.1, terrain);
    assert!(
        left > 100 && right > 100,
        "terrain pixels {left} left, {right} right"
    );
    // The theory's ghost: a light grey line above the worm.
    let ghost = picture.count(all.0, (0, 380), |[r, g, b]| r > 150 && g > 150 && b > 150);
    assert!(ghost > 300, "ghost pixels {ghost}");
}

#[test]
fn the_app_opens_a_scene_on_a_csv_profile_without_an_error() {
    // The panel's error line (a profile read from the wrong folder, as the
    // app's scene watcher once did) makes a screenshot run exit 1.
    let out = crate::support::tempdir().expect("temp dir");
    let shot = out.path().join("bump.png");
    run_app("scenes/surveyed_bump.ron", "0.5", &shot, &[]);
    assert!(shot.exists());
}
