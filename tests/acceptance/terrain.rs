//! The terrain layer: profiles by arc length (spec 02 §2.1) against
//! closed forms computed here, and the height formulas' notation.

use std::path::Path;

use vermis::scene::Scene;
use vermis::session::Session;
use vermis::terrain::{Formula, Profile};

/// Arc length of y = x + 0.95 sin x from 0 to `x` by composite Simpson on
/// √(1 + y'²) with the exact derivative: independent of the profile's chords.
fn example_2_36_arc(x: f64) -> f64 {
    let f = |u: f64| (1.0 + (1.0 + 0.95 * u.cos()).powi(2)).sqrt();
    crate::support::simpson(f, x, 20_000)
}

#[test]
fn a_polyline_is_parametrised_by_arc_length_from_x_zero() {
    let profile = Profile::polyline(&[(-3.0, 0.0), (0.0, 0.0), (4.0, 3.0), (10.0, 3.0)]).unwrap();
    assert_eq!(profile.ends(), (-3.0, 11.0));
    let on_slope = profile.at(2.5);
    assert!((on_slope.x - 2.0).abs() < 1e-12 && (on_slope.y - 1.5).abs() < 1e-12);
    assert!((on_slope.beta() - (0.75f64).atan()).abs() < 1e-12);
    // At a vertex the segment ahead holds.
    assert_eq!(profile.at(5.0).beta(), 0.0);
    assert_eq!(profile.curvature(2.5), 0.0);
    for s in [-2.0, 0.7, 5.0, 8.25] {
        let back = profile.arc_length_at(profile.at(s).x);
        assert!((back - s).abs() < 1e-12, "s = {s}: back {back}");
    }
}

#[test]
fn a_formula_profile_has_the_books_inclination_arc_length_and_curvature() {
    // Example 2.36's hill, spec 02 §2.4: sin β = y'/√(1 + y'²).
    let profile = Profile::function("x + 0.95*sin(x)", -10.0, 60.0).unwrap();
    for x in [-5.0, 0.0, 1.3, 3.0, 17.2, 40.0] {
        let s = profile.arc_length_at(x);
        let exact = example_2_36_arc(x);
        assert!(
            (s - exact).abs() < 1e-6 * (1.0 + exact.abs()),
            "x = {x}: s {s} vs {exact}"
        );
        let place = profile.at(s);
        assert!((place.x - x).abs() < 1e-9, "x = {x}: at(s).x = {}", place.x);
        let slope = 1.0 + 0.95 * x.cos();
        let sin_beta = slope / (1.0 + slope * slope).sqrt();
        assert!((place.sin_beta() - sin_beta).abs() < 1e-7, "x = {x}: sin β");
        let kappa = -0.95 * x.sin() / (1.0 + slope * slope).powf(1.5);
        assert!((profile.curvature(s) - kappa).abs() < 1e-4, "x = {x}: κ");
    }
}

#[test]
fn formulas_read_as_written_in_the_scene_contract() {
    let value = |text: &str, x: f64| Formula::parse(text).unwrap().at(x);
    assert_eq!(value("-(x^2)", 3.0), -9.0);
    assert_eq!(value("(-x)^2", 3.0), 9.0);
    assert_eq!(value("2^-x", 1.0), 0.5);
    assert_eq!(value("2*pi", 0.0), std::f64::consts::TAU);
    assert!((value("exp(-(x^2)/2)", 1.0) - (-0.5f64).exp()).abs() < 1e-15);
    assert!(
        (value("sqrt(abs(x)) + ln(2) - tan(x)/cos(x)", -4.0)
            - (2.0 + 2f64.ln() - (-4f64).tan() / (-4f64).cos()))
        .abs()
            < 1e-12
    );
    assert_eq!(value("1.5e-1*x", 2.0), 0.3);
    for bad in ["-x^2", "exp(-x^2)", "3*-2^x", "sin x", "y", "x $ 2", ""] {
        assert!(Formula::parse(bad).is_err(), "`{bad}` must be refused");
    }
}

/// A scene on `shape` with a four-point worm on ideal spikes.
fn bump_scene(shape: &str) -> String {
    format!(
        r#"(name: "bump", duration: 6.0, terrain: (shape: {shape}),
            worms: [(name: "w", points: 4, mass: 1.0, rest_length: 1.0, start: 3.0,
                     gait: Constructed(resting: 2, amplitude: 0.2, period: 1.0))])"#
    )
}

#[test]
fn a_csv_profile_runs_bit_for_bit_as_the_same_points_written_in_the_scene() {
    let rows = [
        ("-5.0", "0.0"),
        ("0.0", "0.0"),
        ("2.5", "0.125"),
        ("5.0", "0.375"),
        ("7.5", "0.5"),
        ("10.0", "0.4375"),
        ("30.0", "0.0"),
    ];
    let dir = std::env::temp_dir().join(format!("vermis-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv: String = rows
        .iter()
        .map(|(x, y)| format!("{x}, {y}  # surveyed\n"))
        .collect();
    std::fs::write(dir.join("bump.csv"), format!("# a bump\nx,y\n\n{csv}")).expect("csv");
    let scene_file = dir.join("bump.ron");
    std::fs::write(&scene_file, bump_scene(r#"File(path: "bump.csv")"#)).expect("scene");
    let literal: Vec<String> = rows.iter().map(|(x, y)| format!("({x}, {y})")).collect();
    let polyline = bump_scene(&format!("Polyline(points: [{}])", literal.join(", ")));

    let from_file = Scene::load(&scene_file).unwrap_or_else(|e| panic!("{e}"));
    let written = Scene::parse(&polyline, Path::new("bump.ron")).unwrap_or_else(|e| panic!("{e}"));
    let (mut a, mut b) = (
        Session::new(crate::support::valid(from_file)),
        Session::new(crate::support::valid(written)),
    );
    let mut steps = 0;
    while a.is_running() {
        a.advance();
        b.advance();
        assert_eq!(a.latest[0], b.latest[0], "step {steps}");
        steps += 1;
    }
    assert!(!b.is_running() && steps == 6000);
    std::fs::remove_dir_all(&dir).ok();
}
