//! Finds fields in RON text by path (`worms[0].gait.resting`), so that errors
//! found after parsing can still point at a line and column.
//!
//! A small scanner that understands just enough RON: strings, char literals,
//! comments (the lexis of [`super::input`]), `key:` inside parentheses, list
//! elements inside brackets. It walks the text by characters, so any text
//! is scanned (the scene's characters are checked before, to name them).

use super::input::{comment_end, literal_end};

/// Every field and list element of a RON text with the byte offsets where
/// it starts (its key, for a field) and where its value starts.
pub struct FieldIndex {
    entries: Vec<Entry>,
}

struct Entry {
    path: String,
    start: usize,
    value: usize,
}

enum FrameKind {
    Paren,
    List,
}

struct Frame {
    kind: FrameKind,
    prefix: String,
    key: Option<String>,
    index: usize,
    expecting_element: bool,
}

impl Frame {
    fn slot_path(&self) -> String {
        match (&self.kind, &self.key) {
            (FrameKind::List, _) => format!("{}[{}]", self.prefix, self.index),
            (FrameKind::Paren, Some(key)) => join(&self.prefix, key),
            (FrameKind::Paren, None) => self.prefix.clone(),
        }
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

impl FieldIndex {
    /// Scans `text`; malformed text just yields fewer entries.
    pub fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut entries = Vec::new();
        let mut stack: Vec<Frame> = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            if c.is_ascii_whitespace() {
                i += 1;
                continue;
            }
            if let Some(end) = comment_end(text, i) {
                i = end;
                continue;
            }
            if let Some(top) = stack.last_mut()
                && matches!(top.kind, FrameKind::List)
                && top.expecting_element
                && c != b']'
            {
                top.expecting_element = false;
                entries.push(Entry {
                    path: top.slot_path(),
                    start: i,
                    value: i,
                });
            }
            if let Some(end) = literal_end(text, i) {
                i = end;
                continue;
            }
            match c {
                b'(' | b'[' => {
                    let prefix = stack.last().map_or(String::new(), Frame::slot_path);
                    let kind = if c == b'(' {
                        FrameKind::Paren
                    } else {
                        FrameKind::List
                    };
                    let expecting_element = c == b'[';
                    stack.push(Frame {
                        kind,
                        prefix,
                        key: None,
                        index: 0,
                        expecting_element,
                    });
                    i += 1;
                }
                b')' | b']' => {
                    stack.pop();
                    i += 1;
                }
                b',' => {
                    if let Some(top) = stack.last_mut() {
                        match top.kind {
                            FrameKind::List => {
                                top.index += 1;
                                top.expecting_element = true;
                            }
                            FrameKind::Paren => top.key = None,
                        }
                    }
                    i += 1;
                }
                _ if c.is_ascii_alphabetic() || c == b'_' => {
                    let start = i;
                    while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_')
                    {
                        i += 1;
                    }
                    let mut j = i;
                    while j < bytes.len() && bytes[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if bytes.get(j) == Some(&b':')
                        && let Some(top) = stack.last_mut()
                        && matches!(top.kind, FrameKind::Paren)
                    {
                        top.key = Some(text[start..i].to_string());
                        entries.push(Entry {
                            path: top.slot_path(),
                            start,
                            value: skip_blank(text, j + 1),
                        });
                        i = j + 1;
                    }
                }
                _ => i += text[i..].chars().next().map_or(1, char::len_utf8),
            }
        }
        Self { entries }
    }

    fn entry(&self, path: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.path == path)
    }

    /// Byte offset of the field at `path` (its key, or the list element), if
    /// the text spells it out.
    pub fn find(&self, path: &str) -> Option<usize> {
        self.entry(path).map(|e| e.start)
    }

    /// Byte offset of the value of the field or list element at `path`.
    pub fn value(&self, path: &str) -> Option<usize> {
        self.entry(path).map(|e| e.value)
    }

    /// The nearest path whose text starts at or before `offset`, and where.
    pub fn at(&self, offset: usize) -> Option<(&str, usize)> {
        self.entries
            .iter()
            .filter(|e| e.start <= offset)
            .max_by_key(|e| e.start)
            .map(|e| (e.path.as_str(), e.start))
    }
}

/// The first offset at or after `from` that is neither white space nor inside a comment.
fn skip_blank(text: &str, from: usize) -> usize {
    let mut i = from.min(text.len());
    loop {
        i = text.len() - text[i..].trim_start().len();
        match comment_end(text, i) {
            Some(end) => i = end,
            None => return i,
        }
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Byte offset of a 1-based line and column (in characters).
pub fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let rest = &text[line_start.min(text.len())..];
    line_start
        + rest
            .char_indices()
            .nth(column.saturating_sub(1))
            .map_or(rest.len(), |(o, _)| o)
}
