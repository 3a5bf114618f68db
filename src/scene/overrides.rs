//! Changing one value of a scene file by field path, in its text: the
//! sweep's and the optimiser's way to make every point a real, validated
//! scene file.

use super::locate::FieldIndex;

/// `text` with the number at `path` replaced by `value`.
///
/// The field must be written out in the file (a defaulted field has no text
/// to replace) and hold a number literal.
pub fn set_number(text: &str, path: &str, value: f64) -> Result<String, String> {
    let is_number = |c: char| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E' | '_');
    let (start, len) = literal(text, path, is_number)?;
    if len == 0 || text[start..start + len].parse::<f64>().is_err() {
        return Err(format!(
            "`{path}` holds `{}…`, not a number; only numbers can be swept (name a numeric field inside it)",
            preview(&text[start..])
        ));
    }
    Ok(format!("{}{value}{}", &text[..start], &text[start + len..]))
}

/// `text` with the variant name at `path` (a unit variant such as
/// `HeadToTail`) replaced by `word`.
pub fn set_word(text: &str, path: &str, word: &str) -> Result<String, String> {
    let is_word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let (start, len) = literal(text, path, is_word)?;
    let found = &text[start..start + len];
    let unit = !text[start + len..].trim_start().starts_with('(');
    if len == 0 || !found.starts_with(|c: char| c.is_ascii_alphabetic()) || !unit {
        return Err(format!(
            "`{path}` holds `{}…`, not a variant name such as HeadToTail",
            preview(&text[start..])
        ));
    }
    if word.is_empty() || !word.chars().all(is_word) {
        return Err(format!("`{word}` is not a variant name"));
    }
    Ok(format!("{}{word}{}", &text[..start], &text[start + len..]))
}

/// `text` with the string at `path` replaced by `value` (written as a RON
/// string, quotes and backslashes escaped).
pub fn set_string(text: &str, path: &str, value: &str) -> Result<String, String> {
    let start = FieldIndex::new(text)
        .value(path)
        .ok_or_else(|| format!("`{path}` is not written out in the scene file"))?;
    let end = (text[start..].starts_with('"'))
        .then(|| super::input::literal_end(text, start))
        .flatten()
        .ok_or_else(|| {
            format!(
                "`{path}` holds `{}…`, not a string",
                preview(&text[start..])
            )
        })?;
    let quoted = format!("\"{}\"", value.replace('\\', "\\\\").replace('"', "\\\""));
    Ok(format!("{}{quoted}{}", &text[..start], &text[end..]))
}

/// Where the value at `path` starts and how many characters of `part` it has.
fn literal(text: &str, path: &str, part: impl Fn(char) -> bool) -> Result<(usize, usize), String> {
    let index = FieldIndex::new(text);
    let start = index.value(path).ok_or_else(|| {
        format!("`{path}` is not written out in the scene file; write it there to sweep it")
    })?;
    let len = text[start..]
        .find(|c: char| !part(c))
        .unwrap_or(text.len() - start);
    Ok((start, len))
}

/// The first words of a value, for a message.
fn preview(value: &str) -> String {
    let found: String = value.chars().take(24).collect();
    found.split_whitespace().collect::<Vec<_>>().join(" ")
}
