//! A measured terrain profile from a CSV file next to the scene
//! (`shape: File(path: "…")`): rows `x,y`, an optional header line, `#`
//! comments and blank lines. The rows become a `Polyline`'s points, bit for
//! bit what the same numbers written in the scene give; every refusal names
//! the file and the line.

use std::path::{Path, PathBuf};

/// A CSV profile larger than this is refused before it is read: 64 MB is
/// millions of rows, far more than a profile needs (a formula is sampled at
/// most 262 144 times).
const MAX_BYTES: u64 = 64 << 20;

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
    let file = scene_file.parent().unwrap_or(Path::new("")).join(path);
    let cannot = |e: std::io::Error| format!("cannot read the profile {}: {e}", file.display());
    let size = std::fs::metadata(&file).map_err(cannot)?.len();
    if size > MAX_BYTES {
        return Err(format!(
            "the profile {} has {size} bytes; at most {MAX_BYTES} are read",
            file.display()
        ));
    }
    let text = std::fs::read_to_string(&file).map_err(cannot)?;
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
            "a row is `x,y`, two numbers; got {} fields in `{content}`",
            fields.len()
        ));
    };
    let number = |field: &str| {
        field
            .parse::<f64>()
            .map_err(|_| format!("`{field}` is not a number"))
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
