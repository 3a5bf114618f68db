//! Tangential ground laws of one contact point, as bounds on the ground force.
//!
//! Every law here is a *bounded velocity constraint*: over a time step the
//! ground force g (positive = forward) takes whatever value in [−a, b] brings
//! the point to rest, and saturates at a bound when it cannot. The bounds
//! depend only on the point's state at the start of the step:
//!
//! | state | a (largest backward force) | b (largest forward force) |
//! |---|---|---|
//! | at rest | max(F0+, F+) | max(F0−, F−) |
//! | sliding forward | F+ | max(F0−, F−) |
//! | sliding backward | max(F0+, F+) | F− |
//!
//! This is the exact Coulomb law (3.1) of spec 02 §3.2 on a time grid: a
//! point at rest stays at rest while the other forces f stay within
//! [−max(F0−,F−), max(F0+,F+)] (stiction; with F0± < F± sliding friction
//! itself holds the point, Filippov sticking, so SLIDY does not chatter);
//! otherwise it breaks loose. A sliding point feels ∓F± until its velocity
//! would cross zero inside a step, where the constraint stops it exactly
//! instead of letting it chatter about v = 0. Special cases:
//! - the ideal spike (spec 01 (2.12)–(2.14)): F0− = ∞, everything else 0,
//!   so g = max(0, needed): the ratchet;
//! - a spike of finite strength λ̂ (spec 01 §4.3, (2.39); spec 02 M5):
//!   F0− = λ̂, everything else 0. It holds while the force it must carry
//!   stays ≤ λ̂; beyond that it gives way and the point slides backward
//!   freely, until its velocity would turn forward and the spike catches
//!   again. (A rigid-plastic spike that slides back *against* λ̂ is the
//!   Coulomb law (λ̂, 0, λ̂, 0), which scenes can write.)
//!
//! The viscous law (STOKY) is a damper, −k(v) v, solved implicitly.
//! Both the rapier ground constraints (`physics::ground`) and the reference
//! integrators take their [`StepLaw`] from here.

/// Anisotropic Coulomb friction of one contact point, in force units (spec 02 M4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coulomb {
    /// F0−: the largest forward force stiction can exert on a point at rest.
    pub static_backward: f64,
    /// F0+: the largest backward force stiction can exert on a point at rest.
    pub static_forward: f64,
    /// F−: the forward force on a point sliding backward.
    pub backward: f64,
    /// F+: the backward force on a point sliding forward.
    pub forward: f64,
}

impl Coulomb {
    /// A spike of strength λ̂ (spec 02 M5: F0− = λ̂, F0+ = F± = 0): holds
    /// up to λ̂, then slides back without resistance.
    pub fn finite_spike(strength: f64) -> Self {
        Self {
            static_backward: strength,
            static_forward: 0.0,
            backward: 0.0,
            forward: 0.0,
        }
    }
}

/// How a contact point moves relative to the ground at the start of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Slip {
    /// At rest.
    #[default]
    Resting,
    /// Sliding forward.
    Forward,
    /// Sliding backward.
    Backward,
}

/// Anisotropic viscous friction (STOKY, spec 02 §3.5, M6): r = −k(v) v
/// with k = k+ forward, k− backward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscous {
    /// k−: resistance to backward motion.
    pub backward: f64,
    /// k+: resistance to forward motion.
    pub forward: f64,
}

/// The tangential law of one contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroundLaw {
    /// No tangential force (points without spikes).
    Frictionless,
    /// The ideal spike: ẋ ≥ 0, reaction ≥ 0 (spec 01 (2.12)).
    Ratchet,
    /// Dry friction (stiction and sliding).
    Coulomb(Coulomb),
    /// Viscous friction.
    Viscous(Viscous),
}

/// The ground force of one step as a function of the point's velocity v at
/// the step's end (an implicit, monotone law):
///
/// ```text
/// g(v) = −a − k_f v  (v > 0),   b − k_b v  (v < 0),   any value in [−a, b]  (v = 0)
/// ```
///
/// Coulomb laws set the bounds (a, b) from the slip state (table above),
/// the ratchet is a = 0, b = ∞, the viscous law a = b = 0 with k_f = k+,
/// k_b = k−.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLaw {
    /// a: the largest backward force (resisting forward motion).
    pub backward: f64,
    /// b: the largest forward force (resisting backward motion).
    pub forward: f64,
    /// k_f, k_b: viscous resistance while moving forward, backward.
    pub forward_drag: f64,
    /// k−: drag while moving backward.
    pub backward_drag: f64,
}

impl GroundLaw {
    /// This law with a brake's forward sliding friction `friction` added
    /// to its dry friction (F+ and F0+ grow by it): HILLY 2's brake, which
    /// acts on the sliding spikes of a cycle (spec 02 §2.5), and a scene's
    /// constant `Brake`. The ideal spike becomes the ratchet with forward
    /// friction, `Coulomb(∞, F, 0, F)` (spec 02 M4 with F0− = ∞). Laws
    /// without dry friction (frictionless, viscous) are left as they are.
    pub fn braked(self, friction: f64) -> Self {
        let brake = |c: Coulomb| {
            GroundLaw::Coulomb(Coulomb {
                static_forward: c.static_forward + friction,
                forward: c.forward + friction,
                ..c
            })
        };
        match self {
            _ if friction <= 0.0 => self,
            GroundLaw::Coulomb(c) => brake(c),
            GroundLaw::Ratchet => brake(Coulomb {
                static_backward: f64::INFINITY,
                static_forward: 0.0,
                backward: 0.0,
                forward: 0.0,
            }),
            law => law,
        }
    }

    /// The law of a step that starts in `slip`.
    pub fn step_law(&self, slip: Slip) -> StepLaw {
        let bounds = |backward, forward| StepLaw {
            backward,
            forward,
            forward_drag: 0.0,
            backward_drag: 0.0,
        };
        match self {
            GroundLaw::Frictionless => StepLaw::NONE,
            GroundLaw::Ratchet => bounds(0.0, f64::INFINITY),
            GroundLaw::Viscous(v) => StepLaw {
                forward_drag: v.forward,
                backward_drag: v.backward,
                ..bounds(0.0, 0.0)
            },
            GroundLaw::Coulomb(c) => {
                let hold_backward = c.static_backward.max(c.backward);
                let hold_forward = c.static_forward.max(c.forward);
                match slip {
                    Slip::Resting => bounds(hold_forward, hold_backward),
                    Slip::Forward => bounds(c.forward, hold_backward),
                    Slip::Backward => bounds(hold_forward, c.backward),
                }
            }
        }
    }

    /// Whether the law can hold a point at rest against a force.
    pub fn touches(&self) -> bool {
        !matches!(self, GroundLaw::Frictionless | GroundLaw::Viscous(_))
    }

    /// Whether the law is meant to keep the point from sliding backward at
    /// all (a ratchet, a breakable spike, stiction without backward sliding
    /// friction), so that backward sliding is a failure of the law, not its
    /// ordinary working as on SLIDY or COULY ground.
    pub fn holds_backward(&self) -> bool {
        match self {
            GroundLaw::Ratchet => true,
            GroundLaw::Coulomb(c) => c.static_backward > 0.0 && c.backward == 0.0,
            _ => false,
        }
    }

    /// Whether the law holds a point up to a finite bound and, once that
    /// gives way, offers no backward resistance at all (a breakable spike,
    /// STICKY): where several points rest, which of them breaks first
    /// decides the motion.
    pub fn breaks_free(&self) -> bool {
        matches!(self, GroundLaw::Coulomb(c) if self.holds_backward() && c.static_backward.is_finite())
    }

    /// Whether a spike collider (the ratchet contact) carries this law's
    /// unbounded backward resistance.
    pub fn needs_ratchet(&self) -> bool {
        match self {
            GroundLaw::Ratchet => true,
            GroundLaw::Coulomb(c) => c.static_backward.max(c.backward) == f64::INFINITY,
            _ => false,
        }
    }
}

impl StepLaw {
    /// No ground force at all (frictionless, or a point outside K).
    pub const NONE: StepLaw = StepLaw {
        backward: 0.0,
        forward: 0.0,
        forward_drag: 0.0,
        backward_drag: 0.0,
    };

    /// The resistance −g(v) as a range (low, high): one value while moving,
    /// [−b, a] at rest.
    pub fn resistance(&self, v: f64) -> (f64, f64) {
        if v > 0.0 {
            let r = self.backward + self.forward_drag * v;
            (r, r)
        } else if v < 0.0 {
            let r = -self.forward + self.backward_drag * v;
            (r, r)
        } else {
            (-self.forward, self.backward)
        }
    }

    /// A lone point of mass m whose velocity would be `free` after a step of
    /// `h` without ground force: its velocity and ground force with it.
    pub fn solve_single(&self, mass: f64, free: f64, h: f64) -> (f64, f64) {
        let needed = -mass * free / h;
        if needed < -self.backward {
            let v = (free - h * self.backward / mass) / (1.0 + h * self.forward_drag / mass);
            (v, -self.backward - self.forward_drag * v)
        } else if needed > self.forward {
            let v = (free + h * self.forward / mass) / (1.0 + h * self.backward_drag / mass);
            (v, self.forward - self.backward_drag * v)
        } else {
            (0.0, needed)
        }
    }
}

/// How the state after a step reads: at rest, or sliding one way.
pub fn slip_of(velocity: f64) -> Slip {
    if velocity > 0.0 {
        Slip::Forward
    } else if velocity < 0.0 {
        Slip::Backward
    } else {
        Slip::Resting
    }
}

/// One stretch of ground with its own law (a friction patch: ice, sand, spikes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Start: x on a straight terrain, arc length s on a curve.
    pub from: f64,
    /// End (exclusive).
    pub to: f64,
    /// The law on [from, to).
    pub law: GroundLaw,
    /// The times [t0, t1) in which the patch holds; always if None.
    pub during: Option<(f64, f64)>,
}

impl Patch {
    /// Whether the patch holds at x and t.
    fn covers(&self, x: f64, t: f64) -> bool {
        let now = self.during.is_none_or(|(t0, t1)| t0 <= t && t < t1);
        now && self.from <= x && x < self.to
    }
}

/// The ground law along x (and in time): a default and patches over it
/// (the first patch holding at x and t wins).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMap {
    /// The law where no patch is.
    pub default: GroundLaw,
    /// Patches; the first containing x wins.
    pub patches: Vec<Patch>,
}

impl GroundMap {
    /// The same law everywhere.
    pub fn uniform(law: GroundLaw) -> Self {
        Self {
            default: law,
            patches: Vec::new(),
        }
    }

    /// The law at position x and time t.
    pub fn law_at(&self, x: f64, t: f64) -> GroundLaw {
        self.patches
            .iter()
            .find(|p| p.covers(x, t))
            .map_or(self.default, |p| p.law)
    }

    /// Every law that occurs somewhere.
    pub fn laws(&self) -> impl Iterator<Item = GroundLaw> + '_ {
        std::iter::once(self.default).chain(self.patches.iter().map(|p| p.law))
    }

    /// The law a point feels: the map's at x and t for points in K, none
    /// otherwise.
    pub fn law_of(&self, in_contact: bool, x: f64, t: f64) -> GroundLaw {
        if in_contact {
            self.law_at(x, t)
        } else {
            GroundLaw::Frictionless
        }
    }
}
