//! The terrain as a curve y = h(x) parametrised by arc length s (spec 02
//! §2.1: x = x(s), y = h(x(s)), tan β = dy/dx).
//!
//! Three kinds, one interface:
//! - a straight line through the origin (Flat, Slope): closed forms, no ends;
//! - a polyline of given vertices: straight between them, β per segment;
//! - a formula sampled densely: the same polyline (it is the collider the
//!   points ride on, so arc lengths are chord sums, which differ from the
//!   curve's by κ² d³/24 per segment, ~1e-9 at the node spacing used), with
//!   β and curvature from the formula's derivatives at the nodes,
//!   interpolated linearly between them.
//!
//! The arc-length origin s = 0 is at x = 0 when the profile covers it, else
//! at its first vertex: a worm's `start` is the head's s (docs/src/scenes.md).

use super::expression::{Formula, FormulaError};

/// Intervals a formula is sampled with per unit of x, at least: a short
/// interval gets `MIN_FORMULA_INTERVALS` (finer), and one that would
/// need more than [`MAX_FORMULA_INTERVALS`] is refused
/// ([`ProfileError::TooLong`]), never sampled more coarsely.
pub const FORMULA_INTERVALS_PER_UNIT: f64 = 200.0;
/// Fewest intervals a formula is sampled with.
const MIN_FORMULA_INTERVALS: usize = 1024;
/// Most intervals a formula is sampled with: the collider's segments and
/// the tables are this long (a few MB at most).
pub const MAX_FORMULA_INTERVALS: usize = 1 << 18;
/// The steepest inclination a profile may have anywhere. Past it the normal
/// contact carries under 9 % of a point's weight and the spikes, pushing
/// along the tangent, hold the worm up almost alone; the book's hills stay
/// below 63° (Example 2.36's y = x + 0.95 sin x).
pub const MAX_INCLINATION_DEGREES: f64 = 85.0;

/// A segment hint that says "not known yet": the search starts afresh.
pub const NO_SEGMENT: usize = usize::MAX;

/// Most steps of the foot's iteration ([`Profile::foot`]): on the
/// steepest, tightest profile allowed it still converges within them.
const FOOT_STEPS: usize = 12;
/// The foot's iteration stops at a step below this, relative to the arc length.
const FOOT_ROUND_OFF: f64 = 1e-15;

/// Step of the difference quotient for h', relative to the node spacing:
/// truncation (δ² h'''/6) and rounding (ε h/δ) both stay below 1e-9 on
/// profiles of order one (h'' takes the node spacing itself).
const SLOPE_STEP: f64 = 0.01;

/// Why a profile was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// Fewer than two vertices.
    #[error("a polyline needs at least two points, got {0}")]
    TooFewPoints(usize),
    /// A vertex that is not a finite number.
    #[error("point {index} is not finite: ({x}, {y})")]
    NotFinite {
        /// The vertex.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// x going back: the profile hangs over itself.
    #[error(
        "point {index} at x = {x} lies behind the one before it (x = {before}): an overhang; x must increase along the profile"
    )]
    Overhang {
        /// The vertex.
        index: usize,
        /// Its x.
        x: f64,
        /// The previous vertex's x.
        before: f64,
    },
    /// A vertical step: inclination 90°.
    #[error(
        "point {index} has the same x = {x} as the one before it: a vertical wall (90°); inclinations must stay below 90°"
    )]
    Vertical {
        /// The vertex.
        index: usize,
        /// Its x.
        x: f64,
    },
    /// Steeper than [`MAX_INCLINATION_DEGREES`].
    #[error(
        "the terrain is {degrees:.2}° steep at x = {x}; inclinations must stay within ±{MAX_INCLINATION_DEGREES}°"
    )]
    TooSteep {
        /// The vertex a too steep segment ends at (polylines).
        index: Option<usize>,
        /// Where.
        x: f64,
        /// Its inclination.
        degrees: f64,
    },
    /// The formula did not parse.
    #[error("{0}")]
    Formula(#[from] FormulaError),
    /// An empty or reversed interval.
    #[error("`to` = {to} must be greater than `from` = {from}")]
    EmptyRange {
        /// from.
        from: f64,
        /// to.
        to: f64,
    },
    /// A formula's interval too long to sample at
    /// [`FORMULA_INTERVALS_PER_UNIT`] within [`MAX_FORMULA_INTERVALS`].
    #[error(
        "[from, to] = [{from}, {to}] is {:.6} long; a formula is sampled {FORMULA_INTERVALS_PER_UNIT} times per unit of x in at most {MAX_FORMULA_INTERVALS} intervals, so [from, to] may be at most {:.2} long (a longer terrain can be a Polyline or a File)",
        to - from,
        MAX_FORMULA_INTERVALS as f64 / FORMULA_INTERVALS_PER_UNIT
    )]
    TooLong {
        /// from.
        from: f64,
        /// to.
        to: f64,
    },
    /// The formula is not finite (or its slope is infinite) somewhere.
    #[error(
        "h(x) {what} at x = {x}: the terrain must be a finite, non-vertical curve on [from, to]"
    )]
    FormulaNotFinite {
        /// Where.
        x: f64,
        /// What is not finite.
        what: &'static str,
    },
}

/// Nodes of a polyline or a sampled formula, x increasing.
#[derive(Clone, Debug, Default, PartialEq)]
struct Nodes {
    x: Vec<f64>,
    y: Vec<f64>,
    s: Vec<f64>,
    /// tan β at the node (formulas only; polylines use their segments).
    slope: Vec<f64>,
    /// Curvature h''/(1 + h'²)^{3/2} at the node (formulas only).
    curvature: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq)]
enum Curve {
    Line { beta: f64 },
    Polyline(Nodes),
    Smooth(Nodes),
}

/// A terrain profile, built once per scene and shared by physics, theory,
/// controllers and the app.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    curve: Curve,
}

/// A point of the terrain: where it is and how it is inclined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    /// Arc length.
    pub s: f64,
    /// x.
    pub x: f64,
    /// y = h(x).
    pub y: f64,
    /// The forward unit tangent (cos β, sin β), β the inclination (> 0
    /// uphill in the direction of growing x). A hill step needs it for
    /// every point, and β's trigonometry was a tenth of the step.
    pub tangent: [f64; 2],
}

impl Place {
    /// The inclination β (radians, > 0 uphill in the direction of growing x).
    pub fn beta(&self) -> f64 {
        self.tangent[1].atan2(self.tangent[0])
    }

    /// sin β: the share of a weight that acts down the terrain.
    pub fn sin_beta(&self) -> f64 {
        self.tangent[1]
    }

    /// The upward unit normal (−sin β, cos β).
    pub fn normal(&self) -> [f64; 2] {
        let [cos, sin] = self.tangent;
        [-sin, cos]
    }
}

impl Profile {
    /// Level ground, y = 0, s = x.
    pub fn flat() -> Self {
        Self::line(0.0)
    }

    /// A straight line through the origin at inclination `beta` (radians).
    pub fn line(beta: f64) -> Self {
        Self {
            curve: Curve::Line { beta },
        }
    }

    /// A polyline through `points`, x strictly increasing.
    pub fn polyline(points: &[(f64, f64)]) -> Result<Self, ProfileError> {
        if points.len() < 2 {
            return Err(ProfileError::TooFewPoints(points.len()));
        }
        for (index, &(x, y)) in points.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err(ProfileError::NotFinite { index, x, y });
            }
            if index > 0 {
                let before = points[index - 1].0;
                if x == before {
                    return Err(ProfileError::Vertical { index, x });
                }
                if x < before {
                    return Err(ProfileError::Overhang { index, x, before });
                }
            }
        }
        for (index, pair) in points.windows(2).enumerate() {
            too_steep(pair[0], pair[1], Some(index + 1))?;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        Ok(Self {
            curve: Curve::Polyline(Nodes::with_arc_lengths(x, y, Vec::new(), Vec::new())),
        })
    }

    /// The formula y = h(x) on [from, to], sampled densely.
    pub fn function(text: &str, from: f64, to: f64) -> Result<Self, ProfileError> {
        let formula = Formula::parse(text)?;
        if !(from.is_finite() && to.is_finite() && to > from) {
            return Err(ProfileError::EmptyRange { from, to });
        }
        let needed = ((to - from) * FORMULA_INTERVALS_PER_UNIT).ceil();
        if needed > MAX_FORMULA_INTERVALS as f64 {
            return Err(ProfileError::TooLong { from, to });
        }
        let intervals = (needed as usize).max(MIN_FORMULA_INTERVALS);
        let spacing = (to - from) / intervals as f64;
        let mut nodes = Nodes::default();
        for k in 0..=intervals {
            let x = if k == intervals {
                to
            } else {
                from + k as f64 * spacing
            };
            let y = formula.at(x);
            let fail = |what| Err(ProfileError::FormulaNotFinite { x, what });
            if !y.is_finite() {
                return fail("is not finite");
            }
            // One-sided at the ends: the formula need not exist beyond them.
            let side = match k {
                0 => 1.0,
                _ if k == intervals => -1.0,
                _ => 0.0,
            };
            let slope = derivative(&formula, x, SLOPE_STEP * spacing, side, 1);
            let second = derivative(&formula, x, spacing, side, 2);
            if !(slope.is_finite() && second.is_finite()) {
                return fail("has no finite slope");
            }
            let degrees = slope.atan().to_degrees();
            if degrees.abs() > MAX_INCLINATION_DEGREES {
                return Err(ProfileError::TooSteep {
                    index: None,
                    x,
                    degrees,
                });
            }
            if let (Some(&x0), Some(&y0)) = (nodes.x.last(), nodes.y.last()) {
                too_steep((x0, y0), (x, y), None)?;
            }
            nodes.x.push(x);
            nodes.y.push(y);
            nodes.slope.push(slope);
            nodes
                .curvature
                .push(second / (1.0 + slope * slope).powf(1.5));
        }
        let Nodes {
            x,
            y,
            slope,
            curvature,
            ..
        } = nodes;
        Ok(Self {
            curve: Curve::Smooth(Nodes::with_arc_lengths(x, y, slope, curvature)),
        })
    }

    /// The terrain at arc length `s`; beyond the ends of a finite profile,
    /// its end tangents continued.
    pub fn at(&self, s: f64) -> Place {
        match &self.curve {
            Curve::Line { beta } => {
                let (sin, cos) = beta.sin_cos();
                Place {
                    s,
                    x: s * cos,
                    y: s * sin,
                    tangent: [cos, sin],
                }
            }
            Curve::Polyline(nodes) | Curve::Smooth(nodes) => {
                let (k, u) = nodes.segment(&nodes.s, s);
                self.place_on(nodes, k, u, s)
            }
        }
    }

    /// The arc length of the terrain point above `x`.
    pub fn arc_length_at(&self, x: f64) -> f64 {
        match &self.curve {
            Curve::Line { beta } => x / beta.cos(),
            Curve::Polyline(nodes) | Curve::Smooth(nodes) => {
                let (k, u) = nodes.segment(&nodes.x, x);
                lerp(nodes.s[k], nodes.s[k + 1], u)
            }
        }
    }

    /// The arc length of the foot of the normal through `centre`: where a
    /// ball centred there touches the terrain, whatever its radius and
    /// however deep it presses in. Newton's steps on g(s) = (c − p(s))·t(s),
    /// s ← s + g/(1 − κh) with h = (c − p)·n the ball's height, from the
    /// point above c_x (exact on a straight piece after one), until they
    /// reach round-off: the links' drive reads its lengths from these feet
    /// every step, so an error left here (three plain steps, without the
    /// curvature's term, left ~1e-9) becomes a jitter of the links. The
    /// plain steps shrink the error only by κh (~5e-3 on the shipped
    /// hills) and took six; Newton's take two or three.
    pub fn foot(&self, centre: [f64; 2]) -> f64 {
        self.foot_place(centre).s
    }

    /// The terrain place at the foot of the normal through `centre`:
    /// [`Self::at`] of [`Self::foot`].
    pub fn foot_place(&self, centre: [f64; 2]) -> Place {
        let mut segment = NO_SEGMENT;
        self.foot_place_near(centre, &mut segment)
    }

    /// [`Self::foot_place`], searching the profile from `segment` (the
    /// segment a point's foot was in the step before, or [`NO_SEGMENT`]),
    /// which it updates: a point moves a fraction of a segment in a step,
    /// and a binary search over a formula's nodes for every point and step
    /// was a hill step's largest cost.
    pub fn foot_place_near(&self, centre: [f64; 2], segment: &mut usize) -> Place {
        let nodes = match &self.curve {
            Curve::Line { beta } => return self.at(centre[0] / beta.cos()),
            Curve::Polyline(nodes) | Curve::Smooth(nodes) => nodes,
        };
        if *segment == NO_SEGMENT {
            *segment = nodes.segment(&nodes.x, centre[0]).0;
        }
        let (k, u) = nodes.segment_from(&nodes.x, centre[0], segment);
        let mut s = lerp(nodes.s[k], nodes.s[k + 1], u);
        for _ in 0..FOOT_STEPS {
            let ([x, y], [tx, ty], curvature) = self.point_tangent_curvature(s, segment);
            let (dx, dy) = (centre[0] - x, centre[1] - y);
            let height = dy * tx - dx * ty;
            let step = (dx * tx + dy * ty) / (1.0 - curvature * height);
            s += step;
            if step.abs() <= FOOT_ROUND_OFF * (1.0 + s.abs()) {
                break;
            }
        }
        let (i, u) = nodes.segment_from(&nodes.s, s, segment);
        self.place_on(nodes, i, u, s)
    }

    /// The place a share `u` along segment `k` of `nodes` (this profile's),
    /// at arc length `s`.
    fn place_on(&self, nodes: &Nodes, k: usize, u: f64, s: f64) -> Place {
        let [x, y] = nodes.point_on(k, u);
        let tangent = match &self.curve {
            Curve::Smooth(_) => unit_tangent(1.0, nodes.slope_at(k, u)),
            _ => {
                let (dx, dy) = nodes.chord(k);
                unit_tangent(dx, dy)
            }
        };
        Place { s, x, y, tangent }
    }

    /// The point at arc length `s`, the unit tangent and the curvature
    /// there, as [`Self::at`] and [`Self::curvature`] have them, without
    /// the inclination's trigonometry and with the segment searched from
    /// `k` outwards (and left in it): the foot's iteration stays within a
    /// segment or two, and a binary search over a formula's nodes and
    /// atan, sin and cos for every step of it were a hill step's largest
    /// cost.
    fn point_tangent_curvature(&self, s: f64, k: &mut usize) -> ([f64; 2], [f64; 2], f64) {
        match &self.curve {
            Curve::Line { beta } => {
                let (sin, cos) = beta.sin_cos();
                ([s * cos, s * sin], [cos, sin], 0.0)
            }
            Curve::Polyline(nodes) => {
                let (i, u) = nodes.segment_from(&nodes.s, s, k);
                let (dx, dy) = nodes.chord(i);
                (nodes.point_on(i, u), unit_tangent(dx, dy), 0.0)
            }
            Curve::Smooth(nodes) => {
                let (i, u) = nodes.segment_from(&nodes.s, s, k);
                let tangent = unit_tangent(1.0, nodes.slope_at(i, u));
                (nodes.point_on(i, u), tangent, nodes.curvature_at(i, u))
            }
        }
    }

    /// Curvature at `s` (1/radius, > 0 where the terrain bends upward); 0
    /// on lines and on a polyline's straight segments.
    pub fn curvature(&self, s: f64) -> f64 {
        match &self.curve {
            Curve::Smooth(nodes) => {
                let (k, u) = nodes.segment(&nodes.s, s);
                nodes.curvature_at(k, u)
            }
            _ => 0.0,
        }
    }

    /// The arc lengths of the profile's ends (infinite for lines).
    pub fn ends(&self) -> (f64, f64) {
        match &self.curve {
            Curve::Line { .. } => (f64::NEG_INFINITY, f64::INFINITY),
            Curve::Polyline(nodes) | Curve::Smooth(nodes) => {
                (nodes.s[0], nodes.s[nodes.s.len() - 1])
            }
        }
    }

    /// The vertices of a finite profile (the collider and the drawing);
    /// none for a line.
    pub fn vertices(&self) -> Option<impl Iterator<Item = [f64; 2]> + '_> {
        match &self.curve {
            Curve::Line { .. } => None,
            Curve::Polyline(nodes) | Curve::Smooth(nodes) => {
                Some(nodes.x.iter().zip(&nodes.y).map(|(&x, &y)| [x, y]))
            }
        }
    }

    /// Whether the profile is a straight line (Flat or Slope).
    pub fn is_line(&self) -> bool {
        matches!(self.curve, Curve::Line { .. })
    }
}

impl Nodes {
    /// Arc lengths as chord sums, zero at x = 0 when covered, else at the first vertex.
    fn with_arc_lengths(x: Vec<f64>, y: Vec<f64>, slope: Vec<f64>, curvature: Vec<f64>) -> Self {
        let mut s = vec![0.0; x.len()];
        for k in 1..x.len() {
            s[k] = s[k - 1] + (x[k] - x[k - 1]).hypot(y[k] - y[k - 1]);
        }
        let mut nodes = Self {
            x,
            y,
            s,
            slope,
            curvature,
        };
        if nodes.x[0] < 0.0 && 0.0 <= nodes.x[nodes.x.len() - 1] {
            let (k, u) = nodes.segment(&nodes.x, 0.0);
            let origin = lerp(nodes.s[k], nodes.s[k + 1], u);
            nodes.s.iter_mut().for_each(|s| *s -= origin);
        }
        nodes
    }

    /// The segment k and the fraction u along it of `value` in the
    /// increasing table `table` (u outside [0, 1] beyond the ends).
    fn segment(&self, table: &[f64], value: f64) -> (usize, f64) {
        let last = table.len() - 2;
        let k = table
            .partition_point(|&t| t <= value)
            .saturating_sub(1)
            .min(last);
        (k, (value - table[k]) / (table[k + 1] - table[k]))
    }

    /// [`Self::segment`] searched from segment `k` outwards, which it
    /// updates: cheap where the value moved little since.
    fn segment_from(&self, table: &[f64], value: f64, k: &mut usize) -> (usize, f64) {
        let last = table.len() - 2;
        let mut i = (*k).min(last);
        while i > 0 && value < table[i] {
            i -= 1;
        }
        while i < last && value >= table[i + 1] {
            i += 1;
        }
        *k = i;
        (i, (value - table[i]) / (table[i + 1] - table[i]))
    }

    /// The point a share `u` along segment `k`.
    fn point_on(&self, k: usize, u: f64) -> [f64; 2] {
        [
            lerp(self.x[k], self.x[k + 1], u),
            lerp(self.y[k], self.y[k + 1], u),
        ]
    }

    /// Segment `k` as a vector (dx, dy).
    fn chord(&self, k: usize) -> (f64, f64) {
        (self.x[k + 1] - self.x[k], self.y[k + 1] - self.y[k])
    }

    /// A formula's slope h'(x) a share `u` along segment `k`, held at
    /// the ends' values beyond them.
    fn slope_at(&self, k: usize, u: f64) -> f64 {
        lerp(self.slope[k], self.slope[k + 1], u.clamp(0.0, 1.0))
    }

    /// A formula's curvature a share `u` along segment `k` (see [`Self::slope_at`]).
    fn curvature_at(&self, k: usize, u: f64) -> f64 {
        lerp(self.curvature[k], self.curvature[k + 1], u.clamp(0.0, 1.0))
    }
}

/// The `order`-th derivative (1 or 2) of `formula` at `x` by second-order
/// differences of step `delta`: central for `side` = 0, one-sided towards
/// `side`'s sign at the ends of the range.
fn derivative(formula: &Formula, x: f64, delta: f64, side: f64, order: u8) -> f64 {
    let f = |k: f64| formula.at(x + k * delta);
    match (side == 0.0, order) {
        (true, 1) => (f(1.0) - f(-1.0)) / (2.0 * delta),
        (true, _) => (f(1.0) - 2.0 * f(0.0) + f(-1.0)) / (delta * delta),
        (false, 1) => side * (-3.0 * f(0.0) + 4.0 * f(side) - f(2.0 * side)) / (2.0 * delta),
        (false, _) => (f(0.0) - 2.0 * f(side) + f(2.0 * side)) / (delta * delta),
    }
}

/// Refuses a chord steeper than [`MAX_INCLINATION_DEGREES`].
fn too_steep(a: (f64, f64), b: (f64, f64), index: Option<usize>) -> Result<(), ProfileError> {
    let degrees = (b.1 - a.1).atan2(b.0 - a.0).to_degrees();
    if degrees.abs() > MAX_INCLINATION_DEGREES {
        return Err(ProfileError::TooSteep {
            index,
            x: b.0,
            degrees,
        });
    }
    Ok(())
}

/// The unit vector along (dx, dy): a square root, not `hypot` (whose
/// overflow guard a terrain's slopes never need, at several times the cost).
fn unit_tangent(dx: f64, dy: f64) -> [f64; 2] {
    let length = (dx * dx + dy * dy).sqrt();
    [dx / length, dy / length]
}

fn lerp(a: f64, b: f64, u: f64) -> f64 {
    a + (b - a) * u
}
