//! The link programs l_j(t) that the theory and the drives read.

/// Length of one link and its first two time derivatives at one instant.
///
/// Units: length, length per time, length per time². `accel` may jump (the
/// book's D² class, spec 01 §0); the theory only needs it piecewise.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkState {
    /// l_j.
    pub length: f64,
    /// l̇_j.
    pub rate: f64,
    /// l̈_j.
    pub accel: f64,
}

/// A prescribed link program: the kinematic gait (j, t) ↦ l_j(t) of spec 01 §4.1.
///
/// Index `j` is 0-based: `link(0, t)` is the book's link 1 between the head
/// and point 1.
pub trait LinkProgram: Send + Sync {
    /// Number of links n = N − 1.
    fn link_count(&self) -> usize;

    /// l_j(t), l̇_j(t), l̈_j(t) of link `j` (0-based) at time `t`.
    fn link(&self, j: usize, t: f64) -> LinkState;

    /// Every link at time `t` into `out` (resized to the link count). Programs
    /// that share work between links (a constructed gait's bump) override it:
    /// the theory evaluates all links many times per simulation step.
    fn links(&self, t: f64, out: &mut Vec<LinkState>) {
        out.clear();
        out.extend((0..self.link_count()).map(|j| self.link(j, t)));
    }

    /// The first time after `t` at which the program may not be smooth (l̈
    /// or even l̇ jumps: gait-step boundaries, link onsets), or ∞. The
    /// theory splits its sub-steps there, which keeps its integration second
    /// order, and applies the velocity jump a rate jump implies.
    fn next_break(&self, _t: f64) -> f64 {
        f64::INFINITY
    }

    /// The period T of the gait once every link has started.
    fn period(&self) -> f64;

    /// The time over which the rates change by their own size: the gait step
    /// T/N of the book's gaits (the default), where the resting set moves on
    /// by one point. The central equation takes 500 sub-steps per scale.
    fn time_scale(&self) -> f64 {
        self.period() / (self.link_count() + 1) as f64
    }

    /// The time from which the program is T-periodic (0 unless links start late).
    fn periodic_from(&self) -> f64 {
        0.0
    }

    /// Whether the set of points with the largest Ṡ_i changes only at
    /// [`Self::next_break`]s (a constructed gait's resting block), so that
    /// the head of a worm that never skids moves with one of them from
    /// break to break. Smooth gaits' maxima cross anywhere.
    fn resting_fixed_between_breaks(&self) -> bool {
        false
    }

    /// Whether every l̇_j is constant between [`Self::next_break`]s
    /// (lengths piecewise linear, commanded rates): on a straight terrain σ
    /// is then constant over a piece, and without drag the central equation
    /// solves it in one step per half-piece, exactly.
    fn rates_constant_between_breaks(&self) -> bool {
        false
    }
}
