//! The exact chain solve: how a kinematic worm's ground shares its load.
//!
//! **Why rapier alone cannot.** Under a kinematic drive the links are
//! rigid, so over a step every point moves as v_i = V + c_i: one unknown
//! V, the c_i fixed by the link rates the drive asks for. Several points
//! can rest at once (a resting block of a gait), and the rigid model fixes
//! only the *sum* of their ground forces. Rapier's projected Gauss–Seidel
//! solves the link rows before the ground rows and spreads a load along a
//! chain only over O(N²) sweeps, so the ground constraints nearest the
//! load saturate before the others see it. A spike of finite strength
//! that saturates gives way (spec 01 §4.3, spec 02 M5), its share falls
//! on the next, and the worm runs away although the spikes together could
//! hold it: measured, a 7-point worm 7 % inside its spike bound ran
//! backwards at −207, and 12 points did not hold at 2048 sweeps.
//!
//! **What this solve does instead.** Before rapier steps, it solves the
//! chain's one degree of freedom exactly. Each point's foot moves along
//! the ground at V + c_i, c_i the sum of the link rates from the head (on
//! a curve the links are arcs of the terrain, the bead-on-a-wire worm of
//! spec 02 §2.1, whose points are held on the profile itself), and so does
//! its body, at v_i = V + c_i. Newton for
//! that one degree of freedom over the step (backward Euler, as rapier's
//! solver is; the link forces do no work on it),
//!
//! ```text
//! Φ(V) = Σ_i [ m_i (v_i − u_i)/dt − F_i + k0 v_i + R_i(v_i) ] ∋ 0,
//! ```
//!
//! with u_i the velocity at the step's start, F_i the impressed forces
//! along the ground (loads, gravity, a user's forces) and R_i the
//! resistance of point i's ground law over the step ([`StepLaw`]): a + k_f v
//! sliding forward, −b + k_b v sliding backward, anything in [−b, a] at
//! rest. Φ is monotone and piecewise linear with its kinks at V = −c_i,
//! where point i rests; the kinks are sorted once and the root found by
//! bisection over them, O(N log N). The points that rest at the root share
//! what the others leave equally, each clipped to its own bound [−a_i,
//! b_i] (water-filling): so the worm holds whenever a stick solution
//! exists, which is all the rigid model decides. The link forces follow
//! from Newton's law point by point from the head. The world impresses
//! all these forces on the bodies; rapier's motors and ground constraints
//! are left only the round-off, and whatever a user's own bodies add.

use crate::theory::ground::StepLaw;

/// Velocities closer than this to a point's rest, relative to the rest
/// length per step, count as rest: the link rates the drive asks for carry
/// the motors' tracking errors (round-off, ~1e-13 l0 a step), and a
/// resting block's points must rest together.
const REST_TOLERANCE: f64 = 1e-9;

/// One mass point of a rigid chain, for the coming step. Velocities and
/// forces are along the ground, forward positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainPoint {
    /// Mass m_i.
    pub mass: f64,
    /// Velocity u_i at the step's start.
    pub velocity: f64,
    /// Impressed force F_i over the step (loads, gravity, a user's forces).
    pub force: f64,
    /// c_i: the foot's velocity at the step's end relative to the head's,
    /// from the link rates (0 for the head).
    pub offset: f64,
    /// The cosine between the link ahead of the point (towards the head)
    /// and the ground under it: the share of that link's force along the
    /// ground (1 on a straight terrain; unused for the head).
    pub link_ahead: f64,
    /// The same for the link behind the point (unused for the tail).
    pub link_behind: f64,
    /// Stokes drag k0: a force −k0 v.
    pub drag: f64,
    /// The ground law over the step.
    pub law: StepLaw,
}

impl ChainPoint {
    /// The velocity at the step's end for the head's `speed`.
    fn velocity_at(&self, speed: f64) -> f64 {
        speed + self.offset
    }

    /// The head's speed at which this point rests.
    fn kink(&self) -> f64 {
        -self.offset
    }
}

/// The chain's motion and forces over one step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainSolution {
    /// V: the head's velocity at the step's end.
    pub speed: f64,
    /// v_i = V + c_i: the points' velocities at the step's end.
    pub velocities: Vec<f64>,
    /// Ground force g_i of every point, forward positive.
    pub ground: Vec<f64>,
    /// Whether the point rests at the step's end (its ground force within
    /// its bounds, not at a sliding value).
    pub resting: Vec<bool>,
    /// Link force μ_j, tension positive, link 1 (behind the head) first.
    pub links: Vec<f64>,
}

/// The solve with its buffers, reused step after step (no allocation once
/// the chain's size is known).
#[derive(Clone, Debug, Default)]
pub struct ChainSolver {
    /// The chain of the coming step: fill it, then [`Self::solve`].
    pub points: Vec<ChainPoint>,
    /// The last solution.
    pub solution: ChainSolution,
    /// Point indices with a ground law, by their kink −c_i.
    order: Vec<usize>,
    /// Groups of `order` that rest together: (start, end) ranges.
    groups: Vec<(usize, usize)>,
    /// The water-filling's candidate levels.
    levels: Vec<f64>,
}

/// Where a point stands against a trial V: which side of its kink.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Side {
    Forward,
    Rest,
    Backward,
}

/// Where the root of Φ lies among the sorted kink groups.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Root {
    /// At this group's kink: its points rest.
    At(usize),
    /// Strictly below this group's kink and above the one before (the
    /// group count: above every kink).
    Below(usize),
}

impl Root {
    /// The side of group `g`'s points.
    fn side(self, g: usize) -> Side {
        match self {
            Root::At(r) if g == r => Side::Rest,
            Root::At(r) | Root::Below(r) if g < r => Side::Forward,
            _ => Side::Backward,
        }
    }
}

/// Velocities closer than this count as the same, for a step of `dt` and
/// rest lengths of about `length`: 1e-9 of a rest length
/// per step.
pub fn rest_tolerance(dt: f64, length: f64) -> f64 {
    REST_TOLERANCE * length / dt
}

/// The smallest cosine between a link and the ground under its front
/// point that the solve divides by: the link's tension is the force it
/// passes along the ground over this cosine, 20× that force at 0.05 (87°
/// off the ground). A chain folded this far has left the bead-on-a-wire
/// worm of spec 02 §2.1; the world stops the run instead of solving it
/// ([`ChainSolver::skewed_link`]).
pub const MIN_LINK_COSINE: f64 = 0.05;

impl ChainSolver {
    /// The first link j (0: the one behind the head) whose cosine to the
    /// ground under its front point is below [`MIN_LINK_COSINE`], and that
    /// cosine: [`Self::solve`] must not be asked to divide by it.
    pub fn skewed_link(&self) -> Option<(usize, f64)> {
        let links = self.points.len().saturating_sub(1);
        (self.points[..links]
            .iter()
            .map(|p| p.link_behind)
            .enumerate())
        .find(|(_, cosine)| cosine.is_nan() || *cosine < MIN_LINK_COSINE)
    }

    /// Solves the chain in [`Self::points`] over a step of `dt` whose rest
    /// lengths are about `length` (the tolerance's scale).
    pub fn solve(&mut self, dt: f64, length: f64) -> &ChainSolution {
        let tolerance = rest_tolerance(dt, length);
        self.sort_kinks(tolerance);
        let (speed, root) = self.root(dt);
        self.forces(speed, root, dt);
        &self.solution
    }

    /// Sorts the points with a ground law by their kinks and groups kinks
    /// closer than `tolerance` to their group's first.
    fn sort_kinks(&mut self, tolerance: f64) {
        let points = &self.points;
        self.order.clear();
        self.order
            .extend((0..points.len()).filter(|&i| points[i].law != StepLaw::NONE));
        self.order
            .sort_unstable_by(|&i, &j| points[i].kink().total_cmp(&points[j].kink()));
        self.groups.clear();
        let mut start = 0;
        for k in 1..=self.order.len() {
            let first = points[self.order[start]].kink();
            if k == self.order.len() || points[self.order[k]].kink() - first > tolerance {
                self.groups.push((start, k));
                start = k;
            }
        }
    }

    /// The kink of group `g`: V at which its points rest.
    fn kink(&self, g: usize) -> f64 {
        self.points[self.order[self.groups[g].0]].kink()
    }

    /// V and where it lies among the kinks.
    fn root(&self, dt: f64) -> (f64, Root) {
        // The first group whose kink is not below the root: Φ's upper
        // value there is ≥ 0 (Φ is monotone).
        let (mut lo, mut hi) = (0, self.groups.len());
        while lo < hi {
            let g = (lo + hi) / 2;
            if self.residual(self.kink(g), Root::At(g), dt).1 >= 0.0 {
                hi = g;
            } else {
                lo = g + 1;
            }
        }
        if lo < self.groups.len() && self.residual(self.kink(lo), Root::At(lo), dt).0 <= 0.0 {
            return (self.kink(lo), Root::At(lo));
        }
        let (slope, intercept) = self.affine(Root::Below(lo), dt);
        (-intercept / slope, Root::Below(lo))
    }

    /// Φ at V = `speed` with the points on the sides `root` gives: its
    /// lower and upper value (they differ where a group rests).
    fn residual(&self, speed: f64, root: Root, dt: f64) -> (f64, f64) {
        let base = self.inertia_sum(speed, dt);
        let mut range = (base, base);
        for (g, &(start, end)) in self.groups.iter().enumerate() {
            for &i in &self.order[start..end] {
                let p = &self.points[i];
                let (lo, hi) = resistance(&p.law, root.side(g), p.velocity_at(speed));
                range = (range.0 + lo, range.1 + hi);
            }
        }
        range
    }

    /// Σ [m_i (v_i − u_i)/dt − F_i + k0 v_i] over all points at V = `speed`.
    fn inertia_sum(&self, speed: f64, dt: f64) -> f64 {
        self.points
            .iter()
            .map(|p| {
                let v = p.velocity_at(speed);
                p.mass * (v - p.velocity) / dt - p.force + p.drag * v
            })
            .sum()
    }

    /// Φ as slope·V + intercept between two kinks (`root` is a
    /// [`Root::Below`]), where every point slides one way.
    fn affine(&self, root: Root, dt: f64) -> (f64, f64) {
        let (mut slope, mut intercept) = (0.0, 0.0);
        let mut add = |p: &ChainPoint, constant: f64, damping: f64| {
            slope += damping;
            intercept += constant + damping * p.offset;
        };
        for p in &self.points {
            add(p, -p.mass * p.velocity / dt - p.force, p.mass / dt + p.drag);
        }
        for (g, &(start, end)) in self.groups.iter().enumerate() {
            for &i in &self.order[start..end] {
                let p = &self.points[i];
                match root.side(g) {
                    Side::Forward => add(p, p.law.backward, p.law.forward_drag),
                    _ => add(p, -p.law.forward, p.law.backward_drag),
                }
            }
        }
        (slope, intercept)
    }

    /// Fills the solution: velocities, ground forces (a resting group
    /// sharing what the others leave) and link forces.
    fn forces(&mut self, speed: f64, root: Root, dt: f64) {
        let n = self.points.len();
        let s = &mut self.solution;
        s.speed = speed;
        s.velocities.clear();
        s.velocities
            .extend(self.points.iter().map(|p| p.velocity_at(speed)));
        s.ground.clear();
        s.ground.resize(n, 0.0);
        s.resting.clear();
        s.resting.resize(n, false);
        for (g, &(start, end)) in self.groups.iter().enumerate() {
            let side = root.side(g);
            if side == Side::Rest {
                continue;
            }
            for &i in &self.order[start..end] {
                let p = &self.points[i];
                s.ground[i] = -resistance(&p.law, side, s.velocities[i]).0;
            }
        }
        if let Root::At(r) = root {
            self.share(r, speed, dt);
        }
        let s = &mut self.solution;
        s.links.clear();
        let mut behind = 0.0;
        for (i, p) in self.points.iter().enumerate().take(n.saturating_sub(1)) {
            let v = s.velocities[i];
            let ahead = if i == 0 { 0.0 } else { behind * p.link_ahead };
            let rest = p.force + s.ground[i] - p.drag * v - p.mass * (v - p.velocity) / dt;
            behind = (ahead + rest) / p.link_behind;
            s.links.push(behind);
        }
    }

    /// The resting group `r` carries what the chain needs beyond the
    /// sliding points' forces (Σ g_i), shared equally and clipped to
    /// each point's bounds [−a_i, b_i].
    fn share(&mut self, r: usize, speed: f64, dt: f64) {
        let (start, end) = self.groups[r];
        let sliding: f64 = self.solution.ground.iter().sum();
        let needed = self.inertia_sum(speed, dt) - sliding;
        let members = &self.order[start..end];
        let points = &self.points;
        let bounds = |i: usize| (-points[i].law.backward, points[i].law.forward);
        self.levels.clear();
        for &i in members {
            let (lo, hi) = bounds(i);
            self.levels
                .extend([lo, hi].into_iter().filter(|b| b.is_finite()));
        }
        self.levels.sort_unstable_by(f64::total_cmp);
        let total = |level: f64| -> f64 {
            members
                .iter()
                .map(|&i| {
                    let (lo, hi) = bounds(i);
                    level.clamp(lo, hi)
                })
                .sum()
        };
        // The last candidate level whose total does not exceed the need:
        // between it and the next the total is affine in the level.
        let k = self.levels.partition_point(|&l| total(l) <= needed);
        let below = if k == 0 {
            f64::NEG_INFINITY
        } else {
            self.levels[k - 1]
        };
        let above = self.levels.get(k).copied().unwrap_or(f64::INFINITY);
        let (mut fixed, mut free) = (0.0, 0.0);
        for &i in members {
            let (lo, hi) = bounds(i);
            if hi <= below {
                fixed += hi;
            } else if lo >= above {
                fixed += lo;
            } else {
                free += 1.0;
            }
        }
        let level = if free == 0.0 {
            below
        } else {
            (needed - fixed) / free
        };
        for &i in members {
            let (lo, hi) = bounds(i);
            self.solution.ground[i] = level.clamp(lo, hi);
            self.solution.resting[i] = true;
        }
    }
}

/// A point's resistance −g on `side` of its kink at velocity `v`: one
/// value sliding, the range [−b, a] at rest.
fn resistance(law: &StepLaw, side: Side, v: f64) -> (f64, f64) {
    match side {
        Side::Forward => {
            let r = law.backward + law.forward_drag * v;
            (r, r)
        }
        Side::Backward => {
            let r = -law.forward + law.backward_drag * v;
            (r, r)
        }
        Side::Rest => (-law.forward, law.backward),
    }
}
