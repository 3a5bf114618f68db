//! Names that leave the scene (the output folder, the plot files, CSV
//! headers, the terminal): an empty or blank name, a control character and
//! two worms with the same file name are refused where they are written;
//! a name without ASCII letters or digits still gets a folder of its own.

use std::path::Path;

use vermis::checksum::fnv1a64;
use vermis::scene::Scene;
use vermis::scene::names::{plot_file, slug};

/// One worm per line (line 4 + k, its `name` key at column 10), named NAME.
const WORM: &str = "(name: \"NAME\", points: 2, mass: 1.0, rest_length: 1.0, load: 5.0, gait: Links([Sine(mean: 1.25, amplitude: 0.25, period: 1.0, phase: -1.5707963267948966)]))";

/// A scene named `name` (line 2, column 5) with a two-point worm per name.
fn scene(name: &str, worms: &[&str]) -> String {
    let worms: Vec<String> = worms.iter().map(|w| WORM.replace("NAME", w)).collect();
    format!(
        "(\n    name: \"{name}\",\n    duration: 2.0,\n    worms: [\n        {},\n    ],\n)\n",
        worms.join(",\n        ")
    )
}

/// The located error of `text`: field, line, column and reason.
fn refused(text: &str) -> (String, usize, usize, String) {
    let (line, column, field, reason) = crate::support::refusal(text, Path::new("names.ron"));
    (field, line, column, reason)
}

#[test]
fn two_worms_whose_plot_files_would_collide_are_refused_at_the_second_name() {
    for (first, second, file) in [
        ("wö", "wä", "trajectory-w.png"),
        ("A", "a", "trajectory-a.png"),
        ("Worm 1", "worm-1", "trajectory-worm-1.png"),
    ] {
        assert_eq!(
            (plot_file(first), plot_file(second)),
            (file.into(), file.into())
        );
        let (field, line, column, reason) = refused(&scene("herd", &[first, "b", second]));
        assert_eq!(
            (field.as_str(), line, column),
            ("worms[2].name", 7, 10),
            "{reason}"
        );
        for part in [first, "worms[0]", file] {
            assert!(
                reason.contains(part),
                "`{second}`: `{reason}` lacks `{part}`"
            );
        }
    }
    // Names that differ in their ASCII letters (or have none) do not collide.
    let distinct = scene("herd", &["wö", "wo2", "🐛", "🐞"]);
    assert!(Scene::parse(&distinct, Path::new("names.ron")).is_ok());
}

#[test]
fn an_empty_or_blank_scene_name_is_refused() {
    for name in ["", "   "] {
        let (field, line, column, reason) = refused(&scene(name, &["w"]));
        assert_eq!((field.as_str(), line, column), ("name", 2, 5), "{reason}");
        assert!(reason.contains("must not be empty"), "{reason}");
    }
}

#[test]
fn a_name_without_ascii_letters_or_digits_gets_a_distinct_stable_folder() {
    let names = ["..", "🐛", "🐛🐛", "—", "ö"];
    let folders: Vec<String> = names.iter().map(|n| slug(n)).collect();
    for (name, folder) in names.iter().zip(&folders) {
        // The FNV-1a hash of the name's bytes: the same on every run and machine.
        assert_eq!(*folder, format!("name-{:016x}", fnv1a64(name.as_bytes())));
    }
    let mut unique = folders.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "{folders:?}");
    // Names with ASCII letters keep the folders they always had.
    assert_eq!(slug("Two-point worm"), "two-point-worm");
    assert_eq!(slug("Example 2.21, N = 7"), "example-2-21-n-7");
}

#[test]
fn control_characters_in_names_are_refused_before_they_reach_a_terminal() {
    // A raw escape (clears a terminal), RON escapes for a tab and a bell,
    // DEL, a C1 control and a right-to-left override.
    for bad in [
        "a\u{1b}[2Jb",
        "a\\tb",
        "\\u{7}",
        "x\u{7f}",
        "x\u{85}",
        "abc\u{202e}def",
    ] {
        let (field, line, _, reason) = refused(&scene(bad, &["w"]));
        assert_eq!(
            (field.as_str(), line),
            ("name", 2),
            "scene `{bad}`: {reason}"
        );
        assert!(reason.contains("control character"), "{reason}");
        let (field, line, column, reason) = refused(&scene("herd", &["w", bad]));
        assert_eq!(
            (field.as_str(), line, column),
            ("worms[1].name", 6, 10),
            "worm `{bad}`: {reason}"
        );
        assert!(reason.contains("control character"), "{reason}");
    }
}

#[test]
fn fnv1a64_matches_the_published_test_vectors() {
    // Fowler, Noll and Vo's reference values for FNV-1a, 64 bits.
    assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
}
