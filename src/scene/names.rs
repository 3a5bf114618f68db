//! Names that leave the scene: the scene's names its output folder
//! (`out/<slug>`), each worm's names its plot (`trajectory-<slug>.png`) and
//! heads its CSV columns, and both are printed on a terminal. So a name
//! must not be empty, hold no control character (it could rewrite the
//! terminal or break a CSV header), and two worms of a scene must not
//! share a file name, or one plot would overwrite the other.
//!
//! A file name keeps only ASCII letters and digits, lower case: the same
//! bytes on every file system, none of which then folds two names into one
//! (macOS and Windows ignore case, macOS rewrites accented letters), so two
//! worms whose names differ only in case or accents are refused, not
//! renamed behind the user's back: `trajectory-<slug>.png` stays a
//! function of the worm's name alone, which scripts can rely on.

use std::collections::HashMap;

use super::error::Issue;
use super::schema::Scene;
use crate::checksum::fnv1a64_hex;

/// The longest file-name form of a name: with `trajectory-` and `.png`
/// it stays below the 255 bytes file systems allow.
pub const MAX_SLUG: usize = 200;

/// A file name from a name: lowercase ASCII letters and digits, each run of
/// other characters one dash. A name with no ASCII letter or digit (`..`,
/// emoji) becomes `name-` and the FNV-1a hash of its bytes
/// ([`crate::checksum`]): stable, and distinct for distinct names.
pub fn slug(name: &str) -> String {
    let mut slug = String::new();
    for c in name.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_alphanumeric() {
            slug.push(c);
        } else if !slug.ends_with('-') && !slug.is_empty() {
            slug.push('-');
        }
    }
    match slug.trim_end_matches('-') {
        "" => format!("name-{}", fnv1a64_hex(name.as_bytes())),
        s => s.to_string(),
    }
}

/// The plot `vermis run` writes for the worm `name`.
pub fn plot_file(name: &str) -> String {
    format!("trajectory-{}.png", slug(name))
}

/// The scene's and the worms' names: printable, and the worms' unique,
/// also as file names.
pub fn check(scene: &Scene) -> Result<(), Issue> {
    check_name("name", &scene.name, "it names the output folder")?;
    let mut files: HashMap<String, usize> = HashMap::new();
    for (w, worm) in scene.worms.iter().enumerate() {
        let field = format!("worms[{w}].name");
        check_name(&field, &worm.name, "it heads CSV columns")?;
        if worm.name.contains([',', '"']) {
            return Err(Issue::new(
                field,
                "must be free of commas and quotes (it heads CSV columns)",
            ));
        }
        if scene.worms[..w].iter().any(|other| other.name == worm.name) {
            return Err(Issue::new(
                field,
                format!(
                    "`{}` is used by another worm; names must be unique",
                    worm.name
                ),
            ));
        }
        if let Some(&other) = files.get(&slug(&worm.name)) {
            return Err(collision(
                field,
                &worm.name,
                (other, &scene.worms[other].name),
            ));
        }
        files.insert(slug(&worm.name), w);
    }
    Ok(())
}

/// Refuses an empty or blank name, a control character and a name too
/// long for a file name; `why` says where the name goes.
fn check_name(field: &str, name: &str, why: &str) -> Result<(), Issue> {
    if name.trim().is_empty() {
        return Err(Issue::new(
            field,
            format!("must not be empty or blank ({why})"),
        ));
    }
    if let Some(c) = name.chars().find(|c| is_hidden_control(*c)) {
        return Err(Issue::new(
            field,
            format!(
                "holds the control character {}; names are printed and written into files, so use visible characters",
                c.escape_unicode()
            ),
        ));
    }
    let length = slug(name).chars().count();
    if length > MAX_SLUG {
        return Err(Issue::new(
            field,
            format!("is {length} characters as a file name, more than {MAX_SLUG}; shorten it"),
        ));
    }
    Ok(())
}

/// A character a terminal acts on instead of showing: C0 and C1 controls
/// and DEL (line breaks and escapes among them), and the bidirectional
/// embeddings, overrides and isolates, which reorder the text shown around
/// them.
fn is_hidden_control(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// The error on the second of two worms with the same file name.
fn collision(field: String, name: &str, (other, other_name): (usize, &str)) -> Issue {
    Issue::new(
        field,
        format!(
            "`{name}` and worm `{other_name}` (worms[{other}]) would write the same plot `{}`: file names keep only ASCII letters and digits, in lower case; give the worms names that differ there",
            plot_file(name)
        ),
    )
}
