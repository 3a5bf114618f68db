//! The searched scene fields (`--param`), by the sweep's path syntax.
//!
//! - `PATH=LO..HI`: a number in [LO, HI]. A field the scene reads as an
//!   integer (RON refuses a fraction there, e.g. `worms[0].gait.resting`)
//!   is searched exactly: every whole number in the range is tried.
//! - `PATH=V1,V2,…`: an enumerated choice, numbers or variant names
//!   (`worms[0].gait.wave=HeadToTail,TailToHead`).
//!
//! Integers and choices are enumerated, not relaxed: CMA-ES runs over the
//! continuous fields once per combination of them. A rounded integer would
//! make the objective a staircase that CMA-ES's step size cannot resolve,
//! and a count like the resting points a has a handful of values.

use std::fmt;

use crate::scene::Scene;
use crate::scene::overrides::{set_number, set_word};

/// Combinations of integer and enumerated values an optimisation may try.
pub const MAX_COMBINATIONS: usize = 256;

/// A value written into the scene text.
#[derive(Clone, Debug, PartialEq)]
pub enum Setting {
    /// A number literal.
    Number(f64),
    /// A variant name.
    Word(String),
}

impl Setting {
    /// `0.25` is a number, `HeadToTail` a word.
    pub fn parse(s: &str) -> Self {
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Self::Number(v),
            _ => Self::Word(s.trim().to_string()),
        }
    }

    /// `text` with this value at `path`.
    pub fn apply(&self, text: &str, path: &str) -> Result<String, String> {
        match self {
            Self::Number(v) => set_number(text, path, *v),
            Self::Word(w) => set_word(text, path, w),
        }
    }
}

impl fmt::Display for Setting {
    /// Numbers as Rust prints f64 (the shortest text that reads back
    /// exactly), so `best.ron` and the CSV hold the evaluated values.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Number(v) => write!(f, "{v}"),
            Self::Word(w) => f.write_str(w),
        }
    }
}

/// What values a parameter takes.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    /// A number in [lo, hi], searched by CMA-ES.
    Continuous {
        /// LO.
        lo: f64,
        /// HI.
        hi: f64,
    },
    /// A finite list, each tried (whole numbers of an integer range, or a choice).
    Enumerated(Vec<Setting>),
}

/// One `--param`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The field's path, e.g. `worms[0].gait.amplitude`.
    pub path: String,
    /// Its values.
    pub domain: Domain,
}

impl Param {
    /// Parses `spec` against the scene `text` it will be written into:
    /// the path must name a value the file spells out, of the right kind.
    pub fn parse(spec: &str, text: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("--param `{spec}`: {why}");
        let (path, values) = spec.split_once('=').ok_or_else(|| {
            bad("expected PATH=LO..HI or PATH=V1,V2,…, e.g. worms[0].gait.amplitude=0.05..0.4")
        })?;
        let path = path.trim();
        if path.is_empty() {
            return Err(bad("the path is empty"));
        }
        let domain = match values.split_once("..") {
            Some((lo, hi)) => range(path, lo, hi, text).map_err(|e| bad(&e))?,
            None => choice(path, values, text).map_err(|e| bad(&e))?,
        };
        Ok(Self {
            path: path.to_string(),
            domain,
        })
    }

    /// The box of a continuous parameter.
    pub fn bounds(&self) -> Option<(f64, f64)> {
        match self.domain {
            Domain::Continuous { lo, hi } => Some((lo, hi)),
            Domain::Enumerated(_) => None,
        }
    }
}

/// `LO..HI` at `path`: continuous, or every whole number for an integer field.
fn range(path: &str, lo: &str, hi: &str, text: &str) -> Result<Domain, String> {
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{}` is not a finite number", s.trim()))
    };
    let (lo, hi) = (number(lo)?, number(hi)?);
    if lo >= hi {
        return Err(format!("LO = {lo} must be below HI = {hi}"));
    }
    let fraction = set_number(text, path, lo.floor() + 0.5)?;
    if ron::from_str::<Scene>(&fraction).is_ok() {
        return Ok(Domain::Continuous { lo, hi });
    }
    // RON refuses a fraction here: an integer field, searched exactly.
    let (first, last) = (lo.ceil(), hi.floor());
    let count = last - first + 1.0;
    if count < 1.0 || count > MAX_COMBINATIONS as f64 {
        return Err(format!(
            "`{path}` is an integer field: [{lo}, {hi}] must hold 1 to {MAX_COMBINATIONS} whole numbers"
        ));
    }
    let values = (0..count as usize)
        .map(|k| Setting::Number(first + k as f64))
        .collect();
    Ok(Domain::Enumerated(values))
}

/// `V1,V2,…` at `path`: each must be writable there.
fn choice(path: &str, values: &str, text: &str) -> Result<Domain, String> {
    let settings: Vec<Setting> = values.split(',').map(Setting::parse).collect();
    if settings.len() > MAX_COMBINATIONS {
        return Err(format!("at most {MAX_COMBINATIONS} values"));
    }
    for s in &settings {
        if let Err(e) = ron::from_str::<Scene>(&s.apply(text, path)?) {
            return Err(format!("`{path}` cannot be {s}: {}", e.code));
        }
    }
    Ok(Domain::Enumerated(settings))
}

/// Every combination of the enumerated parameters' values, in `--param`
/// order, the first slowest (one empty combination if there are none).
pub fn combinations(params: &[Param]) -> Result<Vec<Vec<Setting>>, String> {
    let mut all = vec![vec![]];
    for p in params {
        if let Domain::Enumerated(values) = &p.domain {
            if all.len() * values.len() > MAX_COMBINATIONS {
                return Err(format!(
                    "the integer and enumerated parameters make more than {MAX_COMBINATIONS} combinations"
                ));
            }
            all = all
                .iter()
                .flat_map(|prefix| {
                    values
                        .iter()
                        .map(|v| [prefix.clone(), vec![v.clone()]].concat())
                })
                .collect();
        }
    }
    Ok(all)
}

/// A whole point: the continuous values `x` (in order) merged with one
/// combination of the enumerated ones, in `--param` order.
pub fn point(params: &[Param], x: &[f64], combination: &[Setting]) -> Vec<Setting> {
    let (mut x, mut c) = (x.iter(), combination.iter());
    params
        .iter()
        .filter_map(|p| match p.domain {
            Domain::Continuous { .. } => x.next().map(|v| Setting::Number(*v)),
            Domain::Enumerated(_) => c.next().cloned(),
        })
        .collect()
}

/// `text` with every parameter set to its value in `point`.
pub fn write_point(text: &str, params: &[Param], point: &[Setting]) -> Result<String, String> {
    params
        .iter()
        .zip(point)
        .try_fold(text.to_string(), |t, (p, s)| s.apply(&t, &p.path))
}
