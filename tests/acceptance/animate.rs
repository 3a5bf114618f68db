//! `vermis run --animate`: the file is the same for the same run, has a
//! frame per 1/fps of simulated time, shows the modes the trajectory has
//! (resting green, sliding orange, as the app) and the theory's ghost, and
//! bad options are refused before the run.

use std::path::Path;
use std::process::Output;

use crate::support::vermis;

use crate::support::Edit;

/// The app's resting and sliding colours and the ghost over the
/// background, as 8-bit sRGB (the palette holds them exactly).
const RESTING: [u8; 3] = [77, 217, 115];
const SLIDING: [u8; 3] = [255, 153, 38];
const GHOST: [u8; 3] = [110, 112, 126];

/// Runs the N = 7 worm for `duration` into `dir` with an animation `file`.
fn animate(dir: &Path, file: &str, duration: &str, options: &[&str]) -> Output {
    let out = dir.to_str().expect("utf-8");
    let animation = dir.join(file);
    let mut args = vec!["run", "scenes/gait_n7_a4.ron", "--duration", duration];
    args.extend([
        "--out",
        out,
        "--animate",
        animation.to_str().expect("utf-8"),
    ]);
    args.extend(options);
    vermis(&args)
}

/// A GIF's frames as the viewer shows them (each frame's changed
/// rectangle composed over the last), and their delays.
struct Film {
    width: usize,
    frames: Vec<Vec<[u8; 3]>>,
    delays: Vec<u16>,
}

impl Film {
    fn load(path: &Path) -> Self {
        let file = std::fs::File::open(path).expect("the animation exists");
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options.read_info(file).expect("a GIF");
        let palette: Vec<[u8; 3]> = (decoder.global_palette().expect("one palette"))
            .chunks(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let (width, height) = (decoder.width() as usize, decoder.height() as usize);
        let mut shown = vec![[0u8; 3]; width * height];
        let (mut frames, mut delays) = (Vec::new(), Vec::new());
        while let Some(frame) = decoder.read_next_frame().expect("frames decode") {
            let (left, top, w) = (
                frame.left as usize,
                frame.top as usize,
                frame.width as usize,
            );
            for (k, &index) in frame.buffer.iter().enumerate() {
                if Some(index) != frame.transparent {
                    shown[(top + k / w) * width + left + k % w] = palette[index as usize];
                }
            }
            frames.push(shown.clone());
            delays.push(frame.delay);
        }
        Self {
            width,
            frames,
            delays,
        }
    }

    /// The pixels of frame `k` of exactly `colour`: how many, and their mean column.
    fn colour(&self, k: usize, colour: [u8; 3]) -> (usize, f64) {
        let columns: Vec<usize> = (self.frames[k].iter().enumerate())
            .filter(|&(_, &p)| p == colour)
            .map(|(i, _)| i % self.width)
            .collect();
        let mean = columns.iter().sum::<usize>() as f64 / columns.len().max(1) as f64;
        (columns.len(), mean)
    }
}

/// Rows of trajectory.csv: t, then each point's x and v.
fn trajectory(dir: &Path) -> Vec<(f64, Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).expect("trajectory.csv");
    text.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .map(|c| c.parse().expect("number"))
                .collect();
            (v[0], v[1..8].to_vec(), v[8..15].to_vec())
        })
        .collect()
}

#[test]
fn an_animation_has_a_frame_per_twenty_fifth_of_a_second_and_is_the_same_file_twice() {
    let dir = crate::support::tempdir().expect("temp dir");
    for file in ["a.gif", "b.gif"] {
        let result = animate(dir.path(), file, "2", &[]);
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
    }
    let read = |f: &str| std::fs::read(dir.path().join(f)).expect("written");
    assert!(
        read("a.gif") == read("b.gif"),
        "the same run gives the same bytes"
    );
    let film = Film::load(&dir.path().join("a.gif"));
    // t = 0, 0.04, …, 2.00 at 25 frames per second: 4 hundredths each.
    assert_eq!(film.frames.len(), 51);
    assert!(film.delays.iter().all(|&d| d == 4), "{:?}", film.delays);
    assert_eq!((film.width, film.frames[0].len() / film.width), (640, 360));
}

#[test]
fn frames_colour_the_modes_the_trajectory_has_and_show_the_ghost() {
    let dir = crate::support::tempdir().expect("temp dir");
    let result = animate(dir.path(), "worm.gif", "2", &[]);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let film = Film::load(&dir.path().join("worm.gif"));
    let rows = trajectory(dir.path());
    let mut compared = 0;
    for (k, _) in film.frames.iter().enumerate() {
        // Frame k shows the sample at t = k/25 (samples every 0.01 s).
        let (t, x, v) = &rows[4 * k];
        assert!((t - k as f64 * 0.04).abs() < 1e-9);
        // Sliding points move at ε l0 N / T = 0.7, resting ones not at all.
        let sliding: Vec<usize> = (0..7).filter(|&i| v[i].abs() > 1e-3).collect();
        let (green, green_x) = film.colour(k, RESTING);
        let (orange, orange_x) = film.colour(k, SLIDING);
        assert!(film.colour(k, GHOST).0 > 100, "frame {k}: the ghost");
        assert_eq!(green > 0, sliding.len() < 7, "frame {k}: resting points");
        assert_eq!(orange > 0, !sliding.is_empty(), "frame {k}: sliding points");
        if sliding.is_empty() || sliding.len() == 7 {
            continue;
        }
        // The sliding points lie ahead of the resting ones or behind them,
        // in the picture as in the trajectory.
        let mean = |points: &mut dyn Iterator<Item = usize>, n: usize| {
            points.map(|i| x[i]).sum::<f64>() / n as f64
        };
        let ahead = mean(&mut sliding.iter().copied(), sliding.len())
            > mean(
                &mut (0..7).filter(|i| !sliding.contains(i)),
                7 - sliding.len(),
            );
        assert_eq!(orange_x > green_x, ahead, "frame {k} at t = {t}");
        compared += 1;
    }
    assert!(compared > 20, "{compared} frames had both modes");
}

#[test]
fn an_apng_has_the_same_frames_at_the_frame_rate() {
    let dir = crate::support::tempdir().expect("temp dir");
    let result = animate(
        dir.path(),
        "worm.apng",
        "2",
        &["--fps", "5", "--size", "320x180"],
    );
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let file = std::fs::File::open(dir.path().join("worm.apng")).expect("written");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a PNG");
    let info = reader.info();
    assert_eq!((info.width, info.height), (320, 180));
    let control = info.animation_control.expect("animated");
    assert_eq!((control.num_frames, control.num_plays), (11, 0));
    let mut pixels = vec![0; reader.output_buffer_size().expect("size")];
    for _ in 0..11 {
        reader.next_frame(&mut pixels).expect("a frame");
        let frame = reader.info().frame_control.expect("frame control");
        assert_eq!((frame.delay_num, frame.delay_den), (1, 5));
    }
}

#[test]
fn bad_animation_options_are_refused_before_the_run() {
    let dir = crate::support::tempdir().expect("temp dir");
    let cases: [(&str, &[&str], &str); 5] = [
        (
            "worm.mp4",
            &[],
            "an animation is written as .gif, .apng or .png",
        ),
        (
            "worm.gif",
            &["--fps", "0"],
            "--fps 0: frames per second must be a whole number from 1 to 100",
        ),
        (
            "worm.gif",
            &["--size", "640"],
            "`640` is not WIDTHxHEIGHT in pixels",
        ),
        (
            "worm.gif",
            &["--size", "8x8"],
            "--size 8x8: width and height must be from 16 to 4096 pixels",
        ),
        // Samples every 0.01 s: 100 frames per second at most in real time.
        (
            "worm.gif",
            &["--fps", "100", "--speed", "0.5"],
            "the run samples every 0.0100 s",
        ),
    ];
    for (file, options, reason) in cases {
        let result = animate(dir.path(), file, "2", options);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert!(
            !result.status.success() && stderr.contains(reason),
            "{options:?}: {stderr}"
        );
        assert!(
            !dir.path().join("report.json").exists(),
            "{options:?}: refused before the run"
        );
    }
}

#[test]
fn a_run_that_keeps_no_samples_cannot_be_animated() {
    let dir = crate::support::tempdir().expect("temp dir");
    let text = std::fs::read_to_string("scenes/gait_n7_a4.ron").expect("scene");
    let summary = text.edit(
        "output: (sample_every: 0.01)",
        "output: (sample_every: 0.01, record: Summary)",
    );
    let scene = dir.path().join("summary.ron");
    std::fs::write(&scene, summary).expect("written");
    let gif = dir.path().join("worm.gif");
    let result = vermis(&[
        "run",
        scene.to_str().expect("utf-8"),
        "--animate",
        gif.to_str().expect("utf-8"),
    ]);
    assert_eq!(result.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&result.stderr).contains("the run kept no samples"));
}
