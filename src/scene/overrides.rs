//! Changing one numeric value of a scene file by field path, in its text:
//! the sweep's way to make every grid point a real, validated scene file.

use super::locate::FieldIndex;

/// `text` with the number at `path` replaced by `value`.
///
/// The field must be written out in the file (a defaulted field has no text
/// to replace) and hold a number literal.
pub fn set_number(text: &str, path: &str, value: f64) -> Result<String, String> {
    let index = FieldIndex::new(text);
    let start = index.value(path).ok_or_else(|| {
        format!("`{path}` is not written out in the scene file; write it there to sweep it")
    })?;
    let len = text[start..]
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E' | '_')))
        .unwrap_or(text.len() - start);
    if len == 0 || text[start..start + len].parse::<f64>().is_err() {
        let found: String = text[start..].chars().take(24).collect();
        return Err(format!(
            "`{path}` holds `{}…`, not a number; only numbers can be swept (name a numeric field inside it)",
            found.split_whitespace().collect::<Vec<_>>().join(" ")
        ));
    }
    Ok(format!("{}{value}{}", &text[..start], &text[start + len..]))
}
