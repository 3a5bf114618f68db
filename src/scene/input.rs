//! The text of a scene file before it is parsed: how much of it is read,
//! how deep it nests, and which characters stand outside its strings and
//! comments. Each check runs in one pass over the text, so a hostile file
//! (a stream, a million brackets, a typographic minus) is refused in
//! milliseconds with its place, instead of exhausting memory in the parser
//! or the field locator.

use std::io::Read;
use std::path::Path;

/// A scene file larger than this is refused while it is read: 8 MiB holds
/// a `Polyline` of several hundred thousand vertices; measured profiles
/// belong in a CSV file (`File`), which has a limit of its own.
pub const MAX_SCENE_BYTES: u64 = 8 << 20;

/// Brackets (`(`, `[`, `{`) open at once. The deepest shipped scene nests
/// 7 levels; the field locator's memory grows with the square of the depth.
pub const MAX_NESTING: usize = 32;

/// Why a file could not be taken as text.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Opening or reading failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// More bytes than the limit (streams such as `/dev/zero` included).
    #[error("it has more than {limit} bytes, the most that is read")]
    TooLarge {
        /// The limit in bytes.
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("it is not UTF-8 text: the byte at line {line}, column {column} is not")]
    NotUtf8 {
        /// 1-based line of the first invalid byte.
        line: usize,
        /// 1-based column (in characters) of the first invalid byte.
        column: usize,
    },
}

/// Reads at most `limit` bytes of `path` as UTF-8 text; a longer file or
/// stream is refused without reading on.
pub fn read_bounded(path: &Path, limit: u64) -> Result<String, ReadError> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    text_of(bytes)
}

/// `bytes` as UTF-8 text, or where the first invalid byte is.
pub fn text_of(bytes: Vec<u8>) -> Result<String, ReadError> {
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let before = std::str::from_utf8(&e.as_bytes()[..valid]).unwrap_or_default();
        let (line, column) = super::locate::line_column(before, valid);
        ReadError::NotUtf8 { line, column }
    })
}

/// The text without a leading UTF-8 byte-order mark, which some editors
/// write and which says nothing about a scene.
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A character or bracket that the scene text may not have, at a byte
/// offset.
#[derive(Debug, PartialEq)]
pub struct Refusal {
    /// Byte offset of the offending character.
    pub offset: usize,
    /// Why it is refused, and what to write instead.
    pub reason: String,
}

/// Refuses nesting deeper than [`MAX_NESTING`] and any non-ASCII character
/// outside strings and comments (names, numbers and punctuation of RON are
/// ASCII; a typographic minus or quote copied from a document is the usual
/// culprit, and the reason names the ASCII character meant).
pub fn check(text: &str) -> Result<(), Refusal> {
    let mut depth = 0usize;
    for (offset, c) in code_chars(text) {
        match c {
            '(' | '[' | '{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(Refusal {
                        offset,
                        reason: format!(
                            "brackets nest more than {MAX_NESTING} levels deep here; a scene needs a handful"
                        ),
                    });
                }
            }
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            c if !c.is_ascii() => {
                return Err(Refusal {
                    offset,
                    reason: not_ascii(c),
                });
            }
            _ => {}
        }
    }
    Ok(())
}

/// Why `c` may not stand outside a string, with the ASCII it likely means.
fn not_ascii(c: char) -> String {
    let hint = match c {
        '\u{2212}' | '\u{2010}'..='\u{2015}' | '\u{fe63}' | '\u{ff0d}' => {
            "a typographic minus or dash: use the ASCII -".to_string()
        }
        '\u{201c}'..='\u{201f}' | '\u{2033}' | '\u{ff02}' => {
            "a typographic quote: strings take the ASCII \"".to_string()
        }
        '\u{2018}'..='\u{201b}' | '\u{2032}' => {
            "a typographic apostrophe: strings take the ASCII \"".to_string()
        }
        '\u{feff}' | '\u{200b}'..='\u{200d}' | '\u{2060}' => {
            "an invisible character (zero width): delete it".to_string()
        }
        c if c.is_whitespace() => "a non-ASCII space: use a plain space".to_string(),
        '\u{00d7}' | '\u{22c5}' | '\u{00b7}' => {
            "a multiplication sign: numbers are plain, as 2.5e-3".to_string()
        }
        c if c.is_alphabetic() => {
            "field and variant names are ASCII (the scene reference lists them)".to_string()
        }
        _ => "expected a field name, a number or RON punctuation".to_string(),
    };
    format!(
        "`{}` (U+{:04X}) is not allowed outside a string or comment: {hint}",
        c.escape_debug(),
        c as u32
    )
}

/// The characters of `text` outside strings, char literals and comments,
/// with their byte offsets.
fn code_chars(text: &str) -> impl Iterator<Item = (usize, char)> + '_ {
    let mut i = 0;
    std::iter::from_fn(move || {
        loop {
            let c = text[i..].chars().next()?;
            if let Some(end) = comment_end(text, i).or_else(|| literal_end(text, i)) {
                i = end;
                continue;
            }
            let at = i;
            i += c.len_utf8();
            return Some((at, c));
        }
    })
}

/// Where the comment starting at byte `i` ends, if one starts there: `//`
/// to the end of the line, `/* */` nested as RON nests them (an unclosed
/// one runs to the end of the text).
pub fn comment_end(text: &str, i: usize) -> Option<usize> {
    let rest = text.get(i..)?;
    if rest.starts_with("//") {
        return Some(rest.find('\n').map_or(text.len(), |n| i + n));
    }
    if !rest.starts_with("/*") {
        return None;
    }
    let bytes = text.as_bytes();
    let (mut level, mut j) = (1, i + 2);
    while level > 0 && j < bytes.len() {
        match (bytes[j], bytes.get(j + 1)) {
            (b'/', Some(b'*')) => (level, j) = (level + 1, j + 2),
            (b'*', Some(b'/')) => (level, j) = (level - 1, j + 2),
            _ => j += 1,
        }
    }
    Some(j.min(text.len()))
}

/// Where the string or char literal starting at byte `i` ends, if one
/// starts there: `"…"` and `'…'` with backslash escapes, and RON's raw
/// strings `r"…"`, `r#"…"#`. An unclosed one runs to the end of the text.
pub fn literal_end(text: &str, i: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    match *bytes.get(i)? {
        quote @ (b'"' | b'\'') => {
            let mut j = i + 1;
            while j < bytes.len() && bytes[j] != quote {
                j += if bytes[j] == b'\\' { 2 } else { 1 };
            }
            Some((j + 1).min(text.len()))
        }
        b'r' if !(i > 0 && is_word_byte(bytes[i - 1])) => {
            let hashes = bytes[i + 1..].iter().take_while(|&&b| b == b'#').count();
            if bytes.get(i + 1 + hashes) != Some(&b'"') {
                return None;
            }
            let body = i + 2 + hashes;
            let close = format!("\"{}", "#".repeat(hashes));
            Some(
                text[body..]
                    .find(&close)
                    .map_or(text.len(), |n| body + n + close.len()),
            )
        }
        _ => None,
    }
}

/// A byte of a RON identifier.
fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}
