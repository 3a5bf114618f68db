//! A measured terrain profile from a CSV file next to the scene
//! (`shape: File(path: "…")`): rows `x,y`, an optional header line, `#`
//! comments and blank lines. The rows become a `Polyline`'s points, bit for
//! bit what the same numbers written in the scene give; every refusal names
//! the file and the line.
//!
//! Scenes are shared between people, so a scene reads only files in its own
//! folder or below it, and only regular files: a path that leaves the folder
//! (`..`, absolute, a symbolic link out) is refused unless the user sets
//! [`ALLOW_OUTSIDE`]`=1`, and devices, pipes and `/proc` files never
//! are read. No refusal quotes more of the file than a short, escaped excerpt
//! of the offending field.

use std::path::{Component, Path, PathBuf};

/// A CSV profile larger than this is refused while it is read (streams
/// too): 64 MB is millions of rows, far more than a profile needs (a formula
/// is sampled at most 262 144 times).
pub const MAX_BYTES: u64 = 64 << 20;

/// The environment variable that lets a scene read a profile outside its
/// own folder (`VERMIS_ALLOW_FILES_OUTSIDE_SCENE=1`).
pub const ALLOW_OUTSIDE: &str = "VERMIS_ALLOW_FILES_OUTSIDE_SCENE";

/// Characters of a refused field shown in an error.
const EXCERPT_CHARS: usize = 24;

/// What reads a `File` shape's rows: the path in the scene and the scene
/// file ([`read`] from the file system; the plugin's asset loader its own).
pub type Reader<'a> = dyn FnMut(&Path, &Path) -> Result<ProfileRows, String> + 'a;

/// The rows of a profile file, read when its scene is loaded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProfileRows {
    /// The file as opened (the scene's `path` joined to the scene's folder).
    pub file: PathBuf,
    /// The vertices (x, y), in file order.
    pub points: Vec<(f64, f64)>,
    /// The 1-based line of each vertex.
    pub lines: Vec<usize>,
}

impl ProfileRows {
    /// "FILE line N" for vertex `index` (the file alone if there is no such vertex).
    pub fn locate(&self, index: usize) -> String {
        match self.lines.get(index) {
            Some(line) => format!("{} line {line}", self.file.display()),
            None => self.file.display().to_string(),
        }
    }
}

/// Reads the profile `path`, relative to the folder of `scene_file`; the
/// error says where and why.
pub fn read(path: &Path, scene_file: &Path) -> Result<ProfileRows, String> {
    let folder = scene_file.parent().unwrap_or(Path::new(""));
    let allowed = std::env::var_os(ALLOW_OUTSIDE).is_some_and(|v| v == "1");
    if !allowed {
        inside_folder(path)?;
    }
    let file = folder.join(path);
    let cannot =
        |e: &dyn std::fmt::Display| format!("cannot read the profile {}: {e}", file.display());
    let metadata = std::fs::metadata(&file).map_err(|e| cannot(&e))?;
    if !metadata.is_file() {
        return Err(cannot(
            &"not a regular file (devices, pipes and folders are never read)",
        ));
    }
    if !allowed {
        stays_inside(folder, &file).map_err(|e| cannot(&e))?;
    }
    let text = super::input::read_bounded(&file, MAX_BYTES).map_err(|e| cannot(&e))?;
    parse(&text, file)
}

/// Refuses a path that is absolute or climbs out of the scene's folder
/// (`..` beyond where it came down), before anything is opened.
pub fn inside_folder(path: &Path) -> Result<(), String> {
    let mut depth = 0usize;
    for component in path.components() {
        match component {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir if depth > 0 => depth -= 1,
            _ => {
                return Err(format!(
                    "the profile {} is outside the scene's folder: a scene reads files in its folder or below it (set {ALLOW_OUTSIDE}=1 to allow others)",
                    path.display()
                ));
            }
        }
    }
    Ok(())
}

/// Refuses a file whose real path (symbolic links resolved) is not in `folder`.
fn stays_inside(folder: &Path, file: &Path) -> Result<(), String> {
    let real = |p: &Path| {
        std::fs::canonicalize(if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        })
    };
    let (folder, file) = (
        real(folder).map_err(|e| e.to_string())?,
        real(file).map_err(|e| e.to_string())?,
    );
    if file.starts_with(&folder) {
        Ok(())
    } else {
        Err(format!(
            "a symbolic link out of the scene's folder (set {ALLOW_OUTSIDE}=1 to allow it)"
        ))
    }
}

/// The rows of the CSV `text` of the profile `file`.
pub fn parse(text: &str, file: PathBuf) -> Result<ProfileRows, String> {
    let mut rows = ProfileRows {
        file,
        ..ProfileRows::default()
    };
    let mut header_allowed = true;
    for (k, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        match parse_row(content) {
            Ok(point) => {
                rows.points.push(point);
                rows.lines.push(k + 1);
            }
            // One header line may name the columns before the first row.
            Err(_) if header_allowed && !looks_numeric(content) => {}
            Err(reason) => return Err(format!("{} line {}: {reason}", rows.file.display(), k + 1)),
        }
        header_allowed = false;
    }
    Ok(rows)
}

/// One `x,y` row.
fn parse_row(content: &str) -> Result<(f64, f64), String> {
    let fields: Vec<&str> = content.split(',').map(str::trim).collect();
    let [x, y] = fields[..] else {
        return Err(format!(
            "a row is `x,y`, two numbers; got {} fields",
            fields.len()
        ));
    };
    let number = |field: &str| {
        field
            .parse::<f64>()
            .map_err(|_| format!("`{}` is not a number", excerpt(field)))
    };
    Ok((number(x)?, number(y)?))
}

/// Whether a line looks like data (starts with a digit, a sign or a point),
/// so that a malformed first row is not taken for a header.
fn looks_numeric(content: &str) -> bool {
    content
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '.'))
}

/// At most [`EXCERPT_CHARS`] characters of `field`, escaped, so that an
/// error shows what was refused without printing the file.
fn excerpt(field: &str) -> String {
    let mut shown: String = field
        .chars()
        .take(EXCERPT_CHARS)
        .collect::<String>()
        .escape_debug()
        .to_string();
    if field.chars().count() > EXCERPT_CHARS {
        shown.push('…');
    }
    shown
}
