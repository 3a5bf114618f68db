//! Hostile input: every shipped scene with its numbers and variants mutated,
//! or its text cut, doubled and sprinkled with characters from outside
//! ASCII, ends in a run, a located error or a reported blow-up — never a
//! panic, an abort or a hang. The text mutations are the fuzz target's
//! inputs driven as a plain test, so CI runs them on the stable toolchain.

use std::path::Path;

use vermis::scene::{Scene, SceneError};
use vermis::session::{Session, Status};

/// Steps run of every scene that validates: enough to build the world, the
/// theory and the recorder and to take the solver through contacts and links.
const STEPS: usize = 20;

/// Numbers a careless or hostile user might write.
const HOSTILE: &[&str] = &[
    "0",
    "0.0",
    "-1.0",
    "1e-300",
    "1e300",
    "-1e300",
    "NaN",
    "inf",
    "-inf",
    "1e12",
    "1e13",
    "4294967295",
    "18446744073709551615",
    "1e-10",
    "0.5",
    "2",
    "7",
    "1000",
    "100000",
    "-0.0",
];

/// Unit variants that may stand where another one stands.
const VARIANTS: &[&str] = &[
    "Spikes",
    "Frictionless",
    "Flat",
    "All",
    "HeadToTail",
    "TailToHead",
    "D1",
    "D2",
    "Kinematic",
    "Mimic",
];

/// Byte ranges of the number literals of `text` (outside comments).
fn number_literals(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'/' && bytes.get(i + 1) == Some(&b'/') {
            i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
            continue;
        }
        if bytes[i] == b'"' {
            i += 1 + text[i + 1..].find('"').unwrap_or(text.len() - i - 1) + 1;
            continue;
        }
        let starts = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        let inside_word = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if starts && !inside_word {
            let end = i
                + 1
                + text[i + 1..]
                    .find(|c: char| {
                        !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'))
                    })
                    .unwrap_or(text.len() - i - 1);
            spans.push((i, end));
            i = end;
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the unit variants of `text` that [`VARIANTS`] knows.
fn variant_words(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    for word in VARIANTS {
        for (at, _) in text.match_indices(word) {
            let end = at + word.len();
            let bounded =
                |b: Option<&u8>| b.is_none_or(|b| !(b.is_ascii_alphanumeric() || *b == b'_'));
            if bounded(text.as_bytes().get(end))
                && (at == 0 || bounded(text.as_bytes().get(at - 1)))
            {
                spans.push((at, end));
            }
        }
    }
    spans.sort();
    spans
}

/// `text` with the spans at the chosen indices replaced (later spans first,
/// so earlier offsets stay valid).
fn replace(text: &str, spans: &[(usize, usize)], picks: &[(usize, String)]) -> String {
    let mut chosen: Vec<((usize, usize), &str)> = picks
        .iter()
        .filter(|_| !spans.is_empty())
        .map(|(k, with)| (spans[k % spans.len()], with.as_str()))
        .collect();
    chosen.sort_by_key(|(span, _)| std::cmp::Reverse(span.0));
    chosen.dedup_by_key(|(span, _)| span.0);
    let mut out = text.to_string();
    for ((from, to), with) in chosen {
        out.replace_range(from..to, with);
    }
    out
}

/// Parse, validate, build and step: the path of `vermis run`. A refusal
/// must be located; a run may finish or report a blow-up.
fn parse_and_step(text: &str, file: &Path) -> Result<(), String> {
    match Scene::parse(text, file) {
        Err(SceneError::Invalid {
            line,
            column,
            field,
            reason,
            ..
        }) => {
            if line == 0 || column == 0 || field.is_empty() || reason.is_empty() {
                return Err(format!(
                    "unlocated error {line}:{column} `{field}`: {reason}"
                ));
            }
            Ok(())
        }
        Err(other) => Err(format!("unexpected error kind: {other}")),
        Ok(scene) => {
            let mut session = Session::new(crate::support::valid(scene));
            for _ in 0..STEPS {
                session.advance();
            }
            match session.status {
                Status::Running | Status::Finished => Ok(()),
                Status::Failed(e) if e.to_string().contains("blew up") => Ok(()),
                Status::Failed(e) => Err(format!("failure without a blow-up report: {e}")),
            }
        }
    }
}

fn shipped() -> Vec<(std::path::PathBuf, String)> {
    crate::support::shipped_scenes()
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("scene text");
            (p, text)
        })
        .collect()
}

/// SplitMix64: a seeded generator, so every case can be replayed from its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// A number to write into a scene: a hostile constant, or a random
    /// magnitude of either sign from 1e-15 to 1e15.
    fn number(&mut self) -> String {
        if self.below(2) == 0 {
            return HOSTILE[self.below(HOSTILE.len())].to_string();
        }
        let exponent = self.below(31) as i32 - 15;
        let mantissa = 1.0 + (self.next() % 9000) as f64 / 1000.0;
        let sign = if self.below(4) == 0 { -1.0 } else { 1.0 };
        format!("{:e}", sign * mantissa * 10f64.powi(exponent))
    }
}

/// Cases of the property test: ~10 s on two cores.
const CASES: u64 = 10_000;

#[test]
fn mutated_shipped_scenes_never_panic() {
    let files = shipped();
    for seed in 0..CASES {
        let mut rng = Rng(seed);
        let (file, text) = &files[rng.below(files.len())];
        let numbers: Vec<(usize, String)> = (0..1 + rng.below(3))
            .map(|_| (rng.next() as usize, rng.number()))
            .collect();
        let variants: Vec<(usize, String)> = (0..rng.below(2))
            .map(|_| {
                (
                    rng.next() as usize,
                    VARIANTS[rng.below(VARIANTS.len())].to_string(),
                )
            })
            .collect();
        let text = replace(text, &number_literals(text), &numbers);
        let text = replace(&text, &variant_words(&text), &variants);
        let outcome = std::panic::catch_unwind(|| parse_and_step(&text, file))
            .unwrap_or_else(|_| Err("panicked".to_string()));
        if let Err(e) = outcome {
            panic!("seed {seed}, {}: {e}\n{text}", file.display());
        }
    }
}

/// What the text mutations insert: typography copied from documents, RON's
/// brackets, quotes and comment marks, and characters of 2, 3 and 4 bytes.
const INSERTS: &[&str] = &[
    "\u{2212}",
    "\u{2013}",
    "\u{a0}",
    "\u{201c}",
    "\u{201d}",
    "\u{2019}",
    "\u{3b5}",
    "\u{feff}",
    "\u{200b}",
    "\u{e9}",
    "\u{2603}",
    "\u{1f41b}",
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "'",
    "/*",
    "*/",
    "//",
    "\\",
    "r#\"",
    "\n",
    "-",
    "1e308",
    "Some(",
];

/// The byte offset of a random character boundary of `text`.
fn boundary(rng: &mut Rng, text: &str) -> usize {
    let count = text.chars().count();
    let k = rng.below(count + 1);
    text.char_indices().nth(k).map_or(text.len(), |(i, _)| i)
}

/// `text` with one to four edits: an insertion, a deleted or doubled run
/// of up to 16 characters, or a character replaced.
fn mutate_text(rng: &mut Rng, text: &str) -> String {
    let mut out = text.to_string();
    for _ in 0..1 + rng.below(4) {
        let at = boundary(rng, &out);
        let run: usize = out[at..]
            .chars()
            .take(1 + rng.below(16))
            .map(char::len_utf8)
            .sum();
        let insert = INSERTS[rng.below(INSERTS.len())];
        match rng.below(4) {
            0 => out.insert_str(at, insert),
            1 => out.replace_range(at..at + run, ""),
            2 => {
                let doubled = out[at..at + run].to_owned();
                out.insert_str(at, &doubled);
            }
            _ => {
                let one = out[at..].chars().next().map_or(0, char::len_utf8);
                out.replace_range(at..at + one, insert);
            }
        }
    }
    out
}

/// Cases of the text mutations: ~10 s on the busy 2-core machine.
const TEXT_CASES: u64 = 5_000;

#[test]
fn mutated_scene_text_never_panics() {
    let mut files = shipped();
    for entry in std::fs::read_dir("tests/scenes/malformed").expect("malformed dir") {
        let path = entry.expect("entry").path();
        if !path.is_file() {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("malformed text");
        files.push((path, text));
    }
    for seed in 0..TEXT_CASES {
        let mut rng = Rng(seed ^ 0x5EED);
        let (file, text) = &files[rng.below(files.len())];
        let text = mutate_text(&mut rng, text);
        let outcome = std::panic::catch_unwind(|| parse_and_step(&text, file))
            .unwrap_or_else(|_| Err("panicked".to_string()));
        if let Err(e) = outcome {
            panic!("seed {seed}, {}: {e}\n{text}", file.display());
        }
    }
}

#[test]
fn the_mutator_finds_the_numbers_and_variants_of_a_scene() {
    let text = "(a: 1.0, b: -2e3, c: x7, d: Spikes, e: SpikesX) // 9";
    let numbers: Vec<&str> = number_literals(text)
        .iter()
        .map(|&(a, b)| &text[a..b])
        .collect();
    assert_eq!(numbers, ["1.0", "-2e3"]);
    let words: Vec<&str> = variant_words(text)
        .iter()
        .map(|&(a, b)| &text[a..b])
        .collect();
    assert_eq!(words, ["Spikes"]);
}
