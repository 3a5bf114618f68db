//! The user guide (`docs/`, an mdBook) stays complete: the scene reference
//! names every field and variant of the scene schema, read from the schema's
//! own source, and every relative link of the README and the guide leads to
//! a file that exists.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The serde types of the scene file.
const SCHEMA: &str = "src/scene/schema.rs";
/// The scene format reference.
const SCENE_REFERENCE: &str = "docs/src/scenes.md";

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Rust source without comments (doc comments included), string literals
/// kept: a field's doc comment must not count as code, and a `//` inside a
/// string is no comment.
fn strip_comments(source: &str) -> String {
    let chars: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut k = 0;
    while k < chars.len() {
        match (chars[k], chars.get(k + 1)) {
            ('/', Some('/')) => {
                while k < chars.len() && chars[k] != '\n' {
                    k += 1;
                }
            }
            ('/', Some('*')) => {
                let mut depth = 0;
                while k < chars.len() {
                    if chars[k] == '/' && chars.get(k + 1) == Some(&'*') {
                        depth += 1;
                        k += 2;
                    } else if chars[k] == '*' && chars.get(k + 1) == Some(&'/') {
                        depth -= 1;
                        k += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        k += 1;
                    }
                }
                out.push(' ');
            }
            ('"', _) => {
                out.push('"');
                k += 1;
                while k < chars.len() && chars[k] != '"' {
                    if chars[k] == '\\' {
                        out.push(chars[k]);
                        k += 1;
                    }
                    if k < chars.len() {
                        out.push(chars[k]);
                        k += 1;
                    }
                }
                out.push('"');
                k += 1;
            }
            (c, _) => {
                out.push(c);
                k += 1;
            }
        }
    }
    out
}

/// The text from `open` (an opening bracket at byte `start`) to its match,
/// both excluded, and the byte after the closing bracket.
fn bracketed(text: &str, start: usize) -> (&str, usize) {
    let bytes = text.as_bytes();
    let (open, close) = match bytes[start] {
        b'{' => (b'{', b'}'),
        b'(' => (b'(', b')'),
        b'[' => (b'[', b']'),
        other => panic!("no bracket at {start}: `{}`", other as char),
    };
    let mut depth = 0;
    let mut in_string = false;
    let mut k = start;
    while k < bytes.len() {
        let b = bytes[k];
        if in_string {
            if b == b'\\' {
                k += 1;
            } else if b == b'"' {
                in_string = false;
            }
        } else if b == b'"' {
            in_string = true;
        } else if b == open {
            depth += 1;
        } else if b == close {
            depth -= 1;
            if depth == 0 {
                return (&text[start + 1..k], k + 1);
            }
        }
        k += 1;
    }
    panic!("unbalanced bracket at {start}")
}

/// `body` split at the commas of its top level (not inside brackets,
/// generics or strings), blank entries dropped.
fn top_level_entries(body: &str) -> Vec<&str> {
    let mut entries = Vec::new();
    let mut depth = 0i32;
    let mut in_string = false;
    let mut escaped = false;
    let mut from = 0;
    for (k, c) in body.char_indices() {
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '(' | '[' | '{' | '<' => depth += 1,
            ')' | ']' | '}' | '>' => depth -= 1,
            ',' if depth == 0 => {
                entries.push(&body[from..k]);
                from = k + 1;
            }
            _ => {}
        }
    }
    entries.push(&body[from..]);
    entries.retain(|e| !e.trim().is_empty());
    entries
}

/// An entry's leading attributes (`#[...]`, their inner text) and the rest.
fn attributes(entry: &str) -> (Vec<&str>, &str) {
    let mut rest = entry.trim_start();
    let mut found = Vec::new();
    while let Some(after) = rest.strip_prefix('#') {
        let offset = entry.len() - after.len();
        let (inner, end) = bracketed(entry, offset);
        found.push(inner);
        rest = entry[end..].trim_start();
    }
    (found, rest)
}

/// The value of `key = "..."` inside a `serde(...)` attribute, if any.
fn serde_value<'a>(attrs: &[&'a str], key: &str) -> Option<&'a str> {
    attrs
        .iter()
        .filter_map(|a| a.trim().strip_prefix("serde"))
        .flat_map(|a| a.split(','))
        .find_map(|part| {
            let (k, v) = part.split_once('=')?;
            (k.trim().trim_start_matches('(') == key)
                .then(|| v.trim().trim_matches(|c| c == '"' || c == ')'))
        })
}

/// Whether a `serde(...)` attribute holds the bare word `word` (`skip`).
fn serde_flag(attrs: &[&str], word: &str) -> bool {
    attrs
        .iter()
        .filter_map(|a| a.trim().strip_prefix("serde"))
        .flat_map(|a| a.split([',', '(', ')']))
        .any(|part| part.trim() == word)
}

/// The leading identifier of `text`.
fn identifier(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// A name as the file spells it: a `rename`, or the name under the
/// container's `rename_all` (none of the schema's types has one today; an
/// unknown rule fails rather than pass a name the file never uses).
fn spelled(name: &str, attrs: &[&str], rename_all: Option<&str>) -> String {
    if let Some(renamed) = serde_value(attrs, "rename") {
        return renamed.to_string();
    }
    match rename_all {
        None => name.to_string(),
        Some("lowercase") => name.to_lowercase(),
        Some("UPPERCASE") => name.to_uppercase(),
        Some(rule) => panic!("{SCHEMA}: rename_all = \"{rule}\" is not handled by this test"),
    }
}

/// The field names of a struct body (`pub name: Type` or `name: Type`),
/// serde-skipped fields left out.
fn fields(body: &str, rename_all: Option<&str>) -> Vec<String> {
    top_level_entries(body)
        .into_iter()
        .filter_map(|entry| {
            let (attrs, rest) = attributes(entry);
            if serde_flag(&attrs, "skip") || serde_flag(&attrs, "skip_deserializing") {
                return None;
            }
            let rest = rest
                .strip_prefix("pub(crate)")
                .or_else(|| rest.strip_prefix("pub"))
                .unwrap_or(rest)
                .trim_start();
            let name = identifier(rest);
            assert!(
                !name.is_empty() && rest[name.len()..].trim_start().starts_with(':'),
                "{SCHEMA}: cannot read the field `{}`",
                entry.trim()
            );
            Some(spelled(name, &attrs, rename_all))
        })
        .collect()
}

/// Every field and enum variant (and every field of a struct variant) of
/// the types in `source` that serde deserialises: those that derive
/// `Deserialize` and those with an `impl Deserialize` of their own.
fn schema_names(source: &str) -> BTreeSet<String> {
    let code = strip_comments(source);
    let custom: BTreeSet<&str> = code
        .match_indices("Deserialize<'de> for ")
        .map(|(k, m)| identifier(&code[k + m.len()..]))
        .collect();
    let mut names = BTreeSet::new();
    let mut types = 0;
    for (k, keyword) in code.match_indices("pub ") {
        let rest = &code[k + keyword.len()..];
        let (is_enum, after) = if let Some(r) = rest.strip_prefix("struct ") {
            (false, r)
        } else if let Some(r) = rest.strip_prefix("enum ") {
            (true, r)
        } else {
            continue;
        };
        let name = identifier(after);
        // The attributes right above the item: the lines before `pub` that start with `#[`.
        let line_start = code[..k].rfind('\n').unwrap_or(0);
        let above: Vec<&str> = code[..line_start]
            .lines()
            .rev()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .take_while(|l| l.starts_with("#["))
            .collect();
        let derives = above
            .iter()
            .any(|a| a.starts_with("#[derive(") && a.contains("Deserialize"));
        if !derives && !custom.contains(name) {
            continue;
        }
        let attrs: Vec<&str> = above
            .iter()
            .map(|a| a.trim_start_matches("#[").trim_end_matches(']'))
            .collect();
        let rename_all = serde_value(&attrs, "rename_all");
        let Some(open) = after.find(['{', '(', ';']) else {
            panic!("{SCHEMA}: `{name}` has no body");
        };
        let start = k + keyword.len() + (rest.len() - after.len()) + open;
        if code.as_bytes()[start] != b'{' {
            panic!(
                "{SCHEMA}: `{name}` is a tuple or unit struct; this test reads named fields only"
            );
        }
        types += 1;
        let (body, _) = bracketed(&code, start);
        if !is_enum {
            names.extend(fields(body, rename_all));
            continue;
        }
        for entry in top_level_entries(body) {
            let (attrs, rest) = attributes(entry);
            if serde_flag(&attrs, "skip") || serde_flag(&attrs, "skip_deserializing") {
                continue;
            }
            let variant = identifier(rest);
            assert!(
                !variant.is_empty(),
                "{SCHEMA}: cannot read the variant `{}` of `{name}`",
                entry.trim()
            );
            names.insert(spelled(variant, &attrs, rename_all));
            let tail = rest[variant.len()..].trim_start();
            if tail.starts_with('{') {
                let offset = entry.len() - tail.len();
                let (inner, _) = bracketed(entry, offset);
                names.extend(fields(inner, None));
            }
        }
    }
    assert!(types >= 20, "{SCHEMA}: read only {types} schema types");
    names
}

/// The lines of `markdown` other than fences, each with whether it lies
/// inside a fenced code block.
fn fence_lines(markdown: &str) -> impl Iterator<Item = (&str, bool)> {
    let mut fenced = false;
    markdown.lines().filter_map(move |line| {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            return None;
        }
        Some((line, fenced))
    })
}

/// The identifiers inside code in `markdown`: inline code spans and fenced
/// code blocks. A name in prose does not count as documented.
fn code_words(markdown: &str) -> BTreeSet<String> {
    let mut code = String::new();
    for (line, fenced) in fence_lines(markdown) {
        if fenced {
            code.push_str(line);
            code.push('\n');
            continue;
        }
        let mut spans = line.split('`');
        spans.next();
        // Every second piece between backticks is inside a code span.
        for (k, piece) in spans.enumerate() {
            if k % 2 == 0 {
                code.push_str(piece);
                code.push('\n');
            }
        }
    }
    code.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

#[test]
fn scene_reference_names_every_field() {
    let names = schema_names(&read(Path::new(SCHEMA)));
    // The scanner itself must have found the schema: a few names from every corner of it.
    for expected in [
        "duration",
        "solver_iterations",
        "one_world",
        "Polyline",
        "static_backward",
        "during",
        "spike_failures",
        "first_mode",
        "throttle_floor",
        "Soliton",
        "Quartic",
        "ViscoElastic",
        "Adaptive",
        "A5",
        "interpolate",
        "Summary",
        "Uniform",
    ] {
        assert!(
            names.contains(expected),
            "the schema scanner missed `{expected}`"
        );
    }
    for skipped in ["built", "rows"] {
        assert!(
            !names.contains(skipped),
            "`{skipped}` is #[serde(skip)]: no file can write it"
        );
    }
    let documented = code_words(&read(Path::new(SCENE_REFERENCE)));
    let missing: Vec<&String> = names.iter().filter(|n| !documented.contains(*n)).collect();
    assert!(
        missing.is_empty(),
        "{SCENE_REFERENCE} does not name (in code) these fields and variants of {SCHEMA}: {missing:?}"
    );
}

/// Every relative link target of `markdown`: inline links and images
/// `[..](target)` and reference definitions `[label]: target`, outside code.
fn relative_links(markdown: &str) -> Vec<String> {
    let mut targets = Vec::new();
    for (line, fenced) in fence_lines(markdown) {
        if fenced {
            continue;
        }
        // Code spans hold no links.
        let prose: String = line
            .split('`')
            .enumerate()
            .filter(|(k, _)| k % 2 == 0)
            .map(|(_, piece)| piece)
            .collect::<Vec<_>>()
            .join(" ");
        let trimmed = prose.trim_start();
        if trimmed.starts_with('[')
            && let Some((_, target)) = trimmed.split_once("]:")
        {
            targets.push(target.trim().to_string());
        }
        let mut rest = prose.as_str();
        while let Some(k) = rest.find("](") {
            let from = k + 2;
            let mut depth = 1;
            let mut end = None;
            for (j, c) in rest[from..].char_indices() {
                match c {
                    '(' => depth += 1,
                    ')' => {
                        depth -= 1;
                        if depth == 0 {
                            end = Some(from + j);
                            break;
                        }
                    }
                    _ => {}
                }
            }
            let Some(end) = end else { break };
            targets.push(rest[from..end].to_string());
            rest = &rest[end..];
        }
    }
    targets
        .into_iter()
        .map(|t| {
            // A title (`path "title"`) and angle brackets are not part of the path.
            let t = t.trim();
            let t = t.split_once(" \"").map_or(t, |(path, _)| path);
            t.trim_start_matches('<').trim_end_matches('>').to_string()
        })
        .filter(|t| {
            !(t.is_empty()
                || t.starts_with('#')
                || t.starts_with("http://")
                || t.starts_with("https://")
                || t.starts_with("mailto:"))
        })
        .collect()
}

/// README.md and every page of the guide.
fn markdown_files() -> Vec<PathBuf> {
    let mut files = vec![PathBuf::from("README.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir("docs/src")
        .unwrap_or_else(|e| panic!("docs/src: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    assert!(
        pages.len() >= 10,
        "docs/src holds only {} pages",
        pages.len()
    );
    files.extend(pages);
    files
}

#[test]
fn relative_links_resolve() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for file in markdown_files() {
        let dir = file.parent().unwrap_or(Path::new("."));
        for target in relative_links(&read(&file)) {
            let path = target.split('#').next().unwrap_or_default();
            checked += 1;
            if !dir.join(path).exists() {
                broken.push(format!("{}: ({target})", file.display()));
            }
        }
    }
    assert!(checked >= 20, "found only {checked} relative links");
    assert!(broken.is_empty(), "links to no file: {broken:#?}");
}
