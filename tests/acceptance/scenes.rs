//! Scene files: every shipped scene loads and runs to its theory; malformed
//! files are refused with file, line, column, field and reason.

use std::path::Path;

use vermis::scene::locate::{FieldIndex, line_column};
use vermis::scene::{Scene, SceneError};
use vermis::session::Session;

use crate::support::shipped_scenes;

/// The relative speed error each curved or dynamic shipped scene is held
/// to (straight kinematic ones: [`crate::support::KINEMATIC_TOLERANCE`]),
/// at most 3× what it measured (the comment); a first-order error in dt
/// under dynamic drives and skidding, round-off on the exact ones.
const BOUNDS: [(&str, f64); 34] = [
    ("appendix_e_program_1", 5.8e-4),           // 1.93e-04
    ("example_2_7", 1.3e-3),                    // 4.35e-04
    ("example_2_35", 7.7e-6),                   // 2.66e-06
    ("example_2_36", 1.0e-5),                   // 3.41e-06
    ("example_2_37", 1.9e-6),                   // 6.86e-07
    ("example_2_39", 1.2e-7),                   // 4.27e-08
    ("fig_2_16_drag_1", 1.5e-4),                // 5.15e-05
    ("fig_2_16_drag_10", 7.8e-4),               // 2.60e-04
    ("fig_2_16_drag_2pi", 8.5e-4),              // 2.86e-04
    ("fig_2_16_drag_pi", 6.4e-4),               // 2.16e-04
    ("fig_2_17_downhill", 4.4e-5),              // 1.48e-05
    ("force_n3", 1.9e-5),                       // 6.58e-06
    ("force_n3_drag", 5.7e-4),                  // 1.99e-04
    ("gait_n7_a4_skidding", 2.3e-4),            // 7.95e-05
    ("hill_2_36_gentle", 9.0e-7),               // 3.11e-07
    ("hilly_2_descent", 1.5e-13),               // 5.30e-14
    ("hilly_2_over_a_crest", 9.3e-9),           // 3.22e-09
    ("hilly_2_throttle", 1.3e-8),               // 4.62e-09
    ("hilly_gear_shift_gentle", 2.7e-8),        // 9.35e-09
    ("hilly_gear_shift_strong_spikes", 2.6e-8), // 9.29e-09
    ("inchworm_couly", 5e-3),                   // 1.81e-03
    ("inchworm_mimic", 4.0e-3),                 // 1.38e-03
    ("inchworm_mimic_skidding", 4.2e-3),        // 1.46e-03
    ("inchworm_slidy", 1.2e-3),                 // 4.29e-04
    ("inchworm_spikes_sliding", 5e-3),          // 1.78e-03
    ("inchworm_sticky", 5e-3),                  // 3.37e-03
    ("inchworm_sticky_catastrophe", 3.5e-3),    // 1.21e-03
    ("incline_polyline_n7_a4", 3.4e-8),         // 1.18e-08
    ("patches", 5.3e-10),                       // 1.86e-10
    ("stoky_n1", 1.7e-4),                       // 5.94e-05
    ("stoky_example_3_17", 1.5e-4),             // 5.15e-05
    ("stoky_n2", 1.2e-4),                       // 4.23e-05
    ("surveyed_bump", 1.2e-4),                  // 4.36e-05
    ("two_point_skidding", 2.1e-5),             // 7.51e-06
];

/// The bound of scene `file` from [`BOUNDS`].
fn bound(file: &Path) -> f64 {
    let stem = file
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    match BOUNDS.iter().find(|(name, _)| *name == stem) {
        Some(&(_, bound)) => bound,
        None => panic!(
            "{}: no bound; measure the scene and add it to BOUNDS",
            file.display()
        ),
    }
}

#[test]
fn every_shipped_scene_loads_and_matches_its_theory() {
    let files = shipped_scenes();
    assert!(files.len() >= 15, "scenes/ lost files: {files:?}");
    let mut fingerprints = std::collections::BTreeMap::new();
    for file in files {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let curved = scene.terrain.shape.straight_inclination().is_none();
        let kinematic = scene.worms[0].drive == vermis::scene::Drive::Kinematic;
        let mut session = Session::new(crate::support::valid(scene));
        session
            .run_to_end()
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let fingerprint = crate::golden::fingerprint(&session);
        fingerprints.insert(file.display().to_string(), fingerprint);
        let periods: Vec<f64> = session
            .scene
            .worms
            .iter()
            .map(|s| vermis::theory::LinkProgram::period(&s.gait()))
            .collect();
        let reports = session.report(1.0).worms;
        crate::dynamic::assert_the_power_balance_closes(&file, (!curved, kinematic), &reports[0]);
        for (w, period) in reports.into_iter().zip(periods) {
            if w.theory.spikes_hold == Some(false) {
                // Spikes too weak for the gait: the theory of ideal spikes no
                // longer applies, the report must say so.
                assert!(w.sim.overload_fraction > 0.0, "{}", file.display());
                continue;
            }
            let tolerance = if curved || !w.theory.model.ends_with("-kinematic") {
                bound(&file)
            } else {
                crate::support::KINEMATIC_TOLERANCE
            };
            eprintln!(
                "{}: relative error {:.2e}",
                file.display(),
                w.relative_error
            );
            assert!(
                w.relative_error <= tolerance,
                "{}: {} vs {} (relative error {:.2e} > {tolerance:.1e})",
                file.display(),
                w.sim.mean_speed,
                w.theory.mean_speed,
                w.relative_error
            );
            let on_spikes =
                w.theory.model.starts_with("spiky") || w.theory.model.starts_with("finite-spikes");
            let travel = w.theory.mean_speed.abs() * period;
            let allowed = crate::support::BACKSLIP_ALLOWANCE * travel;
            assert!(
                !on_spikes || w.sim.max_backslip <= allowed,
                "{}: backslip {} in a period's travel of {travel}",
                file.display(),
                w.sim.max_backslip
            );
        }
    }
    crate::golden::check("scenes", fingerprints);
}

/// (file, line, column, field, words the reason must contain).
const MALFORMED: [(&str, usize, usize, &str, &str); 96] = [
    (
        "failure_of_missing_point",
        12,
        27,
        "worms[0].spike_failures[0].point",
        "point 3 has no spike to break",
    ),
    (
        "failure_without_spike",
        13,
        27,
        "worms[0].spike_failures[0].point",
        "only points with a spike",
    ),
    (
        "failure_ends_before_start",
        12,
        49,
        "worms[0].spike_failures[0].to",
        "must be greater than from = 25, got 15",
    ),
    (
        "failure_on_kinematic",
        12,
        26,
        "worms[0].spike_failures[0]",
        "spike failures need a dynamic drive",
    ),
    (
        "patch_window_reversed",
        4,
        68,
        "terrain.patches[0].during.to",
        "must be greater than from = 30, got 15",
    ),
    (
        "first_mode_twice",
        10,
        43,
        "worms[0].gait.first_mode[1]",
        "point 1 is listed twice",
    ),
    (
        "first_mode_size",
        10,
        39,
        "worms[0].gait.first_mode",
        "has 1 entries but resting is 2",
    ),
    (
        "load_schedule_on_kinematic",
        9,
        9,
        "worms[0].load",
        "a load Schedule needs a dynamic drive",
    ),
    (
        "adaptive_tolerance_zero",
        11,
        127,
        "worms[0].drive.input.tolerance",
        "must be positive",
    ),
    (
        "adaptive_inner_wider",
        11,
        144,
        "worms[0].drive.input.inner",
        "must not be wider than the tolerance",
    ),
    (
        "adaptive_gamma_negative",
        11,
        90,
        "worms[0].drive.input.gamma",
        "must be positive",
    ),
    (
        "adaptive_without_gait",
        4,
        13,
        "worms[0].gait",
        "an Adaptive input needs a gait",
    ),
    (
        "adaptive_on_kinematic",
        11,
        25,
        "worms[0].drive",
        "a Kinematic drive takes no fields",
    ),
    (
        "adaptive_unknown_adaptor",
        11,
        86,
        "worms[0].drive.input.adaptor",
        "Unexpected variant named `A6`",
    ),
    (
        "schedule_not_increasing",
        11,
        84,
        "worms[0].drive.stiffness.points[2].t",
        "a Schedule's times must increase: 5 follows 10",
    ),
    (
        "schedule_negative_value",
        11,
        86,
        "worms[0].drive.damping.points[1].value",
        "must not be negative",
    ),
    (
        "schedule_empty",
        11,
        49,
        "worms[0].drive.stiffness.points",
        "at least one (t, value) point",
    ),
    (
        "negative_friction",
        4,
        74,
        "terrain.ground.backward",
        "must not be negative",
    ),
    (
        "patch_reversed",
        6,
        31,
        "terrain.patches[0].to",
        "greater than from = 4",
    ),
    (
        "infinite_forward_stiction",
        4,
        52,
        "terrain.ground.static_forward",
        "must be a finite number of magnitude at most 1e12, got inf",
    ),
    (
        "mimic_three_points",
        12,
        61,
        "worms[0].drive.input",
        "needs points: 2, got 3",
    ),
    ("force_with_gait", 11, 9, "worms[0].gait", "takes no gait"),
    (
        "kinematic_without_gait",
        4,
        13,
        "worms[0].gait",
        "needs a gait",
    ),
    (
        "negative_strength",
        4,
        36,
        "terrain.ground.strength",
        "must be positive",
    ),
    (
        "inchworm_amplitude",
        11,
        24,
        "worms[0].gait.amplitude",
        "below 0.5",
    ),
    (
        "unknown_field",
        8,
        9,
        "worms[0].masss",
        "Unexpected field named `masss`",
    ),
    ("wrong_type", 8, 14, "worms[0].mass", "Expected float"),
    ("missing_field", 11, 5, "mass", "missing field named `mass`"),
    ("unknown_variant", 11, 15, "worms[0].gait", "`Constructd`"),
    ("missing_comma", 11, 9, "worms[0].gait", "Expected comma"),
    (
        "too_few_points",
        7,
        9,
        "worms[0].points",
        "at least 2 points",
    ),
    (
        "resting_equals_points",
        11,
        27,
        "worms[0].gait.resting",
        "between 1 and points − 1 = 3",
    ),
    ("resting_zero", 11, 27, "worms[0].gait.resting", "got 0"),
    ("negative_mass", 8, 9, "worms[0].mass", "must be positive"),
    (
        "negative_period",
        11,
        55,
        "worms[0].gait.period",
        "must be positive",
    ),
    (
        "amplitude_too_large",
        11,
        39,
        "worms[0].gait.amplitude",
        "strictly between 0 and 1",
    ),
    ("negative_dt", 4, 15, "physics.dt", "must be positive"),
    (
        "negative_drag",
        11,
        9,
        "worms[0].drag",
        "must not be negative",
    ),
    (
        "spike_out_of_range",
        11,
        31,
        "worms[0].spikes[2]",
        "point 9 does not exist",
    ),
    (
        "loads_wrong_length",
        10,
        9,
        "worms[0].load",
        "one value per point (4), got 3",
    ),
    ("duration_too_short", 3, 5, "duration", "at least 2"),
    (
        "steep_slope",
        5,
        28,
        "terrain.shape.degrees",
        "between -90 and 90",
    ),
    (
        "link_length_not_positive",
        11,
        29,
        "worms[0].gait[1].amplitude",
        "as short as -0.25",
    ),
    (
        "coulomb_nan",
        4,
        53,
        "terrain.ground.static_forward",
        "got NaN",
    ),
    (
        "drag_huge",
        11,
        9,
        "worms[0].drag",
        "at most 1e12, got 1e300",
    ),
    (
        "dt_tiny",
        4,
        15,
        "physics.dt",
        "between 1e-9 and 1e12, got 1e-12",
    ),
    (
        "gait_step_shorter_than_dt",
        12,
        55,
        "worms[0].gait.period",
        "gait step T/N 0.001 is shorter than 2 steps",
    ),
    (
        "inchworm_omega_huge",
        12,
        41,
        "worms[0].gait.omega",
        "shorter than 10 steps of dt = 0.001",
    ),
    ("infinite_gravity", 4, 26, "physics.gravity", "got inf"),
    ("infinite_load", 10, 9, "worms[0].load", "got inf"),
    ("nan_mass", 8, 9, "worms[0].mass", "got NaN"),
    ("nan_start", 11, 9, "worms[0].start", "got NaN"),
    (
        "power_too_large",
        12,
        67,
        "worms[0].gait[0].power",
        "between 1 and 64",
    ),
    ("rest_length_huge", 9, 9, "worms[0].rest_length", "got 1e20"),
    (
        "sine_period_shorter_than_dt",
        12,
        54,
        "worms[0].gait[0].period",
        "the period 0.005 is shorter than 10 steps",
    ),
    (
        "solver_iterations_huge",
        4,
        26,
        "physics.solver_iterations",
        "between 1 and 256",
    ),
    (
        "stiffness_infinite",
        10,
        29,
        "worms[0].drive.stiffness",
        "got inf",
    ),
    ("too_many_periods", 3, 5, "duration", "2.000e5 periods"),
    (
        "soliton_amplitude_one",
        11,
        23,
        "worms[0].gait.amplitude",
        "|ε̂| < 1: the strain ε must stay in (−1, 1)",
    ),
    (
        "soliton_amplitude_nan",
        11,
        23,
        "worms[0].gait.amplitude",
        "got NaN",
    ),
    (
        "soliton_omega_zero",
        11,
        61,
        "worms[0].gait.omega",
        "must be positive",
    ),
    (
        "soliton_omega_negative",
        11,
        61,
        "worms[0].gait.omega",
        "got -3.1416",
    ),
    (
        "soliton_omega_huge",
        11,
        61,
        "worms[0].gait.omega",
        "the crest's passage π/ω 9.99997661570",
    ),
    (
        "soliton_wave_number_zero",
        11,
        41,
        "worms[0].gait.wave_number",
        "must be positive",
    ),
    (
        "soliton_one_point",
        6,
        9,
        "worms[0].points",
        "at least 2 points, got 1",
    ),
    (
        "soliton_unknown_profile",
        11,
        85,
        "worms[0].gait.profile",
        "expected either `SinSquared` or `Quartic`",
    ),
    (
        "too_many_points",
        7,
        9,
        "worms[0].points",
        "at most 1000 points per worm",
    ),
    (
        "too_many_points_in_all",
        5,
        5,
        "worms",
        "at most 20000 points in all worms of one world",
    ),
    (
        "too_many_samples",
        14,
        14,
        "output.sample_every",
        "exceed the 1e7 values",
    ),
    (
        "too_many_steps",
        3,
        5,
        "duration",
        "1.000e10 steps, more than the 1e8",
    ),
    // Terrains (issue 11): formulas, polylines, worms off the profile.
    (
        "formula_syntax",
        5,
        31,
        "terrain.shape.expr",
        "syntax error: a binary operator",
    ),
    (
        "formula_unknown_function",
        5,
        31,
        "terrain.shape.expr",
        "character 9 of the formula: unknown name `sinh`",
    ),
    (
        "formula_unbalanced",
        5,
        31,
        "terrain.shape.expr",
        "parentheses mismatch",
    ),
    (
        "formula_not_finite",
        5,
        31,
        "terrain.shape.expr",
        "h(x) is not finite at x = -5",
    ),
    (
        "formula_minus_power",
        5,
        31,
        "terrain.shape.expr",
        "minus sign in front of a power",
    ),
    (
        "formula_empty_range",
        5,
        58,
        "terrain.shape.to",
        "must be greater than `from` = 30",
    ),
    (
        "formula_too_steep",
        5,
        31,
        "terrain.shape.expr",
        "85.04° steep at x = 14.77",
    ),
    (
        "polyline_nan",
        5,
        53,
        "terrain.shape.points[1]",
        "point 1 is not finite: (0, NaN)",
    ),
    (
        "polyline_overhang",
        5,
        66,
        "terrain.shape.points[2]",
        "an overhang",
    ),
    (
        "polyline_vertical",
        5,
        66,
        "terrain.shape.points[2]",
        "a vertical wall (90°)",
    ),
    (
        "polyline_too_steep",
        5,
        66,
        "terrain.shape.points[2]",
        "86.42° steep at x = 10.5",
    ),
    (
        "polyline_one_point",
        5,
        31,
        "terrain.shape.points",
        "at least two points, got 1",
    ),
    (
        "worm_beyond_terrain",
        11,
        9,
        "worms[0].start",
        "head at s = 40, tail at s = 37.0000, but the profile runs from s = -5.0183 to 30.1100",
    ),
    (
        "control_without_finite_spikes",
        12,
        9,
        "worms[0].control",
        "Hilly needs spikes of finite strength",
    ),
    (
        "control_without_constructed_gait",
        12,
        9,
        "worms[0].control",
        "needs `gait: Constructed(..)`",
    ),
    (
        "gear_schedule_not_increasing",
        12,
        56,
        "worms[0].control[1].at",
        "times must increase: 3 follows 5",
    ),
    (
        "gear_schedule_bad_gear",
        12,
        42,
        "worms[0].control[0].resting",
        "between 1 and points − 1 = 3, got 4",
    ),
    (
        "hilly_throttle_floor",
        12,
        58,
        "worms[0].control.throttle_floor",
        "a share of the gait's ε in [0, 0.8)",
    ),
    (
        "csv_overhang",
        5,
        21,
        "terrain.shape.path",
        "overhang.csv line 5: point 3 at x = 5.5 lies behind the one before it",
    ),
    (
        "csv_not_a_number",
        5,
        21,
        "terrain.shape.path",
        "not_a_number.csv line 4: `abc` is not a number",
    ),
    (
        "csv_three_columns",
        5,
        21,
        "terrain.shape.path",
        "three_columns.csv line 2: a row is `x,y`, two numbers; got 3 fields",
    ),
    (
        "csv_missing",
        5,
        21,
        "terrain.shape.path",
        "cannot read the profile",
    ),
    (
        "start_too_far",
        9,
        9,
        "worms[0].start",
        "1e12 is more than 1e6 rest lengths (1) from the origin",
    ),
    (
        "csv_too_wide",
        5,
        21,
        "terrain.shape.path",
        "too_wide.csv line 2: -1e12 is more than 1e6 rest lengths (1) from the origin",
    ),
    (
        "function_too_long",
        5,
        52,
        "terrain.shape.to",
        "may be at most 1310.72 long",
    ),
    (
        "worm_tail_off_terrain",
        11,
        9,
        "worms[0].start",
        "tail at s = -1.5000, but the profile runs from s = -1.0050",
    ),
];

#[test]
fn malformed_scenes_name_file_line_column_field_and_reason() {
    let dir = Path::new("tests/scenes/malformed");
    let on_disk = (std::fs::read_dir(dir).expect("malformed dir"))
        .filter(|entry| entry.as_ref().is_ok_and(|e| e.path().is_file()))
        .count();
    assert_eq!(
        on_disk,
        MALFORMED.len(),
        "every malformed file has an expectation"
    );
    for (name, line, column, field, reason) in MALFORMED {
        let file = dir.join(format!("{name}.ron"));
        match Scene::load(&file) {
            Err(SceneError::Invalid {
                file: f,
                line: l,
                column: c,
                field: fd,
                reason: r,
            }) => {
                assert_eq!(
                    (f.as_path(), l, c, fd.as_str()),
                    (file.as_path(), line, column, field),
                    "{name}: {r}"
                );
                assert!(r.contains(reason), "{name}: reason `{r}` lacks `{reason}`");
            }
            other => panic!("{name}: expected an Invalid error, got {other:?}"),
        }
    }
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let error = Scene::load(Path::new("scenes/no_such_scene.ron")).expect_err("no file");
    assert!(
        error
            .to_string()
            .starts_with("scenes/no_such_scene.ron: cannot read"),
        "{error}"
    );
}

#[test]
fn field_locator_follows_nesting_and_ignores_comments_and_strings() {
    let text = "(\n  name: \"a (b: [c\", // worms: [(\n  worms: [(x: 1), /* (y: */ (\n    points: 3, gait: Links([Sine(mean: 1)]))],\n)";
    let index = FieldIndex::new(text);
    let at = |path: &str| index.find(path).map(|o| line_column(text, o));
    assert_eq!(at("name"), Some((2, 3)));
    assert_eq!(at("worms[0].x"), Some((3, 12)));
    assert_eq!(at("worms[1].points"), Some((4, 5)));
    assert_eq!(at("worms[1].gait[0].mean"), Some((4, 34)));
    assert_eq!(at("worms[1].y"), None, "inside a comment");
    assert_eq!(at("b"), None, "inside a string");
}

#[test]
fn solver_iterations_is_a_plain_number_with_a_dt_dependent_default() {
    let scene = |physics: &str| {
        let text = format!(
            "(name: \"s\", duration: 3.0, physics: {physics}, worms: [(name: \"w\", points: 2, mass: 1.0,
              rest_length: 1.0, gait: Constructed(resting: 1, amplitude: 0.1, period: 1.0))])"
        );
        Scene::parse(&text, Path::new("inline.ron"))
    };
    let iterations = |physics: &str| {
        scene(physics)
            .map(|s| s.physics.pgs_iterations())
            .map_err(|e| e.to_string())
    };
    assert_eq!(
        iterations("(solver_iterations: 8)"),
        Ok(8),
        "the contract's spelling"
    );
    assert_eq!(iterations("(dt: 0.001)"), Ok(16));
    assert_eq!(iterations("(dt: 0.0166667)"), Ok(32));
    let zero = iterations("(solver_iterations: 0)").expect_err("zero iterations");
    assert!(
        zero.contains("physics.solver_iterations: must be between 1 and 256"),
        "{zero}"
    );
}

#[test]
fn only_validation_makes_a_scene_that_runs() {
    // A scene changed in code must pass validation again before a Session
    // or a Simulation takes it: a short Loads list used to index out of
    // bounds in the drive.
    let mut scene = Scene::load(Path::new("scenes/gait_n7_a4.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
        .into_scene();
    scene.worms[0].load = vermis::scene::Load::Loads(vec![1.0, 2.0]);
    let issue = scene
        .clone()
        .validated()
        .expect_err("two loads for seven points");
    assert_eq!(issue.field, "worms[0].load", "{issue}");
    scene.worms[0].load = vermis::scene::Load::Loads(vec![19.792; 7]);
    let valid = scene.validated().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(valid.worms[0].points, 7, "a valid scene reads as its scene");
}
